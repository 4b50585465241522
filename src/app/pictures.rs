//! Taking pictures and sweeps from the window: what to capture, into the gallery's background
//! work; and what the gallery asks of the document.

use super::file_request::FileRequest;
use super::{Workbench, gallery, sweep_dialog};

impl Workbench {
    /// Takes a picture of the scene (or of every pane in compare mode), without the UI, on a
    /// worker thread, into the gallery.
    pub fn take_picture(&mut self, ctx: &egui::Context) {
        let settings = self
            .gallery
            .capture_settings(self.view.viewport_px, self.view.msaa);
        if let Err(e) = settings.check() {
            return self.report(Err(format!("Cannot take the picture: {e}")));
        }
        let doc = &self.document;
        let work = if doc.compare.on {
            gallery::Work::Compare {
                scene: doc.scene.clone(),
                compare: doc.compare.clone(),
                settings,
            }
        } else {
            gallery::Work::Capture {
                scene: doc.scene.clone(),
                settings,
            }
        };
        self.start(ctx, work);
    }

    /// Renders a contact sheet of the scene on a worker thread, into the gallery.
    pub fn start_sweep(&mut self, ctx: &egui::Context, spec: crate::sweep::SweepSpec) {
        let scene = self.document.scene.clone();
        self.start(ctx, gallery::Work::Sweep { scene, spec });
    }

    pub(super) fn start(&mut self, ctx: &egui::Context, work: gallery::Work) {
        let base_dir = self.document.base_dir();
        if let Err(e) = self.gallery.start(self.gpu.as_ref(), work, base_dir, ctx) {
            self.report(Err(e));
        }
    }

    /// The sweep dialog, when open; a sweep renders like a picture, into the gallery.
    pub(super) fn sweep_window(&mut self, ctx: &egui::Context) {
        if !self.sweep.open {
            return;
        }
        let progress = self.gallery.job.as_ref().map(gallery::Job::progress);
        let doc = &self.document;
        let (msaa, comparing) = (self.view.msaa, doc.compare.on);
        match sweep_dialog::show(ctx, &mut self.sweep, &doc.scene, msaa, comparing, progress) {
            Some(sweep_dialog::Request::Render(spec)) => self.start_sweep(ctx, spec),
            Some(sweep_dialog::Request::Cancel) => {
                if let Some(job) = &self.gallery.job {
                    job.cancel();
                }
            }
            None => {}
        }
    }

    /// What the gallery asks for that needs the document or the window.
    pub(super) fn gallery_request(&mut self, request: gallery::Request) {
        match request {
            gallery::Request::OpenSweep => self.sweep.open = true,
            gallery::Request::Save { index, name } => self.ask_for_file(FileRequest::SaveCapture {
                shot: index,
                suggested: name,
            }),
            gallery::Request::SaveAll => self.ask_for_file(FileRequest::SaveAllCaptures),
            gallery::Request::Restore(i) => {
                if let Some(metadata) = self.gallery.metadata(i).cloned() {
                    self.document.restore(&metadata);
                    self.view.keep_selection_in(&self.document.scene);
                    self.report(Ok(format!(
                        "Restored the scene of capture {} (undo takes it back)",
                        i + 1
                    )));
                }
            }
        }
    }
}

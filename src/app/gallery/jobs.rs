//! The gallery's background work: a capture, a compare picture or a sweep made on a thread of
//! its own with a view of its own on the window's GPU cache, and saving captures.

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex, mpsc};

use image::RgbaImage;

use crate::capture::{CaptureSettings, Control};
use crate::compare::Compare;
use crate::output::ImageFormat;
use crate::picture::{self, Metadata, PREVIEW_SIDE, PictureError, Preview};
use crate::render::{GpuCache, Renderer};
use crate::scene::Scene;
use crate::sweep::SweepSpec;

/// What a job made: the picture's preview and metadata, or why not.
pub type Outcome = Result<(RgbaImage, Metadata), PictureError>;

/// A capture being made.
pub struct Job {
    cancel: Arc<AtomicBool>,
    progress: Arc<Mutex<f32>>,
    result: mpsc::Receiver<Outcome>,
    pub file: PathBuf,
    /// A contact sheet rather than a picture, for messages.
    pub is_sweep: bool,
}

/// What a job makes.
pub enum Work {
    /// The scene, streamed into the PNG tile by tile.
    Capture {
        scene: Scene,
        settings: CaptureSettings,
    },
    /// Compare mode's panes, labelled, as one image of `settings`' size.
    Compare {
        scene: Scene,
        compare: Compare,
        settings: CaptureSettings,
    },
    /// A contact sheet.
    Sweep { scene: Scene, spec: SweepSpec },
}

impl Job {
    /// Starts `work` on a thread of its own, into `file`; `ctx` is woken as it progresses.
    pub fn start(
        cache: Arc<GpuCache>,
        work: Work,
        base_dir: PathBuf,
        file: PathBuf,
        ctx: egui::Context,
    ) -> Job {
        let cancel = Arc::new(AtomicBool::new(false));
        let progress = Arc::new(Mutex::new(0.0));
        let (sender, result) = mpsc::channel();
        let is_sweep = matches!(work, Work::Sweep { .. });
        let (thread_cancel, thread_progress, thread_file) =
            (cancel.clone(), progress.clone(), file.clone());
        crate::guard::spawn_in_steps(move |pace| async move {
            let mut report = |share: f32| {
                *thread_progress.lock().unwrap_or_else(|p| p.into_inner()) = share;
                ctx.request_repaint();
            };
            let outcome = run(
                &cache,
                work,
                &base_dir,
                &thread_file,
                &thread_cancel,
                &mut report,
                pace,
            )
            .await;
            let _ = sender.send(outcome);
            ctx.request_repaint();
        });
        Job {
            cancel,
            progress,
            result,
            file,
            is_sweep,
        }
    }

    pub fn progress(&self) -> f32 {
        *self.progress.lock().unwrap_or_else(|p| p.into_inner())
    }

    pub fn cancel(&self) {
        self.cancel.store(true, Ordering::Relaxed);
    }

    /// The finished capture, once there is one.
    pub fn poll(&self) -> Option<Outcome> {
        self.result.try_recv().ok()
    }
}

/// Does a job's work: the preview and metadata of the PNG written to `file`. In steps (see
/// [`crate::guard::Pace`]).
async fn run(
    cache: &Arc<GpuCache>,
    work: Work,
    base_dir: &Path,
    file: &Path,
    cancel: &AtomicBool,
    report: &mut dyn FnMut(f32),
    pace: crate::guard::Pace,
) -> Outcome {
    let mut renderer = Renderer::on(cache);
    // A capture streams into its file: its preview is made from the rows as they pass. The
    // others are whole in memory and previewed from that.
    let mut streamed = match &work {
        Work::Capture { settings, .. } => {
            Some(Preview::new(settings.width, settings.height, PREVIEW_SIDE))
        }
        _ => None,
    };
    let mut tap = |rows: &[u8]| {
        if let Some(preview) = &mut streamed {
            preview.push(rows)
        }
    };
    let mut control = Control {
        cancel,
        progress: report,
        tap: &mut tap,
        pace,
    };
    let (whole, metadata) = match work {
        Work::Capture { scene, settings } => {
            let (_, metadata) = picture::write_capture(
                &mut renderer,
                &scene,
                base_dir,
                &settings,
                file,
                ImageFormat::Png,
                &mut control,
            )
            .await?;
            (None, metadata)
        }
        Work::Compare {
            scene,
            compare,
            settings,
        } => {
            let (image, metadata) = picture::write_compare(
                &mut renderer,
                &scene,
                base_dir,
                &compare,
                &settings,
                file,
                ImageFormat::Png,
                &mut control,
            )
            .await?;
            (Some(image), metadata)
        }
        Work::Sweep { scene, spec } => {
            let jobs = crate::sweep::default_jobs();
            let (sheet, _, metadata) =
                picture::write_sweep(cache, &scene, base_dir, &spec, jobs, file, &mut control)
                    .await?;
            (Some(sheet), metadata)
        }
    };
    let preview = match whole {
        Some(image) => picture::preview_of(&image, PREVIEW_SIDE),
        None => streamed.map(|p| p.image).unwrap_or_default(),
    };
    Ok((preview, metadata))
}

/// Saving captures, on a thread of its own (in steps in the page): the file names saved, or
/// why not. An EXR is the
/// capture rendered again (on the window's device), so a save follows and can stop.
pub struct SaveTask {
    cancel: Arc<AtomicBool>,
    progress: Arc<Mutex<f32>>,
    result: mpsc::Receiver<Vec<(PathBuf, Result<PathBuf, String>)>>,
}

impl SaveTask {
    /// Saves each (capture file, destination) pair, in order; `cache` renders EXRs.
    pub fn start(
        pairs: Vec<(PathBuf, PathBuf)>,
        jpeg_quality: u8,
        cache: Option<Arc<GpuCache>>,
        ctx: egui::Context,
    ) -> SaveTask {
        let (sender, result) = mpsc::channel();
        let cancel = Arc::new(AtomicBool::new(false));
        let progress = Arc::new(Mutex::new(0.0));
        let (thread_cancel, thread_progress) = (cancel.clone(), progress.clone());
        crate::guard::spawn_in_steps(move |pace| async move {
            let count = pairs.len().max(1) as f32;
            let mut outcomes = Vec::new();
            let mut pace = Some(pace);
            for (i, (file, to)) in pairs.into_iter().enumerate() {
                let mut report = |share: f32| {
                    *thread_progress.lock().unwrap_or_else(|p| p.into_inner()) =
                        (i as f32 + share) / count;
                    ctx.request_repaint();
                };
                let mut control = Control {
                    cancel: &thread_cancel,
                    progress: &mut report,
                    tap: &mut |_| {},
                    pace: pace.take().unwrap_or_else(crate::guard::Pace::never),
                };
                let outcome =
                    picture::save_copy(&file, &to, jpeg_quality, cache.as_ref(), &mut control)
                        .await
                        .map(|()| to)
                        .map_err(|e| e.to_string());
                pace = Some(control.pace);
                outcomes.push((file, outcome));
            }
            let _ = sender.send(outcomes);
            ctx.request_repaint();
        });
        SaveTask {
            cancel,
            progress,
            result,
        }
    }

    pub fn progress(&self) -> f32 {
        *self.progress.lock().unwrap_or_else(|p| p.into_inner())
    }

    /// Stops an EXR being rendered (nothing of it is written).
    pub fn cancel(&self) {
        self.cancel.store(true, Ordering::Relaxed);
    }

    pub fn poll(&self) -> Option<Vec<(PathBuf, Result<PathBuf, String>)>> {
        self.result.try_recv().ok()
    }
}

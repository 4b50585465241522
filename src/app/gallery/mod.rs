//! The gallery: the pictures taken (captures, compare pictures, sheets), the one being made in
//! the background, saving, and the Capture panel's settings. Pictures are made on a worker
//! thread with a view of their own on the window's GPU cache and streamed into a PNG file tile
//! by tile, so one of any size never sits whole in memory.

mod jobs;
mod panel;
mod shots;
mod zoom;

use std::path::{Path, PathBuf};
use std::sync::Arc;

pub use jobs::{Job, SaveTask, Work};
pub use shots::Shot;
use shots::{capture_name, capture_number, file_for, load_kept, mark_saved};

use super::document::Outcome;
use crate::capture::CaptureSettings;
use crate::picture::{Metadata, PictureError};
use crate::render::GpuCache;

/// The capture presets, as the menu lists them.
const PRESETS: [(u32, u32); 5] = [
    (1280, 720),
    (1920, 1080),
    (3840, 2160),
    (7680, 4320),
    (2048, 2048),
];

/// What size a picture is taken at.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PictureSize {
    /// The viewport's size in pixels.
    Viewport,
    /// A preset or typed size.
    Fixed(u32, u32),
}

/// How pictures are taken: the Capture panel's settings.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PictureSettings {
    pub size: PictureSize,
    pub supersample: u32,
    pub transparent: bool,
    pub jpeg_quality: u8,
    /// Whether the viewport shows what a picture of another shape takes of the view.
    pub show_frame: bool,
}

impl PictureSettings {
    /// The picture's size where it is not the viewport's and the frame is asked for.
    pub fn framed_size(&self) -> Option<[u32; 2]> {
        match self.size {
            PictureSize::Fixed(w, h) if self.show_frame => Some([w, h]),
            _ => None,
        }
    }
}

impl Default for PictureSettings {
    fn default() -> PictureSettings {
        PictureSettings {
            size: PictureSize::Viewport,
            supersample: 1,
            transparent: false,
            show_frame: true,
            jpeg_quality: 90,
        }
    }
}

/// What the gallery asks of the window: things that change the document or need it.
pub enum Request {
    /// Open the sweep dialog.
    OpenSweep,
    /// Bring back the scene of capture `index` (undoable).
    Restore(usize),
    /// Ask where to save capture `index`, suggesting `name`.
    Save { index: usize, name: String },
    /// Ask for a folder to save every capture to.
    SaveAll,
}

pub struct Gallery {
    /// Oldest first.
    pub shots: Vec<Shot>,
    /// The picture being made.
    pub job: Option<Job>,
    /// The capture shown large.
    pub viewing: Option<usize>,
    /// Whether the strip shows its thumbnails (folded: one line).
    pub strip_open: bool,
    /// The large view's zoom (1: the capture fits) and how far it is moved, in points.
    pub zoom: f32,
    pub pan: egui::Vec2,
    /// Wheel scrolling short of a notch, in points (a touchpad's), kept for the next frame.
    wheel: f32,
    /// Saving captures, in the background.
    pub saving: Option<SaveTask>,
    pub settings: PictureSettings,
    /// Where the gallery's captures live: the app's data folder (they survive a restart until
    /// saved), or a folder of this session's.
    folder: PathBuf,
    /// Holds the session's folder when there is no data folder; removed at exit.
    _session_folder: Option<tempfile::TempDir>,
    /// Why captures cannot be kept across sessions, when the data folder cannot be used.
    not_kept: Option<String>,
    next_number: usize,
}

impl Gallery {
    /// The gallery with the captures kept in `captures_dir` (None: a folder of this session's),
    /// and what went wrong reading them.
    pub fn open(captures_dir: Option<PathBuf>) -> (Gallery, Option<String>) {
        let mut gallery = Gallery {
            shots: Vec::new(),
            job: None,
            viewing: None,
            strip_open: true,
            zoom: 1.0,
            pan: egui::Vec2::ZERO,
            wheel: 0.0,
            saving: None,
            settings: PictureSettings::default(),
            folder: PathBuf::new(),
            _session_folder: None,
            not_kept: None,
            next_number: 1,
        };
        let mut unusable = None;
        let kept = captures_dir.filter(|dir| match usable_folder(dir) {
            Ok(()) => true,
            Err(e) => {
                unusable = Some(format!("{}: {e}", dir.display()));
                false
            }
        });
        let problem = match kept {
            Some(dir) => {
                let (shots, problems) = load_kept(&dir);
                gallery.next_number = shots
                    .iter()
                    .filter_map(|s| capture_number(&s.file))
                    .max()
                    .unwrap_or(0)
                    + 1;
                gallery.shots = shots;
                gallery.folder = dir;
                (!problems.is_empty()).then(|| {
                    format!(
                        "Some kept captures could not be read: {}",
                        problems.join("; ")
                    )
                })
            }
            // The page keeps its captures among its files, in memory.
            #[cfg(target_arch = "wasm32")]
            None => {
                gallery.folder = PathBuf::from("captures");
                gallery.not_kept =
                    Some("the page keeps them until it is closed or reloaded".into());
                None
            }
            #[cfg(not(target_arch = "wasm32"))]
            None => match tempfile::Builder::new()
                .prefix("lightbench-captures-")
                .tempdir()
            {
                Ok(folder) => {
                    gallery.folder = folder.path().to_path_buf();
                    gallery._session_folder = Some(folder);
                    gallery.not_kept = unusable;
                    gallery.not_kept.as_ref().map(|why| {
                        format!("Captures cannot be kept across sessions ({why}): save each one you want to keep")
                    })
                }
                Err(e) => Some(format!("No folder for captures: {e}")),
            },
        };
        (gallery, problem)
    }

    /// The capture settings for a picture, at `viewport_px` when it takes the viewport's size.
    pub fn capture_settings(&self, viewport_px: [u32; 2], msaa: u32) -> CaptureSettings {
        let (width, height) = match self.settings.size {
            PictureSize::Viewport => (viewport_px[0].max(1), viewport_px[1].max(1)),
            PictureSize::Fixed(w, h) => (w, h),
        };
        CaptureSettings {
            width,
            height,
            supersample: self.settings.supersample,
            msaa,
            transparent: self.settings.transparent,
            tile: crate::capture::WINDOW_TILE,
        }
    }

    /// Starts `work` in the background, into the gallery's next file.
    pub fn start(
        &mut self,
        gpu: Option<&Arc<GpuCache>>,
        work: Work,
        base_dir: PathBuf,
        ctx: &egui::Context,
    ) -> Result<(), String> {
        if self.job.is_some() {
            return Err("A picture is being taken: wait for it, or cancel it".into());
        }
        let Some(gpu) = gpu else {
            return Err(match work {
                Work::Sweep { .. } => "No GPU: no sweep can be rendered".into(),
                _ => "No GPU: no picture can be taken".into(),
            });
        };
        let file = file_for(&self.folder, self.next_number);
        self.next_number += 1;
        self.job = Some(Job::start(gpu.clone(), work, base_dir, file, ctx.clone()));
        Ok(())
    }

    /// Takes finished work in: a picture into the gallery, a save reported. What to say.
    pub fn collect(&mut self) -> Vec<Outcome> {
        let mut said = Vec::new();
        if let Some(outcome) = self.job.as_ref().and_then(Job::poll) {
            let job = self.job.take().expect("polled above");
            said.push(match outcome {
                Ok((preview, metadata)) => {
                    let shot = Shot::new(job.file, preview, metadata);
                    let message = format!("Captured {}", shot.describe());
                    self.shots.push(shot);
                    match &self.not_kept {
                        // The page never keeps them, and says so once in the strip: not an
                        // error each time.
                        Some(why) if cfg!(target_arch = "wasm32") => {
                            self.viewing = Some(self.shots.len() - 1);
                            Ok(format!("{message} ({why}: Save… downloads it)"))
                        }
                        // Shown large at once, its Save… a click away.
                        Some(why) => {
                            self.viewing = Some(self.shots.len() - 1);
                            Err(format!("{message}, but it is not kept across sessions ({why}): save it to keep it"))
                        }
                        None => Ok(message),
                    }
                }
                Err(PictureError::Cancelled) if job.is_sweep => Ok("Sweep cancelled".into()),
                Err(PictureError::Cancelled) => Ok("Capture cancelled".into()),
                Err(e) if job.is_sweep => Err(format!("Cannot render the sweep: {e}")),
                Err(e) => Err(format!("Cannot take the picture: {e}")),
            });
        }
        if let Some(outcomes) = self.saving.as_ref().and_then(SaveTask::poll) {
            self.saving = None;
            let (mut saved, mut failures) = (Vec::new(), Vec::new());
            for (file, outcome) in outcomes {
                match outcome {
                    Ok(to) => {
                        let keeps_across_sessions = self._session_folder.is_none();
                        if let Some(shot) = self.shots.iter_mut().find(|s| s.file == file) {
                            // Saved as a PNG, the picture (and its scene) is kept there: the
                            // gallery's copy need not come back. A JPEG carries no scene: the
                            // gallery keeps its PNG until the capture is deleted.
                            let png = crate::output::ImageFormat::from_path(&to, 90)
                                .is_ok_and(|f| f == crate::output::ImageFormat::Png);
                            shot.saved_to = Some(to.clone());
                            if keeps_across_sessions && png {
                                shot.file = mark_saved(&shot.file);
                            }
                        }
                        saved.push(to);
                    }
                    Err(e) => failures.push(e),
                }
            }
            said.push(match (saved.as_slice(), failures.first()) {
                (_, Some(e)) => Err(format!(
                    "Cannot save {} of {} captures (they stay in the gallery): {e}",
                    failures.len(),
                    failures.len() + saved.len()
                )),
                ([one], None) => Ok(format!("Saved {}", one.display())),
                (many, None) => Ok(format!("Saved {} captures", many.len())),
            });
        }
        said
    }

    /// Saves captures in the background: `(index, destination)` pairs. The gallery keeps them
    /// either way; a failure says why.
    pub fn save_shots(
        &mut self,
        ctx: &egui::Context,
        gpu: Option<&Arc<GpuCache>>,
        destinations: Vec<(usize, PathBuf)>,
    ) -> Result<(), String> {
        if self.saving.is_some() {
            return Err("Captures are being saved: wait for that to finish".into());
        }
        let pairs = destinations
            .into_iter()
            .filter_map(|(i, to)| Some((self.shots.get(i)?.file.clone(), to)))
            .collect();
        self.saving = Some(SaveTask::start(
            pairs,
            self.settings.jpeg_quality,
            gpu.cloned(),
            ctx.clone(),
        ));
        Ok(())
    }

    /// Saves every capture into `folder` as capture-001.png, capture-002.png..., unless a file
    /// of one of those names is there already (nothing is replaced unasked).
    pub fn save_all(
        &mut self,
        ctx: &egui::Context,
        gpu: Option<&Arc<GpuCache>>,
        folder: &Path,
    ) -> Result<(), String> {
        let destinations: Vec<(usize, PathBuf)> = (0..self.shots.len())
            .map(|i| (i, folder.join(capture_name(i + 1))))
            .collect();
        let there: Vec<&PathBuf> = destinations
            .iter()
            .map(|(_, to)| to)
            .filter(|to| to.exists())
            .collect();
        if let Some(first) = there.first() {
            let name = first.file_name().unwrap_or_default().to_string_lossy();
            let more = match there.len() - 1 {
                0 => String::new(),
                n => format!(" and {n} more of the names it would use"),
            };
            return Err(format!(
                "Nothing saved: {} has {name}{more} already; choose another folder, or save the captures one by one",
                folder.display()
            ));
        }
        self.save_shots(ctx, gpu, destinations)
    }

    /// Why captures are not kept across sessions, if they are not.
    pub fn not_kept(&self) -> Option<&str> {
        self.not_kept.as_deref()
    }

    /// Whether background work (a picture or a save) is still going.
    pub fn busy(&self) -> bool {
        self.job.is_some() || self.saving.is_some()
    }

    pub fn delete_shot(&mut self, index: usize) {
        if index < self.shots.len() {
            let shot = self.shots.remove(index);
            #[cfg(not(target_arch = "wasm32"))]
            let _ = std::fs::remove_file(&shot.file);
            #[cfg(target_arch = "wasm32")]
            crate::page_files::remove(&shot.file);
            self.viewing = None;
        }
    }

    /// The metadata of capture `index`, if there is one.
    pub fn metadata(&self, index: usize) -> Option<&Metadata> {
        self.shots.get(index).map(|s| &s.metadata)
    }
}

/// Whether captures can be kept in `dir`: it is (or can be made) a folder lightbench can write.
fn usable_folder(dir: &Path) -> std::io::Result<()> {
    std::fs::create_dir_all(dir)?;
    tempfile::Builder::new()
        .prefix(".lightbench-probe-")
        .tempfile_in(dir)
        .map(drop)
}

//! "Take a picture": captures of the scene without the UI, made on a worker thread with a view
//! of its own on the window's GPU cache and streamed into a PNG file tile by tile, so a capture
//! of any size never sits whole in memory. The gallery holds each capture's file, its metadata
//! and a small preview.

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex, mpsc};

use image::RgbaImage;

use crate::capture::{CaptureSettings, Control};
use crate::compare::Compare;
use crate::limits::MAX_CLIPBOARD_PIXELS;
use crate::output::ImageFormat;
use crate::picture::{self, Metadata, PREVIEW_SIDE, PictureError, Preview};
use crate::render::{GpuCache, Renderer};
use crate::scene::Scene;
use crate::sweep::SweepSpec;

/// The thumbnail's box, in points: the image is fitted inside, aspect kept.
pub const THUMBNAIL: [f32; 2] = [130.0, 100.0];

/// One capture in the gallery.
pub struct Shot {
    /// The capture's PNG, with its metadata: the gallery's own copy.
    pub file: PathBuf,
    pub preview: Arc<RgbaImage>,
    pub metadata: Metadata,
    /// Where the user saved it last.
    pub saved_to: Option<PathBuf>,
    thumbnail: Option<egui::TextureHandle>,
    large: Option<egui::TextureHandle>,
}

type Outcome = Result<(RgbaImage, Metadata), PictureError>;

/// A capture being made.
pub struct Job {
    cancel: Arc<AtomicBool>,
    progress: Arc<Mutex<f32>>,
    result: mpsc::Receiver<Outcome>,
    pub file: PathBuf,
    /// "picture" or "sweep", for messages.
    pub what: &'static str,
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
        let what = match work {
            Work::Sweep { .. } => "sweep",
            _ => "picture",
        };
        let (thread_cancel, thread_progress, thread_file) =
            (cancel.clone(), progress.clone(), file.clone());
        std::thread::spawn(move || {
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
            );
            let _ = sender.send(outcome);
            ctx.request_repaint();
        });
        Job {
            cancel,
            progress,
            result,
            file,
            what,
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

/// Does a job's work: the preview and metadata of the PNG written to `file`.
fn run(
    cache: &Arc<GpuCache>,
    work: Work,
    base_dir: &Path,
    file: &Path,
    cancel: &AtomicBool,
    report: &mut dyn FnMut(f32),
) -> Outcome {
    let mut renderer = Renderer::on(cache);
    match work {
        Work::Capture { scene, settings } => {
            let mut preview = Preview::new(settings.width, settings.height, PREVIEW_SIDE);
            let mut control = Control {
                cancel,
                progress: report,
                tap: &mut |rows| preview.push(rows),
            };
            picture::write_capture(
                &mut renderer,
                &scene,
                base_dir,
                &settings,
                file,
                ImageFormat::Png,
                &mut control,
            )?;
            Ok((
                preview.image,
                Metadata::of_capture(&scene, base_dir, &settings),
            ))
        }
        Work::Compare {
            scene,
            compare,
            settings,
        } => {
            let mut control = Control {
                cancel,
                progress: report,
                tap: &mut |_| {},
            };
            let image = picture::write_compare(
                &mut renderer,
                &scene,
                base_dir,
                &compare,
                &settings,
                file,
                ImageFormat::Png,
                &mut control,
            )?;
            Ok((
                picture::preview_of(&image, PREVIEW_SIDE),
                Metadata::of_compare(&scene, base_dir, &compare, &settings),
            ))
        }
        Work::Sweep { scene, spec } => {
            let mut control = Control {
                cancel,
                progress: report,
                tap: &mut |_| {},
            };
            let (sheet, _) = picture::write_sweep(
                cache,
                &scene,
                base_dir,
                &spec,
                crate::sweep::default_jobs(),
                file,
                &mut control,
            )?;
            Ok((
                picture::preview_of(&sheet, PREVIEW_SIDE),
                Metadata::of_sweep(&scene, base_dir, &spec),
            ))
        }
    }
}

/// Saving captures, on a thread of its own: the file names saved, or why not.
pub struct SaveTask {
    result: mpsc::Receiver<Vec<(PathBuf, Result<PathBuf, String>)>>,
}

impl SaveTask {
    /// Saves each (capture file, destination) pair, in order.
    pub fn start(pairs: Vec<(PathBuf, PathBuf)>, jpeg_quality: u8, ctx: egui::Context) -> SaveTask {
        let (sender, result) = mpsc::channel();
        std::thread::spawn(move || {
            let outcomes = pairs
                .into_iter()
                .map(|(file, to)| {
                    let outcome = picture::save_copy(&file, &to, jpeg_quality)
                        .map(|()| to)
                        .map_err(|e| e.to_string());
                    (file, outcome)
                })
                .collect();
            let _ = sender.send(outcomes);
            ctx.request_repaint();
        });
        SaveTask { result }
    }

    pub fn poll(&self) -> Option<Vec<(PathBuf, Result<PathBuf, String>)>> {
        self.result.try_recv().ok()
    }
}

impl Shot {
    pub fn new(file: PathBuf, preview: RgbaImage, metadata: Metadata) -> Shot {
        Shot {
            file,
            preview: Arc::new(preview),
            metadata,
            saved_to: None,
            thumbnail: None,
            large: None,
        }
    }

    /// The preview scaled to fit `max` pixels a side, as an egui texture made once.
    fn texture(&mut self, ctx: &egui::Context, large: bool) -> egui::TextureHandle {
        let slot = if large {
            &mut self.large
        } else {
            &mut self.thumbnail
        };
        slot.get_or_insert_with(|| {
            let max = if large {
                PREVIEW_SIDE
            } else {
                2 * THUMBNAIL[0] as u32
            };
            let image = &self.preview;
            let scale = (max as f32 / image.width().max(image.height()) as f32).min(1.0);
            let (w, h) = (
                ((image.width() as f32 * scale).round() as u32).max(1),
                ((image.height() as f32 * scale).round() as u32).max(1),
            );
            let scaled = image::imageops::thumbnail(image.as_ref(), w, h);
            let colour =
                egui::ColorImage::from_rgba_unmultiplied([w as usize, h as usize], scaled.as_raw());
            ctx.load_texture(
                if large {
                    "capture (large)"
                } else {
                    "capture (thumbnail)"
                },
                colour,
                Default::default(),
            )
        })
        .clone()
    }

    /// The capture fitted in `size` points, aspect kept.
    pub fn show(&mut self, ui: &mut egui::Ui, size: [f32; 2], large: bool) -> egui::Response {
        let texture = self.texture(ui.ctx(), large);
        let c = &self.metadata.capture;
        let (w, h) = (c.width as f32, c.height as f32);
        let scale = (size[0] / w).min(size[1] / h);
        ui.add(
            egui::Image::new(&texture)
                .fit_to_exact_size(egui::vec2(w * scale, h * scale))
                .sense(egui::Sense::click()),
        )
    }

    pub fn describe(&self) -> String {
        self.metadata.describe()
    }

    /// The whole capture in memory, when it is small enough for the clipboard.
    pub fn full_image(&self) -> Result<RgbaImage, String> {
        let c = &self.metadata.capture;
        if c.width as u64 * c.height as u64 > MAX_CLIPBOARD_PIXELS {
            return Err(format!(
                "{}x{} is too large to hold whole (at most 8192x8192)",
                c.width, c.height
            ));
        }
        picture::read_image(&self.file).map_err(|e| e.to_string())
    }
}

/// The one rule for capture file names, kept or saved: `capture-001.png`, numbered from 1.
pub fn capture_name(number: usize) -> String {
    format!("capture-{number:03}.png")
}

/// The number a capture file's name carries (any count of digits: earlier versions kept
/// `capture-0001.png`).
pub fn capture_number(path: &Path) -> Option<usize> {
    path.file_stem()?
        .to_str()?
        .strip_prefix("capture-")?
        .parse()
        .ok()
}

/// The file for capture `number` in the gallery's folder.
pub fn file_for(dir: &Path, number: usize) -> PathBuf {
    dir.join(capture_name(number))
}

/// Marks a kept capture as saved, so the next session does not bring it back; returns where
/// the file is now.
pub fn mark_saved(file: &Path) -> PathBuf {
    let (Some(dir), Some(name)) = (file.parent(), file.file_name()) else {
        return file.to_path_buf();
    };
    let name = name.to_string_lossy();
    if name.starts_with(".saved-") {
        return file.to_path_buf();
    }
    let renamed = dir.join(format!(".saved-{name}"));
    match std::fs::rename(file, &renamed) {
        Ok(()) => renamed,
        Err(_) => file.to_path_buf(),
    }
}

/// The captures an earlier session kept in `dir` and did not save, oldest first; those it
/// saved are removed. Unreadable ones are named in the returned messages.
pub fn load_kept(dir: &Path) -> (Vec<Shot>, Vec<String>) {
    let mut paths: Vec<PathBuf> = Vec::new();
    for entry in std::fs::read_dir(dir).into_iter().flatten().flatten() {
        let path = entry.path();
        let name = entry.file_name().to_string_lossy().into_owned();
        if name.starts_with(".saved-") || name.starts_with(".lightbench-") {
            let _ = std::fs::remove_file(&path);
        } else if name.starts_with("capture-") && name.ends_with(".png") {
            paths.push(path);
        }
    }
    paths.sort_by_key(|p| (capture_number(p), p.clone()));
    let (mut shots, mut problems) = (Vec::new(), Vec::new());
    for path in paths {
        match picture::read_metadata(&path)
            .and_then(|metadata| Ok((picture::preview_from_file(&path, PREVIEW_SIDE)?, metadata)))
        {
            Ok((preview, metadata)) => shots.push(Shot::new(path, preview, metadata)),
            Err(e) => problems.push(e.to_string()),
        }
    }
    (shots, problems)
}

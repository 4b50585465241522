//! "Take a picture": captures of the scene without the UI, made on a worker thread with its
//! own renderer on the window's device, kept in a gallery of thumbnails.

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex, mpsc};

use image::RgbaImage;

use crate::capture::{self, CaptureSettings, Control, Metadata};
use crate::render::Renderer;
use crate::scene::Scene;

/// The thumbnail's box, in points: the image is fitted inside, aspect kept.
pub const THUMBNAIL: [f32; 2] = [130.0, 100.0];

/// One capture in the gallery.
pub struct Shot {
    pub image: Arc<RgbaImage>,
    pub metadata: Metadata,
    /// Where the gallery keeps it until the user saves it (survives a restart).
    pub kept_at: Option<PathBuf>,
    /// Where the user saved it last.
    pub saved_to: Option<PathBuf>,
    thumbnail: Option<egui::TextureHandle>,
    large: Option<egui::TextureHandle>,
}

/// A capture being made.
pub struct Job {
    cancel: Arc<AtomicBool>,
    progress: Arc<Mutex<f32>>,
    result: mpsc::Receiver<Result<(RgbaImage, Metadata), String>>,
    pub settings: CaptureSettings,
}

impl Job {
    /// Starts rendering `scene` on a thread of its own; `ctx` is woken as tiles finish.
    pub fn start(
        device: wgpu::Device,
        queue: wgpu::Queue,
        scene: Scene,
        base_dir: PathBuf,
        settings: CaptureSettings,
        ctx: egui::Context,
    ) -> Job {
        let cancel = Arc::new(AtomicBool::new(false));
        let progress = Arc::new(Mutex::new(0.0));
        let (sender, result) = mpsc::channel();
        let (thread_cancel, thread_progress, thread_settings) =
            (cancel.clone(), progress.clone(), settings.clone());
        std::thread::spawn(move || {
            let mut renderer = Renderer::new(&device, &queue);
            let mut report = |share: f32| {
                *thread_progress.lock().unwrap_or_else(|p| p.into_inner()) = share;
                ctx.request_repaint();
            };
            let mut control = Control {
                cancel: &thread_cancel,
                progress: &mut report,
            };
            let outcome = capture::capture_image_with(
                &mut renderer,
                &scene,
                &base_dir,
                &thread_settings,
                &mut control,
            )
            .map(|image| {
                (
                    image,
                    capture::metadata_for(&scene, &base_dir, &thread_settings),
                )
            })
            .map_err(|e| e.to_string());
            let _ = sender.send(outcome);
            ctx.request_repaint();
        });
        Job {
            cancel,
            progress,
            result,
            settings,
        }
    }

    pub fn progress(&self) -> f32 {
        *self.progress.lock().unwrap_or_else(|p| p.into_inner())
    }

    pub fn cancel(&self) {
        self.cancel.store(true, Ordering::Relaxed);
    }

    /// The finished capture, once there is one.
    pub fn poll(&self) -> Option<Result<(RgbaImage, Metadata), String>> {
        self.result.try_recv().ok()
    }
}

impl Shot {
    pub fn new(image: RgbaImage, metadata: Metadata) -> Shot {
        Shot {
            image: Arc::new(image),
            metadata,
            kept_at: None,
            saved_to: None,
            thumbnail: None,
            large: None,
        }
    }

    /// The image scaled to fit `max` pixels a side, as an egui texture made once.
    fn texture(&mut self, ctx: &egui::Context, large: bool) -> egui::TextureHandle {
        let slot = if large {
            &mut self.large
        } else {
            &mut self.thumbnail
        };
        slot.get_or_insert_with(|| {
            let max = if large { 1024 } else { 2 * THUMBNAIL[0] as u32 };
            let image = &self.image;
            let scaled = if image.width() > max || image.height() > max {
                image::imageops::thumbnail(
                    image.as_ref(),
                    max.min(image.width()),
                    (max * image.height() / image.width()).max(1).min(max),
                )
            } else {
                image.as_ref().clone()
            };
            let colour = egui::ColorImage::from_rgba_unmultiplied(
                [scaled.width() as usize, scaled.height() as usize],
                scaled.as_raw(),
            );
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

    /// Fitted in `size` points, aspect kept.
    pub fn show(&mut self, ui: &mut egui::Ui, size: [f32; 2], large: bool) -> egui::Response {
        let texture = self.texture(ui.ctx(), large);
        let (w, h) = (self.image.width() as f32, self.image.height() as f32);
        let scale = (size[0] / w).min(size[1] / h);
        ui.add(
            egui::Image::new(&texture)
                .fit_to_exact_size(egui::vec2(w * scale, h * scale))
                .sense(egui::Sense::click()),
        )
    }

    pub fn describe(&self) -> String {
        let c = &self.metadata.capture;
        format!(
            "{}x{}, supersample {}x, {}",
            c.width,
            c.height,
            c.supersample,
            if c.transparent {
                "transparent"
            } else {
                "opaque"
            }
        )
    }
}

/// Keeps `shot` in `dir` (the app's data folder) until it is saved or deleted.
pub fn keep(shot: &mut Shot, dir: &Path, number: usize) -> Result<(), String> {
    std::fs::create_dir_all(dir)
        .map_err(|e| format!("cannot keep the capture in {}: {e}", dir.display()))?;
    let path = dir.join(format!("capture-{number:04}.png"));
    let bytes = capture::png_bytes(&shot.image, &shot.metadata)?;
    crate::output::write_atomically(&path, &bytes).map_err(|e| e.to_string())?;
    shot.kept_at = Some(path);
    Ok(())
}

/// The captures kept in `dir` by an earlier session, oldest first. Unreadable ones are skipped
/// (and named in the returned messages).
pub fn load_kept(dir: &Path) -> (Vec<Shot>, Vec<String>) {
    let mut paths: Vec<PathBuf> = std::fs::read_dir(dir)
        .map(|entries| {
            entries
                .filter_map(|e| e.ok().map(|e| e.path()))
                .filter(|p| p.extension().is_some_and(|e| e == "png"))
                .collect()
        })
        .unwrap_or_default();
    paths.sort();
    let (mut shots, mut problems) = (Vec::new(), Vec::new());
    for path in paths {
        match capture::load_capture(&path) {
            Ok((image, metadata)) => {
                let mut shot = Shot::new(image, metadata);
                shot.kept_at = Some(path);
                shots.push(shot);
            }
            Err(e) => problems.push(e.to_string()),
        }
    }
    (shots, problems)
}

/// Writes `shot` to `path`: PNG (with its metadata) or JPEG, by the extension.
pub fn save(shot: &Shot, path: &Path, jpeg_quality: u8) -> Result<(), String> {
    let format =
        crate::output::ImageFormat::from_path(path, jpeg_quality).map_err(|e| e.to_string())?;
    let bytes = match format {
        crate::output::ImageFormat::Png => capture::png_bytes(&shot.image, &shot.metadata)?,
        jpeg => crate::output::encode(&shot.image, jpeg)?,
    };
    crate::output::write_atomically(path, &bytes).map_err(|e| e.to_string())
}

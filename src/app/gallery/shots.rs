//! One capture in the gallery (its file, metadata and preview), the rule for capture file
//! names, and the captures kept across sessions.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use image::RgbaImage;

use crate::limits::MAX_CLIPBOARD_PIXELS;
use crate::picture::{self, Metadata, PREVIEW_SIDE};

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
    /// Every pixel, for the large view zoomed in past the preview (read when first needed;
    /// Err when the file cannot give it, said once).
    full: Option<Result<egui::TextureHandle, String>>,
}

/// The largest capture the large view reads whole to zoom into (64 MiB of pixels); a larger
/// one zooms into its 1024-pixel preview.
const MAX_ZOOM_PIXELS: u64 = 4096 * 4096;

impl Shot {
    pub fn new(file: PathBuf, preview: RgbaImage, metadata: Metadata) -> Shot {
        Shot {
            file,
            preview: Arc::new(preview),
            metadata,
            saved_to: None,
            thumbnail: None,
            large: None,
            full: None,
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

    /// The capture drawn in `rect` at `zoom` times the size that fits it (1: fitted), moved by
    /// `pan` points, clipped to `rect`: the large view. Zoomed in past the preview's pixels,
    /// the whole capture is read to draw from (up to 4096 × 4096).
    pub fn show_zoomed(&mut self, ui: &egui::Ui, rect: egui::Rect, zoom: f32, pan: egui::Vec2) {
        let scale = self.fitted_scale(rect) * zoom;
        let c = &self.metadata.capture;
        let (w, h) = (c.width as f32, c.height as f32);
        let size = egui::vec2(w * scale, h * scale);
        let shown = egui::Rect::from_center_size(rect.center() + pan, size);
        let preview_side = self.preview.width().max(self.preview.height()) as f32;
        let wants_full = size.x.max(size.y) * ui.ctx().pixels_per_point() > preview_side
            && preview_side < w.max(h)
            && c.width as u64 * c.height as u64 <= MAX_ZOOM_PIXELS;
        if wants_full && self.full.is_none() {
            let ctx = ui.ctx().clone();
            self.full = Some(
                picture::read_image(&self.file)
                    .map(|image| {
                        let colour = egui::ColorImage::from_rgba_unmultiplied(
                            [image.width() as usize, image.height() as usize],
                            image.as_raw(),
                        );
                        ctx.load_texture("capture (every pixel)", colour, Default::default())
                    })
                    .map_err(|e| e.to_string()),
            );
        }
        let texture = match (&self.full, wants_full) {
            (Some(Ok(full)), true) => full.clone(),
            _ => self.texture(ui.ctx(), true),
        };
        let uv = egui::Rect::from_min_max(egui::pos2(0.0, 0.0), egui::pos2(1.0, 1.0));
        ui.painter_at(rect)
            .image(texture.id(), shown, uv, egui::Color32::WHITE);
    }

    /// Points per capture pixel with the capture fitted in `rect`, aspect kept.
    pub fn fitted_scale(&self, rect: egui::Rect) -> f32 {
        let c = &self.metadata.capture;
        (rect.width() / c.width as f32).min(rect.height() / c.height as f32)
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

impl Shot {
    /// Whether the picture is kept by the file it was saved as (a PNG, with its scene), the
    /// gallery's own copy marked to go at the next start.
    pub fn kept_elsewhere(&self) -> bool {
        self.file
            .file_name()
            .is_some_and(|n| n.to_string_lossy().starts_with(SAVED_MARK))
    }
}

/// What a kept capture's file name starts with once it is saved as a PNG elsewhere.
const SAVED_MARK: &str = ".saved-";

/// Marks a kept capture as saved, so the next session does not bring it back; returns where
/// the file is now.
pub fn mark_saved(file: &Path) -> PathBuf {
    let (Some(dir), Some(name)) = (file.parent(), file.file_name()) else {
        return file.to_path_buf();
    };
    let name = name.to_string_lossy();
    if name.starts_with(SAVED_MARK) {
        return file.to_path_buf();
    }
    let renamed = dir.join(format!("{SAVED_MARK}{name}"));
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
        if name.starts_with(SAVED_MARK) || name.starts_with(".lightbench-") {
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

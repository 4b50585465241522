//! Previews: a small copy of a picture made from its rows as they pass.

use image::RgbaImage;

/// A small copy of an image made from its rows as they stream past (nearest sampling), so a
/// capture of any size gets a thumbnail without ever being whole in memory.
pub struct Preview {
    source: (u32, u32),
    pub image: RgbaImage,
    /// The next source row to arrive, and the next preview row to fill.
    source_row: u32,
    preview_row: u32,
}

impl Preview {
    /// A preview of a `width`×`height` image, fitted in `max`×`max`.
    pub fn new(width: u32, height: u32, max: u32) -> Preview {
        let scale = (max as f64 / width.max(height) as f64).min(1.0);
        let (w, h) = (
            ((width as f64 * scale).round() as u32).max(1),
            ((height as f64 * scale).round() as u32).max(1),
        );
        Preview {
            source: (width, height),
            image: RgbaImage::new(w, h),
            source_row: 0,
            preview_row: 0,
        }
    }

    /// Takes the next rows of the source, `width` pixels each.
    pub fn push(&mut self, rows: &[u8]) {
        let (width, height) = self.source;
        let (w, h) = self.image.dimensions();
        // The source row under the centre of preview row `py` (and likewise for columns).
        let source_row = |py: u32| ((2 * py as u64 + 1) * height as u64 / (2 * h as u64)) as u32;
        for line in rows.chunks_exact(width as usize * 4) {
            let y = self.source_row;
            self.source_row += 1;
            while self.preview_row < h && source_row(self.preview_row) == y {
                for px in 0..w {
                    let sx = ((2 * px as u64 + 1) * width as u64 / (2 * w as u64)) as usize;
                    let pixel = &line[sx * 4..sx * 4 + 4];
                    self.image.put_pixel(
                        px,
                        self.preview_row,
                        image::Rgba([pixel[0], pixel[1], pixel[2], pixel[3]]),
                    );
                }
                self.preview_row += 1;
            }
        }
    }
}

/// The largest side of the preview the gallery keeps of a picture.
pub const PREVIEW_SIDE: u32 = 1024;

/// A copy of `image` fitted in `max`×`max`.
pub fn preview_of(image: &RgbaImage, max: u32) -> RgbaImage {
    let mut preview = Preview::new(image.width(), image.height(), max);
    preview.push(image.as_raw());
    preview.image
}

//! Text that lightbench draws itself (the labels of contact sheets): the Hack typeface egui
//! ships, rasterised by ab_glyph from its outlines at the size asked for, so labels are crisp
//! at any cell size.

use ab_glyph::{Font as _, FontRef, GlyphId, PxScale, ScaleFont as _, point};
use image::RgbaImage;

pub struct Font {
    font: FontRef<'static>,
}

impl Default for Font {
    fn default() -> Font {
        Font {
            font: FontRef::try_from_slice(epaint_default_fonts::HACK_REGULAR)
                .expect("the font egui ships parses"),
        }
    }
}

impl Font {
    /// The advance of `text` at `px` pixels per em.
    pub fn width(&self, text: &str, px: f32) -> f32 {
        let scaled = self.font.as_scaled(PxScale::from(px));
        let mut width = 0.0;
        let mut previous: Option<GlyphId> = None;
        for c in text.chars() {
            let id = scaled.glyph_id(c);
            if let Some(p) = previous {
                width += scaled.kern(p, id);
            }
            width += scaled.h_advance(id);
            previous = Some(id);
        }
        width
    }

    /// The height of a line of text at `px`, ascent to descent.
    pub fn line_height(&self, px: f32) -> f32 {
        self.font.as_scaled(PxScale::from(px)).height()
    }

    /// Draws `text` with the top of its line at (x, y), blending `colour` by each pixel's
    /// coverage; what falls outside the image is left out.
    pub fn draw(
        &self,
        image: &mut RgbaImage,
        x: f32,
        y: f32,
        px: f32,
        text: &str,
        colour: [u8; 3],
    ) {
        let scale = PxScale::from(px);
        let scaled = self.font.as_scaled(scale);
        let baseline = y + scaled.ascent();
        let mut caret = x;
        let mut previous: Option<GlyphId> = None;
        for c in text.chars() {
            let id = scaled.glyph_id(c);
            if let Some(p) = previous {
                caret += scaled.kern(p, id);
            }
            previous = Some(id);
            let glyph = id.with_scale_and_position(scale, point(caret, baseline));
            caret += scaled.h_advance(id);
            let Some(outline) = self.font.outline_glyph(glyph) else {
                continue; // a space
            };
            let bounds = outline.px_bounds();
            outline.draw(|gx, gy, coverage| {
                let (px, py) = (
                    bounds.min.x as i64 + gx as i64,
                    bounds.min.y as i64 + gy as i64,
                );
                if px < 0 || py < 0 || px >= image.width() as i64 || py >= image.height() as i64 {
                    return;
                }
                let pixel = image.get_pixel_mut(px as u32, py as u32);
                let c = coverage.clamp(0.0, 1.0);
                for (channel, ink) in pixel.0.iter_mut().zip(colour) {
                    *channel = (*channel as f32 * (1.0 - c) + ink as f32 * c).round() as u8;
                }
            });
        }
    }
}

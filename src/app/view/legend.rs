//! The false-colour view's legend: each band's colour and its stops, and the stripes that mark
//! a value past 1, in the viewport's bottom-left corner.

use egui::{Color32, Pos2, Rect, Stroke};

use crate::tone::FALSE_COLOUR_BANDS;

/// The legend over `rect`, brightest band at the top.
pub(super) fn false_colour_legend(ui: &egui::Ui, rect: Rect) {
    let font = egui::FontId::proportional(13.0);
    let row = 17.0;
    let swatch = egui::vec2(22.0, row - 3.0);
    let mut rows: Vec<(String, Option<Color32>)> =
        vec![("luminance in stops (EV) from 1.0".to_string(), None)];
    let bands = FALSE_COLOUR_BANDS.len();
    for i in (0..bands).rev() {
        let (from, [r, g, b]) = FALSE_COLOUR_BANDS[i];
        let text = match (i, FALSE_COLOUR_BANDS.get(i + 1)) {
            (0, Some((to, _))) => format!("below {}", signed(*to)),
            (_, Some((to, _))) => format!("{} to {}", signed(from), signed(*to)),
            (_, None) => format!("{} and up", signed(from)),
        };
        rows.push((text, Some(Color32::from_rgb(r, g, b))));
    }
    rows.push(("white stripes: a channel past 1".to_string(), None));
    let painter = ui.painter_at(rect);
    let galleys: Vec<_> = rows
        .iter()
        .map(|(text, _)| {
            painter.layout_no_wrap(text.clone(), font.clone(), Color32::from_gray(230))
        })
        .collect();
    let width = galleys.iter().map(|g| g.size().x).fold(0.0, f32::max) + swatch.x + 14.0;
    let height = row * rows.len() as f32 + 8.0;
    let area = Rect::from_min_size(
        rect.left_bottom() + egui::vec2(8.0, -8.0 - height),
        egui::vec2(width, height),
    );
    painter.rect_filled(area, 3.0, Color32::from_black_alpha(170));
    for (k, ((_, colour), galley)) in rows.iter().zip(galleys).enumerate() {
        let top = area.top() + 4.0 + k as f32 * row;
        let at = Pos2::new(area.left() + 4.0, top);
        let text_at = match colour {
            Some(c) => {
                painter.rect_filled(Rect::from_min_size(at, swatch), 2.0, *c);
                at + egui::vec2(swatch.x + 6.0, 0.0)
            }
            None => at,
        };
        painter.galley(text_at, galley, Color32::from_gray(230));
    }
    // The stripes, as the view draws them, beside the last line's text.
    let last = Rect::from_min_size(
        Pos2::new(area.right() - swatch.x - 4.0, area.bottom() - 4.0 - row),
        swatch,
    );
    let stripes = painter.with_clip_rect(last);
    stripes.rect_filled(last, 0.0, Color32::from_rgb(240, 120, 40));
    let mut x = last.left() - last.height();
    while x < last.right() {
        stripes.line_segment(
            [
                Pos2::new(x, last.bottom()),
                Pos2::new(x + last.height(), last.top()),
            ],
            Stroke::new(2.5, Color32::WHITE),
        );
        x += 8.0;
    }
}

/// A stop with its sign: "+2", "0", "−3".
fn signed(ev: f32) -> String {
    if ev > 0.0 {
        format!("+{ev}")
    } else if ev < 0.0 {
        format!("−{}", -ev)
    } else {
        "0".to_string()
    }
}

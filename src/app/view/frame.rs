//! The picture's frame over the view: what a capture of another shape takes of it.

use egui::{Color32, Rect, Stroke};

/// What a picture of `picture` pixels takes of the view on `rect`: the same vertical field of
/// view, so a narrower picture is the middle of the view (outlined, the sides dimmed) and a wider
/// one shows more at the sides than the view (said in the corner). Nothing when the shapes match.
pub(super) fn picture_frame(ui: &egui::Ui, rect: Rect, picture: [u32; 2]) {
    let aspect = picture[0].max(1) as f32 / picture[1].max(1) as f32;
    let width = rect.height() * aspect;
    if (width - rect.width()).abs() < 2.0 {
        return;
    }
    let painter = ui.painter_at(rect);
    let label = format!("picture {}x{}", picture[0], picture[1]);
    let font = egui::FontId::proportional(13.0);
    if width < rect.width() {
        let frame = Rect::from_center_size(rect.center(), egui::vec2(width, rect.height()));
        let dim = Color32::from_black_alpha(140);
        painter.rect_filled(Rect::from_min_max(rect.min, frame.left_bottom()), 0.0, dim);
        painter.rect_filled(Rect::from_min_max(frame.right_top(), rect.max), 0.0, dim);
        painter.rect_stroke(
            frame,
            0.0,
            Stroke::new(1.0, Color32::from_gray(220)),
            egui::StrokeKind::Inside,
        );
        painter.text(
            frame.left_bottom() + egui::vec2(6.0, -6.0),
            egui::Align2::LEFT_BOTTOM,
            label,
            font,
            Color32::from_gray(230),
        );
    } else {
        painter.text(
            rect.left_bottom() + egui::vec2(6.0, -6.0),
            egui::Align2::LEFT_BOTTOM,
            format!("{label}: wider than the view, it shows more at the sides"),
            font,
            Color32::from_gray(230),
        );
    }
}

//! What the view draws over the image for the lights: each light's marker, in view or at the
//! edge pointing the way, and which marker is under the pointer.

use egui::{Color32, Rect, Stroke};

use super::View;
use crate::app::navigation;
use crate::scene::Scene;

impl View {
    /// The light whose marker is within reach of `pos`, nearest first.
    pub(super) fn light_at(&self, scene: &Scene, rect: Rect, pos: egui::Pos2) -> Option<usize> {
        scene
            .lights
            .iter()
            .enumerate()
            .filter_map(|(i, light)| {
                let handle = navigation::light_handle(scene, light);
                let at = navigation::marker(scene, rect, handle)?.at();
                let distance = at.distance(pos);
                (distance < 14.0).then_some((distance, i))
            })
            .min_by(|a, b| a.0.total_cmp(&b.0))
            .map(|(_, i)| i)
    }

    /// One light's marker: a sun for a point light, a sun with its cone for a spot, an arrow
    /// for a directional light; hollow and grey when off, brighter when selected, and at the
    /// edge (pointing the way, still draggable) when out of view. Returns where the marker is
    /// and its label, to be placed once every marker is drawn.
    pub(super) fn light_overlay(
        &self,
        painter: &egui::Painter,
        scene: &Scene,
        rect: Rect,
        index: usize,
        light: &crate::scene::Light,
    ) -> Option<(egui::Pos2, Option<MarkerLabel>)> {
        use crate::scene::LightKind;
        let selected = index == self.selected_light;
        let colour = match (light.on, selected) {
            (false, _) => Color32::from_gray(150),
            (true, true) => Color32::from_rgb(255, 220, 80),
            (true, false) => Color32::from_rgb(230, 190, 120),
        };
        let width = if selected { 2.0 } else { 1.5 };
        let handle = navigation::light_handle(scene, light);
        let marker = navigation::marker(scene, rect, handle)?;
        let name = light.title(index);
        match marker {
            navigation::Marker::InView(at) => {
                let project = |p: glam::Vec3| navigation::project(scene, rect, p);
                let d = light.direction.normalize_or_zero();
                match light.kind {
                    LightKind::Directional => {
                        // The arrow from its tail (the handle) towards the target.
                        if let Some(head) = project(scene.camera.target) {
                            let shaft = head - at;
                            let tip = at + shaft * 0.6;
                            painter.line_segment([at, tip], Stroke::new(width + 0.5, colour));
                            if shaft.length() > 1.0 {
                                let back = -shaft.normalized() * 9.0;
                                let side = egui::vec2(-back.y, back.x) * 0.5;
                                painter.line_segment(
                                    [tip, tip + back + side],
                                    Stroke::new(width, colour),
                                );
                                painter.line_segment(
                                    [tip, tip + back - side],
                                    Stroke::new(width, colour),
                                );
                            }
                        }
                        painter.circle_stroke(at, 5.0, Stroke::new(width, colour));
                    }
                    LightKind::Point | LightKind::Spot => {
                        if light.kind == LightKind::Spot {
                            // The cone's axis and its outer edges, in the plane that faces the
                            // camera.
                            let reach = 1.5;
                            let view = (scene.camera.target - scene.camera.eye).normalize();
                            let side = d.cross(view).normalize_or_zero();
                            let (sin, cos) = light.outer_deg.to_radians().sin_cos();
                            let p = light.position;
                            for end in [
                                p + d * reach,
                                p + (d * cos + side * sin) * reach,
                                p + (d * cos - side * sin) * reach,
                            ] {
                                if let Some(end) = project(end) {
                                    painter.line_segment([at, end], Stroke::new(1.0, colour));
                                }
                            }
                        }
                        if light.on {
                            painter.circle(at, 6.0, colour, Stroke::new(1.0, Color32::BLACK));
                        } else {
                            painter.circle_stroke(at, 6.0, Stroke::new(width, colour));
                        }
                        for k in 0..8 {
                            let angle = k as f32 * std::f32::consts::FRAC_PI_4;
                            let dir = egui::vec2(angle.cos(), angle.sin());
                            painter.line_segment(
                                [at + dir * 9.0, at + dir * 13.0],
                                Stroke::new(width, colour),
                            );
                        }
                    }
                }
                // The selected light's name, when there are several to tell apart.
                let label = (selected && scene.lights.len() > 1).then(|| MarkerLabel {
                    text: name,
                    colour,
                    places: [(1.0, -1.0), (-1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)]
                        .map(|(x, y)| {
                            let align = egui::Align2([
                                if x > 0.0 {
                                    egui::Align::Min
                                } else {
                                    egui::Align::Max
                                },
                                if y > 0.0 {
                                    egui::Align::Min
                                } else {
                                    egui::Align::Max
                                },
                            ]);
                            (at + egui::vec2(x, y) * 14.0, align)
                        })
                        .to_vec(),
                });
                Some((at, label))
            }
            // Out of view (the course's light is behind the camera): a hollow marker at the
            // edge, pointing the way; dragging it brings the light into view.
            navigation::Marker::Edge { at, towards } => {
                painter.circle_stroke(at, 6.0, Stroke::new(width, colour));
                painter.line_segment(
                    [at + towards * 8.0, at + towards * 13.0],
                    Stroke::new(2.0, colour),
                );
                // Beside it, inwards; else above or below it.
                let inward = if towards.x > 0.0 { -1.0 } else { 1.0 };
                let side = if inward < 0.0 {
                    egui::Align::Max
                } else {
                    egui::Align::Min
                };
                let text = if scene.lights.len() > 1 {
                    format!("{name}: out of view, drag it in")
                } else {
                    "light out of view: drag it in".to_string()
                };
                let label = MarkerLabel {
                    text,
                    colour,
                    places: vec![
                        (
                            at - towards * 12.0,
                            egui::Align2([side, egui::Align::Center]),
                        ),
                        (
                            at + egui::vec2(inward * 8.0, -14.0),
                            egui::Align2([side, egui::Align::Max]),
                        ),
                        (
                            at + egui::vec2(inward * 8.0, 14.0),
                            egui::Align2([side, egui::Align::Min]),
                        ),
                    ],
                };
                Some((at, Some(label)))
            }
        }
    }
}

/// A marker's label, and where it may go (a point and how the label's box sits on it), best
/// first.
pub(super) struct MarkerLabel {
    text: String,
    colour: Color32,
    places: Vec<(egui::Pos2, egui::Align2)>,
}

/// How far from a marker's centre its drawing reaches (a sun's rays).
const MARKER_REACH: f32 = 13.0;

/// Draws the markers' labels (`marks`: each marker's centre and label), each in the first of
/// its places that stays in the pane and covers no other marker and no label placed before it,
/// and, of those, the one covering the least of the objects (`objects`: their boxes on
/// screen); on a dark backing, to read over anything. Returns each label's text and box.
pub(super) fn place_labels(
    painter: &egui::Painter,
    pane: Rect,
    marks: Vec<(egui::Pos2, Option<MarkerLabel>)>,
    objects: &[Rect],
) -> Vec<(String, Rect)> {
    let mut taken: Vec<Rect> = marks
        .iter()
        .map(|(at, _)| Rect::from_center_size(*at, egui::Vec2::splat(2.0 * MARKER_REACH)))
        .collect();
    let mut placed = Vec::new();
    for (own, (_, label)) in marks.into_iter().enumerate() {
        let Some(label) = label else { continue };
        let font = egui::FontId::proportional(12.0);
        let galley = painter.layout_no_wrap(label.text.clone(), font, label.colour);
        let size = galley.size() + egui::vec2(6.0, 2.0);
        let cost = |r: Rect| {
            let outside = if pane.contains_rect(r) { 0.0 } else { 100.0 };
            let covered = taken
                .iter()
                .enumerate()
                .filter(|&(i, t)| i != own && t.intersects(r))
                .count() as f32
                * 10.0;
            let hidden: f32 = objects
                .iter()
                .map(|o| {
                    let both = o.intersect(r);
                    if both.is_positive() {
                        both.area() / r.area()
                    } else {
                        0.0
                    }
                })
                .sum();
            outside + covered + hidden
        };
        let best = label
            .places
            .iter()
            .map(|&(at, align)| align.anchor_size(at, size))
            .min_by(|a, b| cost(*a).total_cmp(&cost(*b)))
            .unwrap_or(Rect::NOTHING);
        painter.rect_filled(best, 3.0, Color32::from_black_alpha(150));
        painter.galley(best.min + egui::vec2(3.0, 1.0), galley, label.colour);
        taken.push(best);
        placed.push((label.text, best));
    }
    placed
}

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
    /// edge (pointing the way, still draggable) when out of view.
    pub(super) fn light_overlay(
        &self,
        painter: &egui::Painter,
        scene: &Scene,
        rect: Rect,
        index: usize,
        light: &crate::scene::Light,
    ) {
        use crate::scene::LightKind;
        let selected = index == self.selected_light;
        let colour = match (light.on, selected) {
            (false, _) => Color32::from_gray(150),
            (true, true) => Color32::from_rgb(255, 220, 80),
            (true, false) => Color32::from_rgb(230, 190, 120),
        };
        let width = if selected { 2.0 } else { 1.5 };
        let handle = navigation::light_handle(scene, light);
        let Some(marker) = navigation::marker(scene, rect, handle) else {
            return;
        };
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
                if selected && scene.lights.len() > 1 {
                    painter.text(
                        at + egui::vec2(14.0, -14.0),
                        egui::Align2::LEFT_BOTTOM,
                        name,
                        egui::FontId::proportional(12.0),
                        colour,
                    );
                }
            }
            // Out of view (the course's light is behind the camera): a hollow marker at the
            // edge, pointing the way; dragging it brings the light into view.
            navigation::Marker::Edge { at, towards } => {
                painter.circle_stroke(at, 6.0, Stroke::new(width, colour));
                painter.line_segment(
                    [at + towards * 8.0, at + towards * 13.0],
                    Stroke::new(2.0, colour),
                );
                let align = if towards.x > 0.0 {
                    egui::Align2::RIGHT_CENTER
                } else {
                    egui::Align2::LEFT_CENTER
                };
                let label = if scene.lights.len() > 1 {
                    format!("{name} (out of view: drag to bring it in)")
                } else {
                    "light (out of view: drag to bring it in)".to_string()
                };
                painter.text(
                    at - towards * 12.0,
                    align,
                    label,
                    egui::FontId::proportional(12.0),
                    colour,
                );
            }
        }
    }
}

//! The viewport's side of the window: the panes laid out in whole pixels, one paint callback
//! each, their labels, navigation (orbit, pan, zoom, pick, drags) and the overlays drawn over
//! the image (light marker, selection outline).

use std::sync::{Arc, Mutex};

use egui::{Color32, PointerButton, Rect, Sense, Stroke};

use super::document::Document;
use super::{navigation, viewport};
use crate::mesh::Meshes;
use crate::scene::Scene;

/// What a drag in the viewport does, decided when it starts.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Drag {
    Orbit,
    Pan,
    /// The light of this pane (the scene's, unless the pane has its own position).
    MoveLight(usize),
    RotateObject(usize),
}

/// The pixel under the pointer, as the lobe plot marks it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Hover {
    pub pane: usize,
    /// Degrees from the mirror direction: R to V (Phong), N to H (Blinn-Phong).
    pub angle_deg: f32,
}

/// What the viewport draws with, from the window: whether there is a GPU, the meshes picking
/// casts rays on, and where render failures are reported.
pub struct Surroundings<'a> {
    pub has_gpu: bool,
    pub meshes: &'a Meshes,
    pub errors: &'a Arc<Mutex<Option<String>>>,
}

/// The view's state: what is selected, how the viewport is drawn and laid out in panes, and
/// what the pointer is doing. None of it is an edit of the document.
pub struct View {
    pub selected: Option<usize>,
    /// Whether the light's marker and the selection's outline are drawn over the image.
    pub show_markers: bool,
    pub msaa: u32,
    /// Where each pane was on screen last frame, in points (one rect unless comparing).
    pub pane_rects: Vec<Rect>,
    /// Where the viewport was on screen last frame, in points.
    pub viewport_rect: Option<Rect>,
    /// The viewport's size in physical pixels last frame.
    pub viewport_px: [u32; 2],
    /// The lit pixel under the pointer, if any.
    pub hover: Option<Hover>,
    drag: Option<Drag>,
}

impl Default for View {
    fn default() -> View {
        View {
            selected: None,
            show_markers: true,
            msaa: 4,
            pane_rects: Vec::new(),
            viewport_rect: None,
            viewport_px: [0, 0],
            hover: None,
            drag: None,
        }
    }
}

impl View {
    /// Keeps the selection on an object that exists.
    pub fn keep_selection_in(&mut self, scene: &Scene) {
        self.selected = self.selected.filter(|&i| i < scene.objects.len());
    }

    /// The viewport: panes, their images, labels and overlays, and navigation.
    pub fn ui(&mut self, ui: &mut egui::Ui, doc: &mut Document, with: &Surroundings<'_>) {
        let (rect, response) = ui.allocate_exact_size(ui.available_size(), Sense::click_and_drag());
        response.widget_info(|| egui::WidgetInfo::labeled(egui::Role::Image, true, "Viewport"));
        self.viewport_rect = Some(rect);
        let ppp = ui.ctx().pixels_per_point();
        let size = [
            (rect.width() * ppp).round() as u32,
            (rect.height() * ppp).round() as u32,
        ];
        self.viewport_px = size;
        // A minimised window or a collapsed viewport: nothing to draw.
        if size[0] == 0 || size[1] == 0 {
            self.pane_rects.clear();
            return;
        }
        if !with.has_gpu {
            ui.painter().text(
                rect.center(),
                egui::Align2::CENTER_CENTER,
                "No GPU: the viewport cannot draw",
                egui::FontId::proportional(16.0),
                Color32::LIGHT_RED,
            );
            return;
        }
        // Panes in whole physical pixels, split as a picture of them is.
        let panes: Vec<(Rect, [u32; 2])> = if doc.compare.on {
            doc.compare
                .boxes(size[0], size[1])
                .into_iter()
                .map(|[x, y, w, h]| {
                    let min = rect.min + egui::vec2(x as f32, y as f32) / ppp;
                    (
                        Rect::from_min_size(min, egui::vec2(w as f32, h as f32) / ppp),
                        [w, h],
                    )
                })
                .collect()
        } else {
            vec![(rect, size)]
        };
        self.pane_rects = panes.iter().map(|(r, _)| *r).collect();
        self.navigate(ui, doc, with.meshes, rect, &response);

        // Each pane's scene once a frame, after navigation has moved the camera.
        let scenes: Vec<Scene> = (0..panes.len()).map(|i| doc.pane_scene(i)).collect();
        let base_dir = doc.base_dir();
        // The images first: what is painted after them (markers, labels) shows over them.
        for (i, ((pane_rect, pane_size), scene)) in panes.into_iter().zip(&scenes).enumerate() {
            ui.painter().add(egui_wgpu::Callback::new_paint_callback(
                pane_rect,
                viewport::ViewportCallback {
                    pane: i,
                    scene: scene.clone(),
                    base_dir: base_dir.clone(),
                    size: pane_size,
                    msaa: self.msaa,
                    errors: with.errors.clone(),
                },
            ));
        }
        if self.show_markers {
            for (scene, pane_rect) in scenes.iter().zip(&self.pane_rects) {
                self.overlays(ui, scene, *pane_rect);
            }
        }
        if doc.compare.on {
            self.pane_labels(ui, &doc.compare);
        }
        self.hover = match response.hover_pos() {
            Some(p) if self.drag.is_none() => {
                let pane = self.pane_at(p);
                navigation::mirror_angle(with.meshes, &scenes[pane], self.pane_rects[pane], p)
                    .map(|angle_deg| Hover { pane, angle_deg })
            }
            _ => None,
        };
    }

    /// The pane under `pos` (the first when none is).
    fn pane_at(&self, pos: egui::Pos2) -> usize {
        self.pane_rects
            .iter()
            .position(|r| r.contains(pos))
            .unwrap_or(0)
    }

    /// Compare mode: each pane's name and values in its corner, in its colour, a key-coloured
    /// bar along its top and a dark line between panes.
    fn pane_labels(&self, ui: &mut egui::Ui, compare: &crate::compare::Compare) {
        for (i, (pane, rect)) in compare.panes.iter().zip(&self.pane_rects).enumerate() {
            let [r, g, b] = crate::compare::COLOURS[i];
            let colour = Color32::from_rgb(r, g, b);
            ui.painter().rect_stroke(
                *rect,
                0.0,
                Stroke::new(1.0, Color32::from_gray(20)),
                egui::StrokeKind::Inside,
            );
            ui.painter().line_segment(
                [rect.left_top(), rect.right_top()],
                Stroke::new(3.0, colour),
            );
            let label = egui::Label::new(
                egui::RichText::new(pane.label(i))
                    .color(colour)
                    .background_color(Color32::from_black_alpha(170))
                    .monospace(),
            )
            .selectable(false);
            // Top left, whatever the panel's layout.
            let at = Rect::from_min_max(rect.min + egui::vec2(6.0, 8.0), rect.max);
            ui.scope_builder(
                egui::UiBuilder::new()
                    .max_rect(at)
                    .layout(egui::Layout::top_down(egui::Align::Min)),
                |ui| ui.add(label),
            );
        }
    }

    /// Orbit, pan, zoom, select, Ctrl-drag to turn the selection, drag the light marker.
    fn navigate(
        &mut self,
        ui: &egui::Ui,
        doc: &mut Document,
        meshes: &Meshes,
        rect: Rect,
        response: &egui::Response,
    ) {
        let pointer = response.interact_pointer_pos().or(response.hover_pos());
        if response.drag_started() {
            // Decided where the button went down, not where the pointer is by now.
            let origin = ui.input(|i| i.pointer.press_origin()).or(pointer);
            let pane = origin.map_or(0, |p| self.pane_at(p));
            let pane_scene = doc.pane_scene(pane);
            let near_light = origin
                .zip(navigation::project(
                    &pane_scene,
                    self.pane_rects.get(pane).copied().unwrap_or(rect),
                    pane_scene.light.position,
                ))
                .is_some_and(|(p, l)| p.distance(l) < 14.0);
            let ctrl = ui.input(|i| i.modifiers.command);
            self.drag = Some(if response.dragged_by(PointerButton::Primary) {
                match self.selected {
                    Some(i) if ctrl => Drag::RotateObject(i),
                    _ if near_light => Drag::MoveLight(pane),
                    _ => Drag::Orbit,
                }
            } else {
                Drag::Pan
            });
        }
        if response.dragged() {
            let delta = response.drag_delta();
            match self.drag {
                Some(Drag::Orbit) => navigation::orbit(&mut doc.scene.camera, delta),
                Some(Drag::Pan) => {
                    let height = self.pane_rects.first().map_or(rect.height(), Rect::height);
                    navigation::pan(&mut doc.scene.camera, delta, height)
                }
                Some(Drag::MoveLight(pane)) => {
                    let pane_rect = self.pane_rects.get(pane).copied().unwrap_or(rect);
                    let pane_scene = doc.pane_scene(pane);
                    if let Some(p) =
                        pointer.and_then(|p| navigation::dragged_light(&pane_scene, pane_rect, p))
                    {
                        // A pane with a light of its own moves that one.
                        let on = doc.compare.on;
                        match doc.compare.panes.get_mut(pane) {
                            Some(own) if on && own.position.is_some() => own.position = Some(p),
                            _ => doc.scene.light.position = p,
                        }
                    }
                }
                Some(Drag::RotateObject(i)) => {
                    if let Some(object) = doc.scene.objects.get_mut(i) {
                        object.rotation_deg.y += delta.x * 0.5;
                        object.rotation_deg.x += delta.y * 0.5;
                    }
                }
                None => {}
            }
        }
        if response.drag_stopped() {
            self.drag = None;
        }
        if response.double_clicked() {
            doc.reset_view();
        } else if response.clicked()
            && let Some(p) = pointer
        {
            let pane = self.pane_at(p);
            let pane_rect = self.pane_rects.get(pane).copied().unwrap_or(rect);
            self.selected = navigation::pick(meshes, &doc.pane_scene(pane), pane_rect, p);
        }
        if response.hovered() {
            let scroll = ui.input(|i| i.smooth_scroll_delta.y);
            if scroll != 0.0 {
                navigation::zoom(&mut doc.scene.camera, scroll);
            }
        }
    }

    /// The light's marker and the selection's outline, drawn over the image.
    fn overlays(&self, ui: &egui::Ui, scene: &Scene, rect: Rect) {
        let painter = ui.painter_at(rect);
        if let Some(i) = self.selected.filter(|&i| i < scene.objects.len()) {
            let corners =
                navigation::bounding_box(scene, i).map(|c| navigation::project(scene, rect, c));
            let stroke = Stroke::new(1.5, Color32::from_rgb(80, 200, 255));
            for (a, b) in [
                (0, 1),
                (2, 3),
                (4, 5),
                (6, 7),
                (0, 2),
                (1, 3),
                (4, 6),
                (5, 7),
                (0, 4),
                (1, 5),
                (2, 6),
                (3, 7),
            ] {
                if let (Some(a), Some(b)) = (corners[a], corners[b]) {
                    painter.line_segment([a, b], stroke);
                }
            }
        }
        let colour = Color32::from_rgb(255, 220, 80);
        let inside = rect.shrink(14.0);
        match navigation::project(scene, rect, scene.light.position) {
            Some(light) if inside.contains(light) => {
                painter.circle(light, 6.0, colour, Stroke::new(1.0, Color32::BLACK));
                for k in 0..8 {
                    let angle = k as f32 * std::f32::consts::FRAC_PI_4;
                    let dir = egui::vec2(angle.cos(), angle.sin());
                    painter.line_segment(
                        [light + dir * 9.0, light + dir * 13.0],
                        Stroke::new(1.5, colour),
                    );
                }
            }
            // Out of view (the course's light is behind the camera): a hollow marker at the
            // edge, pointing the way.
            _ => {
                if let Some(dir) = navigation::offscreen_direction(scene, scene.light.position) {
                    let half = inside.size() / 2.0;
                    let reach =
                        (half.x / dir.x.abs().max(1e-6)).min(half.y / dir.y.abs().max(1e-6));
                    let at = inside.center() + dir * reach;
                    painter.circle_stroke(at, 6.0, Stroke::new(1.5, colour));
                    painter
                        .line_segment([at + dir * 8.0, at + dir * 13.0], Stroke::new(2.0, colour));
                    let align = if dir.x > 0.0 {
                        egui::Align2::RIGHT_CENTER
                    } else {
                        egui::Align2::LEFT_CENTER
                    };
                    painter.text(
                        at - dir * 12.0,
                        align,
                        "light (out of view)",
                        egui::FontId::proportional(12.0),
                        colour,
                    );
                }
            }
        }
    }
}

//! The viewport's side of the window: the panes laid out in whole pixels, one paint callback
//! each, their labels, navigation (orbit, pan, zoom, pick, drags) and the overlays drawn over
//! the image (light marker, selection outline).

use std::sync::{Arc, Mutex};

use egui::{Color32, PointerButton, Rect, Sense, Stroke};

mod frame;
mod legend;
mod markers;

use super::document::Document;
use super::{navigation, viewport};
use crate::compare;
use crate::mesh::Meshes;
use crate::scene::Scene;
use frame::picture_frame;

/// What a drag in the viewport does, decided when it starts.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Drag {
    Orbit,
    Pan,
    /// Light `light` as pane `pane` shows it (the first light of a pane with its own position
    /// moves the pane's).
    MoveLight {
        pane: usize,
        light: usize,
    },
    RotateObject(usize),
}

/// The pixel under the pointer, as the lobe plot marks it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Hover {
    pub pane: usize,
    /// The object under the pointer.
    pub object: usize,
    /// Degrees from N to H there, for Blinn-Phong.
    pub half_vector_deg: Option<f32>,
    /// Degrees from the mirror direction, R to V (the lobe plot's axis, for every mode).
    pub angle_deg: f32,
    /// Degrees from N to L, and from N to V (positive on the mirror's side): the physical
    /// view's incidence and outgoing angle.
    pub incidence_deg: f32,
    pub outgoing_deg: f32,
}

/// What the viewport draws with, from the window: whether there is a GPU, the meshes picking
/// casts rays on, and where render failures are reported.
pub struct Surroundings<'a> {
    pub has_gpu: bool,
    pub meshes: &'a Meshes,
    pub errors: &'a Arc<Mutex<Option<crate::render::RenderError>>>,
    /// The GPU time of the last viewport render measured, in seconds, if one was.
    pub render_seconds: Option<f64>,
    /// The window device's GPU cache: the inspector draws the GPU's pixels with it.
    pub cache: Option<&'a Arc<crate::render::GpuCache>>,
    /// A picture's size of its own, whose frame the view outlines (None: none asked for).
    pub picture_size: Option<[u32; 2]>,
}

/// The view's state: what is selected, how the viewport is drawn and laid out in panes, and
/// what the pointer is doing. None of it is an edit of the document.
pub struct View {
    pub selected: Option<usize>,
    /// The light the Lights panel shows, and the lobe plot and pointer readout follow.
    pub selected_light: usize,
    /// Whether the light's marker and the selection's outline are drawn over the image.
    pub show_markers: bool,
    pub msaa: u32,
    /// Adaptive quality: the setting, and the level each frame draws at.
    pub quality: super::quality::Governor,
    /// Whether the frame time and the quality in use show in the viewport's corner.
    pub show_frame_time: bool,
    /// egui's clock at the last frame, and the time from the one before (the overlay's).
    frame_clock: Option<(f64, f64)>,
    /// Whether the lobe plot's angle axis is fitted to the highlights.
    pub lobe_fit: bool,
    /// The lobe plot's view, its incidence (physical view) and log scale.
    pub lobe: crate::app::lobe::LobeSettings,
    /// The albedo plot's curves, integrated once per material and model, and what it shows.
    pub albedo: crate::app::albedo::AlbedoCache,
    pub albedo_shows: crate::app::albedo::AlbedoShows,
    /// Where each pane was on screen last frame, in points (one rect unless comparing), and
    /// its image's full size in physical pixels.
    pub pane_rects: Vec<Rect>,
    pub pane_sizes: Vec<[u32; 2]>,
    /// Pins, the inspector panel's values, the pointer's readout.
    pub inspector: super::inspector::Inspector,
    /// Where the viewport was on screen last frame, in points.
    pub viewport_rect: Option<Rect>,
    /// The viewport's size in physical pixels last frame.
    pub viewport_px: [u32; 2],
    /// The lit pixel under the pointer, if any.
    pub hover: Option<Hover>,
    /// The lights' marker labels drawn last frame: each one's text and box, in points.
    pub marker_labels: Vec<(String, Rect)>,
    drag: Option<Drag>,
    /// The selection before the last click: a double-click (reset view) puts it back, so its
    /// first click does not also select.
    selected_before_click: Option<usize>,
}

impl Default for View {
    fn default() -> View {
        View {
            selected: None,
            selected_light: 0,
            show_markers: true,
            msaa: 4,
            quality: Default::default(),
            show_frame_time: false,
            frame_clock: None,
            lobe_fit: false,
            lobe: Default::default(),
            albedo: Default::default(),
            albedo_shows: Default::default(),
            pane_rects: Vec::new(),
            pane_sizes: Vec::new(),
            inspector: Default::default(),
            viewport_rect: None,
            viewport_px: [0, 0],
            hover: None,
            marker_labels: Vec::new(),
            drag: None,
            selected_before_click: None,
        }
    }
}

impl View {
    /// The last frame's time and the quality it drew at, in the viewport's top right corner.
    fn frame_time_overlay(&self, ui: &egui::Ui, rect: Rect, level: super::quality::Level) {
        let frame_ms = self.frame_clock.map_or(0.0, |(_, dt)| dt * 1000.0);
        let text = format!("{frame_ms:.0} ms · {}", level.label());
        let pos = rect.right_top() + egui::vec2(-8.0, 8.0);
        let font = egui::FontId::monospace(13.0);
        let galley = ui
            .painter()
            .layout_no_wrap(text, font, Color32::from_gray(230));
        let area =
            Rect::from_min_size(pos - egui::vec2(galley.size().x, 0.0), galley.size()).expand(4.0);
        ui.painter()
            .rect_filled(area, 3.0, Color32::from_black_alpha(160));
        ui.painter()
            .galley(area.min + egui::vec2(4.0, 4.0), galley, Color32::WHITE);
    }

    /// Keeps the selection on an object that exists.
    pub fn keep_selection_in(&mut self, scene: &Scene) {
        self.selected = self.selected.filter(|&i| i < scene.objects.len());
        self.selected_light = self
            .selected_light
            .min(scene.lights.len().saturating_sub(1));
    }

    /// The light the pointer readout measures against: the selected one if it is on, else the
    /// first that is on.
    pub fn measured_light<'a>(&self, scene: &'a Scene) -> Option<&'a crate::scene::Light> {
        scene
            .lights
            .get(self.selected_light)
            .filter(|l| l.on)
            .or_else(|| scene.lights.iter().find(|l| l.on))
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
        self.pane_sizes = panes.iter().map(|(_, s)| *s).collect();
        // I held (not while typing in a field): inspect while held.
        self.inspector.held =
            ui.input(|i| i.key_down(egui::Key::I)) && !ui.ctx().egui_wants_keyboard_input();
        if self.inspector.active() && response.hovered() {
            ui.ctx().set_cursor_icon(egui::CursorIcon::Crosshair);
        }
        self.navigate(ui, doc, with.meshes, rect, &response);

        // Each pane's scene once a frame, after navigation has moved the camera.
        let scenes: Vec<Scene> = (0..panes.len()).map(|i| doc.pane_scene(i, size)).collect();
        let base_dir = doc.base_dir();
        // Cheaper while the scenes keep changing; full quality once they have been still.
        let now = ui.input(|i| i.time);
        let (level, settle) = self.quality.frame(now, &scenes, with.render_seconds);
        if let Some(settle) = settle {
            ui.ctx().request_repaint_after(settle);
        }
        let msaa = if level.reduce_msaa { 1 } else { self.msaa };
        self.frame_clock = Some((now, self.frame_clock.map_or(0.0, |(t, _)| now - t)));
        // The images first: what is painted after them (markers, labels) shows over them.
        for (i, ((pane_rect, pane_size), scene)) in panes.into_iter().zip(&scenes).enumerate() {
            ui.painter().add(egui_wgpu::Callback::new_paint_callback(
                pane_rect,
                viewport::ViewportCallback {
                    pane: i,
                    scene: scene.clone(),
                    base_dir: base_dir.clone(),
                    size: level.size(pane_size),
                    msaa,
                    reduced: level.scale < 1.0,
                    moving: level != super::quality::Level::FULL,
                    errors: with.errors.clone(),
                },
            ));
        }
        self.marker_labels.clear();
        if self.show_markers {
            for (scene, pane_rect) in scenes.iter().zip(&self.pane_rects) {
                let labels = self.overlays(ui, scene, with.meshes, &base_dir, *pane_rect);
                self.marker_labels.extend(labels);
            }
        }
        let pointer = response
            .hover_pos()
            .filter(|_| self.drag.is_none())
            .map(|p| (self.pane_at(p), p));
        // Nothing pinned and not inspecting: no inspector work in the frame.
        if self.inspector.active() || !self.inspector.pins.is_empty() {
            let inspected: Vec<(Scene, Rect, [u32; 2])> = scenes
                .iter()
                .zip(&self.pane_rects)
                .zip(&self.pane_sizes)
                .map(|((s, r), z)| (s.clone(), *r, *z))
                .collect();
            let changed = self.inspector.update(
                &inspected,
                with.meshes,
                &base_dir,
                with.cache,
                self.msaa,
                level == super::quality::Level::FULL,
                pointer,
                ui.ctx(),
            );
            if changed {
                ui.ctx().request_repaint();
            }
            for (pane, (scene, pane_rect, _)) in inspected.iter().enumerate() {
                let painter = ui.painter_at(*pane_rect);
                self.inspector
                    .arrows(scene, with.meshes, &base_dir, *pane_rect, pane);
                self.inspector.draw_arrows(&painter, pane);
                self.inspector.draw_pins(&painter, scene, *pane_rect, pane);
            }
        } else {
            self.inspector.rest();
        }
        if doc.compare.on {
            self.pane_labels(ui, &doc.compare);
        } else if let Some(picture) = with.picture_size {
            picture_frame(ui, rect, picture);
        }
        if let Some((_, p)) = pointer.filter(|_| self.inspector.active()) {
            self.inspector.draw_hover(&ui.painter_at(rect), p);
        }
        if self.show_frame_time {
            self.frame_time_overlay(ui, rect, level);
        }
        if scenes.iter().any(|s| s.false_colour) {
            legend::false_colour_legend(ui, rect);
        }
        self.hover = match response.hover_pos() {
            Some(p) if self.drag.is_none() => {
                let pane = self.pane_at(p);
                let scene = &scenes[pane];
                self.measured_light(scene).and_then(|light| {
                    navigation::mirror_angle(
                        with.meshes,
                        scene,
                        &base_dir,
                        light,
                        self.pane_rects[pane],
                        p,
                    )
                    .map(|m| Hover {
                        pane,
                        object: m.object,
                        half_vector_deg: m.half_vector_deg,
                        angle_deg: m.from_mirror_deg,
                        incidence_deg: m.incidence_deg,
                        outgoing_deg: m.outgoing_deg,
                    })
                })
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
            let pane_scene = doc.pane_scene(pane, self.viewport_px);
            let pane_rect = self.pane_rects.get(pane).copied().unwrap_or(rect);
            let near_light = origin.and_then(|p| self.light_at(&pane_scene, pane_rect, p));
            let ctrl = ui.input(|i| i.modifiers.command);
            self.drag = Some(if response.dragged_by(PointerButton::Primary) {
                match (self.selected, near_light) {
                    (Some(i), _) if ctrl => Drag::RotateObject(i),
                    (_, Some(light)) => {
                        self.selected_light = light;
                        Drag::MoveLight { pane, light }
                    }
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
                Some(Drag::MoveLight { pane, light }) => {
                    let pane_rect = self.pane_rects.get(pane).copied().unwrap_or(rect);
                    let pane_scene = doc.pane_scene(pane, self.viewport_px);
                    if let (Some(p), Some(mut moved)) =
                        (pointer, pane_scene.lights.get(light).cloned())
                    {
                        navigation::drag_light(&pane_scene, pane_rect, p, &mut moved);
                        // A pane with a position of its own for the first light moves that.
                        let on = doc.compare.on;
                        match doc.compare.panes.get_mut(pane) {
                            Some(own)
                                if on
                                    && light == 0
                                    && own.get::<glam::Vec3>(compare::LIGHT_POSITION).is_some() =>
                            {
                                own.set(compare::LIGHT_POSITION, Some(moved.position))
                            }
                            _ => {
                                if let Some(l) = doc.scene.lights.get_mut(light) {
                                    l.position = moved.position;
                                    l.direction = moved.direction;
                                }
                            }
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
            self.selected = self.selected_before_click;
        } else if response.clicked()
            && let Some(p) = pointer
        {
            let pane = self.pane_at(p);
            let pane_rect = self.pane_rects.get(pane).copied().unwrap_or(rect);
            let scene = doc.pane_scene(pane, self.viewport_px);
            if self.inspector.active() {
                let size = self.pane_sizes.get(pane).copied().unwrap_or([1, 1]);
                self.inspector
                    .pin(&scene, meshes, &doc.base_dir(), pane_rect, size, p);
            } else {
                self.selected_before_click = self.selected;
                self.selected = navigation::pick(meshes, &scene, &doc.base_dir(), pane_rect, p);
            }
        }
        if response.hovered() {
            let scroll = ui.input(|i| i.smooth_scroll_delta.y);
            if scroll != 0.0 {
                navigation::zoom(&mut doc.scene.camera, scroll);
            }
        }
    }

    /// The light's marker and the selection's outline, drawn over the image. The outline is
    /// hidden where an object is in front of it (a ray from the eye to points along each edge).
    fn overlays(
        &self,
        ui: &egui::Ui,
        scene: &Scene,
        meshes: &Meshes,
        base_dir: &std::path::Path,
        rect: Rect,
    ) -> Vec<(String, Rect)> {
        let painter = ui.painter_at(rect);
        // The models, found once a frame if the outline or a light's frustum needs them.
        let kept = std::cell::OnceCell::new();
        let models = || kept.get_or_init(|| meshes.of_scene(scene, base_dir, false));
        if let Some(i) = self.selected.filter(|&i| i < scene.objects.len()) {
            let corners = scene.objects[i].world_corners();
            let caster = crate::mesh::Caster::new(scene, models());
            let stroke = Stroke::new(1.5, Color32::from_rgb(80, 200, 255));
            const STEPS: usize = 16;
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
                let points: Vec<Option<egui::Pos2>> = (0..=STEPS)
                    .map(|k| {
                        let at = corners[a].lerp(corners[b], k as f32 / STEPS as f32);
                        caster
                            .visible_from(scene.camera.eye, at)
                            .then(|| navigation::project(scene, rect, at))
                            .flatten()
                    })
                    .collect();
                pieces(&painter, &points, stroke);
            }
        }
        // The selected light's shadow map: what it sees, as lines.
        if let Some(light) = scene
            .lights
            .get(self.selected_light)
            .filter(|l| l.on && l.shadows)
            && let Some(bounds) = crate::shadow::scene_bounds(scene, models())
        {
            let view = crate::shadow::LightView::new(light, bounds);
            let stroke = Stroke::new(1.0, Color32::from_rgba_unmultiplied(200, 150, 255, 180));
            for [a, b] in view.frustum_edges() {
                // In pieces, each drawn where both ends are in front of the eye.
                const STEPS: usize = 8;
                let points: Vec<Option<egui::Pos2>> = (0..=STEPS)
                    .map(|k| navigation::project(scene, rect, a.lerp(b, k as f32 / STEPS as f32)))
                    .collect();
                pieces(&painter, &points, stroke);
            }
        }
        let marks: Vec<_> = (scene.lights.iter().enumerate())
            .filter_map(|(i, light)| self.light_overlay(&painter, scene, rect, i, light))
            .collect();
        // The objects' boxes on screen, for the labels to keep off; one filling half the pane
        // or more is the ground or a backdrop, which a label hides nothing of.
        let objects: Vec<Rect> = (scene.objects.iter())
            .filter_map(|object| {
                let corners = object.world_corners();
                let on_screen: Option<Vec<egui::Pos2>> = (corners.iter())
                    .map(|&c| navigation::project(scene, rect, c))
                    .collect();
                let on_screen = on_screen?;
                Some(Rect::from_points(&on_screen))
            })
            .filter(|r| r.area() < rect.area() * 0.5)
            .collect();
        markers::place_labels(&painter, rect, marks, &objects)
    }
}

/// A line through `points` on screen, drawn between each two that are both shown (None: hidden
/// or behind the eye).
fn pieces(painter: &egui::Painter, points: &[Option<egui::Pos2>], stroke: Stroke) {
    for pair in points.windows(2) {
        if let [Some(p), Some(q)] = pair {
            painter.line_segment([*p, *q], stroke);
        }
    }
}

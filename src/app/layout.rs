//! The side panel (the document's panels, the energy audit, the lobe and albedo plots, the
//! Capture panel) and the status line.

use egui::Color32;

use super::albedo::{self, audited};
use super::file_request::FileRequest;
use super::panels::{self, PanelAction};
use super::{ERROR_SECONDS, Status, Workbench, lobe};

impl Workbench {
    pub(super) fn side_panel(&mut self, ui: &mut egui::Ui) {
        // A solid scrollbar that is always there: on a small screen the panel is taller than
        // the window, and a newcomer must see that it scrolls.
        ui.style_mut().spacing.scroll = egui::style::ScrollStyle::solid();
        egui::ScrollArea::vertical()
            .scroll_bar_visibility(egui::scroll_area::ScrollBarVisibility::AlwaysVisible)
            .show(ui, |ui| {
                let doc = &mut self.document;
                let per_pane = doc.compare.on;
                let section = |name| egui::CollapsingHeader::new(name).default_open(true);
                let lights = doc.scene.lights.len();
                let shown = section("Lights").show(ui, |ui| {
                    panels::lights_ui(ui, &mut doc.scene, &mut self.view.selected_light)
                });
                let at = shown
                    .body_returned
                    .unwrap_or(shown.header_response.rect.top());
                keep_buttons(
                    ui,
                    &mut self.keep_buttons_at[0],
                    at,
                    doc.scene.lights.len() > lights,
                );
                let shadow_map = &mut self.shadow_map;
                let gpu = self.gpu.as_ref();
                let selected_light = self.view.selected_light;
                // Folded at first: one line under Lights until a light is to cast shadows.
                egui::CollapsingHeader::new("Shadows")
                    .default_open(false)
                    .show(ui, |ui| {
                        let shown = panels::shadows_ui(ui, &mut doc.scene, selected_light);
                        if let Some(light) = shown.show_map_of {
                            let ctx = ui.ctx().clone();
                            let base_dir = doc.base_dir();
                            match shadow_map.texture(&ctx, gpu, &doc.scene, &base_dir, light) {
                                Some(texture) => {
                                    let size = texture.size_vec2();
                                    let width = ui.available_width().min(size.x.max(256.0));
                                    ui.add(
                                        egui::Image::new((texture.id(), size * (width / size.x)))
                                            .alt_text(
                                                "The light's shadow map: near dark, far light",
                                            ),
                                    );
                                }
                                None => {
                                    let why = shadow_map.message.as_deref().unwrap_or("Drawing…");
                                    ui.weak(why);
                                }
                            }
                        }
                    });
                let selected = self.view.selected;
                let compared = doc.compare.on.then_some(doc.compare.object);
                let viewport_px = self.view.viewport_px;
                let albedo_cache = &mut self.view.albedo;
                let mut action = section("Material")
                    .show(ui, |ui| {
                        let action = panels::material_ui(ui, &mut doc.scene, selected, compared);
                        // The energy audit of what is shown: the pane (or scene) that reflects
                        // the most. Three lines are kept for it, whatever it says, so that
                        // nothing below moves when panes come and go.
                        let space = doc.scene.color_space;
                        let worst = audited(doc, selected, viewport_px)
                            .into_iter()
                            .filter_map(|shown| {
                                let (over, total, line) = albedo::audit(
                                    albedo_cache,
                                    shown.model,
                                    &shown.materials,
                                    space,
                                )?;
                                Some((over, total, format!("{}{line}", shown.key)))
                            })
                            .max_by(|a, b| a.1.total_cmp(&b.1));
                        let line = ui.text_style_height(&egui::TextStyle::Body)
                            + ui.spacing().item_spacing.y;
                        ui.allocate_ui(egui::vec2(ui.available_width(), 3.0 * line), |ui| {
                            ui.set_min_height(3.0 * line);
                            match worst {
                                Some((true, _, text)) => {
                                    ui.colored_label(ui.visuals().warn_fg_color, text);
                                }
                                Some((false, _, text)) => {
                                    ui.weak(text);
                                }
                                None => {
                                    ui.weak("No highlight in this mode: nothing to audit");
                                }
                            }
                        });
                        action
                    })
                    .body_returned
                    .flatten();
                section("Shading").show(ui, |ui| {
                    panels::shading_ui(ui, &mut doc.scene, &mut self.view.msaa, per_pane);
                    panels::viewport_quality_ui(
                        ui,
                        &mut self.view.quality.setting,
                        &mut self.view.show_frame_time,
                    );
                });
                // Compare above the lobe plot: the plot's readout grows with the panes, and
                // nothing above a control may move when it is used.
                section("Compare").show(ui, |ui| {
                    panels::compare_ui(ui, &mut doc.compare, &doc.scene, selected)
                });
                section("Specular lobe").show(ui, |ui| {
                    let curves = lobe::curves(&doc.scene, &doc.compare, self.view.selected, |i| {
                        doc.pane_scene(i, viewport_px)
                    });
                    let hover = self.view.hover.and_then(|h| {
                        let scene = doc.pane_scene(h.pane, self.view.viewport_px);
                        Some(lobe::Pointed {
                            curve: h.pane,
                            from_mirror_deg: h.angle_deg,
                            half_vector_deg: h.half_vector_deg,
                            incidence_deg: h.incidence_deg,
                            outgoing_deg: h.outgoing_deg,
                            shininess: scene.objects.get(h.object)?.material.shininess,
                        })
                    });
                    lobe::lobe_ui(
                        ui,
                        &curves,
                        hover,
                        &mut self.view.lobe_fit,
                        &mut self.view.lobe,
                    );
                });
                section("Albedo").show(ui, |ui| {
                    let shown = audited(doc, selected, viewport_px);
                    let in_use: Vec<_> = shown.iter().map(|s| s.model).collect();
                    // The selected object's material (as the first pane has it), or the
                    // first object's.
                    let Some((of, material)) = shown
                        .first()
                        .and_then(|s| s.materials.first().cloned())
                        .or_else(|| {
                            let o = doc.scene.objects.first()?;
                            Some((format!("{} 1", o.shape.kind().label()), o.material.clone()))
                        })
                    else {
                        ui.weak("No object: add one in Objects");
                        return;
                    };
                    albedo::albedo_ui(
                        ui,
                        &mut self.view.albedo,
                        &material,
                        &of,
                        doc.scene.color_space,
                        &in_use,
                        &mut self.view.albedo_shows,
                    );
                });
                let [w, h] = self.view.viewport_px.map(|s| s.max(1) as f32);
                let count = doc.scene.objects.len();
                let objects = section("Objects").show(ui, |ui| {
                    panels::objects_ui(ui, &mut doc.scene, selected, w / h)
                });
                // A folded panel keeps nothing in place: its header stands for its buttons.
                let (objects_action, objects_at) = objects
                    .body_returned
                    .unwrap_or((None, objects.header_response.rect.top()));
                let grew = doc.scene.objects.len() > count;
                keep_buttons(ui, &mut self.keep_buttons_at[1], objects_at, grew);
                if let Some(a) = objects_action {
                    action = Some(a);
                }
                let viewport_px = self.view.viewport_px;
                let request = section("Capture")
                    .show(ui, |ui| self.gallery.capture_ui(ui, viewport_px))
                    .body_returned
                    .flatten();
                egui::CollapsingHeader::new("Camera")
                    .default_open(false)
                    .show(ui, |ui| panels::camera_ui(ui, &mut self.document.scene));
                match action {
                    Some(PanelAction::Select(i)) => {
                        self.view.selected = (i < self.document.scene.objects.len()).then_some(i)
                    }
                    Some(PanelAction::LoadRelief { object, bump }) => {
                        self.ask_for_file(FileRequest::LoadRelief { object, bump })
                    }
                    Some(PanelAction::LoadTexture(i)) => {
                        self.ask_for_file(FileRequest::LoadTexture { object: i })
                    }
                    Some(PanelAction::AddMesh) => self.ask_for_file(FileRequest::AddMesh),
                    Some(PanelAction::Removed(name)) => {
                        self.view.selected = None;
                        self.report(Ok(format!("Removed {name}: Ctrl+Z brings it back")));
                    }
                    None => {}
                }
                if let Some(request) = request {
                    self.gallery_request(request);
                }
            });
    }

    pub(super) fn status_line(&mut self, ui: &mut egui::Ui) {
        let failed = self
            .gpu_errors
            .lock()
            .unwrap_or_else(|p| p.into_inner())
            .take();
        if let Some(e) = failed {
            self.report(Err(e.to_string()));
        }
        // The browser's WebGPU says its errors after the page has gone on (`render::say_late`).
        for e in crate::render::late_errors() {
            self.report(Err(format!("the GPU failed: {e}")));
        }
        // An error shown long enough goes with the next frame: it is not about what is done now.
        let now = ui.input(|i| i.time);
        if self.status.as_ref().is_some_and(|s| s.is_error)
            && now - self.status_since > ERROR_SECONDS
        {
            self.status = None;
        }
        let mut stop = false;
        ui.horizontal(|ui| {
            if let Some(load) = &self.mesh_load {
                ui.add(
                    egui::ProgressBar::new(load.progress())
                        .desired_width(160.0)
                        .text(format!("Reading {}", load.name())),
                );
            }
            // Reading meshes can take a while: the user may change their mind. The reading
            // thread ends on its own (each mesh's cost is bounded); what it reads is dropped.
            if (self.mesh_load.is_some() || self.opening.is_some())
                && ui
                    .button("Cancel")
                    .on_hover_text("Stop opening it: the current scene stays")
                    .clicked()
            {
                stop = true;
            }
            match &self.status {
                Some(Status { text, is_error: true }) => ui.colored_label(Color32::from_rgb(255, 110, 100), format!("Error: {text}")),
                Some(Status { text, .. }) => ui.label(text.as_str()),
                None if self.view.inspector.active() => ui.weak("Inspecting: click a pixel to pin it (up to 4; a fifth replaces the oldest) · drag: orbit · × in the Inspector removes a pin"),
                None => ui.weak("Left drag: orbit · right drag: pan · wheel: zoom · click: select · Ctrl-drag: turn it · drag a light's marker (at the edge when out of view): move the light"),
            };
            ui.with_layout(egui::Layout::right_to_left(egui::Align::Center), |ui| {
                let name = self.document.path.as_deref().map_or("course scene".to_string(), |p| p.display().to_string());
                ui.weak(name);
            });
        });
        if stop {
            let what = match (self.opening.take(), self.mesh_load.take()) {
                (Some(opening), _) => opening.path.display().to_string(),
                (None, Some(load)) => load.name().to_string(),
                (None, None) => return,
            };
            self.forget_history_when_open = false;
            self.report(Ok(format!(
                "Stopped opening {what}; the scene is as it was"
            )));
        }
    }
}

/// Keeps a list's add buttons, at `at` this frame, where they were when an item was added
/// (`grew`): what opens above them in the next frames (the new row, its fields, a new object's
/// material) scrolls the panels instead of moving them, so the pointer stays on the button it
/// pressed. `kept`: where they were, and for how many frames more to watch.
fn keep_buttons(ui: &mut egui::Ui, kept: &mut Option<(f32, u32)>, at: f32, grew: bool) {
    match kept.take() {
        Some((was, _)) if (at - was).abs() > 0.5 => {
            ui.scroll_with_delta(egui::vec2(0.0, was - at));
            ui.ctx().request_repaint();
        }
        Some((was, frames)) if frames > 0 => *kept = Some((was, frames - 1)),
        _ => {}
    }
    if grew {
        *kept = Some((at, 3));
        ui.ctx().request_repaint();
    }
}

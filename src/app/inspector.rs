//! The pixel inspector in the window: **Inspect** (toolbar, or hold I) turns a click on the
//! viewport into a pin on the surface point under it (up to four, numbered); the Inspector
//! panel takes each pinned pixel apart in the formula's terms ([`crate::inspect`]), side by
//! side, and for every pane in compare mode; the pointer shows a short readout; the vectors
//! are drawn as arrows from the surface point, hidden where an object is in front of them
//! unless "through objects" is on.

use std::path::Path;
use std::sync::Arc;

use egui::{Color32, Pos2, Rect, Stroke};
use glam::Vec3;

mod panel;
mod rows;

use super::navigation;
use crate::inspect::{self, Inspection, SurfaceSource};
use crate::mesh::{Meshes, Model};
use crate::render::{GpuCache, Renderer};
use crate::scene::Scene;
use rows::rgb;
pub use rows::rows;

/// Pins at once: more columns than this do not fit side by side.
pub const MAX_PINS: usize = 4;

/// A pinned surface point: it stays on the surface as the camera moves; the pixel inspected is
/// where it shows now.
#[derive(Clone, Debug, PartialEq)]
pub struct Pin {
    /// 1 to 4, as the arrows' labels and the panel's columns say.
    pub number: usize,
    pub point: Vec3,
}

/// One pin as one pane shows it.
#[derive(Clone, Debug)]
pub struct PinView {
    pub pin: usize,
    pub pane: usize,
    /// The pixel of the pane's image it is at, if in view.
    pub pixel: Option<[u32; 2]>,
    /// None where the point is out of view or the pixel shows the background.
    pub inspection: Option<Inspection>,
    /// What it was worked out for (with the scene shader's generation): a change of any of
    /// these works it out again.
    key: Option<ViewKey>,
    /// Whether the GPU's pixel and surface sample are in (they are read once the view is
    /// still: a frame drawn while moving is not the full-quality image).
    gpu_read: bool,
}

#[derive(Default)]
pub struct Inspector {
    /// The toolbar's toggle.
    pub on: bool,
    /// I held down: on while held.
    pub held: bool,
    pub pins: Vec<Pin>,
    /// Arrows drawn where objects hide them too (fainter).
    pub through_objects: bool,
    /// Each pin in each pane, pins first.
    pub views: Vec<PinView>,
    /// The pointer's readout: the pixel under it.
    pub hover: Option<Inspection>,
    hover_key: Option<(Scene, [u32; 2], [u32; 2])>,
    /// Draws the GPU's pixels for the panel: a view of the window's GPU cache (away in
    /// `reading` while a pixel is being read).
    renderer: Option<Renderer>,
    /// The GPU's pixel being read (one at a time), for the pin and pane named and what it was
    /// read for (the view's key).
    reading: Option<Reading>,
    /// Each pane's arrows as last drawn, and what they were made for (casting their points'
    /// visibility is not redone for a frame that changes nothing).
    pub drawn: Vec<(usize, Vec<Arrow>)>,
    drawn_for: Vec<(Scene, Rect, Vec<Option<Vec3>>)>,
}

/// What a view's values were made for: the scene, the image's size, the pixel and the shader's
/// generation.
type ViewKey = (Scene, [u32; 2], [u32; 2], u64);

/// The GPU's values of a pin's pixel as they are read ([`crate::guard::Soon`]: at once but on
/// the browser's WebGPU), the renderer coming back with them.
struct Reading {
    pin: usize,
    pane: usize,
    key: ViewKey,
    soon: crate::guard::Soon<(Renderer, GpuInspection)>,
}

type GpuInspection = Result<(Option<Inspection>, [u8; 4]), crate::render::RenderError>;

/// The GPU's values of `view`'s pixel, read.
fn take_up(view: &mut PinView, read: GpuInspection) {
    view.gpu_read = true;
    match read {
        Ok((inspection, _)) => view.inspection = inspection,
        Err(e) => log::warn!("inspector: the GPU's pixel: {e}"),
    }
}

/// One arrow from a pinned surface point, as drawn.
#[derive(Clone, Debug, PartialEq)]
pub struct Arrow {
    pub label: String,
    pub color: Color32,
    /// Screen points along it, each with whether it can be seen (no object in front).
    pub points: Vec<(Pos2, bool)>,
}

/// The pixel of an image of `size` pixels drawn on `rect` where `world` shows, if in view.
fn pixel_of(scene: &Scene, rect: Rect, size: [u32; 2], world: Vec3) -> Option<[u32; 2]> {
    let p = navigation::project(scene, rect, world)?;
    let x = ((p.x - rect.left()) / rect.width() * size[0] as f32).floor();
    let y = ((p.y - rect.top()) / rect.height() * size[1] as f32).floor();
    let inside = (0.0..size[0] as f32).contains(&x) && (0.0..size[1] as f32).contains(&y);
    inside.then_some([x as u32, y as u32])
}

/// The pixel of an image of `size` pixels on `rect` under `pos`.
fn pixel_at(rect: Rect, size: [u32; 2], pos: Pos2) -> [u32; 2] {
    let x = (pos.x - rect.left()) / rect.width() * size[0] as f32;
    let y = (pos.y - rect.top()) / rect.height() * size[1] as f32;
    [
        (x.max(0.0) as u32).min(size[0] - 1),
        (y.max(0.0) as u32).min(size[1] - 1),
    ]
}

impl Inspector {
    /// Whether clicks pin and the pointer shows the readout.
    pub fn active(&self) -> bool {
        self.on || self.held
    }

    /// Pins the surface point under `pos` of a pane showing `scene` on `rect` (the oldest pin
    /// makes room for a fifth). False where no object is.
    pub fn pin(
        &mut self,
        scene: &Scene,
        meshes: &Meshes,
        base_dir: &Path,
        rect: Rect,
        size: [u32; 2],
        pos: Pos2,
    ) -> bool {
        let pixel = pixel_at(rect, size, pos);
        let models = meshes.of_scene(scene, base_dir, false);
        let centre = [pixel[0] as f64 + 0.5, pixel[1] as f64 + 0.5];
        let (origin, dir) = inspect::pixel_ray(scene, size, centre);
        let Some(hit) = crate::mesh::Caster::new(scene, &models).cast(origin, dir) else {
            return false;
        };
        let point = (origin + hit.distance * dir).as_vec3();
        let number = if self.pins.len() >= MAX_PINS {
            self.pins.remove(0).number
        } else {
            (1..=MAX_PINS)
                .find(|n| self.pins.iter().all(|p| p.number != *n))
                .unwrap_or(1)
        };
        self.pins.push(Pin { number, point });
        true
    }

    /// Not inspecting and nothing pinned: the pointer's readout goes.
    pub fn rest(&mut self) {
        self.hover = None;
        self.hover_key = None;
    }

    pub fn remove(&mut self, number: usize) {
        self.pins.retain(|p| p.number != number);
        self.views.retain(|v| v.pin != number);
    }

    pub fn clear(&mut self) {
        self.pins.clear();
        self.views.clear();
    }

    /// Works out what changed since the last frame: each pin in each pane (`panes`: scene,
    /// rect, image size) and the pointer's pixel. The GPU's pixels are read only when `still`
    /// (the viewport shows its full-quality image), through `cache`. True when a pin's values
    /// changed (the panel, drawn before the viewport, then needs another frame). `wake` draws
    /// a frame when a pixel read meanwhile comes in ([`crate::guard::Soon`]).
    #[allow(clippy::too_many_arguments)]
    pub fn update(
        &mut self,
        panes: &[(Scene, Rect, [u32; 2])],
        meshes: &Meshes,
        base_dir: &Path,
        cache: Option<&Arc<GpuCache>>,
        msaa: u32,
        still: bool,
        pointer: Option<(usize, Pos2)>,
        wake: &egui::Context,
    ) -> bool {
        let mut changed = self.views.len() != self.pins.len() * panes.len();
        let custom = cache.is_some_and(|c| c.has_custom_shader());
        let models: Vec<Vec<Option<Arc<Model>>>> = panes
            .iter()
            .map(|(scene, _, _)| meshes.of_scene(scene, base_dir, false))
            .collect();
        // A pixel read since the last frame: its renderer comes back, and its values are its
        // view's if the view still shows what they were read for (else it is read again).
        if let Some((renderer, read)) = self.reading.as_mut().and_then(|r| r.soon.take()) {
            let reading = self.reading.take().expect("looked at above");
            self.renderer = Some(renderer);
            if let Some(view) = self.views.iter_mut().find(|v| {
                v.pin == reading.pin
                    && v.pane == reading.pane
                    && v.key.as_ref() == Some(&reading.key)
            }) {
                take_up(view, read);
                changed = true;
            }
        }
        let mut views = Vec::new();
        for pin in &self.pins {
            for (pane, (scene, rect, size)) in panes.iter().enumerate() {
                let mut view = self
                    .views
                    .iter()
                    .position(|v| v.pin == pin.number && v.pane == pane)
                    .map(|i| self.views.swap_remove(i))
                    .unwrap_or(PinView {
                        pin: pin.number,
                        pane,
                        pixel: None,
                        inspection: None,
                        key: None,
                        gpu_read: false,
                    });
                view.pixel = pixel_of(scene, *rect, *size, pin.point);
                let generation = cache.map_or(0, |c| c.shader_generation());
                let key = view.pixel.map(|p| (scene.clone(), *size, p, generation));
                if key != view.key {
                    changed = true;
                    view.inspection = view.pixel.and_then(|pixel| {
                        inspect::inspect(scene, &models[pane], base_dir, *size, pixel, None)
                            .map(|i| i.drawn_by_custom_shader(custom))
                    });
                    view.key = key;
                    view.gpu_read = false;
                }
                if still && !view.gpu_read && self.reading.is_none() {
                    match (cache, view.pixel, view.key.clone()) {
                        (Some(cache), Some(pixel), Some(key)) => {
                            let mut renderer =
                                self.renderer.take().unwrap_or_else(|| Renderer::on(cache));
                            // A mesh file still being read is not read here, on the UI thread:
                            // the pixel is read in a frame after it has come in.
                            if renderer.ready(scene, base_dir) {
                                let (scene, base_dir, size) =
                                    (scene.clone(), base_dir.to_path_buf(), *size);
                                let wake = wake.clone();
                                let work = async move {
                                    let read = inspect::inspect_on_gpu(
                                        &mut renderer,
                                        &scene,
                                        &base_dir,
                                        size,
                                        msaa,
                                        pixel,
                                    )
                                    .await;
                                    (renderer, read)
                                };
                                let mut soon =
                                    crate::guard::Soon::start(work, move || wake.request_repaint());
                                changed = true;
                                match soon.take() {
                                    Some((renderer, read)) => {
                                        self.renderer = Some(renderer);
                                        take_up(&mut view, read);
                                    }
                                    None => {
                                        self.reading = Some(Reading {
                                            pin: pin.number,
                                            pane,
                                            key,
                                            soon,
                                        })
                                    }
                                }
                            } else {
                                self.renderer = Some(renderer);
                            }
                        }
                        _ => view.gpu_read = true,
                    }
                }
                views.push(view);
            }
        }
        self.views = views;
        let hovered = pointer.filter(|_| self.active()).and_then(|(pane, pos)| {
            let (scene, rect, size) = panes.get(pane)?;
            Some((pane, scene, pixel_at(*rect, *size, pos), *size))
        });
        match hovered {
            Some((pane, scene, pixel, size)) => {
                let key = Some((scene.clone(), size, pixel));
                if key != self.hover_key {
                    self.hover =
                        inspect::inspect(scene, &models[pane], base_dir, size, pixel, None);
                    self.hover_key = key;
                }
            }
            None => {
                self.hover = None;
                self.hover_key = None;
            }
        }
        changed
    }

    /// The arrows of every pin in pane `pane` (showing `scene` on `rect`), kept in `drawn`;
    /// worked out again only when the scene, the pane or a pin's point changed.
    pub fn arrows(
        &mut self,
        scene: &Scene,
        meshes: &Meshes,
        base_dir: &Path,
        rect: Rect,
        pane: usize,
    ) -> &[Arrow] {
        let points: Vec<Option<Vec3>> = self
            .views
            .iter()
            .filter(|v| v.pane == pane)
            .map(|v| v.inspection.as_ref().map(|i| i.position))
            .collect();
        let key = (scene.clone(), rect, points);
        while self.drawn.len() <= pane {
            self.drawn.push((self.drawn.len(), Vec::new()));
        }
        while self.drawn_for.len() <= pane {
            self.drawn_for
                .push((Scene::default(), Rect::NOTHING, vec![None]));
        }
        if self.drawn_for[pane] != key {
            self.drawn[pane].1 = self.make_arrows(scene, meshes, base_dir, rect, pane);
            self.drawn_for[pane] = key;
        }
        &self.drawn[pane].1
    }

    fn make_arrows(
        &self,
        scene: &Scene,
        meshes: &Meshes,
        base_dir: &Path,
        rect: Rect,
        pane: usize,
    ) -> Vec<Arrow> {
        let models = meshes.of_scene(scene, base_dir, false);
        let caster = crate::mesh::Caster::new(scene, &models);
        let eye = scene.camera.eye;
        let mut arrows = Vec::new();
        for view in self.views.iter().filter(|v| v.pane == pane) {
            let Some(i) = &view.inspection else { continue };
            let p = i.position;
            // A tenth of the way to the eye: the same size on screen wherever the pin is.
            let length = 0.15 * eye.distance(p);
            let n = view.pin;
            let mut add = |label: String, color: Color32, dir: Vec3| {
                let points = (0..=12)
                    .filter_map(|k| {
                        let at = p + dir * (length * k as f32 / 12.0);
                        let seen = caster.visible_from(eye, at);
                        navigation::project(scene, rect, at).map(|s| (s, seen))
                    })
                    .collect();
                arrows.push(Arrow {
                    label,
                    color,
                    points,
                });
            };
            add(format!("N{n}"), Color32::WHITE, i.normal);
            // The relief map's frame: the surface's own N beside the bent one, T and B.
            if i.relief.is_some() {
                add(format!("Ns{n}"), Color32::GRAY, i.surface_normal);
            }
            if let (Some(t), Some(b), Some(_)) = (i.tangent, i.bitangent, &i.relief) {
                add(format!("T{n}"), Color32::from_rgb(240, 110, 110), t);
                add(format!("B{n}"), Color32::from_rgb(110, 150, 250), b);
            }
            add(format!("V{n}"), Color32::from_rgb(120, 220, 120), i.view);
            for light in &i.lights {
                // Shown as the image shows colours: stored (sRGB-encoded in linear).
                let stored = crate::shading::to_stored(light.color, i.color_space);
                let [r, g, b] = stored.to_array().map(|c| (c * 255.0).round() as u8);
                let color = Color32::from_rgb(r.max(60), g.max(60), b.max(60));
                let tag = if i.lights.len() > 1 {
                    format!("{}", light.light + 1)
                } else {
                    String::new()
                };
                add(format!("L{tag}"), color, light.l);
                add(
                    format!("{}{tag}", light.mirror_name),
                    color.gamma_multiply(0.7),
                    light.mirror,
                );
            }
        }
        arrows
    }

    /// Draws pane `pane`'s arrows, as [`Inspector::arrows`] made them.
    pub fn draw_arrows(&self, painter: &egui::Painter, pane: usize) {
        let Some((_, arrows)) = self.drawn.get(pane) else {
            return;
        };
        for arrow in arrows {
            for pair in arrow.points.windows(2) {
                let [(a, seen_a), (b, seen_b)] = [pair[0], pair[1]];
                let seen = seen_a && seen_b;
                if !seen && !self.through_objects {
                    continue;
                }
                let color = if seen {
                    arrow.color
                } else {
                    arrow.color.gamma_multiply(0.35)
                };
                painter.line_segment([a, b], Stroke::new(2.0, color));
            }
            let (Some(&(tip, seen)), Some(&(before, _))) =
                (arrow.points.last(), arrow.points.iter().rev().nth(2))
            else {
                continue;
            };
            if !seen && !self.through_objects {
                continue;
            }
            let back = (before - tip).normalized() * 8.0;
            let side = egui::vec2(-back.y, back.x) * 0.5;
            painter.add(egui::Shape::convex_polygon(
                vec![tip, tip + back + side, tip + back - side],
                arrow.color,
                Stroke::NONE,
            ));
            painter.text(
                tip + (tip - before).normalized() * 9.0,
                egui::Align2::CENTER_CENTER,
                &arrow.label,
                egui::FontId::monospace(12.0),
                arrow.color,
            );
        }
    }

    /// Each pin's number where its point shows in pane `pane`.
    pub fn draw_pins(&self, painter: &egui::Painter, scene: &Scene, rect: Rect, pane: usize) {
        for view in self.views.iter().filter(|v| v.pane == pane) {
            let Some(pin) = self.pins.iter().find(|p| p.number == view.pin) else {
                continue;
            };
            if let Some(at) = navigation::project(scene, rect, pin.point) {
                painter.circle(
                    at,
                    7.0,
                    Color32::from_black_alpha(200),
                    Stroke::new(1.5, Color32::WHITE),
                );
                painter.text(
                    at,
                    egui::Align2::CENTER_CENTER,
                    pin.number.to_string(),
                    egui::FontId::monospace(10.0),
                    Color32::WHITE,
                );
            }
        }
    }

    /// The pointer's readout beside it: N·L and R·V (or N·H) of each light, the three terms.
    pub fn draw_hover(&self, painter: &egui::Painter, pos: Pos2) {
        let Some(i) = &self.hover else { return };
        let mut text = String::new();
        for light in &i.lights {
            let cosine = if light.mirror_name == "H" {
                "N·H"
            } else {
                "R·V"
            };
            text += &format!(
                "L{}  N·L {:+.3}  {cosine} {:+.3}\n",
                light.light + 1,
                light.n_dot_l,
                light.cosine
            );
        }
        let c = if i.surface_source == SurfaceSource::Unknown {
            " (×C: texture)"
        } else {
            ""
        };
        text += &format!(
            "ambient  {}{c}\ndiffuse  {}{c}\nspecular {}",
            rgb(i.ambient),
            rgb(i.diffuse),
            rgb(i.specular)
        );
        let galley =
            painter.layout_no_wrap(text, egui::FontId::monospace(11.0), Color32::from_gray(235));
        let at = pos + egui::vec2(16.0, 16.0);
        let area = Rect::from_min_size(at, galley.size()).expand(4.0);
        painter.rect_filled(area, 3.0, Color32::from_black_alpha(190));
        painter.galley(at, galley, Color32::WHITE);
    }
}

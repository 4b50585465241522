//! Compare mode: the same scene, camera and lights in 2 to 4 panes, each with its own specular
//! exponent and shading mode (and, if wanted, its own material preset or reflectances, and its
//! own colours or position for the first light). The window shows the panes side by side or
//! 2×2; a picture of them is one image with each pane labelled.

use glam::Vec3;
use image::RgbaImage;
use serde::{Deserialize, Serialize};

use crate::capture::{self, CaptureError, CaptureSettings, Control};
use crate::render::Renderer;
use crate::scene::{Preset, Scene, Shading, Srgb};
use crate::text::Font;

/// The panes' names and key colours (sRGB), in the window and in pictures.
pub const NAMES: [&str; 4] = ["A", "B", "C", "D"];
pub const COLOURS: [[u8; 3]; 4] = [
    [255, 170, 60],
    [90, 180, 255],
    [120, 220, 110],
    [235, 110, 220],
];
pub const MAX_PANES: usize = 4;
/// The widest vertical field of view a narrow pane is given.
const MAX_FRAMED_FOV_DEG: f32 = 170.0;

/// One pane: what it sets instead of the scene's values.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Pane {
    /// The shininess n of the compared objects (see [`Compare::object`]).
    pub exponent: f32,
    pub shading: Shading,
    /// The compared objects' Ka, Kd and Ks from this preset (their surface colour kept); the
    /// exponent stays the pane's.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub preset: Option<Preset>,
    /// The compared objects' Ka, Kd, Ks in this pane only (over the preset's).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub ka: Option<Vec3>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub kd: Option<Vec3>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub ks: Option<Vec3>,
    /// Values of the first light in this pane only; None takes the scene's.
    pub ambient: Option<Srgb>,
    pub diffuse: Option<Srgb>,
    pub specular: Option<Srgb>,
    pub position: Option<Vec3>,
    pub attenuation: Option<[f32; 3]>,
}

impl Default for Pane {
    fn default() -> Pane {
        Pane {
            exponent: 20.0,
            shading: Shading::Phong,
            preset: None,
            ka: None,
            kd: None,
            ks: None,
            ambient: None,
            diffuse: None,
            specular: None,
            position: None,
            attenuation: None,
        }
    }
}

impl Pane {
    /// The scene as this pane shows it: its material on `object` (every object for None),
    /// its values on the first light.
    pub fn scene(&self, base: &Scene, object: Option<usize>) -> Scene {
        let mut scene = base.clone();
        for (i, o) in scene.objects.iter_mut().enumerate() {
            if object.is_some_and(|chosen| chosen != i) {
                continue;
            }
            let m = &mut o.material;
            if let Some(preset) = self.preset {
                m.apply(preset);
            }
            m.ambient = self.ka.unwrap_or(m.ambient);
            m.diffuse = self.kd.unwrap_or(m.diffuse);
            m.specular = self.ks.unwrap_or(m.specular);
            m.shininess = self.exponent;
            // A mesh drawn with its file's materials takes over them what the pane sets: the
            // values just given to its own material.
            if let crate::scene::Shape::Mesh(mesh) = &mut o.shape {
                let preset = self.preset.is_some();
                mesh.pane = crate::scene::PaneMaterial {
                    ambient: (preset || self.ka.is_some()).then_some(m.ambient),
                    diffuse: (preset || self.kd.is_some()).then_some(m.diffuse),
                    specular: (preset || self.ks.is_some()).then_some(m.specular),
                    shininess: Some(m.shininess),
                };
            }
        }
        if let Some(light) = scene.lights.first_mut() {
            light.ambient = self.ambient.unwrap_or(light.ambient);
            light.diffuse = self.diffuse.unwrap_or(light.diffuse);
            light.specular = self.specular.unwrap_or(light.specular);
            light.position = self.position.unwrap_or(light.position);
            light.attenuation = self.attenuation.unwrap_or(light.attenuation);
        }
        scene.shading = self.shading;
        scene
    }

    /// "A  Phong  n 20", then any light value this pane sets itself.
    pub fn label(&self, index: usize) -> String {
        let mut label = format!(
            "{}  {}  n {}",
            NAMES[index % MAX_PANES],
            self.shading.label(),
            trim_number(self.exponent)
        );
        if let Some(preset) = self.preset {
            label += &format!("  {}", preset.label());
        }
        for (name, value) in [("Ka", self.ka), ("Kd", self.kd), ("Ks", self.ks)] {
            if let Some(k) = value {
                label += &format!(
                    "  {name} {}, {}, {}",
                    trim_number(k.x),
                    trim_number(k.y),
                    trim_number(k.z)
                );
            }
        }
        for (name, value) in [
            ("La", self.ambient),
            ("Ld", self.diffuse),
            ("Ls", self.specular),
        ] {
            if let Some(c) = value {
                label += &format!("  {name} {c}");
            }
        }
        if let Some(p) = self.position {
            label += &format!(
                "  light {}, {}, {}",
                trim_number(p.x),
                trim_number(p.y),
                trim_number(p.z)
            );
        }
        if let Some([kc, kl, kq]) = self.attenuation {
            label += &format!(
                "  att {}, {}, {}",
                trim_number(kc),
                trim_number(kl),
                trim_number(kq)
            );
        }
        label
    }
}

/// 20 → "20", 2.5 → "2.5".
fn trim_number(x: f32) -> String {
    let text = format!("{x:.2}");
    text.trim_end_matches('0').trim_end_matches('.').to_string()
}

/// How the panes share the viewport.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Arrangement {
    #[default]
    SideBySide,
    /// Two rows of two (with three panes, the last place stays empty).
    Grid,
}

/// How a pane narrower than the whole view frames the scene.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Framing {
    /// As the whole view does: the same horizontal field of view, more seen above and below.
    #[default]
    KeepWidth,
    /// The camera's vertical field of view, cropped at the sides: how compare pictures were
    /// framed before `framing` was stored (those pictures keep it).
    Crop,
}

impl Framing {
    /// What a compare setting stored without a `framing` had.
    fn before_it_was_stored() -> Framing {
        Framing::Crop
    }
}

/// Compare mode's settings: on or off, the panes, their arrangement.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Compare {
    pub on: bool,
    pub panes: Vec<Pane>,
    pub arrangement: Arrangement,
    /// Pictures and sessions from before it was stored crop; new compare settings keep width.
    #[serde(default = "Framing::before_it_was_stored")]
    pub framing: Framing,
    /// The object whose material the panes set; None for every object.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub object: Option<usize>,
}

impl Default for Compare {
    /// Two panes, a broad and a tight highlight.
    fn default() -> Compare {
        Compare {
            on: false,
            panes: vec![
                Pane {
                    exponent: 10.0,
                    ..Pane::default()
                },
                Pane {
                    exponent: 100.0,
                    ..Pane::default()
                },
            ],
            arrangement: Arrangement::SideBySide,
            framing: Framing::KeepWidth,
            object: None,
        }
    }
}

/// Exponents new panes start with, each a step sharper.
const NEW_PANE_EXPONENTS: [f32; 4] = [10.0, 100.0, 400.0, 1000.0];

impl Compare {
    /// 2 to 4 panes: new ones start from the last, with a sharper exponent. Going from two
    /// panes to more lays them out in the 2 × 2 grid (side by side, a third or fourth pane is
    /// too narrow to show the scene); the arrangement can be changed back.
    pub fn set_count(&mut self, count: usize) {
        let count = count.clamp(2, MAX_PANES);
        if self.panes.len() <= 2 && count > 2 {
            self.arrangement = Arrangement::Grid;
        }
        while self.panes.len() < count {
            let mut pane = self.panes.last().cloned().unwrap_or_default();
            pane.exponent = NEW_PANE_EXPONENTS[self.panes.len()];
            self.panes.push(pane);
        }
        self.panes.truncate(count);
    }

    /// 2 to 4 panes, each of which makes a valid scene of `scene` (its exponent, its own
    /// light values): what panes read from a picture must pass.
    pub fn check(&self, scene: &Scene) -> Result<(), String> {
        let count = self.panes.len();
        if !(2..=MAX_PANES).contains(&count) {
            return Err(format!("{count} panes, 2 to {MAX_PANES} allowed"));
        }
        if let Some(object) = self.object
            && object >= scene.objects.len()
        {
            return Err(format!(
                "the panes compare object {object}, and the scene has {} (numbered from 0)",
                scene.objects.len()
            ));
        }
        for (i, name) in NAMES.iter().enumerate().take(count) {
            self.pane_scene(i, scene)
                .validate()
                .map_err(|e| format!("pane {name}: {e}"))?;
        }
        Ok(())
    }

    /// The scene as pane `i` shows it.
    pub fn pane_scene(&self, i: usize, base: &Scene) -> Scene {
        match self.panes.get(i) {
            Some(pane) => pane.scene(base, self.object),
            None => base.clone(),
        }
    }

    /// The scene pane `i` shows in a view (or picture) of `whole` pixels: its own values, and
    /// the camera's vertical field of view widened where the pane is narrower than the whole,
    /// so that it frames the scene as the whole view would (with [`Framing::KeepWidth`]).
    pub fn framed_scene(&self, i: usize, base: &Scene, whole: [u32; 2]) -> Scene {
        let mut scene = self.pane_scene(i, base);
        let Some([_, _, w, h]) = self.boxes(whole[0], whole[1]).get(i).copied() else {
            return scene;
        };
        let whole_aspect = whole[0].max(1) as f32 / whole[1].max(1) as f32;
        let pane_aspect = w as f32 / h as f32;
        if self.framing == Framing::KeepWidth && pane_aspect < whole_aspect {
            let half = (scene.camera.fov_y_deg.to_radians() / 2.0).tan();
            let widened = 2.0 * (half * whole_aspect / pane_aspect).atan();
            // Below 180°, as a camera must be (a sliver of a pane sees what it can).
            scene.camera.fov_y_deg = widened.to_degrees().min(MAX_FRAMED_FOV_DEG);
        }
        scene
    }

    /// Columns × rows of the arrangement.
    pub fn grid(&self) -> (u32, u32) {
        let count = self.panes.len().max(1) as u32;
        match self.arrangement {
            Arrangement::Grid if count > 2 => (2, 2),
            _ => (count, 1),
        }
    }

    /// Each pane's box in a `width`×`height` image, in whole pixels: [x, y, w, h]. Columns and
    /// rows share out the pixels; a pane has at least 1×1.
    pub fn boxes(&self, width: u32, height: u32) -> Vec<[u32; 4]> {
        let (columns, rows) = self.grid();
        let edges =
            |size: u32, parts: u32| -> Vec<u32> { (0..=parts).map(|i| size * i / parts).collect() };
        let (xs, ys) = (edges(width, columns), edges(height, rows));
        (0..self.panes.len() as u32)
            .map(|i| {
                let (c, r) = (i % columns, i / columns);
                let (x, y) = (xs[c as usize], ys[r as usize]);
                [
                    x,
                    y,
                    (xs[c as usize + 1] - x).max(1),
                    (ys[r as usize + 1] - y).max(1),
                ]
            })
            .collect()
    }
}

/// A picture of every pane, `settings`' size in all, each pane labelled in its colour in its
/// top-left corner (text drawn by lightbench, sized to the picture).
pub fn render_picture(
    renderer: &mut Renderer,
    scene: &Scene,
    base_dir: &std::path::Path,
    compare: &Compare,
    settings: &CaptureSettings,
    control: &mut Control<'_>,
) -> Result<RgbaImage, CaptureError> {
    settings.check()?;
    crate::limits::check_in_memory(
        settings.width,
        settings.height,
        "picture of the panes",
        "choose a smaller size",
    )?;
    // A 2 × 2 grid of three panes leaves a place empty: dark, or clear when transparent.
    let empty = if settings.transparent {
        [0, 0, 0, 0]
    } else {
        [24, 24, 27, 255]
    };
    let mut picture = RgbaImage::from_pixel(settings.width, settings.height, image::Rgba(empty));
    let font = Font::default();
    let boxes = compare.boxes(settings.width, settings.height);
    let px = (settings.height as f32 / 40.0).clamp(12.0, 64.0).round();
    for (i, (pane, [x, y, w, h])) in compare.panes.iter().zip(&boxes).enumerate() {
        let pane_settings = CaptureSettings {
            width: *w,
            height: *h,
            ..settings.clone()
        };
        let mut image = capture::capture_image(
            renderer,
            &compare.framed_scene(i, scene, [settings.width, settings.height]),
            base_dir,
            &pane_settings,
        )?;
        // Drawn on the pane's own image: a label longer than the pane is cut at its edge.
        draw_label(&font, &mut image, px, &pane.label(i), COLOURS[i]);
        image::imageops::replace(&mut picture, &image, *x as i64, *y as i64);
        (control.progress)((i + 1) as f32 / boxes.len() as f32);
        if control.cancel.load(std::sync::atomic::Ordering::Relaxed) {
            return Err(CaptureError::Cancelled);
        }
    }
    Ok(picture)
}

/// A pane's label: its text in the pane's colour on a dark plate, a key-coloured bar on top.
fn draw_label(font: &Font, image: &mut RgbaImage, px: f32, text: &str, colour: [u8; 3]) {
    let (w, h) = image.dimensions();
    let pad = (px / 3.0).ceil() as u32;
    let plate_w = ((font.width(text, px) as u32) + 2 * pad).min(w);
    let plate_h = ((font.line_height(px) as u32) + 2 * pad).min(h);
    for y in 0..plate_h {
        for x in 0..plate_w {
            let p = image.get_pixel_mut(x, y);
            for c in &mut p.0[..3] {
                *c = (*c as u32 * 2 / 5) as u8;
            }
            p.0[3] = 255;
        }
    }
    let bar = ((px / 8.0).ceil() as u32).min(h);
    for y in 0..bar {
        for x in 0..w {
            image.put_pixel(x, y, image::Rgba([colour[0], colour[1], colour[2], 255]));
        }
    }
    font.draw(image, pad as f32, pad as f32, px, text, colour);
}

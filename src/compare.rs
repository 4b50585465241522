//! Compare mode: the same scene, camera and lights in 2 to 4 panes, each with its own specular
//! exponent and shading mode (and, if wanted, its own material preset or reflectances, and its
//! own colours or position for the first light). The window shows the panes side by side or
//! 2×2; a picture of them is one image with each pane labelled.

use glam::Vec3;
use image::RgbaImage;
use serde::{Deserialize, Serialize};

use crate::capture::{self, CaptureError, CaptureSettings, Control};
use crate::render::Renderer;
use crate::scene::edit::{Edit, EditError};
use crate::scene::{Material, Preset, Scene, Shading, Srgb};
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

/// The fields a pane sets on the compared objects (every object, or the one
/// [`Compare::object`] names): their own material's, and over a mesh's own materials.
pub const SHININESS: &str = "material.shininess";
pub const KA: &str = "material.ambient";
pub const KD: &str = "material.diffuse";
pub const KS: &str = "material.specular";
/// Ka, Kd, Ks and n from a preset of the classic table, C kept; applied before the pane's own
/// Ka, Kd, Ks and n, which go over it.
pub const PRESET: &str = "material.preset";
/// The pane's shading mode.
pub const SHADING: &str = "shading";
/// The first light's values (as the old single light named them).
pub const LA: &str = "light.ambient";
pub const LD: &str = "light.diffuse";
pub const LS: &str = "light.specular";
pub const LIGHT_POSITION: &str = "light.position";
pub const ATTENUATION: &str = "light.attenuation";

/// One pane: the fields it sets over the scene's, as [`Edit`]s. `material.*` fields are the
/// compared objects' ([`SHININESS`], [`KA`], [`KD`], [`KS`], [`PRESET`]); any other field is
/// the scene's own (`shading`, `light.diffuse`, `color_space`, `lights.1.on`, ...).
#[derive(Clone, Debug, PartialEq)]
pub struct Pane {
    pub edits: Vec<Edit>,
}

impl Default for Pane {
    /// The course's exponent in Phong.
    fn default() -> Pane {
        Pane::new(20.0, Shading::Phong)
    }
}

impl Pane {
    /// A pane of exponent `n` in mode `shading`.
    pub fn new(n: f32, shading: Shading) -> Pane {
        Pane {
            edits: vec![Edit::new(SHININESS, n), Edit::new(SHADING, shading)],
        }
    }

    /// The value the pane gives `field`, if it gives one.
    pub fn get<T: serde::de::DeserializeOwned>(&self, field: &str) -> Option<T> {
        let edit = self.edits.iter().find(|e| e.field == field)?;
        serde_json::from_value(edit.value.clone()).ok()
    }

    /// Gives `field` `value` (None: the scene's own again), where it was in the list or last.
    pub fn set<T: Serialize>(&mut self, field: &str, value: Option<T>) {
        let at = self.edits.iter().position(|e| e.field == field);
        match (at, value) {
            (Some(i), Some(value)) => self.edits[i] = Edit::new(field, value),
            (None, Some(value)) => self.edits.push(Edit::new(field, value)),
            (Some(i), None) => {
                self.edits.remove(i);
            }
            (None, None) => {}
        }
    }

    /// This pane with `field` set to `value` too.
    pub fn with<T: Serialize>(mut self, field: &str, value: T) -> Pane {
        self.set(field, Some(value));
        self
    }

    /// The pane's exponent, if it sets one.
    pub fn exponent(&self) -> Option<f32> {
        self.get(SHININESS)
    }

    /// The scene's edits this pane makes of `base`, with `object` the compared one (None for
    /// every object): its material fields on each compared object's material (and over a mesh's
    /// own materials), its preset first.
    pub fn edits(&self, base: &Scene, object: Option<usize>) -> Result<Vec<Edit>, EditError> {
        let compared: Vec<usize> = match object {
            Some(i) => (i < base.objects.len()).then_some(i).into_iter().collect(),
            None => (0..base.objects.len()).collect(),
        };
        let presets = self.edits.iter().filter(|e| e.field == PRESET);
        let rest = self.edits.iter().filter(|e| e.field != PRESET);
        let mut edits = Vec::new();
        for edit in presets.chain(rest) {
            let Some(name) = edit.field.strip_prefix("material.") else {
                // A light value with no light to take it: nothing to set.
                if !(edit.field.starts_with("light.") && base.lights.is_empty()) {
                    edits.push(edit.clone());
                }
                continue;
            };
            let values = if edit.field == PRESET {
                let preset: Preset =
                    serde_json::from_value(edit.value.clone()).map_err(|e| EditError::Value {
                        field: PRESET.into(),
                        value: edit.value.to_string(),
                        message: e.to_string(),
                    })?;
                let m = Material::preset(preset);
                vec![
                    Edit::new("ambient", m.ambient),
                    Edit::new("diffuse", m.diffuse),
                    Edit::new("specular", m.specular),
                    Edit::new("shininess", m.shininess),
                ]
            } else {
                vec![Edit::new(name, &edit.value)]
            };
            for &i in &compared {
                let over = base.objects[i]
                    .shape
                    .mesh_file()
                    .is_some_and(|m| m.file_materials);
                for value in &values {
                    edits.push(Edit::new(
                        format!("objects.{i}.material.{}", value.field),
                        &value.value,
                    ));
                    if over {
                        edits.push(Edit::new(
                            format!("objects.{i}.material.over.{}", value.field),
                            &value.value,
                        ));
                    }
                }
            }
        }
        Ok(edits)
    }

    /// The scene as this pane shows it: its material on `object` (every object for None),
    /// its other fields on the scene.
    pub fn scene(&self, base: &Scene, object: Option<usize>) -> Result<Scene, EditError> {
        base.with_edits(&self.edits(base, object)?)
    }

    /// "A  Phong  n 20", then the other values this pane sets itself.
    pub fn label(&self, index: usize) -> String {
        let mut label = NAMES[index % MAX_PANES].to_string();
        if let Some(mode) = self.get::<Shading>(SHADING) {
            label += &format!("  {}", mode.label());
        }
        if let Some(n) = self.exponent() {
            label += &format!("  n {}", trim_number(n));
        }
        if let Some(preset) = self.get::<Preset>(PRESET) {
            label += &format!("  {}", preset.label());
        }
        for (name, field) in [("Ka", KA), ("Kd", KD), ("Ks", KS)] {
            if let Some(k) = self.get::<Vec3>(field) {
                label += &format!(
                    "  {name} {}, {}, {}",
                    trim_number(k.x),
                    trim_number(k.y),
                    trim_number(k.z)
                );
            }
        }
        for (name, field) in [("La", LA), ("Ld", LD), ("Ls", LS)] {
            if let Some(c) = self.get::<Srgb>(field) {
                label += &format!("  {name} {c}");
            }
        }
        if let Some(p) = self.get::<Vec3>(LIGHT_POSITION) {
            label += &format!(
                "  light {}, {}, {}",
                trim_number(p.x),
                trim_number(p.y),
                trim_number(p.z)
            );
        }
        if let Some([kc, kl, kq]) = self.get::<[f32; 3]>(ATTENUATION) {
            label += &format!(
                "  att {}, {}, {}",
                trim_number(kc),
                trim_number(kl),
                trim_number(kq)
            );
        }
        // Any other field, as the scene file writes it.
        const SAID: [&str; 11] = [
            SHADING,
            SHININESS,
            PRESET,
            KA,
            KD,
            KS,
            LA,
            LD,
            LS,
            LIGHT_POSITION,
            ATTENUATION,
        ];
        for edit in self
            .edits
            .iter()
            .filter(|e| !SAID.contains(&e.field.as_str()))
        {
            label += &format!("  {} {}", edit.field, shown(&edit.value));
        }
        label
    }
}

/// A value as a label shows it: `#646464`, `20`, `10, 0, 10`, `blinn_phong`.
fn shown(value: &serde_json::Value) -> String {
    use serde_json::Value;
    match value {
        Value::String(s) => s.clone(),
        Value::Array(items) => items.iter().map(shown).collect::<Vec<_>>().join(", "),
        Value::Number(n) => n.as_f64().map_or(n.to_string(), |x| trim_number(x as f32)),
        other => other.to_string(),
    }
}

/// A pane as pictures and sessions store it: the fields it sets (`set`), or the form compare
/// pictures had before panes were edits: an exponent and a shading mode always (20 and Phong
/// by default), a preset, Ka, Kd, Ks and the first light's values if given.
#[derive(Default, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
struct PaneFile {
    #[serde(skip_serializing_if = "Option::is_none")]
    set: Option<Vec<Edit>>,
    #[serde(deserialize_with = "present", skip_serializing_if = "Option::is_none")]
    exponent: Option<f32>,
    #[serde(deserialize_with = "present", skip_serializing_if = "Option::is_none")]
    shading: Option<Shading>,
    #[serde(skip_serializing_if = "Option::is_none")]
    preset: Option<Preset>,
    #[serde(skip_serializing_if = "Option::is_none")]
    ka: Option<Vec3>,
    #[serde(skip_serializing_if = "Option::is_none")]
    kd: Option<Vec3>,
    #[serde(skip_serializing_if = "Option::is_none")]
    ks: Option<Vec3>,
    #[serde(skip_serializing_if = "Option::is_none")]
    ambient: Option<Srgb>,
    #[serde(skip_serializing_if = "Option::is_none")]
    diffuse: Option<Srgb>,
    #[serde(skip_serializing_if = "Option::is_none")]
    specular: Option<Srgb>,
    #[serde(skip_serializing_if = "Option::is_none")]
    position: Option<Vec3>,
    #[serde(skip_serializing_if = "Option::is_none")]
    attenuation: Option<[f32; 3]>,
}

/// A field that is there, as the value itself (a session's RON writes `exponent: 20.0`, not
/// `Some(20.0)`): None only when absent.
fn present<'de, D: serde::Deserializer<'de>, T: Deserialize<'de>>(
    deserializer: D,
) -> Result<Option<T>, D::Error> {
    T::deserialize(deserializer).map(Some)
}

impl TryFrom<PaneFile> for Pane {
    type Error = String;

    fn try_from(file: PaneFile) -> Result<Pane, String> {
        let old = [
            file.exponent.is_some(),
            file.shading.is_some(),
            file.preset.is_some(),
            file.ka.is_some(),
            file.kd.is_some(),
            file.ks.is_some(),
            file.ambient.is_some(),
            file.diffuse.is_some(),
            file.specular.is_some(),
            file.position.is_some(),
            file.attenuation.is_some(),
        ];
        if let Some(set) = file.set {
            if old.contains(&true) {
                return Err(
                    "a pane gives its fields in `set`, or (as older pictures did) by name, not both"
                        .into(),
                );
            }
            return Ok(Pane { edits: set });
        }
        let mut pane = Pane::new(
            file.exponent.unwrap_or(20.0),
            file.shading.unwrap_or_default(),
        );
        pane.set(PRESET, file.preset);
        pane.set(KA, file.ka);
        pane.set(KD, file.kd);
        pane.set(KS, file.ks);
        pane.set(LA, file.ambient);
        pane.set(LD, file.diffuse);
        pane.set(LS, file.specular);
        pane.set(LIGHT_POSITION, file.position);
        pane.set(ATTENUATION, file.attenuation);
        Ok(pane)
    }
}

impl Serialize for Pane {
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        PaneFile {
            set: Some(self.edits.clone()),
            ..PaneFile::default()
        }
        .serialize(serializer)
    }
}

impl<'de> Deserialize<'de> for Pane {
    fn deserialize<D: serde::Deserializer<'de>>(deserializer: D) -> Result<Pane, D::Error> {
        Pane::try_from(PaneFile::deserialize(deserializer)?).map_err(serde::de::Error::custom)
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
                Pane::new(10.0, Shading::Phong),
                Pane::new(100.0, Shading::Phong),
            ],
            arrangement: Arrangement::SideBySide,
            framing: Framing::KeepWidth,
            object: None,
        }
    }
}

/// Why panes (read from a picture, a session or the command line) cannot be shown.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum CompareError {
    #[error("{0} panes, 2 to {MAX_PANES} allowed")]
    Count(usize),
    #[error("the panes compare object {object}, and the scene has {count} (numbered from 0)")]
    NoObject { object: usize, count: usize },
    #[error("pane {name}: {source}")]
    Pane {
        name: &'static str,
        source: EditError,
    },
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
            pane.set(SHININESS, Some(NEW_PANE_EXPONENTS[self.panes.len()]));
            self.panes.push(pane);
        }
        self.panes.truncate(count);
    }

    /// 2 to 4 panes, each of which makes a valid scene of `scene` (its exponent, its own
    /// light values): what panes read from a picture must pass.
    pub fn check(&self, scene: &Scene) -> Result<(), CompareError> {
        let count = self.panes.len();
        if !(2..=MAX_PANES).contains(&count) {
            return Err(CompareError::Count(count));
        }
        if let Some(object) = self.object
            && object >= scene.objects.len()
        {
            return Err(CompareError::NoObject {
                object,
                count: scene.objects.len(),
            });
        }
        for (pane, name) in self.panes.iter().zip(NAMES) {
            pane.scene(scene, self.object)
                .map_err(|source| CompareError::Pane { name, source })?;
        }
        Ok(())
    }

    /// The scene as pane `i` shows it. Panes are checked when they are read
    /// ([`Compare::check`]) and the window sets only values a scene takes; one that still makes
    /// no scene (an object it named removed since) shows the scene as it is, and says so once.
    pub fn pane_scene(&self, i: usize, base: &Scene) -> Scene {
        let Some(pane) = self.panes.get(i) else {
            return base.clone();
        };
        pane.scene(base, self.object).unwrap_or_else(|e| {
            log::warn!("pane {}: {e}", NAMES[i % MAX_PANES]);
            base.clone()
        })
    }

    /// The scene pane `i` shows in a view (or picture) of `whole` pixels: its own values, and
    /// the camera's vertical field of view widened where the pane is narrower than the whole,
    /// so that it frames the scene as the whole view would (with [`Framing::KeepWidth`]).
    pub fn framed_scene(&self, i: usize, base: &Scene, whole: [u32; 2]) -> Scene {
        self.frame(i, self.pane_scene(i, base), whole)
    }

    /// Pane `i`'s `scene` framed for a view (or picture) of `whole` pixels (see
    /// [`Compare::framed_scene`]).
    pub fn frame(&self, i: usize, mut scene: Scene, whole: [u32; 2]) -> Scene {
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

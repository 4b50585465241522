//! One compare pane: a list of edits of the scene, its label, and the forms pictures and
//! sessions store it in (the edits, or the named fields of pictures made before).

use glam::Vec3;
use serde::{Deserialize, Serialize};

use crate::scene::edit::{Edit, EditError};
use crate::scene::{Material, Preset, Scene, Shading, Srgb, ToneMapping};

/// The panes' names and key colours (sRGB), in the window and in pictures.
pub const NAMES: [&str; 4] = ["A", "B", "C", "D"];
pub const COLOURS: [[u8; 3]; 4] = [
    [255, 170, 60],
    [90, 180, 255],
    [120, 220, 110],
    [235, 110, 220],
];
pub const MAX_PANES: usize = 4;

/// The fields a pane sets on the compared objects (every object, or the one
/// [`Compare::object`] names): their own material's, and over a mesh's own materials.
pub const SHININESS: &str = "material.shininess";
pub const KA: &str = "material.ambient";
pub const KD: &str = "material.diffuse";
pub const KS: &str = "material.specular";
/// GGX's α (None: the compared material's own, or from n).
pub const ROUGHNESS: &str = "material.roughness";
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
pub const LIGHT_INTENSITY: &str = "light.intensity";
/// The pane's exposure and tone mapper.
pub const EXPOSURE: &str = "exposure_ev";
pub const TONE_MAPPING: &str = "tone_mapping";
pub const FALSE_COLOUR: &str = "false_colour";
/// How the pane reads the first light's shadow map (the map is the scene's).
pub const SHADOW_FILTER: &str = "light.shadow.filter";
pub const SHADOW_BIAS: &str = "light.shadow.bias";
pub const SHADOW_SLOPE_BIAS: &str = "light.shadow.slope_bias";
pub const SHADOW_NORMAL_BIAS: &str = "light.shadow.normal_bias";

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
        if let Some(alpha) = self.get::<f32>(ROUGHNESS) {
            label += &format!("  α {}", trim_number(alpha));
        }
        if let Some(tone) = self.get::<ToneMapping>(TONE_MAPPING) {
            label += &format!("  {}", tone.label());
        }
        if let Some(ev) = self.get::<f32>(EXPOSURE) {
            label += &format!("  EV {}", trim_number(ev));
        }
        if let Some(on) = self.get::<bool>(FALSE_COLOUR) {
            label += if on { "  false colour" } else { "  picture" };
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
        if let Some(i) = self.get::<f32>(LIGHT_INTENSITY) {
            label += &format!("  intensity {}", trim_number(i));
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
        const SAID: [&str; 16] = [
            FALSE_COLOUR,
            SHADING,
            SHININESS,
            PRESET,
            ROUGHNESS,
            TONE_MAPPING,
            EXPOSURE,
            LIGHT_INTENSITY,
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

/// A number as labels show it: at most two decimals, no trailing zeros (20 → "20", 2.5 →
/// "2.5", a preset's n 27.897436 → "27.9").
pub fn trim_number(x: f32) -> String {
    let text = format!("{x:.2}");
    text.trim_end_matches('0').trim_end_matches('.').to_string()
}

//! A material as OpenGL's glMaterial has it: the reflectances Ka, Kd, Ks and the shininess n,
//! beside the surface colour C (a colour, a texture or a checkerboard), and the classic table of
//! presets.

use glam::Vec3;
use serde::{Deserialize, Serialize};

use super::Role;
use crate::color::Srgb;

/// The surface colour C.
#[derive(Clone, Debug, PartialEq)]
pub enum Surface {
    Color(Srgb),
    /// A PNG or JPEG path, relative to the scene file's folder, or `builtin:NAME`.
    Texture(String),
    Checker(Checker),
}

impl Default for Surface {
    fn default() -> Self {
        Surface::Color(Srgb([200, 200, 200]))
    }
}

/// `mod(floor(cells.x·s) + floor(cells.y·t), 2)` picks `color` (0) or `other` (1).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Checker {
    pub cells: [u32; 2],
    pub color: Srgb,
    pub other: Srgb,
}

impl Default for Checker {
    fn default() -> Self {
        Checker {
            cells: [26, 10],
            color: Srgb([0xe0, 0xa0, 0x30]),
            other: Srgb::BLACK,
        }
    }
}

/// What an object's `material` says for a mesh's own materials, short for `{"file": true}`.
pub const FROM_FILE: &str = "file";

/// The shininess a material has when neither it nor the scene's old `light.exponent` gives one.
pub const DEFAULT_SHININESS: f32 = 20.0;

/// What an object's surface is made of.
#[derive(Clone, Debug, PartialEq)]
pub struct Material {
    pub surface: Surface,
    /// Ka, Kd, Ks: per channel, 0..1, used as they are in both colour spaces.
    pub ambient: Vec3,
    pub diffuse: Vec3,
    pub specular: Vec3,
    /// n, the specular exponent: higher gives a smaller, sharper highlight.
    pub shininess: f32,
    /// α, the width of GGX's microfacet distribution (0.01 to 1, [`ROUGHNESS_RANGE`]); None:
    /// from the shininess ([`alpha_from_shininess`]), so that one material drives every model.
    pub roughness: Option<f32>,
    /// How many times a texture repeats across the surface along s and t (OpenGL's GL_REPEAT
    /// with the texture coordinates scaled). [1, 1]: once, as pictures made before it had.
    /// The relief map repeats with it.
    pub uv_scale: [f32; 2],
    /// A normal map or a bump map that bends the shading normal per pixel; None: the surface's
    /// own normal, as every scene made before maps had.
    pub relief: Option<Relief>,
}

/// A map that bends the shading normal N per pixel through the surface's tangent frame (T
/// along s, B up the picture, N): normal mapping, the chapter after lighting.
#[derive(Clone, Debug, PartialEq)]
pub struct Relief {
    /// A PNG or JPEG path, relative to the scene file's folder, or `builtin:NAME`.
    pub map: String,
    pub kind: ReliefKind,
    /// How far the map tilts N: `normal_strength` scales a normal map's tilt (0 flat, 1 as
    /// drawn, [`NORMAL_STRENGTH_RANGE`]); `bump_strength` is how far white stands above black,
    /// in texels of the map ([`BUMP_STRENGTH_RANGE`]).
    pub strength: f32,
}

/// What a relief map's pixels hold.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum ReliefKind {
    /// RGB is the tangent-space normal (x along T, y along B, z along N), each channel 0..1
    /// standing for −1..1; green points the way `NormalY` says.
    Normal(NormalY),
    /// Grey is a height (black low, white high); its slopes bend N.
    Bump,
}

impl ReliefKind {
    /// What its picture is read as.
    pub const fn role(self) -> Role {
        match self {
            ReliefKind::Normal(_) => Role::Normals,
            ReliefKind::Bump => Role::Heights,
        }
    }
}

/// Which way a normal map's green channel points.
#[derive(
    Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize, strum::VariantArray,
)]
#[serde(rename_all = "snake_case")]
pub enum NormalY {
    /// Up the picture: OpenGL's and glTF's convention (Blender, three.js).
    #[default]
    Up,
    /// Down the picture: DirectX's (Unreal, 3ds Max), its green flipped.
    Down,
}

impl NormalY {
    pub const ALL: &'static [NormalY] = <NormalY as strum::VariantArray>::VARIANTS;

    pub const fn label(self) -> &'static str {
        match self {
            NormalY::Up => "Y up (OpenGL, glTF)",
            NormalY::Down => "Y down (DirectX)",
        }
    }

    /// +1 or −1: what the map's y is multiplied by.
    pub const fn sign(self) -> f32 {
        match self {
            NormalY::Up => 1.0,
            NormalY::Down => -1.0,
        }
    }
}

/// The range of `normal_strength` and its default.
pub const NORMAL_STRENGTH_RANGE: std::ops::RangeInclusive<f32> = 0.0..=2.0;
pub const DEFAULT_NORMAL_STRENGTH: f32 = 1.0;
/// The range of `bump_strength` (texels white stands above black) and its default.
pub const BUMP_STRENGTH_RANGE: std::ops::RangeInclusive<f32> = 0.0..=64.0;
pub const DEFAULT_BUMP_STRENGTH: f32 = 4.0;

impl Relief {
    /// A normal map drawn as it is, green up.
    pub fn normal(map: impl Into<String>) -> Relief {
        Relief {
            map: map.into(),
            kind: ReliefKind::Normal(NormalY::Up),
            strength: DEFAULT_NORMAL_STRENGTH,
        }
    }

    /// A bump map at the default strength.
    pub fn bump(map: impl Into<String>) -> Relief {
        Relief {
            map: map.into(),
            kind: ReliefKind::Bump,
            strength: DEFAULT_BUMP_STRENGTH,
        }
    }

    /// Where its map is, relative paths resolved against `base_dir`.
    pub fn source(&self, base_dir: &std::path::Path) -> super::TextureSource {
        super::TextureSource::resolve(&self.map, base_dir)
    }

    /// With `strength`, kept to its kind's range (one that is not finite: the default), for
    /// strengths a mesh file gives.
    pub fn with_strength(self, strength: f32) -> Relief {
        let range = self.strength_range();
        let strength = if !strength.is_finite() {
            match self.kind {
                ReliefKind::Normal(_) => DEFAULT_NORMAL_STRENGTH,
                ReliefKind::Bump => DEFAULT_BUMP_STRENGTH,
            }
        } else {
            strength.clamp(*range.start(), *range.end())
        };
        Relief { strength, ..self }
    }

    /// In words: "normal map builtin:bumps_normal, strength 1".
    pub fn describe(&self) -> String {
        let kind = match self.kind {
            ReliefKind::Normal(NormalY::Up) => "normal map",
            ReliefKind::Normal(NormalY::Down) => "normal map (Y down)",
            ReliefKind::Bump => "bump map",
        };
        format!("{kind} {}, strength {}", self.map, self.strength)
    }

    /// The scene file's name of its map and of its strength.
    pub const fn fields(&self) -> (&'static str, &'static str) {
        match self.kind {
            ReliefKind::Normal(_) => ("normal_map", "normal_strength"),
            ReliefKind::Bump => ("bump_map", "bump_strength"),
        }
    }

    /// The strength's range.
    pub const fn strength_range(&self) -> std::ops::RangeInclusive<f32> {
        match self.kind {
            ReliefKind::Normal(_) => NORMAL_STRENGTH_RANGE,
            ReliefKind::Bump => BUMP_STRENGTH_RANGE,
        }
    }

    /// The green channel's sign (a bump map's slopes are made green up).
    pub const fn y_sign(&self) -> f32 {
        match self.kind {
            ReliefKind::Normal(y) => y.sign(),
            ReliefKind::Bump => 1.0,
        }
    }
}

/// Reflectances and a shininess set in place of others' (a mesh file's materials'): None keeps
/// theirs. The scene file writes it as a mesh's `"over"`.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MaterialOver {
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub ambient: Option<Vec3>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub diffuse: Option<Vec3>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub specular: Option<Vec3>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub shininess: Option<f32>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub roughness: Option<f32>,
}

impl MaterialOver {
    pub fn is_empty(&self) -> bool {
        *self == MaterialOver::default()
    }

    /// `material` with these values in place of its own.
    pub fn over(&self, mut material: Material) -> Material {
        material.ambient = self.ambient.unwrap_or(material.ambient);
        material.diffuse = self.diffuse.unwrap_or(material.diffuse);
        material.specular = self.specular.unwrap_or(material.specular);
        material.shininess = self.shininess.unwrap_or(material.shininess);
        material.roughness = self.roughness.or(material.roughness);
        material
    }
}

/// The roughness α a material may set.
pub const ROUGHNESS_RANGE: std::ops::RangeInclusive<f32> = 0.01..=1.0;

/// The GGX width α a Blinn-Phong exponent n stands for, √(2/(n + 2)) (Walter et al. 2007,
/// "Microfacet Models for Refraction through Rough Surfaces", eq. 33 inverted): n 20 is
/// α 0.30, n 1000 is 0.045.
pub fn alpha_from_shininess(n: f32) -> f32 {
    (2.0 / (n + 2.0)).sqrt()
}

/// A texture shown once across the surface.
pub const UV_ONCE: [f32; 2] = [1.0, 1.0];

/// The range of a texture's repeats along s or t.
pub const MIN_UV_SCALE: f32 = 0.01;
pub const MAX_UV_SCALE: f32 = 1000.0;

impl Default for Material {
    fn default() -> Self {
        Material::of(Surface::default())
    }
}

impl Material {
    /// Where its texture is, relative paths resolved against `base_dir`; None without one.
    pub fn texture(&self, base_dir: &std::path::Path) -> Option<super::TextureSource> {
        match &self.surface {
            Surface::Texture(spec) => Some(super::TextureSource::resolve(spec, base_dir)),
            Surface::Color(_) | Surface::Checker(_) => None,
        }
    }

    /// Every picture it names, as the scene says it, where it is (relative paths resolved
    /// against `base_dir`) and what it is read as: its texture, then its relief map.
    pub fn pictures(
        &self,
        base_dir: &std::path::Path,
    ) -> impl Iterator<Item = (&str, super::TextureSource, Role)> {
        let texture = match &self.surface {
            Surface::Texture(spec) => Some((spec.as_str(), Role::Colour)),
            Surface::Color(_) | Surface::Checker(_) => None,
        };
        let relief = self
            .relief
            .as_ref()
            .map(|r| (r.map.as_str(), r.kind.role()));
        texture
            .into_iter()
            .chain(relief)
            .map(move |(spec, role)| (spec, super::TextureSource::resolve(spec, base_dir), role))
    }

    /// A surface with Ka = Kd = Ks = 1 and the default shininess: the course's material.
    pub fn of(surface: Surface) -> Material {
        Material {
            surface,
            ambient: Vec3::ONE,
            diffuse: Vec3::ONE,
            specular: Vec3::ONE,
            shininess: DEFAULT_SHININESS,
            roughness: None,
            uv_scale: UV_ONCE,
            relief: None,
        }
    }

    /// The preset's material, C white.
    pub fn preset(preset: Preset) -> Material {
        let p = preset.values();
        Material {
            surface: Surface::Color(Srgb::WHITE),
            ambient: Vec3::from(p.ambient),
            diffuse: Vec3::from(p.diffuse),
            specular: Vec3::from(p.specular),
            shininess: p.shininess * 128.0,
            roughness: None,
            uv_scale: UV_ONCE,
            relief: None,
        }
    }

    /// GGX's α: the roughness, or where none is set the one the shininess stands for.
    pub fn alpha(&self) -> f32 {
        self.roughness
            .unwrap_or_else(|| alpha_from_shininess(self.shininess))
    }

    /// Ka, Kd, Ks and n set from the preset (the roughness from n); the surface (its repeat
    /// and its relief map) kept.
    pub fn apply(&mut self, preset: Preset) {
        let surface = std::mem::take(&mut self.surface);
        *self = Material {
            surface,
            uv_scale: self.uv_scale,
            relief: self.relief.take(),
            ..Material::preset(preset)
        };
    }

    /// Whether these are the course's reflectances: Ka = Kd = Ks = 1 and n 20.
    pub fn is_course(&self) -> bool {
        let course = Material::of(Surface::default());
        self.ambient == course.ambient
            && self.diffuse == course.diffuse
            && self.specular == course.specular
            && self.shininess == course.shininess
    }

    /// What the panels and the inspector call these reflectances: the preset whose Ka, Kd, Ks
    /// and n they are, "Course" for the course's, else "custom".
    pub fn reflectance_name(&self) -> String {
        match self.matching_preset() {
            Some(preset) => preset.label(),
            None if self.is_course() => "Course".into(),
            None => "custom".into(),
        }
    }

    /// The preset whose Ka, Kd, Ks and n these are, if any (the panel shows its name).
    pub fn matching_preset(&self) -> Option<Preset> {
        Preset::ALL.iter().copied().find(|p| {
            let m = Material::preset(*p);
            m.ambient == self.ambient
                && m.diffuse == self.diffuse
                && m.specular == self.specular
                && m.shininess == self.shininess
        })
    }
}

/// The classic OpenGL material table: 24 materials.
#[derive(
    Clone,
    Copy,
    Debug,
    PartialEq,
    Eq,
    Hash,
    Serialize,
    Deserialize,
    strum::VariantArray,
    strum::IntoStaticStr,
)]
#[serde(rename_all = "snake_case")]
#[strum(serialize_all = "snake_case")]
pub enum Preset {
    Emerald,
    Jade,
    Obsidian,
    Pearl,
    Ruby,
    Turquoise,
    Brass,
    Bronze,
    Chrome,
    Copper,
    Gold,
    Silver,
    BlackPlastic,
    CyanPlastic,
    GreenPlastic,
    RedPlastic,
    WhitePlastic,
    YellowPlastic,
    BlackRubber,
    CyanRubber,
    GreenRubber,
    RedRubber,
    WhiteRubber,
    YellowRubber,
}

/// One row of the table, as published: the shininess is in 0..1 (OpenGL's is 128 times it).
pub struct PresetValues {
    pub ambient: [f32; 3],
    pub diffuse: [f32; 3],
    pub specular: [f32; 3],
    pub shininess: f32,
}

impl Preset {
    /// Every preset, in the table's order.
    pub const ALL: &'static [Preset] = <Preset as strum::VariantArray>::VARIANTS;

    /// The table's numbers. They come from the teapots.c demo (Mark J. Kilgard, Silicon
    /// Graphics, 1994), as published in "OpenGL/VRML Materials" by Frédéric Devernay
    /// (http://devernay.free.fr/cours/opengl/materials.html).
    // The digits as published, even where f32 keeps fewer.
    #[allow(clippy::excessive_precision)]
    pub const fn values(self) -> PresetValues {
        use Preset::*;
        let (ambient, diffuse, specular, shininess) = match self {
            Emerald => (
                [0.0215, 0.1745, 0.0215],
                [0.07568, 0.61424, 0.07568],
                [0.633, 0.727811, 0.633],
                0.6,
            ),
            Jade => (
                [0.135, 0.2225, 0.1575],
                [0.54, 0.89, 0.63],
                [0.316228, 0.316228, 0.316228],
                0.1,
            ),
            Obsidian => (
                [0.05375, 0.05, 0.06625],
                [0.18275, 0.17, 0.22525],
                [0.332741, 0.328634, 0.346435],
                0.3,
            ),
            Pearl => (
                [0.25, 0.20725, 0.20725],
                [1.0, 0.829, 0.829],
                [0.296648, 0.296648, 0.296648],
                0.088,
            ),
            Ruby => (
                [0.1745, 0.01175, 0.01175],
                [0.61424, 0.04136, 0.04136],
                [0.727811, 0.626959, 0.626959],
                0.6,
            ),
            Turquoise => (
                [0.1, 0.18725, 0.1745],
                [0.396, 0.74151, 0.69102],
                [0.297254, 0.30829, 0.306678],
                0.1,
            ),
            Brass => (
                [0.329412, 0.223529, 0.027451],
                [0.780392, 0.568627, 0.113725],
                [0.992157, 0.941176, 0.807843],
                0.21794872,
            ),
            Bronze => (
                [0.2125, 0.1275, 0.054],
                [0.714, 0.4284, 0.18144],
                [0.393548, 0.271906, 0.166721],
                0.2,
            ),
            Chrome => (
                [0.25, 0.25, 0.25],
                [0.4, 0.4, 0.4],
                [0.774597, 0.774597, 0.774597],
                0.6,
            ),
            Copper => (
                [0.19125, 0.0735, 0.0225],
                [0.7038, 0.27048, 0.0828],
                [0.256777, 0.137622, 0.086014],
                0.1,
            ),
            Gold => (
                [0.24725, 0.1995, 0.0745],
                [0.75164, 0.60648, 0.22648],
                [0.628281, 0.555802, 0.366065],
                0.4,
            ),
            Silver => (
                [0.19225, 0.19225, 0.19225],
                [0.50754, 0.50754, 0.50754],
                [0.508273, 0.508273, 0.508273],
                0.4,
            ),
            BlackPlastic => ([0.0, 0.0, 0.0], [0.01, 0.01, 0.01], [0.5, 0.5, 0.5], 0.25),
            CyanPlastic => (
                [0.0, 0.1, 0.06],
                [0.0, 0.50980392, 0.50980392],
                [0.50196078, 0.50196078, 0.50196078],
                0.25,
            ),
            GreenPlastic => ([0.0, 0.0, 0.0], [0.1, 0.35, 0.1], [0.45, 0.55, 0.45], 0.25),
            RedPlastic => ([0.0, 0.0, 0.0], [0.5, 0.0, 0.0], [0.7, 0.6, 0.6], 0.25),
            WhitePlastic => ([0.0, 0.0, 0.0], [0.55, 0.55, 0.55], [0.7, 0.7, 0.7], 0.25),
            YellowPlastic => ([0.0, 0.0, 0.0], [0.5, 0.5, 0.0], [0.6, 0.6, 0.5], 0.25),
            BlackRubber => (
                [0.02, 0.02, 0.02],
                [0.01, 0.01, 0.01],
                [0.4, 0.4, 0.4],
                0.078125,
            ),
            CyanRubber => (
                [0.0, 0.05, 0.05],
                [0.4, 0.5, 0.5],
                [0.04, 0.7, 0.7],
                0.078125,
            ),
            GreenRubber => (
                [0.0, 0.05, 0.0],
                [0.4, 0.5, 0.4],
                [0.04, 0.7, 0.04],
                0.078125,
            ),
            RedRubber => (
                [0.05, 0.0, 0.0],
                [0.5, 0.4, 0.4],
                [0.7, 0.04, 0.04],
                0.078125,
            ),
            WhiteRubber => (
                [0.05, 0.05, 0.05],
                [0.5, 0.5, 0.5],
                [0.7, 0.7, 0.7],
                0.078125,
            ),
            YellowRubber => (
                [0.05, 0.05, 0.0],
                [0.5, 0.5, 0.4],
                [0.7, 0.7, 0.04],
                0.078125,
            ),
        };
        PresetValues {
            ambient,
            diffuse,
            specular,
            shininess,
        }
    }

    /// The name the scene file writes: "black_plastic".
    pub fn name(self) -> &'static str {
        self.into()
    }

    /// The name as the panel shows it: "Black plastic".
    pub fn label(self) -> String {
        let name = self.name().replace('_', " ");
        let mut chars = name.chars();
        match chars.next() {
            Some(first) => first.to_uppercase().chain(chars).collect(),
            None => name,
        }
    }
}

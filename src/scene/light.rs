//! The scene's lights: point, directional and spot, as OpenGL courses teach them.

use glam::Vec3;
use serde::{Deserialize, Serialize};

use crate::color::Srgb;

/// What kind of light it is; the fields of [`Light`] it uses follow from it.
#[derive(
    Clone,
    Copy,
    Debug,
    PartialEq,
    Eq,
    Hash,
    Default,
    Serialize,
    Deserialize,
    strum::VariantArray,
    strum::IntoStaticStr,
)]
#[serde(rename_all = "snake_case")]
#[strum(serialize_all = "snake_case")]
pub enum LightKind {
    /// At `position`, shining every way, attenuated with distance.
    #[default]
    Point,
    /// From infinitely far, travelling along `direction`: the same L everywhere, no attenuation.
    Directional,
    /// At `position`, shining along `direction` within a cone: full inside `inner_deg`, fading
    /// to nothing at `outer_deg`, attenuated with distance.
    Spot,
}

impl LightKind {
    /// Every kind, in the order the panel offers them.
    pub const ALL: &'static [LightKind] = <LightKind as strum::VariantArray>::VARIANTS;

    /// The kind as the scene file writes it: "point".
    pub fn name(self) -> &'static str {
        self.into()
    }

    /// The kind as the panel names it.
    pub fn label(self) -> &'static str {
        match self {
            LightKind::Point => "Point",
            LightKind::Directional => "Directional",
            LightKind::Spot => "Spot",
        }
    }

    /// The shader's number for the kind: `LIGHT_*` in shaders/scene.wgsl (a test checks them).
    pub fn gpu_index(self) -> u32 {
        match self {
            LightKind::Point => 0,
            LightKind::Directional => 1,
            LightKind::Spot => 2,
        }
    }

    /// Whether the light sits somewhere (point, spot), and so has a position and attenuation.
    pub fn has_position(self) -> bool {
        match self {
            LightKind::Point | LightKind::Spot => true,
            LightKind::Directional => false,
        }
    }

    /// Whether the light shines along a direction (directional, spot).
    pub fn has_direction(self) -> bool {
        match self {
            LightKind::Directional | LightKind::Spot => true,
            LightKind::Point => false,
        }
    }

    /// The maps its shadow takes: a point light's cube has six faces, the others one map.
    pub fn shadow_layers(self) -> u32 {
        match self {
            LightKind::Point => 6,
            LightKind::Directional | LightKind::Spot => 1,
        }
    }

    /// Whether the light has a cone (spot).
    pub fn has_cone(self) -> bool {
        match self {
            LightKind::Spot => true,
            LightKind::Point | LightKind::Directional => false,
        }
    }
}

/// One light: La, Ld, Ls and where it is. Every field is kept whatever the kind, so that
/// changing a light's kind in the panel and back loses nothing; the file writes the kind's own.
#[derive(Clone, Debug, PartialEq)]
pub struct Light {
    pub kind: LightKind,
    pub position: Vec3,
    /// Where the light travels (directional, spot); L = −normalize(direction).
    pub direction: Vec3,
    /// [kc, kl, kq]: att = 1 / (kc + kl·d + kq·d²), d the distance to the light.
    pub attenuation: [f32; 3],
    /// The spot's cone: full light within `inner_deg` of its axis, none beyond `outer_deg`.
    pub inner_deg: f32,
    pub outer_deg: f32,
    pub ambient: Srgb,
    pub diffuse: Srgb,
    pub specular: Srgb,
    /// What La, Ld and Ls are multiplied by (in the working colour space): above 1, a light
    /// brighter than white. 0 to [`MAX_INTENSITY`].
    pub intensity: f32,
    pub on: bool,
    /// What the panel calls it; empty for none.
    pub name: String,
    /// Whether objects between a point and the light keep its diffuse and specular light from
    /// the point (a shadow map); off, the light reaches everything, as it always did.
    pub shadows: bool,
    /// How the shadow map is made and read; kept while `shadows` is off.
    pub shadow: Shadow,
}

/// How a light's shadow map is made and read. The biases trade shadow acne (a surface
/// shadowing itself) for peter-panning (a lit gap where an object meets what it stands on).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Shadow {
    /// The side of the map in texels (each of a point light's six): a power of two from
    /// [`MIN_MAP_SIZE`] to [`MAX_MAP_SIZE`].
    pub map_size: u32,
    pub filter: ShadowFilter,
    /// A constant depth offset, as a share of the map's depth range (near to far).
    pub bias: f32,
    /// A depth offset that grows with the surface's slope to the light: this many map texels'
    /// width times tan θ (θ between N and L), so a tilted surface does not shadow itself.
    pub slope_bias: f32,
    /// The point looked up moves this far along its normal, in scene units.
    pub normal_bias: f32,
}

/// The largest biases a shadow takes: past them every shadow has left its object.
pub const MAX_SHADOW_BIAS: f32 = 1.0;
pub const MAX_SLOPE_BIAS: f32 = 100.0;
pub const MAX_NORMAL_BIAS: f32 = 10.0;

/// The smallest and largest shadow map sides.
pub const MIN_MAP_SIZE: u32 = 16;
pub const MAX_MAP_SIZE: u32 = 8192;

impl Default for Shadow {
    /// Chosen on the course's scene, its floor and a box standing on it: no acne, and the lit
    /// gap at the box's foot within 2 texels (docs/lighting.md, "Shadows", says how).
    fn default() -> Self {
        Shadow {
            map_size: 2048,
            filter: ShadowFilter::Pcf3,
            bias: 0.0005,
            slope_bias: 1.5,
            normal_bias: 0.02,
        }
    }
}

/// How a shadow map is read: one texel, or the share of lit texels around the point.
#[derive(
    Clone,
    Copy,
    Debug,
    PartialEq,
    Eq,
    Hash,
    Default,
    Serialize,
    Deserialize,
    strum::VariantArray,
    strum::IntoStaticStr,
)]
#[serde(rename_all = "snake_case")]
#[strum(serialize_all = "snake_case")]
pub enum ShadowFilter {
    /// The nearest texel: lit or not, edges in steps of a texel.
    Hard,
    /// 3 × 3 texels around the point, averaged.
    #[default]
    Pcf3,
    /// 5 × 5 texels.
    Pcf5,
    /// 16 taps on a Poisson disc of radius 2.5 texels.
    Poisson16,
}

impl ShadowFilter {
    pub const ALL: &'static [ShadowFilter] = <ShadowFilter as strum::VariantArray>::VARIANTS;

    /// As the file writes it: "pcf3".
    pub fn name(self) -> &'static str {
        self.into()
    }

    pub fn label(self) -> &'static str {
        match self {
            ShadowFilter::Hard => "Hard (1 texel)",
            ShadowFilter::Pcf3 => "PCF 3×3",
            ShadowFilter::Pcf5 => "PCF 5×5",
            ShadowFilter::Poisson16 => "Poisson disc (16)",
        }
    }

    /// The taps read, in texels from the point (the shader reads them from a table in its
    /// uniform, made of these).
    pub fn taps(self) -> Vec<[f32; 2]> {
        let grid = |r: i32| {
            (-r..=r)
                .flat_map(|y| (-r..=r).map(move |x| [x as f32, y as f32]))
                .collect()
        };
        match self {
            ShadowFilter::Hard => vec![[0.0, 0.0]],
            ShadowFilter::Pcf3 => grid(1),
            ShadowFilter::Pcf5 => grid(2),
            ShadowFilter::Poisson16 => POISSON16.iter().map(|p| p.map(|c| c * 2.5)).collect(),
        }
    }
}

/// 16 points on the unit disc, each at least 0.41 from the others: the best of 200 seeded
/// dart throws (Python's `random.Random(127)`).
pub const POISSON16: [[f32; 2]; 16] = [
    [0.7591, 0.2183],
    [-0.2881, -0.1227],
    [-0.4584, 0.2985],
    [-0.4764, -0.8410],
    [-0.3594, 0.9067],
    [0.2898, -0.1534],
    [0.8156, -0.2596],
    [-0.1472, -0.5924],
    [0.1503, 0.5096],
    [0.4654, -0.7808],
    [-0.7457, -0.3509],
    [0.5402, 0.6402],
    [0.0947, -0.9727],
    [-0.8627, 0.2106],
    [-0.7062, 0.6540],
    [0.2309, 0.9145],
];

pub const DEFAULT_POSITION: Vec3 = Vec3::new(10.0, 0.0, 10.0);
pub const DEFAULT_DIRECTION: Vec3 = Vec3::new(0.0, -1.0, 0.0);
pub const DEFAULT_ATTENUATION: [f32; 3] = [1.0, 0.0, 0.0];
pub const DEFAULT_CONE_DEG: [f32; 2] = [12.5, 17.5];
pub const DEFAULT_AMBIENT: Srgb = Srgb([0x64, 0x64, 0x64]);
/// The brightest a light may be, times its colours: the panel's slider and the file's check.
pub const MAX_INTENSITY: f32 = 1000.0;

impl Default for Light {
    /// The course's light: a white point light at (10, 0, 10), no attenuation.
    fn default() -> Self {
        Light {
            kind: LightKind::Point,
            position: DEFAULT_POSITION,
            direction: DEFAULT_DIRECTION,
            attenuation: DEFAULT_ATTENUATION,
            inner_deg: DEFAULT_CONE_DEG[0],
            outer_deg: DEFAULT_CONE_DEG[1],
            ambient: DEFAULT_AMBIENT,
            diffuse: Srgb::WHITE,
            specular: Srgb::WHITE,
            intensity: 1.0,
            on: true,
            name: String::new(),
            shadows: false,
            shadow: Shadow::default(),
        }
    }
}

impl Light {
    /// A new light of `kind` as the panel adds it: placed to light the course's scene, with no
    /// ambient share of its own (each light adds its La; the first light already gives the
    /// scene's, as OpenGL's lights after GL_LIGHT0 have none).
    pub fn new(kind: LightKind) -> Light {
        match kind {
            // In view of the course's camera, up and to the left.
            LightKind::Point => Light {
                position: Vec3::new(-2.0, 2.5, 2.0),
                ambient: Srgb::BLACK,
                ..Light::default()
            },
            LightKind::Directional => Light {
                kind,
                direction: Vec3::new(-1.0, -1.0, -1.0),
                ambient: Srgb::BLACK,
                diffuse: Srgb([0x60, 0x60, 0x70]),
                specular: Srgb([0x60, 0x60, 0x70]),
                ..Light::default()
            },
            // Above the floor between the sphere and the torus, in view, pointing down.
            LightKind::Spot => Light {
                kind,
                position: Vec3::new(0.0, 2.5, 1.0),
                direction: DEFAULT_DIRECTION,
                attenuation: [1.0, 0.09, 0.032],
                ambient: Srgb::BLACK,
                ..Light::default()
            },
        }
    }

    /// "Light 2 (spot)", or its name.
    pub fn title(&self, index: usize) -> String {
        if self.name.is_empty() {
            format!("Light {} ({})", index + 1, self.kind.name())
        } else {
            format!("{} ({})", self.name, self.kind.name())
        }
    }
}

/// A light as the scene file writes it: `kind`, then only the fields that kind takes.
#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct LightFile {
    #[serde(default)]
    kind: LightKind,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    position: Option<Vec3>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    direction: Option<Vec3>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    inner_deg: Option<f32>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    outer_deg: Option<f32>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    attenuation: Option<[f32; 3]>,
    #[serde(default = "default_ambient")]
    ambient: Srgb,
    #[serde(default = "white")]
    diffuse: Srgb,
    #[serde(default = "white")]
    specular: Srgb,
    /// Written only when not 1: files without it are what they were.
    #[serde(default = "one", skip_serializing_if = "is_one")]
    intensity: f32,
    #[serde(default = "yes")]
    on: bool,
    #[serde(default, skip_serializing_if = "String::is_empty")]
    name: String,
    /// Written only when on, `shadow` only when on or not the default: files without them
    /// are what they were.
    #[serde(default, skip_serializing_if = "is_false")]
    shadows: bool,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    shadow: Option<Shadow>,
}

fn is_false(b: &bool) -> bool {
    !*b
}

fn default_ambient() -> Srgb {
    DEFAULT_AMBIENT
}
fn white() -> Srgb {
    Srgb::WHITE
}
fn yes() -> bool {
    true
}
fn one() -> f32 {
    1.0
}
fn is_one(x: &f32) -> bool {
    *x == 1.0
}

impl TryFrom<LightFile> for Light {
    type Error = String;

    fn try_from(file: LightFile) -> Result<Light, String> {
        let kind = file.kind;
        let takes = match kind {
            LightKind::Point => "`position` and `attenuation`",
            LightKind::Directional => "`direction`",
            LightKind::Spot => {
                "`position`, `direction`, `inner_deg`, `outer_deg` and `attenuation`"
            }
        };
        for (field, given, allowed) in [
            ("position", file.position.is_some(), kind.has_position()),
            (
                "attenuation",
                file.attenuation.is_some(),
                kind.has_position(),
            ),
            ("direction", file.direction.is_some(), kind.has_direction()),
            ("inner_deg", file.inner_deg.is_some(), kind.has_cone()),
            ("outer_deg", file.outer_deg.is_some(), kind.has_cone()),
        ] {
            if given && !allowed {
                return Err(format!(
                    "a {} light has no field `{field}` (it takes {takes})",
                    kind.name()
                ));
            }
        }
        Ok(Light {
            kind,
            position: file.position.unwrap_or(DEFAULT_POSITION),
            direction: file.direction.unwrap_or(DEFAULT_DIRECTION),
            attenuation: file.attenuation.unwrap_or(DEFAULT_ATTENUATION),
            inner_deg: file.inner_deg.unwrap_or(DEFAULT_CONE_DEG[0]),
            outer_deg: file.outer_deg.unwrap_or(DEFAULT_CONE_DEG[1]),
            ambient: file.ambient,
            diffuse: file.diffuse,
            specular: file.specular,
            intensity: file.intensity,
            on: file.on,
            name: file.name,
            shadows: file.shadows,
            shadow: file.shadow.unwrap_or_default(),
        })
    }
}

impl From<Light> for LightFile {
    fn from(light: Light) -> LightFile {
        let kind = light.kind;
        LightFile {
            kind,
            position: kind.has_position().then_some(light.position),
            direction: kind.has_direction().then_some(light.direction),
            inner_deg: kind.has_cone().then_some(light.inner_deg),
            outer_deg: kind.has_cone().then_some(light.outer_deg),
            attenuation: kind.has_position().then_some(light.attenuation),
            ambient: light.ambient,
            diffuse: light.diffuse,
            specular: light.specular,
            intensity: light.intensity,
            on: light.on,
            name: light.name,
            shadows: light.shadows,
            shadow: (light.shadows || light.shadow != Shadow::default()).then_some(light.shadow),
        }
    }
}

impl Serialize for Light {
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        LightFile::from(self.clone()).serialize(serializer)
    }
}

impl<'de> Deserialize<'de> for Light {
    fn deserialize<D: serde::Deserializer<'de>>(deserializer: D) -> Result<Light, D::Error> {
        Light::try_from(LightFile::deserialize(deserializer)?).map_err(serde::de::Error::custom)
    }
}

/// The single light of scene files before lights were a list: a point light, and the
/// exponent every material without a shininess of its own takes.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub(super) struct OldLight {
    pub position: Vec3,
    pub ambient: Srgb,
    pub diffuse: Srgb,
    pub specular: Srgb,
    pub exponent: f32,
    pub attenuation: [f32; 3],
}

impl Default for OldLight {
    fn default() -> Self {
        OldLight {
            position: DEFAULT_POSITION,
            ambient: DEFAULT_AMBIENT,
            diffuse: Srgb::WHITE,
            specular: Srgb::WHITE,
            exponent: super::material::DEFAULT_SHININESS,
            attenuation: DEFAULT_ATTENUATION,
        }
    }
}

impl OldLight {
    pub fn light(&self) -> Light {
        Light {
            position: self.position,
            ambient: self.ambient,
            diffuse: self.diffuse,
            specular: self.specular,
            attenuation: self.attenuation,
            ..Light::default()
        }
    }
}

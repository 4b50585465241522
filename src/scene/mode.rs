//! The shading modes, each with its row of one table; how colours are handled; where the
//! vertex normals of parametric shapes come from.

use serde::{Deserialize, Serialize};

#[derive(
    Clone, Copy, Debug, PartialEq, Eq, Hash, Default, Serialize, Deserialize, strum::VariantArray,
)]
#[serde(rename_all = "snake_case")]
pub enum Shading {
    /// Ambient + diffuse + specular per fragment, specular from R·V.
    #[default]
    Phong,
    /// As Phong, specular from N·H with H the half vector.
    BlinnPhong,
    /// Phong terms per vertex, interpolated; texture sampled per fragment.
    Gouraud,
    /// One normal per triangle.
    Flat,
    /// The surface colour alone.
    Unlit,
    /// The world-space normal as a colour, N·0.5 + 0.5.
    Normals,
    Ambient,
    Diffuse,
    Specular,
}

/// Which specular term a shading mode shows: the angle its highlight is measured by.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SpecularTerm {
    /// max(R·V, 0)^n, R the light mirrored about N (Phong).
    ReflectionView,
    /// max(N·H, 0)^n, H the half vector between L and V (Blinn-Phong).
    NormalHalf,
    /// No highlight in this mode.
    None,
}

/// What a shading mode's pixels show.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Shows {
    /// The lights' terms (all or some of them) with the surface colour: the light changes it.
    Lighting,
    /// The surface colour C alone.
    Surface,
    /// The world-space normal as a colour, N·0.5 + 0.5 (not a colour: no colour handling).
    Normal,
}

/// Everything the program says and does per shading mode, in one table.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct ShadingInfo {
    /// The name the panels, pane labels and the lobe plot show.
    pub label: &'static str,
    /// What the mode does, in the course's terms (hover text).
    pub hover: &'static str,
    /// The shader's number for the mode: `MODE_*` in shaders/scene.wgsl (a test checks them).
    pub gpu_index: u32,
    pub specular: SpecularTerm,
    pub shows: Shows,
    /// Whether the lighting is worked out per vertex (the shader's `vs_gouraud`, with pipelines
    /// of its own), its terms interpolated across each triangle.
    pub per_vertex: bool,
    /// Whether each triangle is shaded with its face normal, not the interpolated one.
    pub face_normal: bool,
}

impl Shading {
    /// Every mode, in the order the panels list them.
    pub const ALL: &'static [Shading] = <Shading as strum::VariantArray>::VARIANTS;

    /// The mode's row of the table; a new mode does not compile until it has one.
    pub const fn info(self) -> ShadingInfo {
        use Shows::{Lighting, Normal, Surface};
        use SpecularTerm::{NormalHalf, ReflectionView};
        // (label, hover, gpu_index, specular, shows, per_vertex, face_normal)
        let (label, hover, gpu_index, specular, shows, per_vertex, face_normal) = match self {
            Shading::Phong => (
                "Phong",
                "Ambient + diffuse + specular per fragment, specular from R·V",
                0,
                ReflectionView,
                Lighting,
                false,
                false,
            ),
            Shading::BlinnPhong => (
                "Blinn-Phong",
                "As Phong, specular from N·H, H the half vector between L and V",
                1,
                NormalHalf,
                Lighting,
                false,
                false,
            ),
            Shading::Gouraud => (
                "Gouraud",
                "The Phong terms per vertex, interpolated across each triangle",
                2,
                ReflectionView,
                Lighting,
                true,
                false,
            ),
            Shading::Flat => (
                "Flat",
                "One normal per triangle: the facets show",
                3,
                ReflectionView,
                Lighting,
                false,
                true,
            ),
            Shading::Unlit => (
                "Unlit",
                "The surface colour C alone: the scene before lighting",
                4,
                SpecularTerm::None,
                Surface,
                false,
                false,
            ),
            Shading::Normals => (
                "Normals",
                "The world-space normal N as a colour, N·0.5 + 0.5",
                5,
                SpecularTerm::None,
                Normal,
                false,
                false,
            ),
            Shading::Ambient => (
                "Ambient only",
                "Σ Ka·La·C alone, over the lights (per colour channel)",
                6,
                SpecularTerm::None,
                Lighting,
                false,
                false,
            ),
            Shading::Diffuse => (
                "Diffuse only",
                "Σ att·spot · Kd·Ld·C · max(N·L, 0) alone, over the lights",
                7,
                SpecularTerm::None,
                Lighting,
                false,
                false,
            ),
            Shading::Specular => (
                "Specular only",
                "Σ att·spot · Ks·Ls · max(R·V, 0)^n alone, over the lights",
                8,
                ReflectionView,
                Lighting,
                false,
                false,
            ),
        };
        ShadingInfo {
            label,
            hover,
            gpu_index,
            specular,
            shows,
            per_vertex,
            face_normal,
        }
    }

    /// The mode's name as the panels, pane labels and the lobe plot show it.
    pub const fn label(self) -> &'static str {
        self.info().label
    }

    /// The specular term the mode shows, if any.
    pub const fn specular(self) -> SpecularTerm {
        self.info().specular
    }
}

/// How colours are handled.
#[derive(
    Clone, Copy, Debug, PartialEq, Eq, Hash, Default, Serialize, Deserialize, strum::VariantArray,
)]
#[serde(rename_all = "snake_case")]
pub enum ColorSpace {
    /// Decode sRGB inputs, light in linear, encode the result once.
    #[default]
    Linear,
    /// The course's arithmetic on stored values (byte / 255), written as is.
    Gamma,
}

/// Where the vertex normals come from.
#[derive(
    Clone, Copy, Debug, PartialEq, Eq, Hash, Default, Serialize, Deserialize, strum::VariantArray,
)]
#[serde(rename_all = "snake_case")]
pub enum NormalSource {
    /// The course's way: N = −(∂pos/∂s × ∂pos/∂t) by finite differences.
    #[default]
    FiniteDifference,
    /// The exact normal of the surface.
    Analytic,
}

/// What takes the lit value (after exposure) into the 0..1 a picture holds: at `None` the
/// course's clamp, exactly the pixels of before.
#[derive(
    Clone, Copy, Debug, PartialEq, Eq, Hash, Default, Serialize, Deserialize, strum::VariantArray,
)]
#[serde(rename_all = "snake_case")]
pub enum ToneMapping {
    /// Clamped to 0..1: whatever passes 1 is white (or a saturated channel).
    #[default]
    None,
    /// x / (1 + x) per channel.
    Reinhard,
    /// Narkowicz's 2015 fit of ACES filmic, clamped.
    Aces,
    /// AgX as three.js r160 to r180 draws it (its matrices and sigmoid polynomial).
    Agx,
    /// Khronos PBR Neutral: untouched below 0.76, compressed and desaturated above.
    KhronosNeutral,
}

impl ToneMapping {
    /// Every tone mapper, in the order the panel offers them.
    pub const ALL: &'static [ToneMapping] = <ToneMapping as strum::VariantArray>::VARIANTS;

    /// As the panels and pane labels name it.
    pub const fn label(self) -> &'static str {
        match self {
            ToneMapping::None => "None (clamp)",
            ToneMapping::Reinhard => "Reinhard",
            ToneMapping::Aces => "ACES (Narkowicz)",
            ToneMapping::Agx => "AgX",
            ToneMapping::KhronosNeutral => "Khronos PBR Neutral",
        }
    }

    pub const fn hover(self) -> &'static str {
        match self {
            ToneMapping::None => {
                "Each channel clamped to 0..1, as the course does: a highlight past 1 turns flat white"
            }
            ToneMapping::Reinhard => "x / (1 + x) per channel: never reaches 1, dims mid-tones",
            ToneMapping::Aces => {
                "Narkowicz's fit of the ACES filmic curve: contrasty, saturated highlights pass to white"
            }
            ToneMapping::Agx => {
                "AgX (as three.js draws it): a log encoding and a sigmoid; bright colours desaturate towards white"
            }
            ToneMapping::KhronosNeutral => {
                "Khronos PBR Neutral: values below 0.76 kept as they are, brighter ones compressed"
            }
        }
    }

    /// The shader's number for it: `TONE_*` in shaders/scene.wgsl (a test checks them).
    pub const fn gpu_index(self) -> u32 {
        match self {
            ToneMapping::None => 0,
            ToneMapping::Reinhard => 1,
            ToneMapping::Aces => 2,
            ToneMapping::Agx => 3,
            ToneMapping::KhronosNeutral => 4,
        }
    }
}

/// The exposure a scene may set, in stops (EV): the lit value is multiplied by 2^EV.
pub const EXPOSURE_EV_RANGE: std::ops::RangeInclusive<f32> = -10.0..=10.0;

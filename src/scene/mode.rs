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
    /// The world-space normal as a colour, N·0.5 + 0.5 (bent by a relief map where there is
    /// one).
    Normals,
    /// The world-space tangent T (along s) as a colour, T·0.5 + 0.5.
    Tangents,
    Ambient,
    Diffuse,
    Specular,
    /// Phong with its lobe scaled by (n + 2)/2 and multiplied by N·L: reflects Ks at normal
    /// incidence, whatever n.
    PhongNormalized,
    /// Blinn-Phong scaled by (n + 8)/8 and multiplied by N·L.
    BlinnPhongNormalized,
    /// The microfacet model of today's engines: GGX distribution, height-correlated Smith
    /// visibility, Schlick's Fresnel with F0 = Ks.
    Ggx,
}

/// A specular model: the term one light adds for the highlight (`brdf::specular` has the
/// maths, `specular()` in shaders/scene.wgsl the shader's).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize, strum::VariantArray)]
#[serde(rename_all = "snake_case")]
pub enum SpecularModel {
    /// Ks⊙Ls·max(R·V, 0)^n, R the light mirrored about N: the course's.
    Phong,
    /// Ks⊙Ls·max(N·H, 0)^n, H the half vector between L and V.
    BlinnPhong,
    /// Ks⊙Ls·(n + 2)/2·max(R·V, 0)^n·max(N·L, 0).
    PhongNormalized,
    /// Ks⊙Ls·(n + 8)/8·max(N·H, 0)^n·max(N·L, 0).
    BlinnPhongNormalized,
    /// Ls⊙π·D·Vis·F·max(N·L, 0).
    Ggx,
}

impl SpecularModel {
    pub const ALL: &'static [SpecularModel] = <SpecularModel as strum::VariantArray>::VARIANTS;

    /// Whether the highlight is measured with the half vector H (N·H), not R (R·V).
    pub const fn half_vector(self) -> bool {
        match self {
            SpecularModel::Phong | SpecularModel::PhongNormalized => false,
            SpecularModel::BlinnPhong
            | SpecularModel::BlinnPhongNormalized
            | SpecularModel::Ggx => true,
        }
    }

    /// Whether its term falls with N·L: the course's two do not, so their albedo grows without
    /// bound toward grazing incidence (it is infinite at 90°).
    pub const fn falls_with_n_dot_l(self) -> bool {
        match self {
            SpecularModel::Phong | SpecularModel::BlinnPhong => false,
            SpecularModel::PhongNormalized
            | SpecularModel::BlinnPhongNormalized
            | SpecularModel::Ggx => true,
        }
    }

    /// The shading mode that shows this model.
    pub const fn shading(self) -> Shading {
        match self {
            SpecularModel::Phong => Shading::Phong,
            SpecularModel::BlinnPhong => Shading::BlinnPhong,
            SpecularModel::PhongNormalized => Shading::PhongNormalized,
            SpecularModel::BlinnPhongNormalized => Shading::BlinnPhongNormalized,
            SpecularModel::Ggx => Shading::Ggx,
        }
    }

    pub const fn label(self) -> &'static str {
        self.shading().label()
    }
}

/// The Shading panel's groups of modes.
#[derive(Clone, Copy, Debug, PartialEq, Eq, strum::VariantArray)]
pub enum ShadingGroup {
    /// The course's modes and its views of one term.
    Course,
    /// Phong and Blinn-Phong scaled to conserve energy.
    Normalized,
    /// GGX.
    PhysicallyBased,
}

impl ShadingGroup {
    pub const ALL: &'static [ShadingGroup] = <ShadingGroup as strum::VariantArray>::VARIANTS;

    pub const fn label(self) -> &'static str {
        match self {
            ShadingGroup::Course => "The course",
            ShadingGroup::Normalized => "Normalized",
            ShadingGroup::PhysicallyBased => "Physically based",
        }
    }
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
    /// The world-space tangent as a colour, T·0.5 + 0.5 (no colour handling either).
    Tangent,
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
    /// The specular model its highlight comes from; None where it shows none.
    pub specular: Option<SpecularModel>,
    pub group: ShadingGroup,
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
        use Shows::{Lighting, Normal, Surface, Tangent};
        const NONE: Option<SpecularModel> = None;
        const PHONG: Option<SpecularModel> = Some(SpecularModel::Phong);
        // (label, hover, gpu_index, specular, shows, per_vertex, face_normal)
        let (label, hover, gpu_index, specular, shows, per_vertex, face_normal) = match self {
            Shading::Phong => (
                "Phong",
                "Ambient + diffuse + specular per fragment, specular from R·V",
                0,
                PHONG,
                Lighting,
                false,
                false,
            ),
            Shading::BlinnPhong => (
                "Blinn-Phong",
                "As Phong, specular from N·H, H the half vector between L and V",
                1,
                Some(SpecularModel::BlinnPhong),
                Lighting,
                false,
                false,
            ),
            Shading::Gouraud => (
                "Gouraud",
                "The Phong terms per vertex, interpolated across each triangle",
                2,
                PHONG,
                Lighting,
                true,
                false,
            ),
            Shading::Flat => (
                "Flat",
                "One normal per triangle: the facets show",
                3,
                PHONG,
                Lighting,
                false,
                true,
            ),
            Shading::Unlit => (
                "Unlit",
                "The surface colour C alone: the scene before lighting",
                4,
                NONE,
                Surface,
                false,
                false,
            ),
            Shading::Normals => (
                "Normals",
                "The world-space normal N as a colour, N·0.5 + 0.5 (bent by the relief map where there is one)",
                5,
                NONE,
                Normal,
                false,
                false,
            ),
            Shading::Tangents => (
                "Tangents",
                "The world-space tangent T (along s, where a relief map's x points) as a colour, T·0.5 + 0.5",
                12,
                NONE,
                Tangent,
                false,
                false,
            ),
            Shading::Ambient => (
                "Ambient only",
                "Σ Ka·La·C alone, over the lights (per colour channel)",
                6,
                NONE,
                Lighting,
                false,
                false,
            ),
            Shading::Diffuse => (
                "Diffuse only",
                "Σ att·spot · Kd·Ld·C · max(N·L, 0) alone, over the lights",
                7,
                NONE,
                Lighting,
                false,
                false,
            ),
            Shading::Specular => (
                "Specular only",
                "Σ att·spot · Ks·Ls · max(R·V, 0)^n alone, over the lights",
                8,
                PHONG,
                Lighting,
                false,
                false,
            ),
            Shading::PhongNormalized => (
                "Normalized Phong",
                "Phong's lobe scaled by (n + 2)/2 and multiplied by N·L: it reflects Ks at normal incidence whatever n",
                9,
                Some(SpecularModel::PhongNormalized),
                Lighting,
                false,
                false,
            ),
            Shading::BlinnPhongNormalized => (
                "Normalized Blinn-Phong",
                "Blinn-Phong's lobe scaled by (n + 8)/8 and multiplied by N·L (an approximation: it can reflect more than it receives)",
                10,
                Some(SpecularModel::BlinnPhongNormalized),
                Lighting,
                false,
                false,
            ),
            Shading::Ggx => (
                "GGX",
                "Microfacets: the GGX distribution D, the height-correlated Smith visibility, Schlick's Fresnel with F0 = Ks; its width α is the roughness (from n until set)",
                11,
                Some(SpecularModel::Ggx),
                Lighting,
                false,
                false,
            ),
        };
        let group = match self {
            Shading::PhongNormalized | Shading::BlinnPhongNormalized => ShadingGroup::Normalized,
            Shading::Ggx => ShadingGroup::PhysicallyBased,
            Shading::Phong
            | Shading::BlinnPhong
            | Shading::Gouraud
            | Shading::Flat
            | Shading::Unlit
            | Shading::Normals
            | Shading::Tangents
            | Shading::Ambient
            | Shading::Diffuse
            | Shading::Specular => ShadingGroup::Course,
        };
        ShadingInfo {
            label,
            hover,
            gpu_index,
            specular,
            group,
            shows,
            per_vertex,
            face_normal,
        }
    }

    /// The mode's name as the panels, pane labels and the lobe plot show it.
    pub const fn label(self) -> &'static str {
        self.info().label
    }

    /// The specular model the mode shows, if any.
    pub const fn specular(self) -> Option<SpecularModel> {
        self.info().specular
    }

    /// The specular model its lighting is worked out with: its own, or the course's Phong
    /// (the modes that show no highlight still light with it).
    pub const fn lit_by(self) -> SpecularModel {
        match self.info().specular {
            Some(model) => model,
            None => SpecularModel::Phong,
        }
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

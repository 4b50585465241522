//! The CPU reference of every shading mode: the same maths as `shaders/scene.wgsl`, line for
//! line. Tests compare the renderer's pixels with it; keep the two in sync.

use glam::Vec3;

use crate::brdf::{self, Lobe, Microfacet};
use crate::color::{linear_to_srgb, srgb_to_linear};
use crate::scene::{
    ColorSpace, Light, LightKind, Material, Scene, Shading, Shows, SpecularModel, Srgb, ToneMapping,
};
use crate::tone::{exposure_scale, tone_map};

/// A stored (sRGB-encoded) value as the lighting works with it: linear, or as is for `gamma`.
pub fn to_working(stored: Vec3, space: ColorSpace) -> Vec3 {
    match space {
        ColorSpace::Linear => stored.map(srgb_to_linear),
        ColorSpace::Gamma => stored,
    }
}

/// A lit colour as it is stored in the image: clamped to 0..1, then encoded once for `linear`.
pub fn to_stored(working: Vec3, space: ColorSpace) -> Vec3 {
    let clamped = working.clamp(Vec3::ZERO, Vec3::ONE);
    match space {
        ColorSpace::Linear => clamped.map(linear_to_srgb),
        ColorSpace::Gamma => clamped,
    }
}

/// The largest value a half float holds: what a radiance output (an EXR capture's float
/// target) holds at most, never infinity.
pub const RADIANCE_MAX: f32 = 65504.0;

/// What a lit mode's value passes through to become the stored colour: the exposure, the tone
/// mapper, then the colour space's clamp and encoding. The unlit modes skip the first two. A
/// radiance output (EXR captures) stops after the exposure.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Output {
    pub space: ColorSpace,
    /// 2^exposure_ev.
    pub exposure: f32,
    pub tone_mapping: ToneMapping,
    /// The value after exposure, unclamped (at most [`RADIANCE_MAX`]) and not encoded: what a
    /// float target holds.
    pub radiance: bool,
}

impl Output {
    pub fn of(scene: &Scene) -> Output {
        Output {
            space: scene.color_space,
            exposure: exposure_scale(scene.exposure_ev),
            tone_mapping: scene.tone_mapping,
            radiance: false,
        }
    }

    /// What an EXR capture of `scene` holds.
    pub fn radiance(scene: &Scene) -> Output {
        Output {
            radiance: true,
            ..Output::of(scene)
        }
    }

    /// The course's output in `space`: no exposure, clamped.
    pub fn plain(space: ColorSpace) -> Output {
        Output {
            space,
            exposure: 1.0,
            tone_mapping: ToneMapping::None,
            radiance: false,
        }
    }

    /// An unlit value (the surface colour) as the output holds it.
    pub fn unlit(&self, working: Vec3) -> Vec3 {
        if self.radiance {
            return working.min(Vec3::splat(RADIANCE_MAX));
        }
        to_stored(working, self.space)
    }

    /// A colour made for the screen (stored values: normals, false colour) as the output holds
    /// it: as it is, or the working value it stands for in a radiance output.
    pub fn shown(&self, stored: Vec3) -> Vec3 {
        if self.radiance {
            return to_working(stored, self.space);
        }
        stored
    }

    /// A lit value after exposure, before tone mapping: what an HDR capture holds.
    pub fn exposed(&self, working: Vec3) -> Vec3 {
        working * self.exposure
    }

    /// A lit value as the picture stores it.
    pub fn lit(&self, working: Vec3) -> Vec3 {
        if self.radiance {
            return self.exposed(working).min(Vec3::splat(RADIANCE_MAX));
        }
        to_stored(
            tone_map(self.tone_mapping, self.exposed(working)),
            self.space,
        )
    }
}

pub fn color_to_working(color: Srgb, space: ColorSpace) -> Vec3 {
    to_working(Vec3::from(color.to_unit()), space)
}

/// One light in the working colour space, as the shader's uniform holds it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Source {
    pub kind: LightKind,
    pub position: Vec3,
    /// Unit; where the light travels.
    pub direction: Vec3,
    pub ambient: Vec3,
    pub diffuse: Vec3,
    pub specular: Vec3,
    pub attenuation: [f32; 3],
    /// cos of the spot's inner and outer half angles.
    pub cos_inner: f32,
    pub cos_outer: f32,
}

impl Source {
    /// This light at a point that `visibility` of it reaches (0 in its shadow, 1 lit): in
    /// shadow only its ambient term is left.
    pub fn reaching(&self, visibility: f32) -> Source {
        Source {
            diffuse: self.diffuse * visibility,
            specular: self.specular * visibility,
            ..*self
        }
    }

    pub fn new(light: &Light, space: ColorSpace) -> Source {
        Source {
            kind: light.kind,
            position: light.position,
            direction: light.direction.normalize_or_zero(),
            ambient: color_to_working(light.ambient, space) * light.intensity,
            diffuse: color_to_working(light.diffuse, space) * light.intensity,
            specular: color_to_working(light.specular, space) * light.intensity,
            attenuation: light.attenuation,
            cos_inner: light.inner_deg.to_radians().cos(),
            cos_outer: light.outer_deg.to_radians().cos(),
        }
    }
}

/// The lights that are on, in the working colour space: what one frame is lit by.
#[derive(Clone, Debug, PartialEq)]
pub struct Lighting {
    pub sources: Vec<Source>,
}

impl Lighting {
    pub fn new(lights: &[Light], space: ColorSpace) -> Lighting {
        Lighting {
            sources: lights
                .iter()
                .filter(|l| l.on)
                .map(|l| Source::new(l, space))
                .collect(),
        }
    }
}

/// A material's reflectances Ka, Kd, Ks, shininess n and GGX's α: used as they are in both
/// colour spaces.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Reflectance {
    pub ambient: Vec3,
    pub diffuse: Vec3,
    pub specular: Vec3,
    pub shininess: f32,
    /// The roughness, or the one n stands for.
    pub alpha: f32,
}

impl Reflectance {
    pub fn of(material: &Material) -> Reflectance {
        Reflectance {
            ambient: material.ambient,
            diffuse: material.diffuse,
            specular: material.specular,
            shininess: material.shininess,
            alpha: material.alpha(),
        }
    }

    /// Its highlight under `model`.
    pub fn lobe(&self, model: SpecularModel) -> Lobe {
        Lobe {
            model,
            shininess: self.shininess,
            alpha: self.alpha,
        }
    }

    /// Ka = Kd = Ks = 1 with exponent n: the course's material.
    pub fn white(shininess: f32) -> Reflectance {
        Reflectance {
            ambient: Vec3::ONE,
            diffuse: Vec3::ONE,
            specular: Vec3::ONE,
            shininess,
            alpha: crate::scene::alpha_from_shininess(shininess),
        }
    }
}

/// The lights' contribution at one point, summed over the lights, before the surface colour
/// multiplies in: colour = ambient ⊙ C + diffuse ⊙ C + specular.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LightTerms {
    pub ambient: Vec3,
    pub diffuse: Vec3,
    pub specular: Vec3,
}

/// The cosine the specular term raises to the power n, for unit N, L and V: R·V with R the light
/// mirrored about the normal ([`brdf::reflect`]), or N·H with H halfway between L and V
/// ([`brdf::half_vector`]).
pub fn mirror_cosine(n: Vec3, l: Vec3, v: Vec3, blinn: bool) -> f32 {
    if blinn {
        n.dot(brdf::half_vector(l, v))
    } else {
        brdf::reflect(n, l).dot(v)
    }
}

/// L, the unit vector from `p` towards the light, and att · spot, the share of Ld and Ls that
/// reaches `p`: 1 / (kc + kl·d + kq·d²) (1 for a directional light) times the spot's cone
/// factor (1 for a point or directional light).
pub fn incidence(source: &Source, p: Vec3) -> (Vec3, f32) {
    match source.kind {
        LightKind::Directional => (-source.direction, 1.0),
        LightKind::Point | LightKind::Spot => {
            let to_light = source.position - p;
            let d = to_light.length();
            let l = to_light / d;
            let [kc, kl, kq] = source.attenuation;
            let att = 1.0 / (kc + kl * d + kq * d * d).max(1e-6);
            let spot = match source.kind {
                LightKind::Spot => ((l.dot(-source.direction) - source.cos_outer)
                    / (source.cos_inner - source.cos_outer))
                    .clamp(0.0, 1.0),
                LightKind::Point | LightKind::Directional => 1.0,
            };
            (l, att * spot)
        }
    }
}

/// One light's part of the lighting at one point: the vectors and factors of the course's
/// formula, and the three terms they give (before the surface colour C multiplies in).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LightDetail {
    /// Unit, from the point towards the light.
    pub l: Vec3,
    /// Unit: R = 2(N·L)N − L for the R·V models, H = normalize(L + V) for the others.
    pub mirror: Vec3,
    /// To the light; None for a directional light.
    pub distance: Option<f32>,
    /// 1 / (kc + kl·d + kq·d²); 1 for a directional light.
    pub attenuation: f32,
    /// The spot's cone factor; 1 for a point or directional light.
    pub spot: f32,
    pub n_dot_l: f32,
    /// R·V or N·H: what is raised to the power n (and GGX's D takes).
    pub cosine: f32,
    /// GGX's D, Vis and F; None for the Phong models.
    pub microfacet: Option<Microfacet>,
    pub terms: LightTerms,
}

/// One light's part of [`light_terms`] at `p` with unit normal `n`, seen along unit `v` (from
/// `p` towards the eye), its highlight from `model`.
pub fn light_detail(
    source: &Source,
    k: &Reflectance,
    n: Vec3,
    p: Vec3,
    v: Vec3,
    model: SpecularModel,
) -> LightDetail {
    let (l, w) = incidence(source, p);
    let (distance, attenuation, spot) = match source.kind {
        LightKind::Directional => (None, 1.0, 1.0),
        LightKind::Point | LightKind::Spot => {
            let d = source.position.distance(p);
            let [kc, kl, kq] = source.attenuation;
            let att = 1.0 / (kc + kl * d + kq * d * d).max(1e-6);
            (Some(d), att, w / att)
        }
    };
    let n_dot_l = n.dot(l);
    let highlight = brdf::specular(&k.lobe(model), k.specular, n, l, v);
    // In the shader's order (the course's Phong: w·Ls·(R·V)^n·Ks).
    let specular = if n_dot_l > 0.0 {
        w * source.specular * highlight.lobe * highlight.tint
    } else {
        Vec3::ZERO
    };
    LightDetail {
        l,
        mirror: highlight.mirror,
        distance,
        attenuation,
        spot,
        n_dot_l,
        cosine: highlight.cosine,
        microfacet: highlight.microfacet,
        terms: LightTerms {
            ambient: k.ambient * source.ambient,
            diffuse: w * source.diffuse * n_dot_l.max(0.0) * k.diffuse,
            specular,
        },
    }
}

impl LightTerms {
    pub const ZERO: LightTerms = LightTerms {
        ambient: Vec3::ZERO,
        diffuse: Vec3::ZERO,
        specular: Vec3::ZERO,
    };

    fn add(self, other: LightTerms) -> LightTerms {
        LightTerms {
            ambient: self.ambient + other.ambient,
            diffuse: self.diffuse + other.diffuse,
            specular: self.specular + other.specular,
        }
    }

    /// The working colour `mode` makes of these terms and the surface colour C (the shader's
    /// `switch frame.mode`; not for `normals`, which shows no colour).
    pub fn colour(&self, mode: Shading, c: Vec3) -> Vec3 {
        match mode {
            Shading::Phong
            | Shading::BlinnPhong
            | Shading::Flat
            | Shading::Gouraud
            | Shading::PhongNormalized
            | Shading::BlinnPhongNormalized
            | Shading::Ggx => self.ambient * c + self.diffuse * c + self.specular,
            Shading::Unlit | Shading::Normals | Shading::Tangents => c,
            Shading::Ambient => self.ambient * c,
            Shading::Diffuse => self.diffuse * c,
            Shading::Specular => self.specular,
        }
    }
}

/// The terms at world position `p` with unit normal `n`, over every light, the highlight from
/// `model`.
pub fn light_terms(
    lighting: &Lighting,
    k: &Reflectance,
    n: Vec3,
    p: Vec3,
    eye: Vec3,
    model: SpecularModel,
) -> LightTerms {
    let v = (eye - p).normalize();
    lighting
        .sources
        .iter()
        .map(|source| light_detail(source, k, n, p, v, model).terms)
        .fold(LightTerms::ZERO, LightTerms::add)
}

/// Everything a fragment's colour depends on.
#[derive(Clone, Copy, Debug)]
pub struct Fragment {
    /// The surface colour C, in the working space.
    pub surface: Vec3,
    /// Unit normal (the face normal for `flat`), bent by the relief map where there is one.
    pub normal: Vec3,
    pub position: Vec3,
    /// The unit tangent T (what `tangents` shows); zero where it has no direction.
    pub tangent: Vec3,
}

/// The stored colour (0..1, what the image holds) of a fragment shaded per fragment.
/// `gouraud` is evaluated by [`gouraud_vertex`] and [`gouraud_fragment`].
pub fn shade(
    mode: Shading,
    output: &Output,
    lighting: &Lighting,
    k: &Reflectance,
    eye: Vec3,
    f: &Fragment,
) -> Vec3 {
    let terms = || light_terms(lighting, k, f.normal, f.position, eye, mode.lit_by());
    match mode.info().shows {
        // Written as is: not a colour, so no colour handling.
        Shows::Normal => output.shown(normal_colour(f.normal)),
        Shows::Tangent => output.shown(normal_colour(f.tangent)),
        Shows::Surface => output.unlit(f.surface),
        Shows::Lighting => output.lit(terms().colour(mode, f.surface)),
    }
}

/// A unit normal as the normals mode shows it (and a tangent as the tangents mode does):
/// N·0.5 + 0.5, clamped.
pub fn normal_colour(n: Vec3) -> Vec3 {
    (n * 0.5 + Vec3::splat(0.5)).clamp(Vec3::ZERO, Vec3::ONE)
}

/// Gouraud, per vertex: the light terms (without C), which the rasteriser interpolates.
pub fn gouraud_vertex(
    lighting: &Lighting,
    k: &Reflectance,
    eye: Vec3,
    normal: Vec3,
    position: Vec3,
) -> LightTerms {
    light_terms(lighting, k, normal, position, eye, SpecularModel::Phong)
}

/// Gouraud, per fragment: interpolated terms and the surface colour sampled here.
pub fn gouraud_fragment(output: &Output, terms: &LightTerms, surface: Vec3) -> Vec3 {
    output.lit(terms.ambient * surface + terms.diffuse * surface + terms.specular)
}

/// How much of a footprint `width` wide centred on `x` lies on the odd cells of a row of unit
/// cells (the box filter of the row's square wave). The shader's `odd_share`, line for line.
pub fn odd_share(x: f32, width: f32) -> f32 {
    let (a, b) = (x - 0.5 * width, x + 0.5 * width);
    if a.floor() == b.floor() || width < 1e-6 {
        // Within one cell: exactly 0 or 1.
        return if x - 2.0 * (x * 0.5).floor() >= 1.0 {
            1.0
        } else {
            0.0
        };
    }
    // The odd cells' length in 0..t.
    let odd = |t: f32| {
        let half = t * 0.5;
        half.floor() + (2.0 * (half - half.floor()) - 1.0).max(0.0)
    };
    ((odd(b) - odd(a)) / width).clamp(0.0, 1.0)
}

/// The share of a pixel's footprint (its extent in (s, t)) on which the checkerboard shows
/// `other`: 0 or 1 inside a cell, between at its edges. The shader filters the same way.
pub fn checker_other_share(cells: [u32; 2], uv: [f32; 2], footprint: [f32; 2]) -> f32 {
    let [cs, ct] = cells.map(|c| c as f32);
    let a = odd_share(uv[0] * cs, footprint[0] * cs);
    let b = odd_share(uv[1] * ct, footprint[1] * ct);
    a + b - 2.0 * a * b
}

/// The checkerboard: true where `other` shows (the filter with no footprint).
pub fn checker_is_other(cells: [u32; 2], uv: [f32; 2]) -> bool {
    checker_other_share(cells, uv, [0.0; 2]) == 1.0
}

/// A light of value 1 (Ks = 1, no attenuation) along `l`, on a surface at the origin facing
/// +z, seen along `v`: the specular term `light_detail` gives, so the plots show what the
/// renderer does.
fn term_seen(lobe: &Lobe, ks: Vec3, l: Vec3, v: Vec3) -> Vec3 {
    let source = Source {
        kind: LightKind::Directional,
        position: l,
        direction: -l,
        ambient: Vec3::ZERO,
        diffuse: Vec3::ZERO,
        specular: Vec3::ONE,
        attenuation: [1.0, 0.0, 0.0],
        cos_inner: 0.0,
        cos_outer: 0.0,
    };
    let k = Reflectance {
        specular: ks,
        shininess: lobe.shininess,
        alpha: lobe.alpha,
        ..Reflectance::white(lobe.shininess)
    };
    light_detail(&source, &k, Vec3::Z, Vec3::ZERO, v, lobe.model)
        .terms
        .specular
}

/// The term (Ks = 1) with the light straight above and the eye `theta` radians from R = N in
/// the plane of incidence.
fn from_mirror(lobe: &Lobe, theta: f32) -> f32 {
    let to_eye = Vec3::new(theta.sin(), 0.0, theta.cos());
    term_seen(lobe, Vec3::ONE, Vec3::Z, to_eye).x
}

/// `from_mirror` as a share of `peak`, 0 where there is no peak.
fn share(lobe: &Lobe, theta: f32, peak: f32) -> f32 {
    if peak > 0.0 {
        from_mirror(lobe, theta) / peak
    } else {
        0.0
    }
}

/// The specular lobe as a share of its peak, with the light straight above (R = N) and the eye
/// `angle_deg` away from R in the plane of incidence (Ks = 1): the one axis every model is
/// plotted on, so that the highlights' widths compare. Phong's R·V is cos of that angle; the
/// N·H models' N·H is cos of half of it (H lies halfway between L and V).
pub fn specular_lobe(lobe: &Lobe, angle_deg: f32) -> f32 {
    share(lobe, angle_deg.to_radians(), from_mirror(lobe, 0.0))
}

/// The specular term (light of value 1) for light arriving `incidence_deg` from the normal and
/// the eye `outgoing_deg` from it in the plane of incidence, positive on the mirror's side: the
/// physical lobe plot's curve.
pub fn lobe_at_incidence(lobe: &Lobe, ks: Vec3, incidence_deg: f32, outgoing_deg: f32) -> Vec3 {
    let (si, ci) = incidence_deg.to_radians().sin_cos();
    let (so, co) = outgoing_deg.to_radians().sin_cos();
    term_seen(lobe, ks, Vec3::new(-si, 0.0, ci), Vec3::new(so, 0.0, co))
}

/// Where the lobe falls to half its peak, in degrees from the mirror direction (bisection on
/// [`specular_lobe`]): the highlight's half width, on the common axis (for the N·H models twice
/// the angle between N and H there; up to 180°).
pub fn half_intensity_angle(lobe: &Lobe) -> f32 {
    let peak = from_mirror(lobe, 0.0);
    let (mut inside, mut outside) = (0.0f32, 180.0f32);
    for _ in 0..40 {
        let middle = 0.5 * (inside + outside);
        if share(lobe, middle.to_radians(), peak) >= 0.5 {
            inside = middle;
        } else {
            outside = middle;
        }
    }
    0.5 * (inside + outside)
}

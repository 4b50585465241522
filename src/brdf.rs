//! The specular models side by side: each one's term for one light (the CPU twin of
//! `specular()` in shaders/scene.wgsl, which `shading` lights with) and its directional albedo,
//! integrated numerically (the albedo plot, the energy audit and `lightbench albedo`).
//!
//! Every model's term for a light of value Ls is `Ls · lobe · tint` (times att·spot): `lobe` a
//! number, `tint` Ks or, for GGX, the Fresnel term F. The light's value is π times its
//! irradiance (the course's convention for the diffuse term, as three.js has it), so the BRDF
//! is f_s = lobe · tint / (π · cos θ_i).

use std::f32::consts::PI;

use glam::Vec3;

use crate::scene::SpecularModel;

/// A material's highlight under one model.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Lobe {
    pub model: SpecularModel,
    /// n, the exponent of the Phong models.
    pub shininess: f32,
    /// GGX's α: the material's roughness, or the one its shininess stands for.
    pub alpha: f32,
}

impl Lobe {
    /// `model` with exponent `n`, α from n.
    pub fn from_shininess(model: SpecularModel, n: f32) -> Lobe {
        Lobe {
            model,
            shininess: n,
            alpha: crate::scene::alpha_from_shininess(n),
        }
    }
}

/// GGX's factors at one point.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct Microfacet {
    /// The distribution of microfacet normals at H: α²/(π((N·H)²(α² − 1) + 1)²).
    pub d: f32,
    /// The height-correlated Smith visibility, G/(4·N·L·N·V).
    pub vis: f32,
    /// Schlick's Fresnel, Ks + (1 − Ks)(1 − V·H)^5.
    pub f: Vec3,
}

/// One light's specular term at one point, before the light's value and att·spot multiply in.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SpecularDetail {
    /// Unit: R = 2(N·L)N − L for the R·V models, H = normalize(L + V) for the others.
    pub mirror: Vec3,
    /// R·V or N·H: what the exponent raises (GGX's D takes N·H too).
    pub cosine: f32,
    /// The term's number: max(R·V, 0)^n, (n + 2)/2·max(R·V, 0)^n·N·L, ..., π·D·Vis·N·L.
    pub lobe: f32,
    /// What colours it: Ks, or GGX's F.
    pub tint: Vec3,
    /// GGX's D, Vis and F; None for the Phong models.
    pub microfacet: Option<Microfacet>,
}

impl SpecularDetail {
    /// The term for a light of value 1: lobe · tint.
    pub fn value(&self) -> Vec3 {
        self.lobe * self.tint
    }
}

/// R = 2(N·L)N − L, the light mirrored about the normal: the one place the reflection is
/// written in Rust.
pub fn reflect(n: Vec3, l: Vec3) -> Vec3 {
    2.0 * n.dot(l) * n - l
}

/// H = normalize(L + V), halfway between the light and the eye.
pub fn half_vector(l: Vec3, v: Vec3) -> Vec3 {
    (l + v).normalize()
}

/// GGX's distribution of microfacet normals at `n_dot_h` for width `alpha`:
/// α²/(π((N·H)²(α² − 1) + 1)²). Over the hemisphere ∫ D (N·H) dω = 1.
pub fn ggx_distribution(alpha: f32, n_dot_h: f32) -> f32 {
    let a2 = alpha * alpha;
    let spread = n_dot_h * n_dot_h * (a2 - 1.0) + 1.0;
    a2 / (PI * spread * spread)
}

/// `x^5`, as Schlick's Fresnel raises 1 − V·H (multiplied out: the shader does the same).
fn fifth(x: f32) -> f32 {
    let x2 = x * x;
    x2 * x2 * x
}

/// The specular term at unit normal `n` with unit `l` towards the light and `v` towards the
/// eye, for specular reflectance `ks`. Zero where N·L ≤ 0 (and for GGX where N·V ≤ 0).
pub fn specular(lobe: &Lobe, ks: Vec3, n: Vec3, l: Vec3, v: Vec3) -> SpecularDetail {
    let n_dot_l = n.dot(l);
    let exponent = lobe.shininess;
    // The Phong models' power of the cosine, 0 where the cosine is not positive.
    let power = |cosine: f32| {
        if cosine > 0.0 {
            cosine.powf(exponent)
        } else {
            0.0
        }
    };
    let plain = |mirror: Vec3, cosine: f32, lobe: f32| SpecularDetail {
        mirror,
        cosine,
        lobe,
        tint: ks,
        microfacet: None,
    };
    let r = reflect(n, l);
    let h = half_vector(l, v);
    let detail = match lobe.model {
        SpecularModel::Phong => {
            let c = r.dot(v);
            plain(r, c, power(c))
        }
        SpecularModel::BlinnPhong => {
            let c = n.dot(h);
            plain(h, c, power(c))
        }
        SpecularModel::PhongNormalized => {
            let c = r.dot(v);
            plain(r, c, (exponent + 2.0) * 0.5 * power(c) * n_dot_l)
        }
        SpecularModel::BlinnPhongNormalized => {
            let c = n.dot(h);
            plain(h, c, (exponent + 8.0) * 0.125 * power(c) * n_dot_l)
        }
        SpecularModel::Ggx => {
            let n_dot_h = n.dot(h);
            let n_dot_v = n.dot(v);
            let a2 = lobe.alpha * lobe.alpha;
            let d = ggx_distribution(lobe.alpha, n_dot_h);
            let vis = 0.5
                / (n_dot_l * (n_dot_v * n_dot_v * (1.0 - a2) + a2).sqrt()
                    + n_dot_v * (n_dot_l * n_dot_l * (1.0 - a2) + a2).sqrt());
            let f = ks + (Vec3::ONE - ks) * fifth(1.0 - v.dot(h).max(0.0));
            if n_dot_v > 0.0 {
                SpecularDetail {
                    mirror: h,
                    cosine: n_dot_h,
                    lobe: PI * d * vis * n_dot_l,
                    tint: f,
                    microfacet: Some(Microfacet { d, vis, f }),
                }
            } else {
                plain(h, n_dot_h, 0.0)
            }
        }
    };
    if n_dot_l > 0.0 {
        detail
    } else {
        SpecularDetail {
            lobe: 0.0,
            ..detail
        }
    }
}

/// The quadrature's steps: over the warped cosine, and over half a turn of φ (the integrand is
/// symmetric about the plane of incidence). Within a Monte Carlo estimate's error bars for
/// every model (tests/suite/brdf.rs), and a curve of 46 angles in about a millisecond.
const STEPS_U: usize = 40;
const STEPS_PHI: usize = 24;

/// The incidence the albedo is taken at for 90°: the models that fall with N·L have their
/// limit there (0/0 at 90° itself).
const GRAZING_DEG: f32 = 89.99;

/// ρ_s(θ_i), the directional albedo of the specular term per channel: the share of the light
/// arriving at `incidence_deg` from the normal that the highlight sends back out, ∫ f_s cos θ_o
/// dω_o over the hemisphere, f_s = lobe · tint / (π cos θ_i). None where it is unbounded (the
/// course's models at 90°).
///
/// Integrated on a grid warped to the lobe, so that a sharp highlight (n 10000) is as exact as
/// a broad one: for the R·V models over cos^(n+1) of the angle from R, for the N·H models
/// over cos^(n+1) of the angle from N to H, for GGX over D's own distribution of H.
pub fn albedo(lobe: &Lobe, ks: Vec3, incidence_deg: f32) -> Option<Vec3> {
    if incidence_deg >= 90.0 && !lobe.model.falls_with_n_dot_l() {
        return None;
    }
    let theta = incidence_deg.clamp(0.0, GRAZING_DEG).to_radians();
    let (sin_i, cos_i) = theta.sin_cos();
    let n = Vec3::Z;
    let l = Vec3::new(-sin_i, 0.0, cos_i);
    let exponent = lobe.shininess;
    let a2 = lobe.alpha * lobe.alpha;
    // The warp's axis, and per (u, φ) cell its direction and the weight it stands for (the
    // integral of the warp's density over the cell's share of the sphere).
    let about_r = !lobe.model.half_vector();
    let axis = if about_r {
        Vec3::new(sin_i, 0.0, cos_i)
    } else {
        n
    };
    let side = Vec3::Y.cross(axis);
    // Tint with Ks = (1, 0, 0): its red is 1 (every model) and its green is what the tint is at
    // Ks = 0 (GGX's (1 − V·H)^5, 0 otherwise); the tint is linear in Ks, so per channel
    // ρ = Ks·(∫ red − ∫ green) + ∫ green.
    let probe = Vec3::X;
    let turns: [(f32, f32); STEPS_PHI] =
        std::array::from_fn(|j| ((j as f32 + 0.5) / STEPS_PHI as f32 * PI).sin_cos());
    let (mut scaled, mut fixed) = (0.0f64, 0.0f64);
    for i in 0..STEPS_U {
        let u = (i as f32 + 0.5) / STEPS_U as f32;
        // cos of the angle from the axis, and the warp's density there (per steradian).
        let (cos_a, density) = match lobe.model {
            SpecularModel::Ggx => {
                let c2 = (1.0 - u) / (1.0 + u * (a2 - 1.0));
                let c = c2.sqrt();
                (c, ggx_distribution(lobe.alpha, c) * c)
            }
            _ => {
                let c = u.powf(1.0 / (exponent + 1.0));
                (c, (exponent + 1.0) / (2.0 * PI) * c.powf(exponent))
            }
        };
        let sin_a = (1.0 - cos_a * cos_a).max(0.0).sqrt();
        for &(sin_p, cos_p) in &turns {
            let w = cos_a * axis + sin_a * (cos_p * side + sin_p * Vec3::Y);
            // The outgoing direction, and dω_o per dω of the warped direction.
            let (v, jacobian) = if about_r {
                (w, 1.0)
            } else {
                let l_dot_h = l.dot(w);
                (2.0 * l_dot_h * w - l, 4.0 * l_dot_h)
            };
            let cos_o = v.z;
            if cos_o <= 0.0 || jacobian <= 0.0 || density <= 0.0 {
                continue;
            }
            let s = specular(lobe, probe, n, l, v);
            let weight = (s.lobe * cos_o * jacobian / density) as f64;
            scaled += weight * (s.tint.x - s.tint.y) as f64;
            fixed += weight * s.tint.y as f64;
        }
    }
    // Each cell is 1/(STEPS_U·STEPS_PHI) of the warp's unit mass over half the sphere's turn:
    // times 2 for the other half.
    let cell = 2.0 / (STEPS_U * STEPS_PHI) as f64 * 0.5;
    let to_albedo = cell / (PI as f64 * cos_i as f64);
    let (a, b) = ((scaled * to_albedo) as f32, (fixed * to_albedo) as f32);
    Some(ks * a + Vec3::splat(b))
}

/// The albedo at each of `angles` (degrees from the normal).
pub fn albedo_curve(lobe: &Lobe, ks: Vec3, angles: &[f32]) -> Vec<Option<Vec3>> {
    angles.iter().map(|&a| albedo(lobe, ks, a)).collect()
}

/// The incidence angles the albedo plot and the energy audit sample: 0 to 90° every 2°.
pub fn plot_angles() -> [f32; 46] {
    std::array::from_fn(|k| 2.0 * k as f32)
}

/// Where a material reflects the most under a model: Kd·C + ρ_s at its worst angle and channel.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Excess {
    pub angle_deg: f32,
    /// 0, 1, 2: red, green, blue.
    pub channel: usize,
    /// Kd·C + ρ_s there: more than 1 reflects more light than arrives.
    pub total: f32,
}

/// The most `diffuse_albedo` (Kd·C, Lambert's share) plus the curve's ρ_s comes to over its
/// angles, and where; None for an empty curve. A course model's unbounded 90° is left out: its
/// last finite angle stands for it.
pub fn most_reflected(
    angles: &[f32],
    curve: &[Option<Vec3>],
    diffuse_albedo: Vec3,
) -> Option<Excess> {
    angles
        .iter()
        .zip(curve)
        .filter_map(|(&angle, rho)| {
            let total = diffuse_albedo + (*rho)?;
            let channel = (0..3).max_by(|&a, &b| total[a].total_cmp(&total[b]))?;
            Some(Excess {
                angle_deg: angle,
                channel,
                total: total[channel],
            })
        })
        .max_by(|a, b| a.total.total_cmp(&b.total))
}

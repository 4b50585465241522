//! The specular models' directional albedo (`brdf::albedo`) against closed forms and a Monte
//! Carlo estimate, and the models' own properties: what the albedo plot, the energy audit and
//! `lightbench albedo` stand on.

use glam::Vec3;
use lightbench::brdf::{self, Lobe};
use lightbench::scene::SpecularModel;

fn lobe(model: SpecularModel, n: f32) -> Lobe {
    Lobe::from_shininess(model, n)
}

fn within(measured: f32, expected: f32, share: f32) -> bool {
    (measured - expected).abs() <= share * expected.abs()
}

/// Normalized Phong reflects Ks exactly at normal incidence, whatever n: its (n + 2)/2 is the
/// factor that makes ∫ cos^n cos dω come to π.
#[test]
fn normalized_phong_reflects_ks_at_normal_incidence_for_any_n() {
    let ks = Vec3::new(1.0, 0.5, 0.25);
    for n in [0.5, 1.0, 5.0, 20.0, 128.0, 1000.0, 10000.0] {
        let rho = brdf::albedo(&lobe(SpecularModel::PhongNormalized, n), ks, 0.0).unwrap();
        for c in 0..3 {
            assert!(within(rho[c], ks[c], 0.01), "n {n}: {rho} against {ks}");
        }
    }
}

/// The course's Phong reflects 2·Ks/(n + 2) at normal incidence: a sharp highlight loses
/// almost all the light, which is why its exponent dims it.
#[test]
fn the_course_phong_reflects_two_ks_over_n_plus_two_at_normal_incidence() {
    for n in [1.0, 5.0, 20.0, 128.0, 1000.0] {
        let rho = brdf::albedo(&lobe(SpecularModel::Phong, n), Vec3::ONE, 0.0).unwrap();
        let expected = 2.0 / (n + 2.0);
        assert!(
            within(rho.x, expected, 0.01),
            "n {n}: {} against {expected}",
            rho.x
        );
    }
}

/// The course's Phong has no N·L, so its albedo grows without bound toward grazing incidence,
/// the faster the smaller n; at 90° it is infinite (None). While its lobe lies wholly above
/// the horizon it stays at 2/(n + 2) (the lobe's mean cos θ_o is cos θ_i): it grows from where
/// the horizon cuts the lobe.
#[test]
fn the_course_phong_grows_without_bound_toward_grazing() {
    let at = |n: f32, deg: f32| brdf::albedo(&lobe(SpecularModel::Phong, n), Vec3::ONE, deg);
    for n in [0.1, 1.0, 10.0] {
        let curve: Vec<f32> = [0.0, 30.0, 60.0, 85.0, 89.0, 89.9]
            .iter()
            .map(|&deg| at(n, deg).unwrap().x)
            .collect();
        assert!(
            curve.windows(2).all(|w| w[1] > w[0] * 0.999),
            "n {n}: {curve:?}"
        );
        assert!(
            curve[3..].windows(2).all(|w| w[1] > 1.5 * w[0]),
            "n {n}: {curve:?}"
        );
        assert!(curve[5] > 50.0 * curve[0], "n {n}: {curve:?}");
        assert_eq!(at(n, 90.0), None);
    }
    // Smaller n, more at grazing.
    assert!(at(0.1, 89.0).unwrap().x > at(1.0, 89.0).unwrap().x);
    assert!(at(1.0, 89.0).unwrap().x > at(10.0, 89.0).unwrap().x);
    assert!(at(0.1, 89.9).unwrap().x > 100.0);
}

/// GGX's D is a distribution of normals: ∫ D (N·H) dω = 1 over the hemisphere, for any width
/// (integrated here over θ alone, independently of the albedo's quadrature).
#[test]
fn the_ggx_distribution_integrates_to_one() {
    for alpha in [0.02f64, 0.05, 0.1, 0.3, 0.6, 1.0] {
        // Over t = tan θ on a grid fine enough for the narrowest: D·cos·sin·dθ in t.
        let steps = 400_000;
        let t_max = 2000.0f64;
        let mut sum = 0.0f64;
        for i in 0..steps {
            let t = (i as f64 + 0.5) / steps as f64;
            // t ↦ tan θ = t_max·t², so that the peak at 0 is sampled finely.
            let tan = t_max * t * t;
            let dtan = 2.0 * t_max * t / steps as f64;
            let cos = 1.0 / (1.0 + tan * tan).sqrt();
            let sin = tan * cos;
            let d = brdf::ggx_distribution(alpha as f32, cos as f32) as f64;
            // dθ = cos²θ d(tan θ)
            sum += 2.0 * std::f64::consts::PI * d * cos * sin * cos * cos * dtan;
        }
        assert!((sum - 1.0).abs() < 0.01, "α {alpha}: ∫ D (N·H) dω = {sum}");
    }
}

/// GGX with Ks = 1 (F = 1) never sends out more than arrives: single scattering loses energy,
/// never makes it.
#[test]
fn ggx_with_white_ks_never_exceeds_one() {
    for alpha in [0.02, 0.1, 0.3, 0.6, 1.0] {
        let lobe = Lobe {
            model: SpecularModel::Ggx,
            shininess: 20.0,
            alpha,
        };
        for deg in (0..=90).step_by(5) {
            let rho = brdf::albedo(&lobe, Vec3::ONE, deg as f32).unwrap().x;
            assert!(rho <= 1.0 + 0.003, "α {alpha} at {deg}°: {rho}");
            assert!(rho > 0.0);
        }
    }
}

/// Normalized Blinn-Phong's (n + 8)/8 is an approximation: for small n it reflects more than
/// it receives, most at normal incidence (n 1: 1.024 there), falling below 1 toward grazing.
#[test]
fn normalized_blinn_phong_exceeds_one_somewhere_for_small_n() {
    let lobe = lobe(SpecularModel::BlinnPhongNormalized, 1.0);
    let curve: Vec<(u32, f32)> = (0..=90)
        .map(|deg| (deg, brdf::albedo(&lobe, Vec3::ONE, deg as f32).unwrap().x))
        .collect();
    let (at, most) = curve
        .iter()
        .copied()
        .fold((0, 0.0), |b, x| if x.1 > b.1 { x } else { b });
    assert!(most > 1.0, "{curve:?}");
    assert!(at <= 10, "the most at {at}°: {curve:?}");
    assert!(curve[90].1 < 1.0, "{curve:?}");
    // A sharp one stays under 1 (it is near its normalization's assumption).
    let sharp = Lobe::from_shininess(SpecularModel::BlinnPhongNormalized, 200.0);
    assert!((0..=80).all(|deg| brdf::albedo(&sharp, Vec3::ONE, deg as f32).unwrap().x < 1.01));
}

/// A small, seedable generator for the Monte Carlo estimate (SplitMix64).
struct Random(u64);

impl Random {
    fn next(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// ρ_s by Monte Carlo: outgoing directions drawn cosine-weighted over the hemisphere (density
/// cos θ_o / π), each one's term from `brdf::specular` itself, so ρ = E[term / cos θ_i]. The
/// estimate and its standard error.
fn monte_carlo(lobe: &Lobe, ks: Vec3, deg: f32, samples: usize, seed: u64) -> (f64, f64) {
    let mut random = Random(seed);
    let (s, c) = deg.to_radians().sin_cos();
    let l = Vec3::new(-s, 0.0, c);
    let (mut sum, mut squares) = (0.0f64, 0.0f64);
    for _ in 0..samples {
        let (u, v) = (random.next(), random.next());
        let r = u.sqrt();
        let phi = 2.0 * std::f64::consts::PI * v;
        let z = (1.0 - u).max(0.0).sqrt();
        let out = Vec3::new((r * phi.cos()) as f32, (r * phi.sin()) as f32, z as f32);
        let term = brdf::specular(lobe, ks, Vec3::Z, l, out).value().x as f64;
        let x = term / c as f64;
        sum += x;
        squares += x * x;
    }
    let mean = sum / samples as f64;
    let variance = (squares / samples as f64 - mean * mean).max(0.0);
    (mean, (variance / samples as f64).sqrt())
}

/// The albedo function agrees with a Monte Carlo estimate within its error bars (four standard
/// errors, and the quadrature's own 0.3%), for every model at 0, 30, 60 and 85°.
#[test]
fn the_albedo_agrees_with_monte_carlo_for_every_model() {
    let ks = Vec3::new(0.04, 0.5, 1.0);
    for &model in SpecularModel::ALL {
        for (n, alpha) in [(20.0, None), (4.0, Some(0.6))] {
            let mut lobe = Lobe::from_shininess(model, n);
            if let Some(a) = alpha {
                lobe.alpha = a;
            }
            for deg in [0.0, 30.0, 60.0, 85.0] {
                let rho = brdf::albedo(&lobe, Vec3::ONE, deg).unwrap().x as f64;
                let (mc, error) = monte_carlo(&lobe, Vec3::ONE, deg, 200_000, 7 + deg as u64);
                assert!(
                    (rho - mc).abs() <= 4.0 * error + 0.003 * rho,
                    "{model:?} n {n} α {:.3} at {deg}°: quadrature {rho:.5}, Monte Carlo {mc:.5} ± {error:.5}",
                    lobe.alpha
                );
            }
            // Per channel: Ks enters linearly (GGX's Fresnel through F0 = Ks).
            let rho = brdf::albedo(&lobe, ks, 60.0).unwrap();
            for c in 0..3 {
                let tinted = Vec3::splat(ks[c]);
                let (mc, error) = monte_carlo(&lobe, tinted, 60.0, 200_000, 11);
                let q = rho[c] as f64;
                assert!(
                    (q - mc).abs() <= 4.0 * error + 0.003 * q + 1e-6,
                    "{model:?} channel {c}: {q} against {mc} ± {error}"
                );
            }
        }
    }
}

/// The term the renderer lights with: the course's Phong is Ks·(R·V)^n as it always was, the
/// normalized ones that times their factor and N·L, GGX π·D·Vis·F·N·L; all nothing below
/// the horizon.
#[test]
fn each_models_term_is_the_issues_formula() {
    let (n, l, v) = (
        Vec3::Z,
        Vec3::new(-0.4, 0.1, 0.8).normalize(),
        Vec3::new(0.5, -0.2, 0.7).normalize(),
    );
    let ks = Vec3::new(0.9, 0.6, 0.3);
    let shininess = 12.0;
    let r = 2.0 * n.dot(l) * n - l;
    let h = (l + v).normalize();
    let term = |model| brdf::specular(&Lobe::from_shininess(model, shininess), ks, n, l, v);
    let close = |a: Vec3, b: Vec3| (a - b).abs().max_element() < 1e-5 * b.max_element().max(1.0);
    let rv = r.dot(v).powf(shininess);
    let nh = n.dot(h).powf(shininess);
    assert!(close(term(SpecularModel::Phong).value(), ks * rv));
    assert!(close(term(SpecularModel::BlinnPhong).value(), ks * nh));
    assert!(close(
        term(SpecularModel::PhongNormalized).value(),
        ks * (shininess + 2.0) / 2.0 * rv * n.dot(l)
    ));
    assert!(close(
        term(SpecularModel::BlinnPhongNormalized).value(),
        ks * (shininess + 8.0) / 8.0 * nh * n.dot(l)
    ));
    // GGX written out from the issue's formulas, in f64.
    let a = lightbench::scene::alpha_from_shininess(shininess) as f64;
    let (nl, nv, nhc, vh) = (
        n.dot(l) as f64,
        n.dot(v) as f64,
        n.dot(h) as f64,
        v.dot(h) as f64,
    );
    let a2 = a * a;
    let d = a2 / (std::f64::consts::PI * (nhc * nhc * (a2 - 1.0) + 1.0).powi(2));
    let vis =
        0.5 / (nl * (nv * nv * (1.0 - a2) + a2).sqrt() + nv * (nl * nl * (1.0 - a2) + a2).sqrt());
    let ggx = term(SpecularModel::Ggx);
    for c in 0..3 {
        let f = ks[c] as f64 + (1.0 - ks[c] as f64) * (1.0 - vh).powi(5);
        let expected = std::f64::consts::PI * d * vis * f * nl;
        assert!(
            ((ggx.value()[c] as f64) - expected).abs() < 1e-5 * expected.max(1.0),
            "{} against {expected}",
            ggx.value()[c]
        );
    }
    let m = ggx.microfacet.unwrap();
    assert!(((m.d as f64) - d).abs() < 1e-4 * d && ((m.vis as f64) - vis).abs() < 1e-4 * vis);
    // Below the horizon (N·L ≤ 0), and for GGX behind the eye's (N·V ≤ 0): nothing.
    let below = Vec3::new(0.3, 0.0, -0.2).normalize();
    for &model in SpecularModel::ALL {
        let lobe = Lobe::from_shininess(model, shininess);
        assert_eq!(brdf::specular(&lobe, ks, n, below, v).value(), Vec3::ZERO);
    }
    let ggx = Lobe::from_shininess(SpecularModel::Ggx, shininess);
    assert_eq!(brdf::specular(&ggx, ks, n, l, below).value(), Vec3::ZERO);
    // L = −V cannot make a NaN (their half vector is none).
    let away = brdf::specular(&ggx, ks, n, l, -l).value();
    assert_eq!(away, Vec3::ZERO);
}

//! The specular models' directional albedo (`brdf::albedo`) against closed forms and a Monte
//! Carlo estimate, and the models' own properties: what the albedo plot, the energy audit and
//! `lightbench albedo` stand on.

use glam::Vec3;
use lightbench::brdf::{self, Lobe};
use lightbench::scene::SpecularModel;

use crate::common;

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

/// Normalized Blinn-Phong's (n + 8)/8 is an approximation: it reflects more than it receives
/// at and near normal incidence for every n (most near n 10: 1.075), and less toward grazing.
/// At normal incidence its albedo has a closed form: with c = cos θ_h, θ_o = 2θ_h and
/// dω_o = 4 cos θ_h dω_h, ρ_s(0) = (n + 8)·∫ from 1/√2 to 1 of c^(n+1)(2c² − 1) dc.
#[test]
fn normalized_blinn_phong_exceeds_one_near_normal_incidence() {
    let closed = |n: f64| {
        let (a, b) = (2f64.powf(-(n + 4.0) / 2.0), 2f64.powf(-(n + 2.0) / 2.0));
        (n + 8.0) * (2.0 * (1.0 - a) / (n + 4.0) - (1.0 - b) / (n + 2.0))
    };
    for n in [0.5f32, 1.0, 5.0, 10.0, 20.0, 100.0, 1000.0] {
        let lobe = lobe(SpecularModel::BlinnPhongNormalized, n);
        let at = |deg: f32| brdf::albedo(&lobe, Vec3::ONE, deg).unwrap().x;
        let expected = closed(n as f64) as f32;
        assert!(
            within(at(0.0), expected, 0.01),
            "n {n}: {} against {expected}",
            at(0.0)
        );
        assert!(at(0.0) > 1.0, "n {n}: {}", at(0.0));
        assert!(at(85.0) < 1.0, "n {n}: {}", at(85.0));
    }
    assert!(closed(10.0) > 1.07 && closed(1.0) < 1.03 && closed(1000.0) < 1.01);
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

/// `lightbench albedo` prints the albedo plot's own function, per channel, as JSON; the
/// course's models have no finite albedo at 90°, and say so.
#[test]
fn lightbench_albedo_prints_the_albedo_function_as_json() {
    let dir = tempfile::tempdir().unwrap();
    let run = |args: &[&str]| {
        let out = crate::common::lightbench(args, dir.path());
        common::assert_success(&out);
        serde_json::from_slice::<serde_json::Value>(&out.stdout).unwrap()
    };
    let json = run(&[
        "albedo",
        "--shading",
        "ggx",
        "--shininess",
        "50",
        "--roughness",
        "0.2",
        "--specular",
        "0.04,0.5,1",
        "--angles",
        "0,30,60,85",
    ]);
    assert_eq!(json["roughness_from"], "given");
    let lobe = Lobe {
        model: SpecularModel::Ggx,
        shininess: 50.0,
        alpha: 0.2,
    };
    let rows = json["albedo"].as_array().unwrap();
    assert_eq!(rows.len(), 4);
    for (row, deg) in rows.iter().zip([0.0, 30.0, 60.0, 85.0]) {
        assert_eq!(row["angle_deg"], deg);
        let expected = brdf::albedo(&lobe, Vec3::new(0.04, 0.5, 1.0), deg).unwrap();
        let printed: Vec<f32> = serde_json::from_value(row["rho_s"].clone()).unwrap();
        assert_eq!(printed, expected.to_array().to_vec());
    }
    // Ks white by default, α from n, and the course's Phong at 90°: unbounded.
    let json = run(&[
        "albedo",
        "--shading",
        "phong",
        "--shininess",
        "20",
        "--angles",
        "0,90",
    ]);
    assert_eq!(json["roughness_from"], "shininess");
    assert_eq!(json["specular"], serde_json::json!([1.0, 1.0, 1.0]));
    let rho0 = json["albedo"][0]["rho_s"][0].as_f64().unwrap();
    assert!((rho0 - 2.0 / 22.0).abs() < 0.01 * 2.0 / 22.0, "{rho0}");
    assert!(json["albedo"][1]["rho_s"].is_null());
    assert!(
        json["albedo"][1]["note"]
            .as_str()
            .unwrap()
            .contains("unbounded")
    );
}

/// Bad input to `albedo`: one line naming the option, exit 1.
#[test]
fn bad_albedo_input_is_one_line_naming_the_option() {
    let dir = tempfile::tempdir().unwrap();
    let cases: [(&[&str], &[&str]); 12] = [
        (
            &["--shading", "ggx", "--roughness", "0"],
            &["--roughness 0", "between 0.01 and 1"],
        ),
        (
            &["--shading", "ggx", "--roughness", "-0.5"],
            &["--roughness -0.5"],
        ),
        (
            &["--shading", "ggx", "--roughness", "1.5"],
            &["--roughness 1.5"],
        ),
        (
            &["--shading", "ggx", "--roughness", "NaN"],
            &["--roughness NaN"],
        ),
        (
            &["--shading", "glossy"],
            &["--shading glossy", "no such mode", "ggx"],
        ),
        (
            &["--shading", "unlit"],
            &["--shading unlit", "no highlight"],
        ),
        (
            &["--shading", "phong", "--angles", "0,95"],
            &["--angles 0,95", "95 is outside 0 to 90"],
        ),
        (
            &["--shading", "phong", "--angles", "-5"],
            &["-5 is outside 0 to 90"],
        ),
        (
            &["--shading", "phong", "--angles", "0,x"],
            &["--angles 0,x", "\"x\" is not a number"],
        ),
        (
            &["--shading", "phong", "--specular", "1,2"],
            &["--specular 1,2", "three values"],
        ),
        (
            &["--shading", "phong", "--specular", "1,2,0"],
            &["between 0 and 1"],
        ),
        (
            &["--shading", "phong", "--shininess", "0"],
            &["--shininess 0", "> 0"],
        ),
    ];
    for (args, words) in cases {
        let mut all = vec!["albedo"];
        all.extend_from_slice(args);
        let out = crate::common::lightbench(&all, dir.path());
        crate::common::assert_error(&out, words);
    }
}

/// `roughness` in a scene file: kept as given, left out where it follows n (so files from
/// before it are as they were), and refused out of 0.01..1 naming the field; an unknown mode is
/// refused with the modes there are.
#[test]
fn a_scene_files_roughness_is_checked_kept_and_left_out_when_unset() {
    use lightbench::scene::Scene;
    let scene = Scene::from_json(
        r#"{"shading": "ggx", "objects": [{"kind": "sphere", "material": {"shininess": 40, "roughness": 0.25}}]}"#,
    )
    .unwrap();
    let m = &scene.objects[0].material;
    assert_eq!((m.roughness, m.alpha()), (Some(0.25), 0.25));
    let again = Scene::from_json(&scene.to_json()).unwrap();
    assert_eq!(again, scene);
    // Unset: α from n, and nothing written.
    let plain = Scene::default();
    assert!(!plain.to_json().contains("roughness"));
    let n = plain.objects[1].material.shininess;
    assert!((plain.objects[1].material.alpha() - (2.0 / (n + 2.0)).sqrt()).abs() < 1e-6);
    for bad in ["0", "-0.2", "1.5", "0.001"] {
        let text =
            format!(r#"{{"objects": [{{"kind": "sphere", "material": {{"roughness": {bad}}}}}]}}"#);
        let e = Scene::from_json(&text).unwrap_err().to_string();
        assert!(
            e.contains("objects[0].material.roughness") && e.contains("between 0.01 and 1"),
            "{bad}: {e}"
        );
    }
    let e = Scene::from_json(r#"{"shading": "ggxx"}"#)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("shading") && e.contains("phong_normalized") && e.contains("ggx"),
        "{e}"
    );
}

/// A sweep or a pane varies `shading` over the new modes and `objects.N.material.roughness`
/// (null, "from n", until set); a NaN or 0 is refused naming the field.
#[test]
fn shading_and_roughness_are_fields_a_sweep_varies() {
    use lightbench::scene::{Scene, Shading};
    use lightbench::sweep::Vary;
    let scene = Scene::default();
    let vary = Vary::parse("objects.1.material.roughness=0.05,0.3,1", &scene).unwrap();
    let shading = Vary::parse(
        "shading=phong,phong_normalized,blinn_phong_normalized,ggx",
        &scene,
    )
    .unwrap();
    assert_eq!(vary.values.len(), 3);
    assert_eq!(shading.values.len(), 4);
    let spec = lightbench::sweep::SweepSpec {
        across: vary,
        down: Some(shading),
        cell: [64, 48],
        msaa: 1,
        wrap: None,
        title: Default::default(),
    };
    let cells = spec.cells(&scene).unwrap();
    assert_eq!(cells.len(), 12);
    let last = &cells[11];
    assert_eq!(last.scene.shading, Shading::Ggx);
    assert_eq!(last.scene.objects[1].material.roughness, Some(1.0));
    // The others keep theirs, from n.
    assert_eq!(last.scene.objects[0].material.roughness, None);
    for bad in ["0", "NaN", "2"] {
        // Each value is checked as it is parsed, exactly as a scene file's would be.
        let result = Vary::parse(&format!("objects.1.material.roughness={bad}"), &scene);
        let message = result.unwrap_err().to_string();
        assert!(
            message.contains("objects.1.material.roughness"),
            "{bad}: {message}"
        );
    }
}

/// The inspector takes a GGX pixel apart with D, Vis and F, and predicts what the GPU drew.
#[test]
fn the_inspector_shows_ggx_terms_and_predicts_the_gpu() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(
        dir.path().join("ggx.json"),
        r##"{"shading": "ggx", "objects": [{"kind": "sphere", "material": {"color": "#c06040", "specular": [0.5, 0.5, 0.5], "roughness": 0.4}}]}"##,
    )
    .unwrap();
    let out = crate::common::lightbench(
        &[
            "inspect", "--scene", "ggx.json", "--size", "160x90", "--pixel", "88,40",
        ],
        dir.path(),
    );
    common::assert_success(&out);
    let json: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let light = &json["lights"][0];
    assert_eq!(light["mirror_name"], "H");
    let g = &light["microfacet"];
    assert!(
        g["d"].as_f64().unwrap() > 0.0 && g["vis"].as_f64().unwrap() > 0.0,
        "{g}"
    );
    // F at least F0 = Ks.
    assert!(g["f"][0].as_f64().unwrap() >= 0.5, "{g}");
    let difference = json["difference"].as_u64().unwrap();
    assert!(difference <= 1, "{json}");
    assert!(json["specular"][0].as_f64().unwrap() > 0.01, "{json}");
}

/// A compare pane may set the compared object's roughness: the pane's scene has it, its label
/// says it, and a mesh drawn with its file's materials takes it over them.
#[test]
fn a_pane_sets_the_compared_objects_roughness() {
    use lightbench::compare::{Pane, ROUGHNESS};
    use lightbench::scene::{Scene, Shading};
    let scene = Scene::default();
    let pane = Pane::new(20.0, Shading::Ggx).with(ROUGHNESS, 0.1);
    let shown = pane.scene(&scene, Some(1)).unwrap();
    assert_eq!(shown.objects[1].material.roughness, Some(0.1));
    assert_eq!(shown.objects[0].material.roughness, None);
    assert_eq!(pane.label(3), "D  GGX  n 20  α 0.1");
    // Out of range: the scene's own check, naming the field.
    let e = Pane::new(20.0, Shading::Ggx)
        .with(ROUGHNESS, 0.0)
        .scene(&scene, Some(1))
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("roughness") && e.contains("between 0.01 and 1"),
        "{e}"
    );
    // Over a mesh's own materials.
    let over: lightbench::scene::MaterialOver =
        serde_json::from_str(r#"{"roughness": 0.25}"#).unwrap();
    let m = over.over(lightbench::scene::Material::default());
    assert_eq!(m.roughness, Some(0.25));
}

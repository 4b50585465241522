//! Light intensity, exposure and the tone mappers: the values the issue names, the curves'
//! shapes, the scene file's fields, and the GPU's pixels for a known linear value.

use glam::Vec3;
use lightbench::render::Renderer;
use lightbench::scene::{ColorSpace, Scene, Shading, ToneMapping};
use lightbench::shading::Output;
use lightbench::tone::{exposure_scale, tone_map};

use crate::common::{self, gpu, lit_plane};

fn srgb_byte(linear: f32) -> f32 {
    lightbench::color::linear_to_srgb(linear) * 255.0
}

/// The middle pixel of `scene` rendered at 16x16, each channel.
fn middle(scene: &Scene) -> [u8; 3] {
    let gpu = gpu();
    let dir = tempfile::tempdir().unwrap();
    let mut renderer = Renderer::new(&gpu.device, &gpu.queue);
    let image = renderer.render_image(scene, dir.path(), 16, 16, 1).unwrap();
    let p = image.get_pixel(8, 8).0;
    [p[0], p[1], p[2]]
}

/// The linear value 1.0 (intensity 2, Kd 0.5) as each tone mapper stores it: the issue's
/// numbers, on the GPU and in the CPU reference, within 1/255.
#[test]
fn the_linear_value_one_is_stored_as_each_tone_mapper_says() {
    let mut scene = lit_plane(2.0);
    for (tone, expected) in [
        (ToneMapping::None, 255.0),
        (ToneMapping::Reinhard, srgb_byte(0.5)),
        (ToneMapping::Aces, srgb_byte(0.8038)),
        (ToneMapping::KhronosNeutral, srgb_byte(0.869)),
    ] {
        scene.tone_mapping = tone;
        let cpu = Output::of(&scene).lit(Vec3::ONE).x * 255.0;
        assert!(
            (cpu - expected).abs() <= 1.0,
            "{tone:?}: CPU {cpu}, {expected}"
        );
        for channel in middle(&scene) {
            assert!(
                (channel as f32 - expected).abs() <= 1.0,
                "{tone:?}: GPU {channel}, {expected}"
            );
        }
    }
}

/// Intensity multiplies the light: 10 × Kd 0.5 is 5, which Reinhard stores as 5/6; one stop of
/// exposure makes it 10, stored as 10/11; without the tone mapper both are white.
#[test]
fn intensity_and_exposure_multiply_the_lit_value() {
    let mut scene = lit_plane(10.0);
    scene.tone_mapping = ToneMapping::Reinhard;
    for (ev, linear) in [(0.0, 5.0f32), (1.0, 10.0)] {
        scene.exposure_ev = ev;
        let output = Output::of(&scene);
        assert_eq!(output.exposed(Vec3::splat(5.0)), Vec3::splat(linear));
        let expected = srgb_byte(linear / (1.0 + linear));
        for channel in middle(&scene) {
            assert!(
                (channel as f32 - expected).abs() <= 1.0,
                "EV {ev}: {channel}, {expected}"
            );
        }
    }
    scene.tone_mapping = ToneMapping::None;
    assert_eq!(middle(&scene), [255, 255, 255]);
    // Intensity 0 turns the light dark; 1 is the course's light, exactly.
    assert_eq!(middle(&lit_plane(0.0)), [0, 0, 0]);
    assert_eq!(exposure_scale(0.0), 1.0);
}

/// Over a ramp of greys from 0 to 64: every curve rises (a brighter value is never stored
/// darker), stays in 0..1, and below where it first crosses the identity it never brightens;
/// `none` is the clamp.
#[test]
fn tone_curves_rise_stay_in_range_and_do_not_brighten_below_their_crossing() {
    let ramp: Vec<f32> = (0..=64_000).map(|i| i as f32 / 1000.0).collect();
    for &tone in ToneMapping::ALL {
        let curve: Vec<f32> = ramp
            .iter()
            .map(|&x| tone_map(tone, Vec3::splat(x)).x)
            .collect();
        let crossing = ramp
            .iter()
            .zip(&curve)
            .skip(1)
            .find(|(x, y)| *y > *x)
            .map(|(x, _)| *x);
        for (i, (&x, &y)) in ramp.iter().zip(&curve).enumerate() {
            let stored = y.clamp(0.0, 1.0);
            if tone == ToneMapping::None {
                assert_eq!(stored, x.min(1.0));
            } else {
                assert!((0.0..=1.0).contains(&y), "{tone:?}({x}) = {y}");
            }
            if i > 0 {
                let before = curve[i - 1].clamp(0.0, 1.0);
                // AgX dips by up to about 2e-5 between 6 and 8 (its channels, mixed back by the
                // outset matrix, saturate unevenly): far below 1/255.
                assert!(
                    stored >= before - 1e-4,
                    "{tone:?} falls at {x}: {before} to {stored}"
                );
            }
            if crossing.is_none_or(|c| x < c) {
                assert!(y <= x + 1e-6, "{tone:?} brightens {x} to {y}");
            }
        }
        println!("{tone:?}: first above the identity at {crossing:?}");
    }
    // Where each is known to cross: Reinhard and Khronos PBR Neutral never (they only darken),
    // ACES at about 0.062 (2.43x² − 1.92x + 0.11 = 0).
    let crosses = |tone| {
        ramp.iter()
            .skip(1)
            .find(|&&x| tone_map(tone, Vec3::splat(x)).x > x)
            .copied()
    };
    assert_eq!(crosses(ToneMapping::Reinhard), None);
    assert_eq!(crosses(ToneMapping::KhronosNeutral), None);
    let aces = crosses(ToneMapping::Aces).unwrap();
    assert!((aces - 0.0622).abs() < 0.002, "{aces}");
}

/// `tone_mapping: none` with no exposure is the course's clamp: the pictures of before.
#[test]
fn no_tone_mapping_is_the_clamp() {
    for space in [ColorSpace::Linear, ColorSpace::Gamma] {
        let output = Output::plain(space);
        for x in [0.0, 0.3, 0.999, 1.0, 1.5, 160.0] {
            let v = Vec3::new(x, x * 0.5, x * 2.0);
            assert_eq!(output.lit(v), lightbench::shading::to_stored(v, space));
        }
    }
}

/// The new fields read and write back, are left out of the file at their defaults, and a bad
/// value is one line naming the field.
#[test]
fn the_scene_files_intensity_exposure_and_tone_mapping() {
    let mut scene = Scene::default();
    let plain = scene.to_json();
    for field in ["intensity", "exposure_ev", "tone_mapping"] {
        assert!(!plain.contains(field), "{field} written at its default");
    }
    scene.lights[0].intensity = 12.5;
    scene.exposure_ev = -1.5;
    scene.tone_mapping = ToneMapping::KhronosNeutral;
    scene.shading = Shading::BlinnPhong;
    let json = scene.to_json();
    assert!(
        json.contains("\"tone_mapping\": \"khronos_neutral\""),
        "{json}"
    );
    assert_eq!(Scene::from_json(&json).unwrap(), scene);
    for (json, words) in [
        (
            r#"{"tone_mapping": "filmic"}"#,
            vec!["tone_mapping", "filmic"],
        ),
        (
            r#"{"exposure_ev": 11}"#,
            vec!["exposure_ev", "-10 to 10", "11"],
        ),
        (
            r#"{"lights": [{"intensity": -1}]}"#,
            vec!["lights[0].intensity", "-1"],
        ),
        (
            r#"{"lights": [{"intensity": 1001}]}"#,
            vec!["lights[0].intensity", "0 to 1000"],
        ),
    ] {
        let error = Scene::from_json(json).unwrap_err().to_string();
        assert!(!error.contains('\n'), "{error}");
        for word in words {
            assert!(error.contains(word), "{json}: {error:?} lacks {word:?}");
        }
    }
    // On the command line: one line, exit 1, nothing written.
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("bad.json"), r#"{"exposure_ev": "bright"}"#).unwrap();
    let out = common::lightbench(
        &["render", "--scene", "bad.json", "--out", "x.png"],
        dir.path(),
    );
    common::assert_error(&out, &["exposure_ev"]);
    assert!(!dir.path().join("x.png").exists());
}

/// The false-colour view: a plane of one value in the middle of each band shows that band's
/// colour (the shader's table is `FALSE_COLOUR_BANDS`), and where a channel passes 1 the white
/// stripes are where `tone::false_colour` puts them, pixel for pixel; exposure moves the value
/// between bands.
#[test]
fn false_colour_shows_each_band_and_stripes_what_passed_one() {
    use lightbench::tone::{FALSE_COLOUR_BANDS, false_colour};
    let gpu = gpu();
    let dir = tempfile::tempdir().unwrap();
    let mut renderer = Renderer::new(&gpu.device, &gpu.queue);
    let mut check = |scene: &Scene, value: f32| {
        let image = renderer.render_image(scene, dir.path(), 16, 16, 1).unwrap();
        let exposed = Vec3::splat(value) * exposure_scale(scene.exposure_ev);
        let mut striped = 0;
        for (x, y, p) in image.enumerate_pixels() {
            let expected = false_colour(exposed, [x as i32, y as i32]) * 255.0;
            let got = Vec3::new(p.0[0] as f32, p.0[1] as f32, p.0[2] as f32);
            assert!(
                (got - expected).abs().max_element() <= 0.5 + 1e-3,
                "value {value} at ({x}, {y}): {got} against {expected}"
            );
            striped += usize::from(p.0[..3] == [255, 255, 255]);
        }
        striped
    };
    let stops = FALSE_COLOUR_BANDS.map(|(from, _)| from);
    for (i, from) in stops.iter().enumerate() {
        // The middle of the band (the first: a stop below the second's start).
        let ev = if i == 0 { stops[1] - 1.0 } else { from + 0.5 };
        let value = ev.exp2();
        let mut scene = lit_plane(2.0 * value);
        scene.false_colour = true;
        let striped = check(&scene, value);
        assert_eq!(
            striped > 0,
            value > 1.0,
            "band {i} (value {value}): {striped} striped"
        );
        if value > 1.0 {
            // Half the pixels, in diagonal stripes.
            assert_eq!(striped, 128, "band {i}");
        }
    }
    // One stop down: 1.41 (past 1, striped) becomes 0.71, the band below 0 EV, no stripes.
    let mut scene = lit_plane(2.0 * 2f32.sqrt());
    scene.false_colour = true;
    assert_eq!(check(&scene, 2f32.sqrt()), 128);
    scene.exposure_ev = -1.0;
    assert_eq!(check(&scene, 2f32.sqrt()), 0);
    // The picture, not false colour, for Unlit.
    scene.shading = Shading::Unlit;
    let image = renderer
        .render_image(&scene, dir.path(), 16, 16, 1)
        .unwrap();
    assert_eq!(image.get_pixel(8, 8).0, [255, 255, 255, 255]);
}

/// The inspector's prediction goes through exposure, the tone mapper or false colour as the
/// GPU does, and it says each stage: the sum, after exposure, after tone mapping.
#[test]
fn the_inspector_says_the_value_before_and_after_exposure_and_tone_mapping() {
    let gpu = gpu();
    let dir = tempfile::tempdir().unwrap();
    let mut renderer = Renderer::new(&gpu.device, &gpu.queue);
    let mut scene = lit_plane(6.0); // 3.0 in every channel
    scene.exposure_ev = -1.0;
    for (tone, false_colour) in [
        (ToneMapping::Aces, false),
        (ToneMapping::Agx, false),
        (ToneMapping::Reinhard, true),
    ] {
        scene.tone_mapping = tone;
        scene.false_colour = false_colour;
        // Pixels on and off the stripes.
        for pixel in [[8, 8], [9, 8], [10, 8]] {
            let (i, drawn) = lightbench::guard::at_once(lightbench::inspect::inspect_on_gpu(
                &mut renderer,
                &scene,
                dir.path(),
                [16, 16],
                1,
                pixel,
            ))
            .unwrap();
            let i = i.expect("the plane fills the picture").with_gpu(drawn);
            assert!(
                (i.sum - Vec3::splat(3.0)).abs().max_element() < 1e-4,
                "{:?}",
                i.sum
            );
            assert_eq!(i.exposed, Some(i.sum * 0.5));
            assert_eq!(i.tone_mapped, Some(tone_map(tone, i.sum * 0.5)));
            assert!(
                i.difference.unwrap() <= 1,
                "{tone:?} false colour {false_colour} at {pixel:?}: predicted {:?}, drawn {drawn:?}",
                i.predicted
            );
        }
    }
}

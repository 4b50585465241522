//! Compare mode's panes and pictures, and the specular lobe the plot draws.

use std::path::Path;

use lightbench::capture::{self, CaptureSettings, Control};
use lightbench::compare::{Arrangement, Compare, Pane};
use lightbench::render::Renderer;
use lightbench::scene::{Scene, Shading, Srgb};
use lightbench::shading;

use crate::common;

/// The lobe comes from the shading code itself, on one axis for both: the eye's angle from R.
/// Its half-intensity angle is the closed form acos(0.5^(1/n)) for Phong (R·V), and twice that
/// for Blinn-Phong, whose N·H is cos of half the angle from R: at the same n its highlight is
/// twice as wide.
#[test]
fn the_half_intensity_angle_is_acos_of_half_to_the_one_over_n() {
    let course = |n: f32, blinn: bool| {
        use lightbench::scene::SpecularModel::{BlinnPhong, Phong};
        lightbench::brdf::Lobe::from_shininess(if blinn { BlinnPhong } else { Phong }, n)
    };
    for n in [1.0f32, 2.0, 5.0, 20.0, 100.0, 400.0, 1024.0] {
        let expected = 0.5f32.powf(1.0 / n).acos().to_degrees();
        for (blinn, times) in [(false, 1.0), (true, 2.0)] {
            let measured = shading::half_intensity_angle(&course(n, blinn));
            assert!(
                (measured - times * expected).abs() < 0.02 * times,
                "n = {n}, blinn {blinn}: {measured}° against {}°",
                times * expected
            );
        }
        // Away from R, Blinn-Phong's lobe stands above Phong's.
        assert!(
            shading::specular_lobe(&course(n, true), 10.0)
                > shading::specular_lobe(&course(n, false), 10.0)
        );
        assert!((shading::specular_lobe(&course(n, false), 0.0) - 1.0).abs() < 1e-5);
        assert!(shading::specular_lobe(&course(n, false), 90.0) < 1e-3);
        // Monotonic: the highlight only falls away from the mirror direction.
        let samples: Vec<f32> = (0..=90)
            .map(|a| shading::specular_lobe(&course(n, true), a as f32))
            .collect();
        assert!(samples.windows(2).all(|w| w[1] <= w[0] + 1e-6), "n = {n}");
    }
}

#[test]
fn a_pane_sets_its_own_values_on_the_shared_scene() {
    let scene = Scene::default();
    let pane =
        Pane::new(64.0, Shading::BlinnPhong).with(lightbench::compare::LS, Srgb([255, 0, 0]));
    let shown = pane.scene(&scene, None).unwrap();
    assert!(shown.objects.iter().all(|o| o.material.shininess == 64.0));
    assert_eq!(shown.shading, Shading::BlinnPhong);
    assert_eq!(shown.lights[0].specular, Srgb([255, 0, 0]));
    assert_eq!(shown.lights[0].diffuse, scene.lights[0].diffuse);
    assert_eq!(shown.camera, scene.camera);
    for (a, b) in shown.objects.iter().zip(&scene.objects) {
        assert_eq!(a.material.surface, b.material.surface);
        assert_eq!(a.position, b.position);
    }
    assert_eq!(pane.label(2), "C  Blinn-Phong  n 64  Ls #ff0000");
    // A pane with a preset on one object: that object's Ka, Kd, Ks, its surface kept; the
    // others as they were.
    let pane = Pane::new(51.2, lightbench::scene::Shading::Phong)
        .with(lightbench::compare::PRESET, lightbench::scene::Preset::Gold);
    let shown = pane.scene(&scene, Some(1)).unwrap();
    let gold = lightbench::scene::Material::preset(lightbench::scene::Preset::Gold);
    assert_eq!(shown.objects[1].material.diffuse, gold.diffuse);
    assert_eq!(shown.objects[1].material.shininess, 51.2);
    assert_eq!(
        shown.objects[1].material.surface,
        scene.objects[1].material.surface
    );
    assert_eq!(shown.objects[0], scene.objects[0]);
    assert_eq!(shown.objects[2], scene.objects[2]);
    assert_eq!(pane.label(0), "A  Phong  n 51.2  Gold");
}

#[test]
fn panes_share_the_picture_side_by_side_or_two_by_two() {
    let mut compare = Compare::default();
    assert_eq!(compare.boxes(101, 50), [[0, 0, 50, 50], [50, 0, 51, 50]]);
    compare.set_count(4);
    assert_eq!(compare.panes.len(), 4);
    assert!(compare.panes[3].exponent() > compare.panes[2].exponent());
    // More than two panes are laid out in the grid.
    assert_eq!(compare.arrangement, Arrangement::Grid);
    assert_eq!(
        compare.boxes(100, 60),
        [
            [0, 0, 50, 30],
            [50, 0, 50, 30],
            [0, 30, 50, 30],
            [50, 30, 50, 30]
        ]
    );
    compare.set_count(9);
    assert_eq!(compare.panes.len(), 4);
    compare.set_count(1);
    assert_eq!(compare.panes.len(), 2);
    // Two panes in a grid stay side by side.
    assert_eq!(compare.grid(), (2, 1));
}

/// A picture of the panes: each pane is the capture of its own scene at its box (outside the
/// label in its corner), and each label is drawn in the pane's colour.
#[test]
fn a_compare_picture_is_each_pane_rendered_and_labelled() {
    let gpu = common::gpu();
    let mut renderer = Renderer::new(&gpu.device, &gpu.queue);
    let scene = Scene::default();
    let mut compare = Compare {
        on: true,
        ..Compare::default()
    };
    compare.set_count(3);
    let settings = CaptureSettings {
        width: 300,
        height: 120,
        supersample: 1,
        msaa: 4,
        transparent: false,
        tile: capture::DEFAULT_TILE,
    };
    let picture = Control::quiet(|control| {
        lightbench::guard::at_once(lightbench::compare::render_picture(
            &mut renderer,
            &scene,
            Path::new("."),
            &compare,
            &settings,
            control,
        ))
    })
    .unwrap();
    assert_eq!(picture.dimensions(), (300, 120));
    for (i, [x, y, w, h]) in compare.boxes(300, 120).into_iter().enumerate() {
        let pane_settings = CaptureSettings {
            width: w,
            height: h,
            ..settings.clone()
        };
        let alone = capture::capture_image(
            &mut renderer,
            &compare.pane_scene(i, &scene),
            Path::new("."),
            &pane_settings,
        )
        .unwrap();
        // Below the label's plate (12 px text at this size, plus padding).
        for py in 30..h {
            for px in 0..w {
                assert_eq!(
                    picture.get_pixel(x + px, y + py),
                    alone.get_pixel(px, py),
                    "pane {i} at ({px}, {py})"
                );
            }
        }
        // The key colour's bar along the pane's top.
        let [r, g, b] = lightbench::compare::COLOURS[i];
        assert_eq!(picture.get_pixel(x + w / 2, y).0, [r, g, b, 255]);
        // Ink of the label: pixels near the key colour in the corner.
        let ink = (0..20)
            .flat_map(|py| (0..60).map(move |px| (px, py)))
            .filter(|&(px, py)| {
                let p = picture.get_pixel(x + px, y + 3 + py).0;
                p[..3]
                    .iter()
                    .zip([r, g, b])
                    .all(|(a, b)| a.abs_diff(b) < 40)
            })
            .count();
        assert!(ink > 10, "pane {i}'s label");
    }
}

/// Three panes in a 2 × 2 grid leave one place: dark and opaque (clear when transparent). A
/// picture too large to compose in memory is a clear error.
#[test]
fn a_compare_picture_fills_the_empty_place_and_refuses_impossible_sizes() {
    let gpu = common::gpu();
    let mut renderer = Renderer::new(&gpu.device, &gpu.queue);
    let mut compare = Compare::default();
    compare.set_count(3);
    compare.arrangement = Arrangement::Grid;
    let mut settings = CaptureSettings {
        width: 64,
        height: 48,
        supersample: 1,
        msaa: 1,
        transparent: false,
        tile: capture::DEFAULT_TILE,
    };
    let mut picture = |settings: &CaptureSettings| {
        Control::quiet(|control| {
            lightbench::guard::at_once(lightbench::compare::render_picture(
                &mut renderer,
                &Scene::default(),
                Path::new("."),
                &compare,
                settings,
                control,
            ))
        })
    };
    let opaque = picture(&settings).unwrap();
    assert_eq!(opaque.get_pixel(48, 36).0, [24, 24, 27, 255]);
    settings.transparent = true;
    assert_eq!(picture(&settings).unwrap().get_pixel(48, 36).0[3], 0);
    settings.width = 40_000;
    settings.height = 40_000;
    let e = picture(&settings).unwrap_err().to_string();
    assert!(
        e.contains("40000x40000") && e.contains("smaller size"),
        "{e}"
    );
}

/// `render --pane JSON ...` makes the compare picture the window makes: each pane is the
/// scene with the pane's values on the chosen object; `--from` renders it again.
#[test]
fn render_with_panes_on_the_command_line_makes_a_compare_picture() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    std::fs::write(
        d.join("pot.json"),
        r#"{"objects": [{"kind": "teapot", "segments": [4, 4]}, {"kind": "plane", "position": [0, -1, 0]}]}"#,
    )
    .unwrap();
    let args = [
        "render",
        "--scene",
        "pot.json",
        "--pane",
        r#"{"preset": "gold", "exponent": 51.2}"#,
        "--pane",
        r#"{"preset": "jade", "exponent": 12.8}"#,
        "--pane-object",
        "0",
        "--size",
        "160x60",
        "--out",
        "panes.png",
    ];
    let output = common::lightbench(&args, d);
    common::assert_success(&output);
    let metadata = lightbench::picture::read_metadata(&d.join("panes.png")).unwrap();
    let compare = metadata.compare.expect("a compare picture");
    assert_eq!(compare.panes.len(), 2);
    assert_eq!(compare.object, Some(0));
    assert_eq!(
        compare.panes[0].get(lightbench::compare::PRESET),
        Some(lightbench::scene::Preset::Gold)
    );
    // Pane B's scene: jade on the teapot, the plane as it was.
    let b = compare.pane_scene(1, &metadata.scene);
    assert_eq!(b.objects[0].material.shininess, 12.8);
    assert_eq!(b.objects[1].material, metadata.scene.objects[1].material);
    let again = common::lightbench(&["render", "--from", "panes.png", "--out", "again.png"], d);
    common::assert_success(&again);
    let (first, second) = (
        image::open(d.join("panes.png")).unwrap().to_rgba8(),
        image::open(d.join("again.png")).unwrap().to_rgba8(),
    );
    assert!(first == second, "--from renders the same picture");

    let one = common::lightbench(&["render", "--pane", "{}", "--out", "x.png"], d);
    common::assert_error(&one, &["--pane", "1 panes, 2 to 4 allowed"]);
    let bad = common::lightbench(&["render", "--pane", "{\"shiny\": 1}", "--pane", "{}"], d);
    common::assert_error(&bad, &["--pane {\"shiny\": 1}", "unknown field `shiny`"]);
    let far = common::lightbench(
        &[
            "render",
            "--pane",
            "{}",
            "--pane",
            "{}",
            "--pane-object",
            "5",
        ],
        d,
    );
    common::assert_error(&far, &["--pane", "object 5"]);
}

/// A pane narrower than the whole view sees what the whole view sees across: its vertical
/// field of view widens; stored compare settings without `framing` (older pictures) crop.
#[test]
fn narrow_panes_keep_the_views_width() {
    use lightbench::compare::Framing;
    let scene = Scene::default();
    let compare = Compare {
        on: true,
        framing: Framing::KeepWidth,
        ..Compare::default()
    };
    let whole = [1200, 600];
    let half = |deg: f32| (deg.to_radians() / 2.0).tan();
    for i in 0..2 {
        let framed = compare.framed_scene(i, &scene, whole);
        // Each pane is 600x600 (aspect 1) of a 2:1 view: tan(fov/2) doubles.
        let ratio = half(framed.camera.fov_y_deg) / half(scene.camera.fov_y_deg);
        assert!((ratio - 2.0).abs() < 1e-4, "{ratio}");
        framed.validate().unwrap();
    }
    // The 2 × 2 grid's panes have the whole view's shape: nothing changes.
    let mut grid = compare.clone();
    grid.set_count(4);
    assert_eq!(grid.framed_scene(3, &scene, whole).camera, scene.camera);
    // Cropped, as before.
    let old: Compare = serde_json::from_str(r#"{"on": true, "panes": [{}, {}]}"#).unwrap();
    assert_eq!(old.framing, Framing::Crop);
    assert_eq!(old.framed_scene(0, &scene, whole).camera, scene.camera);
    // A sliver of a pane stays a valid camera.
    let sliver = compare.framed_scene(0, &scene, [4000, 10]);
    assert!(sliver.camera.fov_y_deg < 180.0);
    sliver.validate().unwrap();
}

/// Two panes side by side at 1280x720 (930x548 of view, each pane 465x548) fit the objects:
/// every corner of the sphere's and the torus's boxes in the pane, reaching near its sides, at
/// 1.77 times the size keeping the whole view's width gave them; never a narrower vertical
/// view than the camera's. New compare settings fit; a scene of nothing but the ground keeps
/// the width.
#[test]
fn narrow_panes_fit_the_objects() {
    use lightbench::compare::Framing;
    let scene = Scene::default();
    let fit = Compare {
        on: true,
        ..Compare::default()
    };
    assert_eq!(fit.framing, Framing::Fit);
    let keep = Compare {
        framing: Framing::KeepWidth,
        ..fit.clone()
    };
    let whole = [930, 548];
    let aspect = 465.0 / 548.0;
    let half = |deg: f32| (deg.to_radians() / 2.0).tan();
    for i in 0..2 {
        let framed = fit.framed_scene(i, &scene, whole);
        framed.validate().unwrap();
        let fov = framed.camera.fov_y_deg;
        assert!(fov >= scene.camera.fov_y_deg, "{fov}");
        let clip = framed.camera.clip_from_world(aspect);
        let widest = scene.objects[1..]
            .iter()
            .flat_map(|o| o.world_corners())
            .map(|c| clip.project_point3(c).x.abs())
            .fold(0.0, f32::max);
        assert!((0.9..=1.0 + 1e-4).contains(&widest), "{widest}");
        let kept = keep.framed_scene(i, &scene, whole).camera.fov_y_deg;
        let larger = half(kept) / half(fov);
        assert!(larger > 1.7, "{larger} times as large as keeping the width");
    }
    // Only the floor: as wide as the whole view.
    let mut floor = scene.clone();
    floor.objects.truncate(1);
    assert_eq!(
        fit.framed_scene(0, &floor, whole).camera,
        keep.framed_scene(0, &floor, whole).camera
    );
}

/// A pane is a list of edits: any field of the scene, not only the ones the panel shows, set
/// on the pane's scene and said in its label; and its edits are checked as a scene file's are.
#[test]
fn a_pane_can_set_any_field_of_the_scene() {
    use lightbench::scene::ColorSpace;
    let scene = Scene::default();
    let pane = Pane::new(30.0, Shading::Phong)
        .with("color_space", ColorSpace::Gamma)
        .with("lights.0.on", false);
    let shown = pane.scene(&scene, None).unwrap();
    assert_eq!(shown.color_space, ColorSpace::Gamma);
    assert!(!shown.lights[0].on);
    assert_eq!(
        pane.label(1),
        "B  Phong  n 30  color_space gamma  lights.0.on false"
    );
    let bad = Pane::new(30.0, Shading::Phong).with("color_space", "sepia");
    let e = bad.scene(&scene, None).unwrap_err().to_string();
    assert!(e.contains("color_space") && e.contains("sepia"), "{e}");
    let compare = Compare {
        panes: vec![Pane::default(), bad],
        ..Compare::default()
    };
    let e = compare.check(&scene).unwrap_err().to_string();
    assert!(e.starts_with("pane B: color_space=sepia"), "{e}");
}

/// Compare pictures and sessions written before panes were edits name a pane's values (an
/// exponent and a mode always, the rest if set): they read as the same panes, in JSON (a
/// picture's metadata) and in RON (eframe's session), and are written back as edits.
#[test]
fn panes_in_the_form_before_edits_read_as_they_were() {
    use lightbench::compare::{KS, LD};
    // As lightbench before this change wrote them (its `Compare`, serialised).
    let json = r##"{"on":true,"panes":[{"exponent":10.0,"shading":"phong","ambient":null,"diffuse":null,"specular":null,"position":null,"attenuation":null},{"exponent":300.0,"shading":"blinn_phong","ks":[0.5,0.25,1.0],"ambient":null,"diffuse":"#ff8000","specular":null,"position":null,"attenuation":null}],"arrangement":"side_by_side","framing":"keep_width","object":1}"##;
    let ron_text = r##"(on:true,panes:[(exponent:10.0,shading:phong,ambient:None,diffuse:None,specular:None,position:None,attenuation:None),(exponent:300.0,shading:blinn_phong,ks:Some((0.5,0.25,1.0)),ambient:None,diffuse:Some("#ff8000"),specular:None,position:None,attenuation:None)],arrangement:side_by_side,framing:keep_width,object:Some(1))"##;
    let expected = vec![
        Pane::new(10.0, Shading::Phong),
        Pane::new(300.0, Shading::BlinnPhong)
            .with(KS, glam::Vec3::new(0.5, 0.25, 1.0))
            .with(LD, Srgb([255, 128, 0])),
    ];
    let from_json: Compare = serde_json::from_str(json).unwrap();
    let from_ron: Compare = ron::from_str(ron_text).unwrap();
    assert_eq!(from_json.panes, expected);
    assert_eq!(from_ron.panes, expected);
    assert_eq!(from_json.object, Some(1));
    // Written as edits, and read back the same, in both.
    let written = serde_json::to_string(&from_json).unwrap();
    assert!(
        written.contains(r#""set":[{"field":"material.shininess","value":10.0}"#),
        "{written}"
    );
    assert_eq!(
        serde_json::from_str::<Compare>(&written).unwrap(),
        from_json
    );
    let written = ron::to_string(&from_ron).unwrap();
    assert_eq!(ron::from_str::<Compare>(&written).unwrap(), from_ron);
    // An old-form pane that says nothing still has the course's exponent and Phong.
    let empty: Pane = serde_json::from_str("{}").unwrap();
    assert_eq!(empty, Pane::new(20.0, Shading::Phong));
    // Both forms at once is an error, not a guess.
    let both = serde_json::from_str::<Pane>(r#"{"exponent": 5, "set": []}"#).unwrap_err();
    assert!(both.to_string().contains("not both"), "{both}");
}

/// `render --pane` takes a pane's edits too: a field the panel has no control for.
#[test]
fn render_with_a_pane_of_edits_on_the_command_line() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let out = common::lightbench(
        &[
            "render",
            "--size",
            "160x60",
            "--pane",
            r#"{"exponent": 20}"#,
            "--pane",
            r#"{"set": [{"field": "color_space", "value": "gamma"}, {"field": "material.shininess", "value": 5}]}"#,
            "--out",
            "panes.png",
        ],
        d,
    );
    common::assert_success(&out);
    let metadata = lightbench::picture::read_metadata(&d.join("panes.png")).unwrap();
    let compare = metadata.compare.expect("a compare picture");
    let b = compare.pane_scene(1, &metadata.scene);
    assert_eq!(b.color_space, lightbench::scene::ColorSpace::Gamma);
    assert!(b.objects.iter().all(|o| o.material.shininess == 5.0));
    let bad = common::lightbench(
        &[
            "render",
            "--pane",
            "{}",
            "--pane",
            r#"{"set": [{"field": "colour_space", "value": "gamma"}]}"#,
            "--out",
            "x.png",
        ],
        d,
    );
    common::assert_error(&bad, &["--pane", "pane B", "colour_space"]);
    assert!(!d.join("x.png").exists());
}

//! The pixel inspector against the GPU: for interior pixels of the course's scene in every mode,
//! the colour the inspector's formula predicts is the pixel the renderer drew; its vectors are
//! unit; its terms add up to its colour; `lightbench inspect` prints the same values.

use std::path::Path;

use glam::Vec3;
use image::RgbaImage;
use lightbench::inspect::{self, SurfaceSource};
use lightbench::render::Renderer;
use lightbench::scene::{ColorSpace, Light, LightKind, Scene, Shading, Srgb};

use crate::common;
use common::{gpu, lightbench};

/// Largest difference between the prediction and the GPU's pixel, in 8-bit steps: rounding and
/// f32 arithmetic, plus C read back from an unlit render as 8 bits for textures. Measured on
/// lavapipe (llvmpipe 15): at most 1.
const TOLERANCE: u8 = 1;

const SIZE: [u32; 2] = [320, 240];
/// One sample: with MSAA a pixel crossed by a triangle's edge averages two fragments' stored
/// colours, which on the course's busy sphere texture differs from lighting their average C.
const MSAA: u32 = 1;

/// `scene` rendered unlit (the GPU's surface colours) and as it is, and its CPU models.
fn rendered(
    renderer: &mut Renderer,
    scene: &Scene,
) -> (
    RgbaImage,
    RgbaImage,
    Vec<Option<std::sync::Arc<lightbench::mesh::Model>>>,
) {
    let base = Path::new(".");
    let unlit = Scene {
        shading: Shading::Unlit,
        ..scene.clone()
    };
    let surfaces = renderer
        .render_image(&unlit, base, SIZE[0], SIZE[1], MSAA)
        .unwrap();
    let image = renderer
        .render_image(scene, base, SIZE[0], SIZE[1], MSAA)
        .unwrap();
    let models = renderer.cache().meshes().of_scene(scene, base, true);
    (surfaces, image, models)
}

/// Compares the prediction with the GPU at every third pixel of `scene` that is not at an edge;
/// returns how many it compared, how many of them were textured, and the worst difference.
fn compare(renderer: &mut Renderer, scene: &Scene) -> (usize, usize, u8) {
    let (surfaces, image, models) = rendered(renderer, scene);
    let mode = scene.shading;
    let (mut compared, mut textured, mut worst) = (0, 0, 0);
    for y in (1..SIZE[1] - 1).step_by(3) {
        for x in (1..SIZE[0] - 1).step_by(3) {
            let surface = surfaces.get_pixel(x, y).0;
            let Some(i) = inspect::inspect(
                scene,
                &models,
                std::path::Path::new("."),
                SIZE,
                [x, y],
                Some(surface),
            ) else {
                continue;
            };
            for v in [i.normal, i.view]
                .into_iter()
                .chain(i.lights.iter().flat_map(|l| [l.l, l.mirror]))
            {
                assert!((v.length() - 1.0).abs() < 1e-4, "{v} at ({x}, {y})");
            }
            // The terms add up to the colour the mode shows.
            let shown = match mode {
                Shading::Ambient => Some(i.ambient),
                Shading::Diffuse => Some(i.diffuse),
                Shading::Specular => Some(i.specular),
                Shading::Unlit | Shading::Normals | Shading::Tangents => None,
                _ => Some(i.ambient + i.diffuse + i.specular),
            };
            if let Some(shown) = shown {
                assert!(shown.abs_diff_eq(i.sum, 1e-6), "{mode:?} ({x}, {y})");
            }
            if i.at_edge {
                continue;
            }
            let i = i.with_gpu(image.get_pixel(x, y).0);
            let difference = i.difference.unwrap();
            assert!(
                difference <= TOLERANCE,
                "{mode:?} {:?} ({x}, {y}): predicted {:?}, the GPU drew {:?}",
                scene.color_space,
                i.predicted,
                i.gpu
            );
            worst = worst.max(difference);
            compared += 1;
            textured += usize::from(i.surface_source == SurfaceSource::Gpu);
        }
    }
    (compared, textured, worst)
}

#[test]
fn the_prediction_is_the_gpus_pixel_in_every_mode() {
    let gpu = gpu();
    let mut renderer = Renderer::new(&gpu.device, &gpu.queue);
    for space in [ColorSpace::Linear, ColorSpace::Gamma] {
        for &mode in Shading::ALL {
            let scene = Scene {
                shading: mode,
                color_space: space,
                ..Scene::default()
            };
            let (compared, textured, worst) = compare(&mut renderer, &scene);
            // The course's floor and sphere are textured, its torus checkered: both compared.
            assert!(
                compared > 300 && textured > 100,
                "{mode:?}: {compared} {textured}"
            );
            eprintln!("{mode:?} {space:?}: {compared} pixels, worst {worst}");
        }
    }
}

#[test]
fn every_kind_of_light_is_predicted() {
    let gpu = gpu();
    let mut renderer = Renderer::new(&gpu.device, &gpu.queue);
    let mut scene = Scene::default();
    let point = scene.lights[0].clone();
    scene.lights = vec![
        Light {
            position: Vec3::new(1.0, 2.0, 2.0),
            attenuation: [0.5, 0.1, 0.05],
            ..point.clone()
        },
        Light {
            kind: LightKind::Directional,
            direction: Vec3::new(-0.3, -1.0, -0.4),
            diffuse: Srgb([0x40, 0x60, 0xc0]),
            ..point.clone()
        },
        Light {
            kind: LightKind::Spot,
            position: Vec3::new(-1.5, 3.0, 1.0),
            direction: Vec3::new(0.4, -1.0, -0.2),
            inner_deg: 15.0,
            outer_deg: 30.0,
            diffuse: Srgb([0xc0, 0x60, 0x30]),
            ..point
        },
    ];
    for mode in [Shading::Phong, Shading::BlinnPhong, Shading::Gouraud] {
        scene.shading = mode;
        let (compared, _, worst) = compare(&mut renderer, &scene);
        assert!(compared > 300, "{mode:?}: {compared}");
        eprintln!("{mode:?}, three lights: {compared} pixels, worst {worst}");
    }
}

#[test]
fn inspect_prints_the_inspection_as_json() {
    let gpu = gpu();
    let mut renderer = Renderer::new(&gpu.device, &gpu.queue);
    let dir = tempfile::tempdir().unwrap();
    let scene = Scene {
        shading: Shading::BlinnPhong,
        ..Scene::default()
    };
    std::fs::write(dir.path().join("scene.json"), scene.to_json()).unwrap();
    for pixel in [[320, 250], [200, 300]] {
        let (expected, _) = lightbench::guard::at_once(inspect::inspect_on_gpu(
            &mut renderer,
            &scene,
            dir.path(),
            [640, 360],
            4,
            pixel,
        ))
        .unwrap();
        let expected = expected.expect("an object at the pixel");
        assert!(expected.difference <= Some(1), "{expected:?}");
        assert!(expected.lights.iter().all(|l| l.mirror_name == "H"));
        let at = format!("{},{}", pixel[0], pixel[1]);
        let out = lightbench(
            &[
                "inspect",
                "--scene",
                "scene.json",
                "--size",
                "640x360",
                "--pixel",
                &at,
            ],
            dir.path(),
        );
        common::assert_success(&out);
        let printed: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
        // Through text both ways: the f32s as JSON writes them.
        let text = serde_json::to_string(&expected).unwrap();
        assert_eq!(
            printed,
            serde_json::from_str::<serde_json::Value>(&text).unwrap()
        );
    }
    // The background, and a pixel outside the image.
    let out = lightbench(
        &["inspect", "--size", "64x64", "--pixel", "0,0"],
        dir.path(),
    );
    let printed: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(printed["object"], serde_json::Value::Null);
    let out = lightbench(
        &["inspect", "--size", "64x64", "--pixel", "64,3"],
        dir.path(),
    );
    common::assert_error(&out, &["outside the 64x64 image"]);
    let out = lightbench(&["inspect", "--pixel", "3"], dir.path());
    common::assert_error(&out, &["X,Y"]);
}

#[test]
fn a_shader_without_the_specular_term_draws_ambient_plus_diffuse() {
    use common::without_specular;
    use lightbench::render::shaders::CustomShader;
    let gpu = gpu();
    let mut renderer = Renderer::new(&gpu.device, &gpu.queue);
    renderer
        .cache()
        .set_scene_shader(Some(CustomShader {
            folder: "lab".into(),
            source: without_specular(),
        }))
        .unwrap();
    let scene = Scene::default();
    let (surfaces, image, models) = rendered(&mut renderer, &scene);
    let (mut compared, mut with_specular) = (0, 0);
    for y in (1..SIZE[1] - 1).step_by(3) {
        for x in (1..SIZE[0] - 1).step_by(3) {
            let surface = Some(surfaces.get_pixel(x, y).0);
            let Some(i) = inspect::inspect(
                &scene,
                &models,
                std::path::Path::new("."),
                SIZE,
                [x, y],
                surface,
            ) else {
                continue;
            };
            if i.at_edge {
                continue;
            }
            let expected =
                lightbench::shading::to_stored(i.ambient + i.diffuse, scene.color_space) * 255.0;
            let drawn = image.get_pixel(x, y).0;
            for c in 0..3 {
                let d = (drawn[c] as f32 - expected[c].round()).abs();
                assert!(d <= TOLERANCE as f32, "({x}, {y}): {drawn:?} vs {expected}");
            }
            compared += 1;
            with_specular += usize::from(i.specular.max_element() > 0.01);
        }
    }
    // Where the built-in shader has a highlight too.
    assert!(
        compared > 300 && with_specular > 10,
        "{compared} {with_specular}"
    );
}

#[test]
fn render_and_inspect_draw_with_a_folders_shader_and_say_where_it_is_wrong() {
    use common::without_specular;
    let dir = tempfile::tempdir().unwrap();
    let lab = dir.path().join("lab");
    std::fs::create_dir(&lab).unwrap();
    std::fs::write(lab.join("scene.wgsl"), without_specular()).unwrap();
    let run = |args: &[&str]| lightbench(args, dir.path());
    let size = ["--size", "160x120"];
    assert!(
        run(&[&["render", "--out", "builtin.png"], &size[..]].concat())
            .status
            .success()
    );
    let out = run(&[
        &["render", "--shaders", "lab", "--out", "lab.png"],
        &size[..],
    ]
    .concat());
    common::assert_success(&out);
    let builtin = image::open(dir.path().join("builtin.png"))
        .unwrap()
        .to_rgba8();
    let drawn = image::open(dir.path().join("lab.png")).unwrap().to_rgba8();
    assert_ne!(builtin, drawn);
    // The picture carries its shader: --from with --trust-picture draws it again, and inspect
    // says so; without it, the built-in shader draws and a note says why.
    let metadata = lightbench::picture::read_metadata(&dir.path().join("lab.png")).unwrap();
    assert_eq!(metadata.shader.unwrap().source, without_specular());
    let trusted = &[
        "render",
        "--from",
        "lab.png",
        "--trust-picture",
        "--out",
        "again.png",
    ];
    assert!(run(trusted).status.success());
    let again = image::open(dir.path().join("again.png"))
        .unwrap()
        .to_rgba8();
    assert_eq!(again, drawn);
    let out = run(&["render", "--from", "lab.png", "--out", "untrusted.png"]);
    assert!(out.status.success());
    let note = String::from_utf8_lossy(&out.stderr);
    assert!(
        note.contains("drawing with the built-in one") && note.lines().count() == 1,
        "{note}"
    );
    let untrusted = image::open(dir.path().join("untrusted.png"))
        .unwrap()
        .to_rgba8();
    assert_eq!(untrusted, builtin);
    let out = run(&[
        "inspect",
        "--from",
        "lab.png",
        "--trust-picture",
        "--pixel",
        "80,100",
    ]);
    let printed: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(printed["formula"], inspect::BUILT_IN_FORMULA_CUSTOM_SHADER);
    // A mistake at a known place: its file, line and column, exit 1, no picture.
    let mut lines: Vec<String> = without_specular().lines().map(String::from).collect();
    // A line inside a function, from line 200 on.
    let at = (199..lines.len())
        .find(|&i| lines[i].starts_with("    let "))
        .unwrap();
    lines[at] = "    let broken = ;".into();
    std::fs::write(lab.join("scene.wgsl"), lines.join("\n")).unwrap();
    let out = run(&["render", "--shaders", "lab", "--out", "broken.png"]);
    let said = format!("scene.wgsl:{}:18: expected expression", at + 1);
    common::assert_error(&out, &[said.as_str()]);
    assert!(!dir.path().join("broken.png").exists());
    let out = run(&["render", "--shaders", "nowhere", "--out", "broken.png"]);
    common::assert_error(&out, &["scene.wgsl"]);
}

#[test]
fn a_shader_folder_from_before_the_gouraud_entry_point_still_draws_the_same() {
    // A folder "Edit in folder…" wrote with the built-in shader of the version before (no
    // texture repeat, no vs_gouraud: its vs_main lights Gouraud's vertices itself), drawing a
    // scene of that version.
    let dir = tempfile::tempdir().unwrap();
    let lab = dir.path().join("lab");
    std::fs::create_dir(&lab).unwrap();
    let fixture = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/fixtures/scene-before-vs-gouraud.wgsl");
    std::fs::copy(&fixture, lab.join("scene.wgsl")).unwrap();
    let course = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/fixtures/course-before-planks.json");
    let mut scene = lightbench::scene::Scene {
        shading: Shading::Gouraud,
        ..Scene::load(&course).unwrap()
    };
    scene.lights[0].position = glam::Vec3::new(2.0, 3.0, 4.0);
    std::fs::write(dir.path().join("scene.json"), scene.to_json()).unwrap();
    for (args, out) in [
        (&["--shaders", "lab"][..], "old.png"),
        (&[][..], "builtin.png"),
    ] {
        let output = lightbench(
            &[
                &[
                    "render",
                    "--scene",
                    "scene.json",
                    "--size",
                    "160x90",
                    "--out",
                    out,
                ][..],
                args,
            ]
            .concat(),
            dir.path(),
        );
        common::assert_success(&output);
    }
    let pixels = |name: &str| image::open(dir.path().join(name)).unwrap().to_rgba8();
    assert_eq!(pixels("old.png"), pixels("builtin.png"));
}

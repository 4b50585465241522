//! A guard for changes that must not change a pixel: the SHA-256 of the pixels (decoded RGBA,
//! not the file, whose metadata names versions and paths) of a fixed set of outputs, recorded
//! before a restructuring and checked after it.
//!
//! Hashes depend on the adapter (rasterisation rules and float rounding differ between GPUs),
//! so they are kept per adapter in `tests/fixtures/pixel_hashes.txt`. An adapter with none
//! recorded fails with the line to run: `LIGHTBENCH_RECORD_HASHES=1 cargo test --test
//! suite pixels_unchanged::` records them (do that on code whose pixels are known good).

use std::collections::BTreeMap;
use std::path::Path;

use lightbench::compare::{Arrangement, Compare, Framing, Pane};
use lightbench::scene::{ColorSpace, Scene, Shading};
use sha2::{Digest, Sha256};

use crate::common;

const FIXTURE: &str = "tests/fixtures/pixel_hashes.txt";

fn pixel_hash(image: &image::RgbaImage) -> String {
    let mut hasher = Sha256::new();
    hasher.update(image.width().to_le_bytes());
    hasher.update(image.height().to_le_bytes());
    hasher.update(image.as_raw());
    hasher
        .finalize()
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect()
}

fn run_ok(args: &[&str], dir: &Path) {
    let out = common::lightbench(args, dir);
    assert!(
        out.status.success(),
        "lightbench {args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
}

fn decoded(path: &Path) -> image::RgbaImage {
    image::open(path).expect("an image").to_rgba8()
}

/// The course's scene as it was when these hashes were recorded (its floor became tiled
/// planks later): the set is about old scenes drawing the same pixels.
const COURSE_BEFORE_PLANKS: &str = "tests/fixtures/course-before-planks.json";

fn course_before_planks() -> Scene {
    Scene::load(&Path::new(env!("CARGO_MANIFEST_DIR")).join(COURSE_BEFORE_PLANKS))
        .expect("the fixture loads")
}

/// Every output of the set, by name.
fn outputs(dir: &Path) -> BTreeMap<String, String> {
    let mut hashes = BTreeMap::new();
    std::fs::write(dir.join("course.json"), course_before_planks().to_json()).unwrap();
    // The course scene at 640x360 in each of the nine modes and both colour spaces.
    for space in [ColorSpace::Linear, ColorSpace::Gamma] {
        for mode in [
            Shading::Phong,
            Shading::BlinnPhong,
            Shading::Gouraud,
            Shading::Flat,
            Shading::Unlit,
            Shading::Normals,
            Shading::Ambient,
            Shading::Diffuse,
            Shading::Specular,
        ] {
            let scene = Scene {
                shading: mode,
                color_space: space,
                ..course_before_planks()
            };
            let name = format!("course-{mode:?}-{space:?}");
            std::fs::write(dir.join("scene.json"), scene.to_json()).unwrap();
            run_ok(
                &[
                    "render",
                    "--scene",
                    "scene.json",
                    "--size",
                    "640x360",
                    "--out",
                    "out.png",
                ],
                dir,
            );
            hashes.insert(name, pixel_hash(&decoded(&dir.join("out.png"))));
        }
    }
    // A sweep sheet of 2 across by 3 down.
    run_ok(
        &[
            "sweep",
            "--scene",
            "course.json",
            "--vary",
            "exponent=5,80",
            "--vary",
            "shading=phong,blinn_phong,flat",
            "--cell",
            "160x120",
            "--out",
            "sheet.png",
        ],
        dir,
    );
    hashes.insert(
        "sweep-2x3".into(),
        pixel_hash(&decoded(&dir.join("sheet.png"))),
    );
    // A tiled capture: 1000x600 in tiles of 256.
    run_ok(
        &[
            "render",
            "--scene",
            "course.json",
            "--size",
            "1000x600",
            "--tile",
            "256",
            "--out",
            "tiled.png",
        ],
        dir,
    );
    hashes.insert(
        "tiled-1000x600".into(),
        pixel_hash(&decoded(&dir.join("tiled.png"))),
    );
    // A transparent, supersampled capture.
    run_ok(
        &[
            "render",
            "--scene",
            "course.json",
            "--size",
            "320x200",
            "--transparent",
            "--supersample",
            "2",
            "--out",
            "clear.png",
        ],
        dir,
    );
    hashes.insert(
        "transparent-supersampled".into(),
        pixel_hash(&decoded(&dir.join("clear.png"))),
    );
    // A picture of three compare panes, 2 × 2.
    let compare = Compare {
        on: true,
        panes: vec![
            Pane::new(8.0, lightbench::scene::Shading::Phong),
            Pane::new(120.0, Shading::BlinnPhong),
            Pane::new(40.0, Shading::Gouraud).with(
                lightbench::compare::LIGHT_POSITION,
                glam::Vec3::new(-5.0, 4.0, 3.0),
            ),
        ],
        arrangement: Arrangement::Grid,
        framing: Framing::Crop,
        object: None,
    };
    hashes.insert(
        "compare-3-panes".into(),
        pixel_hash(&compare_picture(&compare)),
    );
    hashes
}

fn compare_picture(compare: &Compare) -> image::RgbaImage {
    use lightbench::capture::{CaptureSettings, Control};
    let gpu = common::gpu();
    let mut renderer = lightbench::render::Renderer::new(&gpu.device, &gpu.queue);
    let settings = CaptureSettings {
        width: 640,
        height: 400,
        supersample: 1,
        msaa: 4,
        transparent: false,
        tile: 2048,
    };
    Control::quiet(|control| {
        lightbench::guard::at_once(lightbench::compare::render_picture(
            &mut renderer,
            &course_before_planks(),
            Path::new("."),
            compare,
            &settings,
            control,
        ))
    })
    .expect("the compare picture renders")
}

#[test]
fn the_pixels_are_what_they_were_before_the_restructuring() {
    let adapter = common::gpu().describe();
    let dir = tempfile::tempdir().unwrap();
    let now = outputs(dir.path());
    let fixture = Path::new(env!("CARGO_MANIFEST_DIR")).join(FIXTURE);
    let text = std::fs::read_to_string(&fixture).unwrap_or_default();
    // Lines: adapter <TAB> output <TAB> sha256.
    let mut recorded: BTreeMap<String, BTreeMap<String, String>> = BTreeMap::new();
    for line in text
        .lines()
        .filter(|l| !l.starts_with('#') && !l.trim().is_empty())
    {
        let parts: Vec<&str> = line.split('\t').collect();
        assert_eq!(parts.len(), 3, "{FIXTURE}: bad line {line:?}");
        recorded
            .entry(parts[0].to_string())
            .or_default()
            .insert(parts[1].to_string(), parts[2].to_string());
    }
    if std::env::var_os("LIGHTBENCH_RECORD_HASHES").is_some() {
        recorded.insert(adapter.clone(), now);
        let mut out = String::from(
            "# SHA-256 of the pixels of tests/pixels_unchanged.rs's outputs, per adapter.\n",
        );
        for (adapter, hashes) in &recorded {
            for (name, hash) in hashes {
                out += &format!("{adapter}\t{name}\t{hash}\n");
            }
        }
        std::fs::create_dir_all(fixture.parent().unwrap()).unwrap();
        std::fs::write(&fixture, out).unwrap();
        return;
    }
    let Some(expected) = recorded.get(&adapter) else {
        panic!(
            "no pixel hashes recorded for the adapter {adapter:?} (recorded: {:?}); on known-good code run LIGHTBENCH_RECORD_HASHES=1 cargo test --test suite pixels_unchanged::",
            recorded.keys().collect::<Vec<_>>()
        );
    };
    let changed: Vec<&String> = now
        .keys()
        .filter(|name| expected.get(*name) != now.get(*name))
        .collect();
    assert_eq!(expected.len(), now.len(), "the set of outputs changed");
    assert!(changed.is_empty(), "pixels changed in {changed:?}");
}

/// Pictures made by earlier versions (the README's, kept in docs/) render again to the same
/// pixels: a capture through `render --from`, a contact sheet through `sweep --from`. They were
/// made on lavapipe; another adapter rasterises differently, and the test says so.
#[test]
fn pictures_made_by_earlier_versions_render_the_same_pixels() {
    let adapter = common::gpu().describe();
    assert!(
        adapter.contains("llvmpipe"),
        "docs/*.png were made on lavapipe (llvmpipe); on {adapter} their pixels are expected to differ"
    );
    let docs = Path::new(env!("CARGO_MANIFEST_DIR")).join("docs");
    let dir = tempfile::tempdir().unwrap();
    let course = docs.join("course-scene.png");
    let sheet = docs.join("contact-sheet.png");
    run_ok(
        &[
            "render",
            "--from",
            course.to_str().unwrap(),
            "--out",
            "again.png",
        ],
        dir.path(),
    );
    run_ok(
        &[
            "sweep",
            "--from",
            sheet.to_str().unwrap(),
            "--out",
            "sheet.png",
        ],
        dir.path(),
    );
    assert!(
        decoded(&dir.path().join("again.png")) == decoded(&course),
        "course-scene.png"
    );
    assert!(
        decoded(&dir.path().join("sheet.png")) == decoded(&sheet),
        "contact-sheet.png"
    );
}

/// Pictures made before materials and lights (issue 13) changed the scene format: a capture of
/// a scene file in the old format (one `light` with its exponent, colours, a texture and a
/// checker), a compare picture of three panes and a sweep sheet that varies the old
/// `light.exponent`. Kept in `tests/fixtures/before-materials/`, written there by
/// `LIGHTBENCH_WRITE_FIXTURES=1` on the version before the change.
const BEFORE_MATERIALS: &str = "tests/fixtures/before-materials";

/// The old scene file: the course's objects, a light of its own, exponent 50.
const OLD_SCENE: &str = r##"{
  "light": { "position": [4, 5, 6], "ambient": "#303848", "diffuse": "#fff0d0",
             "specular": "#e0e0ff", "exponent": 50, "attenuation": [1, 0.02, 0.001] },
  "objects": [
    { "kind": "plane", "position": [0, -1, 0], "material": { "texture": "builtin:wood" } },
    { "kind": "sphere", "position": [-1.5, 0, 0], "material": { "color": "#c04040" } },
    { "kind": "torus", "position": [1.5, 0, 0], "rotation_deg": [60, 0, 0],
      "material": { "checker": { "cells": [20, 8], "color": "#30a0e0", "other": "#202020" } } }
  ]
}"##;

fn old_compare() -> Compare {
    Compare {
        on: true,
        panes: vec![
            Pane::new(6.0, lightbench::scene::Shading::Phong),
            Pane::new(200.0, Shading::BlinnPhong).with(
                lightbench::compare::LD,
                lightbench::scene::Srgb([255, 200, 120]),
            ),
            Pane::new(30.0, Shading::Specular)
                .with(lightbench::compare::ATTENUATION, [1.0, 0.1, 0.0]),
        ],
        arrangement: Arrangement::SideBySide,
        // How every compare picture was framed before `framing` was stored.
        framing: Framing::Crop,
        object: None,
    }
}

#[test]
fn pictures_made_before_materials_and_lights_render_the_same_pixels() {
    use lightbench::capture::Control;
    let adapter = common::gpu().describe();
    let fixtures = Path::new(env!("CARGO_MANIFEST_DIR")).join(BEFORE_MATERIALS);
    let dir = tempfile::tempdir().unwrap();
    if std::env::var_os("LIGHTBENCH_WRITE_FIXTURES").is_some() {
        std::fs::create_dir_all(&fixtures).unwrap();
        std::fs::write(dir.path().join("old.json"), OLD_SCENE).unwrap();
        let course = fixtures.join("course.png");
        let sheet = fixtures.join("sheet.png");
        run_ok(
            &[
                "render",
                "--scene",
                "old.json",
                "--size",
                "480x300",
                "--out",
                course.to_str().unwrap(),
            ],
            dir.path(),
        );
        run_ok(
            &[
                "sweep",
                "--scene",
                "old.json",
                "--vary",
                "exponent=4,40,400",
                "--vary",
                "light.diffuse=#ffffff,#80ff80",
                "--cell",
                "160x120",
                "--out",
                sheet.to_str().unwrap(),
            ],
            dir.path(),
        );
        let gpu = common::gpu();
        let mut renderer = lightbench::render::Renderer::new(&gpu.device, &gpu.queue);
        let scene = Scene::from_json(OLD_SCENE).unwrap();
        let settings = lightbench::capture::CaptureSettings {
            width: 720,
            height: 300,
            supersample: 1,
            msaa: 4,
            transparent: false,
            tile: 2048,
        };
        Control::quiet(|control| {
            lightbench::guard::at_once(lightbench::picture::write_compare(
                &mut renderer,
                &scene,
                dir.path(),
                &old_compare(),
                &settings,
                &fixtures.join("compare.png"),
                lightbench::output::ImageFormat::Png,
                control,
            ))
        })
        .expect("the compare picture is written");
    }
    assert!(
        adapter.contains("llvmpipe"),
        "{BEFORE_MATERIALS} was made on lavapipe (llvmpipe); on {adapter} its pixels are expected to differ"
    );
    // The capture and the sheet, through the command line.
    let course = fixtures.join("course.png");
    let sheet = fixtures.join("sheet.png");
    run_ok(
        &[
            "render",
            "--from",
            course.to_str().unwrap(),
            "--out",
            "again.png",
        ],
        dir.path(),
    );
    run_ok(
        &[
            "sweep",
            "--from",
            sheet.to_str().unwrap(),
            "--out",
            "sheet.png",
        ],
        dir.path(),
    );
    assert!(
        decoded(&dir.path().join("again.png")) == decoded(&course),
        "course.png"
    );
    assert!(
        decoded(&dir.path().join("sheet.png")) == decoded(&sheet),
        "sheet.png"
    );
    // The compare picture, from its own metadata.
    let picture = fixtures.join("compare.png");
    let metadata =
        lightbench::picture::read_metadata(&picture).expect("the compare picture's metadata");
    let compare = metadata
        .compare
        .clone()
        .expect("a compare picture carries its panes");
    let gpu = common::gpu();
    let mut renderer = lightbench::render::Renderer::new(&gpu.device, &gpu.queue);
    let again = Control::quiet(|control| {
        lightbench::guard::at_once(lightbench::compare::render_picture(
            &mut renderer,
            &metadata.scene,
            Path::new("."),
            &compare,
            &metadata.capture,
            control,
        ))
    })
    .expect("the compare picture renders again");
    assert!(again == decoded(&picture), "compare.png");
}

/// `render --from` a compare picture renders the picture again, every pane with its label, to
/// the same pixels; `--single` renders its scene alone, as a capture of it would.
#[test]
fn render_from_a_compare_picture_renders_its_panes_and_single_its_scene() {
    let fixtures = Path::new(env!("CARGO_MANIFEST_DIR")).join(BEFORE_MATERIALS);
    let picture = fixtures.join("compare.png");
    let dir = tempfile::tempdir().unwrap();
    run_ok(
        &[
            "render",
            "--from",
            picture.to_str().unwrap(),
            "--out",
            "again.png",
        ],
        dir.path(),
    );
    assert!(
        decoded(&dir.path().join("again.png")) == decoded(&picture),
        "the compare picture, rendered again"
    );
    let metadata = lightbench::picture::read_metadata(&dir.path().join("again.png")).unwrap();
    assert!(metadata.compare.is_some(), "it carries its panes again");

    run_ok(
        &[
            "render",
            "--from",
            picture.to_str().unwrap(),
            "--single",
            "--out",
            "single.png",
        ],
        dir.path(),
    );
    let metadata = lightbench::picture::read_metadata(&picture).unwrap();
    let gpu = common::gpu();
    let mut renderer = lightbench::render::Renderer::new(&gpu.device, &gpu.queue);
    let alone = lightbench::capture::Control::quiet(|control| {
        lightbench::guard::at_once(lightbench::capture::capture_image_with(
            &mut renderer,
            &metadata.scene,
            Path::new("."),
            &metadata.capture,
            control,
        ))
    })
    .unwrap();
    assert!(
        decoded(&dir.path().join("single.png")) == alone,
        "--single: the scene alone"
    );
    let out = common::lightbench(&["render", "--single", "--out", "x.png"], dir.path());
    common::assert_error(&out, &["--single", "--from"]);
}

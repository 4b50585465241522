//! A guard for changes that must not change a pixel: the SHA-256 of the pixels (decoded RGBA,
//! not the file, whose metadata names versions and paths) of a fixed set of outputs, recorded
//! before a restructuring and checked after it.
//!
//! Hashes depend on the adapter (rasterisation rules and float rounding differ between GPUs),
//! so they are kept per adapter in `tests/fixtures/pixel_hashes.txt`. An adapter with none
//! recorded fails with the line to run: `LIGHTBENCH_RECORD_HASHES=1 cargo test --test
//! pixels_unchanged` records them (do that on code whose pixels are known good).

use std::collections::BTreeMap;
use std::path::Path;

use lightbench::compare::{Arrangement, Compare, Pane};
use lightbench::scene::{ColorSpace, Scene, Shading};
use sha2::{Digest, Sha256};

mod common;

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

/// Every output of the set, by name.
fn outputs(dir: &Path) -> BTreeMap<String, String> {
    let mut hashes = BTreeMap::new();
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
                ..Scene::default()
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
            Pane {
                exponent: 8.0,
                ..Pane::default()
            },
            Pane {
                exponent: 120.0,
                shading: Shading::BlinnPhong,
                ..Pane::default()
            },
            Pane {
                exponent: 40.0,
                shading: Shading::Gouraud,
                position: Some(glam::Vec3::new(-5.0, 4.0, 3.0)),
                ..Pane::default()
            },
        ],
        arrangement: Arrangement::Grid,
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
        lightbench::compare::render_picture(
            &mut renderer,
            &Scene::default(),
            Path::new("."),
            compare,
            &settings,
            control,
        )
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
            "no pixel hashes recorded for the adapter {adapter:?} (recorded: {:?}); on known-good code run LIGHTBENCH_RECORD_HASHES=1 cargo test --test pixels_unchanged",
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

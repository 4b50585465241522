//! EXR captures: the light after exposure and before tone mapping, read back by another reader
//! (the `exr` crate's own), their metadata, `--from`, and what is refused.

use std::path::Path;

use exr::meta::attribute::{AttributeValue, SampleType};
use lightbench::scene::{ColorSpace, Scene, ToneMapping};

use crate::common::{self, assert_error, lightbench, lit_plane};

/// An EXR's size, its channels' names and types, its `lightbench` text and its pixels (RGBA),
/// as the `exr` crate reads them.
struct Read {
    size: (usize, usize),
    channels: Vec<(String, SampleType)>,
    metadata: Option<String>,
    pixels: Vec<Vec<[f32; 4]>>,
}

fn read_exr(path: &Path) -> Read {
    let meta = exr::meta::MetaData::read_from_file(path, true).expect("a readable EXR");
    let header = &meta.headers[0];
    let channels = header
        .channels
        .list
        .iter()
        .map(|c| (c.name.to_string(), c.sample_type))
        .collect();
    let metadata = header
        .own_attributes
        .other
        .iter()
        .find_map(|(name, value)| match (name.to_string().as_str(), value) {
            ("lightbench", AttributeValue::Text(text)) => {
                Some(String::from_utf8(text.bytes().to_vec()).unwrap())
            }
            _ => None,
        });
    let image = exr::prelude::read_first_rgba_layer_from_file(
        path,
        |resolution, _| vec![vec![[0.0f32; 4]; resolution.width()]; resolution.height()],
        |pixels: &mut Vec<Vec<[f32; 4]>>, at, (r, g, b, a): (f32, f32, f32, f32)| {
            pixels[at.y()][at.x()] = [r, g, b, a]
        },
    )
    .expect("the pixels read");
    Read {
        size: (header.layer_size.0, header.layer_size.1),
        channels,
        metadata,
        pixels: image.layer_data.channel_data.pixels,
    }
}

/// `scene` written as scene.json in `dir`, then `lightbench render --scene scene.json ARGS`.
fn render(dir: &Path, scene: &Scene, args: &[&str]) -> std::process::Output {
    std::fs::write(dir.join("scene.json"), scene.to_json()).unwrap();
    let mut all = vec!["render", "--scene", "scene.json"];
    all.extend_from_slice(args);
    lightbench(&all, dir)
}

fn assert_ok(output: &std::process::Output) {
    common::assert_success(output);
}

/// The issue's check: intensity 10 on Kd 0.5 is 5.0 in the EXR, 10.0 at EV 1; the tone mapper
/// chosen does not reach the EXR; half floats and RGBA by default, with the metadata.
#[test]
fn an_exr_holds_the_light_after_exposure_before_tone_mapping() {
    let dir = tempfile::tempdir().unwrap();
    let mut scene = lit_plane(10.0);
    scene.tone_mapping = ToneMapping::Aces;
    assert_ok(&render(
        dir.path(),
        &scene,
        &["--size", "32x24", "--out", "plane.exr"],
    ));
    let read = read_exr(&dir.path().join("plane.exr"));
    assert_eq!(read.size, (32, 24));
    let names: Vec<&str> = read.channels.iter().map(|(n, _)| n.as_str()).collect();
    assert_eq!(names, ["A", "B", "G", "R"]);
    assert!(read.channels.iter().all(|(_, t)| *t == SampleType::F16));
    for row in &read.pixels {
        for p in row {
            assert_eq!(*p, [5.0, 5.0, 5.0, 1.0], "half floats hold 5.0 exactly");
        }
    }
    let metadata: serde_json::Value = serde_json::from_str(&read.metadata.unwrap()).unwrap();
    assert_eq!(metadata["capture"]["width"], 32);
    assert_eq!(metadata["scene"]["tone_mapping"], "aces");

    scene.exposure_ev = 1.0;
    assert_ok(&render(
        dir.path(),
        &scene,
        &["--size", "8x8", "--out", "ev1.exr", "--exr-float", "32"],
    ));
    let read = read_exr(&dir.path().join("ev1.exr"));
    assert!(read.channels.iter().all(|(_, t)| *t == SampleType::F32));
    assert_eq!(read.pixels[4][4], [10.0, 10.0, 10.0, 1.0]);
}

/// The background is a colour as the shader reads it (decoded in linear, as is in gamma), not
/// exposed; transparent, it is alpha 0; alpha is premultiplied, as EXR keeps it.
#[test]
fn an_exrs_background_and_alpha() {
    let dir = tempfile::tempdir().unwrap();
    let mut scene = lit_plane(1.0);
    scene.objects.clear();
    scene.background = lightbench::scene::Srgba([128, 64, 255, 255]);
    scene.exposure_ev = 3.0;
    for (space, expected) in [
        (
            ColorSpace::Linear,
            [128.0, 64.0, 255.0].map(|b: f32| lightbench::color::srgb_to_linear(b / 255.0)),
        ),
        (ColorSpace::Gamma, [128.0 / 255.0, 64.0 / 255.0, 1.0]),
    ] {
        scene.color_space = space;
        assert_ok(&render(
            dir.path(),
            &scene,
            &["--size", "4x4", "--out", "bg.exr", "--exr-float", "32"],
        ));
        let p = read_exr(&dir.path().join("bg.exr")).pixels[1][1];
        for c in 0..3 {
            // The target holds half floats: within their precision.
            assert!(
                (p[c] - expected[c]).abs() <= expected[c] / 1024.0,
                "{space:?}: {p:?} against {expected:?}"
            );
        }
        assert_eq!(p[3], 1.0);
    }
    assert_ok(&render(
        dir.path(),
        &scene,
        &["--size", "4x4", "--out", "clear.exr", "--transparent"],
    ));
    assert_eq!(
        read_exr(&dir.path().join("clear.exr")).pixels[2][2],
        [0.0; 4]
    );
}

/// Tiles, supersampling and the last block of fewer than 16 lines: every pixel of a 50x37 EXR
/// in tiles of 16 with supersampling 2 is the plane's value.
#[test]
fn an_exr_in_tiles_and_blocks_is_whole() {
    let dir = tempfile::tempdir().unwrap();
    assert_ok(&render(
        dir.path(),
        &lit_plane(3.0),
        &[
            "--size",
            "50x37",
            "--tile",
            "16",
            "--supersample",
            "2",
            "--msaa",
            "1",
            "--out",
            "tiles.exr",
        ],
    ));
    let read = read_exr(&dir.path().join("tiles.exr"));
    assert_eq!(read.size, (50, 37));
    for (y, row) in read.pixels.iter().enumerate() {
        for (x, p) in row.iter().enumerate() {
            assert_eq!(*p, [1.5, 1.5, 1.5, 1.0], "pixel {x},{y}");
        }
    }
}

/// `render --from` an EXR renders its scene and settings again: the PNG made from it is the
/// PNG made from the scene, and an EXR from it is the same EXR.
#[test]
fn render_from_an_exr_reproduces_it() {
    let dir = tempfile::tempdir().unwrap();
    let mut scene = Scene::default();
    scene.lights[0].intensity = 4.0;
    scene.tone_mapping = ToneMapping::KhronosNeutral;
    scene.exposure_ev = -0.5;
    let size = ["--size", "48x32", "--msaa", "1"];
    assert_ok(&render(
        dir.path(),
        &scene,
        &[&size[..], &["--out", "first.exr"]].concat(),
    ));
    assert_ok(&render(
        dir.path(),
        &scene,
        &[&size[..], &["--out", "scene.png"]].concat(),
    ));
    for (out, args) in [
        (
            "again.png",
            vec!["--from", "first.exr", "--out", "again.png"],
        ),
        (
            "again.exr",
            vec!["--from", "first.exr", "--out", "again.exr"],
        ),
    ] {
        assert_ok(&lightbench(&[&["render"][..], &args].concat(), dir.path()));
        assert!(dir.path().join(out).exists());
    }
    let png = |name: &str| image::open(dir.path().join(name)).unwrap().to_rgba8();
    assert_eq!(png("again.png"), png("scene.png"));
    let (first, again) = (
        read_exr(&dir.path().join("first.exr")),
        read_exr(&dir.path().join("again.exr")),
    );
    assert_eq!(first.pixels, again.pixels);
    let metadata = lightbench::picture::read_metadata(&dir.path().join("first.exr")).unwrap();
    assert_eq!(metadata.scene.tone_mapping, ToneMapping::KhronosNeutral);
    assert_eq!(metadata.capture.width, 48);
}

/// Bad input: one line naming what is wrong, exit 1, nothing written.
#[test]
fn exr_options_that_cannot_be_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    let scene = lit_plane(1.0);
    for (args, words) in [
        (
            vec!["--out", "x.exr", "--exr-float", "8"],
            vec!["--exr-float", "16", "32", "8"],
        ),
        (
            vec!["--out", "x.exr", "--exr-float", "half"],
            vec!["--exr-float", "half"],
        ),
        (
            vec!["--out", "x.png", "--exr-float", "32"],
            vec!["--exr-float", "EXR output only"],
        ),
        (
            vec!["--out", "x.exr", "--jpeg-quality", "50"],
            vec!["--jpeg-quality", "an EXR"],
        ),
        (
            vec![
                "--out",
                "x.exr",
                "--pane",
                r#"{"exponent": 5}"#,
                "--pane",
                r#"{"exponent": 50}"#,
            ],
            vec!["x.exr", "single capture", "compare panes"],
        ),
    ] {
        let output = render(dir.path(), &scene, &args);
        assert_error(&output, &words);
        assert!(!dir.path().join("x.exr").exists() && !dir.path().join("x.png").exists());
    }
}

/// An EXR lightbench did not write, one cut short and one with no metadata: `--from` says so.
#[test]
fn exrs_that_are_not_whole_captures_say_so() {
    let dir = tempfile::tempdir().unwrap();
    assert_ok(&render(
        dir.path(),
        &lit_plane(1.0),
        &["--size", "16x40", "--out", "whole.exr"],
    ));
    let bytes = std::fs::read(dir.path().join("whole.exr")).unwrap();
    std::fs::write(dir.path().join("cut.exr"), &bytes[..bytes.len() - 2]).unwrap();
    std::fs::write(dir.path().join("header.exr"), &bytes[..300]).unwrap();
    let plain = exr::prelude::Image::from_channels(
        (4, 4),
        exr::prelude::SpecificChannels::rgba(|_| (0.5f32, 0.5f32, 0.5f32, 1.0f32)),
    );
    exr::prelude::WritableImage::write(&plain)
        .to_file(dir.path().join("plain.exr"))
        .unwrap();
    for (file, words) in [
        ("cut.exr", vec!["cut.exr", "truncated or damaged"]),
        ("header.exr", vec!["header.exr", "truncated or damaged"]),
        ("plain.exr", vec!["plain.exr", "not a lightbench capture"]),
    ] {
        let output = lightbench(&["render", "--from", file, "--out", "out.png"], dir.path());
        assert_error(&output, &words);
    }
    assert!(!dir.path().join("out.png").exists());
}

/// An EXR saved again by another tool with another compression (PIZ: 32 lines a block, where
/// lightbench's ZIP has 16), keeping the `lightbench` attribute, still opens.
#[test]
fn an_exr_saved_again_with_another_compression_still_opens() {
    use exr::prelude::WritableImage;
    let dir = tempfile::tempdir().unwrap();
    assert_ok(&render(
        dir.path(),
        &lit_plane(1.0),
        &["--size", "16x70", "--out", "ours.exr"],
    ));
    let mut image = exr::prelude::read_all_data_from_file(dir.path().join("ours.exr")).unwrap();
    for layer in image.layer_data.iter_mut() {
        layer.encoding.compression = exr::prelude::Compression::PIZ;
    }
    image.write().to_file(dir.path().join("piz.exr")).unwrap();
    assert_eq!(
        read_exr(&dir.path().join("piz.exr")).pixels,
        read_exr(&dir.path().join("ours.exr")).pixels
    );
    let metadata = lightbench::picture::read_metadata(&dir.path().join("piz.exr")).unwrap();
    assert_eq!(metadata.capture.height, 70);
}

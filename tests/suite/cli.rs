//! `lightbench render` as a user runs it: images on success; on bad input one line
//! `error: ...`, exit code 1, and no file left behind.

use std::path::Path;

use crate::common;
use common::{assert_error, lightbench};

fn files_in(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    names
}

#[test]
fn renders_the_course_scene_to_png_and_jpeg() {
    let dir = tempfile::tempdir().unwrap();
    let out = lightbench(
        &["render", "--size", "160x90", "--out", "a.png"],
        dir.path(),
    );
    common::assert_success(&out);
    let image = image::open(dir.path().join("a.png")).unwrap();
    assert_eq!((image.width(), image.height()), (160, 90));

    let out = lightbench(
        &[
            "render",
            "--size",
            "97x61",
            "--msaa",
            "1",
            "--out",
            "b.JPG",
            "--jpeg-quality",
            "80",
        ],
        dir.path(),
    );
    common::assert_success(&out);
    let bytes = std::fs::read(dir.path().join("b.JPG")).unwrap();
    assert_eq!(&bytes[..2], &[0xff, 0xd8], "a JPEG file");
    assert_eq!(image::load_from_memory(&bytes).unwrap().width(), 97);
    assert_eq!(
        files_in(dir.path()),
        ["a.png", "b.JPG"],
        "no temporary files left"
    );
}

#[test]
fn the_default_output_is_render_png_at_1280x720() {
    let dir = tempfile::tempdir().unwrap();
    let out = lightbench(&["render"], dir.path());
    common::assert_success(&out);
    let image = image::open(dir.path().join("render.png")).unwrap();
    assert_eq!((image.width(), image.height()), (1280, 720));
}

#[test]
fn a_scene_file_with_a_relative_texture() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::create_dir(dir.path().join("scenes")).unwrap();
    image::RgbaImage::from_pixel(2, 2, image::Rgba([255, 0, 0, 255]))
        .save(dir.path().join("scenes/red.png"))
        .unwrap();
    let scene = r#"{"shading": "unlit", "camera": {"eye": [0, 0, 3]},
        "objects": [{"kind": "sphere", "radius": 2, "material": {"texture": "red.png"}}]}"#;
    std::fs::write(dir.path().join("scenes/red.json"), scene).unwrap();
    let out = lightbench(
        &[
            "render",
            "--scene",
            "scenes/red.json",
            "--size",
            "40x30",
            "--out",
            "red.png",
        ],
        dir.path(),
    );
    common::assert_success(&out);
    let image = image::open(dir.path().join("red.png")).unwrap().to_rgba8();
    assert_eq!(image.get_pixel(20, 15).0, [255, 0, 0, 255]);
}

#[test]
fn stats_name_every_stage() {
    let dir = tempfile::tempdir().unwrap();
    let out = lightbench(&["render", "--size", "64x64", "--stats"], dir.path());
    assert!(out.status.success());
    let stdout = String::from_utf8_lossy(&out.stdout);
    for stage in [
        "device", "scene", "render", "readback", "encode", "write", "total",
    ] {
        assert!(
            stdout
                .lines()
                .any(|l| l.starts_with(stage) && l.ends_with(" ms")),
            "{stage} missing: {stdout}"
        );
    }
}

#[test]
fn bad_sizes_are_one_line_errors() {
    let dir = tempfile::tempdir().unwrap();
    for (size, words) in [
        ("0x10", &["0x10"][..]),
        ("10x0", &["10x0"]),
        ("abc", &["abc", "WxH"]),
        ("12x", &["12x"]),
        ("-5x5", &["-5x5"]),
        ("99999x10", &["99999x10", "65536"]),
    ] {
        let out = lightbench(&["render", "--size", size], dir.path());
        assert_error(&out, words);
    }
    assert_error(
        &lightbench(&["render", "--msaa", "2"], dir.path()),
        &["msaa", "1 or 4"],
    );
    assert_error(
        &lightbench(
            &["render", "--jpeg-quality", "0", "--out", "x.jpg"],
            dir.path(),
        ),
        &["quality"],
    );
    assert_error(
        &lightbench(&["render", "--frobnicate"], dir.path()),
        &["--frobnicate"],
    );
    assert!(
        files_in(dir.path()).is_empty(),
        "{:?}",
        files_in(dir.path())
    );
}

#[test]
fn a_bad_scene_is_an_error_and_clobbers_nothing() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("out.png"), b"precious").unwrap();
    let cases = [
        (
            r#"{"light": {"exponent": -3}}"#,
            &["bad.json", "light.exponent", "-3"][..],
        ),
        (r#"{"light": {"exponant": 3}}"#, &["bad.json", "exponant"]),
        (r#"{"light": "#, &["bad.json", "line 1"]),
        (
            r#"{"objects": [{"kind": "sphere", "material": {"texture": "gone.png"}}]}"#,
            &["objects[0]", "gone.png"],
        ),
    ];
    for (json, words) in cases {
        std::fs::write(dir.path().join("bad.json"), json).unwrap();
        let out = lightbench(
            &["render", "--scene", "bad.json", "--out", "out.png"],
            dir.path(),
        );
        assert_error(&out, words);
        assert_eq!(
            std::fs::read(dir.path().join("out.png")).unwrap(),
            b"precious"
        );
    }
    std::fs::write(
        dir.path().join("corrupt.png"),
        b"\x89PNG\r\n\x1a\ntruncated",
    )
    .unwrap();
    std::fs::write(
        dir.path().join("bad.json"),
        r#"{"objects": [{"kind": "plane", "material": {"texture": "corrupt.png"}}]}"#,
    )
    .unwrap();
    let out = lightbench(
        &["render", "--scene", "bad.json", "--out", "out.png"],
        dir.path(),
    );
    assert_error(&out, &["cannot decode texture", "corrupt.png"]);
    assert_error(
        &lightbench(&["render", "--scene", "nowhere.json"], dir.path()),
        &["nowhere.json"],
    );
    assert_eq!(files_in(dir.path()), ["bad.json", "corrupt.png", "out.png"]);
}

#[test]
fn unwritable_outputs_are_errors() {
    let dir = tempfile::tempdir().unwrap();
    assert_error(
        &lightbench(&["render", "--out", "no/such/folder/x.png"], dir.path()),
        &["no/such/folder"],
    );
    assert_error(
        &lightbench(&["render", "--out", "picture.bmp"], dir.path()),
        &["picture.bmp", ".png"],
    );
    assert_error(
        &lightbench(&["render", "--out", "noextension"], dir.path()),
        &["noextension"],
    );
    // A folder where the file should go.
    std::fs::create_dir(dir.path().join("taken.png")).unwrap();
    assert_error(
        &lightbench(
            &["render", "--size", "8x8", "--out", "taken.png"],
            dir.path(),
        ),
        &["taken.png"],
    );
    assert_eq!(
        files_in(dir.path()),
        ["taken.png"],
        "no temporary file left behind"
    );
}

#[test]
fn help_lists_the_render_command() {
    let dir = tempfile::tempdir().unwrap();
    let out = lightbench(&["render", "--help"], dir.path());
    assert!(out.status.success());
    let text = String::from_utf8_lossy(&out.stdout);
    for flag in [
        "--scene",
        "--size",
        "--msaa",
        "--out",
        "--jpeg-quality",
        "--stats",
    ] {
        assert!(text.contains(flag), "{flag} missing from help: {text}");
    }
}

#[cfg(unix)]
#[test]
fn images_get_the_usual_file_permissions() {
    use std::os::unix::fs::PermissionsExt;
    let dir = tempfile::tempdir().unwrap();
    assert!(
        lightbench(&["render", "--size", "8x8"], dir.path())
            .status
            .success()
    );
    let mode = std::fs::metadata(dir.path().join("render.png"))
        .unwrap()
        .permissions()
        .mode();
    assert_eq!(
        mode & 0o044,
        0o044,
        "readable by group and others (mode {mode:o})"
    );
}

/// Errors in the user's words: a tile too small, an object the scene does not have.
#[test]
fn small_tiles_and_missing_objects_are_named_plainly() {
    let dir = tempfile::tempdir().unwrap();
    let out = lightbench(&["render", "--tile", "8", "--out", "o.png"], dir.path());
    assert_error(&out, &["the tile side must be 16 pixels or more, got 8"]);
    let out = lightbench(
        &[
            "sweep",
            "--vary",
            "objects.5.opacity=0.5,1",
            "--out",
            "s.png",
        ],
        dir.path(),
    );
    assert_error(&out, &["there is no object 5 (the scene has 3"]);
    assert!(files_in(dir.path()).is_empty());
}

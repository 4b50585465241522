//! Hostile input, as a person could hand it to lightbench: each case gets one line `error: ...`
//! with exit code 1, nothing left behind, and never a panic. The numbers are the items of the
//! hardening issue.

use std::path::Path;

use lightbench::capture::CaptureSettings;
use lightbench::picture::{self, Metadata};
use lightbench::scene::Scene;
use lightbench::sweep::{SweepSpec, Vary};

use crate::common;
use common::{assert_error, lightbench, write_picture};

fn settings() -> CaptureSettings {
    CaptureSettings {
        width: 32,
        height: 24,
        supersample: 1,
        msaa: 4,
        transparent: false,
        tile: 2048,
    }
}

/// Item 1: Every field read from a picture's metadata is checked as the command line's flags are.
#[test]
fn a_picture_claiming_msaa_8_is_an_error_not_a_panic() {
    let dir = tempfile::tempdir().unwrap();
    let mut metadata = Metadata::of_capture(&Scene::default(), dir.path(), &settings());
    metadata.capture.msaa = 8;
    write_picture(&dir.path().join("bad.png"), &metadata);
    let out = lightbench(
        &["render", "--from", "bad.png", "--out", "o.png"],
        dir.path(),
    );
    assert_error(&out, &["bad.png", "MSAA must be 1 or 4, got 8"]);
    assert!(!dir.path().join("o.png").exists());
    // A sheet with it too.
    let spec = SweepSpec {
        across: Vary::parse("exponent=1,2", &Scene::default()).unwrap(),
        down: None,
        cell: [32, 24],
        msaa: 8,
        wrap: None,
        title: Default::default(),
    };
    write_picture(
        &dir.path().join("sheet.png"),
        &Metadata::of_sweep(&Scene::default(), dir.path(), &spec),
    );
    let out = lightbench(
        &["sweep", "--from", "sheet.png", "--out", "s.png"],
        dir.path(),
    );
    assert_error(&out, &["sheet.png", "MSAA"]);
}

/// Item 2: A stored sweep passes the checks a typed one does: values there, at most 64 of them.
#[test]
fn a_sheet_with_no_values_or_too_many_is_an_error() {
    let dir = tempfile::tempdir().unwrap();
    let scene = Scene::default();
    let mut spec = SweepSpec {
        across: Vary::parse("exponent=1,2", &scene).unwrap(),
        down: Some(Vary::parse("shading=phong,flat", &scene).unwrap()),
        cell: [16, 16],
        msaa: 1,
        wrap: None,
        title: Default::default(),
    };
    spec.across.values.clear();
    write_picture(
        &dir.path().join("empty.png"),
        &Metadata::of_sweep(&scene, dir.path(), &spec),
    );
    let out = lightbench(
        &["sweep", "--from", "empty.png", "--out", "s.png"],
        dir.path(),
    );
    assert_error(&out, &["empty.png", "light.exponent", "0 values"]);

    spec.across.values = (1..=1000).map(|n| n.to_string()).collect();
    spec.down.as_mut().unwrap().values = (0..500).map(|_| "phong".to_string()).collect();
    write_picture(
        &dir.path().join("huge.png"),
        &Metadata::of_sweep(&scene, dir.path(), &spec),
    );
    let out = lightbench(
        &["sweep", "--from", "huge.png", "--out", "s.png"],
        dir.path(),
    );
    assert_error(&out, &["huge.png", "1000 values", "1 to 64"]);

    // A value the scene file would refuse, stored in a sheet.
    spec.across.values = vec!["-3".into()];
    spec.down = None;
    write_picture(
        &dir.path().join("neg.png"),
        &Metadata::of_sweep(&scene, dir.path(), &spec),
    );
    let out = lightbench(
        &["sweep", "--from", "neg.png", "--out", "s.png"],
        dir.path(),
    );
    assert_error(&out, &["neg.png", "light.exponent"]);
    assert!(!dir.path().join("s.png").exists());
}

/// Item 6: Inputs are checked before they are read: a device, a pipe, a huge file.
#[test]
fn devices_pipes_and_huge_files_are_refused_before_reading() {
    let dir = tempfile::tempdir().unwrap();
    let out = lightbench(
        &["render", "--scene", "/dev/zero", "--out", "o.png"],
        dir.path(),
    );
    assert_error(&out, &["/dev/zero", "not a regular file"]);

    let fifo = dir.path().join("pipe.json");
    let made = std::process::Command::new("mkfifo").arg(&fifo).status();
    if made.is_ok_and(|s| s.success()) {
        let started = web_time::Instant::now();
        let out = lightbench(
            &["render", "--scene", "pipe.json", "--out", "o.png"],
            dir.path(),
        );
        assert_error(&out, &["pipe.json", "not a regular file"]);
        // A bound against a hang (a read of the pipe would wait for ever), not a measure.
        assert!(
            started.elapsed().as_secs() < 120,
            "it did not wait on the pipe"
        );
        std::fs::write(
            dir.path().join("piped.json"),
            r#"{"objects": [{"kind": "plane", "material": {"texture": "pipe.json"}}]}"#,
        )
        .unwrap();
        let out = lightbench(
            &["render", "--scene", "piped.json", "--out", "o.png"],
            dir.path(),
        );
        assert_error(&out, &["objects[0].material.texture", "not a regular file"]);
    }

    // 8 GB that take no disk: a sparse file, as a scene and as a texture.
    let huge = std::fs::File::create(dir.path().join("huge.png")).unwrap();
    huge.set_len(8 << 30).unwrap();
    let sparse_scene = std::fs::File::create(dir.path().join("huge.json")).unwrap();
    sparse_scene.set_len(8 << 30).unwrap();
    let out = lightbench(
        &["render", "--scene", "huge.json", "--out", "o.png"],
        dir.path(),
    );
    assert_error(&out, &["huge.json", "larger than the 16 MiB allowed"]);
    std::fs::write(
        dir.path().join("big-texture.json"),
        r#"{"objects": [{"kind": "plane", "material": {"texture": "huge.png"}}]}"#,
    )
    .unwrap();
    let out = lightbench(
        &["render", "--scene", "big-texture.json", "--out", "o.png"],
        dir.path(),
    );
    assert_error(&out, &["huge.png", "larger than the 512 MiB allowed"]);
    assert!(!dir.path().join("o.png").exists());
}

/// Item 9: A scene file is one JSON object and nothing after it.
#[test]
fn content_after_the_scene_and_a_root_that_is_no_object_are_errors() {
    let dir = tempfile::tempdir().unwrap();
    for (text, words) in [
        ("{} garbage", &["more after the end of the scene"][..]),
        (
            r#"{"shading": "flat"}{"shading": "unlit"}"#,
            &["more after the end"],
        ),
        ("[]", &["a scene is a JSON object", "got an array"]),
        ("42", &["a scene is a JSON object", "got 42"]),
    ] {
        std::fs::write(dir.path().join("s.json"), text).unwrap();
        let out = lightbench(
            &["render", "--scene", "s.json", "--out", "o.png"],
            dir.path(),
        );
        assert_error(&out, words);
    }
    // A byte-order mark before the scene is fine.
    std::fs::write(
        dir.path().join("bom.json"),
        "\u{feff}{\"shading\": \"flat\"}",
    )
    .unwrap();
    let out = lightbench(
        &[
            "render", "--scene", "bom.json", "--size", "8x8", "--out", "o.png",
        ],
        dir.path(),
    );
    common::assert_success(&out);
}

/// Item 10: A JPEG texture cut short is an error, not half a texture.
#[test]
fn a_truncated_jpeg_texture_is_an_error() {
    let dir = tempfile::tempdir().unwrap();
    let image = image::RgbImage::from_fn(64, 64, |x, y| image::Rgb([x as u8 * 4, y as u8 * 4, 99]));
    image.save(dir.path().join("whole.jpg")).unwrap();
    let bytes = std::fs::read(dir.path().join("whole.jpg")).unwrap();
    std::fs::write(dir.path().join("cut.jpg"), &bytes[..bytes.len() / 2]).unwrap();
    for (texture, ok) in [("whole.jpg", true), ("cut.jpg", false)] {
        std::fs::write(
            dir.path().join("s.json"),
            format!(
                r#"{{"objects": [{{"kind": "plane", "material": {{"texture": "{texture}"}}}}]}}"#
            ),
        )
        .unwrap();
        let out = lightbench(
            &[
                "render", "--scene", "s.json", "--size", "8x8", "--out", "o.png",
            ],
            dir.path(),
        );
        if ok {
            common::assert_success(&out);
        } else {
            assert_error(&out, &["cut.jpg", "truncated"]);
        }
    }
}

/// Item 11: `lightbench --scene` with a texture that does not load stops before the window opens.
#[test]
fn the_window_is_not_opened_on_a_scene_whose_texture_is_corrupt() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("bad.png"), b"not a png at all").unwrap();
    std::fs::write(
        dir.path().join("s.json"),
        r#"{"objects": [{"kind": "sphere", "material": {"texture": "bad.png"}}]}"#,
    )
    .unwrap();
    let out = lightbench(&["--scene", "s.json"], dir.path());
    assert_error(&out, &["objects[0].material.texture", "bad.png"]);
}

/// And with a mesh file that does not read.
#[test]
fn the_window_is_not_opened_on_a_scene_whose_mesh_is_bad() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("bad.obj"), "v 0 0 0\nf 1 2 3\n").unwrap();
    std::fs::write(
        dir.path().join("s.json"),
        r#"{"objects": [{"kind": "mesh", "path": "bad.obj"}]}"#,
    )
    .unwrap();
    let out = lightbench(&["--scene", "s.json"], dir.path());
    assert_error(&out, &["objects[0].path", "bad.obj", "not a valid OBJ"]);
}

/// Item 14: A flag that does not apply is refused.
#[test]
fn jpeg_quality_with_a_png_output_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let out = lightbench(
        &["render", "--jpeg-quality", "50", "--out", "o.png"],
        dir.path(),
    );
    assert_error(&out, &["--jpeg-quality", "o.png"]);
    assert!(!dir.path().join("o.png").exists());
}

/// Item 15: Messages say what was expected, in the scene file's words.
#[test]
fn wrong_types_say_what_was_expected() {
    let dir = tempfile::tempdir().unwrap();
    let cases: [(&str, &[&str]); 11] = [
        (
            r#"{"objects": [{"kind": 1}]}"#,
            &[
                "objects[0].kind",
                "expected one of plane, sphere, torus, teapot, mesh, got 1",
            ],
        ),
        (
            r#"{"objects": [{"kind": null}]}"#,
            &["expected one of plane, sphere, torus, teapot, mesh, got null"],
        ),
        (
            r#"{"objects": [{"kind": ["plane"]}]}"#,
            &["got [\"plane\"]"],
        ),
        (
            r#"{"shading": null}"#,
            &["shading", "expected one of phong, blinn_phong"],
        ),
        (r#"{"shading": 3}"#, &["got 3"]),
        (
            r#"{"objects": [{"kind": "plane", "material": "red"}]}"#,
            &[
                "objects[0].material",
                "expected an object such as {\"color\"",
                "got \"red\"",
            ],
        ),
        (
            r##"{"objects": [{"kind": "plane", "material": {"color": "#ffffff", "checker": {}}}]}"##,
            &["objects[0]", "one surface colour", "color and checker"],
        ),
        (
            r#"{"objects": [{"kind": "plane", "material": {"shiny": 1}}]}"#,
            &["objects[0].material", "expected one of"],
        ),
        (
            r#"{"light": {"position": [1, 2, 3, 4]}}"#,
            &["light.position", "expected 3 numbers, got 4"],
        ),
        (
            r#"{"light": {"position": [1, 2]}}"#,
            &["expected 3 numbers, got 2"],
        ),
        (
            r#"{"camera": {"eye": [0, 0, 1e-30], "target": [0, 0, 0]}}"#,
            &["camera.target", "too close to the eye"],
        ),
    ];
    for (text, words) in cases {
        std::fs::write(dir.path().join("s.json"), text).unwrap();
        let out = lightbench(
            &["render", "--scene", "s.json", "--out", "o.png"],
            dir.path(),
        );
        assert_error(&out, words);
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert!(
            !stderr.contains("ShapeKind") && !stderr.contains("expected value"),
            "{stderr}"
        );
    }
    // A picture given as a scene file says it is an image.
    let png = Path::new(env!("CARGO_MANIFEST_DIR")).join("docs/course-scene.png");
    let out = lightbench(
        &["render", "--scene", png.to_str().unwrap(), "--out", "o.png"],
        dir.path(),
    );
    assert_error(&out, &["it is an image, not a scene file"]);
}

/// Item 4: a scene has at most 1000 objects and 2 × 2048 × 2048 quads in all; a scene file,
/// a picture's metadata and the window's + buttons all obey it.
#[test]
fn scenes_are_limited_in_objects_and_quads() {
    let dir = tempfile::tempdir().unwrap();
    let plane = r#"{"kind": "plane", "segments": [1, 1]}"#;
    let many = format!(r#"{{"objects": [{}]}}"#, vec![plane; 1001].join(","));
    std::fs::write(dir.path().join("many.json"), many).unwrap();
    let out = lightbench(
        &["render", "--scene", "many.json", "--out", "o.png"],
        dir.path(),
    );
    assert_error(&out, &["objects", "1001 objects, at most 1000"]);

    let big = r#"{"kind": "plane", "segments": [2048, 2048]}"#;
    let heavy = format!(r#"{{"objects": [{big}, {big}, {big}]}}"#);
    std::fs::write(dir.path().join("heavy.json"), heavy).unwrap();
    let out = lightbench(
        &["render", "--scene", "heavy.json", "--out", "o.png"],
        dir.path(),
    );
    assert_error(&out, &["12582912 quads in all", "at most 8388608"]);

    // The same in a picture's metadata.
    let mut scene = Scene::default();
    scene.objects = vec![scene.objects[0].clone(); 1001];
    write_picture(
        &dir.path().join("many.png"),
        &Metadata::of_capture(&scene, dir.path(), &settings()),
    );
    let out = lightbench(
        &["render", "--from", "many.png", "--out", "o.png"],
        dir.path(),
    );
    assert_error(&out, &["many.png", "1001 objects"]);
    assert!(!dir.path().join("o.png").exists());
}

/// Item 7: one limit on metadata, used by the writer and the reader, and stated truly; a
/// compressed chunk is inflated with a cap.
#[test]
fn metadata_is_limited_once_for_writing_and_reading() {
    let dir = tempfile::tempdir().unwrap();
    let max = lightbench::limits::MAX_METADATA_BYTES;
    let image = image::RgbaImage::from_pixel(2, 2, image::Rgba([0, 0, 0, 255]));
    let with_text = |text: String, compressed: bool| {
        let mut bytes = Vec::new();
        let mut encoder = png::Encoder::new(&mut bytes, 2, 2);
        encoder.set_color(png::ColorType::Rgba);
        encoder.set_depth(png::BitDepth::Eight);
        let mut chunk = png::text_metadata::ITXtChunk::new("lightbench", text);
        chunk.compressed = compressed;
        let mut writer = encoder.write_header().unwrap();
        writer.write_text_chunk(&chunk).unwrap();
        writer.write_image_data(image.as_raw()).unwrap();
        writer.finish().unwrap();
        bytes
    };
    // Exactly the limit: read (and found malformed, being spaces); one byte over: too large.
    let at_limit = format!("{{{}}}", " ".repeat(max - 2));
    std::fs::write(dir.path().join("at.png"), with_text(at_limit, false)).unwrap();
    let e = picture::read_metadata(&dir.path().join("at.png"))
        .unwrap_err()
        .to_string();
    assert!(e.contains("malformed lightbench metadata"), "{e}");
    let over = " ".repeat(max + 1);
    std::fs::write(dir.path().join("over.png"), with_text(over, false)).unwrap();
    let e = picture::read_metadata(&dir.path().join("over.png"))
        .unwrap_err()
        .to_string();
    assert!(e.contains(&format!("larger than {} MiB", max >> 20)), "{e}");
    // A small file that would inflate to 64 MiB is refused without inflating it all.
    let bomb = " ".repeat(64 << 20);
    std::fs::write(dir.path().join("bomb.png"), with_text(bomb, true)).unwrap();
    let size = std::fs::metadata(dir.path().join("bomb.png"))
        .unwrap()
        .len();
    assert!(size < max as u64, "{size} bytes");
    let e = picture::read_metadata(&dir.path().join("bomb.png"))
        .unwrap_err()
        .to_string();
    assert!(e.contains(&format!("larger than {} MiB", max >> 20)), "{e}");

    // The writer refuses what the reader would: a scene whose metadata is over the limit.
    let mut scene = Scene::default();
    scene.objects = vec![scene.objects[0].clone(); 1000];
    for (i, o) in scene.objects.iter_mut().enumerate() {
        o.material.surface =
            lightbench::scene::Surface::Texture(format!("{}{i}.png", "x".repeat(5000)));
    }
    let e = picture::png_bytes(
        &image,
        &Metadata::of_capture(&scene, dir.path(), &settings()),
    )
    .unwrap_err();
    assert!(e.to_string().contains("too large to embed"), "{e}");
}

/// Item 3: a session file whose zoom factor winit would panic on (0, −1, NaN, 1e-9) is
/// repaired before the window opens; an unreadable one is moved aside; a good one is left.
#[test]
fn a_bad_session_file_never_stops_the_window_from_opening() {
    use std::collections::HashMap;
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("app.ron");
    let write = |zoom: f32| {
        let mut memory = egui::Memory::default();
        memory.options.zoom_factor = zoom;
        let entries = HashMap::from([
            ("egui".to_string(), ron::to_string(&memory).unwrap()),
            ("lightbench session".to_string(), "(kept: true)".to_string()),
        ]);
        std::fs::write(
            &file,
            ron::ser::to_string_pretty(&entries, Default::default()).unwrap(),
        )
        .unwrap();
    };
    let read_zoom = || {
        let text = std::fs::read_to_string(&file).unwrap();
        let entries: HashMap<String, String> = ron::from_str(&text).unwrap();
        assert_eq!(
            entries["lightbench session"], "(kept: true)",
            "the rest is kept"
        );
        ron::from_str::<egui::Memory>(&entries["egui"])
            .unwrap()
            .options
            .zoom_factor
    };
    for bad in [0.0, -1.0, f32::NAN, 1e-9, 1e9] {
        write(bad);
        let said = lightbench::app::repair_session_file(&file).expect("a repair");
        assert!(said.contains("zoom factor"), "{said}");
        assert_eq!(read_zoom(), 1.0, "zoom {bad}");
    }
    write(1.5);
    assert_eq!(lightbench::app::repair_session_file(&file), None);
    assert_eq!(read_zoom(), 1.5);

    std::fs::write(&file, "this is not RON {{{").unwrap();
    let said = lightbench::app::repair_session_file(&file).expect("moved aside");
    assert!(said.contains("moved aside"), "{said}");
    assert!(!file.exists() && dir.path().join("app.ron.unreadable").exists());
    assert_eq!(
        lightbench::app::repair_session_file(&file),
        None,
        "no file: nothing to do"
    );
}

/// Item 12: a render stopped by SIGINT, SIGTERM or SIGHUP leaves no temporary file behind
/// (nor an output).
/// `lightbench render` of an 8192² image in 512-pixel tiles in `dir`: seconds of work, its
/// temporary file there from the first tile.
fn start_big_render(dir: &Path) -> std::process::Child {
    std::process::Command::new(env!("CARGO_BIN_EXE_lightbench"))
        .args([
            "render",
            "--size",
            "8192x8192",
            "--tile",
            "512",
            "--out",
            "big.png",
        ])
        .current_dir(dir)
        .stderr(std::process::Stdio::null())
        .spawn()
        .unwrap()
}

#[test]
fn a_render_stopped_by_a_signal_leaves_nothing_behind() {
    let dir = tempfile::tempdir().unwrap();
    for signal in ["INT", "TERM", "HUP"] {
        let mut child = start_big_render(dir.path());
        let part = || {
            std::fs::read_dir(dir.path())
                .unwrap()
                .flatten()
                .any(|e| e.file_name().to_string_lossy().ends_with(".part"))
        };
        let started = web_time::Instant::now();
        while !part() && started.elapsed().as_secs() < 60 {
            std::thread::sleep(std::time::Duration::from_millis(20));
        }
        assert!(part(), "the render started writing");
        let killed = std::process::Command::new("kill")
            .args([&format!("-{signal}"), &child.id().to_string()])
            .status()
            .unwrap();
        assert!(killed.success());
        let status = child.wait().unwrap();
        assert!(!status.success(), "SIG{signal}: {status:?}");
        let left: Vec<String> = std::fs::read_dir(dir.path())
            .unwrap()
            .flatten()
            .map(|e| e.file_name().to_string_lossy().into_owned())
            .collect();
        assert!(left.is_empty(), "SIG{signal} left {left:?}");
    }
}

/// Item 13: writing over an output follows a symbolic link (the link stays) and keeps the
/// existing file's permissions.
#[cfg(unix)]
#[test]
fn overwriting_follows_links_and_keeps_permissions() {
    use std::os::unix::fs::PermissionsExt;
    let dir = tempfile::tempdir().unwrap();
    std::fs::create_dir(dir.path().join("real")).unwrap();
    std::fs::write(dir.path().join("real/target.png"), b"old").unwrap();
    std::os::unix::fs::symlink("real/target.png", dir.path().join("link.png")).unwrap();
    let out = lightbench(
        &["render", "--size", "8x8", "--out", "link.png"],
        dir.path(),
    );
    common::assert_success(&out);
    assert!(
        std::fs::symlink_metadata(dir.path().join("link.png"))
            .unwrap()
            .file_type()
            .is_symlink(),
        "the link stays a link"
    );
    let written = image::open(dir.path().join("real/target.png")).unwrap();
    assert_eq!((written.width(), written.height()), (8, 8));

    let private = dir.path().join("private.png");
    std::fs::write(&private, b"old").unwrap();
    std::fs::set_permissions(&private, std::fs::Permissions::from_mode(0o600)).unwrap();
    let out = lightbench(
        &["render", "--size", "8x8", "--out", "private.png"],
        dir.path(),
    );
    common::assert_success(&out);
    let mode = std::fs::metadata(&private).unwrap().permissions().mode() & 0o777;
    assert_eq!(mode, 0o600);
    assert!(image::open(&private).is_ok());
}

/// A PNG the texture fuzz target found (a palette image whose data runs short; its chunks'
/// CRCs made valid, so the normal build reads it too), on which the png crate 0.18.1 panics:
/// decoding it is an error, and as a texture on the command line one line, exit 1.
#[test]
fn a_png_that_panics_its_decoder_is_a_one_line_error() {
    let fixture = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/fixtures/fuzz/texture-two-image-data-runs.png");
    let bytes = std::fs::read(&fixture).unwrap();
    let outcome = std::panic::catch_unwind(|| lightbench::assets::decode(&bytes));
    let e = outcome
        .expect("decoding panicked")
        .expect_err("a damaged image");
    assert!(e.to_string().contains("damaged"), "{e}");

    let dir = tempfile::tempdir().unwrap();
    std::fs::copy(&fixture, dir.path().join("bad.png")).unwrap();
    std::fs::write(
        dir.path().join("scene.json"),
        r#"{"objects": [{"kind": "sphere", "material": {"texture": "bad.png"}}]}"#,
    )
    .unwrap();
    let out = common::lightbench(
        &["render", "--scene", "scene.json", "--out", "out.png"],
        dir.path(),
    );
    common::assert_error(&out, &["bad.png", "damaged"]);
    assert!(!dir.path().join("out.png").exists());
}

/// `lightbench FILE` opens a scene file or a capture's scene, as Open scene… does: checked the
/// same way before the window opens (here, a texture gone since the capture was made); a word
/// that is neither a command nor a file says which the commands are; FILE and --scene together
/// are refused.
#[test]
fn the_window_opens_a_file_given_alone_a_scene_or_a_capture() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("bad.png"), b"not a png at all").unwrap();
    std::fs::write(
        dir.path().join("s.json"),
        r#"{"objects": [{"kind": "sphere", "material": {"texture": "bad.png"}}]}"#,
    )
    .unwrap();
    let out = lightbench(&["s.json"], dir.path());
    assert_error(&out, &["objects[0].material.texture", "bad.png"]);
    // A capture whose texture has gone since.
    image::RgbaImage::from_pixel(4, 4, image::Rgba([200, 100, 50, 255]))
        .save(dir.path().join("wood.png"))
        .unwrap();
    std::fs::write(
        dir.path().join("t.json"),
        r#"{"objects": [{"kind": "sphere", "material": {"texture": "wood.png"}}]}"#,
    )
    .unwrap();
    let out = lightbench(
        &[
            "render", "--scene", "t.json", "--size", "32x32", "--out", "shot.png",
        ],
        dir.path(),
    );
    common::assert_success(&out);
    std::fs::remove_file(dir.path().join("wood.png")).unwrap();
    let out = lightbench(&["shot.png"], dir.path());
    assert_error(&out, &["objects[0].material.texture", "wood.png"]);
    let out = lightbench(&["--scene", "shot.png"], dir.path());
    assert_error(&out, &["objects[0].material.texture", "wood.png"]);
    // Neither a command nor a file.
    let out = lightbench(&["rendr"], dir.path());
    assert_error(
        &out,
        &["rendr is not a command (render, sweep, inspect, albedo)"],
    );
    let out = lightbench(&["s.json", "--scene", "t.json"], dir.path());
    assert_error(&out, &["--scene"]);
}

/// The second round (inputs tried after the new features): sizes by one rule in every command,
/// MTL values that are not numbers, outputs that are no regular file, depth ranges the depth
/// buffer cannot hold.
#[test]
fn every_command_takes_sizes_by_one_rule() {
    let dir = tempfile::tempdir().unwrap();
    for args in [
        &[
            "inspect",
            "--size",
            "4294967295x4294967295",
            "--pixel",
            "0,0",
        ][..],
        &["inspect", "--size", "65537x10", "--pixel", "0,0"],
        &["inspect", "--size", "99999999999x1", "--pixel", "0,0"],
        &["render", "--size", "65537x10", "--out", "o.png"],
        &["render", "--size", "0x10", "--out", "o.png"],
    ] {
        let out = lightbench(args, dir.path());
        assert_error(&out, &["65536"]);
        assert!(!dir.path().join("o.png").exists());
    }
    // A picture claiming a size past it is refused by inspect as by render.
    let mut metadata = Metadata::of_capture(&Scene::default(), dir.path(), &settings());
    metadata.capture.width = 70_000;
    write_picture(&dir.path().join("big.png"), &metadata);
    let out = lightbench(
        &["inspect", "--from", "big.png", "--pixel", "0,0"],
        dir.path(),
    );
    assert_error(&out, &["70000", "65536"]);
}

#[test]
fn an_mtl_value_that_is_not_a_number_is_the_objects_own_and_said() {
    let dir = tempfile::tempdir().unwrap();
    let (positions, indices) = common::cube();
    let mut obj = String::from("mtllib m.mtl\nusemtl odd\n");
    for [x, y, z] in &positions {
        obj += &format!("v {x} {y} {z}\n");
    }
    for t in indices.chunks(3) {
        obj += &format!("f {} {} {}\n", t[0] + 1, t[1] + 1, t[2] + 1);
    }
    std::fs::write(dir.path().join("cube.obj"), obj).unwrap();
    std::fs::write(
        dir.path().join("m.mtl"),
        "newmtl odd\nKa 0.2 0.2 0.2\nKd nan 0.5 0.5\nKs 0.5 0.5 0.5\nNs nan\n",
    )
    .unwrap();
    let scene = r#"{"objects": [{"kind": "mesh", "path": "cube.obj", "material": "file"}]}"#;
    std::fs::write(dir.path().join("s.json"), scene).unwrap();
    let out = lightbench(
        &[
            "render", "--scene", "s.json", "--size", "64x64", "--out", "o.png",
        ],
        dir.path(),
    );
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{stderr}");
    // Drawn with the object's own Kd and n (the window's status line says which), not black.
    let image = image::open(dir.path().join("o.png")).unwrap().to_rgba8();
    let centre = image.get_pixel(32, 32).0;
    assert!(centre[..3].iter().any(|&c| c > 40), "{centre:?}");
}

#[test]
fn an_output_that_is_no_regular_file_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let fifo = dir.path().join("pipe.png");
    let made = std::process::Command::new("mkfifo")
        .arg(&fifo)
        .status()
        .unwrap();
    assert!(made.success());
    #[cfg(unix)]
    std::os::unix::fs::symlink(&fifo, dir.path().join("link.png")).unwrap();
    #[cfg(unix)]
    std::os::unix::fs::symlink("/dev/null", dir.path().join("null.png")).unwrap();
    for out_name in ["pipe.png", "link.png", "null.png"] {
        let out = lightbench(
            &["render", "--size", "16x16", "--out", out_name],
            dir.path(),
        );
        assert_error(&out, &["not a regular file"]);
    }
    // The pipe is still a pipe, /dev/null still a device; nothing left behind.
    use std::os::unix::fs::FileTypeExt;
    assert!(std::fs::metadata(&fifo).unwrap().file_type().is_fifo());
    assert!(
        std::fs::metadata("/dev/null")
            .unwrap()
            .file_type()
            .is_char_device()
    );
    let parts = std::fs::read_dir(dir.path())
        .unwrap()
        .filter(|e| {
            e.as_ref()
                .unwrap()
                .file_name()
                .to_string_lossy()
                .ends_with(".part")
        })
        .count();
    assert_eq!(parts, 0);
}

#[test]
fn a_depth_range_the_depth_buffer_cannot_hold_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    for camera in [
        r#"{"near": 1e-7}"#,
        r#"{"far": 1e20}"#,
        r#"{"near": 0.001, "far": 10000}"#,
    ] {
        std::fs::write(
            dir.path().join("s.json"),
            format!(r#"{{"camera": {camera}}}"#),
        )
        .unwrap();
        let out = lightbench(
            &["render", "--scene", "s.json", "--out", "o.png"],
            dir.path(),
        );
        assert_error(&out, &["camera.far", "1000000 times near"]);
        let out = lightbench(
            &["inspect", "--scene", "s.json", "--pixel", "1,1"],
            dir.path(),
        );
        assert_error(&out, &["camera.far"]);
    }
    // At the bound it renders.
    std::fs::write(
        dir.path().join("s.json"),
        r#"{"camera": {"near": 0.001, "far": 1000}}"#,
    )
    .unwrap();
    let out = lightbench(
        &[
            "render", "--scene", "s.json", "--size", "16x16", "--out", "o.png",
        ],
        dir.path(),
    );
    common::assert_success(&out);
}

/// A render stopped by a signal lightbench does not catch (SIGUSR1, SIGUSR2, SIGQUIT) leaves its
/// `.lightbench-PID-*.part`; the next write in that folder removes it once it is a minute old
/// and its process gone, and never another process's or a fresh one.
#[test]
fn a_later_run_removes_the_parts_a_stopped_one_left() {
    let dir = tempfile::tempdir().unwrap();
    let parts = || -> Vec<String> {
        std::fs::read_dir(dir.path())
            .unwrap()
            .flatten()
            .map(|e| e.file_name().to_string_lossy().into_owned())
            .filter(|n| n.ends_with(".part"))
            .collect()
    };
    // SIGQUIT is the same case (it stops the process as these do), with a core file besides.
    for signal in ["USR1", "USR2"] {
        let mut child = start_big_render(dir.path());
        let pid = child.id();
        let own = format!(".lightbench-{pid}-");
        let started = web_time::Instant::now();
        while !parts().iter().any(|p| p.starts_with(&own)) && started.elapsed().as_secs() < 60 {
            std::thread::sleep(std::time::Duration::from_millis(20));
        }
        assert!(
            std::process::Command::new("kill")
                .args([&format!("-{signal}"), &pid.to_string()])
                .status()
                .unwrap()
                .success()
        );
        child.wait().unwrap();
        let left: Vec<String> = parts()
            .into_iter()
            .filter(|p| p.starts_with(&own))
            .collect();
        assert_eq!(left.len(), 1, "SIG{signal}: {left:?}");
        // A minute and more ago.
        let aged = std::time::SystemTime::now() - std::time::Duration::from_secs(120);
        std::fs::File::options()
            .write(true)
            .open(dir.path().join(&left[0]))
            .unwrap()
            .set_modified(aged)
            .unwrap();
    }
    // Another live process's (this test's own pid), and a fresh one of a gone process: kept.
    let live = format!(".lightbench-{}-live.part", std::process::id());
    std::fs::write(dir.path().join(&live), b"x").unwrap();
    std::fs::File::options()
        .write(true)
        .open(dir.path().join(&live))
        .unwrap()
        .set_modified(std::time::SystemTime::now() - std::time::Duration::from_secs(120))
        .unwrap();
    let fresh = ".lightbench-4000000-fresh.part";
    std::fs::write(dir.path().join(fresh), b"x").unwrap();
    let out = lightbench(&["render", "--size", "16x16", "--out", "o.png"], dir.path());
    common::assert_success(&out);
    let mut left = parts();
    left.sort();
    let mut expected = vec![fresh.to_string(), live];
    expected.sort();
    assert_eq!(left, expected);
}

/// The OBJ's triangle count is taken as the parser reads faces: a face line that starts with
/// spaces, a tab or a no-break space counts too, so a file past the limit is refused before
/// anything is built.
#[test]
fn an_objs_faces_are_counted_as_the_parser_reads_them() {
    let dir = tempfile::tempdir().unwrap();
    // 5,001 faces of 1,002 corners (1,000 triangles each): past the 5 million allowed.
    let corners: Vec<String> = (1..=1002).map(|i| i.to_string()).collect();
    let face = corners.join(" ");
    for lead in [" ", "\t", "\u{a0}"] {
        let mut obj = String::from("v 0 0 0\nv 1 0 0\nv 0 1 0\n");
        for _ in 0..5001 {
            obj += lead;
            obj += "f ";
            obj += &face;
            obj += "\n";
        }
        std::fs::write(dir.path().join("m.obj"), &obj).unwrap();
        let scene = r#"{"objects": [{"kind": "mesh", "path": "m.obj"}]}"#;
        std::fs::write(dir.path().join("s.json"), scene).unwrap();
        let out = lightbench(
            &["render", "--scene", "s.json", "--out", "o.png"],
            dir.path(),
        );
        assert_error(&out, &["m.obj", "5001000", "5000000"]);
    }
}

/// An MTL named again and again is read once; more than 10,000 materials in all are refused.
#[test]
fn an_mtl_is_read_once_and_its_materials_are_limited() {
    let dir = tempfile::tempdir().unwrap();
    let (positions, indices) = common::cube();
    let mut obj = String::new();
    for _ in 0..2000 {
        obj += "mtllib m.mtl\n";
    }
    obj += "usemtl m2999\n";
    for [x, y, z] in &positions {
        obj += &format!("v {x} {y} {z}\n");
    }
    for t in indices.chunks(3) {
        obj += &format!("f {} {} {}\n", t[0] + 1, t[1] + 1, t[2] + 1);
    }
    std::fs::write(dir.path().join("cube.obj"), &obj).unwrap();
    let mut mtl = String::new();
    for i in 0..3000 {
        mtl += &format!("newmtl m{i}\nKd 0.8 0.3 0.2\nNs 30\n");
    }
    std::fs::write(dir.path().join("m.mtl"), &mtl).unwrap();
    let scene = r#"{"objects": [{"kind": "mesh", "path": "cube.obj", "material": "file"}]}"#;
    std::fs::write(dir.path().join("s.json"), scene).unwrap();
    // 3,000 materials once, not 6 million (it took gigabytes read 2,000 times).
    let out = lightbench(
        &[
            "render", "--scene", "s.json", "--size", "32x32", "--out", "o.png",
        ],
        dir.path(),
    );
    common::assert_success(&out);
    // A second MTL takes the count past 10,000: refused, naming the limit.
    let mut more = String::new();
    for i in 0..8000 {
        more += &format!("newmtl n{i}\n");
    }
    std::fs::write(dir.path().join("n.mtl"), &more).unwrap();
    std::fs::write(dir.path().join("cube.obj"), format!("mtllib n.mtl\n{obj}")).unwrap();
    let out = lightbench(
        &["render", "--scene", "s.json", "--out", "p.png"],
        dir.path(),
    );
    assert_error(&out, &["MTL", "10000"]);
    assert!(!dir.path().join("p.png").exists());
}

/// A glTF's node graph: a node its own child, two nodes each other's, a "diamond" (each node
/// listing the next twice: 2^n copies) and one child listed a million times are refused at
/// once, naming the node; a valid chain 100,000 deep loads (no recursion to overflow).
#[test]
fn gltf_node_graphs_that_are_no_tree_are_refused_and_deep_chains_load() {
    let dir = tempfile::tempdir().unwrap();
    let (positions, indices) = common::cube();
    let base: serde_json::Value =
        serde_json::from_str(&common::gltf_embedded(&positions, &indices, 1.0)).unwrap();
    let write = |nodes: serde_json::Value, roots: serde_json::Value| {
        let mut doc = base.clone();
        doc["nodes"] = nodes;
        doc["scenes"] = serde_json::json!([{ "nodes": roots }]);
        std::fs::write(dir.path().join("g.gltf"), doc.to_string()).unwrap();
        let scene = r#"{"objects": [{"kind": "mesh", "path": "g.gltf"}]}"#;
        std::fs::write(dir.path().join("s.json"), scene).unwrap();
        lightbench(
            &[
                "render", "--scene", "s.json", "--size", "32x32", "--out", "o.png",
            ],
            dir.path(),
        )
    };
    // Its own child; each other's; listed twice as a root.
    for (nodes, roots) in [
        (
            serde_json::json!([{"mesh": 0, "children": [0]}]),
            serde_json::json!([0]),
        ),
        (
            serde_json::json!([{"children": [1]}, {"mesh": 0, "children": [0]}]),
            serde_json::json!([0]),
        ),
        (serde_json::json!([{"mesh": 0}]), serde_json::json!([0, 0])),
    ] {
        let out = write(nodes, roots);
        assert_error(&out, &["g.gltf", "node 0", "reached twice", "tree"]);
    }
    // A diamond 40 levels deep: 2^40 copies, refused at the second level.
    let diamond: Vec<serde_json::Value> = (0..40)
        .map(|i| {
            if i == 39 {
                serde_json::json!({"mesh": 0})
            } else {
                serde_json::json!({"children": [i + 1, i + 1]})
            }
        })
        .collect();
    assert_error(
        &write(serde_json::json!(diamond), serde_json::json!([0])),
        &["node 1", "reached twice"],
    );
    // One child listed a million times.
    let many = serde_json::json!([{"children": vec![1; 1_000_000]}, {"mesh": 0}]);
    assert_error(
        &write(many, serde_json::json!([0])),
        &["node 1", "reached twice"],
    );
    // A valid chain 100,000 deep, the mesh at its end: drawn.
    let chain: Vec<serde_json::Value> = (0..100_000)
        .map(|i| {
            if i == 99_999 {
                serde_json::json!({"mesh": 0})
            } else {
                serde_json::json!({"children": [i + 1]})
            }
        })
        .collect();
    let out = write(serde_json::json!(chain), serde_json::json!([0]));
    common::assert_success(&out);
    assert!(dir.path().join("o.png").exists());
}

/// glTF accessors that hold what lightbench cannot read, or reach past their buffer, and a GLB
/// whose header lies about its length: each refused naming the accessor (they drew with exit
/// 0: an index accessor past its buffer fell back to no indices).
#[test]
fn gltf_accessors_are_checked_before_they_are_read() {
    let dir = tempfile::tempdir().unwrap();
    let (positions, indices) = common::cube();
    let base: serde_json::Value =
        serde_json::from_str(&common::gltf_embedded(&positions, &indices, 1.0)).unwrap();
    let scene = r#"{"objects": [{"kind": "mesh", "path": "g.gltf"}]}"#;
    std::fs::write(dir.path().join("s.json"), scene).unwrap();
    let render = |doc: &serde_json::Value| {
        std::fs::write(dir.path().join("g.gltf"), doc.to_string()).unwrap();
        lightbench(
            &[
                "render", "--scene", "s.json", "--size", "32x32", "--out", "o.png",
            ],
            dir.path(),
        )
    };
    assert!(render(&base).status.success(), "the cube itself is fine");
    type Change = Box<dyn Fn(&mut serde_json::Value)>;
    let cases: Vec<(Change, Vec<&str>)> = vec![
        (
            Box::new(|d| d["accessors"][1]["count"] = 1000.into()),
            vec!["accessor 1 (indices)", "past its buffer"],
        ),
        (
            Box::new(|d| d["accessors"][0]["type"] = "SCALAR".into()),
            vec!["accessor 0 (POSITION)", "SCALAR", "VEC3"],
        ),
        (
            Box::new(|d| d["accessors"][0]["type"] = "MAT4".into()),
            vec!["accessor 0 (POSITION)", "MAT4"],
        ),
        (
            Box::new(|d| d["accessors"][0]["componentType"] = 5121.into()),
            vec!["accessor 0 (POSITION)", "UNSIGNED_BYTE", "FLOAT"],
        ),
        (
            Box::new(|d| d["accessors"][1]["type"] = "VEC3".into()),
            vec!["accessor 1 (indices)", "VEC3", "SCALAR"],
        ),
        (
            Box::new(|d| {
                let normals = serde_json::json!({"bufferView": 0, "componentType": 5126, "count": 8, "type": "VEC2"});
                d["accessors"].as_array_mut().unwrap().push(normals);
                d["meshes"][0]["primitives"][0]["attributes"]["NORMAL"] = 2.into();
            }),
            vec!["accessor 2 (NORMAL)", "VEC2"],
        ),
        (
            Box::new(|d| {
                d["accessors"][0]["sparse"] = serde_json::json!({"count": 0,
                    "indices": {"bufferView": 1, "componentType": 5125},
                    "values": {"bufferView": 0}});
            }),
            vec!["accessor 0 (POSITION)", "sparse", "not supported"],
        ),
    ];
    for (change, words) in cases {
        let mut doc = base.clone();
        change(&mut doc);
        let out = render(&doc);
        let mut words = words;
        words.push("g.gltf");
        assert_error(&out, &words);
        assert!(
            !dir.path().join("o.png").exists()
                || std::fs::remove_file(dir.path().join("o.png")).is_ok()
        );
    }
    // A GLB whose header says it is shorter than the file.
    let mut glb = common::glb(&positions, &indices, 1.0);
    let short = (glb.len() as u32 - 4).to_le_bytes();
    glb[8..12].copy_from_slice(&short);
    std::fs::write(dir.path().join("g.glb"), &glb).unwrap();
    std::fs::write(
        dir.path().join("b.json"),
        r#"{"objects": [{"kind": "mesh", "path": "g.glb"}]}"#,
    )
    .unwrap();
    let out = lightbench(
        &["render", "--scene", "b.json", "--out", "b.png"],
        dir.path(),
    );
    assert_error(&out, &["g.glb", "GLB header says"]);
}

/// A scene shader with each mistake the GPU would refuse (wgpu panics on them), and each
/// source too big or too deep for naga and the driver's compiler (a stack overflow ends the
/// process): one line in the file's terms, before the GPU sees it, exit 1, nothing written.
#[test]
fn shaders_lightbench_cannot_draw_with_are_refused_in_the_files_terms() {
    let dir = tempfile::tempdir().unwrap();
    let base = lightbench::render::SCENE_WGSL;
    let fragment = "fn fs_main(in: VertexOut) -> @location(0) vec4<f32> {";
    let at_fragment = |body: &str| base.replacen(fragment, &format!("{fragment}\n{body}"), 1);
    let long_sum = vec!["in.uv.x"; 5000].join(" + ");
    let cases: Vec<(&str, String, &[&str])> = vec![
        ("empty", String::new(), &["there is no @vertex fn vs_main"]),
        (
            "fs_main renamed",
            base.replace("fn fs_main(", "fn fs_other("),
            &["there is no @fragment fn fs_main"],
        ),
        (
            "vs_main renamed",
            base.replace("fn vs_main(", "fn vs_other("),
            &["there is no @vertex fn vs_main"],
        ),
        (
            "binding moved",
            base.replace(
                "@group(1) @binding(1) var surface_texture",
                "@group(1) @binding(7) var surface_texture",
            ),
            &["surface_texture is at @group(1) @binding(7), where lightbench binds nothing"],
        ),
        (
            "binding retyped",
            base.replace(
                "var<uniform> frame: Frame;",
                "var<storage> frame: Frame;",
            ),
            &["frame at @group(0) @binding(0) must be a var<uniform>"],
        ),
        (
            "LIGHT_COUNT a const",
            base.replace(
                "override LIGHT_COUNT: u32 = 1u;",
                "const LIGHT_COUNT: u32 = 1u;",
            ),
            &["LIGHT_COUNT must be an override"],
        ),
        (
            "an unsigned colour",
            base.replacen(
                fragment,
                "fn fs_main(in: VertexOut) -> @location(0) vec4<u32> {\n    return vec4<u32>(1u);\n}\nfn fs_unused(in: VertexOut) -> vec4<f32> {",
                1,
            ),
            &["fs_main must return a vec4<f32> at @location(0)"],
        ),
        (
            "an extra binding",
            at_fragment("    if extra.x > 2.0 { return extra; }")
                + "\n@group(3) @binding(0) var<uniform> extra: vec4<f32>;\n",
            &["extra is at @group(3) @binding(0), where lightbench binds nothing"],
        ),
        (
            "a private array of 64 MiB",
            at_fragment("    huge[u32(in.uv.x)] = vec4<f32>(1.0);\n    if huge[3].x > 2.0 { return huge[4]; }")
                + "\nvar<private> huge: array<vec4<f32>, 4194304>;\n",
            &["more than the 64 KiB allowed per pixel"],
        ),
        (
            "a constant dividing by zero lights",
            at_fragment("    if PER_LIGHT > 100u { return vec4<f32>(1.0); }")
                + "\noverride PER_LIGHT: u32 = 8u / LIGHT_COUNT;\n",
            &["with LIGHT_COUNT = 0", "Division by zero"],
        ),
        (
            "a sum of 5,000 terms",
            at_fragment(&format!(
                "    let big = {long_sum};\n    if big > 1e9 {{ return vec4<f32>(big); }}"
            )),
            &["a statement longer than the 2000"],
        ),
        (
            "100 nested brackets",
            format!(
                "{base}\nfn deep() -> f32 {{ return {}1.0{}; }}\n",
                "(".repeat(100),
                ")".repeat(100)
            ),
            &["brackets nest deeper than the 64 allowed"],
        ),
        (
            "2 MiB",
            format!("{base}\n// {}\n", "x".repeat(2 << 20)),
            &["larger than the 1 MiB allowed"],
        ),
    ];
    for (i, (what, source, words)) in cases.iter().enumerate() {
        let folder = dir.path().join(format!("lab{i}"));
        std::fs::create_dir(&folder).unwrap();
        std::fs::write(folder.join("scene.wgsl"), source).unwrap();
        let folder = folder.display().to_string();
        let out = lightbench(
            &[
                "render",
                "--shaders",
                &folder,
                "--size",
                "32x24",
                "--out",
                "out.png",
            ],
            dir.path(),
        );
        assert_error(&out, words);
        assert!(!dir.path().join("out.png").exists(), "{what}");
    }
    // inspect says the same.
    let folder = dir.path().join("lab0").display().to_string();
    let out = lightbench(
        &["inspect", "--shaders", &folder, "--pixel", "1,1"],
        dir.path(),
    );
    assert_error(&out, &["there is no @vertex fn vs_main"]);
}

/// A shader every check passes whose Gouraud pipeline the GPU still refuses (more inter-stage
/// values than it takes): an error before anything is drawn when the scene needs that
/// pipeline; the scenes that need only the others draw.
#[test]
fn a_pipeline_the_gpu_refuses_later_is_an_error_not_a_panic() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::create_dir(dir.path().join("lab")).unwrap();
    std::fs::write(dir.path().join("lab/scene.wgsl"), common::wide_gouraud()).unwrap();
    std::fs::write(dir.path().join("gouraud.json"), r#"{"shading": "gouraud"}"#).unwrap();
    let args = ["render", "--shaders", "lab", "--size", "32x24", "--out"];
    let out = lightbench(&[&args[..], &["phong.png"]].concat(), dir.path());
    common::assert_success(&out);
    let out = lightbench(
        &[&args[..], &["gouraud.png", "--scene", "gouraud.json"]].concat(),
        dir.path(),
    );
    assert_error(
        &out,
        &[
            "the GPU refuses it for",
            "vs_gouraud",
            "max_inter_stage_shader_variables",
        ],
    );
    assert!(!dir.path().join("gouraud.png").exists());
}

/// A picture's own shader is code from whoever made the picture: without --trust-picture the
/// built-in shader draws it, in the usual time, and one line says so; with it, a shader that
/// loops is abandoned after the stated time, exit 1, nothing written.
#[test]
fn a_pictures_shader_runs_only_with_the_users_say_so_and_within_a_time() {
    use lightbench::render::shaders::CustomShader;
    let dir = tempfile::tempdir().unwrap();
    let metadata = Metadata {
        shader: Some(CustomShader {
            folder: "/somewhere/else".into(),
            source: common::looping(),
        }),
        ..Metadata::of_capture(&Scene::default(), dir.path(), &settings())
    };
    write_picture(&dir.path().join("loop.png"), &metadata);
    let started = web_time::Instant::now();
    let out = lightbench(
        &["render", "--from", "loop.png", "--out", "a.png"],
        dir.path(),
    );
    common::assert_success(&out);
    let note = String::from_utf8_lossy(&out.stderr);
    assert!(
        note.contains("loop.png was drawn with a shader of its own (from /somewhere/else); drawing with the built-in one")
            && note.lines().count() == 1,
        "{note}"
    );
    assert!(started.elapsed().as_secs() < 30);
    let builtin = lightbench(&["render", "--size", "32x24", "--out", "b.png"], dir.path());
    assert!(builtin.status.success());
    assert_eq!(
        image::open(dir.path().join("a.png")).unwrap().to_rgba8(),
        image::open(dir.path().join("b.png")).unwrap().to_rgba8()
    );
    // inspect too.
    let out = lightbench(
        &["inspect", "--from", "loop.png", "--pixel", "16,12"],
        dir.path(),
    );
    assert!(out.status.success());

    // Trusted, it loops: abandoned after the time allowed (2 s here), and the process ends.
    let started = web_time::Instant::now();
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_lightbench"))
        .args([
            "render",
            "--from",
            "loop.png",
            "--trust-picture",
            "--out",
            "c.png",
        ])
        .current_dir(dir.path())
        .env("LIGHTBENCH_DRAW_SECONDS", "2")
        .output()
        .unwrap();
    assert_error(&out, &["a draw took longer than 2 s and was abandoned"]);
    assert!(!dir.path().join("c.png").exists());
    assert!(started.elapsed().as_secs() < 60, "{:?}", started.elapsed());
}

/// A picture's scene reads files only inside the picture's folder: a path leading out (by
/// name, `..`, or a link) is refused with the path named, the same whether the file exists or
/// not, unless the user trusts the picture.
#[test]
fn a_picture_reads_files_only_from_its_own_folder() {
    use lightbench::scene::{Material, Surface};
    let dir = tempfile::tempdir().unwrap();
    let private = dir.path().join("private.png");
    image::RgbaImage::from_pixel(4, 4, image::Rgba([200, 10, 10, 255]))
        .save(&private)
        .unwrap();
    let sent = dir.path().join("sent");
    std::fs::create_dir(&sent).unwrap();
    std::fs::copy(&private, sent.join("inside.png")).unwrap();
    #[cfg(unix)]
    std::os::unix::fs::symlink(&private, sent.join("link.png")).unwrap();
    let picture_naming = |name: &str, texture: &str| {
        let mut scene = Scene::default();
        scene.objects[0].material = Material::of(Surface::Texture(texture.into()));
        let metadata = Metadata {
            scene,
            ..Metadata::of_capture(&Scene::default(), dir.path(), &settings())
        };
        write_picture(&sent.join(name), &metadata);
    };
    let private_name = private.display().to_string();
    let missing_name = dir.path().join("missing.png").display().to_string();
    let cases = [
        ("absolute.png", private_name.as_str()),
        ("missing.png", missing_name.as_str()),
        ("up.png", "../private.png"),
        ("through-link.png", "link.png"),
    ];
    for (name, said) in &cases {
        let texture = said;
        picture_naming(name, texture);
        for command in [
            &["render", "--from", name, "--out", "out.png"][..],
            &["inspect", "--from", name, "--pixel", "1,1"][..],
        ] {
            let out = lightbench(command, &sent);
            assert_error(
                &out,
                &[
                    &format!("its scene names {said}, outside the picture's folder"),
                    "--trust-picture",
                ],
            );
        }
        assert!(!sent.join("out.png").exists());
    }
    // Inside its folder: drawn. Trusted: the file outside too.
    picture_naming("inside-ok.png", "inside.png");
    let out = lightbench(
        &["render", "--from", "inside-ok.png", "--out", "in.png"],
        &sent,
    );
    common::assert_success(&out);
    let out = lightbench(
        &[
            "render",
            "--from",
            "absolute.png",
            "--trust-picture",
            "--out",
            "out.png",
        ],
        &sent,
    );
    common::assert_success(&out);
    assert_eq!(
        image::open(sent.join("in.png")).unwrap().to_rgba8(),
        image::open(sent.join("out.png")).unwrap().to_rgba8()
    );
}

/// A picture whose capture would draw more than a picture may ask (65536 x 65536 supersampled
/// 4x) is refused at once with the cost; --size draws another size, --trust-picture its own.
#[test]
fn a_pictures_capture_size_is_checked_against_its_cost() {
    let dir = tempfile::tempdir().unwrap();
    let huge = CaptureSettings {
        width: 65536,
        height: 65536,
        supersample: 4,
        ..settings()
    };
    let metadata = Metadata::of_capture(&Scene::default(), dir.path(), &huge);
    write_picture(&dir.path().join("huge.png"), &metadata);
    let started = web_time::Instant::now();
    let out = lightbench(
        &["render", "--from", "huge.png", "--out", "out.png"],
        dir.path(),
    );
    assert_error(
        &out,
        &[
            "it asks for a 65536x65536 capture supersampled 4x: 68719 megapixels drawn, more than the 67",
            "--size",
            "--trust-picture",
        ],
    );
    assert!(started.elapsed().as_secs() < 10);
    let out = lightbench(
        &[
            "render", "--from", "huge.png", "--size", "32x24", "--out", "out.png",
        ],
        dir.path(),
    );
    common::assert_success(&out);
}

/// A sheet's cells are limited (each costs a draw, however small): 64 x 64 values are refused
/// at once, naming the limit.
#[test]
fn a_sweep_has_at_most_1024_cells() {
    let dir = tempfile::tempdir().unwrap();
    let values: Vec<String> = (1..=64).map(|n| n.to_string()).collect();
    let across = format!("exponent={}", values.join(","));
    let down = format!("fov_y_deg={}", values.join(","));
    let started = web_time::Instant::now();
    let out = lightbench(
        &[
            "sweep", "--vary", &across, "--vary", &down, "--cell", "16x16", "--out", "s.png",
        ],
        dir.path(),
    );
    assert_error(
        &out,
        &["64 x 64 values make 4096 cells, more than the 1024 a sheet may have"],
    );
    assert!(started.elapsed().as_secs() < 10);
    assert!(!dir.path().join("s.png").exists());
}

/// `lightbench ARGS` in `dir` under an address-space cap of `kib` KiB (`ulimit -v`): memory a
/// person's machine may not have.
fn lightbench_capped(kib: u64, args: &[&str], dir: &Path) -> std::process::Output {
    let quoted: Vec<String> = args.iter().map(|a| format!("'{a}'")).collect();
    std::process::Command::new("sh")
        .arg("-c")
        .arg(format!(
            "ulimit -v {kib} && exec '{}' {}",
            env!("CARGO_BIN_EXE_lightbench"),
            quoted.join(" ")
        ))
        .current_dir(dir)
        .output()
        .unwrap()
}

/// Smooth normals cost what the mesh has, not the square of the faces meeting at a point: a
/// fan of 300,000 triangles round one vertex (which took minutes) reads at once.
#[test]
fn smooth_normals_are_linear_in_the_faces_that_meet_at_a_point() {
    let dir = tempfile::tempdir().unwrap();
    let n = 300_000;
    let mut obj = String::from("v 0 0 0\n");
    for i in 0..n {
        let a = std::f64::consts::TAU * i as f64 / n as f64;
        obj += &format!("v {:.7} 0 {:.7}\n", a.cos(), a.sin());
    }
    for i in 0..n {
        obj += &format!("f 1 {} {}\n", (i + 1) % n + 2, i + 2);
    }
    std::fs::write(dir.path().join("fan.obj"), obj).unwrap();
    std::fs::write(
        dir.path().join("fan.json"),
        r#"{"objects": [{"kind": "mesh", "path": "fan.obj", "normals": "smooth"}]}"#,
    )
    .unwrap();
    let started = web_time::Instant::now();
    let out = lightbench(
        &[
            "render", "--scene", "fan.json", "--size", "32x24", "--out", "fan.png",
        ],
        dir.path(),
    );
    common::assert_success(&out);
    // A bound against the quadratic cost (minutes), not a measure.
    assert!(started.elapsed().as_secs() < 60, "{:?}", started.elapsed());
}

/// A mesh whose reading would not fit in the memory the process may take is refused before it
/// is parsed, with both numbers; GPU memory running out is an error naming the object and its
/// size: never an abort.
#[test]
fn meshes_too_big_for_the_memory_left_are_refused_with_the_numbers() {
    let dir = tempfile::tempdir().unwrap();
    let faces = "f 1 2 3\n".repeat(2_000_000);
    std::fs::write(
        dir.path().join("many.obj"),
        format!("v 0 0 0\nv 1 0 0\nv 0 1 0\n{faces}"),
    )
    .unwrap();
    std::fs::write(
        dir.path().join("many.json"),
        r#"{"objects": [{"kind": "mesh", "path": "many.obj"}]}"#,
    )
    .unwrap();
    let out = lightbench_capped(
        1_200_000,
        &[
            "render",
            "--scene",
            "many.json",
            "--size",
            "32x24",
            "--out",
            "m.png",
        ],
        dir.path(),
    );
    assert_error(
        &out,
        &[
            "objects[0].path",
            "it has 2000000 triangles, which take about 1.8 GB to read, and this process may take",
        ],
    );
    // Two objects at the largest tessellation under a 2.4 GiB cap: the GPU's memory (on a CPU
    // rasteriser, the process's) runs out for the second (48-byte vertices, with tangents).
    std::fs::write(
        dir.path().join("two.json"),
        r#"{"objects": [{"kind": "sphere", "segments": [2048, 2048]},
                        {"kind": "torus", "segments": [2048, 2048]}]}"#,
    )
    .unwrap();
    let out = lightbench_capped(
        2_490_368,
        &[
            "render", "--scene", "two.json", "--size", "32x24", "--out", "t.png",
        ],
        dir.path(),
    );
    assert_error(
        &out,
        &["the GPU has no memory for objects[1]'s mesh (289 MiB)"],
    );
    assert!(!dir.path().join("t.png").exists());
}

/// A JPEG and a compare picture are made whole in memory: at 16384 x 16384 (3.2 and 2.1 GB) under
/// a 2 GiB cap they are refused at once with what they need and what is left, not aborted.
#[test]
fn pictures_made_whole_are_refused_when_they_would_not_fit_in_memory() {
    let dir = tempfile::tempdir().unwrap();
    let started = web_time::Instant::now();
    let out = lightbench_capped(
        2 << 20,
        &["render", "--size", "16384x16384", "--out", "big.jpg"],
        dir.path(),
    );
    assert_error(
        &out,
        &[
            "a 16384x16384 JPEG is made whole in memory, about 3.2 GB, and this process may take",
            "write a PNG",
        ],
    );
    let out = lightbench_capped(
        2 << 20,
        &[
            "render",
            "--size",
            "16384x16384",
            "--pane",
            r#"{"exponent": 5}"#,
            "--pane",
            r#"{"exponent": 50}"#,
            "--out",
            "panes.png",
        ],
        dir.path(),
    );
    assert_error(
        &out,
        &["a 16384x16384 picture of the panes is made whole in memory, about 2.1 GB"],
    );
    assert!(started.elapsed().as_secs() < 30);
    assert!(!dir.path().join("big.jpg").exists() && !dir.path().join("panes.png").exists());
}

/// On a terminal, a sweep that runs past a second shows its progress (through `script`, which
/// gives the command a terminal); a pipe gets none.
#[test]
fn long_work_shows_its_progress_on_a_terminal() {
    let dir = tempfile::tempdir().unwrap();
    let values: Vec<String> = (1..=40).map(|n| n.to_string()).collect();
    let command = format!(
        "'{}' sweep --vary exponent={} --vary fov_y_deg=30,40,50,60 --cell 160x120 --jobs 1 --out sheet.png",
        env!("CARGO_BIN_EXE_lightbench"),
        values.join(",")
    );
    let out = std::process::Command::new("script")
        .args(["-qec", &command, "/dev/null"])
        .current_dir(dir.path())
        .output()
        .expect("script (util-linux) gives the command a terminal");
    let shown = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success(), "{shown}");
    assert!(
        shown.contains("rendering [") && shown.contains("100%"),
        "{shown}"
    );
    let piped = lightbench(
        &[
            "sweep",
            "--vary",
            "exponent=1,2",
            "--cell",
            "16x16",
            "--out",
            "small.png",
        ],
        dir.path(),
    );
    assert!(piped.status.success());
    assert!(
        piped.stderr.is_empty(),
        "{}",
        String::from_utf8_lossy(&piped.stderr)
    );
}

//! The WGSL files validate, and the built-in textures are what their generator makes.

use lightbench::assets::{self, TextureSource, generate};
use wgpu::naga;

#[test]
fn every_wgsl_file_validates() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("shaders");
    let mut checked = 0;
    for entry in std::fs::read_dir(&dir).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_some_and(|e| e == "wgsl") {
            let source = std::fs::read_to_string(&path).unwrap();
            let module = naga::front::wgsl::parse_str(&source)
                .unwrap_or_else(|e| panic!("{}: {}", path.display(), e.emit_to_string(&source)));
            naga::valid::Validator::new(
                naga::valid::ValidationFlags::all(),
                naga::valid::Capabilities::empty(),
            )
            .validate(&module)
            .unwrap_or_else(|e| panic!("{}: {}", path.display(), e.emit_to_string(&source)));
            checked += 1;
        }
    }
    assert!(checked >= 1, "no WGSL file found in {}", dir.display());
}

#[test]
fn builtin_textures_are_what_the_generator_makes() {
    let wood = TextureSource::Builtin("wood".into()).load().unwrap();
    assert_eq!(
        wood,
        generate::wood(512),
        "assets/wood.png: run `cargo run --example make_assets`"
    );
    let sphere = TextureSource::Builtin("sphere".into()).load().unwrap();
    assert_eq!(
        sphere,
        generate::sphere(1024),
        "assets/sphere.png: run `cargo run --example make_assets`"
    );
}

#[test]
fn texture_errors_name_the_path() {
    let dir = tempfile::tempdir().unwrap();
    let missing = TextureSource::resolve("nothing.png", dir.path());
    let e = missing.load().unwrap_err().to_string();
    assert!(
        e.starts_with("cannot read texture") && e.contains("nothing.png"),
        "{e}"
    );

    std::fs::write(
        dir.path().join("corrupt.png"),
        b"\x89PNG\r\n\x1a\nnot really",
    )
    .unwrap();
    let e = TextureSource::resolve("corrupt.png", dir.path())
        .load()
        .unwrap_err()
        .to_string();
    assert!(
        e.starts_with("cannot decode texture") && e.contains("corrupt.png"),
        "{e}"
    );

    std::fs::write(dir.path().join("notes.txt"), b"hello").unwrap();
    let e = TextureSource::resolve("notes.txt", dir.path())
        .load()
        .unwrap_err()
        .to_string();
    assert!(e.contains("notes.txt"), "{e}");

    let e = TextureSource::Builtin("marble".into())
        .load()
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("builtin:marble") && e.contains(&assets::builtin_names()),
        "{e}"
    );
}

#[test]
fn relative_texture_paths_resolve_against_the_scene_folder() {
    let source = TextureSource::resolve("tex/a.png", std::path::Path::new("/scenes"));
    assert_eq!(source, TextureSource::File("/scenes/tex/a.png".into()));
    assert_eq!(
        TextureSource::resolve("builtin:wood", std::path::Path::new("/x")),
        TextureSource::Builtin("wood".into())
    );
}

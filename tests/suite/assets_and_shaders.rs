//! The WGSL files validate, and the built-in textures are what their generator makes.

use lightbench::assets::{self, generate};
use lightbench::scene::{BuiltinTexture, TextureSource};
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
    let wood = assets::load(&TextureSource::Builtin("wood".into())).unwrap();
    assert_eq!(
        wood,
        generate::wood(512),
        "assets/wood.png: run `cargo run --example make_assets`"
    );
    let planks = assets::load(&TextureSource::Builtin("planks".into())).unwrap();
    assert_eq!(
        planks,
        generate::planks(512),
        "assets/planks.png: run `cargo run --example make_assets`"
    );
    let sphere = assets::load(&TextureSource::Builtin("sphere".into())).unwrap();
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
    let e = assets::load(&missing).unwrap_err().to_string();
    assert!(
        e.starts_with("cannot read texture") && e.contains("nothing.png"),
        "{e}"
    );

    std::fs::write(
        dir.path().join("corrupt.png"),
        b"\x89PNG\r\n\x1a\nnot really",
    )
    .unwrap();
    let e = assets::load(&TextureSource::resolve("corrupt.png", dir.path()))
        .unwrap_err()
        .to_string();
    assert!(
        e.starts_with("cannot decode texture") && e.contains("corrupt.png"),
        "{e}"
    );

    std::fs::write(dir.path().join("notes.txt"), b"hello").unwrap();
    let e = assets::load(&TextureSource::resolve("notes.txt", dir.path()))
        .unwrap_err()
        .to_string();
    assert!(e.contains("notes.txt"), "{e}");

    let e = assets::load(&TextureSource::Builtin("marble".into()))
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("builtin:marble") && e.contains(&BuiltinTexture::names()),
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

/// The checkerboard's box filter: whole cells inside, the covered share across an edge, and
/// the average over many cells.
#[test]
fn the_checker_filter_is_the_share_of_the_footprint_on_other() {
    use lightbench::shading::{checker_other_share, odd_share};
    // Inside cell 0 (even) and cell 1 (odd) of a row; no footprint at all is the hard checker.
    assert_eq!(odd_share(0.5, 0.2), 0.0);
    assert_eq!(odd_share(1.5, 0.2), 1.0);
    assert_eq!(odd_share(1.5, 0.0), 1.0);
    // Centred on the edge at 1: half on each side; a quarter past it, a quarter on cell 0.
    assert!((odd_share(1.0, 0.5) - 0.5).abs() < 1e-6);
    assert!((odd_share(1.125, 0.5) - 0.75).abs() < 1e-6);
    // Ten cells wide: half of them odd.
    assert!((odd_share(3.0, 10.0) - 0.5).abs() < 1e-6);
    // Two axes: `other` where exactly one of the rows is odd.
    let cells = [4, 2];
    assert_eq!(checker_other_share(cells, [0.1, 0.1], [0.01, 0.01]), 0.0);
    assert_eq!(checker_other_share(cells, [0.3, 0.1], [0.01, 0.01]), 1.0);
    assert_eq!(checker_other_share(cells, [0.3, 0.7], [0.01, 0.01]), 0.0);
    assert!((checker_other_share(cells, [0.25, 0.1], [0.02, 0.01]) - 0.5).abs() < 1e-5);
}

/// The `PREFIX*` constants of the built-in scene shader, by name.
fn shader_constants(prefix: &str) -> std::collections::BTreeMap<String, u32> {
    let module = naga::front::wgsl::parse_str(lightbench::render::SCENE_WGSL).unwrap();
    let mut in_wgsl = std::collections::BTreeMap::new();
    for (_, constant) in module.constants.iter() {
        let Some(name) = constant.name.as_deref().filter(|n| n.starts_with(prefix)) else {
            continue;
        };
        let value = match module.global_expressions[constant.init] {
            naga::Expression::Literal(naga::Literal::U32(v)) => v,
            ref other => panic!("{name} is not a u32 literal: {other:?}"),
        };
        in_wgsl.insert(name.to_string(), value);
    }
    in_wgsl
}

/// A table's GPU numbers under the shader's names: the scene file's name, upper-cased
/// (`blinn_phong` is `MODE_BLINN_PHONG`); numbered 0.. without gaps, so they index the table.
fn rust_numbers<T: serde::Serialize>(
    prefix: &str,
    all: &[T],
    number: impl Fn(&T) -> u32,
) -> std::collections::BTreeMap<String, u32> {
    let table: std::collections::BTreeMap<String, u32> = all
        .iter()
        .map(|item| {
            let file_name = serde_json::to_value(item).unwrap();
            let name = format!("{prefix}{}", file_name.as_str().unwrap().to_uppercase());
            (name, number(item))
        })
        .collect();
    let mut numbers: Vec<u32> = table.values().copied().collect();
    numbers.sort();
    assert_eq!(
        numbers,
        (0..all.len() as u32).collect::<Vec<_>>(),
        "{table:?}"
    );
    table
}

/// The shader's `MODE_*`, `LIGHT_*` and `TONE_*` constants are the Rust tables' GPU numbers,
/// one for one: a mode, a light kind or a tone mapper added on one side only, or numbered
/// differently, fails here (the `LIGHT_COUNT` override is no kind, and no constant).
#[test]
fn the_shaders_mode_and_light_kind_numbers_are_the_rust_tables() {
    use lightbench::scene::{LightKind, Shading, ToneMapping};
    assert_eq!(
        shader_constants("TONE_"),
        rust_numbers("TONE_", ToneMapping::ALL, |tone| tone.gpu_index())
    );
    assert_eq!(
        shader_constants("MODE_"),
        rust_numbers("MODE_", Shading::ALL, |mode| mode.info().gpu_index)
    );
    assert_eq!(
        shader_constants("LIGHT_"),
        rust_numbers("LIGHT_", LightKind::ALL, |kind| kind.gpu_index())
    );
}

/// Every object kind has a name, a label and a default shape of its own kind.
#[test]
fn every_object_kind_names_itself_and_makes_its_default_shape() {
    use lightbench::scene::ShapeKind;
    for &kind in ShapeKind::ALL {
        assert_eq!(kind.default_shape().kind(), kind);
        assert_eq!(
            serde_json::to_value(kind).unwrap().as_str().unwrap(),
            kind.name()
        );
        assert_eq!(kind.label().to_lowercase(), kind.name());
    }
}

/// The web page's worker decodes large pictures (`render::answer_picture`) and the page takes
/// its answer in (`render::unpack_picture`): the same pixels, or relief texels, as decoding
/// in the page, the same error for a file that is missing or damaged, and a made-up answer
/// refused.
#[test]
fn a_picture_decoded_by_the_pages_worker_is_the_one_decoded_in_the_page() {
    use lightbench::render::{Decoded, answer_picture, decode, unpack_picture};
    use lightbench::scene::Role;
    let dir = tempfile::tempdir().unwrap();
    let picture = dir.path().join("p.png");
    image::RgbaImage::from_fn(37, 21, |x, y| {
        image::Rgba([x as u8 * 6, y as u8 * 11, 200, 255])
    })
    .save(&picture)
    .unwrap();
    let damaged = dir.path().join("d.png");
    std::fs::write(&damaged, b"\x89PNG\r\n\x1a\nnot a png at all").unwrap();
    let tag = |role| match role {
        Role::Colour => 0u8,
        Role::Normals => 1,
        Role::Heights => 2,
    };
    for path in [picture, damaged, dir.path().join("gone.png")] {
        for role in [Role::Colour, Role::Normals, Role::Heights] {
            let source = TextureSource::File(path.clone());
            let input = [&[tag(role)], path.display().to_string().as_bytes()].concat();
            let answer = answer_picture(&input).unwrap();
            let case = format!("{} as {role:?}", path.display());
            match (
                unpack_picture(&source, role, &answer),
                decode(&source, role, None),
            ) {
                (Ok(Decoded::Colour(a)), Ok(Decoded::Colour(b))) => assert_eq!(a, b, "{case}"),
                (Ok(Decoded::Relief(a)), Ok(Decoded::Relief(b))) => {
                    assert_eq!(
                        (a.width, a.height, &a.texels),
                        (b.width, b.height, &b.texels),
                        "{case}"
                    )
                }
                (Err(a), Err(b)) => assert_eq!(a.to_string(), b.to_string(), "{case}"),
                _ => panic!("{case}: the worker's answer and the page's decoding differ"),
            }
        }
    }
    assert!(answer_picture(&[9, b'x']).is_err());
    let source = TextureSource::File("p.png".into());
    for made_up in [
        &[][..],
        &[0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 2, 3],
        &[1, 0],
        &[2, 9, 9, 9, 9],
    ] {
        assert!(
            unpack_picture(&source, Role::Colour, made_up).is_err(),
            "{made_up:?}"
        );
    }
}

//! The scene file: defaults, round trips, and errors that name the field and the value.

use lightbench::scene::{Scene, Shading, Shape, Srgb, Surface};

use crate::common;

/// The example of the scene file format, as the README shows it.
const COURSE_SCENE: &str = r##"{
  "camera": { "eye": [0, 3, 8], "target": [0, 0, 0], "up": [0, 1, 0],
              "fov_y_deg": 45, "near": 0.1, "far": 100 },
  "lights": [
    { "kind": "point", "position": [10, 0, 10], "attenuation": [1, 0, 0],
      "ambient": "#646464", "diffuse": "#ffffff", "specular": "#ffffff", "on": true }
  ],
  "shading": "phong",
  "color_space": "linear",
  "normals": "finite_difference",
  "background": "#000000ff",
  "objects": [
    { "kind": "plane",  "visible": true, "position": [0, -1, 0], "size": [10, 10],
      "material": { "texture": "builtin:planks", "shininess": 20, "uv_scale": [2, 4] } },
    { "kind": "sphere", "visible": true, "position": [-1.5, 0, 0], "radius": 1,
      "segments": [64, 32], "material": { "texture": "builtin:sphere", "shininess": 20 } },
    { "kind": "torus",  "visible": true, "position": [1.5, 0, 0], "major_radius": 1,
      "minor_radius": 0.35, "segments": [64, 32],
      "material": { "checker": { "cells": [26, 10], "color": "#e0a030", "other": "#000000" },
                    "ambient": [1, 1, 1], "diffuse": [1, 1, 1], "specular": [1, 1, 1],
                    "shininess": 20 } }
  ]
}"##;

/// The same scene as files wrote it before lights were a list and materials had reflectances.
const OLD_COURSE_SCENE: &str = r##"{
  "camera": { "eye": [0, 3, 8], "target": [0, 0, 0], "up": [0, 1, 0],
              "fov_y_deg": 45, "near": 0.1, "far": 100 },
  "light": { "position": [10, 0, 10], "ambient": "#646464", "diffuse": "#ffffff",
             "specular": "#ffffff", "exponent": 20, "attenuation": [1, 0, 0] },
  "shading": "phong",
  "color_space": "linear",
  "normals": "finite_difference",
  "background": "#000000ff",
  "objects": [
    { "kind": "plane",  "visible": true, "position": [0, -1, 0], "size": [10, 10],
      "material": { "texture": "builtin:wood" } },
    { "kind": "sphere", "visible": true, "position": [-1.5, 0, 0], "radius": 1,
      "segments": [64, 32], "material": { "texture": "builtin:sphere" } },
    { "kind": "torus",  "visible": true, "position": [1.5, 0, 0], "major_radius": 1,
      "minor_radius": 0.35, "segments": [64, 32],
      "material": { "checker": { "cells": [26, 10], "color": "#e0a030", "other": "#000000" } } }
  ]
}"##;

fn error_of(json: &str) -> String {
    Scene::from_json(json)
        .expect_err("the scene should be rejected")
        .to_string()
}

#[test]
fn the_documented_example_is_the_default_scene() {
    assert_eq!(Scene::from_json(COURSE_SCENE).unwrap(), Scene::default());
    // The old file is the course's scene as it was then, its floor the untiled wood.
    let before = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/fixtures/course-before-planks.json");
    assert_eq!(
        Scene::from_json(OLD_COURSE_SCENE).unwrap(),
        Scene::load(&before).unwrap()
    );
}

#[test]
fn an_empty_file_takes_every_default() {
    assert_eq!(Scene::from_json("{}").unwrap(), Scene::default());
    let scene = Scene::from_json(r#"{"light": {"exponent": 64}}"#).unwrap();
    assert!(scene.objects.iter().all(|o| o.material.shininess == 64.0));
    assert_eq!(scene.lights[0].ambient, Srgb([100, 100, 100]));
    assert_eq!(scene.objects.len(), 3, "objects not given: the course's");
}

#[test]
fn objects_take_per_kind_defaults() {
    let scene = Scene::from_json(r#"{"objects": [{"kind": "torus"}, {"kind": "plane"}]}"#).unwrap();
    assert_eq!(
        scene.objects[0].shape,
        Shape::Torus {
            major_radius: 1.0,
            minor_radius: 0.35
        }
    );
    assert_eq!(scene.objects[0].segments, [64, 32]);
    assert_eq!(scene.objects[1].shape, Shape::Plane { size: [10.0, 10.0] });
    assert!(scene.objects[1].visible);
    assert_eq!(scene.objects[1].opacity, 1.0);
}

#[test]
fn a_scene_survives_a_round_trip() {
    let mut scene = Scene {
        shading: Shading::BlinnPhong,
        ..Scene::default()
    };
    scene.objects[0].material.shininess = 123.25;
    scene.lights[0].diffuse = Srgb([1, 2, 3]);
    scene.objects[1].opacity = 0.5;
    scene.objects[1].rotation_deg = glam::Vec3::new(10.0, 20.0, 30.0);
    scene.objects[2].material.surface = Surface::Color(Srgb([0xab, 0xcd, 0xef]));
    let json = scene.to_json();
    assert!(
        json.contains("\"#abcdef\""),
        "colours are written as hex: {json}"
    );
    assert_eq!(Scene::from_json(&json).unwrap(), scene);
}

#[test]
fn unknown_fields_are_named() {
    let e = error_of(r#"{"lihgt": {}}"#);
    assert!(e.contains("unknown field `lihgt`"), "{e}");
    let e = error_of(r#"{"light": {"exponnent": 3}}"#);
    assert!(e.contains("light") && e.contains("`exponnent`"), "{e}");
    let e = error_of(r#"{"objects": [{"kind": "sphere", "radious": 2}]}"#);
    assert!(e.contains("objects[0]") && e.contains("`radious`"), "{e}");
    let e =
        error_of(r#"{"objects": [{"kind": "sphere", "material": {"checker": {"cols": [1, 2]}}}]}"#);
    assert!(e.contains("`cols`"), "{e}");
}

#[test]
fn fields_of_another_kind_are_rejected() {
    let e = error_of(r#"{"objects": [{"kind": "plane", "radius": 2}]}"#);
    assert!(
        e.contains("objects[0]") && e.contains("a plane has no field `radius`"),
        "{e}"
    );
    let e = error_of(r#"{"objects": [{"kind": "torus", "size": [1, 1]}]}"#);
    assert!(e.contains("a torus has no field `size`"), "{e}");
}

#[test]
fn wrong_types_name_the_field_and_the_value() {
    let e = error_of(r#"{"light": {"exponent": "high"}}"#);
    assert!(
        e.contains("light.exponent") && e.contains("\"high\""),
        "{e}"
    );
    let e = error_of(r#"{"shading": "toon"}"#);
    assert!(e.contains("shading") && e.contains("toon"), "{e}");
    let e = error_of(r##"{"light": {"ambient": "#12345"}}"##);
    assert!(e.contains("light.ambient") && e.contains("#12345"), "{e}");
    let e = error_of(r#"{"objects": [{"kind": "cube"}]}"#);
    assert!(e.contains("objects[0]") && e.contains("cube"), "{e}");
}

#[test]
fn malformed_json_says_where() {
    let e = error_of("{\n  \"light\": {\n    \"exponent\": 20,,\n  }\n}");
    assert!(e.contains("line 3"), "{e}");
}

#[test]
fn out_of_range_values_name_the_field_and_the_value() {
    let cases = [
        (r#"{"light": {"exponent": 0}}"#, "light.exponent", "0"),
        (r#"{"light": {"exponent": -2.5}}"#, "light.exponent", "-2.5"),
        (r#"{"light": {"exponent": 1e40}}"#, "light.exponent", "inf"),
        (
            r#"{"light": {"attenuation": [0, 0, 0]}}"#,
            "light.attenuation",
            "[0, 0, 0]",
        ),
        (
            r#"{"light": {"attenuation": [1, -1, 0]}}"#,
            "light.attenuation",
            "-1",
        ),
        (
            r#"{"camera": {"fov_y_deg": 180}}"#,
            "camera.fov_y_deg",
            "180",
        ),
        (r#"{"camera": {"near": 0}}"#, "camera.near", "0"),
        (r#"{"camera": {"near": 5, "far": 2}}"#, "camera.far", "2"),
        (
            r#"{"camera": {"eye": [0, 0, 0]}}"#,
            "camera.target",
            "[0.0, 0.0, 0.0]",
        ),
        (r#"{"camera": {"up": [0, -3, -8]}}"#, "camera.up", "-8"),
        (
            r#"{"objects": [{"kind": "sphere", "radius": -1}]}"#,
            "objects[0].radius",
            "-1",
        ),
        (
            r#"{"objects": [{"kind": "torus", "minor_radius": 0}]}"#,
            "objects[0].minor_radius",
            "0",
        ),
        (
            r#"{"objects": [{"kind": "plane", "size": [1, 0]}]}"#,
            "objects[0].size",
            "[1.0, 0.0]",
        ),
        (
            r#"{"objects": [{"kind": "sphere", "segments": [0, 10]}]}"#,
            "objects[0].segments",
            "[0, 10]",
        ),
        (
            r#"{"objects": [{"kind": "sphere", "segments": [3, 1]}]}"#,
            "objects[0].segments",
            "[3, 1]",
        ),
        (
            r#"{"objects": [{"kind": "plane", "segments": [100000, 100000]}]}"#,
            "objects[0].segments",
            "100000",
        ),
        (
            r#"{"objects": [{"kind": "sphere", "opacity": 1.5}]}"#,
            "objects[0].opacity",
            "1.5",
        ),
        (
            r#"{"objects": [{"kind": "sphere", "scale": [1, 0, 1]}]}"#,
            "objects[0].scale",
            "0.0",
        ),
        (
            r#"{"objects": [{"kind": "sphere"}, {"kind": "sphere", "material": {"texture": "builtin:marble"}}]}"#,
            "objects[1].material.texture",
            "builtin:marble",
        ),
        (
            r#"{"objects": [{"kind": "sphere", "material": {"checker": {"cells": [0, 4]}}}]}"#,
            "objects[0].material.checker.cells",
            "[0, 4]",
        ),
    ];
    for (json, field, value) in cases {
        let e = error_of(json);
        assert!(
            e.starts_with(field),
            "{json}: the error should start with {field}: {e}"
        );
        assert!(
            e.contains(value),
            "{json}: the error should show {value}: {e}"
        );
    }
}

#[test]
fn load_names_the_file() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("bad.json");
    std::fs::write(&path, r#"{"light": {"exponent": -1}}"#).unwrap();
    let e = Scene::load(&path).unwrap_err().to_string();
    assert!(
        e.starts_with(&format!("{}: light.exponent", path.display())),
        "{e}"
    );
    let e = Scene::load(&dir.path().join("missing.json"))
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("cannot read scene file") && e.contains("missing.json"),
        "{e}"
    );
}

#[test]
fn objects_scale_then_turn_about_x_then_y_then_z_then_move() {
    use glam::Vec3;
    let mut object = Scene::default().objects[1].clone();
    object.position = Vec3::new(1.0, 2.0, 3.0);
    object.scale = Vec3::new(2.0, 3.0, 4.0);
    object.rotation_deg = Vec3::new(90.0, 0.0, 90.0);
    let m = object.world_from_object();
    // +y, scaled to 3, turned 90° about x to +z (3); the turn about z leaves +z alone.
    let p = m.transform_point3(Vec3::Y) - object.position;
    assert!(p.distance(Vec3::new(0.0, 0.0, 3.0)) < 1e-5, "{p}");
    // +x, scaled to 2, stays on x under the turn about x, then goes to +y about z.
    let p = m.transform_point3(Vec3::X) - object.position;
    assert!(p.distance(Vec3::new(0.0, 2.0, 0.0)) < 1e-5, "{p}");
}

/// The material and lights of the issue's examples, read as written.
#[test]
fn materials_and_lights_read_as_documented() {
    use lightbench::scene::{LightKind, Material, Preset};
    let scene = Scene::from_json(
        r##"{
  "lights": [
    { "kind": "point", "position": [10, 0, 10], "attenuation": [1, 0, 0],
      "ambient": "#646464", "diffuse": "#ffffff", "specular": "#ffffff", "on": true, "name": "key" },
    { "kind": "directional", "direction": [-1, -1, -1], "diffuse": "#404060" },
    { "kind": "spot", "position": [0, 4, 0], "direction": [0, -1, 0],
      "inner_deg": 12.5, "outer_deg": 17.5, "attenuation": [1, 0.09, 0.032], "on": false }
  ],
  "objects": [
    { "kind": "plane", "material": { "texture": "builtin:wood",
        "ambient": [1, 1, 1], "diffuse": [1, 1, 1], "specular": [0.5, 0.25, 1], "shininess": 20 } },
    { "kind": "sphere", "material": { "preset": "brass" } },
    { "kind": "torus", "material": { "preset": "gold", "shininess": 80, "color": "#ff0000" } },
    { "kind": "sphere" }
  ]
}"##,
    )
    .unwrap();
    assert_eq!(scene.lights.len(), 3);
    assert_eq!(scene.lights[0].name, "key");
    assert_eq!(scene.lights[1].kind, LightKind::Directional);
    assert_eq!(scene.lights[1].diffuse, Srgb([0x40, 0x40, 0x60]));
    // Not given: today's light's values.
    assert_eq!(scene.lights[1].specular, Srgb::WHITE);
    assert_eq!(scene.lights[1].ambient, Srgb([0x64, 0x64, 0x64]));
    assert!(!scene.lights[2].on);
    assert_eq!(scene.lights[2].outer_deg, 17.5);
    let floor = &scene.objects[0].material;
    assert_eq!(floor.specular, glam::Vec3::new(0.5, 0.25, 1.0));
    assert_eq!(floor.surface, Surface::Texture("builtin:wood".into()));
    // A preset: the table's values, n = its shininess × 128, C white.
    let brass = &scene.objects[1].material;
    assert_eq!(brass.diffuse, glam::Vec3::new(0.780392, 0.568627, 0.113725));
    assert!((brass.shininess - 0.21794872 * 128.0).abs() < 1e-4);
    assert_eq!(brass.surface, Surface::Color(Srgb::WHITE));
    // Fields beside a preset override it.
    let gold = &scene.objects[2].material;
    assert_eq!(gold.shininess, 80.0);
    assert_eq!(gold.ambient, Material::preset(Preset::Gold).ambient);
    assert_eq!(gold.surface, Surface::Color(Srgb([255, 0, 0])));
    // No material: Ka = Kd = Ks = 1, n 20.
    assert_eq!(scene.objects[3].material, Material::default());
    // What lightbench writes, it reads back.
    assert_eq!(Scene::from_json(&scene.to_json()).unwrap(), scene);
    assert_eq!(Preset::ALL.len(), 24);
}

/// The old single light still means one point light, its exponent every material's shininess
/// unless a material gives its own.
#[test]
fn the_old_light_is_one_point_light_and_its_exponent_the_default_shininess() {
    let scene = Scene::from_json(
        r#"{"light": {"position": [1, 2, 3], "exponent": 64},
            "objects": [{"kind": "sphere"}, {"kind": "torus", "material": {"shininess": 5}}]}"#,
    )
    .unwrap();
    assert_eq!(scene.lights.len(), 1);
    assert_eq!(scene.lights[0].kind, lightbench::scene::LightKind::Point);
    assert_eq!(scene.lights[0].position, glam::Vec3::new(1.0, 2.0, 3.0));
    assert_eq!(scene.objects[0].material.shininess, 64.0);
    assert_eq!(scene.objects[1].material.shininess, 5.0);
    // Neither: today's light, n 20.
    let scene = Scene::from_json(r#"{"objects": [{"kind": "sphere"}]}"#).unwrap();
    assert_eq!(scene.lights, vec![lightbench::scene::Light::default()]);
    assert_eq!(scene.objects[0].material.shininess, 20.0);
}

#[test]
fn bad_lights_and_materials_name_the_field_and_the_value() {
    let nine = format!(
        r#"{{"lights": [{}]}}"#,
        [r#"{"kind": "point"}"#; 9].join(", ")
    );
    for (json, words) in [
        (nine.as_str(), &["lights", "9 lights", "at most 8"][..]),
        (
            r#"{"lights": [{"kind": "laser"}]}"#,
            &["lights[0].kind", "laser", "point, directional, spot"],
        ),
        (
            r#"{"objects": [{"kind": "sphere", "material": {"preset": "unobtainium"}}]}"#,
            &["preset", "unobtainium", "emerald", "yellow_rubber"],
        ),
        (
            r#"{"lights": [{"kind": "spot", "inner_deg": 20, "outer_deg": 20}]}"#,
            &[
                "lights[0].outer_deg",
                "greater than inner_deg (20)",
                "got 20",
            ],
        ),
        (
            r#"{"lights": [{"kind": "spot", "inner_deg": 0}]}"#,
            &["lights[0].inner_deg", "between 0 and 90", "got 0"],
        ),
        (
            r#"{"lights": [{"kind": "directional", "direction": [0, 0, 0]}]}"#,
            &["lights[0].direction", "must not be zero", "[0.0, 0.0, 0.0]"],
        ),
        (
            r#"{"objects": [{"kind": "sphere", "material": {"diffuse": [0.5, 1.5, 0]}}]}"#,
            &["objects[0].material.diffuse", "between 0 and 1", "1.5"],
        ),
        (
            r#"{"objects": [{"kind": "sphere", "material": {"shininess": 0}}]}"#,
            &["objects[0].material.shininess", "> 0", "got 0"],
        ),
        (
            r#"{"light": {}, "lights": []}"#,
            &["`light`", "`lights`", "not both"],
        ),
        (
            r#"{"lights": [{"kind": "directional", "position": [1, 2, 3]}]}"#,
            &["lights[0]", "a directional light has no field `position`"],
        ),
        (
            r##"{"objects": [{"kind": "sphere", "material": {"color": "#ff0000", "texture": "a.png"}}]}"##,
            &["objects[0]", "one surface colour", "color and texture"],
        ),
        (
            r#"{"light": {"exponent": -1}}"#,
            &["light.exponent", "got -1"],
        ),
    ] {
        let e = error_of(json);
        for w in words {
            assert!(e.contains(w), "{json}: the error should mention {w}: {e}");
        }
        assert_eq!(e.lines().count(), 1, "{e}");
    }
}

/// The same errors on the command line: one line, exit 1, nothing written.
#[test]
fn bad_lights_are_one_line_on_the_command_line() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(
        dir.path().join("bad.json"),
        r#"{"lights": [{"kind": "spot", "inner_deg": 30, "outer_deg": 10}]}"#,
    )
    .unwrap();
    let out = common::lightbench(
        &["render", "--scene", "bad.json", "--out", "out.png"],
        dir.path(),
    );
    common::assert_error(&out, &["bad.json", "lights[0].outer_deg", "got 10"]);
    assert!(!dir.path().join("out.png").exists());
}

#[test]
fn a_texture_repeat_is_read_written_only_when_set_and_checked() {
    let scene = Scene::from_json(
        r#"{"objects": [{"kind": "plane", "material": {"texture": "builtin:planks", "uv_scale": [3, 0.5]}}]}"#,
    )
    .unwrap();
    assert_eq!(scene.objects[0].material.uv_scale, [3.0, 0.5]);
    assert_eq!(Scene::from_json(&scene.to_json()).unwrap(), scene);
    // Once (the default) is not written: files stay what they were before it.
    let once = Scene::from_json(r#"{"objects": [{"kind": "plane"}]}"#).unwrap();
    assert!(!once.to_json().contains("uv_scale"));
    for bad in ["[0, 1]", "[1, -2]", "[1, 1e9]"] {
        let e = error_of(&format!(
            r#"{{"objects": [{{"kind": "plane", "material": {{"uv_scale": {bad}}}}}]}}"#
        ));
        assert!(
            e.contains("objects[0].material.uv_scale") && e.contains("between 0.01 and 1000"),
            "{bad}: {e}"
        );
    }
}

#[test]
fn a_value_of_the_wrong_type_is_named_in_the_file_s_words() {
    for (json, said) in [
        (
            r#"{"camera": {"near": "x"}}"#,
            r#"camera.near (line 1 column 23): expected a number, got "x""#,
        ),
        (
            r#"{"objects": [{"kind": "sphere", "segments": [8, -3]}]}"#,
            "objects[0].segments[1]",
        ),
        (
            r#"{"objects": [{"kind": "plane", "material": {"uv_scale": [1]}}]}"#,
            "objects[0].material.uv_scale (line 1 column 59): expected 2 numbers, got 1",
        ),
        (
            r#"{"lights": [{"on": 1}]}"#,
            "lights[0].on (line 1 column 20): expected a boolean, got 1",
        ),
    ] {
        let e = error_of(json);
        assert!(e.contains(said), "{json}: {e}");
        for rust in ["f32", "u32", "usize", "invalid type", "invalid value"] {
            assert!(!e.contains(rust), "{json}: {e}");
        }
    }
    let e = error_of(r#"{"objects": [{"kind": "sphere", "segments": [8, -3]}]}"#);
    assert!(
        e.contains("expected a whole number, 0 or more, got -3"),
        "{e}"
    );
}

/// A mesh drawn with its file's materials may have values set over them (`over`): read and
/// written back, checked like any material's, and refused where there are no file materials.
#[test]
fn a_mesh_with_its_files_materials_takes_values_over_them() {
    let text = r#"{"objects": [{"kind": "mesh", "path": "cube.obj",
        "material": {"file": true, "over": {"shininess": 50, "specular": [1, 0.5, 0]}}}]}"#;
    let scene = Scene::from_json(text).unwrap();
    let Some(mesh) = scene.objects[0].shape.mesh_file() else {
        panic!("a mesh")
    };
    assert_eq!(mesh.over.shininess, Some(50.0));
    assert_eq!(mesh.over.specular, Some(glam::Vec3::new(1.0, 0.5, 0.0)));
    assert_eq!(mesh.over.ambient, None);
    assert_eq!(Scene::from_json(&scene.to_json()).unwrap(), scene);
    // Without values over them, nothing is written: files are as they were.
    let plain = Scene::from_json(
        r#"{"objects": [{"kind": "mesh", "path": "cube.obj", "material": "file"}]}"#,
    )
    .unwrap();
    assert!(!plain.to_json().contains("over"));
    for (bad, words) in [
        (
            r#"{"objects": [{"kind": "mesh", "path": "c.obj", "material": {"over": {"shininess": 5}}}]}"#,
            "`over` sets values over a mesh's own materials",
        ),
        (
            r#"{"objects": [{"kind": "mesh", "path": "c.obj", "material": {"file": true, "over": {"ambient": [2, 0, 0]}}}]}"#,
            "objects[0].material.over.ambient: each of the 3 reflectances must be between 0 and 1",
        ),
        (
            r#"{"objects": [{"kind": "mesh", "path": "c.obj", "material": {"file": true, "over": {"shininess": 0}}}]}"#,
            "objects[0].material.over.shininess: must be a finite number > 0",
        ),
        (
            r#"{"objects": [{"kind": "mesh", "path": "c.obj", "material": {"file": true, "over": {"shine": 5}}}]}"#,
            "unknown field `shine`",
        ),
    ] {
        let e = Scene::from_json(bad).unwrap_err().to_string();
        assert!(e.contains(words), "{bad}: {e}");
    }
}

/// A new object of any kind is placed in view of the course's camera (a 16:9 view), its box
/// apart from every other object's, and as near the camera's target as that allows.
#[test]
fn a_new_object_is_placed_in_view_on_no_other_object() {
    use lightbench::scene::ShapeKind;
    let scene = Scene::default();
    let aspect = 16.0 / 9.0;
    for &kind in ShapeKind::ALL {
        let shape = kind.default_shape();
        let place = scene.free_place(&shape, aspect);
        let mut object = lightbench::scene::Object::new(kind, place, Surface::default());
        object.shape = shape;
        let (lo, hi) = object.world_bounds();
        for other in &scene.objects {
            let (a, b) = other.world_bounds();
            let depth = hi.min(b) - lo.max(a);
            assert!(
                depth.min_element() <= 1e-3,
                "{kind:?} at {place} overlaps {:?}",
                (a, b)
            );
        }
        // Wholly in view, but for a plane larger than the view: its middle, then.
        let clip = scene.camera.clip_from_world(aspect);
        let in_view = |p: glam::Vec3| {
            let ndc = clip.project_point3(p);
            ndc.x.abs() <= 1.0 && ndc.y.abs() <= 1.0
        };
        if kind == ShapeKind::Plane {
            assert!(in_view(place), "{kind:?} at {place}");
        } else {
            for corner in object.world_corners() {
                assert!(in_view(corner), "{kind:?} at {place}: {corner}");
            }
        }
        // Near the target, but for the plane, which crosses every object near it.
        if kind != ShapeKind::Plane {
            assert!(
                place.distance(scene.camera.target) < 6.0,
                "{kind:?} at {place}"
            );
        }
    }
}

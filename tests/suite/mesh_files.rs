//! Meshes from files (OBJ, glTF): normals as asked, fitting, the file's materials, the same
//! pixels from either format, and one clear error for each kind of bad file.

use crate::common;

use std::path::{Path, PathBuf};

use glam::Vec3;
use lightbench::mesh::{Faces, Meshes, Model};
use lightbench::render::Renderer;
use lightbench::scene::{
    MeshFile, MeshNormals, NormalSource, Object, Scene, Shading, Shape, ShapeKind, Srgb, Surface,
};

fn fixture(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/fixtures/meshes")
        .join(name)
}

fn mesh_object(path: &Path, normals: MeshNormals, crease_deg: f32) -> Object {
    let mut object = Object::new(ShapeKind::Mesh, Vec3::ZERO, Surface::Color(Srgb::WHITE));
    object.shape = Shape::Mesh(MeshFile {
        path: path.display().to_string(),
        normals,
        crease_deg,
        ..Default::default()
    });
    object
}

/// Equal images, or a failure that says how many pixels differ (not the pixels).
fn assert_same_pixels(a: &image::RgbaImage, b: &image::RgbaImage, what: &str) {
    assert_eq!(a.dimensions(), b.dimensions(), "{what}");
    let differ = a.pixels().zip(b.pixels()).filter(|(p, q)| p != q).count();
    assert_eq!(differ, 0, "{what}: {differ} pixels differ");
}

fn load(object: &Object) -> std::sync::Arc<Model> {
    Meshes::default()
        .get(object, NormalSource::default(), Path::new("."))
        .unwrap()
}

fn normals_of(model: &Model) -> Vec<Vec3> {
    model
        .mesh
        .vertices
        .iter()
        .map(|v| v.normal.into())
        .collect()
}

#[test]
fn crease_deg_keeps_a_cubes_edges_hard_and_180_rounds_them() {
    let cube = fixture("cube.obj");
    // The file has no normals: "file" computes smooth ones, with the default crease (60°).
    for normals in [MeshNormals::File, MeshNormals::Smooth, MeshNormals::Flat] {
        let model = load(&mesh_object(&cube, normals, 60.0));
        assert_eq!(model.triangles(), 12);
        // Four corners a face, each with the face's own normal.
        assert_eq!(model.mesh.vertices.len(), 24, "{normals:?}");
        for n in normals_of(&model) {
            let axis = n.abs().max_element();
            assert!(
                (axis - 1.0).abs() < 1e-6,
                "{normals:?}: {n} is not a face's normal"
            );
        }
    }
    let rounded = load(&mesh_object(&cube, MeshNormals::Smooth, 180.0));
    assert_eq!(rounded.mesh.vertices.len(), 8);
    for v in &rounded.mesh.vertices {
        let expected = Vec3::from(v.position).normalize();
        assert!(Vec3::from(v.normal).angle_between(expected) < 1e-4);
    }
}

#[test]
fn smooth_normals_of_a_sphere_follow_it_and_flat_ones_follow_its_faces() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("sphere.obj");
    std::fs::write(&path, common::sphere_obj(48, 24)).unwrap();
    let smooth = load(&mesh_object(&path, MeshNormals::Smooth, 60.0));
    // The poles' quads are triangles with two corners in one place: skipped.
    assert_eq!(smooth.triangles(), 48 * 24 * 2 - 2 * 48);
    assert!(
        smooth.warnings.iter().any(|w| w.contains("96 degenerate")),
        "{:?}",
        smooth.warnings
    );
    // Its seam is written twice, the copies 1e-16 apart: smoothed across all the same.
    let mut worst = 0.0f32;
    for v in &smooth.mesh.vertices {
        worst = worst.max(Vec3::from(v.normal).angle_between(Vec3::from(v.position)));
    }
    assert!(worst.to_degrees() < 1.0, "smooth: {}°", worst.to_degrees());

    let flat = load(&mesh_object(&path, MeshNormals::Flat, 60.0));
    let m = &flat.mesh;
    let mut off_radial = 0;
    for t in m.indices.chunks_exact(3) {
        let [a, b, c] = [0, 1, 2].map(|k| m.vertices[t[k] as usize]);
        let face = (Vec3::from(b.position) - Vec3::from(a.position))
            .cross(Vec3::from(c.position) - Vec3::from(a.position))
            .normalize();
        for v in [a, b, c] {
            // (acos near 1 is too coarse in f32 to compare nearly equal vectors.)
            assert!(
                Vec3::from(v.normal).distance(face) < 1e-5,
                "{:?} {face}",
                v.normal
            );
            if Vec3::from(v.normal).angle_between(Vec3::from(v.position)) > 0.01 {
                off_radial += 1;
            }
        }
    }
    // Flat: most corners' normals are not the sphere's.
    assert!(off_radial > m.indices.len() / 2);
}

#[test]
fn the_files_normals_are_used_when_it_has_them() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("tilted.obj");
    // A triangle in the xz plane whose file normals lean towards +x.
    std::fs::write(
        &path,
        "v 0 0 0\nv 0 0 1\nv 1 0 0\nvn 0.6 0.8 0\nf 1//1 2//1 3//1\n",
    )
    .unwrap();
    let file = load(&mesh_object(&path, MeshNormals::File, 60.0));
    for n in normals_of(&file) {
        assert!(n.distance(Vec3::new(0.6, 0.8, 0.0)) < 1e-6, "{n}");
    }
    let computed = load(&mesh_object(&path, MeshNormals::Smooth, 60.0));
    for n in normals_of(&computed) {
        assert!(n.distance(Vec3::Y) < 1e-6, "{n}");
    }
}

#[test]
fn fit_centres_the_model_and_makes_its_largest_side_2() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("far.obj");
    std::fs::write(
        &path,
        "v 10 20 30\nv 18 20 30\nv 10 24 30\nv 10 20 31\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n",
    )
    .unwrap();
    let mut object = mesh_object(&path, MeshNormals::Smooth, 60.0);
    let bounds = |model: &Model| {
        model.mesh.vertices.iter().fold(
            (Vec3::splat(f32::MAX), Vec3::splat(f32::MIN)),
            |(lo, hi), v| (lo.min(v.position.into()), hi.max(v.position.into())),
        )
    };
    let (lo, hi) = bounds(&load(&object));
    assert!(lo.distance(Vec3::new(-1.0, -0.5, -0.125)) < 1e-6, "{lo}");
    assert!(hi.distance(Vec3::new(1.0, 0.5, 0.125)) < 1e-6, "{hi}");
    if let Shape::Mesh(mesh) = &mut object.shape {
        mesh.fit = false;
    }
    let (lo, hi) = bounds(&load(&object));
    assert_eq!(
        (lo, hi),
        (Vec3::new(10.0, 20.0, 30.0), Vec3::new(18.0, 24.0, 31.0))
    );
}

#[test]
fn an_mtl_gives_each_part_its_material() {
    let model = load(&mesh_object(&fixture("cube.obj"), MeshNormals::File, 60.0));
    let materials: Vec<_> = model
        .parts
        .iter()
        .map(|p| p.material.clone().unwrap())
        .collect();
    assert_eq!(materials.len(), 2);
    assert_eq!(materials[0].name, "red");
    assert_eq!(materials[0].ambient, Some(Vec3::new(0.2, 0.0, 0.0)));
    assert_eq!(materials[0].diffuse, Some(Vec3::new(0.8, 0.1, 0.1)));
    assert_eq!(materials[0].specular, Some(Vec3::splat(0.5)));
    assert_eq!(materials[0].shininess, Some(50.0));
    assert_eq!(materials[1].name, "blue");
    // Two faces red, four blue.
    assert_eq!(model.parts[0].indices, 0..12);
    assert_eq!(model.parts[1].indices, 12..36);
}

#[test]
fn gltf_node_transforms_place_the_mesh() {
    let dir = tempfile::tempdir().unwrap();
    let (positions, indices) = common::cube();
    let path = dir.path().join("big.glb");
    std::fs::write(&path, common::glb(&positions, &indices, 3.0)).unwrap();
    let mut object = mesh_object(&path, MeshNormals::File, 60.0);
    if let Shape::Mesh(mesh) = &mut object.shape {
        mesh.fit = false;
    }
    let model = load(&object);
    let largest = model
        .mesh
        .vertices
        .iter()
        .map(|v| Vec3::from(v.position).abs().max_element())
        .fold(0.0, f32::max);
    assert_eq!(largest, 3.0, "the node's scale of 3 applies");
}

/// The cube as OBJ, as .glb (scaled 3 by its node, fitted back) and as .gltf with its buffer
/// in a data: URI: the same pixels.
#[test]
fn an_obj_cube_and_the_same_cube_as_gltf_render_identical_pixels() {
    let gpu = common::gpu();
    let dir = tempfile::tempdir().unwrap();
    let (positions, indices) = common::cube();
    let glb = dir.path().join("cube.glb");
    std::fs::write(&glb, common::glb(&positions, &indices, 3.0)).unwrap();
    let gltf = dir.path().join("cube.gltf");
    std::fs::write(&gltf, common::gltf_embedded(&positions, &indices, 1.0)).unwrap();
    let mut renderer = Renderer::new(&gpu.device, &gpu.queue);
    let render = |renderer: &mut Renderer, path: &Path, shading: Shading| {
        let mut scene = Scene::default();
        scene.camera.eye = Vec3::new(3.0, 2.5, 4.0);
        scene.lights[0].position = Vec3::new(4.0, 6.0, 3.0);
        scene.shading = shading;
        let mut cube = mesh_object(path, MeshNormals::File, 60.0);
        cube.rotation_deg = Vec3::new(0.0, 20.0, 0.0);
        cube.material.surface = Surface::Color(Srgb([200, 120, 60]));
        scene.objects = vec![cube];
        renderer
            .render_image(&scene, dir.path(), 96, 72, 4)
            .unwrap()
    };
    for shading in [Shading::Phong, Shading::Normals] {
        let obj = render(&mut renderer, &fixture("cube.obj"), shading);
        let lit = obj.pixels().filter(|p| p.0[..3] != [0, 0, 0]).count();
        assert!(lit > 1500, "{shading:?}: the cube covers {lit} pixels");
        assert_same_pixels(&obj, &render(&mut renderer, &glb, shading), ".obj and .glb");
        assert_same_pixels(
            &obj,
            &render(&mut renderer, &gltf, shading),
            ".obj and .gltf",
        );
    }
}

/// Normals mode writes N·0.5 + 0.5: a face of the cube (seen head on, not turned) is exactly
/// its normal's colour, all over.
#[test]
fn in_normals_mode_each_face_has_exactly_its_normals_colour() {
    let gpu = common::gpu();
    let mut renderer = Renderer::new(&gpu.device, &gpu.queue);
    // From +z, +x and +y in turn: the face seen fills the middle of the image.
    for (eye, normal) in [
        (Vec3::new(0.0, 0.0, 5.0), Vec3::Z),
        (Vec3::new(5.0, 0.0, 0.0), Vec3::X),
        (Vec3::new(0.0, -5.0, 0.001), -Vec3::Y),
    ] {
        let mut scene = Scene::default();
        scene.camera.eye = eye;
        scene.shading = Shading::Normals;
        scene.objects = vec![mesh_object(&fixture("cube.obj"), MeshNormals::Flat, 60.0)];
        let image = renderer
            .render_image(&scene, Path::new("."), 64, 64, 1)
            .unwrap();
        let expected = (normal * 0.5 + Vec3::splat(0.5))
            .to_array()
            .map(|c| (c * 255.0).round() as u8);
        for y in 24..40 {
            for x in 24..40 {
                assert_eq!(
                    image.get_pixel(x, y).0[..3],
                    expected,
                    "from {eye} at ({x}, {y})"
                );
            }
        }
    }
}

/// A mesh's MTL material draws as the scene material with the same Ka, Kd, Ks and n.
#[test]
fn a_meshs_mtl_material_matches_the_same_scene_material_pixel_for_pixel() {
    let gpu = common::gpu();
    let dir = tempfile::tempdir().unwrap();
    let obj = std::fs::read_to_string(fixture("cube.obj")).unwrap();
    // One material for the whole cube.
    let one = obj
        .replace("usemtl blue\n", "")
        .replace("usemtl red", "usemtl brass")
        .replace("cube.mtl", "one.mtl");
    std::fs::write(dir.path().join("one.obj"), one).unwrap();
    std::fs::write(
        dir.path().join("one.mtl"),
        "newmtl brass\nKa 0.33 0.22 0.03\nKd 0.78 0.57 0.11\nKs 0.99 0.94 0.81\nNs 27.9\n",
    )
    .unwrap();
    let mut renderer = Renderer::new(&gpu.device, &gpu.queue);
    let mut scene = Scene::default();
    scene.camera.eye = Vec3::new(3.0, 2.5, 4.0);
    scene.lights[0].position = Vec3::new(4.0, 6.0, 3.0);
    let mut cube = mesh_object(&dir.path().join("one.obj"), MeshNormals::File, 60.0);
    if let Shape::Mesh(mesh) = &mut cube.shape {
        mesh.file_materials = true;
    }
    // What the file says, all of it, replaces the object's material.
    cube.material = lightbench::scene::Material::preset(lightbench::scene::Preset::Jade);
    scene.objects = vec![cube.clone()];
    let from_file = renderer
        .render_image(&scene, dir.path(), 96, 72, 4)
        .unwrap();
    if let Shape::Mesh(mesh) = &mut cube.shape {
        mesh.file_materials = false;
    }
    cube.material = lightbench::scene::Material {
        surface: Surface::Color(Srgb::WHITE),
        ambient: Vec3::new(0.33, 0.22, 0.03),
        diffuse: Vec3::new(0.78, 0.57, 0.11),
        specular: Vec3::new(0.99, 0.94, 0.81),
        shininess: 27.9,
        roughness: None,
        uv_scale: lightbench::scene::UV_ONCE,
        relief: None,
    };
    scene.objects = vec![cube];
    let from_scene = renderer
        .render_image(&scene, dir.path(), 96, 72, 4)
        .unwrap();
    assert!(from_file.pixels().filter(|p| p.0[..3] != [0, 0, 0]).count() > 1500);
    assert_same_pixels(
        &from_file,
        &from_scene,
        "the MTL's material and the scene's",
    );
}

/// With two materials in its file, every pixel of the cube is what one of them gives alone.
#[test]
fn a_file_with_two_materials_draws_each_part_with_its_own() {
    let gpu = common::gpu();
    let mut renderer = Renderer::new(&gpu.device, &gpu.queue);
    let model = load(&mesh_object(&fixture("cube.obj"), MeshNormals::File, 60.0));
    let mut scene = Scene::default();
    scene.camera.eye = Vec3::new(3.0, 2.5, 4.0);
    scene.lights[0].position = Vec3::new(4.0, 6.0, 3.0);
    let mut cube = mesh_object(&fixture("cube.obj"), MeshNormals::File, 60.0);
    let mut render = |cube: &Object| {
        scene.objects = vec![cube.clone()];
        renderer
            .render_image(&scene, Path::new("."), 96, 72, 1)
            .unwrap()
    };
    if let Shape::Mesh(mesh) = &mut cube.shape {
        mesh.file_materials = true;
    }
    let both = render(&cube);
    if let Shape::Mesh(mesh) = &mut cube.shape {
        mesh.file_materials = false;
    }
    let alone: Vec<_> = model
        .parts
        .iter()
        .map(|part| {
            cube.material = part.material.as_ref().unwrap().over(&cube.material);
            render(&cube)
        })
        .collect();
    let (mut red, mut blue) = (0, 0);
    for (x, y, p) in both.enumerate_pixels() {
        if p.0[..3] == [0, 0, 0] {
            continue;
        }
        match (p == alone[0].get_pixel(x, y), p == alone[1].get_pixel(x, y)) {
            (true, _) => red += 1,
            (_, true) => blue += 1,
            _ => panic!("pixel ({x}, {y}) is neither material's: {p:?}"),
        }
    }
    assert!(red > 300 && blue > 300, "red {red}, blue {blue}");
}

/// Each bad file: exit 1, one line naming the file and why, on the command line.
#[test]
fn bad_mesh_files_are_one_clear_error() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let (positions, indices) = common::cube();
    let glb = common::glb(&positions, &indices, 1.0);
    std::fs::write(d.join("half.glb"), &glb[..glb.len() / 2]).unwrap();
    std::fs::write(d.join("picture.obj"), b"\x89PNG\r\n\x1a\n\0\0\0\rIHDR").unwrap();
    std::fs::write(d.join("noise.glb"), [7u8; 300]).unwrap();
    std::fs::write(d.join("model.stl"), "solid x\nendsolid x\n").unwrap();
    std::fs::write(
        d.join("cut.obj"),
        "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nf 1 2 9\n",
    )
    .unwrap();
    std::fs::write(d.join("points.obj"), "v 0 0 0\nv 1 0 0\n").unwrap();
    // One face of 5,000,003 corners: 5,000,001 triangles, one more than allowed.
    let mut huge = String::from("v 0 0 0\nv 1 0 0\nv 0 1 0\nf");
    huge.push_str(&" 1".repeat(5_000_003));
    std::fs::write(d.join("huge.obj"), huge).unwrap();
    // A glTF claiming 15,000,003 indices: refused before its buffer is read.
    let claims = String::from_utf8(
        glb[20..20 + u32::from_le_bytes(glb[12..16].try_into().unwrap()) as usize].to_vec(),
    )
    .unwrap()
    .replace(r#""count": 36"#, r#""count": 15000003"#);
    std::fs::write(
        d.join("claims.gltf"),
        claims.replace(
            r#""byteLength": 240}"#,
            r#""uri": "none.bin", "byteLength": 240}"#,
        ),
    )
    .unwrap();
    let cases: [(&str, &[&str]); 9] = [
        ("gone.obj", &["gone.obj", "No such file"]),
        ("half.glb", &["half.glb", "not a valid glTF"]),
        ("picture.obj", &["picture.obj", "not an OBJ file"]),
        ("noise.glb", &["noise.glb", "not a valid glTF"]),
        (
            "model.stl",
            &["model.stl", "OBJ (.obj) and glTF (.gltf, .glb)", ".stl"],
        ),
        ("cut.obj", &["cut.obj", "not a valid OBJ", "out of bounds"]),
        ("points.obj", &["points.obj", "no triangles"]),
        ("huge.obj", &["huge.obj", "5000001 triangles", "5000000"]),
        ("claims.gltf", &["claims.gltf", "5000001 triangles"]),
    ];
    for (file, words) in cases {
        let scene = format!(r#"{{"objects": [{{"kind": "mesh", "path": "{file}"}}]}}"#);
        std::fs::write(d.join("scene.json"), scene).unwrap();
        std::fs::write(d.join("out.png"), b"before").unwrap();
        let output =
            common::lightbench(&["render", "--scene", "scene.json", "--out", "out.png"], d);
        let mut words = words.to_vec();
        words.push("objects[0].path");
        common::assert_error(&output, &words);
        // The output that was there is kept.
        assert_eq!(
            std::fs::read(d.join("out.png")).unwrap(),
            b"before",
            "{file}"
        );
    }
}

/// A capture embeds the mesh's absolute path: `--from` renders it again from anywhere, and
/// says which file is missing once it is gone.
#[test]
fn a_capture_of_a_mesh_renders_again_and_says_when_the_file_is_gone() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    std::fs::create_dir(d.join("models")).unwrap();
    std::fs::copy(fixture("cube.obj"), d.join("models/cube.obj")).unwrap();
    std::fs::copy(fixture("cube.mtl"), d.join("models/cube.mtl")).unwrap();
    std::fs::write(
        d.join("models/scene.json"),
        r#"{"objects": [{"kind": "mesh", "path": "cube.obj", "material": "file"},
                        {"kind": "teapot", "position": [2.5, 0, 0]}]}"#,
    )
    .unwrap();
    let run = |args: &[&str]| {
        let output = common::lightbench(args, d);
        common::assert_success(&output);
    };
    run(&[
        "render",
        "--scene",
        "models/scene.json",
        "--size",
        "96x64",
        "--out",
        "a.png",
    ]);
    std::fs::create_dir(d.join("elsewhere")).unwrap();
    let again = common::lightbench(
        &["render", "--from", "../a.png", "--out", "b.png"],
        &d.join("elsewhere"),
    );
    common::assert_success(&again);
    let (a, b) = (
        image::open(d.join("a.png")).unwrap().to_rgba8(),
        image::open(d.join("elsewhere/b.png")).unwrap().to_rgba8(),
    );
    assert_same_pixels(&a, &b, "the capture and its --from");
    std::fs::remove_file(d.join("models/cube.obj")).unwrap();
    let gone = common::lightbench(&["render", "--from", "a.png", "--out", "c.png"], d);
    let cube = std::path::absolute(d.join("models/cube.obj")).unwrap();
    common::assert_error(
        &gone,
        &[
            "objects[0].path",
            &cube.display().to_string(),
            "No such file",
        ],
    );
}

/// The teapot is a kind like the others: in the scene file, and swept.
#[test]
fn the_teapot_sweeps_like_any_object() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    std::fs::write(
        d.join("pot.json"),
        r#"{"objects": [{"kind": "teapot", "size": 1.5, "segments": [6, 6], "material": {"preset": "gold"}}]}"#,
    )
    .unwrap();
    let output = common::lightbench(
        &[
            "sweep",
            "--scene",
            "pot.json",
            "--vary",
            "objects.0.size=0.5,1,1.5",
            "--cell",
            "48x48",
            "--out",
            "sheet.png",
        ],
        d,
    );
    common::assert_success(&output);
    let sheet = image::open(d.join("sheet.png")).unwrap().to_rgba8();
    assert!(sheet.width() >= 3 * 48);
    // A teapot's size is one number, a plane's two.
    std::fs::write(
        d.join("bad.json"),
        r#"{"objects": [{"kind": "teapot", "size": [1, 2]}]}"#,
    )
    .unwrap();
    let bad = common::lightbench(&["render", "--scene", "bad.json"], d);
    common::assert_error(&bad, &["objects[0]", "a teapot's `size` is one number"]);
}

/// Found by the mesh_file fuzz target: one vertex 10^18 away made fitted triangles so small
/// that their f32 normals were NaN. Normals are unit however large or small a triangle is.
#[test]
fn normals_stay_unit_however_far_a_vertex_is() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("far.obj");
    std::fs::write(
        &path,
        "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1777777777777777777\nf 1 2 3\nf 1 2 4\n",
    )
    .unwrap();
    for normals in [MeshNormals::File, MeshNormals::Smooth, MeshNormals::Flat] {
        let model = load(&mesh_object(&path, normals, 60.0));
        for n in normals_of(&model) {
            assert!((n.length() - 1.0).abs() < 1e-4, "{normals:?}: {n}");
        }
    }
}

/// A glTF quad whose base colour texture is a PNG in a data: URI (with texture coordinates), or
/// the same without them.
fn textured_quad_gltf(with_uvs: bool) -> String {
    use base64::Engine;
    let b64 = |bytes: &[u8]| base64::engine::general_purpose::STANDARD.encode(bytes);
    // Cyan and red halves, left and right.
    let texture = image::RgbaImage::from_fn(8, 8, |x, _| {
        image::Rgba(if x < 4 {
            [0, 255, 255, 255]
        } else {
            [255, 0, 0, 255]
        })
    });
    let mut png = Vec::new();
    texture
        .write_to(&mut std::io::Cursor::new(&mut png), image::ImageFormat::Png)
        .unwrap();
    let positions: [[f32; 3]; 4] = [
        [-1.0, -1.0, 0.0],
        [1.0, -1.0, 0.0],
        [1.0, 1.0, 0.0],
        [-1.0, 1.0, 0.0],
    ];
    let uvs: [[f32; 2]; 4] = [[0.0, 1.0], [1.0, 1.0], [1.0, 0.0], [0.0, 0.0]];
    let indices: [u32; 6] = [0, 1, 2, 0, 2, 3];
    let mut buffer: Vec<u8> = positions
        .iter()
        .flatten()
        .flat_map(|c| c.to_le_bytes())
        .collect();
    buffer.extend(uvs.iter().flatten().flat_map(|c| c.to_le_bytes()));
    buffer.extend(indices.iter().flat_map(|i| i.to_le_bytes()));
    let attributes = if with_uvs {
        r#"{"POSITION": 0, "TEXCOORD_0": 1}"#
    } else {
        r#"{"POSITION": 0}"#
    };
    format!(
        r#"{{"asset": {{"version": "2.0"}}, "scene": 0, "scenes": [{{"nodes": [0]}}], "nodes": [{{"mesh": 0}}],
"meshes": [{{"primitives": [{{"attributes": {attributes}, "indices": 2, "material": 0}}]}}],
"materials": [{{"pbrMetallicRoughness": {{"baseColorTexture": {{"index": 0}}, "baseColorFactor": [1, 1, 1, 1]}}}}],
"textures": [{{"source": 0}}],
"images": [{{"uri": "data:image/png;base64,{png}"}}],
"buffers": [{{"uri": "data:application/octet-stream;base64,{data}", "byteLength": {len}}}],
"bufferViews": [{{"buffer": 0, "byteOffset": 0, "byteLength": 48}}, {{"buffer": 0, "byteOffset": 48, "byteLength": 32}},
 {{"buffer": 0, "byteOffset": 80, "byteLength": 24}}],
"accessors": [{{"bufferView": 0, "componentType": 5126, "count": 4, "type": "VEC3", "min": [-1, -1, 0], "max": [1, 1, 0]}},
 {{"bufferView": 1, "componentType": 5126, "count": 4, "type": "VEC2"}},
 {{"bufferView": 2, "componentType": 5125, "count": 6, "type": "SCALAR"}}]}}"#,
        png = b64(&png),
        data = b64(&buffer),
        len = buffer.len()
    )
}

/// A glTF's base colour texture, inside the file, is the surface colour C; without texture
/// coordinates its faces show one colour, with a warning.
#[test]
fn a_gltf_texture_inside_the_file_colours_the_mesh() {
    let gpu = common::gpu();
    let dir = tempfile::tempdir().unwrap();
    let mut renderer = Renderer::new(&gpu.device, &gpu.queue);
    let mut colours = Vec::new();
    for with_uvs in [true, false] {
        let path = dir.path().join(format!("quad{with_uvs}.gltf"));
        std::fs::write(&path, textured_quad_gltf(with_uvs)).unwrap();
        let mut quad = mesh_object(&path, MeshNormals::File, 60.0);
        if let Shape::Mesh(mesh) = &mut quad.shape {
            mesh.file_materials = true;
        }
        let model = load(&quad);
        let warned = model
            .warnings
            .iter()
            .any(|w| w.contains("no texture coordinates"));
        assert_eq!(warned, !with_uvs, "{:?}", model.warnings);
        let mut scene = Scene {
            shading: Shading::Unlit,
            ..Scene::default()
        };
        scene.camera.eye = Vec3::new(0.0, 0.0, 4.0);
        scene.objects = vec![quad];
        let image = renderer
            .render_image(&scene, dir.path(), 64, 64, 1)
            .unwrap();
        colours.push([16, 48].map(|x| image.get_pixel(x, 32).0));
    }
    // With texture coordinates: cyan on the left, red on the right, as the image has them.
    assert_eq!(colours[0][0][..3], [0, 255, 255], "{colours:?}");
    assert_eq!(colours[0][1][..3], [255, 0, 0], "{colours:?}");
    // Without: one colour all over.
    assert_eq!(colours[1][0], colours[1][1], "{colours:?}");
}

/// Compare panes set their exponent (and a preset's Ka, Kd, Ks) over a mesh's own materials:
/// comparing exponents on a model drawn with its file's materials shows the difference.
#[test]
fn compare_panes_set_their_values_over_a_meshs_own_materials() {
    use lightbench::compare::{Compare, Pane};
    let gpu = common::gpu();
    let mut renderer = Renderer::new(&gpu.device, &gpu.queue);
    let mut scene = Scene::default();
    // The red +z face head on, the light beside the eye: its highlight is in view.
    scene.camera.eye = Vec3::new(0.8, 0.8, 5.0);
    scene.lights[0].position = Vec3::new(-0.8, 0.8, 5.0);
    let mut cube = mesh_object(&fixture("cube.obj"), MeshNormals::File, 60.0);
    if let Shape::Mesh(mesh) = &mut cube.shape {
        mesh.file_materials = true;
    }
    scene.objects = vec![cube];
    let compare = Compare {
        on: true,
        panes: vec![
            Pane::new(50.0, lightbench::scene::Shading::Phong),
            Pane::new(3.0, lightbench::scene::Shading::Phong),
            Pane::new(50.0, lightbench::scene::Shading::Phong)
                .with(lightbench::compare::PRESET, lightbench::scene::Preset::Gold),
        ],
        object: Some(0),
        ..Compare::default()
    };
    let mut render = |scene: &Scene| {
        renderer
            .render_image(scene, Path::new("."), 96, 72, 1)
            .unwrap()
    };
    let own = render(&scene);
    let panes: Vec<_> = (0..3)
        .map(|i| render(&compare.pane_scene(i, &scene)))
        .collect();
    // Pane B's n 3 against the file's Ns (50 on the red face in view).
    let differ = |a: &image::RgbaImage, b: &image::RgbaImage| {
        a.pixels().zip(b.pixels()).filter(|(p, q)| p != q).count()
    };
    assert!(differ(&own, &panes[1]) > 500, "n 3 shows");
    assert!(differ(&panes[0], &panes[1]) > 500, "the panes differ");
    assert!(differ(&panes[0], &panes[2]) > 500, "gold's Ka, Kd, Ks show");
}

/// The web page's mesh worker hands the page each model packed (`mesh::packed`): what comes
/// out is the model that went in (its vertices to the bit, its parts and their file
/// materials, warnings, the images inside its file, and its BVH, which casts the same rays),
/// and bytes cut short anywhere or made up are refused, never a panic.
#[test]
fn a_model_packed_for_the_page_unpacks_to_the_same_model() {
    use lightbench::mesh::{FileMaterial, Part, packed};
    use lightbench::scene::{Checker, NormalY, Relief, ReliefKind};
    let dir = tempfile::tempdir().unwrap();
    let quads: Vec<Object> = [true, false]
        .map(|with_uvs| {
            let path = dir.path().join(format!("quad{with_uvs}.gltf"));
            std::fs::write(&path, textured_quad_gltf(with_uvs)).unwrap();
            mesh_object(&path, MeshNormals::File, 60.0)
        })
        .into();
    let mut models: Vec<Model> = [&mesh_object(
        &fixture("cube.obj"),
        MeshNormals::Smooth,
        30.0,
    )]
    .into_iter()
    .chain(&quads)
    .map(|o| (*load(o)).clone())
    .collect();
    // Every kind of surface and relief a file material can have, beside the teapot's mesh.
    let teapot = Object::new(ShapeKind::Teapot, Vec3::ZERO, Surface::default());
    let mesh = lightbench::mesh::object_mesh(&teapot, NormalSource::default());
    let third = (mesh.indices.len() / 9 * 3) as u32;
    let material = |surface, relief| {
        Some(FileMaterial {
            name: "m".into(),
            surface: Some(surface),
            ambient: Some(Vec3::new(0.1, 0.2, 0.3)),
            diffuse: None,
            specular: Some(Vec3::ONE),
            shininess: Some(77.5),
            relief,
        })
    };
    let parts = vec![
        Part {
            indices: 0..third,
            material: material(Surface::Checker(Checker::default()), None),
        },
        Part {
            indices: third..2 * third,
            material: material(
                Surface::Texture("a b.png".into()),
                Some(Relief {
                    map: "n.png".into(),
                    kind: ReliefKind::Normal(NormalY::Down),
                    strength: 0.5,
                }),
            ),
        },
        Part {
            indices: 2 * third..mesh.indices.len() as u32,
            material: material(
                Surface::Color(Srgb([1, 2, 3])),
                Some(Relief {
                    map: "h.png".into(),
                    kind: ReliefKind::Bump,
                    strength: 9.0,
                }),
            ),
        },
    ];
    let images = vec![
        (0, Ok(std::sync::Arc::from(&b"\x89PNG"[..]))),
        (3, Err("gone".into())),
    ];
    models.push(Model::new(mesh, parts, vec!["a warning".into()], images));
    for model in &models {
        let bytes = packed::pack(model);
        let back = packed::unpack(&bytes).unwrap();
        assert_eq!(back.mesh.vertices, model.mesh.vertices);
        assert_eq!(back.mesh.indices, model.mesh.indices);
        assert_eq!(back.parts, model.parts);
        assert_eq!(back.warnings, model.warnings);
        assert_eq!(back.images, model.images);
        assert_eq!(back.bounds(), model.bounds());
        let mut met = 0;
        for k in 0..40 {
            let a = k as f64 * 0.7;
            let origin = glam::DVec3::new(3.0 * a.cos(), 0.4 * (a * 1.3).sin(), 3.0 * a.sin());
            let dir = -origin + glam::DVec3::new(0.1, 0.05 * a.cos(), 0.0);
            let hit = |m: &Model| m.ray_hit(glam::DMat4::IDENTITY, origin, dir, Faces::Both);
            assert_eq!(hit(&back), hit(model), "ray {k}");
            met += hit(model).is_some() as usize;
        }
        assert!(met >= 10, "only {met} of the 40 rays meet the model");
    }
    let small = packed::pack(&models[0]);
    for cut in 0..small.len() {
        assert!(packed::unpack(&small[..cut]).is_err(), "cut at {cut}");
    }
    for made_up in [
        &[0xffu8; 64][..],
        &[7; 3],
        &small.iter().map(|b| b ^ 0x5a).collect::<Vec<_>>(),
    ] {
        assert!(packed::unpack(made_up).is_err());
    }
    let options = MeshFile {
        path: "dir/m.obj".into(),
        normals: MeshNormals::Flat,
        crease_deg: 12.5,
        fit: false,
        ..Default::default()
    };
    let back = packed::unpack_options(&packed::pack_options(&options)).unwrap();
    assert_eq!(
        (back.path, back.normals, back.crease_deg, back.fit),
        ("dir/m.obj".to_string(), MeshNormals::Flat, 12.5, false)
    );
    // The worker's job: the file its options name, read as they say, packed; or why not.
    let options = MeshFile {
        path: fixture("cube.obj").display().to_string(),
        normals: MeshNormals::Smooth,
        crease_deg: 30.0,
        ..Default::default()
    };
    let job = lightbench::mesh::worker::answer(&packed::pack_options(&options), &|_| {});
    let answered = packed::unpack(&job.unwrap()).unwrap();
    assert_eq!(answered.mesh.vertices, models[0].mesh.vertices);
    assert_eq!(answered.parts, models[0].parts);
    let gone = MeshFile {
        path: dir.path().join("gone.obj").display().to_string(),
        ..Default::default()
    };
    let why = lightbench::mesh::worker::answer(&packed::pack_options(&gone), &|_| {});
    let direct = load_error(&gone);
    assert_eq!(why.unwrap_err(), direct);
}

fn load_error(options: &MeshFile) -> String {
    let mut object = Object::new(ShapeKind::Mesh, Vec3::ZERO, Surface::default());
    object.shape = Shape::Mesh(options.clone());
    let e = Meshes::default()
        .get(&object, NormalSource::default(), Path::new("."))
        .unwrap_err();
    e.message
}

/// An OBJ whose MTL is missing is read with the object's material, and the warning names the
/// MTL and why (not the parser's "open file failed").
#[test]
fn an_obj_whose_mtl_is_missing_says_which_and_uses_the_objects_material() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("alone.obj");
    let cube = std::fs::read_to_string(fixture("cube.obj")).unwrap();
    std::fs::write(&path, cube.replace("cube.mtl", "gone.mtl")).unwrap();
    let model = load(&mesh_object(&path, MeshNormals::File, 60.0));
    assert!(model.parts.iter().all(|p| p.material.is_none()));
    let [warning] = &model.warnings[..] else {
        panic!("{:?}", model.warnings)
    };
    assert!(
        warning.starts_with("its materials (MTL) could not be read (")
            && warning.contains("gone.mtl: ")
            && warning.ends_with("): the object's material is used"),
        "{warning}"
    );
}

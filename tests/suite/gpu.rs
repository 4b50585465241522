//! The renderer's pixels against the CPU reference of the same formulas (`lightbench::shading`).
//!
//! A small CPU ray caster finds, for every pixel centre, the triangle of the very meshes the GPU
//! draws, and interpolates what the rasteriser interpolates (world position, normal, (s, t),
//! Gouraud's vertex terms). The shading itself comes from `shading`. Pixels next to a change of
//! object, checker cell or (for `flat`) triangle are left out: there the rasteriser's coverage,
//! not the formula, decides.
//!
//! Any adapter will do; with none, the test fails and lists what it saw.

use std::path::Path;

use glam::{DVec3, Mat4, Vec3};
use image::RgbaImage;
use lightbench::mesh;
use lightbench::render::Renderer;
use lightbench::scene::{
    Camera, Checker, ColorSpace, Light, NormalSource, Object, Scene, Shading, ShapeKind, Srgb,
    Srgba, Surface,
};
use lightbench::shading::{self, Fragment, LightTerms, Lighting, Reflectance};

/// Largest difference allowed between a GPU pixel and the CPU formula, in 8-bit steps: the
/// rounding to 8 bits and f32 arithmetic. Measured on lavapipe (llvmpipe 15, Vulkan): every
/// compared pixel of every mode within 1, most exact.
const TOLERANCE: u8 = 1;

use crate::common;
use common::gpu;

/// A uniform 4x4 texture, so its colour is known at every sample whatever the filtering.
fn uniform_texture(dir: &Path, color: [u8; 3]) -> String {
    let path = dir.join("uniform.png");
    let [r, g, b] = color;
    RgbaImage::from_pixel(4, 4, image::Rgba([r, g, b, 255]))
        .save(&path)
        .unwrap();
    "uniform.png".into()
}

/// A scene with something of everything: a floor, an ellipsoid turned and squashed (normals
/// through the inverse-transpose), a checkered torus and a textured sphere; a close light with
/// attenuation, so every term varies across the image.
fn test_scene(texture: String) -> Scene {
    let mut ellipsoid = Object::new(
        ShapeKind::Sphere,
        Vec3::new(-1.2, 0.2, 0.0),
        Surface::Color(Srgb([0x40, 0x90, 0xe0])),
    );
    ellipsoid.scale = Vec3::new(1.3, 0.8, 1.0);
    ellipsoid.rotation_deg = Vec3::new(20.0, 35.0, 10.0);
    ellipsoid.segments = [32, 16];
    let mut torus = Object::new(
        ShapeKind::Torus,
        Vec3::new(1.3, 0.0, 0.3),
        Surface::Checker(Checker {
            cells: [12, 6],
            color: Srgb([0xe0, 0xa0, 0x30]),
            other: Srgb([0x20, 0x30, 0x80]),
        }),
    );
    torus.rotation_deg = Vec3::new(50.0, 0.0, 0.0);
    torus.segments = [32, 16];
    let mut floor = Object::new(
        ShapeKind::Plane,
        Vec3::new(0.0, -1.0, 0.0),
        Surface::Color(Srgb([0xc0, 0xb0, 0x90])),
    );
    floor.segments = [2, 2];
    let mut ball = Object::new(
        ShapeKind::Sphere,
        Vec3::new(0.2, -0.5, 1.6),
        Surface::Texture(texture),
    );
    ball.shape = lightbench::scene::Shape::Sphere { radius: 0.45 };
    ball.segments = [24, 12];
    let mut objects = vec![floor, ellipsoid, torus, ball];
    for object in &mut objects {
        object.material.shininess = 12.0;
    }
    Scene {
        camera: Camera {
            eye: Vec3::new(0.5, 2.5, 5.5),
            target: Vec3::new(0.0, -0.2, 0.0),
            fov_y_deg: 50.0,
            ..Camera::default()
        },
        lights: vec![Light {
            position: Vec3::new(1.5, 2.5, 2.0),
            ambient: Srgb([0x30, 0x38, 0x40]),
            diffuse: Srgb([0xe0, 0xd0, 0xc0]),
            specular: Srgb([0xff, 0xf0, 0xe0]),
            attenuation: [0.8, 0.05, 0.02],
            ..Light::default()
        }],
        normals: NormalSource::Analytic,
        background: Srgba([0x10, 0x20, 0x30, 0xff]),
        objects,
        ..Scene::default()
    }
}

/// What the rasteriser would interpolate at one pixel centre.
#[derive(Clone, Copy)]
struct Hit {
    object: usize,
    triangle: usize,
    /// Barycentric weights of the triangle's three vertices.
    weights: [f64; 3],
}

struct WorldMesh {
    positions: Vec<DVec3>,
    /// As the vertex shader makes them: inverse-transpose, then normalised.
    normals: Vec<Vec3>,
    /// As the vertex shader turns them: with the object's transform, not normalised.
    tangents: Vec<Vec3>,
    uvs: Vec<[f32; 2]>,
    indices: Vec<u32>,
    centre: DVec3,
    radius: f64,
}

fn world_meshes(scene: &Scene) -> Vec<WorldMesh> {
    scene
        .objects
        .iter()
        .map(|object| {
            // A mesh file's, read as the renderer reads it (test paths are absolute).
            let model = mesh::Meshes::default()
                .get(object, scene.normals, Path::new("."))
                .unwrap();
            let m = model.mesh.clone();
            let world = object.world_from_object();
            let normal_matrix = world.inverse().transpose();
            let positions: Vec<DVec3> = m
                .vertices
                .iter()
                .map(|v| world.transform_point3(Vec3::from(v.position)).as_dvec3())
                .collect();
            let centre = positions.iter().sum::<DVec3>() / positions.len() as f64;
            let radius = positions
                .iter()
                .map(|p| p.distance(centre))
                .fold(0.0, f64::max);
            WorldMesh {
                normals: m
                    .vertices
                    .iter()
                    .map(|v| {
                        normal_matrix
                            .transform_vector3(Vec3::from(v.normal))
                            .normalize()
                    })
                    .collect(),
                tangents: m
                    .vertices
                    .iter()
                    .map(|v| world.transform_vector3(Vec3::from_slice(&v.tangent[..3])))
                    .collect(),
                uvs: m.vertices.iter().map(|v| v.uv).collect(),
                positions,
                indices: m.indices,
                centre,
                radius,
            }
        })
        .collect()
}

/// The ray through the centre of pixel (x, y), from the near plane.
fn pixel_ray(inverse: Mat4, x: u32, y: u32, width: u32, height: u32) -> (DVec3, DVec3) {
    let ndc_x = (2.0 * (x as f32 + 0.5) / width as f32) - 1.0;
    let ndc_y = 1.0 - (2.0 * (y as f32 + 0.5) / height as f32);
    let near = inverse
        .project_point3(Vec3::new(ndc_x, ndc_y, 0.0))
        .as_dvec3();
    let far = inverse
        .project_point3(Vec3::new(ndc_x, ndc_y, 1.0))
        .as_dvec3();
    (near, (far - near).normalize())
}

/// The nearest front-facing triangle the ray meets (Möller–Trumbore).
fn cast(meshes: &[WorldMesh], scene: &Scene, origin: DVec3, dir: DVec3) -> Option<(f64, Hit)> {
    let mut best: Option<(f64, Hit)> = None;
    for (object, m) in meshes.iter().enumerate() {
        if !scene.objects[object].visible {
            continue;
        }
        let to_centre = m.centre - origin;
        let along = to_centre.dot(dir);
        if (to_centre - along * dir).length() > m.radius * 1.01 {
            continue;
        }
        for (triangle, tri) in m.indices.chunks_exact(3).enumerate() {
            let [a, b, c] = [0, 1, 2].map(|k| m.positions[tri[k] as usize]);
            let (e1, e2) = (b - a, c - a);
            let p = dir.cross(e2);
            let det = e1.dot(p);
            // Back faces are culled by the renderer: counter-clockwise triangles only.
            if det < 1e-12 {
                continue;
            }
            let inv = 1.0 / det;
            let s = origin - a;
            let u = s.dot(p) * inv;
            let q = s.cross(e1);
            let v = dir.dot(q) * inv;
            if u < 0.0 || v < 0.0 || u + v > 1.0 {
                continue;
            }
            let t = e2.dot(q) * inv;
            if t > 0.0 && best.is_none_or(|(bt, _)| t < bt) {
                best = Some((
                    t,
                    Hit {
                        object,
                        triangle,
                        weights: [1.0 - u - v, u, v],
                    },
                ));
            }
        }
    }
    best
}

/// The ray-cast scene at one image size: a hit (or none) per pixel.
struct CpuView {
    width: u32,
    height: u32,
    hits: Vec<Option<(f64, Hit)>>,
    meshes: Vec<WorldMesh>,
    origins: Vec<DVec3>,
    dirs: Vec<DVec3>,
}

fn cpu_view(scene: &Scene, width: u32, height: u32) -> CpuView {
    let meshes = world_meshes(scene);
    let clip_from_world = scene.camera.clip_from_world(width as f32 / height as f32);
    let inverse = clip_from_world.inverse();
    let (mut hits, mut origins, mut dirs) = (Vec::new(), Vec::new(), Vec::new());
    for y in 0..height {
        for x in 0..width {
            let (origin, dir) = pixel_ray(inverse, x, y, width, height);
            hits.push(cast(&meshes, scene, origin, dir));
            origins.push(origin);
            dirs.push(dir);
        }
    }
    CpuView {
        width,
        height,
        hits,
        meshes,
        origins,
        dirs,
    }
}

fn interpolate<T: Copy + std::ops::Mul<f32, Output = T> + std::ops::Add<Output = T>>(
    values: [T; 3],
    w: [f64; 3],
) -> T {
    values[0] * w[0] as f32 + values[1] * w[1] as f32 + values[2] * w[2] as f32
}

/// The colour the CPU reference gives a pixel, and a region id: pixels whose neighbours lie in
/// another region are not compared.
/// A pixel's expected colour, its region (object, triangle for `flat`, checker cell) and (s, t).
type Expected = Option<([f32; 4], (usize, usize, i64), [f32; 2])>;

fn cpu_pixel(
    scene: &Scene,
    output: &shading::Output,
    view: &CpuView,
    texel: [u8; 3],
    index: usize,
) -> Expected {
    let (t, hit) = view.hits[index]?;
    let m = &view.meshes[hit.object];
    let object = &scene.objects[hit.object];
    let tri = &m.indices[hit.triangle * 3..hit.triangle * 3 + 3];
    let corners = [0, 1, 2].map(|k| tri[k] as usize);
    let w = hit.weights;
    let position = (view.origins[index] + t * view.dirs[index]).as_vec3();
    let uv = interpolate(corners.map(|c| Vec3::new(m.uvs[c][0], m.uvs[c][1], 0.0)), w);
    let mut normal = interpolate(corners.map(|c| m.normals[c]), w).normalize();
    let space = scene.color_space;
    let (surface, cell) = match &object.material.surface {
        Surface::Color(c) => (shading::color_to_working(*c, space), 0),
        Surface::Texture(_) => (shading::color_to_working(Srgb(texel), space), 0),
        Surface::Checker(ch) => {
            let other = shading::checker_is_other(ch.cells, [uv.x, uv.y]);
            let cell = (ch.cells[0] as f32 * uv.x).floor() as i64 * 1000
                + (ch.cells[1] as f32 * uv.y).floor() as i64;
            (
                shading::color_to_working(if other { ch.other } else { ch.color }, space),
                cell,
            )
        }
    };
    let lighting = Lighting::new(&scene.lights, space);
    let k = Reflectance::of(&object.material);
    let eye = scene.camera.eye;
    let mut region = (hit.object, 0, cell);
    if scene.shading == Shading::Flat {
        let [a, b, c] = corners.map(|i| m.positions[i]);
        let face = (b - a).cross(c - a).normalize().as_vec3();
        normal = if face.dot(normal) >= 0.0 { face } else { -face };
        region.1 = hit.triangle;
    }
    let stored = if scene.shading == Shading::Gouraud {
        let terms = corners.map(|c| {
            shading::gouraud_vertex(&lighting, &k, eye, m.normals[c], m.positions[c].as_vec3())
        });
        let interpolated = LightTerms {
            // The same at every vertex: Σ Ka⊙La.
            ambient: terms[0].ambient,
            diffuse: interpolate(terms.map(|t| t.diffuse), w),
            specular: interpolate(terms.map(|t| t.specular), w),
        };
        shading::gouraud_fragment(output, &interpolated, surface)
    } else {
        // The tangents mode's T: the interpolated tangent made perpendicular to N.
        let t = interpolate(corners.map(|c| m.tangents[c]), w);
        let t = t - normal * normal.dot(t);
        let fragment = Fragment {
            surface,
            normal,
            position,
            tangent: if t.length_squared() < 1e-12 {
                Vec3::ZERO
            } else {
                t.normalize()
            },
        };
        shading::shade(scene.shading, output, &lighting, &k, eye, &fragment)
    };
    Some((
        stored.extend(object.opacity).to_array(),
        region,
        [uv.x, uv.y],
    ))
}

/// The shader box-filters the checkerboard over each pixel's footprint; the CPU reference is the
/// hard checker, which it equals where the footprint lies in one cell. The footprint here is
/// the (s, t) change to the farthest neighbour, doubled: at least twice the shader's.
fn straddles_a_checker_edge(scene: &Scene, expected: &[Expected], w: i64, x: i64, y: i64) -> bool {
    let Some((_, (object, _, _), uv)) = expected[(y * w + x) as usize] else {
        return false;
    };
    let Surface::Checker(checker) = &scene.objects[object].material.surface else {
        return false;
    };
    let mut footprint = [0.0f32; 2];
    for (dx, dy) in [
        (-1, -1),
        (0, -1),
        (1, -1),
        (-1, 0),
        (1, 0),
        (-1, 1),
        (0, 1),
        (1, 1),
    ] {
        if let Some((_, _, n)) = expected[((y + dy) * w + x + dx) as usize] {
            for axis in 0..2 {
                footprint[axis] = footprint[axis].max(4.0 * (n[axis] - uv[axis]).abs());
            }
        }
    }
    let share = shading::checker_other_share(checker.cells, uv, footprint);
    share != 0.0 && share != 1.0
}

/// The CPU reference of every pixel of `view`, through `output`.
fn expected_pixels(
    scene: &Scene,
    output: &shading::Output,
    view: &CpuView,
    texel: [u8; 3],
) -> Vec<Expected> {
    (0..view.hits.len())
        .map(|i| cpu_pixel(scene, output, view, texel, i))
        .collect()
}

/// The pixels whose reference can be compared, with it: inside one region (object, face,
/// checker cell) at one depth, off checker edges and the image's border.
fn comparable<'a>(
    scene: &'a Scene,
    view: &'a CpuView,
    expected: &'a [Expected],
) -> impl Iterator<Item = (i64, i64, [f32; 4])> + 'a {
    let (w, h) = (view.width as i64, view.height as i64);
    let region = move |x: i64, y: i64| expected[(y * w + x) as usize].map(|e| e.1);
    let depth =
        move |x: i64, y: i64| view.hits[(y * w + x) as usize].map_or(f64::INFINITY, |h| h.0);
    (1..h - 1)
        .flat_map(move |y| (1..w - 1).map(move |x| (x, y)))
        .filter_map(move |(x, y)| {
            let (colour, id, _) = expected[(y * w + x) as usize]?;
            // A change of region, or of depth within one (an object in front of itself).
            let t = depth(x, y);
            let edge = (-1..=1).any(|dy| {
                (-1..=1).any(|dx| {
                    let (nx, ny) = (x + dx, y + dy);
                    region(nx, ny) != Some(id) || (depth(nx, ny) - t).abs() > 0.02 * t
                })
            });
            (!edge && !straddles_a_checker_edge(scene, expected, w, x, y)).then_some((x, y, colour))
        })
}

/// Compares a GPU image with the CPU reference, pixel by pixel; returns how many it compared.
/// Render with MSAA 1: with MSAA, a pixel on a triangle's edge mixes samples shaded with
/// attributes extrapolated from both triangles, which Gouraud's kinks make visible.
fn compare(scene: &Scene, view: &CpuView, texel: [u8; 3], image: &RgbaImage) -> usize {
    assert_eq!((image.width(), image.height()), (view.width, view.height));
    let w = view.width as i64;
    let expected = expected_pixels(scene, &shading::Output::of(scene), view, texel);
    let (mut compared, mut worst, mut worst_at) = (0, 0u8, (0, 0));
    for (x, y, colour) in comparable(scene, view, &expected) {
        let actual = image.get_pixel(x as u32, y as u32).0;
        let diff = (0..4)
            .map(|c| (actual[c] as i32 - (colour[c] * 255.0).round() as i32).unsigned_abs() as u8)
            .max()
            .unwrap();
        if diff > worst {
            worst = diff;
            worst_at = (x, y);
        }
        compared += 1;
    }
    if worst > TOLERANCE {
        // Failure artefacts: what the GPU drew and what the formula gives, side by side.
        let out = Path::new(env!("CARGO_TARGET_TMPDIR")).join("gpu-failures");
        std::fs::create_dir_all(&out).unwrap();
        let name = format!(
            "{:?}-{:?}-{}x{}",
            scene.shading, scene.color_space, view.width, view.height
        );
        image.save(out.join(format!("{name}-actual.png"))).unwrap();
        let reference = RgbaImage::from_fn(view.width, view.height, |x, y| {
            let c = expected[(y as i64 * w + x as i64) as usize].map_or([0.0; 4], |e| e.0);
            image::Rgba(c.map(|v| (v * 255.0).round() as u8))
        });
        reference
            .save(out.join(format!("{name}-expected.png")))
            .unwrap();
        let (x, y) = worst_at;
        let (colour, _, _) = expected[(y * w + x) as usize].unwrap();
        panic!(
            "{:?} {:?}: pixel ({x}, {y}) is {:?}, the formula gives {:?} (difference {worst}, at most {TOLERANCE}); images in {}",
            scene.shading,
            scene.color_space,
            image.get_pixel(x as u32, y as u32).0,
            colour.map(|c| c * 255.0),
            out.display()
        );
    }
    compared
}

#[test]
fn every_shading_mode_matches_the_cpu_formula_in_both_colour_spaces() {
    let gpu = gpu();
    let dir = tempfile::tempdir().unwrap();
    let texel = [0x80, 0xc0, 0x40];
    let mut scene = test_scene(uniform_texture(dir.path(), texel));
    let (width, height) = (160, 120);
    let view = cpu_view(&scene, width, height);
    let mut renderer = Renderer::new(&gpu.device, &gpu.queue);
    let mut report = Vec::new();
    for space in [ColorSpace::Linear, ColorSpace::Gamma] {
        for &mode in Shading::ALL {
            scene.shading = mode;
            scene.color_space = space;
            let image = renderer
                .render_image(&scene, dir.path(), width, height, 1)
                .unwrap();
            let compared = compare(&scene, &view, texel, &image);
            // Most of the image is compared, not a sliver of it.
            assert!(
                compared > 6000,
                "{mode:?} {space:?}: only {compared} pixels compared"
            );
            report.push(format!(
                "{mode:?}/{space:?}: {compared} pixels within {TOLERANCE}"
            ));
        }
    }
    println!("{}", report.join("\n"));
}

#[test]
fn odd_sizes_read_back_row_by_row() {
    let gpu = gpu();
    let dir = tempfile::tempdir().unwrap();
    let texel = [0x80, 0xc0, 0x40];
    let mut scene = test_scene(uniform_texture(dir.path(), texel));
    scene.shading = Shading::Phong;
    let mut renderer = Renderer::new(&gpu.device, &gpu.queue);
    // Rows of 97 or 61 pixels are not a multiple of the 256-byte copy alignment.
    for (width, height) in [(97, 61), (61, 97)] {
        let view = cpu_view(&scene, width, height);
        let image = renderer
            .render_image(&scene, dir.path(), width, height, 1)
            .unwrap();
        let compared = compare(&scene, &view, texel, &image);
        assert!(
            compared > 800,
            "{width}x{height}: only {compared} pixels compared"
        );
    }
    // One pixel is an image too.
    let image = renderer.render_image(&scene, dir.path(), 1, 1, 4).unwrap();
    assert_eq!(image.dimensions(), (1, 1));
}

/// MSAA 4 smooths edges (pixels between the two colours) and leaves the inside alone.
#[test]
fn msaa_antialiases_edges_only() {
    let gpu = gpu();
    let mut renderer = Renderer::new(&gpu.device, &gpu.queue);
    let scene = Scene {
        shading: Shading::Unlit,
        objects: vec![Object::new(
            ShapeKind::Sphere,
            Vec3::ZERO,
            Surface::Color(Srgb::WHITE),
        )],
        ..Scene::default()
    };
    let one = renderer
        .render_image(&scene, Path::new("."), 97, 61, 1)
        .unwrap();
    let four = renderer
        .render_image(&scene, Path::new("."), 97, 61, 4)
        .unwrap();
    let between = |image: &RgbaImage| {
        image
            .pixels()
            .filter(|p| (20..236).contains(&p.0[0]))
            .count()
    };
    assert_eq!(
        between(&one),
        0,
        "one sample: every pixel is the sphere or the background"
    );
    assert!(
        between(&four) > 20,
        "MSAA 4: only {} edge pixels blended",
        between(&four)
    );
    let changed = one
        .pixels()
        .zip(four.pixels())
        .filter(|(a, b)| a != b)
        .count();
    assert!(
        changed < 2 * between(&four),
        "MSAA changed {changed} pixels, not just the edges"
    );
}

/// The camera, checked without the renderer's matrices: a sphere at the target, of radius r at
/// distance d, spans 2·tan(asin(r/d)) / (2·tan(fov/2)) of the image's height.
#[test]
fn the_camera_frames_what_its_fields_say() {
    let gpu = gpu();
    let mut renderer = Renderer::new(&gpu.device, &gpu.queue);
    let mut sphere = Object::new(ShapeKind::Sphere, Vec3::ZERO, Surface::Color(Srgb::WHITE));
    sphere.segments = [256, 128];
    let scene = Scene {
        camera: Camera {
            eye: Vec3::new(0.0, 0.0, 10.0),
            fov_y_deg: 30.0,
            ..Camera::default()
        },
        shading: Shading::Unlit,
        objects: vec![sphere],
        ..Scene::default()
    };
    let (width, height) = (300, 200);
    let image = renderer
        .render_image(&scene, Path::new("."), width, height, 1)
        .unwrap();
    let lit = |x: u32, y: u32| image.get_pixel(x, y).0[0] > 128;
    assert!(lit(width / 2, height / 2), "the target is at the centre");
    let rows = (0..height).filter(|&y| lit(width / 2, y)).count() as f64;
    let columns = (0..width).filter(|&x| lit(x, height / 2)).count() as f64;
    let expected = height as f64 * (1.0f64 / 10.0).asin().tan() / 15f64.to_radians().tan();
    assert!(
        (rows - expected).abs() <= 2.0,
        "sphere is {rows} px tall, expected {expected:.1}"
    );
    assert!(
        (columns - expected).abs() <= 2.0,
        "square pixels: {columns} px wide, expected {expected:.1}"
    );
}

#[test]
fn transparent_objects_blend_over_what_is_behind() {
    let gpu = gpu();
    let mut renderer = Renderer::new(&gpu.device, &gpu.queue);
    let mut card = Object::new(
        ShapeKind::Plane,
        Vec3::ZERO,
        Surface::Color(Srgb([200, 40, 40])),
    );
    card.rotation_deg = Vec3::new(90.0, 0.0, 0.0); // facing the camera on +z
    card.opacity = 0.25;
    let scene = Scene {
        camera: Camera {
            eye: Vec3::new(0.0, 0.0, 5.0),
            ..Camera::default()
        },
        shading: Shading::Unlit,
        color_space: ColorSpace::Gamma,
        background: Srgba([0, 0, 200, 255]),
        objects: vec![card],
        ..Scene::default()
    };
    let image = renderer
        .render_image(&scene, Path::new("."), 64, 48, 4)
        .unwrap();
    let [r, g, b, a] = image.get_pixel(32, 24).0;
    // colour = src·α + dst·(1 − α); alpha = α + dst_α·(1 − α)
    assert!(
        (r as i32 - 50).abs() <= 1 && (g as i32 - 10).abs() <= 1 && (b as i32 - 160).abs() <= 1,
        "{r} {g} {b}"
    );
    assert_eq!(a, 255);
}

#[test]
fn the_default_scene_renders_the_course_scene() {
    let gpu = gpu();
    let mut renderer = Renderer::new(&gpu.device, &gpu.queue);
    let image = renderer
        .render_image(&Scene::default(), Path::new("."), 320, 180, 4)
        .unwrap();
    let pixels: Vec<[u8; 4]> = image.pixels().map(|p| p.0).collect();
    let lit = pixels.iter().filter(|p| p[..3] != [0, 0, 0]).count();
    assert!(
        lit > pixels.len() / 3,
        "only {lit} of {} pixels are not background",
        pixels.len()
    );
    let highlight = pixels
        .iter()
        .filter(|p| p.iter().take(3).all(|&c| c > 230))
        .count();
    assert!(highlight > 0, "no specular highlight");
    let orange = pixels
        .iter()
        .filter(|p| p[0] > 150 && p[1] > 90 && p[2] < 80)
        .count();
    assert!(
        orange > 50,
        "the checkerboard torus is missing ({orange} orange pixels)"
    );
    let blue = pixels
        .iter()
        .filter(|p| p[2] as i32 > p[0] as i32 + 40)
        .count();
    assert!(
        blue > 200,
        "the textured sphere is missing ({blue} blue pixels)"
    );
}

#[test]
fn changing_the_light_rewrites_uniforms_only() {
    let gpu = gpu();
    let mut renderer = Renderer::new(&gpu.device, &gpu.queue);
    let mut scene = Scene::default();
    renderer
        .render_image(&scene, Path::new("."), 64, 36, 4)
        .unwrap();
    let before = renderer.counts();
    assert_eq!(
        (before.meshes, before.textures, before.pipelines),
        (3, 2, 2)
    );

    for exponent in [1.0, 64.0, 512.0] {
        scene.objects[0].material.shininess = exponent;
        scene.objects[1]
            .material
            .apply(lightbench::scene::Preset::Gold);
        scene.lights[0].position.x += 1.0;
        scene.lights[0].ambient = Srgb([10, 20, 30]);
        scene.shading = Shading::BlinnPhong;
        scene.color_space = ColorSpace::Gamma;
        scene.objects[2].material.surface = Surface::Color(Srgb([exponent as u8, 0, 0]));
        scene.objects[1].position.y += 0.1;
        renderer.prepare(&scene, Path::new(".")).unwrap();
    }
    assert_eq!(
        renderer.counts(),
        before,
        "lighting and placement made new GPU resources"
    );

    // Each number of lights on has its pipelines (the shader's light loop has a fixed length),
    // made once: a light that comes, changes kind and turns off and on again makes one pair.
    scene
        .lights
        .push(Light::new(lightbench::scene::LightKind::Spot));
    for kind in lightbench::scene::LightKind::ALL {
        scene.lights[1].kind = *kind;
        scene.lights[1].on = !scene.lights[1].on;
        renderer
            .render_image(&scene, Path::new("."), 64, 36, 4)
            .unwrap();
    }
    let lit = renderer.counts();
    assert_eq!(lit.pipelines, before.pipelines + 2);
    assert_eq!((lit.meshes, lit.textures), (before.meshes, before.textures));
    scene.lights.pop();

    scene.objects[1].segments = [16, 8];
    renderer.prepare(&scene, Path::new(".")).unwrap();
    let after = renderer.counts();
    assert_eq!(
        after.meshes,
        before.meshes + 1,
        "a tessellation change builds one mesh"
    );
    assert_eq!(
        (after.textures, after.bind_groups),
        (before.textures, before.bind_groups)
    );
}

#[test]
fn a_bad_texture_is_an_error_and_keeps_the_last_good_state() {
    let gpu = gpu();
    let mut renderer = Renderer::new(&gpu.device, &gpu.queue);
    let mut scene = Scene::default();
    renderer.prepare(&scene, Path::new(".")).unwrap();
    let before = renderer.counts();
    scene.objects[1].material.surface = Surface::Texture("no/such/file.png".into());
    let e = renderer
        .prepare(&scene, Path::new("/scenes"))
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("objects[1].material.texture") && e.contains("/scenes/no/such/file.png"),
        "{e}"
    );
    assert_eq!(renderer.counts(), before);
}

#[test]
fn sizes_beyond_the_device_are_errors() {
    let gpu = gpu();
    let renderer = Renderer::new(&gpu.device, &gpu.queue);
    let max = gpu.device.limits().max_texture_dimension_2d;
    for (w, h) in [(0, 10), (10, 0), (max + 1, 10)] {
        let e = renderer
            .new_target(w, h, 4, lightbench::render::Pixels::Display)
            .err()
            .expect("an impossible size")
            .to_string();
        assert!(
            e.contains(&format!("{w}x{h}")) && e.contains(&max.to_string()),
            "{e}"
        );
    }
}

/// The test scene lit by one light of every kind and more: its own point light, a cool
/// directional light, a spot whose cone edge crosses the floor and the objects, a second spot
/// on the torus, and a light that is off (it must change nothing). The objects wear presets and
/// reflectances of their own.
fn many_lights_scene(texture: String) -> Scene {
    use lightbench::scene::{LightKind, Preset};
    let mut scene = test_scene(texture);
    scene.lights.push(Light {
        direction: Vec3::new(-0.6, -1.0, -0.4),
        diffuse: Srgb([0x40, 0x50, 0x70]),
        specular: Srgb([0x60, 0x60, 0x80]),
        ambient: Srgb([0x08, 0x08, 0x10]),
        ..Light::new(LightKind::Directional)
    });
    scene.lights.push(Light {
        position: Vec3::new(-1.0, 3.0, 1.0),
        direction: Vec3::new(0.3, -1.0, -0.2),
        inner_deg: 15.0,
        outer_deg: 28.0,
        attenuation: [1.0, 0.05, 0.01],
        diffuse: Srgb([0xff, 0xc0, 0x80]),
        ..Light::new(LightKind::Spot)
    });
    scene.lights.push(Light {
        position: Vec3::new(2.0, 2.5, 1.5),
        direction: Vec3::new(-0.4, -1.0, -0.6),
        inner_deg: 5.0,
        outer_deg: 12.0,
        diffuse: Srgb([0x80, 0xff, 0x80]),
        ..Light::new(LightKind::Spot)
    });
    scene.lights.push(Light {
        on: false,
        diffuse: Srgb([0xff, 0, 0]),
        ..Light::new(LightKind::Point)
    });
    scene.objects[1].material.apply(Preset::Gold);
    scene.objects[2].material.ambient = Vec3::new(0.5, 0.8, 1.0);
    scene.objects[2].material.diffuse = Vec3::new(0.9, 0.6, 0.3);
    scene.objects[2].material.specular = Vec3::new(0.2, 0.4, 1.0);
    scene.objects[2].material.shininess = 60.0;
    scene.objects[3].material.apply(Preset::Ruby);
    // A new kind of light is tested here once the scene has one: it fails until then.
    for kind in LightKind::ALL {
        assert!(
            scene.lights.iter().any(|l| l.on && l.kind == *kind),
            "the scene has no {kind:?} light on"
        );
    }
    scene
}

#[test]
fn several_lights_of_every_kind_match_the_cpu_formula() {
    let gpu = gpu();
    let dir = tempfile::tempdir().unwrap();
    let texel = [0x80, 0xc0, 0x40];
    let mut scene = many_lights_scene(uniform_texture(dir.path(), texel));
    let (width, height) = (160, 120);
    let view = cpu_view(&scene, width, height);
    let mut renderer = Renderer::new(&gpu.device, &gpu.queue);
    for space in [ColorSpace::Linear, ColorSpace::Gamma] {
        for &mode in Shading::ALL {
            scene.shading = mode;
            scene.color_space = space;
            let image = renderer
                .render_image(&scene, dir.path(), width, height, 1)
                .unwrap();
            let compared = compare(&scene, &view, texel, &image);
            assert!(
                compared > 6000,
                "{mode:?} {space:?}: only {compared} pixels compared"
            );
        }
    }
    // The light that is off changes nothing.
    scene.shading = Shading::Phong;
    let with = renderer
        .render_image(&scene, dir.path(), width, height, 1)
        .unwrap();
    scene.lights.pop();
    let without = renderer
        .render_image(&scene, dir.path(), width, height, 1)
        .unwrap();
    assert!(with == without, "a light that is off lit the scene");
}

#[test]
fn every_preset_matches_the_cpu_formula() {
    use lightbench::scene::Preset;
    let gpu = gpu();
    let dir = tempfile::tempdir().unwrap();
    let texel = [0xff, 0xff, 0xff];
    let mut scene = test_scene(uniform_texture(dir.path(), texel));
    let (width, height) = (96, 72);
    let view = cpu_view(&scene, width, height);
    let mut renderer = Renderer::new(&gpu.device, &gpu.queue);
    for &preset in Preset::ALL {
        for object in &mut scene.objects {
            object.material.apply(preset);
        }
        let image = renderer
            .render_image(&scene, dir.path(), width, height, 1)
            .unwrap();
        let compared = compare(&scene, &view, texel, &image);
        assert!(
            compared > 1500,
            "{preset:?}: only {compared} pixels compared"
        );
    }
}

/// A spot over the floor alone: full light inside the inner cone, the ramp between the cones
/// (where the cone factor is between 0 and 1) and nothing but ambient outside, each pixel the
/// CPU formula's.
#[test]
fn a_spot_lights_its_cone_and_fades_at_its_edges_as_the_formula_says() {
    use lightbench::scene::LightKind;
    let gpu = gpu();
    let dir = tempfile::tempdir().unwrap();
    let texel = [0xff, 0xff, 0xff];
    let mut scene = test_scene(uniform_texture(dir.path(), texel));
    scene.objects.truncate(1);
    scene.lights = vec![Light {
        position: Vec3::new(0.0, 2.0, 0.0),
        direction: Vec3::new(0.0, -1.0, 0.0),
        inner_deg: 20.0,
        outer_deg: 35.0,
        attenuation: [1.0, 0.0, 0.0],
        ambient: Srgb([0x10, 0x10, 0x10]),
        ..Light::new(LightKind::Spot)
    }];
    scene.objects[0].segments = [64, 64];
    let (width, height) = (160, 120);
    let view = cpu_view(&scene, width, height);
    let mut renderer = Renderer::new(&gpu.device, &gpu.queue);
    let image = renderer
        .render_image(&scene, dir.path(), width, height, 1)
        .unwrap();
    let compared = compare(&scene, &view, texel, &image);
    assert!(compared > 6000, "only {compared} pixels compared");
    // Inside, on the ramp and outside all occur in what was compared.
    let floor_y = -1.0f32;
    let mut seen = [0; 3];
    let inverse = (scene.camera.clip_from_world(width as f32 / height as f32)).inverse();
    for y in 0..height {
        for x in 0..width {
            let (origin, dir) = pixel_ray(inverse, x, y, width, height);
            if dir.y >= 0.0 {
                continue;
            }
            let t = (floor_y as f64 - origin.y) / dir.y;
            let p = (origin + dir * t).as_vec3();
            if p.x.abs() > 5.0 || p.z.abs() > 5.0 {
                continue;
            }
            let angle = (scene.lights[0].position - p)
                .normalize()
                .dot(Vec3::Y)
                .acos()
                .to_degrees();
            seen[if angle < 20.0 {
                0
            } else if angle < 35.0 {
                1
            } else {
                2
            }] += 1;
        }
    }
    assert!(
        seen.iter().all(|&n| n > 300),
        "pixels inside, on the edge, outside the cone: {seen:?}"
    );
}

/// A teapot (and an OBJ sphere beside it) under two lights of different kinds, in every mode.
#[test]
fn the_teapot_and_a_mesh_from_a_file_match_the_cpu_formula() {
    let gpu = gpu();
    let dir = tempfile::tempdir().unwrap();
    let sphere = dir.path().join("sphere.obj");
    std::fs::write(&sphere, common::sphere_obj(24, 12)).unwrap();
    let mut scene = Scene::default();
    scene.camera.eye = Vec3::new(0.5, 2.0, 5.0);
    scene.lights[0].position = Vec3::new(4.0, 5.0, 6.0);
    let mut fill = lightbench::scene::Light::new(lightbench::scene::LightKind::Directional);
    fill.direction = Vec3::new(1.0, -0.5, -0.4);
    fill.diffuse = Srgb([90, 110, 200]);
    scene.lights.push(fill);
    let mut teapot = Object::new(
        ShapeKind::Teapot,
        Vec3::new(-0.6, 0.0, 0.0),
        Surface::Color(Srgb([200, 150, 90])),
    );
    teapot.rotation_deg = Vec3::new(0.0, 30.0, 0.0);
    teapot.material.shininess = 40.0;
    // Coarse patches: Flat's triangles are large enough to compare inside.
    teapot.segments = [4, 4];
    let mut ball = Object::new(
        ShapeKind::Mesh,
        Vec3::new(1.6, 0.0, 0.5),
        Surface::Color(Srgb([120, 200, 140])),
    );
    ball.shape = lightbench::scene::Shape::Mesh(lightbench::scene::MeshFile {
        path: sphere.display().to_string(),
        normals: lightbench::scene::MeshNormals::Smooth,
        ..Default::default()
    });
    ball.scale = Vec3::splat(0.6);
    scene.objects = vec![teapot, ball];
    let (width, height) = (200, 150);
    let view = cpu_view(&scene, width, height);
    let mut renderer = Renderer::new(&gpu.device, &gpu.queue);
    for &mode in Shading::ALL {
        scene.shading = mode;
        let image = renderer
            .render_image(&scene, dir.path(), width, height, 1)
            .unwrap();
        let compared = compare(&scene, &view, [0; 3], &image);
        println!("{mode:?}: {compared} pixels compared");
        let least = if mode == Shading::Flat { 500 } else { 2000 };
        assert!(
            compared > least,
            "{mode:?}: only {compared} pixels compared"
        );
    }
}

/// The largest difference of any channel between two images of one size.
fn largest_difference(a: &RgbaImage, b: &RgbaImage) -> u8 {
    a.pixels()
        .zip(b.pixels())
        .flat_map(|(p, q)| (0..3).map(move |c| p.0[c].abs_diff(q.0[c])))
        .max()
        .unwrap_or(0)
}

#[test]
fn a_repeated_texture_is_the_texture_tiled() {
    // Seen from above, unlit: a plane with the planks repeated 2 × 3 against the same plane with
    // an image of the planks tiled 2 × 3 shown once. Same texels per pixel, same mip chain, so
    // the same pixels (the plane's outer rows left out: there t stops where it repeats).
    let dir = tempfile::tempdir().unwrap();
    let planks = lightbench::assets::generate::planks(128);
    let tiled = RgbaImage::from_fn(256, 384, |x, y| *planks.get_pixel(x % 128, y % 128));
    tiled.save(dir.path().join("tiled.png")).unwrap();
    planks.save(dir.path().join("planks.png")).unwrap();
    let plane = |texture: &str, uv_scale: [f32; 2]| {
        let mut object = Object::new(
            ShapeKind::Plane,
            Vec3::ZERO,
            Surface::Texture(texture.into()),
        );
        object.material.uv_scale = uv_scale;
        Scene {
            shading: Shading::Unlit,
            camera: Camera {
                eye: Vec3::new(0.0, 7.0, 0.0),
                target: Vec3::ZERO,
                up: Vec3::new(0.0, 0.0, -1.0),
                ..Camera::default()
            },
            objects: vec![object],
            ..Scene::default()
        }
    };
    let gpu = gpu();
    let mut renderer = Renderer::new(&gpu.device, &gpu.queue);
    let mut render = |scene: &Scene| {
        let image = renderer
            .render_image(scene, dir.path(), 240, 240, 1)
            .unwrap();
        image::imageops::crop_imm(&image, 20, 20, 200, 200).to_image()
    };
    let repeated = render(&plane("planks.png", [2.0, 3.0]));
    let tiled = render(&plane("tiled.png", [1.0, 1.0]));
    let once = render(&plane("planks.png", [1.0, 1.0]));
    let worst = largest_difference(&repeated, &tiled);
    assert!(
        worst <= 1,
        "the repeated texture differs from the tiled one by {worst}/255"
    );
    assert!(
        largest_difference(&repeated, &once) > 40,
        "repeating changed nothing"
    );
}

#[test]
fn the_planks_tile_and_the_old_wood_does_not() {
    // Across the wrap (last column to first), as much change as between neighbours inside.
    let seam = |image: &RgbaImage| {
        let (w, h) = image.dimensions();
        let step = |a: u32, b: u32| -> f64 {
            (0..h)
                .map(|y| {
                    (0..3)
                        .map(|c| {
                            let (p, q) = (image.get_pixel(a, y).0[c], image.get_pixel(b, y).0[c]);
                            f64::from(p.abs_diff(q))
                        })
                        .sum::<f64>()
                })
                .sum::<f64>()
                / f64::from(h)
        };
        let inside = (1..w).map(|x| step(x - 1, x)).sum::<f64>() / f64::from(w - 1);
        step(w - 1, 0) / inside
    };
    let planks = seam(&lightbench::assets::generate::planks(256));
    let wood = seam(&lightbench::assets::generate::wood(256));
    assert!(
        planks < 1.5,
        "the planks' wrap is {planks:.2} times a step inside"
    );
    assert!(
        wood > 3.0,
        "the old wood's wrap is only {wood:.2} times a step inside"
    );
}

/// Lights brighter than white through every tone mapper and an exposure, in both colour
/// spaces: the GPU's pixels are the CPU formula's (`tone::tone_map`, `shading::Output`), the
/// highlights that passed 1 included.
#[test]
fn every_tone_mapper_with_bright_lights_matches_the_cpu_formula() {
    use lightbench::scene::ToneMapping;
    let gpu = gpu();
    let dir = tempfile::tempdir().unwrap();
    let texel = [0x80, 0xc0, 0x40];
    let mut scene = many_lights_scene(uniform_texture(dir.path(), texel));
    // Bright enough that sums pass 1 everywhere lit; not so bright that f32's last bits of
    // cosⁿ (the GPU's and the CPU's differ there) are multiplied past 1/255.
    for (light, intensity) in scene.lights.iter_mut().zip([2.0, 2.0, 1.5, 2.0, 1.0]) {
        light.intensity = intensity;
    }
    scene.exposure_ev = 0.25;
    let (width, height) = (160, 120);
    let view = cpu_view(&scene, width, height);
    let mut renderer = Renderer::new(&gpu.device, &gpu.queue);
    let mut past_one = 0;
    for space in [ColorSpace::Linear, ColorSpace::Gamma] {
        for &tone in ToneMapping::ALL {
            for mode in [
                Shading::Phong,
                Shading::BlinnPhong,
                Shading::Gouraud,
                Shading::Specular,
            ] {
                scene.shading = mode;
                scene.color_space = space;
                scene.tone_mapping = tone;
                let image = renderer
                    .render_image(&scene, dir.path(), width, height, 1)
                    .unwrap();
                let compared = compare(&scene, &view, texel, &image);
                assert!(
                    compared > 6000,
                    "{mode:?} {space:?} {tone:?}: only {compared} pixels compared"
                );
                if tone == ToneMapping::None && mode == Shading::Phong {
                    past_one = image.pixels().filter(|p| p.0[..3].contains(&255)).count();
                }
            }
        }
    }
    // The lights do pass 1: clamped, many pixels are saturated.
    assert!(past_one > 1000, "{past_one} saturated pixels");
}

/// An EXR's float target against the CPU reference's radiance output: the value after
/// exposure, unclamped and not encoded (the tone mapper chosen does not reach it), in every
/// shading mode and both colour spaces, with lights past white.
#[test]
fn the_radiance_target_holds_the_cpu_formulas_value_unclamped() {
    use lightbench::render::Pixels;
    use lightbench::scene::ToneMapping;
    let gpu = gpu();
    let dir = tempfile::tempdir().unwrap();
    let texel = [0x80, 0xc0, 0x40];
    let mut scene = many_lights_scene(uniform_texture(dir.path(), texel));
    for (light, intensity) in scene.lights.iter_mut().zip([3.0, 2.0, 1.5, 4.0, 1.0]) {
        light.intensity = intensity;
    }
    scene.exposure_ev = 0.5;
    scene.tone_mapping = ToneMapping::Agx;
    let (width, height) = (160, 120);
    let view = cpu_view(&scene, width, height);
    let mut renderer = Renderer::new(&gpu.device, &gpu.queue);
    let mut past_one = 0;
    for space in [ColorSpace::Linear, ColorSpace::Gamma] {
        for &mode in Shading::ALL {
            scene.shading = mode;
            scene.color_space = space;
            renderer.prepare(&scene, dir.path()).unwrap();
            let target = renderer
                .new_target(width, height, 1, Pixels::Radiance)
                .unwrap();
            renderer.submit_render(&scene, &target).unwrap();
            let values = lightbench::guard::at_once(renderer.read_radiance(&target)).unwrap();
            let output = shading::Output::radiance(&scene);
            let expected = expected_pixels(&scene, &output, &view, texel);
            let (mut compared, mut worst) = (0, (0.0f32, 0, 0, 0.0, 0.0));
            for (x, y, e) in comparable(&scene, &view, &expected) {
                let at = ((y * width as i64 + x) * 4) as usize;
                for c in 0..4 {
                    // Half floats keep 11 significant bits, and the GPU's and the CPU's last
                    // bits of cos differ: cosⁿ then differs by n times as much, relatively, and
                    // is multiplied by the light. 1/255 and 1% of the value (the 8-bit
                    // comparison's 1/255 of the sRGB encoding is 0.7% of a mid-grey).
                    let value = values[at + c].to_f32();
                    let share = (value - e[c]).abs() / (1.0 / 255.0 + 0.01 * e[c].abs());
                    if share > worst.0 {
                        worst = (share, x, y, value, e[c]);
                    }
                }
                past_one += usize::from(e[..3].iter().any(|&v| v > 1.0));
                compared += 1;
            }
            assert!(
                compared > 6000,
                "{mode:?} {space:?}: only {compared} pixels compared"
            );
            let (share, x, y, actual, formula) = worst;
            assert!(
                share <= 1.0,
                "{mode:?} {space:?}: pixel ({x}, {y}) holds {actual}, the formula gives {formula}"
            );
        }
    }
    assert!(past_one > 1000, "{past_one} pixels past 1");
}

/// GGX with a roughness of its own (from a near mirror to matte), and the normalized modes and
/// GGX on presets whose Ks is coloured or dim, per pixel the CPU formula's, in both colour
/// spaces (every mode with α from n is in the tests above).
#[test]
fn a_set_roughness_and_presets_under_the_new_models_match_the_cpu_formula() {
    use lightbench::scene::Preset;
    let gpu = gpu();
    let dir = tempfile::tempdir().unwrap();
    let texel = [0x80, 0xc0, 0x40];
    let mut scene = test_scene(uniform_texture(dir.path(), texel));
    let (width, height) = (160, 120);
    let view = cpu_view(&scene, width, height);
    let mut renderer = Renderer::new(&gpu.device, &gpu.queue);
    let mut check = |scene: &Scene, what: String| {
        let image = renderer
            .render_image(scene, dir.path(), width, height, 1)
            .unwrap();
        let compared = compare(scene, &view, texel, &image);
        assert!(compared > 6000, "{what}: only {compared} pixels compared");
    };
    scene.shading = Shading::Ggx;
    for space in [ColorSpace::Linear, ColorSpace::Gamma] {
        scene.color_space = space;
        for roughness in [0.03, 0.15, 0.6, 1.0] {
            for object in &mut scene.objects {
                object.material.roughness = Some(roughness);
            }
            check(&scene, format!("GGX α {roughness} {space:?}"));
        }
    }
    scene.color_space = ColorSpace::Linear;
    for preset in [Preset::Brass, Preset::Obsidian, Preset::RedPlastic] {
        for object in &mut scene.objects {
            object.material.apply(preset);
        }
        for mode in [
            Shading::PhongNormalized,
            Shading::BlinnPhongNormalized,
            Shading::Ggx,
        ] {
            scene.shading = mode;
            check(&scene, format!("{preset:?} {mode:?}"));
        }
    }
}

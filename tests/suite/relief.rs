//! Relief maps (normal and bump maps) against what they stand for: a flat map draws what no map
//! draws; a map baked from a height lights as that height's normals (computed here, apart from
//! lightbench) and as the displaced mesh itself; every bump of the built-in map is lit from the
//! light's side on a sphere, the teapot and a mesh whose texture is mirrored in one half;
//! MikkTSpace's tangents are the known ones; bad maps are one line naming the field.

use std::path::Path;

use glam::{DVec3, Vec2, Vec3};
use image::{ImageBuffer, Rgb, RgbaImage};
use lightbench::mesh::{Caster, Model};
use lightbench::render::Renderer;
use lightbench::scene::{Relief, Scene, Shading};

use crate::common::{self, assert_error, gpu, lightbench};

/// The largest channel difference of two images of one size.
fn worst(a: &RgbaImage, b: &RgbaImage) -> u8 {
    a.pixels()
        .zip(b.pixels())
        .flat_map(|(p, q)| (0..4).map(move |c| p.0[c].abs_diff(q.0[c])))
        .max()
        .unwrap_or(0)
}

fn with_relief(scene: &Scene, relief: &Relief) -> Scene {
    let mut scene = scene.clone();
    for object in &mut scene.objects {
        object.material.relief = Some(relief.clone());
    }
    scene
}

#[test]
fn a_flat_map_draws_what_no_map_draws() {
    let gpu = gpu();
    let mut renderer = Renderer::new(&gpu.device, &gpu.queue);
    let dir = tempfile::tempdir().unwrap();
    // 8 bits: 128 is the middle code, exactly 0; 16 bits: 32768.
    RgbaImage::from_pixel(8, 8, image::Rgba([128, 128, 255, 255]))
        .save(dir.path().join("flat8.png"))
        .unwrap();
    ImageBuffer::<Rgb<u16>, Vec<u16>>::from_pixel(8, 8, Rgb([32768, 32768, 65535]))
        .save(dir.path().join("flat16.png"))
        .unwrap();
    for shading in [Shading::Phong, Shading::Ggx, Shading::Normals] {
        let scene = Scene {
            shading,
            ..Scene::default()
        };
        let plain = renderer
            .render_image(&scene, dir.path(), 160, 120, 4)
            .unwrap();
        for map in ["flat8.png", "flat16.png"] {
            for relief in [Relief::normal(map), Relief::bump(map)] {
                let mapped = with_relief(&scene, &relief);
                let image = renderer
                    .render_image(&mapped, dir.path(), 160, 120, 4)
                    .unwrap();
                let difference = worst(&plain, &image);
                assert!(
                    difference <= 1,
                    "{shading:?} {map} ({:?}): {difference}",
                    relief.kind
                );
            }
        }
    }
}

/// The height the sine map is baked from: h(x) = A·sin(2πx/λ) over the plane's x.
const AMPLITUDE: f64 = 0.015;
const WAVELENGTH: f64 = 1.0;
const PLANE: f64 = 4.0;

fn slope(x: f64) -> f64 {
    let k = std::f64::consts::TAU / WAVELENGTH;
    AMPLITUDE * k * (k * x).cos()
}

/// The normal map of h over a plane `PLANE` wide: 16 bits, x along s (T), no tilt along t.
fn sine_map(path: &Path) {
    let width = 1024;
    ImageBuffer::<Rgb<u16>, Vec<u16>>::from_fn(width, 4, |i, _| {
        let s = (i as f64 + 0.5) / width as f64;
        let n = DVec3::new(-slope(PLANE * (s - 0.5)), 0.0, 1.0).normalize();
        Rgb(n.to_array().map(|c| (32768.0 + 32767.0 * c).round() as u16))
    })
    .save(path)
    .unwrap();
}

/// `objects` seen from `camera` (its JSON), lit by one white directional light along
/// `direction`, in the diffuse-only mode, with colours as they are (gamma:
/// Kd·Ld·max(N·L, 0) is the stored value).
fn diffuse_scene(camera: &str, direction: [f32; 3], objects: &str) -> Scene {
    let [x, y, z] = direction;
    Scene::from_json(&format!(
        r##"{{
            "camera": {camera},
            "lights": [{{"kind": "directional", "direction": [{x}, {y}, {z}],
                         "ambient": "#000000", "diffuse": "#ffffff", "specular": "#000000"}}],
            "shading": "diffuse",
            "color_space": "gamma",
            "objects": [{objects}]
        }}"##
    ))
    .unwrap()
}

/// A plane of `PLANE` × `PLANE` seen from above, lit along `SINE_LIGHT`.
const SINE_LIGHT: [f32; 3] = [-0.6, -1.0, 0.1];
fn sine_scene(objects: &str) -> Scene {
    diffuse_scene(
        r#"{"eye": [0.3, 3.2, 2.2], "target": [0, 0, 0], "fov_y_deg": 50}"#,
        SINE_LIGHT,
        objects,
    )
}

#[test]
fn a_normal_map_lights_as_the_height_it_was_baked_from() {
    let gpu = gpu();
    let mut renderer = Renderer::new(&gpu.device, &gpu.queue);
    let dir = tempfile::tempdir().unwrap();
    sine_map(&dir.path().join("sine.png"));
    let mapped = sine_scene(
        r##"{"kind": "plane", "size": [4, 4], "position": [0, 0, 0],
             "material": {"color": "#ffffff", "normal_map": "sine.png"}}"##,
    );
    let (w, h) = (200, 150);
    let image = renderer.render_image(&mapped, dir.path(), w, h, 1).unwrap();
    // Independently: where each pixel's ray meets y = 0, n ∝ (−h′(x), 1, 0).
    let l = -Vec3::from(SINE_LIGHT).normalize().as_dvec3();
    let inside = |p: DVec3| p.x.abs() < 0.45 * PLANE && p.z.abs() < 0.45 * PLANE;
    let mut hits = Vec::new();
    let (mut compared, mut worst_seen, mut brightest, mut darkest) = (0, 0, 0u8, 255u8);
    for y in 0..h {
        for x in 0..w {
            let (origin, dir) =
                lightbench::inspect::pixel_ray(&mapped, [w, h], [x as f64 + 0.5, y as f64 + 0.5]);
            let t = -origin.y / dir.y;
            let p = origin + t * dir;
            hits.push(p);
            if !(t > 0.0 && inside(p)) {
                continue;
            }
            let n = DVec3::new(-slope(p.x), 1.0, 0.0).normalize();
            let expected = (255.0 * n.dot(l).max(0.0)).round() as u8;
            let drawn = image.get_pixel(x, y).0[0];
            let difference = expected.abs_diff(drawn);
            assert!(
                difference <= 2,
                "({x}, {y}) at x = {:.3}: expected {expected}, drew {drawn}",
                p.x
            );
            worst_seen = worst_seen.max(difference);
            brightest = brightest.max(drawn);
            darkest = darkest.min(drawn);
            compared += 1;
        }
    }
    assert!(compared > 15_000, "{compared} pixels compared");
    eprintln!("the sine map against its height: {compared} pixels, worst {worst_seen}/255");
    // The waves show: the map tilts N by up to 5°.
    assert!(brightest - darkest > 15, "{darkest}..{brightest}");

    // The same height as a mesh, finely displaced, with its exact normals, and no map.
    let segments = 800;
    let mut obj = String::new();
    for j in 0..=4 {
        for i in 0..=segments {
            let x = PLANE * (i as f64 / segments as f64 - 0.5);
            let z = PLANE * (j as f64 / 4.0 - 0.5);
            let y = AMPLITUDE * (std::f64::consts::TAU / WAVELENGTH * x).sin();
            let n = DVec3::new(-slope(x), 1.0, 0.0).normalize();
            obj += &format!("v {x} {y} {z}\nvn {} {} {}\n", n.x, n.y, n.z);
        }
    }
    let at = |i: usize, j: usize| j * (segments + 1) + i + 1;
    for j in 0..4 {
        for i in 0..segments {
            let (a, b, c, d) = (at(i, j), at(i + 1, j), at(i, j + 1), at(i + 1, j + 1));
            obj += &format!("f {a}//{a} {c}//{c} {b}//{b}\nf {b}//{b} {c}//{c} {d}//{d}\n");
        }
    }
    std::fs::write(dir.path().join("displaced.obj"), obj).unwrap();
    let displaced = sine_scene(
        r##"{"kind": "mesh", "path": "displaced.obj", "fit": false, "normals": "file",
             "material": {"color": "#ffffff"}}"##,
    );
    let mesh = renderer
        .render_image(&displaced, dir.path(), w, h, 1)
        .unwrap();
    let (mut compared, mut worst_mesh) = (0, 0);
    for (i, p) in hits.iter().enumerate() {
        if !inside(*p) {
            continue;
        }
        let (x, y) = (i as u32 % w, i as u32 / w);
        let (a, b) = (image.get_pixel(x, y).0[0], mesh.get_pixel(x, y).0[0]);
        assert!(
            a.abs_diff(b) <= 3,
            "({x}, {y}): the map drew {a}, the mesh {b}"
        );
        worst_mesh = worst_mesh.max(a.abs_diff(b));
        compared += 1;
    }
    assert!(compared > 15_000);
    eprintln!("the sine map against the displaced mesh: {compared} pixels, worst {worst_mesh}/255");
}

/// The built-in bumps' height at (s, t) and its gradient along s and t: 8 × 8 cells, each
/// (1 − r²)² high (written here apart from the generator).
fn bump_gradient(uv: Vec2) -> Vec2 {
    let cell = |v: f32| (v * 8.0).rem_euclid(1.0) * 2.0 - 1.0;
    let (cx, cy) = (cell(uv.x), cell(uv.y));
    let r2 = cx * cx + cy * cy;
    if r2 >= 1.0 {
        return Vec2::ZERO;
    }
    let fall = 1.0 - r2;
    // d/dcx of (1 − r²)² is −4·cx·(1 − r²); cx changes by 16 per unit of s.
    Vec2::new(-4.0 * cx * fall * 16.0, -4.0 * cy * fall * 16.0)
}

/// A triangle's own tangent frame, as normal maps are baked against it: T along ∂pos/∂s made
/// perpendicular to the face, B perpendicular to both, on the side of −∂pos/∂t (up the
/// texture). From the triangle's corners and (s, t) alone.
fn uv_frame(p: [Vec3; 3], uv: [Vec2; 3]) -> (Vec3, Vec3) {
    let (e1, e2) = (p[1] - p[0], p[2] - p[0]);
    let (d1, d2) = (uv[1] - uv[0], uv[2] - uv[0]);
    let det = d1.x * d2.y - d2.x * d1.y;
    let along_s = (e1 * d2.y - e2 * d1.y) / det;
    let along_t = (e2 * d1.x - e1 * d2.x) / det;
    let n = e1.cross(e2).normalize();
    let t = (along_s - n * n.dot(along_s)).normalize_or_zero();
    let b = n.cross(t);
    (t, if b.dot(-along_t) < 0.0 { -b } else { b })
}

/// Over every pixel of `scene`'s objects where the bumps slope clearly: the built-in normal map
/// makes the pixel brighter exactly where the height's downhill direction turns towards the
/// light (diffuse only, a directional light): the map's tilt has the height's sign everywhere.
/// Returns how many pixels were judged.
fn bumps_lit_from_the_light_side(renderer: &mut Renderer, scene: &Scene, dir: &Path) -> usize {
    let (w, h) = (240, 180);
    let plain = renderer.render_image(scene, dir, w, h, 1).unwrap();
    let bumped_scene = with_relief(scene, &Relief::normal("builtin:bumps_normal"));
    let bumped = renderer.render_image(&bumped_scene, dir, w, h, 1).unwrap();
    let models: Vec<Option<std::sync::Arc<Model>>> =
        renderer.cache().meshes().of_scene(scene, dir, true);
    let caster = Caster::new(scene, &models);
    let light = &scene.lights[0];
    let l = -light.direction.normalize();
    let (mut judged, mut wrong) = (0, Vec::new());
    for y in 0..h {
        for x in 0..w {
            let (origin, ray) =
                lightbench::inspect::pixel_ray(scene, [w, h], [x as f64 + 0.5, y as f64 + 0.5]);
            let Some(hit) = caster.cast(origin, ray) else {
                continue;
            };
            let model = models[hit.object].as_ref().unwrap();
            let object = &scene.objects[hit.object];
            let world = object.world_from_object();
            let tri = &model.mesh.indices[hit.triangle * 3..hit.triangle * 3 + 3];
            let v = [0, 1, 2].map(|k| model.mesh.vertices[tri[k] as usize]);
            let p = v.map(|v| world.transform_point3(Vec3::from(v.position)));
            let uvs = v.map(|v| Vec2::from(v.uv));
            let uv = uvs[0] * hit.weights[0] as f32
                + uvs[1] * hit.weights[1] as f32
                + uvs[2] * hit.weights[2] as f32;
            let (t, b) = uv_frame(p, uvs);
            let g = bump_gradient(uv);
            // A map's slopes are in texture space, along the frame's unit T and B however the
            // texture is stretched there: N tilts downhill, by −∂h/∂s along T and by ∂h/∂t
            // along B (which points towards lower t).
            let tilt = -t * g.x + b * g.y;
            let face = (p[1] - p[0]).cross(p[2] - p[0]).normalize();
            // Clear cases only: a real slope, lit, seen, not at a silhouette, and not facing
            // the light so squarely that any tilt (the map's is at most 38°) darkens it.
            let toward = tilt.dot(l);
            if tilt.length() < 8.0
                || !(0.2..0.7).contains(&face.dot(l))
                || toward.abs() < 0.3 * tilt.length()
                || face.dot(-ray.as_vec3()) < 0.3
            {
                continue;
            }
            let (a, b) = (
                plain.get_pixel(x, y).0[1] as i32,
                bumped.get_pixel(x, y).0[1] as i32,
            );
            if (b - a).abs() < 3 {
                continue;
            }
            judged += 1;
            if (b > a) != (toward > 0.0) {
                wrong.push((x, y, a, b, toward, uv, hit.triangle));
            }
        }
    }
    assert!(
        wrong.is_empty(),
        "{} of {judged} pixels of {:?} lit from the wrong side, e.g. {:?}",
        wrong.len(),
        scene.objects[0].shape.kind(),
        &wrong[..wrong.len().min(5)]
    );
    eprintln!(
        "{:?}: {judged} pixels judged",
        scene.objects[0].shape.kind()
    );
    judged
}

fn bump_scene(objects: &str) -> Scene {
    diffuse_scene(
        r#"{"eye": [0, 1.5, 4.5], "target": [0, 0, 0]}"#,
        [-1.0, -0.6, -0.8],
        objects,
    )
}

#[test]
fn every_bump_is_lit_from_the_lights_side_on_a_sphere_a_teapot_and_mirrored_uvs() {
    let gpu = gpu();
    let mut renderer = Renderer::new(&gpu.device, &gpu.queue);
    let dir = tempfile::tempdir().unwrap();
    let sphere = bump_scene(
        r##"{"kind": "sphere", "radius": 1.5, "segments": [128, 64], "material": {"color": "#ffffff"}}"##,
    );
    let judged = bumps_lit_from_the_light_side(&mut renderer, &sphere, dir.path());
    assert!(judged > 2000, "sphere: {judged} pixels judged");
    let teapot = bump_scene(
        r##"{"kind": "teapot", "size": 1.2, "segments": [24, 24], "material": {"color": "#ffffff"}}"##,
    );
    let judged = bumps_lit_from_the_light_side(&mut renderer, &teapot, dir.path());
    assert!(judged > 1000, "teapot: {judged} pixels judged");

    // A square facing the camera whose right half has its texture mirrored (s runs right to
    // left there): MikkTSpace's handedness turns over, and the bumps still face the light.
    let n = 32;
    let mut obj = String::new();
    for half in 0..2 {
        for j in 0..=n {
            for i in 0..=n {
                let (fx, fy) = (i as f32 / n as f32, j as f32 / n as f32);
                let x = -1.5 + 1.5 * (half as f32 + fx);
                let y = 1.5 - 3.0 * fy;
                let s = if half == 0 { fx } else { 1.0 - fx };
                // OBJ's v runs up the picture.
                obj += &format!("v {x} {y} 0\nvt {s} {}\nvn 0 0 1\n", 1.0 - fy);
            }
        }
    }
    let at = |half: usize, i: usize, j: usize| half * (n + 1) * (n + 1) + j * (n + 1) + i + 1;
    for half in 0..2 {
        for j in 0..n {
            for i in 0..n {
                let (a, b, c, d) = (
                    at(half, i, j),
                    at(half, i + 1, j),
                    at(half, i, j + 1),
                    at(half, i + 1, j + 1),
                );
                for [p, q, r] in [[a, c, b], [b, c, d]] {
                    obj += &format!("f {p}/{p}/{p} {q}/{q}/{q} {r}/{r}/{r}\n");
                }
            }
        }
    }
    std::fs::write(dir.path().join("mirrored.obj"), obj).unwrap();
    let mirrored = bump_scene(
        r##"{"kind": "mesh", "path": "mirrored.obj", "fit": false, "normals": "file",
             "material": {"color": "#ffffff"}}"##,
    );
    let judged = bumps_lit_from_the_light_side(&mut renderer, &mirrored, dir.path());
    assert!(judged > 2000, "mirrored: {judged} pixels judged");
    // And the handedness did turn over on the mirrored half.
    let model = lightbench::mesh::Meshes::default()
        .get(&mirrored.objects[0], mirrored.normals, dir.path())
        .unwrap();
    let signs: std::collections::BTreeSet<i32> = model
        .mesh
        .vertices
        .iter()
        .map(|v| v.tangent[3] as i32)
        .collect();
    assert_eq!(signs, [-1, 1].into_iter().collect());
}

#[test]
fn mikktspace_tangents_are_the_known_ones() {
    let dir = tempfile::tempdir().unwrap();
    let read = |obj: &str| {
        std::fs::write(dir.path().join("m.obj"), obj).unwrap();
        let scene = Scene::from_json(
            r#"{"objects": [{"kind": "mesh", "path": "m.obj", "fit": false, "normals": "file"}]}"#,
        )
        .unwrap();
        lightbench::mesh::Meshes::default()
            .get(&scene.objects[0], scene.normals, dir.path())
            .unwrap()
    };
    // A square in the xz plane facing up, s along x and t along z (OBJ's v against it): T is
    // +x and B = w·(N × T) is −z, up the picture; mirrored in s, T is −x and w is −1.
    for (s0, s1, tangent) in [
        (0.0, 1.0, [1.0, 0.0, 0.0, 1.0]),
        (1.0, 0.0, [-1.0, 0.0, 0.0, -1.0]),
    ] {
        let model = read(&format!(
            "v 0 0 0\nv 1 0 0\nv 0 0 1\nv 1 0 1\n\
             vt {s0} 1\nvt {s1} 1\nvt {s0} 0\nvt {s1} 0\nvn 0 1 0\n\
             f 1/1/1 3/3/1 2/2/1\nf 2/2/1 3/3/1 4/4/1\n"
        ));
        for v in &model.mesh.vertices {
            for (got, want) in v.tangent.iter().zip(tangent) {
                assert!((got - want).abs() < 1e-6, "{:?} for {tangent:?}", v.tangent);
            }
        }
    }
    // A sphere's grid as a file: MikkTSpace's tangent at each vertex is the sphere's exact
    // one (∂pos/∂s), away from the poles and the seam, where vertices are split.
    let mesh = lightbench::mesh::grid(
        &lightbench::mesh::SphereSurface { radius: 1.0 },
        [256, 128],
        lightbench::scene::NormalSource::Analytic,
    );
    let mut obj = String::new();
    for v in &mesh.vertices {
        let [x, y, z] = v.position;
        let [nx, ny, nz] = v.normal;
        obj += &format!(
            "v {x} {y} {z}\nvn {nx} {ny} {nz}\nvt {} {}\n",
            v.uv[0],
            1.0 - v.uv[1]
        );
    }
    for t in mesh.indices.chunks_exact(3) {
        let [a, b, c] = [t[0] + 1, t[1] + 1, t[2] + 1];
        obj += &format!("f {a}/{a}/{a} {b}/{b}/{b} {c}/{c}/{c}\n");
    }
    let model = read(&obj);
    let mut compared = 0;
    let mut worst: f32 = 0.0;
    for v in &model.mesh.vertices {
        let [s, t] = v.uv;
        if !(0.05..0.95).contains(&t) || !(0.01..0.99).contains(&s) {
            continue;
        }
        let a = std::f32::consts::TAU * s;
        let exact = Vec3::new(-a.sin(), 0.0, -a.cos());
        let got = Vec3::from_slice(&v.tangent[..3]);
        worst = worst.max((got - exact).length());
        assert_eq!(v.tangent[3], 1.0);
        compared += 1;
    }
    assert!(compared > 20_000, "{compared}");
    assert!(worst < 1e-3, "worst {worst}");
    eprintln!("MikkTSpace on a sphere's grid: {compared} vertices, worst {worst:.2e}");
}

/// The inspector's formula (the CPU reference) with relief maps on every object of the
/// course's scene: its prediction is the GPU's pixel within 1/255, in the modes that read
/// the map.
#[test]
fn the_cpu_reference_bends_n_as_the_gpu_does() {
    let gpu = gpu();
    let mut renderer = Renderer::new(&gpu.device, &gpu.queue);
    let base = Path::new(".");
    let size = [240, 180];
    let mut scene = Scene::default();
    scene.objects[0].material.relief = Some(Relief::normal("builtin:bricks_normal"));
    scene.objects[1].material.relief = Some(Relief {
        strength: 1.6,
        kind: lightbench::scene::ReliefKind::Normal(lightbench::scene::NormalY::Down),
        ..Relief::normal("builtin:bumps_normal")
    });
    scene.objects[2].material.relief = Some(Relief::bump("builtin:bumps_height"));
    for shading in [
        Shading::Phong,
        Shading::Flat,
        Shading::Normals,
        Shading::Tangents,
        Shading::Diffuse,
        Shading::Specular,
        Shading::Ggx,
    ] {
        let scene = Scene {
            shading,
            ..scene.clone()
        };
        let unlit = Scene {
            shading: Shading::Unlit,
            ..scene.clone()
        };
        let surfaces = renderer
            .render_image(&unlit, base, size[0], size[1], 1)
            .unwrap();
        let image = renderer
            .render_image(&scene, base, size[0], size[1], 1)
            .unwrap();
        let models = renderer.cache().meshes().of_scene(&scene, base, true);
        let (mut compared, mut bent, mut worst, mut minified) = (0, 0, 0, 0);
        for y in (1..size[1] - 1).step_by(2) {
            for x in (1..size[0] - 1).step_by(2) {
                let surface = Some(surfaces.get_pixel(x, y).0);
                let Some(i) =
                    lightbench::inspect::inspect(&scene, &models, base, size, [x, y], surface)
                else {
                    continue;
                };
                if i.at_edge {
                    continue;
                }
                let i = i.with_gpu(image.get_pixel(x, y).0);
                let difference = i.difference.unwrap();
                if difference > 1 {
                    // Where a pixel spans more than a texel of the map (a floor far off), the
                    // map is read at one point (no mip levels) and a hair of (s, t) between
                    // the rasteriser and the ray moves N across a bevel: not compared.
                    let texels = |j: &lightbench::inspect::Inspection| {
                        let m = &scene.objects[j.object].material;
                        Vec2::from(j.uv) * Vec2::from(m.uv_scale) * 256.0
                    };
                    let neighbour = lightbench::inspect::inspect(
                        &scene,
                        &models,
                        base,
                        size,
                        [x + 1, y + 1],
                        None,
                    );
                    let footprint = neighbour
                        .map_or(f32::MAX, |n| (texels(&n) - texels(&i)).abs().max_element());
                    if footprint > 1.0 {
                        minified += 1;
                        continue;
                    }
                }
                assert!(
                    difference <= 1,
                    "{shading:?} ({x}, {y}): predicted {:?}, the GPU drew {:?}",
                    i.predicted,
                    i.gpu
                );
                worst = worst.max(difference);
                compared += 1;
                bent += usize::from(i.normal.distance(i.surface_normal) > 0.05);
            }
        }
        // Flat's triangle edges are edges too: fewer pixels are compared.
        let least = if shading == Shading::Flat { 800 } else { 4000 };
        assert!(compared > least, "{shading:?}: {compared}");
        assert!(
            minified * 100 <= compared,
            "{shading:?}: {minified} of {compared} pixels differ where the map is minified"
        );
        eprintln!(
            "{shading:?}: {compared} pixels, worst {worst}, {minified} minified and off by more"
        );
        if shading != Shading::Tangents {
            assert!(
                bent * 10 > compared,
                "{shading:?}: N bent at {bent} of {compared} pixels"
            );
        }
    }
}

#[test]
fn bad_relief_maps_are_one_line_naming_the_field() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(
        dir.path().join("corrupt.png"),
        b"\x89PNG\r\n\x1a\nnot really",
    )
    .unwrap();
    RgbaImage::new(8193, 1)
        .save(dir.path().join("wide.png"))
        .unwrap();
    for (material, words) in [
        (
            r#""normal_map": "missing.png""#,
            &["objects[0].material.normal_map", "missing.png"][..],
        ),
        (
            r#""bump_map": "corrupt.png""#,
            &["objects[0].material.bump_map", "cannot decode texture"],
        ),
        (
            r#""normal_map": "wide.png""#,
            &[
                "objects[0].material.normal_map",
                "a relief map may be at most 8192x8192",
            ],
        ),
        (
            r#""normal_map": "builtin:bumps_normal", "normal_strength": 3"#,
            &[
                "objects[0].material.normal_strength",
                "must be between 0 and 2, got 3",
            ],
        ),
        (
            r#""bump_map": "builtin:bumps_height", "bump_strength": -1"#,
            &[
                "objects[0].material.bump_strength",
                "must be between 0 and 64",
            ],
        ),
        (
            r#""normal_map": "builtin:bricks", "bump_map": "builtin:bumps_height""#,
            &["one relief map, `normal_map` or `bump_map`; this one has both"],
        ),
        (
            r#""normal_strength": 1.5"#,
            &["`normal_strength` needs a relief map"],
        ),
        (
            r#""normal_map": "builtin:nothing""#,
            &["objects[0].material.normal_map", "no built-in texture"],
        ),
        (
            r#""normal_map": "builtin:bumps_normal", "normal_y": "sideways""#,
            &["normal_y"],
        ),
    ] {
        std::fs::write(
            dir.path().join("s.json"),
            format!(r#"{{"objects": [{{"kind": "sphere", "material": {{{material}}}}}]}}"#),
        )
        .unwrap();
        let out = lightbench(
            &[
                "render", "--scene", "s.json", "--size", "32x24", "--out", "o.png",
            ],
            dir.path(),
        );
        assert_error(&out, words);
        assert!(!dir.path().join("o.png").exists());
    }
}

#[test]
fn relief_maps_are_kept_by_the_scene_file_and_varied_by_sweeps() {
    let mut scene = Scene::default();
    scene.objects[1].material.relief = Some(Relief {
        kind: lightbench::scene::ReliefKind::Normal(lightbench::scene::NormalY::Down),
        strength: 0.5,
        ..Relief::normal("builtin:bumps_normal")
    });
    scene.objects[2].material.relief = Some(Relief::bump("builtin:bumps_height"));
    let json = scene.to_json();
    assert!(json.contains(r#""normal_y": "down""#), "{json}");
    assert_eq!(Scene::from_json(&json).unwrap(), scene);
    // A scene without maps writes none of their fields: files stay as they were.
    let plain = Scene::default().to_json();
    assert!(
        !plain.contains("normal_") && !plain.contains("bump_"),
        "{plain}"
    );
    // A sweep of the strength: three cells, each another picture.
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("s.json"), &json).unwrap();
    let out = lightbench(
        &[
            "sweep",
            "--scene",
            "s.json",
            "--vary",
            "objects.1.material.normal_strength=0,1,2",
            "--cell",
            "96x72",
            "--out",
            "sheet.png",
        ],
        dir.path(),
    );
    common::assert_success(&out);
    assert!(dir.path().join("sheet.png").exists());
}

/// A mesh file's own relief maps, with `material: file`: an MTL's `norm` (a normal map) and
/// `bump` (a height map, unless its picture is a normal map, as Blender writes them), `-bm` the
/// strength; a glTF's `normalTexture` with its scale, and its TANGENTs as given.
#[test]
fn mesh_files_bring_their_own_normal_maps() {
    let dir = tempfile::tempdir().unwrap();
    let normal = dir.path().join("n.png");
    RgbaImage::from_pixel(4, 4, image::Rgba([150, 128, 250, 255]))
        .save(&normal)
        .unwrap();
    let height = dir.path().join("h.png");
    RgbaImage::from_fn(4, 4, |x, _| {
        image::Rgba([x as u8 * 60, x as u8 * 60, x as u8 * 60, 255])
    })
    .save(&height)
    .unwrap();
    std::fs::write(
        dir.path().join("m.mtl"),
        "newmtl a\nKd 1 1 1\nnorm n.png\n\
         newmtl b\nKd 1 1 1\nmap_Bump -bm 2 h.png\n\
         newmtl c\nKd 1 1 1\nmap_Bump n.png\n",
    )
    .unwrap();
    let mut obj = String::from("mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 0 1\n");
    for m in ["a", "b", "c"] {
        obj += &format!("usemtl {m}\nf 1/1 2/2 3/3\n");
    }
    std::fs::write(dir.path().join("m.obj"), obj).unwrap();
    let scene =
        Scene::from_json(r#"{"objects": [{"kind": "mesh", "path": "m.obj", "material": "file"}]}"#)
            .unwrap();
    let model = lightbench::mesh::Meshes::default()
        .get(&scene.objects[0], scene.normals, dir.path())
        .unwrap();
    let reliefs: Vec<Option<Relief>> = model
        .parts
        .iter()
        .map(|p| p.material.as_ref().and_then(|m| m.relief.clone()))
        .collect();
    let path = |p: &Path| std::path::absolute(p).unwrap().display().to_string();
    assert_eq!(
        reliefs,
        [
            Some(Relief::normal(path(&normal))),
            Some(Relief {
                strength: 8.0,
                ..Relief::bump(path(&height))
            }),
            Some(Relief::normal(path(&normal))),
        ]
        .to_vec()
    );
    let gpu = gpu();
    let mut renderer = Renderer::new(&gpu.device, &gpu.queue);
    renderer
        .render_image(&scene, dir.path(), 32, 24, 1)
        .unwrap();

    // glTF: a square with its own tangents (handedness −1) and a normal map at scale 0.5.
    use base64::Engine;
    let mut bin: Vec<u8> = Vec::new();
    let floats = |values: &[f32], bin: &mut Vec<u8>| {
        bin.extend(values.iter().flat_map(|v| v.to_le_bytes()));
    };
    floats(&[0., 0., 0., 1., 0., 0., 0., 1., 0.], &mut bin);
    floats(&[0., 0., 1., 0., 0., 1., 0., 0., 1.], &mut bin);
    floats(&[0., 1., 1., 1., 0., 0.], &mut bin);
    floats(
        &[0., 1., 0., -1., 0., 1., 0., -1., 0., 1., 0., -1.],
        &mut bin,
    );
    let data = base64::engine::general_purpose::STANDARD.encode(&bin);
    let gltf = format!(
        r#"{{"asset": {{"version": "2.0"}}, "scene": 0, "scenes": [{{"nodes": [0]}}],
            "nodes": [{{"mesh": 0}}],
            "meshes": [{{"primitives": [{{"attributes": {{"POSITION": 0, "NORMAL": 1, "TEXCOORD_0": 2, "TANGENT": 3}}, "material": 0}}]}}],
            "materials": [{{"normalTexture": {{"index": 0, "scale": 0.5}}}}],
            "textures": [{{"source": 0}}], "images": [{{"uri": "n.png"}}],
            "buffers": [{{"byteLength": {}, "uri": "data:application/octet-stream;base64,{data}"}}],
            "bufferViews": [{{"buffer": 0, "byteOffset": 0, "byteLength": 36}}, {{"buffer": 0, "byteOffset": 36, "byteLength": 36}},
                            {{"buffer": 0, "byteOffset": 72, "byteLength": 24}}, {{"buffer": 0, "byteOffset": 96, "byteLength": 48}}],
            "accessors": [
                {{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3", "min": [0, 0, 0], "max": [1, 1, 0]}},
                {{"bufferView": 1, "componentType": 5126, "count": 3, "type": "VEC3"}},
                {{"bufferView": 2, "componentType": 5126, "count": 3, "type": "VEC2"}},
                {{"bufferView": 3, "componentType": 5126, "count": 3, "type": "VEC4"}}]}}"#,
        bin.len()
    );
    std::fs::write(dir.path().join("q.gltf"), gltf).unwrap();
    let scene = Scene::from_json(
        r#"{"objects": [{"kind": "mesh", "path": "q.gltf", "fit": false, "material": "file"}]}"#,
    )
    .unwrap();
    let model = lightbench::mesh::Meshes::default()
        .get(&scene.objects[0], scene.normals, dir.path())
        .unwrap();
    let relief = model.parts[0].material.as_ref().unwrap().relief.clone();
    assert_eq!(
        relief,
        Some(Relief {
            strength: 0.5,
            ..Relief::normal(path(&normal))
        })
    );
    for v in &model.mesh.vertices {
        assert_eq!(v.tangent, [0.0, 1.0, 0.0, -1.0], "the file's own tangent");
    }
    renderer
        .render_image(&scene, dir.path(), 32, 24, 1)
        .unwrap();
}

/// A picture carries its relief maps: `render --from` draws the same pixels; a picture whose
/// scene names a map outside its folder is refused unless trusted, as a texture is.
#[test]
fn pictures_carry_their_relief_maps_and_reach_no_file_outside_their_folder() {
    let dir = tempfile::tempdir().unwrap();
    let sent = dir.path().join("sent");
    std::fs::create_dir(&sent).unwrap();
    sine_map(&sent.join("sine.png"));
    sine_map(&dir.path().join("private.png"));
    for (name, map) in [("in", "sine.png"), ("out", "../private.png")] {
        let mut scene = Scene::default();
        scene.objects[1].material.relief = Some(Relief::normal(map));
        std::fs::write(sent.join(format!("{name}.json")), scene.to_json()).unwrap();
    }
    let render = |args: &[&str]| lightbench(args, &sent);
    common::assert_success(&render(&[
        "render", "--scene", "in.json", "--size", "96x72", "--out", "a.png",
    ]));
    common::assert_success(&render(&["render", "--from", "a.png", "--out", "b.png"]));
    let image = |name: &str| image::open(sent.join(name)).unwrap().to_rgba8();
    assert_eq!(worst(&image("a.png"), &image("b.png")), 0);

    common::assert_success(&render(&[
        "render", "--scene", "out.json", "--size", "96x72", "--out", "c.png",
    ]));
    let out = render(&["render", "--from", "c.png", "--out", "d.png"]);
    assert_error(
        &out,
        &[
            "its scene names ../private.png, outside the picture's folder",
            "--trust-picture",
        ],
    );
    assert!(!sent.join("d.png").exists());
    common::assert_success(&render(&[
        "render",
        "--from",
        "c.png",
        "--trust-picture",
        "--out",
        "d.png",
    ]));
    assert_eq!(worst(&image("c.png"), &image("d.png")), 0);
}

/// A strength or the green's convention changed (a slider drag) writes uniforms only: no
/// texture, mesh, pipeline or bind group is made. Compare panes each with their strength.
#[test]
fn a_strength_change_writes_uniforms_only_and_panes_set_it() {
    let gpu = gpu();
    let mut renderer = Renderer::new(&gpu.device, &gpu.queue);
    let mut scene = Scene::default();
    scene.objects[1].material.relief = Some(Relief::normal("builtin:bumps_normal"));
    let base = Path::new(".");
    let first = renderer.render_image(&scene, base, 64, 36, 4).unwrap();
    let before = renderer.counts();
    for (strength, y) in [
        (0.5, lightbench::scene::NormalY::Down),
        (2.0, lightbench::scene::NormalY::Up),
    ] {
        let relief = scene.objects[1].material.relief.as_mut().unwrap();
        relief.strength = strength;
        relief.kind = lightbench::scene::ReliefKind::Normal(y);
        renderer.render_image(&scene, base, 64, 36, 4).unwrap();
    }
    assert_eq!(renderer.counts(), before, "a strength made GPU resources");
    let stronger = renderer.render_image(&scene, base, 64, 36, 4).unwrap();
    assert!(worst(&first, &stronger) > 10, "the strength shows");

    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("s.json"), scene.to_json()).unwrap();
    let pane = |strength: f32| {
        format!(
            r#"{{"set": [{{"field": "objects.1.material.normal_strength", "value": {strength}}}]}}"#
        )
    };
    let (zero, two) = (pane(0.0), pane(2.0));
    let out = lightbench(
        &[
            "render",
            "--scene",
            "s.json",
            "--pane",
            &zero,
            "--pane",
            &two,
            "--size",
            "320x120",
            "--out",
            "panes.png",
        ],
        dir.path(),
    );
    common::assert_success(&out);
    let panes = image::open(dir.path().join("panes.png"))
        .unwrap()
        .to_rgba8();
    let half = panes.width() / 2;
    let left = image::imageops::crop_imm(&panes, 0, 0, half, panes.height()).to_image();
    let right = image::imageops::crop_imm(&panes, half, 0, half, panes.height()).to_image();
    assert!(worst(&left, &right) > 10, "each pane its own strength");
}

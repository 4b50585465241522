//! Shadows against geometry: a sphere's shadow on a plane is the ellipse (directional) or the
//! disc (point, spot) that ray casting in the test says, the biases remove acne without a lit
//! gap wider than 2 texels at a box's foot, the GPU agrees with the exact shadow on the
//! course's scene, tiles draw the same shadows, maps are drawn again only when what they see
//! changes, and bad shadow fields are one clear line.

use std::path::Path;

use glam::{DVec3, Vec3};
use image::RgbaImage;
use lightbench::inspect;
use lightbench::render::Renderer;
use lightbench::scene::{
    Light, LightKind, Material, MeshFile, MeshNormals, Object, Scene, Shading, Shadow,
    ShadowFilter, Shape, ShapeKind, Srgb, Surface,
};

use crate::common::{self, gpu, lightbench};

const SIZE: [u32; 2] = [400, 400];

/// A white material lit by the diffuse term alone: a pixel is 0 where its light is kept off.
fn white() -> Material {
    Material {
        ambient: Vec3::ZERO,
        diffuse: Vec3::ONE,
        specular: Vec3::ZERO,
        ..Material::of(Surface::Color(Srgb::WHITE))
    }
}

fn floor() -> Object {
    Object {
        shape: Shape::Plane { size: [40.0, 40.0] },
        material: white(),
        ..Object::new(ShapeKind::Plane, Vec3::ZERO, Surface::default())
    }
}

/// A sphere of radius `r` centred `h` above the floor, finely tessellated.
fn sphere(r: f32, h: f32) -> Object {
    Object {
        shape: Shape::Sphere { radius: r },
        segments: [256, 128],
        material: white(),
        ..Object::new(
            ShapeKind::Sphere,
            Vec3::new(0.0, h, 0.0),
            Surface::default(),
        )
    }
}

fn shadowing(light: Light, shadow: Shadow) -> Light {
    Light {
        ambient: Srgb::BLACK,
        diffuse: Srgb::WHITE,
        specular: Srgb::BLACK,
        shadows: true,
        shadow,
        ..light
    }
}

fn hard_4096() -> Shadow {
    Shadow {
        map_size: 4096,
        filter: ShadowFilter::Hard,
        ..Shadow::default()
    }
}

fn scene_of(objects: Vec<Object>, light: Light, eye: Vec3, target: Vec3) -> Scene {
    let mut scene = Scene {
        shading: Shading::Diffuse,
        objects,
        lights: vec![light],
        ..Scene::default()
    };
    scene.camera.eye = eye;
    scene.camera.target = target;
    scene.camera.fov_y_deg = 40.0;
    scene
}

fn render(renderer: &mut Renderer, scene: &Scene) -> RgbaImage {
    renderer
        .render_image(scene, Path::new("."), SIZE[0], SIZE[1], 1)
        .unwrap()
}

/// Where the ray meets a sphere (centre, radius) ahead of its origin: the nearer t.
fn ray_sphere(origin: DVec3, dir: DVec3, centre: DVec3, r: f64) -> Option<f64> {
    let oc = origin - centre;
    let b = oc.dot(dir);
    let c = oc.length_squared() - r * r;
    let disc = b * b - c;
    if disc < 0.0 {
        return None;
    }
    let t = -b - disc.sqrt();
    (t > 1e-9).then_some(t)
}

/// The intersection over union of the plane pixels (within `reach` of the point under the
/// sphere) the GPU left unlit and those from which a ray to the light meets the sphere (cast
/// here, analytically: not by the shadow map).
fn shadow_iou(
    image: &RgbaImage,
    scene: &Scene,
    centre: DVec3,
    r: f64,
    reach: f64,
    to_light: impl Fn(DVec3) -> (DVec3, f64),
) -> (f64, usize) {
    let (mut both, mut either, mut expected_count) = (0usize, 0usize, 0usize);
    for y in 0..SIZE[1] {
        for x in 0..SIZE[0] {
            let (origin, dir) = inspect::pixel_ray(scene, SIZE, [x as f64 + 0.5, y as f64 + 0.5]);
            if dir.y >= 0.0 {
                continue;
            }
            let t_plane = -origin.y / dir.y;
            // Where the eye sees the sphere (or near its outline) the plane is not seen.
            if ray_sphere(origin, dir, centre, r * 1.02).is_some_and(|t| t < t_plane) {
                continue;
            }
            let p = origin + dir * t_plane;
            if p.x.abs() > 19.0 || p.z.abs() > 19.0 || p.x.hypot(p.z) > reach {
                continue;
            }
            let (l, distance) = to_light(p);
            let expected = ray_sphere(p, l, centre, r).is_some_and(|t| t < distance);
            let drawn_dark = image.get_pixel(x, y).0[0] < 8;
            expected_count += usize::from(expected);
            both += usize::from(expected && drawn_dark);
            either += usize::from(expected || drawn_dark);
        }
    }
    (both as f64 / either.max(1) as f64, expected_count)
}

#[test]
fn a_directional_lights_shadow_is_the_ellipse_geometry_says() {
    let gpu = gpu();
    let mut renderer = Renderer::new(&gpu.device, &gpu.queue);
    let (r, h, theta) = (1.0f64, 3.0f64, 40f64.to_radians());
    // Travelling along +x and down, θ from the zenith: the shadow's centre lies h·tan θ along
    // +x, its semi-axes r/cos θ (along x) and r.
    let direction = Vec3::new(theta.sin() as f32, -theta.cos() as f32, 0.0);
    let light = shadowing(
        Light {
            direction,
            ..Light::new(LightKind::Directional)
        },
        hard_4096(),
    );
    let centre_x = (h * theta.tan()) as f32;
    let scene = scene_of(
        vec![floor(), sphere(r as f32, h as f32)],
        light,
        Vec3::new(centre_x, 9.0, 0.001),
        Vec3::new(centre_x, 0.0, 0.0),
    );
    let image = render(&mut renderer, &scene);
    let to_light = |_p: DVec3| (-direction.as_dvec3().normalize(), f64::INFINITY);
    let (iou, pixels) = shadow_iou(&image, &scene, DVec3::new(0.0, h, 0.0), r, 30.0, to_light);
    eprintln!("directional: IoU {iou:.4} over {pixels} shadow pixels");
    assert!(pixels > 5000, "the shadow is in view: {pixels}");
    assert!(iou >= 0.97, "IoU {iou}");
    // The ray casting is the ellipse: check it against the formula at its centre and ends.
    let ellipse = |x: f64, z: f64| {
        let a = r / theta.cos();
        ((x - h * theta.tan()) / a).powi(2) + (z / r).powi(2) <= 1.0
    };
    for (x, z, inside) in [
        (h * theta.tan(), 0.0, true),
        (h * theta.tan() + 0.98 * r / theta.cos(), 0.0, true),
        (h * theta.tan() + 1.02 * r / theta.cos(), 0.0, false),
        (h * theta.tan(), 0.98 * r, true),
        (h * theta.tan(), 1.02 * r, false),
    ] {
        assert_eq!(ellipse(x, z), inside);
        let p = DVec3::new(x, 0.0, z);
        let hit = ray_sphere(p, to_light(p).0, DVec3::new(0.0, h, 0.0), r).is_some();
        assert_eq!(hit, inside, "({x}, {z})");
    }
}

/// A point or spot light `big_h` above the floor, directly over the sphere: a disc of radius
/// H·r/√((H − h)² − r²).
fn disc_shadow(kind: LightKind) -> (f64, usize) {
    let gpu = gpu();
    let mut renderer = Renderer::new(&gpu.device, &gpu.queue);
    let (r, h, big_h) = (1.0f64, 3.0f64, 6.0f64);
    let position = Vec3::new(0.0, big_h as f32, 0.0);
    let light = shadowing(
        Light {
            position,
            direction: Vec3::NEG_Y,
            inner_deg: 45.0,
            outer_deg: 55.0,
            attenuation: [1.0, 0.0, 0.0],
            ..Light::new(kind)
        },
        hard_4096(),
    );
    let scene = scene_of(
        vec![floor(), sphere(r as f32, h as f32)],
        light,
        Vec3::new(0.0, 7.0, 7.0),
        Vec3::new(0.0, 0.0, -0.5),
    );
    let image = render(&mut renderer, &scene);
    let to_light = |p: DVec3| {
        let d = position.as_dvec3() - p;
        (d.normalize(), d.length())
    };
    // Within the spot's inner cone (45° from 6 above: a radius of 6).
    let (iou, pixels) = shadow_iou(&image, &scene, DVec3::new(0.0, h, 0.0), r, 5.5, to_light);
    // The disc the formula gives, at the floor point under the sphere's side.
    let radius = big_h * r / ((big_h - h).powi(2) - r * r).sqrt();
    for (d, inside) in [(0.98 * radius, true), (1.02 * radius, false)] {
        let p = DVec3::new(d, 0.0, 0.0);
        let hit = ray_sphere(p, to_light(p).0, DVec3::new(0.0, h, 0.0), r).is_some();
        assert_eq!(hit, inside, "{kind:?} at {d}");
    }
    (iou, pixels)
}

#[test]
fn a_point_lights_shadow_is_the_disc_geometry_says() {
    let (iou, pixels) = disc_shadow(LightKind::Point);
    eprintln!("point: IoU {iou:.4} over {pixels} shadow pixels");
    assert!(pixels > 3000 && iou >= 0.97, "IoU {iou}, {pixels} pixels");
}

#[test]
fn a_spot_lights_shadow_is_the_disc_geometry_says() {
    let (iou, pixels) = disc_shadow(LightKind::Spot);
    eprintln!("spot: IoU {iou:.4} over {pixels} shadow pixels");
    assert!(pixels > 3000 && iou >= 0.97, "IoU {iou}, {pixels} pixels");
}

/// The box's side along x: thin, as a card standing on the floor. The light crosses a solid
/// box's whole depth in front of its foot, more than any bias; across a card a bias larger
/// than its thickness lets light through, a gap at its foot.
const THICKNESS: f32 = 0.02;

fn box_on_the_floor() -> Object {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/fixtures/meshes/cube.obj"
    );
    Object {
        shape: Shape::Mesh(MeshFile {
            path: path.to_string(),
            normals: MeshNormals::Flat,
            ..MeshFile::default()
        }),
        material: white(),
        // Fitted: 2 a side, centred on its position; then thin along x.
        scale: Vec3::new(THICKNESS / 2.0, 1.0, 1.0),
        ..Object::new(
            ShapeKind::Mesh,
            Vec3::new(0.0, 1.0, 0.0),
            Surface::default(),
        )
    }
}

/// The floor with a box standing on it, lit at 50° from the zenith along +x.
fn box_scene(shadow: Shadow) -> Scene {
    let theta = 50f32.to_radians();
    let light = shadowing(
        Light {
            direction: Vec3::new(theta.sin(), -theta.cos(), 0.0),
            ..Light::new(LightKind::Directional)
        },
        shadow,
    );
    scene_of(
        vec![floor(), box_on_the_floor()],
        light,
        Vec3::new(1.0, 8.0, 0.001),
        Vec3::new(1.0, 0.0, 0.0),
    )
}

/// On the floor of `box_scene`: the share of its plainly lit pixels (lit exactly, and 3 map
/// texels around) that the GPU left dark (acne), and the widest lit gap at the box's shadowed
/// foot, in map texels across the light.
fn acne_and_gap(renderer: &mut Renderer, scene: &Scene) -> (f64, f64) {
    let image = render(renderer, scene);
    let models = renderer
        .cache()
        .meshes()
        .of_scene(scene, Path::new("."), true);
    let caster = lightbench::mesh::Caster::new(scene, &models);
    let light = &scene.lights[0];
    let view = renderer.shadow_views()[0]
        .clone()
        .expect("the light casts shadows");
    let theta = 50f64.to_radians();
    let (mut lit, mut acne, mut gap) = (0usize, 0usize, 0f64);
    let exact = |p: Vec3| lightbench::shadow::exact_visibility(&caster, light, p, Vec3::Y);
    let step = 3.0 * view.texel;
    for y in 0..SIZE[1] {
        for x in 0..SIZE[0] {
            let (origin, dir) = inspect::pixel_ray(scene, SIZE, [x as f64 + 0.5, y as f64 + 0.5]);
            let Some(hit) = caster.cast(origin, dir) else {
                continue;
            };
            if hit.object != 0 {
                continue;
            }
            let p = (origin + dir * hit.distance).as_vec3();
            let dark = image.get_pixel(x, y).0[0] < 100;
            let around = [Vec3::X, Vec3::NEG_X, Vec3::Z, Vec3::NEG_Z].map(|d| exact(p + d * step));
            if exact(p) == 1.0 && around.iter().all(|&v| v == 1.0) {
                lit += 1;
                acne += usize::from(dark);
            }
            // At the box's shadowed foot, away from its corners: lit where it is not.
            let foot = THICKNESS / 2.0;
            if exact(p) == 0.0 && !dark && p.x > foot && p.x < 0.5 && p.z.abs() < 0.8 {
                let across = (p.x - foot) as f64 * theta.cos() / view.texel as f64;
                gap = gap.max(across);
            }
        }
    }
    assert!(lit > 20_000, "the floor is in view: {lit}");
    (acne as f64 / lit as f64, gap)
}

#[test]
fn without_biases_the_floor_has_acne_and_with_the_defaults_none_nor_a_wide_gap() {
    let gpu = gpu();
    let mut renderer = Renderer::new(&gpu.device, &gpu.queue);
    let zero = Shadow {
        bias: 0.0,
        slope_bias: 0.0,
        normal_bias: 0.0,
        filter: ShadowFilter::Hard,
        ..Shadow::default()
    };
    let (acne, _) = acne_and_gap(&mut renderer, &box_scene(zero));
    eprintln!("biases 0: acne on {:.2}% of the lit floor", acne * 100.0);
    assert!(acne > 0.01, "acne {acne}");
    for filter in ShadowFilter::ALL {
        let shadow = Shadow {
            filter: *filter,
            ..Shadow::default()
        };
        let (acne, gap) = acne_and_gap(&mut renderer, &box_scene(shadow));
        eprintln!(
            "defaults, {filter:?}: acne {:.3}%, gap {gap:.2} texels",
            acne * 100.0
        );
        assert_eq!(acne, 0.0, "{filter:?}");
        // Within 2 texels with the defaults (PCF 3×3) and a hard edge; a wider filter's
        // penumbra is as wide as its taps reach (the lit side's floor is in half of them).
        let reach = filter
            .taps()
            .iter()
            .map(|t| t[0].hypot(t[1]))
            .fold(0.0, f32::max);
        let allowed = 2.0f64.max(f64::from(reach) + 0.6);
        assert!(gap <= allowed, "{filter:?}: a lit gap {gap} texels wide");
    }
    // The gap is measured: a large bias opens one.
    let loose = Shadow {
        bias: 0.005,
        ..Shadow::default()
    };
    let (_, gap) = acne_and_gap(&mut renderer, &box_scene(loose));
    eprintln!("bias 0.005: gap {gap:.2} texels");
    assert!(gap > 2.0, "{gap}");
}

/// The course's scene with its light casting shadows.
fn course_with_shadows() -> Scene {
    let mut scene = Scene::default();
    scene.lights[0].shadows = true;
    scene
}

#[test]
fn the_gpu_agrees_with_the_exact_shadow_on_the_course_scene() {
    let gpu = gpu();
    let mut renderer = Renderer::new(&gpu.device, &gpu.queue);
    let size = [320, 240];
    for (mode, light) in [
        (Shading::Phong, Light::default()),
        (Shading::Phong, Light::new(LightKind::Spot)),
        (Shading::Gouraud, Light::new(LightKind::Spot)),
    ] {
        let mut scene = course_with_shadows();
        scene.shading = mode;
        scene.lights = vec![Light {
            shadows: true,
            ..light
        }];
        let base = Path::new(".");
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
        let (mut compared, mut agree, mut shadowed) = (0usize, 0usize, 0usize);
        for y in (0..size[1]).step_by(2) {
            for x in (0..size[0]).step_by(2) {
                let surface = surfaces.get_pixel(x, y).0;
                let Some(i) = inspect::inspect(
                    &scene,
                    &models,
                    std::path::Path::new("."),
                    size,
                    [x, y],
                    Some(surface),
                ) else {
                    continue;
                };
                if i.at_edge {
                    continue;
                }
                let in_shadow = i.lights[0].shadow.expect("it casts shadows").exact < 0.5;
                let i = i.with_gpu(image.get_pixel(x, y).0);
                compared += 1;
                shadowed += usize::from(in_shadow && i.lights[0].n_dot_l > 0.0);
                agree += usize::from(i.difference.unwrap() <= 2);
            }
        }
        let share = agree as f64 / compared as f64;
        eprintln!(
            "{mode:?}, {:?} light: {:.2}% of {compared} pixels agree ({shadowed} lit side in shadow)",
            scene.lights[0].kind,
            share * 100.0
        );
        assert!(compared > 3000 && shadowed > 100, "{compared} {shadowed}");
        assert!(share >= 0.99, "{mode:?}: {share}");
    }
}

#[test]
fn the_inspector_reports_the_exact_shadow_and_the_maps_beside_it() {
    let dir = tempfile::tempdir().unwrap();
    let scene = r#"{"lights": [{"kind": "spot", "position": [0, 4, 1], "direction": [0, -1, -0.2],
        "inner_deg": 30, "outer_deg": 40, "attenuation": [1, 0, 0], "shadows": true}]}"#;
    std::fs::write(dir.path().join("spot.json"), scene).unwrap();
    // In the sphere's shadow on the floor, and in the open.
    for (pixel, exact) in [("200,230", 0.0), ("320,330", 1.0)] {
        let out = lightbench(
            &[
                "inspect",
                "--scene",
                "spot.json",
                "--size",
                "640x360",
                "--pixel",
                pixel,
            ],
            dir.path(),
        );
        common::assert_success(&out);
        let json: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
        let shadow = &json["lights"][0]["shadow"];
        assert_eq!(shadow["exact"], exact, "{pixel}: {json}");
        assert_eq!(shadow["map"], exact, "{pixel}: {json}");
        assert_eq!(json["difference"].as_u64().unwrap(), 0, "{pixel}: {json}");
    }
}

#[test]
fn tiles_draw_the_same_shadows_as_the_whole_image() {
    let dir = tempfile::tempdir().unwrap();
    let scene = r##"{"lights": [
        {"kind": "spot", "position": [0, 4, 1], "direction": [0, -1, -0.2], "inner_deg": 30,
         "outer_deg": 40, "attenuation": [1, 0, 0], "shadows": true,
         "shadow": {"filter": "poisson16"}},
        {"position": [3, 3, 3], "ambient": "#000000", "shadows": true}]}"##;
    std::fs::write(dir.path().join("s.json"), scene).unwrap();
    for (out, tile) in [("whole.png", "2048"), ("tiled.png", "64")] {
        let run = lightbench(
            &[
                "render", "--scene", "s.json", "--size", "333x211", "--tile", tile, "--out", out,
            ],
            dir.path(),
        );
        common::assert_success(&run);
    }
    let whole = image::open(dir.path().join("whole.png"))
        .unwrap()
        .to_rgba8();
    let tiled = image::open(dir.path().join("tiled.png"))
        .unwrap()
        .to_rgba8();
    let worst = whole
        .as_raw()
        .iter()
        .zip(tiled.as_raw())
        .map(|(a, b)| a.abs_diff(*b))
        .max()
        .unwrap();
    assert!(worst <= 1, "tiles differ by {worst}");
    // And the shadows are there: the spot's own share of the floor under the sphere is dark.
    let lit_only = whole.get_pixel(110, 130).0;
    assert!(lit_only[0] < 60, "{lit_only:?}");
}

#[test]
fn a_map_is_drawn_again_only_when_what_it_sees_changes() {
    let gpu = gpu();
    let mut renderer = Renderer::new(&gpu.device, &gpu.queue);
    let mut scene = Scene {
        lights: vec![Light {
            shadows: true,
            ..Light::new(LightKind::Directional)
        }],
        ..Scene::default()
    };
    let base = Path::new(".");
    let draw = |renderer: &mut Renderer, scene: &Scene| {
        renderer.render_image(scene, base, 64, 48, 1).unwrap();
        renderer.shadow_passes()
    };
    assert_eq!(
        draw(&mut renderer, &scene),
        1,
        "a directional light: one map"
    );
    // A material slider, the camera orbiting, the shading mode, the biases and the filter:
    // no map pass.
    scene.objects[1].material.shininess = 90.0;
    assert_eq!(draw(&mut renderer, &scene), 1);
    scene.camera.eye = Vec3::new(5.0, 2.0, 3.0);
    assert_eq!(draw(&mut renderer, &scene), 1);
    scene.shading = Shading::Ggx;
    scene.lights[0].shadow.bias = 0.002;
    scene.lights[0].shadow.filter = ShadowFilter::Pcf5;
    assert_eq!(draw(&mut renderer, &scene), 1);
    // The light turning, an object moving: the map again.
    scene.lights[0].direction = Vec3::new(1.0, -1.0, 0.0);
    assert_eq!(draw(&mut renderer, &scene), 2);
    scene.objects[2].position.x += 0.5;
    assert_eq!(draw(&mut renderer, &scene), 3);
    // A point light: six faces, once.
    scene.lights.push(Light {
        shadows: true,
        ..Light::new(LightKind::Point)
    });
    let before = draw(&mut renderer, &scene);
    assert_eq!(draw(&mut renderer, &scene), before);
    assert!(before >= 3 + 6, "{before}");
    // No light casting shadows: no pass at all.
    let mut plain = Renderer::new(&gpu.device, &gpu.queue);
    plain
        .render_image(&Scene::default(), base, 64, 48, 1)
        .unwrap();
    assert_eq!(plain.shadow_passes(), 0);
}

#[test]
fn bad_shadow_fields_are_one_clear_line() {
    let dir = tempfile::tempdir().unwrap();
    for (shadow, words) in [
        (
            r#""map_size": 1000"#,
            &["lights[0].shadow.map_size", "power of two", "1000"][..],
        ),
        (
            r#""map_size": 16384"#,
            &["lights[0].shadow.map_size", "8192"],
        ),
        (r#""bias": -0.1"#, &["lights[0].shadow.bias", "-0.1"]),
        (r#""slope_bias": -1"#, &["lights[0].shadow.slope_bias"]),
        (r#""normal_bias": -0.5"#, &["lights[0].shadow.normal_bias"]),
        (r#""filter": "soft""#, &["filter", "soft", "pcf3"]),
        (r#""blur": 2"#, &["blur"]),
    ] {
        let scene = format!(r#"{{"lights": [{{"shadows": true, "shadow": {{{shadow}}}}}]}}"#);
        std::fs::write(dir.path().join("bad.json"), &scene).unwrap();
        let out = lightbench(
            &["render", "--scene", "bad.json", "--out", "x.png"],
            dir.path(),
        );
        common::assert_error(&out, words);
        assert!(!dir.path().join("x.png").exists());
    }
    // Eight point lights at 8192 would take 12 GiB: refused with the sum.
    let light = r#"{"shadows": true, "shadow": {"map_size": 8192}}"#;
    let scene = format!(r#"{{"lights": [{}]}}"#, [light; 8].join(","));
    std::fs::write(dir.path().join("big.json"), scene).unwrap();
    let out = lightbench(
        &["render", "--scene", "big.json", "--out", "x.png"],
        dir.path(),
    );
    common::assert_error(&out, &["shadow maps", "MiB", "map_size"]);
}

#[test]
fn shadows_round_trip_and_old_scenes_have_none() {
    let mut scene = Scene::default();
    assert!(scene.lights.iter().all(|l| !l.shadows));
    let json = scene.to_json();
    assert!(!json.contains("shadow"), "{json}");
    scene.lights[0].shadows = true;
    scene.lights[0].shadow.filter = ShadowFilter::Poisson16;
    scene.lights[0].shadow.map_size = 512;
    let json = scene.to_json();
    assert_eq!(Scene::from_json(&json).unwrap(), scene);
    // Off but tuned: the tuning is kept.
    scene.lights[0].shadows = false;
    let json = scene.to_json();
    assert!(json.contains("poisson16"), "{json}");
    assert_eq!(Scene::from_json(&json).unwrap(), scene);
}

#[test]
fn the_diagnostic_view_shows_acne_without_biases_and_none_with_the_defaults() {
    let gpu = gpu();
    let mut renderer = Renderer::new(&gpu.device, &gpu.queue);
    let mut red = |shadow: Shadow| {
        let mut scene = box_scene(shadow);
        scene.shadow_diagnostic = true;
        let image = render(&mut renderer, &scene);
        image
            .pixels()
            .filter(|p| p[0] > 120 && p[1] < 40 && p[2] < 40)
            .count()
    };
    let zero = Shadow {
        bias: 0.0,
        slope_bias: 0.0,
        normal_bias: 0.0,
        ..Shadow::default()
    };
    let (acne, none) = (red(zero), red(Shadow::default()));
    eprintln!("diagnostic view: {acne} red pixels without biases, {none} with the defaults");
    assert!(acne > 5000, "{acne}");
    // The card's own edge may show a few (its faces are a texel thin).
    assert!(none < 50, "{none}");
}

#[test]
fn the_teapots_handle_shadows_its_body_as_the_exact_shadow_says() {
    let gpu = gpu();
    let mut renderer = Renderer::new(&gpu.device, &gpu.queue);
    let teapot = Object {
        material: white(),
        ..Object::new(
            ShapeKind::Teapot,
            Vec3::new(0.0, 0.0, 0.0),
            Surface::default(),
        )
    };
    // From the handle's side (−x), a little from above and in front.
    let light = shadowing(
        Light {
            direction: Vec3::new(1.0, -0.35, -0.25),
            ..Light::new(LightKind::Directional)
        },
        Shadow::default(),
    );
    let mut scene = scene_of(
        vec![teapot],
        light,
        Vec3::new(-3.5, 1.5, 3.0),
        Vec3::new(0.0, 0.3, 0.0),
    );
    scene.shading = Shading::Phong;
    let base = Path::new(".");
    let image = render(&mut renderer, &scene);
    let models = renderer.cache().meshes().of_scene(&scene, base, true);
    let (mut compared, mut agree, mut shadowed) = (0usize, 0usize, 0usize);
    for y in (0..SIZE[1]).step_by(2) {
        for x in (0..SIZE[0]).step_by(2) {
            let Some(i) = inspect::inspect(
                &scene,
                &models,
                std::path::Path::new("."),
                SIZE,
                [x, y],
                None,
            ) else {
                continue;
            };
            if i.at_edge {
                continue;
            }
            let exact = i.lights[0].shadow.expect("it casts shadows").exact;
            // The body is convex: a point facing the light in shadow is shadowed by the
            // handle, the spout or the lid's knob.
            shadowed += usize::from(exact == 0.0 && i.lights[0].n_dot_l > 0.1);
            let i = i.with_gpu(image.get_pixel(x, y).0);
            compared += 1;
            agree += usize::from(i.difference.unwrap() <= 2);
        }
    }
    let share = agree as f64 / compared as f64;
    eprintln!(
        "teapot: {:.2}% of {compared} pixels agree; {shadowed} facing the light in shadow",
        share * 100.0
    );
    assert!(shadowed > 100, "{shadowed}");
    assert!(share >= 0.99, "{share}");
}

#[test]
fn every_shadow_field_sweeps_and_a_picture_renders_again_with_its_shadows() {
    let dir = tempfile::tempdir().unwrap();
    let scene = r#"{"lights": [{"kind": "spot", "position": [0, 4, 1], "direction": [0, -1, -0.2],
        "inner_deg": 30, "outer_deg": 40, "attenuation": [1, 0, 0], "shadows": true}]}"#;
    std::fs::write(dir.path().join("s.json"), scene).unwrap();
    for vary in [
        "light.shadows=false,true",
        "light.shadow.map_size=64,2048",
        "light.shadow.filter=hard,pcf3,pcf5,poisson16",
        "light.shadow.bias=0,0.05",
        "light.shadow.slope_bias=0,20",
        "light.shadow.normal_bias=0,1",
    ] {
        let run = lightbench(
            &[
                "sweep",
                "--scene",
                "s.json",
                "--vary",
                vary,
                "--cell",
                "96x64",
                "--msaa",
                "1",
                "--out",
                "sheet.png",
            ],
            dir.path(),
        );
        assert!(
            run.status.success(),
            "{vary}: {}",
            String::from_utf8_lossy(&run.stderr)
        );
        let sheet = image::open(dir.path().join("sheet.png"))
            .unwrap()
            .to_rgba8();
        // The first two cells differ: the field changed the picture.
        let cell = |k: u32| {
            let mut pixels = Vec::new();
            for y in 20..60 {
                for x in 0..96 {
                    if let Some(p) = sheet.get_pixel_checked(k * 96 + x, y) {
                        pixels.push(p.0);
                    }
                }
            }
            pixels
        };
        assert_ne!(cell(0), cell(1), "{vary}");
    }
    // A picture carries its shadows: `render --from` draws the same pixels.
    let first = lightbench(
        &[
            "render", "--scene", "s.json", "--size", "160x120", "--out", "a.png",
        ],
        dir.path(),
    );
    assert!(first.status.success());
    let again = lightbench(&["render", "--from", "a.png", "--out", "b.png"], dir.path());
    common::assert_success(&again);
    let a = image::open(dir.path().join("a.png")).unwrap().to_rgba8();
    let b = image::open(dir.path().join("b.png")).unwrap().to_rgba8();
    assert_eq!(a, b);
}

#[test]
fn a_compare_pane_reads_the_map_with_its_own_filter_and_biases() {
    use lightbench::compare::{self, Pane};
    let mut scene = course_with_shadows();
    scene.lights[0].shadow.filter = ShadowFilter::Pcf3;
    let mut pane = Pane::default();
    pane.set(compare::SHADOW_FILTER, Some(ShadowFilter::Hard));
    pane.set(compare::SHADOW_BIAS, Some(0.002f32));
    pane.set(compare::SHADOW_SLOPE_BIAS, Some(3.0f32));
    pane.set(compare::SHADOW_NORMAL_BIAS, Some(0.1f32));
    let shown = pane.scene(&scene, None).unwrap();
    let s = shown.lights[0].shadow;
    assert_eq!(
        (s.filter, s.bias, s.slope_bias, s.normal_bias, s.map_size),
        (
            ShadowFilter::Hard,
            0.002,
            3.0,
            0.1,
            scene.lights[0].shadow.map_size
        )
    );
    assert!(pane.label(1).contains("hard"), "{}", pane.label(1));
    // The scene's own stays as it was.
    assert_eq!(scene.lights[0].shadow.filter, ShadowFilter::Pcf3);
}

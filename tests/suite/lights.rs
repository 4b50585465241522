//! Properties of the lights, on the GPU's pixels: light adds up, a directional light is a point
//! light infinitely far away, and a spot is a point light inside its inner cone and no light
//! at all (but its ambient share) outside its outer cone.

use std::path::Path;

use glam::Vec3;
use image::RgbaImage;
use lightbench::color::srgb_to_linear;
use lightbench::render::Renderer;
use lightbench::scene::{ColorSpace, Light, LightKind, Preset, Scene, Shading, Srgb};

use crate::common;

fn render(renderer: &mut Renderer, scene: &Scene) -> RgbaImage {
    renderer
        .render_image(scene, Path::new("."), 200, 120, 1)
        .unwrap()
}

/// The largest difference of two images, in 8-bit steps.
fn max_difference(a: &RgbaImage, b: &RgbaImage) -> u8 {
    a.as_raw()
        .iter()
        .zip(b.as_raw())
        .map(|(x, y)| x.abs_diff(*y))
        .max()
        .unwrap_or(0)
}

/// The course's scene with materials of several kinds, lit by `lights`.
fn scene_lit_by(lights: Vec<Light>, space: ColorSpace) -> Scene {
    let mut scene = Scene {
        lights,
        color_space: space,
        ..Scene::default()
    };
    scene.objects[1].material.apply(Preset::Chrome);
    scene.objects[2].material.diffuse = Vec3::new(0.6, 0.5, 0.4);
    scene
}

/// Two lights, each dim enough that nothing clips, alone and together.
fn lights_a_and_b() -> (Light, Light) {
    let a = Light {
        position: Vec3::new(3.0, 3.0, 4.0),
        ambient: Srgb([0x20, 0x20, 0x20]),
        diffuse: Srgb([0x90, 0x80, 0x70]),
        specular: Srgb([0x90, 0x90, 0x90]),
        attenuation: [1.0, 0.02, 0.0],
        ..Light::default()
    };
    let b = Light {
        kind: LightKind::Spot,
        position: Vec3::new(-2.0, 4.0, 2.0),
        direction: Vec3::new(0.4, -1.0, -0.5),
        inner_deg: 20.0,
        outer_deg: 40.0,
        ambient: Srgb([0x18, 0x10, 0x20]),
        diffuse: Srgb([0x60, 0x70, 0x90]),
        specular: Srgb([0x80, 0x80, 0x80]),
        ..Light::default()
    };
    (a, b)
}

/// In the linear colour space the image lit by A and B is image A plus image B, summed on the
/// decoded (linear) values. Each image is rounded to 8 bits, and one 8-bit step of sRGB is up
/// to 0.009 in linear near white, so the bound is 1/255 plus the three images' own rounding.
#[test]
fn light_adds_up_in_the_linear_colour_space() {
    let gpu = common::gpu();
    let mut renderer = Renderer::new(&gpu.device, &gpu.queue);
    let (a, b) = lights_a_and_b();
    let space = ColorSpace::Linear;
    let image_a = render(&mut renderer, &scene_lit_by(vec![a.clone()], space));
    let image_b = render(&mut renderer, &scene_lit_by(vec![b.clone()], space));
    let both = render(&mut renderer, &scene_lit_by(vec![a, b], space));
    let decode = |v: u8| srgb_to_linear(v as f32 / 255.0);
    // Half an 8-bit step of sRGB at `v`, in linear.
    let rounding = |v: u8| {
        let (lo, hi) = (v.saturating_sub(1), v.saturating_add(1));
        (decode(hi) - decode(lo)) / 4.0
    };
    let mut worst = 0.0f32;
    let mut lit = 0;
    for ((pa, pb), pab) in image_a.pixels().zip(image_b.pixels()).zip(both.pixels()) {
        for c in 0..3 {
            let (x, y, xy) = (pa.0[c], pb.0[c], pab.0[c]);
            assert!(xy < 255, "the sum clips: choose dimmer lights");
            let error = (decode(xy) - decode(x) - decode(y)).abs();
            let bound = 1.0 / 255.0 + rounding(x) + rounding(y) + rounding(xy);
            assert!(
                error <= bound,
                "A {x} + B {y} is {xy}: {error} apart in linear, at most {bound}"
            );
            worst = worst.max(error - (rounding(x) + rounding(y) + rounding(xy)));
            lit += (x > 0 && y > 0) as usize;
        }
    }
    assert!(lit > 10_000, "both lights light much of the image: {lit}");
    println!("worst excess over rounding: {worst}");
}

/// In the gamma colour space the working values are the stored ones, so the sum holds on the
/// bytes themselves: within 1 step.
#[test]
fn light_adds_up_in_the_gamma_colour_space_within_one_step() {
    let gpu = common::gpu();
    let mut renderer = Renderer::new(&gpu.device, &gpu.queue);
    let (a, b) = lights_a_and_b();
    let space = ColorSpace::Gamma;
    let image_a = render(&mut renderer, &scene_lit_by(vec![a.clone()], space));
    let image_b = render(&mut renderer, &scene_lit_by(vec![b.clone()], space));
    let both = render(&mut renderer, &scene_lit_by(vec![a, b], space));
    for ((pa, pb), pab) in image_a.pixels().zip(image_b.pixels()).zip(both.pixels()) {
        for c in 0..3 {
            let sum = pa.0[c] as i32 + pb.0[c] as i32;
            assert!(sum < 255, "the sum clips");
            assert!(
                (pab.0[c] as i32 - sum).abs() <= 1,
                "{pa:?} + {pb:?} = {pab:?}"
            );
        }
    }
}

/// A directional light is a point light 10⁴ away along −direction with no attenuation.
#[test]
fn a_directional_light_is_a_point_light_far_away() {
    let gpu = common::gpu();
    let mut renderer = Renderer::new(&gpu.device, &gpu.queue);
    let direction = Vec3::new(-1.0, -2.0, -0.5);
    for &mode in Shading::ALL {
        let directional = Light {
            direction,
            ..Light::new(LightKind::Directional)
        };
        let point = Light {
            kind: LightKind::Point,
            position: -direction.normalize() * 1e4,
            attenuation: [1.0, 0.0, 0.0],
            ..directional.clone()
        };
        let mut a = scene_lit_by(vec![directional], ColorSpace::Linear);
        let mut b = scene_lit_by(vec![point], ColorSpace::Linear);
        a.shading = mode;
        b.shading = mode;
        let difference = max_difference(&render(&mut renderer, &a), &render(&mut renderer, &b));
        assert!(difference <= 1, "{mode:?}: {difference} steps apart");
    }
}

/// Inside its inner cone a spot is the point light at its position, exactly; outside its outer
/// cone only its ambient share remains (the scene as the "ambient only" mode shows it).
#[test]
fn a_spot_is_a_point_light_inside_its_cone_and_ambient_outside() {
    let gpu = common::gpu();
    let mut renderer = Renderer::new(&gpu.device, &gpu.queue);
    let spot = Light {
        position: Vec3::new(0.0, 30.0, 0.0),
        direction: Vec3::new(0.0, -1.0, 0.0),
        // The whole floor (10 × 10, 31 below) is well inside 45°.
        inner_deg: 45.0,
        outer_deg: 60.0,
        attenuation: [1.0, 0.0, 0.0],
        ambient: Srgb([0x30, 0x30, 0x30]),
        ..Light::new(LightKind::Spot)
    };
    let point = Light {
        kind: LightKind::Point,
        ..spot.clone()
    };
    for &mode in Shading::ALL {
        let mut inside = scene_lit_by(vec![spot.clone()], ColorSpace::Linear);
        let mut as_point = scene_lit_by(vec![point.clone()], ColorSpace::Linear);
        inside.shading = mode;
        as_point.shading = mode;
        assert!(
            render(&mut renderer, &inside) == render(&mut renderer, &as_point),
            "{mode:?}: the spot differs from a point light inside its cone"
        );
    }
    // Turned up and away: everything is outside the outer cone.
    let away = Light {
        direction: Vec3::Y,
        ..spot
    };
    let mut outside = scene_lit_by(vec![away.clone()], ColorSpace::Linear);
    let mut ambient = outside.clone();
    ambient.shading = Shading::Ambient;
    for mode in [
        Shading::Phong,
        Shading::BlinnPhong,
        Shading::Gouraud,
        Shading::Flat,
    ] {
        outside.shading = mode;
        assert!(
            render(&mut renderer, &outside) == render(&mut renderer, &ambient),
            "{mode:?}: more than the ambient term outside the cone"
        );
    }
}

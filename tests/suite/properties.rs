//! Properties over random scenes: any scene that validates renders at 8x8 without panic, and
//! any scene serialises and parses back equal.

use std::path::Path;

use glam::Vec3;
use lightbench::render::Renderer;
use lightbench::scene::{
    Camera, Checker, ColorSpace, Light, LightKind, Material, NormalSource, Object, Preset, Scene,
    Shading, Shadow, ShadowFilter, ShapeKind, Srgb, Srgba, Surface, ToneMapping,
};
use proptest::prelude::*;

use crate::common;

/// Numbers, now and then with the edges that break things: zero, negatives, tiny, huge,
/// not finite. `wild` says how often: 0 never.
fn number(wild: u32) -> BoxedStrategy<f32> {
    if wild == 0 {
        return (0.05f32..20.0).boxed();
    }
    prop_oneof![
        40 => -20.0f32..20.0,
        wild => Just(0.0f32),
        wild => Just(1e-30f32),
        wild => Just(-1.0f32),
        wild => Just(1e30f32),
        wild => Just(f32::NAN),
        wild => Just(f32::INFINITY),
    ]
    .boxed()
}

fn vec3(wild: u32) -> impl Strategy<Value = Vec3> {
    (number(wild), number(wild), number(wild)).prop_map(|(x, y, z)| Vec3::new(x, y, z))
}

fn colour() -> impl Strategy<Value = Srgb> {
    any::<[u8; 3]>().prop_map(Srgb)
}

fn surface() -> impl Strategy<Value = Surface> {
    prop_oneof![
        colour().prop_map(Surface::Color),
        Just(Surface::Texture("builtin:wood".into())),
        Just(Surface::Texture("builtin:sphere".into())),
        (0u32..40, 0u32..40, colour(), colour()).prop_map(|(s, t, color, other)| {
            Surface::Checker(Checker {
                cells: [s, t],
                color,
                other,
            })
        }),
    ]
}

/// A reflectance triple, now and then outside 0..1 when `wild`.
fn reflectance(wild: u32) -> impl Strategy<Value = Vec3> {
    let k = move || {
        if wild == 0 {
            (0.0f32..=1.0).boxed()
        } else {
            prop_oneof![20 => 0.0f32..=1.0, wild => Just(1.5f32), wild => Just(-0.1f32)].boxed()
        }
    };
    (k(), k(), k()).prop_map(|(x, y, z)| Vec3::new(x, y, z))
}

fn material(wild: u32) -> impl Strategy<Value = Material> {
    (
        surface(),
        proptest::option::of(0..Preset::ALL.len()),
        reflectance(wild),
        reflectance(wild),
        reflectance(wild),
        number(wild),
    )
        .prop_map(|(surface, preset, ka, kd, ks, n)| {
            let mut m = match preset {
                Some(p) => Material::preset(Preset::ALL[p]),
                None => Material::of(Surface::default()),
            };
            m.surface = surface;
            if preset.is_none() {
                (m.ambient, m.diffuse, m.specular, m.shininess) = (ka, kd, ks, n * 10.0);
            }
            m
        })
}

/// A light of any kind with the fields its kind takes drawn at random (the others stay at
/// their defaults: the file does not write them).
fn light(wild: u32) -> impl Strategy<Value = Light> {
    (
        0..LightKind::ALL.len(),
        vec3(wild),
        vec3(wild),
        (colour(), colour(), colour()),
        (number(wild), number(wild), number(wild)),
        (number(wild), number(wild), number(wild)),
        any::<bool>(),
        "[a-z ]{0,8}",
        (
            any::<bool>(),
            4u32..=8,
            0..ShadowFilter::ALL.len(),
            number(wild),
        ),
    )
        .prop_map(
            |(
                kind,
                position,
                direction,
                (ambient, diffuse, specular),
                (kc, kl, kq),
                (inner, outer, intensity),
                on,
                name,
                (shadows, size, filter, bias),
            )| {
                let kind = LightKind::ALL[kind];
                let mut light = Light {
                    kind,
                    ambient,
                    diffuse,
                    specular,
                    on,
                    name,
                    // Often 1 (not written), else 0..20 or an edge.
                    intensity: if intensity > 10.0 {
                        1.0
                    } else {
                        intensity.abs() * 2.0
                    },
                    // Small maps: the renders stay quick. Biases often out of range.
                    shadows,
                    shadow: Shadow {
                        map_size: 1 << size,
                        filter: ShadowFilter::ALL[filter],
                        bias: bias * 0.01,
                        slope_bias: bias.abs(),
                        normal_bias: bias * 0.1,
                    },
                    ..Light::default()
                };
                if kind.has_position() {
                    light.position = position;
                    light.attenuation = [kc, kl, kq];
                }
                if kind.has_direction() {
                    light.direction = direction;
                }
                if kind.has_cone() {
                    light.inner_deg = inner * 4.0;
                    light.outer_deg = inner * 4.0 + outer * 4.0;
                }
                light
            },
        )
}

fn object(wild: u32) -> impl Strategy<Value = Object> {
    (
        0..ShapeKind::ALL.len(),
        vec3(wild),
        vec3(wild),
        vec3(wild),
        0.0f32..=1.0,
        (0u32..24, 0u32..24),
        material(wild),
        any::<bool>(),
    )
        .prop_map(
            |(kind, position, rotation_deg, scale, opacity, (s, t), material, visible)| {
                let mut object = Object::new(ShapeKind::ALL[kind], position, Surface::default());
                if let lightbench::scene::Shape::Mesh(mesh) = &mut object.shape {
                    // A real file, with each setting drawn from the same numbers.
                    mesh.path = concat!(
                        env!("CARGO_MANIFEST_DIR"),
                        "/tests/fixtures/meshes/cube.obj"
                    )
                    .into();
                    mesh.normals =
                        <lightbench::scene::MeshNormals as strum::VariantArray>::VARIANTS
                            [s as usize % 3];
                    mesh.crease_deg = t as f32 * 8.0;
                    mesh.fit = s % 2 == 0;
                    mesh.file_materials = t % 2 == 0;
                    // Values over the file's, from the same numbers (wild ones among them).
                    if mesh.file_materials && s % 3 == 0 {
                        mesh.over.shininess = Some(material.shininess);
                        mesh.over.specular = Some(material.specular);
                    }
                }
                object.material = material;
                object.rotation_deg = rotation_deg;
                object.scale = scale;
                object.opacity = opacity;
                if object.shape.mesh_file().is_none() {
                    object.segments = [s, t];
                }
                object.visible = visible;
                object
            },
        )
}

/// Random scenes; `wild` (see [`number`]) decides how many are invalid.
fn scene(wild: u32) -> impl Strategy<Value = Scene> {
    let n = || number(wild);
    (
        (vec3(wild), vec3(wild), vec3(wild), n(), n(), n()),
        proptest::collection::vec(light(wild), 0..4),
        (
            0..Shading::ALL.len(),
            any::<bool>(),
            any::<bool>(),
            any::<[u8; 4]>(),
            0..ToneMapping::ALL.len(),
            n(),
            any::<bool>(),
        ),
        proptest::collection::vec(object(wild), 0..4),
    )
        .prop_map(|(camera, lights, modes, objects)| {
            let (eye, target, up, fov_y_deg, near, far) = camera;
            let (shading, gamma, analytic, background, tone, ev, false_colour) = modes;
            Scene {
                camera: Camera {
                    eye,
                    target,
                    up,
                    fov_y_deg: fov_y_deg * 10.0,
                    near,
                    far: far * 10.0,
                },
                lights,
                shading: Shading::ALL[shading],
                color_space: if gamma {
                    ColorSpace::Gamma
                } else {
                    ColorSpace::Linear
                },
                // Often 0 (not written); -20..20 (half out of range) or an edge.
                exposure_ev: if ev > 10.0 { 0.0 } else { ev },
                tone_mapping: ToneMapping::ALL[tone],
                false_colour,
                shadow_diagnostic: false_colour && gamma,
                normals: if analytic {
                    NormalSource::Analytic
                } else {
                    NormalSource::FiniteDifference
                },
                background: Srgba(background),
                objects,
            }
        })
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 256, ..ProptestConfig::default() })]

    /// Any scene writes to JSON; a valid one reads back equal, an invalid one is an error.
    #[test]
    fn scenes_round_trip_through_json(scene in prop_oneof![scene(0), scene(1)]) {
        let json = scene.to_json();
        match scene.validate() {
            Ok(()) => prop_assert_eq!(Scene::from_json(&json).unwrap(), scene),
            Err(_) => prop_assert!(Scene::from_json(&json).is_err()),
        }
    }
}

/// Any scene that validates renders at 8x8, without a panic and without an error.
#[test]
fn every_valid_scene_renders() {
    let gpu = common::gpu();
    let renderer = std::cell::RefCell::new(Renderer::new(&gpu.device, &gpu.queue));
    let mut runner = proptest::test_runner::TestRunner::new(ProptestConfig {
        cases: 96,
        ..ProptestConfig::default()
    });
    let rendered = std::cell::Cell::new(0);
    runner
        .run(&scene(0), |scene| {
            if scene.validate().is_ok() {
                let image = renderer
                    .borrow_mut()
                    .render_image(&scene, Path::new("."), 8, 8, 4)
                    .map_err(|e| TestCaseError::fail(e.to_string()))?;
                prop_assert_eq!(image.dimensions(), (8, 8));
                rendered.set(rendered.get() + 1);
            }
            Ok(())
        })
        .unwrap();
    // Enough of the random scenes are valid for this to mean something.
    assert!(rendered.get() >= 10, "only {} valid scenes", rendered.get());
}

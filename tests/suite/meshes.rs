//! Meshes of the parametric surfaces: counts, and normals that are unit, finite and outward
//! everywhere, poles and seams included.

use glam::{DVec3, Vec3};
use lightbench::mesh::{self, Mesh, PlaneSurface, SphereSurface, Surface, TorusSurface};
use lightbench::scene::NormalSource;

const SOURCES: [NormalSource; 2] = [NormalSource::FiniteDifference, NormalSource::Analytic];

struct TestShape {
    name: &'static str,
    surface: Box<dyn Surface>,
    segments: [u32; 2],
    /// The outward direction at a point of the shape.
    outward: fn(Vec3) -> Vec3,
}

fn shapes() -> Vec<TestShape> {
    vec![
        TestShape {
            name: "plane",
            surface: Box::new(PlaneSurface { size: [10.0, 6.0] }),
            segments: [8, 4],
            outward: |_| Vec3::Y,
        },
        TestShape {
            name: "sphere",
            surface: Box::new(SphereSurface { radius: 1.5 }),
            segments: [64, 32],
            outward: |p| p,
        },
        TestShape {
            name: "coarse sphere",
            surface: Box::new(SphereSurface { radius: 1.0 }),
            segments: [3, 2],
            outward: |p| p,
        },
        TestShape {
            name: "torus",
            surface: Box::new(TorusSurface {
                major_radius: 1.0,
                minor_radius: 0.35,
            }),
            segments: [64, 32],
            outward: |p| p - Vec3::new(p.x, 0.0, p.z).normalize(),
        },
    ]
}

#[test]
fn vertex_and_index_counts() {
    for TestShape {
        name,
        surface,
        segments,
        ..
    } in shapes()
    {
        let mesh = mesh::grid(surface.as_ref(), segments, NormalSource::Analytic);
        let [ns, nt] = segments as [u32; 2];
        assert_eq!(
            mesh.vertices.len(),
            ((ns + 1) * (nt + 1)) as usize,
            "{name}"
        );
        assert_eq!(mesh.indices.len(), (6 * ns * nt) as usize, "{name}");
        assert_eq!(mesh.vertices.len(), mesh::vertex_count(segments));
        assert_eq!(mesh.indices.len(), mesh::index_count(segments));
        assert!(
            mesh.indices
                .iter()
                .all(|&i| (i as usize) < mesh.vertices.len()),
            "{name}"
        );
    }
}

#[test]
fn normals_are_unit_finite_and_outward_everywhere() {
    for TestShape {
        name,
        surface,
        segments,
        outward,
    } in shapes()
    {
        for source in SOURCES {
            let mesh = mesh::grid(surface.as_ref(), segments, source);
            for (i, v) in mesh.vertices.iter().enumerate() {
                let n = Vec3::from(v.normal);
                let at = format!("{name} {source:?} vertex {i} uv {:?}", v.uv);
                assert!(n.is_finite(), "{at}: {n}");
                assert!(
                    (n.length() - 1.0).abs() < 1e-5,
                    "{at}: length {}",
                    n.length()
                );
                let out = outward(Vec3::from(v.position)).normalize();
                // Outward, and for these shapes the exact outward normal.
                assert!(n.dot(out) > 0.9998, "{at}: {n} against outward {out}");
            }
        }
    }
}

#[test]
fn finite_differences_match_the_analytic_normal_within_a_degree() {
    let limit = 1.0f64.to_radians();
    for TestShape { name, surface, .. } in shapes() {
        // Away from the poles and seams, on a fine grid of parameters.
        for j in 1..50 {
            for i in 1..50 {
                let (s, t) = (i as f64 / 50.0, j as f64 / 50.0);
                let fd = mesh::finite_difference_normal(surface.as_ref(), s, t);
                let exact = surface.analytic_normal(s, t);
                let angle = fd.dot(exact).clamp(-1.0, 1.0).acos();
                assert!(angle < limit, "{name} at ({s}, {t}): {angle} rad");
            }
        }
    }
}

#[test]
fn poles_and_seams_get_the_true_normal() {
    let sphere = SphereSurface { radius: 2.0 };
    for s in [0.0, 0.25, 0.7, 1.0] {
        let north = mesh::finite_difference_normal(&sphere, s, 0.0);
        let south = mesh::finite_difference_normal(&sphere, s, 1.0);
        assert!(
            north.dot(DVec3::Y) > 0.999_999,
            "north pole at s = {s}: {north}"
        );
        assert!(
            south.dot(-DVec3::Y) > 0.999_999,
            "south pole at s = {s}: {south}"
        );
    }
    let torus = TorusSurface {
        major_radius: 1.0,
        minor_radius: 0.35,
    };
    for surface in [&sphere as &dyn Surface, &torus] {
        for t in [0.0, 0.3, 0.5, 1.0] {
            let start = mesh::finite_difference_normal(surface, 0.0, t);
            let end = mesh::finite_difference_normal(surface, 1.0, t);
            assert!(
                start.dot(end) > 0.999_999,
                "seam at t = {t}: {start} vs {end}"
            );
        }
    }
}

#[test]
fn the_seam_is_duplicated_with_both_texture_coordinates() {
    let mesh = mesh::grid(
        &SphereSurface { radius: 1.0 },
        [16, 8],
        NormalSource::FiniteDifference,
    );
    for j in 0..=8 {
        let first = &mesh.vertices[j * 17];
        let last = &mesh.vertices[j * 17 + 16];
        assert_eq!(first.uv[0], 0.0);
        assert_eq!(last.uv[0], 1.0);
        assert!(Vec3::from(first.position).distance(Vec3::from(last.position)) < 1e-6);
        assert!(Vec3::from(first.normal).dot(Vec3::from(last.normal)) > 0.99999);
    }
    for v in &mesh.vertices {
        assert!((0.0..=1.0).contains(&v.uv[0]) && (0.0..=1.0).contains(&v.uv[1]));
    }
}

/// Triangles face the way their normals point: counter-clockwise seen from outside.
#[test]
fn triangles_wind_counter_clockwise_from_outside() {
    for TestShape {
        name,
        surface,
        segments,
        ..
    } in shapes()
    {
        let Mesh { vertices, indices } =
            mesh::grid(surface.as_ref(), segments, NormalSource::Analytic);
        for tri in indices.chunks_exact(3) {
            let [a, b, c] = [0, 1, 2].map(|k| &vertices[tri[k] as usize]);
            let (pa, pb, pc) = (
                Vec3::from(a.position),
                Vec3::from(b.position),
                Vec3::from(c.position),
            );
            let face = (pb - pa).cross(pc - pa);
            if face.length() < 1e-7 {
                continue; // the zero-area triangles at a pole
            }
            let normal = Vec3::from(a.normal) + Vec3::from(b.normal) + Vec3::from(c.normal);
            assert!(
                face.dot(normal) > 0.0,
                "{name}: triangle {tri:?} faces inward"
            );
        }
    }
}

// The teapot: Newell's 32 Bézier patches.

fn teapot(normals: NormalSource, segments: [u32; 2]) -> Mesh {
    let mut object = lightbench::scene::Object::new(
        lightbench::scene::ShapeKind::Teapot,
        Vec3::ZERO,
        Default::default(),
    );
    object.segments = segments;
    mesh::object_mesh(&object, normals)
}

#[test]
fn the_teapot_is_32_patches_of_its_segments() {
    let m = teapot(NormalSource::Analytic, [8, 6]);
    assert_eq!(m.vertices.len(), 32 * 9 * 7);
    assert_eq!(m.indices.len(), 32 * 6 * 8 * 6);
    assert!(m.indices.iter().all(|&i| (i as usize) < m.vertices.len()));
    // Size 1: a body of radius 1, 1.575 high, centred on the origin in y.
    let (lo, hi) = m.vertices.iter().fold(
        (Vec3::splat(f32::MAX), Vec3::splat(f32::MIN)),
        |(lo, hi), v| (lo.min(v.position.into()), hi.max(v.position.into())),
    );
    assert!(
        (hi.y - 0.7875).abs() < 1e-4 && (lo.y + 0.7875).abs() < 1e-4,
        "{lo} {hi}"
    );
    assert!(
        (hi.z - 1.0).abs() < 0.01 && (lo.z + 1.0).abs() < 0.01,
        "{lo} {hi}"
    );
    // The spout reaches further than the handle.
    assert!(hi.x > 1.6 && lo.x < -1.4 && hi.x > -lo.x, "{lo} {hi}");
}

#[test]
fn teapot_normals_are_unit_and_finite_even_where_patch_edges_collapse() {
    for normals in SOURCES {
        for segments in [[8, 8], [1, 1], [3, 2], [16, 16]] {
            let m = teapot(normals, segments);
            for v in &m.vertices {
                let n = Vec3::from(v.normal);
                assert!(
                    n.is_finite(),
                    "{normals:?} {segments:?}: {n} at {:?}",
                    v.position
                );
                assert!((n.length() - 1.0).abs() < 1e-4, "{normals:?}: |{n}|");
            }
        }
    }
    // The lid's top and the bottom's centre, where a patch edge is one point: straight up and
    // straight down, from every patch that meets there.
    let m = teapot(NormalSource::FiniteDifference, [8, 8]);
    let top = m
        .vertices
        .iter()
        .map(|v| v.position[1])
        .fold(f32::MIN, f32::max);
    let bottom = m
        .vertices
        .iter()
        .map(|v| v.position[1])
        .fold(f32::MAX, f32::min);
    for v in &m.vertices {
        let p = Vec3::from(v.position);
        let n = Vec3::from(v.normal);
        if p.x.abs() < 1e-5 && p.z.abs() < 1e-5 && (p.y - top).abs() < 1e-5 {
            assert!(n.dot(Vec3::Y) > 0.9999, "the knob's top: {n}");
        }
        if p.x.abs() < 1e-5 && p.z.abs() < 1e-5 && (p.y - bottom).abs() < 1e-5 {
            assert!(n.dot(-Vec3::Y) > 0.9999, "the bottom's centre: {n}");
        }
    }
}

#[test]
fn teapot_finite_differences_match_the_analytic_normal_within_a_degree() {
    let patches = mesh::teapot::patches(1.0);
    assert_eq!(patches.len(), 32);
    let mut worst = 0.0f64;
    for (p, patch) in patches.iter().enumerate() {
        // Away from the edges, where a patch may collapse to a point.
        for i in 1..16 {
            for j in 1..16 {
                let (s, t) = (i as f64 / 16.0, j as f64 / 16.0);
                let fd = mesh::finite_difference_normal(patch, s, t);
                let exact = patch.analytic_normal(s, t);
                let angle = fd.angle_between(exact).to_degrees();
                assert!(angle < 1.0, "patch {p} at ({s}, {t}): {angle}°");
                worst = worst.max(angle);
            }
        }
    }
    assert!(worst < 0.01, "worst {worst}°");
}

#[test]
fn teapot_normals_point_outward_for_almost_every_vertex() {
    // Outward: away from the body's axis (y). The exceptions are where the surface faces the
    // axis by its shape: the rim's inner lip, the handle's and spout's inner sides.
    for normals in SOURCES {
        let m = teapot(normals, [8, 8]);
        let radial = |v: &mesh::Vertex| {
            let (p, n) = (Vec3::from(v.position), Vec3::from(v.normal));
            n.x * p.x + n.z * p.z
        };
        // Not inward: the bottom and the knob's top are flat, their normals along the axis.
        let outward = m.vertices.iter().filter(|v| radial(v) > -1e-4).count();
        let share = outward as f64 / m.vertices.len() as f64;
        // 84% here: the rim's lip, the handle and the spout are tubes, half of each facing in.
        assert!(share > 0.8, "{normals:?}: {:.1}% outward", share * 100.0);
    }
    // Patch by patch, in Newell's order: rim 0-3, body 4-11, handle 12-15, spout 16-19, lid
    // 20-27, bottom 28-31. The body faces out, the lid up and the bottom down, everywhere.
    let patches = mesh::teapot::patches(1.0);
    for (p, patch) in patches.iter().enumerate() {
        for i in 0..=8 {
            for j in 0..=8 {
                let (s, t) = (i as f64 / 8.0, j as f64 / 8.0);
                let (pos, n) = (patch.position(s, t), patch.analytic_normal(s, t));
                let radial = n.x * pos.x + n.z * pos.z;
                match p {
                    4..=11 => assert!(radial > 0.0, "body patch {p} at ({s}, {t}): {n}"),
                    // Up, or out at its edge, where it turns down onto the rim.
                    24..=27 => assert!(
                        n.y > -1e-6 && (n.y > 0.0 || radial > 0.0),
                        "lid patch {p} at ({s}, {t}): {n}"
                    ),
                    // Down, or out at its edge, where it turns up into the body.
                    28..=31 => assert!(
                        n.y < 1e-6 && (n.y < 0.0 || radial > 0.0),
                        "bottom patch {p} at ({s}, {t}): {n}"
                    ),
                    _ => {}
                }
            }
        }
    }
    // And every triangle winds counter-clockwise about its own vertices' normals.
    let m = teapot(NormalSource::Analytic, [8, 8]);
    let mut agreeing = 0;
    let triangles = m.indices.len() / 3;
    for t in m.indices.chunks_exact(3) {
        let [a, b, c] = [0, 1, 2].map(|k| Vec3::from(m.vertices[t[k] as usize].position));
        let face = (b - a).cross(c - a);
        let n: Vec3 = (0..3)
            .map(|k| Vec3::from(m.vertices[t[k] as usize].normal))
            .sum();
        if face.length() < 1e-9 || face.dot(n) > 0.0 {
            agreeing += 1;
        }
    }
    assert_eq!(
        agreeing, triangles,
        "triangles winding against their normals"
    );
}

/// The BVH's ray casts meet the triangle trying every triangle meets, at the same distance:
/// from outside and from inside, objects turned and scaled, rays that miss.
#[test]
fn the_bvh_finds_what_trying_every_triangle_finds() {
    use lightbench::scene::{Object, ShapeKind, Surface as Colour};
    let mut objects = Vec::new();
    for kind in [
        ShapeKind::Sphere,
        ShapeKind::Torus,
        ShapeKind::Teapot,
        ShapeKind::Plane,
    ] {
        let mut o = Object::new(
            kind,
            Vec3::new(0.3, -0.2, 0.1),
            Colour::Color(lightbench::scene::Srgb([200; 3])),
        );
        o.rotation_deg = Vec3::new(30.0, 50.0, -20.0);
        o.scale = Vec3::new(1.2, 0.7, 1.0);
        objects.push(o);
    }
    let (mut rays, mut hits) = (0, 0);
    for object in &objects {
        let model = mesh::Model::whole(mesh::object_mesh(object, NormalSource::Analytic));
        let world = object.world_from_object();
        for i in 0..400 {
            // Eyes on a sphere of radius 4 (and one inside), looking near the centre.
            let a = i as f32 * 0.7;
            let eye = if i % 50 == 0 {
                Vec3::new(0.3, -0.2, 0.1)
            } else {
                Vec3::new(a.cos() * 4.0, (a * 0.37).sin() * 3.0, a.sin() * 4.0)
            };
            let aim = Vec3::new((a * 1.3).sin(), (a * 0.9).cos(), (a * 2.1).sin()) * 1.3;
            let dir = (aim - eye).normalize();
            let brute = mesh::ray_hit_detail(&model.mesh, world, eye, dir);
            let bvh = model.ray_hit(
                world.as_dmat4(),
                eye.as_dvec3(),
                dir.as_dvec3(),
                mesh::Faces::Front,
            );
            match (brute, bvh) {
                (None, None) => {}
                (Some(b), Some((t, triangle, _))) => {
                    // The same triangle, or one at the same distance (an edge shared).
                    assert!(
                        triangle == b.triangle || (t as f32 - b.t).abs() < 1e-4,
                        "{:?} ray {i}: {triangle} at {t}, every triangle: {b:?}",
                        object.shape.kind()
                    );
                    assert!((t as f32 - b.t).abs() < 1e-4 * b.t.max(1.0));
                    hits += 1;
                }
                (b, v) => panic!(
                    "{:?} ray {i}: every triangle {b:?}, BVH {v:?}",
                    object.shape.kind()
                ),
            }
            rays += 1;
        }
    }
    assert!(hits > rays / 4 && hits < rays, "{hits} of {rays}");
}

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

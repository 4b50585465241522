//! Parametric surfaces as in the course: a surface is `pos(s, t)` over the unit square, sampled
//! on a grid into a vertex buffer with normals and texture coordinates.
//!
//! Normals come either from the surface's exact formula or, the course's way, by finite
//! differences: N = −(∂pos/∂s × ∂pos/∂t), normalised. Where a parametrisation degenerates (a
//! sphere's poles, where ∂pos/∂s vanishes) the vanishing tangent's direction is taken from its
//! limit, one small step inside the surface, so the normal there is the true one.

use std::sync::{Arc, Mutex};

use glam::DVec3;

use crate::scene::{NormalSource, Object, Shape, ShapeKind};

/// One vertex as the GPU reads it. Keep in sync with `VertexIn` in `shaders/scene.wgsl`.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
pub struct Vertex {
    pub position: [f32; 3],
    pub normal: [f32; 3],
    /// (s, t): s along the first parameter, t along the second, both 0..1.
    pub uv: [f32; 2],
}

const _: () = assert!(std::mem::size_of::<Vertex>() == 32);

#[derive(Clone, Debug, Default)]
pub struct Mesh {
    pub vertices: Vec<Vertex>,
    /// Triangles, counter-clockwise seen from outside (the side the normals point to).
    pub indices: Vec<u32>,
}

/// A surface `pos(s, t)`. `position` must also be defined a little beyond the unit square (the
/// natural continuation of the formula), so central differences can step over the edges.
pub trait Surface {
    fn position(&self, s: f64, t: f64) -> DVec3;
    /// The exact unit outward normal.
    fn analytic_normal(&self, s: f64, t: f64) -> DVec3;
}

use std::f64::consts::{PI, TAU};

/// A grid in the xz plane centred on the origin, normal +y; s runs along x, t along z.
pub struct PlaneSurface {
    pub size: [f64; 2],
}

/// s goes round the y axis, t from the north pole (+y, t = 0) to the south pole.
pub struct SphereSurface {
    pub radius: f64,
}

/// s goes round the y axis along the ring, t round the tube.
pub struct TorusSurface {
    pub major_radius: f64,
    pub minor_radius: f64,
}

impl Surface for PlaneSurface {
    fn position(&self, s: f64, t: f64) -> DVec3 {
        DVec3::new(self.size[0] * (s - 0.5), 0.0, self.size[1] * (t - 0.5))
    }
    fn analytic_normal(&self, _s: f64, _t: f64) -> DVec3 {
        DVec3::Y
    }
}

impl Surface for SphereSurface {
    fn position(&self, s: f64, t: f64) -> DVec3 {
        self.radius * self.analytic_normal(s, t)
    }
    fn analytic_normal(&self, s: f64, t: f64) -> DVec3 {
        let (sin_t, cos_t) = (PI * t).sin_cos();
        let (sin_s, cos_s) = (TAU * s).sin_cos();
        // −sin for z keeps −(∂s × ∂t) pointing outward.
        DVec3::new(sin_t * cos_s, cos_t, -sin_t * sin_s)
    }
}

impl Surface for TorusSurface {
    fn position(&self, s: f64, t: f64) -> DVec3 {
        let (sin_s, cos_s) = (TAU * s).sin_cos();
        let (sin_t, cos_t) = (TAU * t).sin_cos();
        let ring = self.major_radius + self.minor_radius * cos_t;
        DVec3::new(ring * cos_s, -self.minor_radius * sin_t, -ring * sin_s)
    }
    fn analytic_normal(&self, s: f64, t: f64) -> DVec3 {
        let (sin_s, cos_s) = (TAU * s).sin_cos();
        let (sin_t, cos_t) = (TAU * t).sin_cos();
        DVec3::new(cos_t * cos_s, -sin_t, -cos_t * sin_s)
    }
}

/// Step of the central differences, in parameter units.
const DIFFERENCE_STEP: f64 = 1e-5;
/// How far inside the surface a vanished tangent's direction is read.
const LIMIT_STEP: f64 = 1e-3;

/// The course's normal, −(∂pos/∂s × ∂pos/∂t), from central differences.
pub fn finite_difference_normal(surface: &dyn Surface, s: f64, t: f64) -> DVec3 {
    let h = DIFFERENCE_STEP;
    let d_ds =
        |s: f64, t: f64| (surface.position(s + h, t) - surface.position(s - h, t)) / (2.0 * h);
    let d_dt =
        |s: f64, t: f64| (surface.position(s, t + h) - surface.position(s, t - h)) / (2.0 * h);
    let (mut ds, mut dt) = (d_ds(s, t), d_dt(s, t));
    // A tangent that vanishes (a pole) has no direction here, but its direction has a limit:
    // read it one small step towards the middle of the other parameter's range.
    let scale = ds.length().max(dt.length());
    let inward = |x: f64| if x < 0.5 { LIMIT_STEP } else { -LIMIT_STEP };
    if ds.length() < 1e-6 * scale {
        ds = d_ds(s, t + inward(t));
    }
    if dt.length() < 1e-6 * scale {
        dt = d_dt(s + inward(s), t);
    }
    (-ds.cross(dt)).normalize()
}

/// Samples `surface` on a `segments[0]` × `segments[1]` grid of quads. The seam is duplicated:
/// the first and last columns sit at the same place with s = 0 and s = 1.
pub fn grid(surface: &dyn Surface, segments: [u32; 2], normals: NormalSource) -> Mesh {
    let [ns, nt] = segments;
    let mut mesh = Mesh {
        vertices: Vec::with_capacity(vertex_count(segments)),
        indices: Vec::with_capacity(index_count(segments)),
    };
    for j in 0..=nt {
        let t = j as f64 / nt as f64;
        for i in 0..=ns {
            let s = i as f64 / ns as f64;
            let normal = match normals {
                NormalSource::Analytic => surface.analytic_normal(s, t),
                NormalSource::FiniteDifference => finite_difference_normal(surface, s, t),
            };
            mesh.vertices.push(Vertex {
                position: surface.position(s, t).as_vec3().to_array(),
                normal: normal.as_vec3().normalize().to_array(),
                uv: [s as f32, t as f32],
            });
        }
    }
    let index = |i: u32, j: u32| j * (ns + 1) + i;
    for j in 0..nt {
        for i in 0..ns {
            let (a, b, c, d) = (
                index(i, j),
                index(i + 1, j),
                index(i, j + 1),
                index(i + 1, j + 1),
            );
            // (c − a) × (b − a) ≈ ∂t × ∂s = N: counter-clockwise from outside.
            mesh.indices.extend_from_slice(&[a, c, b, b, c, d]);
        }
    }
    mesh
}

pub fn vertex_count(segments: [u32; 2]) -> usize {
    (segments[0] as usize + 1) * (segments[1] as usize + 1)
}

pub fn index_count(segments: [u32; 2]) -> usize {
    6 * segments[0] as usize * segments[1] as usize
}

/// The surface of a scene shape, in object space (before the object's transform).
pub fn surface_of(shape: &Shape) -> Box<dyn Surface> {
    match *shape {
        Shape::Plane { size } => Box::new(PlaneSurface {
            size: size.map(f64::from),
        }),
        Shape::Sphere { radius } => Box::new(SphereSurface {
            radius: radius.into(),
        }),
        Shape::Torus {
            major_radius,
            minor_radius,
        } => Box::new(TorusSurface {
            major_radius: major_radius.into(),
            minor_radius: minor_radius.into(),
        }),
    }
}

/// The mesh of a scene object, in object space.
pub fn object_mesh(object: &Object, normals: NormalSource) -> Mesh {
    grid(surface_of(&object.shape).as_ref(), object.segments, normals)
}

/// What decides an object's mesh: objects with equal keys share one, on the CPU and the GPU.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct MeshKey {
    kind: ShapeKind,
    dimensions: [u32; 2],
    segments: [u32; 2],
    normals: NormalSource,
}

impl MeshKey {
    pub fn of(object: &Object, normals: NormalSource) -> MeshKey {
        MeshKey {
            kind: object.shape.kind(),
            dimensions: object.shape.dimension_bits(),
            segments: object.segments,
            normals,
        }
    }
}

/// Meshes tessellated once and shared: the renderer uploads them, picking and the lobe's
/// pointer ray cast on them. The most recently used few are kept.
#[derive(Clone, Default)]
pub struct Meshes(Arc<Mutex<Vec<KeptMesh>>>);

type KeptMesh = (MeshKey, Arc<Mesh>);

/// How many meshes [`Meshes`] keeps: a scene's few shapes, and the ones a slider just left;
/// and at most a scene's worth of quads among them, however large each is.
const KEPT_MESHES: usize = 16;

impl Meshes {
    /// The mesh of `object`, tessellated now if it is not kept already.
    pub fn get(&self, object: &Object, normals: NormalSource) -> Arc<Mesh> {
        let key = MeshKey::of(object, normals);
        let found = {
            let mut kept = self.0.lock().unwrap_or_else(|p| p.into_inner());
            kept.iter().position(|(k, _)| *k == key).map(|i| {
                let entry = kept.remove(i);
                let mesh = entry.1.clone();
                kept.insert(0, entry);
                mesh
            })
        };
        if let Some(mesh) = found {
            return mesh;
        }
        // Tessellated outside the lock: other threads keep using the meshes they have.
        let mesh = Arc::new(object_mesh(object, normals));
        let mut kept = self.0.lock().unwrap_or_else(|p| p.into_inner());
        kept.insert(0, (key, mesh.clone()));
        kept.truncate(KEPT_MESHES);
        // The most recent first, until the quads kept reach a scene's limit.
        let mut quads = 0;
        kept.retain(|(_, m)| {
            quads += m.indices.len() as u64 / 6;
            quads <= crate::limits::MAX_SCENE_QUADS || Arc::ptr_eq(m, &mesh)
        });
        mesh
    }
}

/// Where a ray meets a front face of a mesh: the distance along the ray, the triangle, and the
/// hit's barycentric weights of the triangle's three corners.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RayHit {
    pub t: f32,
    pub triangle: usize,
    pub weights: [f32; 3],
}

/// Where a ray meets a front face of `mesh` (counter-clockwise towards the ray's origin), as
/// the distance along `dir` (a unit vector), or None. Möller–Trumbore, brute force: for picking.
pub fn ray_hit(
    mesh: &Mesh,
    world_from_object: glam::Mat4,
    origin: glam::Vec3,
    dir: glam::Vec3,
) -> Option<f32> {
    ray_hit_detail(mesh, world_from_object, origin, dir).map(|hit| hit.t)
}

/// As [`ray_hit`], with the triangle and the weights (to interpolate normals, say).
pub fn ray_hit_detail(
    mesh: &Mesh,
    world_from_object: glam::Mat4,
    origin: glam::Vec3,
    dir: glam::Vec3,
) -> Option<RayHit> {
    let positions: Vec<glam::Vec3> = mesh
        .vertices
        .iter()
        .map(|v| world_from_object.transform_point3(glam::Vec3::from(v.position)))
        .collect();
    let mut nearest: Option<RayHit> = None;
    for (triangle, tri) in mesh.indices.chunks_exact(3).enumerate() {
        let [a, b, c] = [0, 1, 2].map(|k| positions[tri[k] as usize]);
        let (e1, e2) = (b - a, c - a);
        let p = dir.cross(e2);
        let det = e1.dot(p);
        if det < 1e-12 {
            continue; // a back face, or seen edge-on
        }
        let s = origin - a;
        let u = s.dot(p) / det;
        let q = s.cross(e1);
        let v = dir.dot(q) / det;
        if u < 0.0 || v < 0.0 || u + v > 1.0 {
            continue;
        }
        let t = e2.dot(q) / det;
        if t > 0.0 && nearest.is_none_or(|n| t < n.t) {
            nearest = Some(RayHit {
                t,
                triangle,
                weights: [1.0 - u - v, u, v],
            });
        }
    }
    nearest
}

//! Parametric surfaces as in the course: a surface is `pos(s, t)` over the unit square, sampled
//! on a grid into a vertex buffer with normals and texture coordinates.
//!
//! Normals come either from the surface's exact formula or, the course's way, by finite
//! differences: N = −(∂pos/∂s × ∂pos/∂t), normalised. Where a parametrisation degenerates (a
//! sphere's poles, where ∂pos/∂s vanishes) the vanishing tangent's direction is taken from its
//! limit, one small step inside the surface, so the normal there is the true one.

//!
//! Beside them: [`teapot`] (Newell's patches), [`file`] (meshes read from OBJ and glTF files),
//! [`model`] (a mesh with its parts, ready to draw and cast rays on), [`cache`] (the meshes
//! made once and shared), [`ray`] (the one ray caster) on the [`bvh`].

pub mod bvh;
mod cache;
pub mod file;
mod model;
pub mod packed;
mod ray;
pub mod teapot;
pub mod worker;

use glam::DVec3;

use crate::scene::{NormalSource, Object, Shape};

pub use bvh::Faces;
pub use cache::{MeshKey, Meshes};
pub use file::MeshFileError;
pub use model::{FileImage, FileMaterial, Model, Part};
pub use ray::{Caster, Hit, RayHit, ray_hit_detail};

/// One vertex as the GPU reads it. Keep in sync with `VertexIn` in `shaders/scene.wgsl`.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
pub struct Vertex {
    pub position: [f32; 3],
    pub normal: [f32; 3],
    /// (s, t): s along the first parameter, t along the second, both 0..1.
    pub uv: [f32; 2],
    /// The tangent T (unit, along increasing s, perpendicular to the normal) and in w the
    /// handedness: the bitangent B = w·(N × T) points up the texture (decreasing t), as
    /// glTF's and MikkTSpace's do. Zero where there is no direction (no texture coordinates).
    pub tangent: [f32; 4],
}

const _: () = assert!(std::mem::size_of::<Vertex>() == 48);

#[derive(Clone, Debug, Default)]
pub struct Mesh {
    pub vertices: Vec<Vertex>,
    /// Triangles, counter-clockwise seen from outside (the side the normals point to).
    pub indices: Vec<u32>,
}

impl Mesh {
    /// The bytes its vertices and indices take on the GPU.
    pub fn gpu_bytes(&self) -> u64 {
        (size_of_val(self.vertices.as_slice()) + size_of_val(self.indices.as_slice())) as u64
    }
}

/// A surface `pos(s, t)`. `position` must also be defined a little beyond the unit square (the
/// natural continuation of the formula), so central differences can step over the edges.
pub trait Surface {
    fn position(&self, s: f64, t: f64) -> DVec3;
    /// The exact unit outward normal.
    fn analytic_normal(&self, s: f64, t: f64) -> DVec3;
    /// ∂pos/∂s and ∂pos/∂t, exactly (the tangent frame of analytic normals).
    fn analytic_derivatives(&self, s: f64, t: f64) -> (DVec3, DVec3);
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
    fn analytic_derivatives(&self, _s: f64, _t: f64) -> (DVec3, DVec3) {
        (self.size[0] * DVec3::X, self.size[1] * DVec3::Z)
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
    fn analytic_derivatives(&self, s: f64, t: f64) -> (DVec3, DVec3) {
        let (sin_t, cos_t) = (PI * t).sin_cos();
        let (sin_s, cos_s) = (TAU * s).sin_cos();
        let r = self.radius;
        (
            r * TAU * sin_t * DVec3::new(-sin_s, 0.0, -cos_s),
            r * PI * DVec3::new(cos_t * cos_s, -sin_t, -cos_t * sin_s),
        )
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
    fn analytic_derivatives(&self, s: f64, t: f64) -> (DVec3, DVec3) {
        let (sin_s, cos_s) = (TAU * s).sin_cos();
        let (sin_t, cos_t) = (TAU * t).sin_cos();
        let ring = self.major_radius + self.minor_radius * cos_t;
        let r = self.minor_radius;
        (
            TAU * ring * DVec3::new(-sin_s, 0.0, -cos_s),
            TAU * r * DVec3::new(-sin_t * cos_s, -cos_t, sin_t * sin_s),
        )
    }
}

/// Step of the central differences, in parameter units.
const DIFFERENCE_STEP: f64 = 1e-5;
/// How far inside the surface a vanished tangent's direction is read.
const LIMIT_STEP: f64 = 1e-3;

/// ∂pos/∂s and ∂pos/∂t of `surface` by central differences: the course's way.
fn differences(surface: &dyn Surface) -> (impl Fn(f64, f64) -> DVec3, impl Fn(f64, f64) -> DVec3) {
    let h = DIFFERENCE_STEP;
    (
        move |s: f64, t: f64| (surface.position(s + h, t) - surface.position(s - h, t)) / (2.0 * h),
        move |s: f64, t: f64| (surface.position(s, t + h) - surface.position(s, t - h)) / (2.0 * h),
    )
}

/// The course's normal, −(∂pos/∂s × ∂pos/∂t), from central differences.
pub fn finite_difference_normal(surface: &dyn Surface, s: f64, t: f64) -> DVec3 {
    let (d_ds, d_dt) = differences(surface);
    normal_from_tangents(d_ds, d_dt, s, t)
}

/// The two tangents at (s, t), each with a direction: one that vanishes there (a pole, a
/// collapsed patch edge) has none, but its direction has a limit: it is read one small step
/// towards the middle of the other parameter's range.
fn limit_tangents(
    d_ds: impl Fn(f64, f64) -> DVec3,
    d_dt: impl Fn(f64, f64) -> DVec3,
    s: f64,
    t: f64,
) -> (DVec3, DVec3) {
    let (mut ds, mut dt) = (d_ds(s, t), d_dt(s, t));
    let scale = ds.length().max(dt.length());
    let inward = |x: f64| if x < 0.5 { LIMIT_STEP } else { -LIMIT_STEP };
    if ds.length() < 1e-6 * scale {
        ds = d_ds(s, t + inward(t));
    }
    if dt.length() < 1e-6 * scale {
        dt = d_dt(s + inward(s), t);
    }
    (ds, dt)
}

/// −(∂pos/∂s × ∂pos/∂t), normalised, from the two tangents at (s, t) (their limits where
/// they vanish).
pub fn normal_from_tangents(
    d_ds: impl Fn(f64, f64) -> DVec3,
    d_dt: impl Fn(f64, f64) -> DVec3,
    s: f64,
    t: f64,
) -> DVec3 {
    let (ds, dt) = limit_tangents(d_ds, d_dt, s, t);
    (-ds.cross(dt)).normalize()
}

/// The tangent of `Vertex::tangent` at (s, t) with unit normal `n`: ∂pos/∂s made
/// perpendicular to n, and the handedness that makes w·(n × T) point along −∂pos/∂t (up the
/// texture).
pub fn tangent_from_derivatives(
    d_ds: impl Fn(f64, f64) -> DVec3,
    d_dt: impl Fn(f64, f64) -> DVec3,
    s: f64,
    t: f64,
    n: DVec3,
) -> [f32; 4] {
    let (ds, dt) = limit_tangents(d_ds, d_dt, s, t);
    let along = (ds - n * n.dot(ds)).normalize_or_zero();
    let w = if n.cross(along).dot(-dt) < 0.0 {
        -1.0
    } else {
        1.0
    };
    along.as_vec3().extend(w).to_array()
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
            // The tangent frame from the same derivatives as the normal.
            let (normal, tangent) = match normals {
                NormalSource::Analytic => {
                    let n = surface.analytic_normal(s, t);
                    let exact = |s, t| surface.analytic_derivatives(s, t);
                    let tangent = tangent_from_derivatives(
                        |s, t| exact(s, t).0,
                        |s, t| exact(s, t).1,
                        s,
                        t,
                        n,
                    );
                    (n, tangent)
                }
                NormalSource::FiniteDifference => {
                    let n = finite_difference_normal(surface, s, t);
                    let (d_ds, d_dt) = differences(surface);
                    (n, tangent_from_derivatives(d_ds, d_dt, s, t, n))
                }
            };
            mesh.vertices.push(Vertex {
                position: surface.position(s, t).as_vec3().to_array(),
                normal: normal.as_vec3().normalize().to_array(),
                uv: [s as f32, t as f32],
                tangent,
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

/// The surfaces of a parametric scene shape, in object space (before the object's
/// transform): one, or a teapot's 32 patches; none for a mesh.
pub fn surfaces_of(shape: &Shape) -> Vec<Box<dyn Surface>> {
    match shape {
        Shape::Plane { size } => vec![Box::new(PlaneSurface {
            size: size.map(f64::from),
        })],
        Shape::Sphere { radius } => vec![Box::new(SphereSurface {
            radius: (*radius).into(),
        })],
        Shape::Torus {
            major_radius,
            minor_radius,
        } => vec![Box::new(TorusSurface {
            major_radius: (*major_radius).into(),
            minor_radius: (*minor_radius).into(),
        })],
        Shape::Teapot { size } => teapot::patches((*size).into())
            .into_iter()
            .map(|patch| Box::new(patch) as Box<dyn Surface>)
            .collect(),
        Shape::Mesh(_) => Vec::new(),
    }
}

/// The mesh of a parametric scene object, in object space: its surfaces' grids one after
/// the other (empty for a mesh object, whose triangles come from its file).
pub fn object_mesh(object: &Object, normals: NormalSource) -> Mesh {
    let mut mesh = Mesh::default();
    for surface in surfaces_of(&object.shape) {
        let grid = grid(surface.as_ref(), object.segments, normals);
        let offset = mesh.vertices.len() as u32;
        mesh.vertices.extend(grid.vertices);
        mesh.indices.extend(grid.indices.iter().map(|i| i + offset));
    }
    mesh
}

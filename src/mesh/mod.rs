//! Parametric surfaces as in the course: a surface is `pos(s, t)` over the unit square, sampled
//! on a grid into a vertex buffer with normals and texture coordinates.
//!
//! Normals come either from the surface's exact formula or, the course's way, by finite
//! differences: N = −(∂pos/∂s × ∂pos/∂t), normalised. Where a parametrisation degenerates (a
//! sphere's poles, where ∂pos/∂s vanishes) the vanishing tangent's direction is taken from its
//! limit, one small step inside the surface, so the normal there is the true one.

pub mod bvh;
pub mod file;
pub mod teapot;

use std::sync::{Arc, Mutex};

use glam::DVec3;

use crate::scene::{MeshNormals, NormalSource, Object, Shape, ShapeKind};

pub use file::{FileMaterial, MeshFileError, Model, Part};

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
    normal_from_tangents(d_ds, d_dt, s, t)
}

/// −(∂pos/∂s × ∂pos/∂t), normalised, from the two tangents at (s, t). A tangent that vanishes
/// (a pole, a collapsed patch edge) has no direction there, but its direction has a limit:
/// it is read one small step towards the middle of the other parameter's range.
pub fn normal_from_tangents(
    d_ds: impl Fn(f64, f64) -> DVec3,
    d_dt: impl Fn(f64, f64) -> DVec3,
    s: f64,
    t: f64,
) -> DVec3 {
    let (mut ds, mut dt) = (d_ds(s, t), d_dt(s, t));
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

/// What decides an object's mesh: objects with equal keys share one, on the CPU and the GPU.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub struct MeshKey {
    kind: ShapeKind,
    dimensions: [u32; 2],
    segments: [u32; 2],
    normals: NormalSource,
    /// A mesh's file (resolved), its normals and whether it is fitted.
    file: Option<(std::path::PathBuf, MeshNormals, bool)>,
}

impl MeshKey {
    /// The key of `object`'s mesh, its file (if any) resolved against `base_dir`.
    pub fn of(object: &Object, normals: NormalSource, base_dir: &std::path::Path) -> MeshKey {
        match &object.shape {
            Shape::Mesh(mesh) => MeshKey {
                kind: ShapeKind::Mesh,
                dimensions: object.shape.dimension_bits(),
                // Neither decides a mesh read from a file.
                segments: [0, 0],
                normals: NormalSource::default(),
                file: Some((base_dir.join(&mesh.path), mesh.normals, mesh.fit)),
            },
            _ => MeshKey {
                kind: object.shape.kind(),
                dimensions: object.shape.dimension_bits(),
                segments: object.segments,
                normals,
                file: None,
            },
        }
    }
}

/// Meshes tessellated or read once and shared: the renderer uploads them, picking and the
/// lobe's pointer ray cast on them. The most recently used few are kept.
#[derive(Clone, Default)]
pub struct Meshes(Arc<Mutex<Kept>>);

#[derive(Default)]
struct Kept {
    /// The most recently used first.
    models: Vec<(MeshKey, Arc<Model>)>,
    /// Files that could not be read, and why: not read again each frame.
    failed: Vec<(MeshKey, MeshFileError)>,
}

/// How many meshes [`Meshes`] keeps: a scene's few shapes, and the ones a slider just left;
/// and at most a scene's worth of quads among them, however large each is.
const KEPT_MESHES: usize = 16;

impl Meshes {
    /// The model of `object` (a mesh's file resolved against `base_dir`), made now if it is
    /// not kept already. Only a mesh file can fail.
    pub fn get(
        &self,
        object: &Object,
        normals: NormalSource,
        base_dir: &std::path::Path,
    ) -> Result<Arc<Model>, MeshFileError> {
        self.get_with_progress(object, normals, base_dir, &|_| {})
    }

    /// The kept model of `object`, if it is kept: nothing is read or tessellated.
    pub fn kept(
        &self,
        object: &Object,
        normals: NormalSource,
        base_dir: &std::path::Path,
    ) -> Option<Arc<Model>> {
        let key = MeshKey::of(object, normals, base_dir);
        let kept = self.lock();
        kept.models
            .iter()
            .find(|(k, _)| *k == key)
            .map(|(_, m)| m.clone())
    }

    /// Whether drawing `object` reads no file: it is parametric, or its file's model (or why
    /// it cannot be read) is kept.
    pub fn ready(
        &self,
        object: &Object,
        normals: NormalSource,
        base_dir: &std::path::Path,
    ) -> bool {
        if object.shape.mesh_file().is_none() {
            return true;
        }
        let key = MeshKey::of(object, normals, base_dir);
        let kept = self.lock();
        kept.models.iter().any(|(k, _)| *k == key) || kept.failed.iter().any(|(k, _)| *k == key)
    }

    /// Forgets that `object`'s file could not be read, so the next use tries again.
    pub fn forget_failure(
        &self,
        object: &Object,
        normals: NormalSource,
        base_dir: &std::path::Path,
    ) {
        let key = MeshKey::of(object, normals, base_dir);
        self.lock().failed.retain(|(k, _)| *k != key);
    }

    fn lock(&self) -> std::sync::MutexGuard<'_, Kept> {
        self.0.lock().unwrap_or_else(|p| p.into_inner())
    }

    /// As [`Meshes::get`], telling `progress` how far a file being read is (0 to 1).
    pub fn get_with_progress(
        &self,
        object: &Object,
        normals: NormalSource,
        base_dir: &std::path::Path,
        progress: &dyn Fn(f32),
    ) -> Result<Arc<Model>, MeshFileError> {
        let key = MeshKey::of(object, normals, base_dir);
        {
            let mut kept = self.lock();
            if let Some(i) = kept.models.iter().position(|(k, _)| *k == key) {
                let entry = kept.models.remove(i);
                let model = entry.1.clone();
                kept.models.insert(0, entry);
                return Ok(model);
            }
            if let Some((_, e)) = kept.failed.iter().find(|(k, _)| *k == key) {
                return Err(e.clone());
            }
        }
        // Made outside the lock: other threads keep using the meshes they have.
        let made = match &object.shape {
            Shape::Mesh(mesh) => file::load(&base_dir.join(&mesh.path), mesh, progress),
            _ => Ok(Model::whole(object_mesh(object, normals))),
        };
        // A file's ray casts are ready when it is (its thread, not the first pointer move).
        if let (Ok(model), Some(_)) = (&made, object.shape.mesh_file()) {
            model.prepare_ray_casts();
        }
        let mut kept = self.lock();
        let model = match made {
            Ok(model) => Arc::new(model),
            Err(e) => {
                kept.failed.insert(0, (key, e.clone()));
                kept.failed.truncate(KEPT_MESHES);
                return Err(e);
            }
        };
        kept.models.insert(0, (key, model.clone()));
        kept.models.truncate(KEPT_MESHES);
        // The most recent first, until the triangles kept reach a scene's limit.
        let mut triangles = 0;
        kept.models.retain(|(_, m)| {
            triangles += m.triangles();
            triangles <= crate::limits::MAX_SCENE_TRIANGLES || Arc::ptr_eq(m, &model)
        });
        Ok(model)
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

/// Where a ray meets a front face of `mesh` (counter-clockwise towards the ray's origin): the
/// distance along `dir` (a unit vector), the triangle and its weights. Brute force, every
/// triangle: the reference [`Model::ray_hit`]'s BVH is checked against.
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

//! The one ray caster: where a ray from the eye meets the scene's visible objects (picking,
//! the lobe's pointer angle, the pixel inspector and its arrows), in f64 on each model's BVH;
//! and the brute-force cast over every triangle the BVH is checked against.

use std::sync::Arc;

use glam::{DVec3, Vec3};

use super::{Faces, Mesh, Model};
use crate::scene::Scene;

/// Where a ray meets the scene: the nearest front face of a visible object.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Hit {
    pub object: usize,
    pub triangle: usize,
    /// Barycentric weights of the triangle's corners (perspective-correct, as the rasteriser's).
    pub weights: [f64; 3],
    /// Along the ray.
    pub distance: f64,
}

/// The visible objects of a scene, for many rays: each model's BVH (made once, kept with the
/// model) in its object space.
pub struct Caster<'a> {
    pub models: &'a [Option<Arc<Model>>],
    /// By object: world_from_object, or None when hidden or not read.
    objects: Vec<Option<glam::DMat4>>,
}

impl<'a> Caster<'a> {
    pub fn new(scene: &Scene, models: &'a [Option<Arc<Model>>]) -> Caster<'a> {
        let objects = scene
            .objects
            .iter()
            .zip(models)
            .map(|(o, model)| {
                (o.visible && model.is_some()).then(|| o.world_from_object().as_dmat4())
            })
            .collect();
        Caster { models, objects }
    }

    /// The nearest front-facing (counter-clockwise) triangle on the ray (unit `dir`), in f64.
    pub fn cast(&self, origin: DVec3, dir: DVec3) -> Option<Hit> {
        self.cast_faces(origin, dir, Faces::Front)
    }

    /// Whether a face of either side lies on the ray (unit `dir`) nearer than `distance`: what
    /// keeps a light from a point (the exact shadow).
    pub fn blocked(&self, origin: DVec3, dir: DVec3, distance: f64) -> bool {
        self.cast_faces(origin, dir, Faces::Both)
            .is_some_and(|hit| hit.distance < distance)
    }

    fn cast_faces(&self, origin: DVec3, dir: DVec3, faces: Faces) -> Option<Hit> {
        self.objects
            .iter()
            .zip(self.models)
            .enumerate()
            .filter_map(|(object, (world, model))| {
                let (t, triangle, weights) =
                    model.as_ref()?.ray_hit((*world)?, origin, dir, faces)?;
                Some(Hit {
                    object,
                    triangle,
                    weights,
                    distance: t,
                })
            })
            .min_by(|a, b| a.distance.total_cmp(&b.distance))
    }

    /// Whether `point` can be seen from `eye`: no surface lies in front of it (by more than
    /// a small share of its distance, so the surface it lies on does not hide it).
    pub fn visible_from(&self, eye: Vec3, point: Vec3) -> bool {
        let (eye, point) = (eye.as_dvec3(), point.as_dvec3());
        let to = point - eye;
        let distance = to.length();
        if distance < 1e-9 {
            return true;
        }
        self.cast(eye, to / distance)
            .is_none_or(|hit| hit.distance > distance * (1.0 - 1e-3))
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

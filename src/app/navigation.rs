//! Turning pointer input into camera moves, picks and drags: orbit, pan, zoom, the ray under
//! the pointer, and where things land on screen.

use egui::{Pos2, Rect, Vec2};
use glam::{Mat4, Quat, Vec3};

use std::path::Path;
use std::sync::Arc;

use glam::DVec3;

use crate::mesh::{self, Caster, Hit, Meshes};
use crate::scene::{Camera, Light, LightKind, Scene, SpecularModel};

/// Radians of orbit per point of drag.
const ORBIT_SPEED: f32 = 0.008;

/// Orbits the eye round the target: horizontal drag turns about `up`, vertical tilts, stopping
/// short of the poles so the view never flips.
pub fn orbit(camera: &mut Camera, drag: Vec2) {
    let up = camera.up.normalize();
    let offset = camera.eye - camera.target;
    let yawed = Quat::from_axis_angle(up, -drag.x * ORBIT_SPEED) * offset;
    let right = yawed.cross(up).normalize_or_zero();
    let angle_from_up = yawed.normalize().dot(up).clamp(-1.0, 1.0).acos();
    let pitch = (drag.y * ORBIT_SPEED).clamp(
        0.05 - angle_from_up,
        std::f32::consts::PI - 0.05 - angle_from_up,
    );
    let pitched = Quat::from_axis_angle(right, -pitch) * yawed;
    camera.eye = camera.target + if pitched.is_finite() { pitched } else { yawed };
}

/// Moves eye and target together so the point under the pointer follows it.
pub fn pan(camera: &mut Camera, drag: Vec2, viewport_height_points: f32) {
    let forward = camera.target - camera.eye;
    let distance = forward.length();
    let right = forward.cross(camera.up).normalize_or_zero();
    let up = right.cross(forward).normalize_or_zero();
    let per_point = 2.0 * distance * (camera.fov_y_deg.to_radians() / 2.0).tan()
        / viewport_height_points.max(1.0);
    let shift = (-drag.x * right + drag.y * up) * per_point;
    camera.eye += shift;
    camera.target += shift;
}

/// Moves the eye towards the target (scroll up) or away, by a factor per notch.
pub fn zoom(camera: &mut Camera, scroll_points: f32) {
    let offset = camera.eye - camera.target;
    let factor = (-scroll_points * 0.002).exp();
    let distance = (offset.length() * factor).clamp(camera.near * 2.0, camera.far * 0.5);
    camera.eye = camera.target + offset.normalize() * distance;
}

fn clip_from_world(scene: &Scene, rect: Rect) -> Mat4 {
    scene.camera.clip_from_world(rect.width() / rect.height())
}

/// The ray from the eye through the point `pos` of the viewport `rect`: (origin, unit direction).
pub fn pointer_ray(scene: &Scene, rect: Rect, pos: Pos2) -> (DVec3, DVec3) {
    let ndc_x = (pos.x - rect.left()) / rect.width() * 2.0 - 1.0;
    let ndc_y = 1.0 - (pos.y - rect.top()) / rect.height() * 2.0;
    scene
        .camera
        .ray(rect.width() / rect.height(), [ndc_x, ndc_y])
}

/// Where a world point shows in the viewport, or None behind the eye.
pub fn project(scene: &Scene, rect: Rect, world: Vec3) -> Option<Pos2> {
    let clip = clip_from_world(scene, rect) * world.extend(1.0);
    if clip.w <= scene.camera.near * 0.5 {
        return None;
    }
    let ndc = clip.truncate() / clip.w;
    Some(Pos2::new(
        rect.left() + (ndc.x + 1.0) / 2.0 * rect.width(),
        rect.top() + (1.0 - ndc.y) / 2.0 * rect.height(),
    ))
}

/// Where an off-screen point lies, seen from the viewport's centre: a unit screen direction
/// (y down), also for points behind the eye.
pub fn offscreen_direction(scene: &Scene, world: Vec3) -> Option<Vec2> {
    let view = scene.camera.view_from_world().transform_point3(world);
    let dir = Vec2::new(view.x, -view.y);
    (dir.length() > 1e-6).then(|| dir.normalized())
}

/// The nearest visible object under the pointer: what the one caster hits, on the meshes made
/// already or made now for a parametric shape (the UI thread reads no file).
fn hit_under(
    meshes: &Meshes,
    scene: &Scene,
    base_dir: &Path,
    rect: Rect,
    pos: Pos2,
) -> Option<(Hit, Arc<mesh::Model>, DVec3, DVec3)> {
    let (origin, dir) = pointer_ray(scene, rect, pos);
    let models = meshes.of_scene(scene, base_dir, false);
    let hit = Caster::new(scene, &models).cast(origin, dir)?;
    let model = models[hit.object].clone()?;
    Some((hit, model, origin, dir))
}

/// The visible object under the pointer, nearest first.
pub fn pick(
    meshes: &Meshes,
    scene: &Scene,
    base_dir: &Path,
    rect: Rect,
    pos: Pos2,
) -> Option<usize> {
    hit_under(meshes, scene, base_dir, rect, pos).map(|(hit, ..)| hit.object)
}

/// Where the eye is from a light's mirror direction at one surface point.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MirrorAngle {
    /// Between R and V, in degrees: the lobe plot's one axis.
    pub from_mirror_deg: f32,
    /// Between N and H, in degrees, for the N·H models (what their cosine is of).
    pub half_vector_deg: Option<f32>,
    /// Between N and L, in degrees: the incidence the lobe plot's physical view draws.
    pub incidence_deg: f32,
    /// Between N and V, in degrees, positive on the mirror's side of N (away from L), as the
    /// physical view's outgoing axis has it.
    pub outgoing_deg: f32,
    /// The object hit.
    pub object: usize,
}

/// At the surface under `pos`: how far the eye is from the mirror direction of `light` (R to
/// V, and N to H for Blinn-Phong), with the mesh's interpolated normal as the renderer uses
/// it. None where no object is, or the surface faces away from the light.
pub fn mirror_angle(
    meshes: &Meshes,
    scene: &Scene,
    base_dir: &Path,
    light: &Light,
    rect: Rect,
    pos: Pos2,
) -> Option<MirrorAngle> {
    let (hit, model, origin, dir) = hit_under(meshes, scene, base_dir, rect, pos)?;
    let (object, index) = (&scene.objects[hit.object], hit.object);
    let mesh = &model.mesh;
    let corners = &mesh.indices[hit.triangle * 3..hit.triangle * 3 + 3];
    let normal: Vec3 = corners
        .iter()
        .zip(hit.weights)
        .map(|(&i, w)| Vec3::from(mesh.vertices[i as usize].normal) * w as f32)
        .sum();
    let n = object
        .world_from_object()
        .inverse()
        .transpose()
        .transform_vector3(normal)
        .normalize();
    let p = (origin + dir * hit.distance).as_vec3();
    let (l, _) =
        crate::shading::incidence(&crate::shading::Source::new(light, scene.color_space), p);
    let v = (scene.camera.eye - p).normalize();
    let n_dot_l = n.dot(l);
    if n_dot_l <= 0.0 {
        return None;
    }
    let degrees = |cosine: f32| cosine.clamp(-1.0, 1.0).acos().to_degrees();
    let angle = |blinn| degrees(crate::shading::mirror_cosine(n, l, v, blinn));
    let half_vector = scene
        .shading
        .specular()
        .is_some_and(SpecularModel::half_vector);
    // V's side of N: the mirror's where its part along the surface is against L's.
    let along = |d: Vec3| d - d.dot(n) * n;
    let side = if along(v).dot(along(l)) > 0.0 {
        -1.0
    } else {
        1.0
    };
    Some(MirrorAngle {
        from_mirror_deg: angle(false),
        half_vector_deg: half_vector.then(|| angle(true)),
        incidence_deg: degrees(n_dot_l),
        outgoing_deg: side * degrees(n.dot(v)),
        object: index,
    })
}

/// The point under the pointer in the plane through `through` that faces the camera.
pub fn in_facing_plane(scene: &Scene, rect: Rect, pos: Pos2, through: Vec3) -> Option<Vec3> {
    let (origin, dir) = pointer_ray(scene, rect, pos);
    let (origin, dir) = (origin.as_vec3(), dir.as_vec3());
    let normal = (scene.camera.target - scene.camera.eye).normalize();
    let denominator = dir.dot(normal);
    if denominator.abs() < 1e-6 {
        return None;
    }
    let t = (through - origin).dot(normal) / denominator;
    (t > 0.0).then(|| origin + t * dir)
}

/// The point a light's marker stands for, which a drag moves: a point or spot light's
/// position; for a directional light, the tail of its arrow, which points at the camera's
/// target from a third of the way to the eye.
pub fn light_handle(scene: &Scene, light: &Light) -> Vec3 {
    match light.kind {
        LightKind::Point | LightKind::Spot => light.position,
        LightKind::Directional => {
            let reach = (scene.camera.eye - scene.camera.target).length() / 3.0;
            scene.camera.target - light.direction.normalize_or_zero() * reach
        }
    }
}

/// Where a light's marker is drawn: in view, or at the edge pointing the way (the light out of
/// view, or behind the eye).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Marker {
    InView(Pos2),
    Edge { at: Pos2, towards: Vec2 },
}

impl Marker {
    pub fn at(self) -> Pos2 {
        match self {
            Marker::InView(at) | Marker::Edge { at, .. } => at,
        }
    }
}

/// Where the marker of the light whose handle is at `handle` shows in `rect`.
pub fn marker(scene: &Scene, rect: Rect, handle: Vec3) -> Option<Marker> {
    let inside = rect.shrink(14.0);
    match project(scene, rect, handle) {
        Some(p) if inside.contains(p) => Some(Marker::InView(p)),
        _ => {
            let towards = offscreen_direction(scene, handle)?;
            let half = inside.size() / 2.0;
            let reach =
                (half.x / towards.x.abs().max(1e-6)).min(half.y / towards.y.abs().max(1e-6));
            Some(Marker::Edge {
                at: inside.center() + towards * reach,
                towards,
            })
        }
    }
}

/// A light with its marker dragged to `pos`: a point or spot light moves in the plane through
/// it that faces the camera; one out of view comes to the plane through the camera's target,
/// under the pointer. A directional light turns, its arrow's tail following the pointer.
pub fn drag_light(scene: &Scene, rect: Rect, pos: Pos2, light: &mut Light) {
    let handle = light_handle(scene, light);
    let in_view = matches!(marker(scene, rect, handle), Some(Marker::InView(_)));
    let through = if in_view { handle } else { scene.camera.target };
    let Some(p) = in_facing_plane(scene, rect, pos, through) else {
        return;
    };
    match light.kind {
        LightKind::Point | LightKind::Spot => light.position = p,
        LightKind::Directional => {
            let direction = scene.camera.target - p;
            if direction.length() > 1e-4 {
                light.direction = direction.normalize();
            }
        }
    }
}

//! Shadows: where each shadowed light's map looks from (its layers' matrices, fitted to the
//! scene's bounds), how a point is looked up in it (the biases and the filter's taps: the CPU
//! twin of the shader's `shadow_visibility`), and the exact answer the map approximates, a ray
//! cast from the point to the light through the BVH.
//!
//! A map holds, per texel, the depth of the nearest surface seen from the light: for a
//! directional light the distance along its direction from the fitted box's near side, for
//! point and spot lights the distance from the light, each divided by the map's range, so 0 to
//! 1. A point is lit by the light where its own depth, less the biases, is at most the map's.

use glam::{DVec3, Mat4, Vec3, Vec4Swizzles};

use crate::mesh::{Caster, Model};
use crate::scene::{Light, LightKind, Scene, Shadow};

/// The nearest a point or spot light's map sees, in scene units.
pub const NEAR: f32 = 0.01;

/// The largest tan θ the slope bias takes (θ ≈ 84°): past it N·L is so small that the light
/// barely shows, and the bias would otherwise grow without end.
pub const MAX_SLOPE: f32 = 10.0;

/// The scene's bounds in the world: every visible object's box, placed. None for no objects.
pub fn scene_bounds(scene: &Scene, models: &[Option<std::sync::Arc<Model>>]) -> Option<Bounds> {
    let mut bounds: Option<Bounds> = None;
    for (object, model) in scene.objects.iter().zip(models) {
        let Some(model) = model.as_ref().filter(|_| object.visible) else {
            continue;
        };
        let Some((min, max)) = model.bounds() else {
            continue;
        };
        let world = object.world_from_object();
        for corner in (Bounds { min, max }).corners() {
            let p = world.transform_point3(corner);
            bounds = Some(match bounds {
                None => Bounds { min: p, max: p },
                Some(b) => Bounds {
                    min: b.min.min(p),
                    max: b.max.max(p),
                },
            });
        }
    }
    bounds
}

/// An axis-aligned box in the world.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Bounds {
    pub min: Vec3,
    pub max: Vec3,
}

impl Bounds {
    pub fn centre(&self) -> Vec3 {
        (self.min + self.max) * 0.5
    }

    /// Half the diagonal: the radius of a sphere around the box.
    pub fn radius(&self) -> f32 {
        ((self.max - self.min).length() * 0.5).max(1e-3)
    }

    /// Its eight corners.
    pub fn corners(&self) -> [Vec3; 8] {
        let (lo, hi) = (self.min, self.max);
        std::array::from_fn(|k| {
            Vec3::new(
                if k & 1 == 0 { lo.x } else { hi.x },
                if k & 2 == 0 { lo.y } else { hi.y },
                if k & 4 == 0 { lo.z } else { hi.z },
            )
        })
    }

    /// The farthest any corner lies from `p`.
    pub fn farthest_from(&self, p: Vec3) -> f32 {
        self.corners()
            .iter()
            .map(|c| c.distance(p))
            .fold(0.0, f32::max)
    }
}

/// Where one light's map looks from: a layer (directional, spot) or six (a point light's cube,
/// +X, −X, +Y, −Y, +Z, −Z), each with its clip_from_world, and what turns a depth into texels
/// and back.
#[derive(Clone, Debug, PartialEq)]
pub struct LightView {
    pub kind: LightKind,
    /// The light's position (point, spot); the box's near-side centre for a directional light.
    pub origin: Vec3,
    /// Unit, where the light travels (directional, spot).
    pub direction: Vec3,
    pub clip_from_world: Vec<Mat4>,
    /// What depths are divided by: the far side, in scene units.
    pub range: f32,
    /// A texel's width in the world: for a directional light, everywhere; for point and spot
    /// lights, at unit distance from the light (it grows with the distance).
    pub texel: f32,
    pub map_size: u32,
}

/// An up vector not along `forward`.
fn up_for(forward: Vec3) -> Vec3 {
    if forward.y.abs() > 0.99 {
        Vec3::Z
    } else {
        Vec3::Y
    }
}

impl LightView {
    /// The view of `light`'s map over a scene within `bounds`.
    pub fn new(light: &Light, bounds: Bounds) -> LightView {
        let size = light.shadow.map_size;
        let direction = light.direction.normalize_or(Vec3::NEG_Y);
        let perspective = |fov: f32, far: f32| {
            glam::camera::rh::proj::directx::perspective(fov, 1.0, NEAR, far.max(NEAR * 2.0))
        };
        match light.kind {
            LightKind::Directional => {
                // Fitted to a sphere around the scene, so it stays put whatever the camera
                // does, and turns without changing size.
                let (centre, r) = (bounds.centre(), bounds.radius() * 1.01);
                let origin = centre - direction * r;
                let view =
                    glam::camera::rh::view::look_to_mat4(origin, direction, up_for(direction));
                let clip =
                    glam::camera::rh::proj::directx::orthographic(-r, r, -r, r, 0.0, 2.0 * r);
                LightView {
                    kind: light.kind,
                    origin,
                    direction,
                    clip_from_world: vec![clip * view],
                    range: 2.0 * r,
                    texel: 2.0 * r / size as f32,
                    map_size: size,
                }
            }
            LightKind::Spot => {
                let fov = (2.0 * light.outer_deg).to_radians().min(3.0);
                let far = bounds.farthest_from(light.position) * 1.01;
                let view = glam::camera::rh::view::look_to_mat4(
                    light.position,
                    direction,
                    up_for(direction),
                );
                LightView {
                    kind: light.kind,
                    origin: light.position,
                    direction,
                    clip_from_world: vec![perspective(fov, far) * view],
                    range: far,
                    texel: 2.0 * (fov / 2.0).tan() / size as f32,
                    map_size: size,
                }
            }
            LightKind::Point => {
                let far = bounds.farthest_from(light.position) * 1.01;
                let faces = [
                    (Vec3::X, Vec3::NEG_Y),
                    (Vec3::NEG_X, Vec3::NEG_Y),
                    (Vec3::Y, Vec3::Z),
                    (Vec3::NEG_Y, Vec3::NEG_Z),
                    (Vec3::Z, Vec3::NEG_Y),
                    (Vec3::NEG_Z, Vec3::NEG_Y),
                ];
                let projection = perspective(std::f32::consts::FRAC_PI_2, far);
                LightView {
                    kind: light.kind,
                    origin: light.position,
                    direction,
                    clip_from_world: faces
                        .iter()
                        .map(|&(forward, up)| {
                            projection
                                * glam::camera::rh::view::look_to_mat4(light.position, forward, up)
                        })
                        .collect(),
                    range: far,
                    texel: 2.0 / size as f32,
                    map_size: size,
                }
            }
        }
    }

    /// The edges of what the map sees, in the world: a directional light's box, a spot's
    /// frustum, a point light's six faces' edges (the rays along the cube's diagonals) out to
    /// its range.
    pub fn frustum_edges(&self) -> Vec<[Vec3; 2]> {
        match self.kind {
            LightKind::Point => [-1.0f32, 1.0]
                .iter()
                .flat_map(|&x| {
                    [-1.0f32, 1.0]
                        .iter()
                        .flat_map(move |&y| [-1.0f32, 1.0].map(|z| Vec3::new(x, y, z)))
                })
                .map(|d| [self.origin, self.origin + d.normalize() * self.range])
                .collect(),
            LightKind::Directional | LightKind::Spot => {
                let world_from_clip = self.clip_from_world[0].inverse();
                let corner =
                    |x: f32, y: f32, z: f32| world_from_clip.project_point3(Vec3::new(x, y, z));
                let near = [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)]
                    .map(|(x, y)| corner(x, y, 0.0));
                let far = [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)]
                    .map(|(x, y)| corner(x, y, 1.0));
                let mut edges = Vec::with_capacity(12);
                for k in 0..4 {
                    edges.push([near[k], near[(k + 1) % 4]]);
                    edges.push([far[k], far[(k + 1) % 4]]);
                    edges.push([near[k], far[k]]);
                }
                edges
            }
        }
    }

    /// The depth the map stores for world point `p`, 0 to 1 within the map's range.
    pub fn depth(&self, p: Vec3) -> f32 {
        match self.kind {
            LightKind::Directional => (p - self.origin).dot(self.direction) / self.range,
            LightKind::Point | LightKind::Spot => p.distance(self.origin) / self.range,
        }
    }

    /// The layer (of this light's) that sees `p`: a point light's cube face by the largest
    /// component of the way from the light to `p`.
    pub fn layer_of(&self, p: Vec3) -> usize {
        match self.kind {
            LightKind::Directional | LightKind::Spot => 0,
            LightKind::Point => cube_face(p - self.origin),
        }
    }

    /// Where `p` falls in layer `layer`'s map, in texels from its top left (0 to map_size
    /// across); None outside it or behind the light.
    pub fn texel_position(&self, layer: usize, p: Vec3) -> Option<[f32; 2]> {
        let clip = self.clip_from_world[layer] * p.extend(1.0);
        if clip.w <= 0.0 {
            return None;
        }
        let ndc = clip.xy() / clip.w;
        let size = self.map_size as f32;
        let at = [(ndc.x * 0.5 + 0.5) * size, (0.5 - ndc.y * 0.5) * size];
        at.iter().all(|c| (0.0..=size).contains(c)).then_some(at)
    }

    /// How the stored depth of a plane through the point (unit normal `n`, unit `l` towards the
    /// light) changes a texel to the right and a texel down in layer `layer`, `texel` wide
    /// there: the receiver plane, for comparing each tap with the surface's own depth at it.
    /// Each at most [`MAX_SLOPE`] texels' worth.
    pub fn depth_gradient(&self, layer: usize, n: Vec3, l: Vec3, texel: f32) -> [f32; 2] {
        let m = self.clip_from_world[layer];
        let right = m.row(0).xyz().normalize_or_zero();
        let up = m.row(1).xyz().normalize_or_zero();
        // The plane's tilt, (n·R)/(n·L), and for a perspective the ray's own turn off the
        // axis, −L·R (0 for a directional light, whose L is along the axis).
        let n_dot_l = n.dot(l).max(1e-3);
        let limit = MAX_SLOPE * texel / self.range;
        let per_texel = texel / self.range;
        [
            ((n.dot(right) / n_dot_l - l.dot(right)) * per_texel).clamp(-limit, limit),
            ((l.dot(up) - n.dot(up) / n_dot_l) * per_texel).clamp(-limit, limit),
        ]
    }

    /// A texel's width in the world at `p`.
    pub fn texel_at(&self, p: Vec3) -> f32 {
        match self.kind {
            LightKind::Directional => self.texel,
            // Along the face's (or the spot's) axis: the perspective's depth.
            LightKind::Spot => self.texel * (p - self.origin).dot(self.direction).max(NEAR),
            LightKind::Point => {
                let d = p - self.origin;
                self.texel * d.abs().max_element().max(NEAR)
            }
        }
    }
}

/// The cube face looking along the largest component of `d`: 0 +X, 1 −X, 2 +Y, 3 −Y, 4 +Z,
/// 5 −Z (ties to the earlier axis, as the shader).
pub fn cube_face(d: Vec3) -> usize {
    let a = d.abs();
    if a.x >= a.y && a.x >= a.z {
        if d.x >= 0.0 { 0 } else { 1 }
    } else if a.y >= a.z {
        if d.y >= 0.0 { 2 } else { 3 }
    } else if d.z >= 0.0 {
        4
    } else {
        5
    }
}

/// What one lookup found: the share of the filter's taps that let the light through, and the
/// hard (centre) tap's depths, for the diagnostic view and the inspector.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Lookup {
    /// 0 (in shadow) to 1 (lit).
    pub visibility: f32,
    /// The point's depth at its own texel's centre (along its plane), biases not taken off,
    /// and the map's there.
    pub depth: f32,
    pub map_depth: f32,
    /// The depth the biases take off at the centre tap, and whether that tap let the light
    /// through.
    pub bias: f32,
    pub centre_lit: bool,
    /// Lit at more than the slope bias's largest angle ([`MAX_SLOPE`]): the surface's own depth
    /// across a texel passes what the biases allow, and the diagnosis says nothing of it.
    pub grazing: bool,
    /// The depth a texel's width of the surface spans toward the light (its own slope): nearer
    /// than this in front, it is the surface itself.
    pub own_slope: f32,
}

/// Looks up world point `p` (unit normal `n`) in a light's map: `map(layer, x, y)` is the
/// depth stored in texel (x, y) of the light's layer `layer`. The CPU twin of the shader's
/// `shadow_visibility`. None where the map does not reach (outside a spot's cone or past its
/// range): the point is lit.
pub fn look_up(
    view: &LightView,
    shadow: &Shadow,
    p: Vec3,
    n: Vec3,
    map: impl Fn(usize, u32, u32) -> f32,
) -> Option<Lookup> {
    let l = match view.kind {
        LightKind::Directional => -view.direction,
        LightKind::Point | LightKind::Spot => (view.origin - p).normalize_or_zero(),
    };
    let moved = p + n * shadow.normal_bias;
    let layer = view.layer_of(moved);
    let at = view.texel_position(layer, moved)?;
    let depth = view.depth(moved);
    if !(0.0..=1.0).contains(&depth) {
        return None;
    }
    let cos = n.dot(l).abs().max(1e-3);
    let tan = ((1.0 - cos * cos).max(0.0).sqrt() / cos).min(MAX_SLOPE);
    let texel = view.texel_at(moved);
    let own_slope = texel * tan / view.range;
    let gradient = view.depth_gradient(layer, n, l, texel);
    let size = view.map_size as f32;
    let reference = depth - shadow.bias - shadow.slope_bias * own_slope;
    // Each tap compares with the receiver's own plane where the tap's texel centre is (the
    // receiver-plane depth bias): a wide filter needs no wider bias.
    let tap = |dx: f32, dy: f32| {
        let x = (at[0] + dx).clamp(0.5, size - 0.5).floor();
        let y = (at[1] + dy).clamp(0.5, size - 0.5).floor();
        let plane = (x + 0.5 - at[0]) * gradient[0] + (y + 0.5 - at[1]) * gradient[1];
        let stored = map(layer, x as u32, y as u32);
        (reference + plane <= stored, stored, plane)
    };
    let taps = shadow.filter.taps();
    let lit = taps.iter().filter(|&&[dx, dy]| tap(dx, dy).0).count();
    let (centre_lit, map_depth, plane) = tap(0.0, 0.0);
    Some(Lookup {
        visibility: lit as f32 / taps.len() as f32,
        depth: depth + plane,
        map_depth,
        bias: depth - reference,
        centre_lit,
        own_slope,
        grazing: tan >= MAX_SLOPE,
    })
}

/// Whether the light reaches world point `p` (with face normal `face`, for stepping off the
/// surface) with nothing in between: the exact shadow, 0 or 1, by a ray through every
/// visible object's BVH.
pub fn exact_visibility(caster: &Caster<'_>, light: &Light, p: Vec3, face: Vec3) -> f32 {
    let (to_light, distance) = match light.kind {
        LightKind::Directional => (-light.direction.normalize_or(Vec3::NEG_Y), f64::INFINITY),
        LightKind::Point | LightKind::Spot => {
            let d = light.position - p;
            (d.normalize_or_zero(), d.length() as f64)
        }
    };
    // Off the surface a hair, to the side the light is on, so its own triangle does not
    // count.
    let side = if face.dot(to_light) >= 0.0 {
        face
    } else {
        -face
    };
    let scale = p.abs().max_element().max(1.0) as f64;
    let origin = p.as_dvec3() + side.as_dvec3() * 1e-5 * scale;
    let dir: DVec3 = to_light.as_dvec3();
    if caster.blocked(origin, dir, distance) {
        0.0
    } else {
        1.0
    }
}

/// The depth within which a surface in front is taken for the point's own (the map's
/// precision, with room).
pub const OWN_DEPTH: f32 = 1e-5;

/// How a shadow map would be classified at a point for the diagnostic view.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Diagnosis {
    Lit,
    InShadow,
    /// Shadowed by its own surface: what the biases are for.
    Acne,
    /// Something stands in front, but the biases let the light through: the lit gap at a
    /// contact.
    PeterPanning,
}

impl Lookup {
    /// The diagnostic view's reading of this lookup (the shader's `shadow_diagnosis`).
    pub fn diagnosis(&self) -> Diagnosis {
        // Nearer than a texel's width of its own slope, what stands in front is the surface
        // (said as the shader compares it: the map's depth against the nearest the surface's).
        let in_front = self.map_depth < self.depth - (self.own_slope + OWN_DEPTH);
        match (!self.centre_lit, in_front && !self.grazing) {
            (true, false) => Diagnosis::Acne,
            (true, true) => Diagnosis::InShadow,
            (false, true) => Diagnosis::PeterPanning,
            (false, false) => Diagnosis::Lit,
        }
    }
}

//! Where a new object goes: in view of the camera, on no other object, as near the camera's
//! target as that allows.

use glam::Vec3;

use super::{Object, Scene, Shape};

/// How far apart a new object's box stays from the others'.
const GAP: f32 = 0.1;
/// Rings of places tried round the target, and places on each ring.
const RINGS: usize = 12;
const PER_RING: usize = 16;

impl Object {
    /// The corners of the box round the object, in world space (its shape's box placed).
    pub fn world_corners(&self) -> [Vec3; 8] {
        let half = self.shape.half_extents();
        let world = self.world_from_object();
        std::array::from_fn(|i| {
            let corner = Vec3::new(
                if i & 1 == 0 { -half.x } else { half.x },
                if i & 2 == 0 { -half.y } else { half.y },
                if i & 4 == 0 { -half.z } else { half.z },
            );
            world.transform_point3(corner)
        })
    }

    /// The axis-aligned box round the object in world space: its least and greatest corner.
    pub fn world_bounds(&self) -> (Vec3, Vec3) {
        let corners = self.world_corners();
        corners
            .iter()
            .fold((corners[0], corners[0]), |(lo, hi), c| {
                (lo.min(*c), hi.max(*c))
            })
    }
}

/// Whether two boxes overlap by more than a sliver (a sphere resting on the floor does not).
fn overlap(a: (Vec3, Vec3), b: (Vec3, Vec3)) -> bool {
    let depth = a.1.min(b.1) - a.0.max(b.0);
    depth.min_element() > 1e-3
}

impl Scene {
    /// Where a new object of `shape` (unturned, scale 1) goes in a view of `aspect`: the
    /// nearest place to the camera's target, in the plane through it level with the ground,
    /// where its box lies in view and `GAP` away from every visible object's; the target when
    /// no place tried is free.
    pub fn free_place(&self, shape: &Shape, aspect: f32) -> Vec3 {
        let half = shape.half_extents();
        let target = self.camera.target;
        let clip_from_world = self.camera.clip_from_world(aspect);
        let others: Vec<(Vec3, Vec3)> = self
            .objects
            .iter()
            .filter(|o| o.visible)
            .map(Object::world_bounds)
            .collect();
        // A corner (or the centre alone) within the view: across, and between near and far.
        let shows = |point: Vec3| {
            let clip = clip_from_world * point.extend(1.0);
            let ndc = clip.truncate() / clip.w;
            clip.w > 0.0
                && ndc.truncate().abs().max_element() <= 0.95
                && (0.0..=1.0).contains(&ndc.z)
        };
        let wholly_in_view = |centre: Vec3| {
            (0..8).all(|i| {
                shows(
                    centre
                        + Vec3::new(
                            if i & 1 == 0 { -half.x } else { half.x },
                            if i & 2 == 0 { -half.y } else { half.y },
                            if i & 4 == 0 { -half.z } else { half.z },
                        ),
                )
            })
        };
        let free = |centre: Vec3| {
            let gap = Vec3::splat(GAP);
            let bounds = (centre - half - gap, centre + half + gap);
            others.iter().all(|other| !overlap(bounds, *other))
        };
        // Rings round the target, each ring's places nearest the middle of the view first.
        let step = half.x.max(half.z).max(0.25);
        let mut places: Vec<Vec3> = vec![target];
        for ring in 1..=RINGS {
            let radius = ring as f32 * step;
            let mut ring: Vec<Vec3> = (0..PER_RING)
                .map(|k| {
                    let angle = k as f32 * std::f32::consts::TAU / PER_RING as f32;
                    target + radius * Vec3::new(angle.cos(), 0.0, angle.sin())
                })
                .collect();
            let off_centre = |p: &Vec3| {
                let clip = clip_from_world * p.extend(1.0);
                (clip.truncate() / clip.w.max(1e-6)).truncate().length()
            };
            ring.sort_by(|a, b| off_centre(a).total_cmp(&off_centre(b)));
            places.extend(ring);
        }
        // Wholly in view where one is free; else its centre in view (a plane larger than the
        // view); else the target.
        places
            .iter()
            .find(|&&p| free(p) && wholly_in_view(p))
            .or_else(|| places.iter().find(|&&p| free(p) && shows(p)))
            .copied()
            .unwrap_or(target)
    }
}

//! A bounding volume hierarchy over a mesh's triangles, in object space: a ray meets a
//! million-triangle model in microseconds instead of tens of milliseconds, so picking, the
//! inspector's pointer readout and its arrows' visibility keep up with the pointer.

use glam::{DMat4, DVec3, Vec3};

use super::Mesh;

/// Triangles a leaf holds at most.
const LEAF: usize = 4;

#[repr(C)]
#[derive(Clone, Copy, Debug, bytemuck::Pod, bytemuck::Zeroable)]
struct Node {
    min: Vec3,
    max: Vec3,
    /// A leaf: its first triangle in `order` and how many (> 0). An inner node: the index of
    /// its second child (the first follows it) and 0.
    first: u32,
    count: u32,
}

#[derive(Clone, Debug, Default)]
pub struct Bvh {
    nodes: Vec<Node>,
    /// Triangle indices, leaves' ranges of it.
    order: Vec<u32>,
}

const _: () = assert!(std::mem::size_of::<Node>() == 32);

fn bounds(mesh: &Mesh, triangles: &[u32]) -> (Vec3, Vec3) {
    let mut min = Vec3::splat(f32::INFINITY);
    let mut max = Vec3::splat(f32::NEG_INFINITY);
    for &t in triangles {
        for k in 0..3 {
            let p = Vec3::from(mesh.vertices[mesh.indices[t as usize * 3 + k] as usize].position);
            min = min.min(p);
            max = max.max(p);
        }
    }
    (min, max)
}

impl Bvh {
    /// Its nodes' and its order's bytes, for [`Bvh::from_bytes`] (`mesh::packed`).
    pub(super) fn as_bytes(&self) -> [&[u8]; 2] {
        [
            bytemuck::cast_slice(&self.nodes),
            bytemuck::cast_slice(&self.order),
        ]
    }

    /// The BVH of `mesh` whose bytes [`Bvh::as_bytes`] gave; None where they cannot be one
    /// (a node past the nodes or the triangles).
    pub(super) fn from_bytes(nodes: &[u8], order: &[u8], mesh: &Mesh) -> Option<Bvh> {
        let size = |b: &[u8], of: usize| b.len().is_multiple_of(of).then_some(b.len() / of);
        let (count, triangles) = (size(nodes, 32)?, size(order, 4)?);
        let bvh = Bvh {
            nodes: bytemuck::pod_collect_to_vec(nodes),
            order: bytemuck::pod_collect_to_vec(order),
        };
        let fits = triangles == mesh.indices.len() / 3
            && bvh.order.iter().all(|&t| (t as usize) < triangles)
            && bvh.nodes.iter().enumerate().all(|(i, n)| match n.count {
                0 => (n.first as usize) < count && n.first as usize > i + 1,
                c => n.first as usize + c as usize <= triangles,
            });
        fits.then_some(bvh)
    }

    /// Built by splitting at the median centre along the longest side, down to leaves of 4.
    pub fn new(mesh: &Mesh) -> Bvh {
        let triangles = mesh.indices.len() / 3;
        let centres: Vec<Vec3> = (0..triangles)
            .map(|t| {
                (0..3)
                    .map(|k| Vec3::from(mesh.vertices[mesh.indices[t * 3 + k] as usize].position))
                    .sum::<Vec3>()
                    / 3.0
            })
            .collect();
        let mut bvh = Bvh {
            nodes: Vec::with_capacity(2 * triangles / LEAF + 1),
            order: (0..triangles as u32).collect(),
        };
        if triangles > 0 {
            bvh.split(mesh, &centres, 0, triangles);
        }
        bvh
    }

    fn split(&mut self, mesh: &Mesh, centres: &[Vec3], start: usize, end: usize) {
        let (min, max) = bounds(mesh, &self.order[start..end]);
        let index = self.nodes.len();
        self.nodes.push(Node {
            min,
            max,
            first: start as u32,
            count: (end - start) as u32,
        });
        if end - start <= LEAF {
            return;
        }
        let (mut lo, mut hi) = (Vec3::splat(f32::INFINITY), Vec3::splat(f32::NEG_INFINITY));
        for &t in &self.order[start..end] {
            lo = lo.min(centres[t as usize]);
            hi = hi.max(centres[t as usize]);
        }
        let extent = hi - lo;
        let axis = if extent.x >= extent.y && extent.x >= extent.z {
            0
        } else if extent.y >= extent.z {
            1
        } else {
            2
        };
        let middle = (start + end) / 2;
        self.order[start..end].select_nth_unstable_by(middle - start, |a, b| {
            centres[*a as usize][axis].total_cmp(&centres[*b as usize][axis])
        });
        self.split(mesh, centres, start, middle);
        let second = self.nodes.len();
        self.split(mesh, centres, middle, end);
        self.nodes[index].first = second as u32;
        self.nodes[index].count = 0;
    }

    /// The bounds of the mesh's triangles, in object space; None for no triangles.
    pub fn bounds(&self) -> Option<(Vec3, Vec3)> {
        self.nodes.first().map(|n| (n.min, n.max))
    }

    /// Where a ray (world space) meets a face of `mesh` placed by `world_from_object` (a front
    /// face, or either side with `faces`): the nearest, as t along `dir` (as given), the
    /// triangle and its corners' weights.
    pub fn cast(
        &self,
        mesh: &Mesh,
        world_from_object: DMat4,
        origin: DVec3,
        dir: DVec3,
        faces: Faces,
    ) -> Option<(f64, usize, [f64; 3])> {
        if self.nodes.is_empty() {
            return None;
        }
        // In object space: an affine map keeps t and the barycentric weights.
        let object_from_world = world_from_object.inverse();
        let o = object_from_world.transform_point3(origin);
        let d = object_from_world.transform_vector3(dir);
        let inv = DVec3::ONE / d;
        let mut nearest: Option<(f64, usize, [f64; 3])> = None;
        let mut stack = vec![0usize];
        while let Some(i) = stack.pop() {
            let node = &self.nodes[i];
            let limit = nearest.map_or(f64::INFINITY, |h| h.0);
            if !slab(node.min.as_dvec3(), node.max.as_dvec3(), o, inv, limit) {
                continue;
            }
            if node.count == 0 {
                stack.push(node.first as usize);
                stack.push(i + 1);
                continue;
            }
            for &t in &self.order[node.first as usize..(node.first + node.count) as usize] {
                let corner = |k: usize| {
                    let v = mesh.indices[t as usize * 3 + k] as usize;
                    Vec3::from(mesh.vertices[v].position).as_dvec3()
                };
                let (a, b, c) = (corner(0), corner(1), corner(2));
                let met = triangle(o, d, a, b, c).or_else(|| match faces {
                    Faces::Front => None,
                    // Seen from behind: the same triangle wound the other way.
                    Faces::Both => {
                        triangle(o, d, a, c, b).map(|(t, [wa, wc, wb])| (t, [wa, wb, wc]))
                    }
                });
                if let Some((distance, weights)) = met
                    && nearest.is_none_or(|n| distance < n.0)
                {
                    nearest = Some((distance, t as usize, weights));
                }
            }
        }
        nearest
    }
}

/// Which faces a ray meets: the front ones (what the eye sees: the renderer culls the
/// others), or both (what blocks light: a shadow map holds both).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Faces {
    Front,
    Both,
}

/// Whether the ray meets the box before `limit`.
fn slab(min: DVec3, max: DVec3, o: DVec3, inv: DVec3, limit: f64) -> bool {
    let a = (min - o) * inv;
    let b = (max - o) * inv;
    let near = a.min(b).max_element().max(0.0);
    let far = a.max(b).min_element().min(limit);
    // NaN (a ray along a face of the box) counts as a meeting.
    near <= far * (1.0 + 1e-9) + 1e-12 || near.is_nan() || far.is_nan()
}

/// Möller–Trumbore for a counter-clockwise triangle facing the ray: its t and weights.
fn triangle(o: DVec3, d: DVec3, a: DVec3, b: DVec3, c: DVec3) -> Option<(f64, [f64; 3])> {
    let (e1, e2) = (b - a, c - a);
    let p = d.cross(e2);
    let det = e1.dot(p);
    if det < 1e-18 {
        return None; // a back face (culled by the renderer), or seen edge-on
    }
    let s = o - a;
    let u = s.dot(p) / det;
    let q = s.cross(e1);
    let v = d.dot(q) / det;
    if u < 0.0 || v < 0.0 || u + v > 1.0 {
        return None;
    }
    let t = e2.dot(q) / det;
    (t > 0.0).then_some((t, [1.0 - u - v, u, v]))
}

//! The tangent frames of a mesh file's corners: the file's own (glTF's TANGENT) where it gives
//! them, else MikkTSpace's (the frame normal maps are baked in by Blender, Substance and
//! xNormal), with the handedness sign so mirrored texture coordinates light correctly.

use glam::{Vec3, Vec4};

use super::soup::Corner;

/// The corners of a soup, each triangle one face, as MikkTSpace reads them.
struct Faces<'a> {
    corners: &'a [Corner],
    normals: &'a [Vec3],
    tangents: Vec<Vec4>,
}

impl bevy_mikktspace::Geometry for Faces<'_> {
    fn num_faces(&self) -> usize {
        self.corners.len() / 3
    }

    fn num_vertices_of_face(&self, _face: usize) -> usize {
        3
    }

    fn position(&self, face: usize, vert: usize) -> [f32; 3] {
        self.corners[3 * face + vert].position.to_array()
    }

    fn normal(&self, face: usize, vert: usize) -> [f32; 3] {
        self.normals[3 * face + vert].to_array()
    }

    /// t runs down the picture; MikkTSpace's bitangent follows its v, which is to run up it
    /// (as OpenGL's and glTF's normal maps' green does).
    fn tex_coord(&self, face: usize, vert: usize) -> [f32; 2] {
        let uv = self.corners[3 * face + vert].uv.unwrap_or_default();
        [uv.x, 1.0 - uv.y]
    }

    fn set_tangent(
        &mut self,
        tangent: Option<bevy_mikktspace::TangentSpace>,
        face: usize,
        vert: usize,
    ) {
        if let Some(tangent) = tangent {
            self.tangents[3 * face + vert] = Vec4::from(tangent.tangent_encoded());
        }
    }
}

/// Each corner's tangent (unit xyz and the handedness w, as `mesh::Vertex::tangent`): the
/// file's where every corner has one, else MikkTSpace's over the whole soup; zero for a
/// corner of a triangle without texture coordinates.
pub(super) fn corner_tangents(corners: &[Corner], normals: &[Vec3]) -> Vec<Vec4> {
    let from_file = |c: &Corner| {
        c.tangent
            .filter(|t| t.is_finite() && t.truncate().length_squared() > 1e-12)
            .map(|t| {
                let w = if t.w < 0.0 { -1.0 } else { 1.0 };
                t.truncate().normalize().extend(w)
            })
    };
    if corners.iter().all(|c| from_file(c).is_some()) {
        return corners.iter().filter_map(from_file).collect();
    }
    let mut faces = Faces {
        corners,
        normals,
        tangents: vec![Vec4::ZERO; corners.len()],
    };
    if corners.iter().any(|c| c.uv.is_some()) {
        // The crate's error type has no variants: it cannot fail.
        let _ = bevy_mikktspace::generate_tangents(&mut faces);
    }
    let mut tangents = faces.tangents;
    for (triangle, corners) in tangents.chunks_exact_mut(3).zip(corners.chunks_exact(3)) {
        if corners.iter().any(|c| c.uv.is_none()) {
            triangle.fill(Vec4::ZERO);
        } else {
            for (t, c) in triangle.iter_mut().zip(corners) {
                *t = from_file(c).unwrap_or(*t);
            }
        }
    }
    tangents
}

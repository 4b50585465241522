//! A soup of triangles made into a model: degenerate triangles skipped, fitted if asked,
//! normals the file's or computed (smooth with a crease angle, or flat), tangents the file's or
//! MikkTSpace's, equal corners shared.

use std::collections::HashMap;

use glam::{Vec2, Vec3, Vec4};

use super::soup::{Corner, Soup};
use crate::mesh::{FileMaterial, Mesh, Model, Part, Vertex};
use crate::scene::{MeshFile, MeshNormals, Surface};

/// The box around the corners' finite positions: its least and greatest corner.
fn bounds(corners: &[Corner]) -> (Vec3, Vec3) {
    corners.iter().filter(|c| c.position.is_finite()).fold(
        (Vec3::splat(f32::INFINITY), Vec3::splat(f32::NEG_INFINITY)),
        |(lo, hi), c| (lo.min(c.position), hi.max(c.position)),
    )
}

/// Fits, skips degenerate triangles, makes the normals and shares equal corners.
pub(super) fn assemble(mut soup: Soup, options: &MeshFile) -> Result<Model, String> {
    if options.fit {
        let (min, max) = bounds(&soup.corners);
        let centre = (min + max) / 2.0;
        let scale = 2.0 / (max - min).max_element();
        for corner in &mut soup.corners {
            corner.position = (corner.position - centre) * scale;
        }
    }
    // −0 becomes +0 (x + 0 does that): equal places are equal bits, so they are shared.
    for corner in &mut soup.corners {
        corner.position += Vec3::ZERO;
    }
    // Degenerate: a corner not finite, or no area (two corners alike, or in a line), in f64 so
    // that a face's normal is never a NaN.
    let mut kept_corners = Vec::with_capacity(soup.corners.len());
    let mut kept_parts = Vec::with_capacity(soup.parts.len());
    let mut skipped = 0usize;
    for (triangle, &part) in soup.corners.chunks_exact(3).zip(&soup.parts) {
        let [a, b, c] = [0, 1, 2].map(|k| triangle[k].position.as_dvec3());
        let cross = (b - a).cross(c - a);
        let scale = (b - a).length_squared().max((c - a).length_squared());
        let area = cross.length();
        if cross.is_finite() && area > 1e-12 * scale && area > 1e-300 {
            kept_corners.extend_from_slice(triangle);
            kept_parts.push(part);
        } else {
            skipped += 1;
        }
    }
    soup.corners = kept_corners;
    soup.parts = kept_parts;
    if skipped > 0 {
        soup.warnings
            .push(format!("{skipped} degenerate triangles (no area) skipped"));
    }
    if soup.triangles() == 0 {
        return Err("it has no triangles".into());
    }

    let normals = normals(&soup, options);
    let tangents = super::tangents::corner_tangents(&soup.corners, &normals);
    let textured_without_uvs = soup
        .corners
        .chunks_exact(3)
        .zip(&soup.parts)
        .filter(|(t, part)| {
            t.iter().any(|c| c.uv.is_none())
                && matches!(
                    soup.materials.get(**part as usize),
                    Some(Some(FileMaterial {
                        surface: Some(Surface::Texture(_)),
                        ..
                    }))
                )
        })
        .count();
    if textured_without_uvs > 0 {
        soup.warnings.push(format!(
            "{textured_without_uvs} textured faces have no texture coordinates: they show the texture's first colour"
        ));
    }

    // Triangles by part, corners shared where position, normal and uv are all equal.
    let mut order: Vec<u32> = (0..soup.triangles() as u32).collect();
    order.sort_by_key(|&t| soup.parts[t as usize]);
    let mut mesh = Mesh {
        vertices: Vec::new(),
        indices: Vec::with_capacity(soup.corners.len()),
    };
    let mut shared: HashMap<[u32; 12], u32> = HashMap::with_capacity(soup.corners.len() / 2);
    let mut parts: Vec<Part> = Vec::new();
    for &t in &order {
        let part = soup.parts[t as usize];
        let start = mesh.indices.len() as u32;
        for k in 0..3 {
            let i = 3 * t as usize + k;
            let corner = soup.corners[i];
            let vertex = Vertex {
                position: corner.position.to_array(),
                normal: (normals[i] + Vec3::ZERO).to_array(),
                uv: corner.uv.unwrap_or(Vec2::ZERO).to_array(),
                tangent: (tangents[i] + Vec4::ZERO).to_array(),
            };
            let key: [u32; 12] = bytemuck::cast(vertex);
            let index = *shared.entry(key).or_insert_with(|| {
                mesh.vertices.push(vertex);
                mesh.vertices.len() as u32 - 1
            });
            mesh.indices.push(index);
        }
        let material = soup.materials.get(part as usize).cloned().flatten();
        match parts.last_mut() {
            Some(last) if last.indices.end == start && last.material == material => {
                last.indices.end += 3
            }
            _ => parts.push(Part {
                indices: start..start + 3,
                material,
            }),
        }
    }
    Ok(Model::new(mesh, parts, soup.warnings, soup.images))
}

/// A corner's normal as `options` ask: the file's (computed where it has none), smooth with
/// a crease angle, or the face's.
fn normals(soup: &Soup, options: &MeshFile) -> Vec<Vec3> {
    // In f64: a tiny or huge triangle's normal is still a unit vector.
    let faces: Vec<Vec3> = soup
        .corners
        .chunks_exact(3)
        .map(|t| {
            let [a, b, c] = [0, 1, 2].map(|k| t[k].position.as_dvec3());
            (b - a).cross(c - a).normalize().as_vec3()
        })
        .collect();
    let from_file = |i: usize| {
        let n = soup.corners[i].normal.as_dvec3();
        (n.is_finite() && n.length_squared() > 1e-24).then(|| n.normalize().as_vec3())
    };
    let mut out: Vec<Option<Vec3>> = match options.normals {
        MeshNormals::File => (0..soup.corners.len()).map(from_file).collect(),
        MeshNormals::Smooth => vec![None; soup.corners.len()],
        MeshNormals::Flat => (0..soup.corners.len())
            .map(|i| Some(faces[i / 3]))
            .collect(),
    };
    if out.iter().any(Option::is_none) {
        smooth(soup, &faces, options.crease_deg, &mut out);
    }
    out.into_iter()
        .enumerate()
        .map(|(i, n)| n.unwrap_or(faces[i / 3]))
        .collect()
}

/// Fills the missing normals: each corner averages (by the angle at the corner) the faces
/// that meet at its position within `crease_deg` of its own face.
fn smooth(soup: &Soup, faces: &[Vec3], crease_deg: f32, out: &mut [Option<Vec3>]) {
    let cos_crease = crease_deg.to_radians().cos() - 1e-6;
    let corners = &soup.corners;
    // Corners by position, runs of one place: places closer than a millionth of the model's
    // size are one (a seam written twice, with rounding between its copies).
    let (lo, hi) = bounds(corners);
    let cell = (hi - lo).max_element().max(f32::MIN_POSITIVE) * 1e-6;
    let mut by_position: Vec<([i64; 3], u32)> = corners
        .iter()
        .enumerate()
        .map(|(i, c)| {
            let p = (c.position - lo) / cell;
            (p.to_array().map(|c| c.round() as i64), i as u32)
        })
        .collect();
    by_position.sort_unstable();
    // Each corner's share of its face's normal: the face's angle at the corner.
    let weighted: Vec<Vec3> = (0..corners.len())
        .map(|i| {
            let t = i / 3 * 3;
            let [p, q, r] =
                [i, t + (i - t + 1) % 3, t + (i - t + 2) % 3].map(|k| corners[k].position);
            faces[i / 3] * (q - p).angle_between(r - p)
        })
        .collect();
    for run in by_position.chunk_by(|a, b| a.0 == b.0) {
        // A vertex shared by very many faces (a fan's centre) is averaged whole, its sum made
        // once: comparing every pair (or summing again for every corner) is quadratic in the
        // faces that meet there, and a disc of a million triangles took an hour.
        let crease = run.len() <= 256;
        let whole: Vec3 = if crease {
            Vec3::ZERO
        } else {
            run.iter().map(|&(_, j)| weighted[j as usize]).sum()
        };
        for &(_, i) in run {
            let i = i as usize;
            if out[i].is_some() {
                continue;
            }
            let own = faces[i / 3];
            let sum: Vec3 = if crease {
                run.iter()
                    .map(|&(_, j)| j as usize)
                    .filter(|&j| faces[j / 3].dot(own) >= cos_crease)
                    .map(|j| weighted[j])
                    .sum()
            } else {
                whole
            };
            out[i] = Some(if sum.length_squared() > 1e-20 {
                sum.normalize()
            } else {
                own
            });
        }
    }
}

//! OBJ files, triangulated, with their MTL materials.

use std::io::Read;
use std::path::Path;

use glam::{Vec2, Vec3};

use super::soup::{Corner, Soup, absolute, check_triangles};
use crate::limits::{MAX_MESH_FILE_BYTES, MAX_MTL_MATERIALS};
use crate::mesh::FileMaterial;
use crate::scene::{DEFAULT_BUMP_STRENGTH, Relief, Srgb, Surface, TextureSource};

/// Counts the triangles of an OBJ's faces (a face of n corners makes n − 2) without parsing
/// it, so a file over the limit is refused before its meshes are built.
fn obj_triangles(bytes: &[u8]) -> u64 {
    bytes
        .split(|&b| b == b'\n')
        .map(|line| {
            // As the parser reads a line: words split at any whitespace (a leading space or
            // tab, Unicode's too), a face where the first is `f`.
            let line = String::from_utf8_lossy(line);
            let mut words = line.split_whitespace();
            match words.next() {
                Some("f") => (words.count() as u64).saturating_sub(2),
                _ => 0,
            }
        })
        .sum()
}

/// How many materials an MTL defines: its `newmtl` lines, as the parser reads them.
fn mtl_materials(text: &[u8]) -> usize {
    text.split(|&b| b == b'\n')
        .filter(|line| String::from_utf8_lossy(line).split_whitespace().next() == Some("newmtl"))
        .count()
}

/// A reader that reports how far through its bytes it is.
struct Counting<'a> {
    bytes: &'a [u8],
    at: usize,
    reported: usize,
    progress: &'a dyn Fn(f32),
}

impl Read for Counting<'_> {
    fn read(&mut self, buf: &mut [u8]) -> std::io::Result<usize> {
        let n = buf.len().min(self.bytes.len() - self.at);
        buf[..n].copy_from_slice(&self.bytes[self.at..self.at + n]);
        self.at += n;
        if self.at - self.reported > 1 << 20 {
            self.reported = self.at;
            (self.progress)(0.05 + 0.7 * self.at as f32 / self.bytes.len().max(1) as f32);
        }
        Ok(n)
    }
}

pub(super) fn read_obj(bytes: &[u8], dir: &Path, progress: &dyn Fn(f32)) -> Result<Soup, String> {
    // Text, as far as its start shows (a character cut at the end of the start is fine).
    let start = &bytes[..bytes.len().min(4096)];
    let invalid = matches!(std::str::from_utf8(start), Err(e) if e.error_len().is_some());
    if invalid || start.contains(&0) {
        return Err("it is not an OBJ file (an OBJ is text)".into());
    }
    let triangles = obj_triangles(bytes);
    check_triangles(triangles)?;
    let options = tobj::LoadOptions {
        triangulate: true,
        single_index: true,
        ignore_points: true,
        ignore_lines: true,
    };
    let mut reader = std::io::BufReader::new(Counting {
        bytes,
        at: 0,
        reported: 0,
        progress,
    });
    // Each MTL once, however often the OBJ names it, and no more materials than the limit
    // (counted before they are parsed). The parser's loader is a `Fn`: the counts are cells.
    let read: std::cell::RefCell<std::collections::HashSet<std::path::PathBuf>> =
        Default::default();
    let defined = std::cell::Cell::new(0usize);
    let too_many_materials: std::cell::RefCell<Option<String>> = Default::default();
    // The parser says only that a file failed: which, and why, in words.
    let unread: std::cell::RefCell<Option<String>> = Default::default();
    let (models, materials) = tobj::load_obj_buf(&mut reader, &options, |mtl| {
        let file = dir.join(mtl);
        if !read.borrow_mut().insert(file.clone()) || too_many_materials.borrow().is_some() {
            return Ok((Vec::new(), Default::default()));
        }
        let text = crate::limits::read_file(&file, MAX_MESH_FILE_BYTES).map_err(|e| {
            *unread.borrow_mut() = Some(format!("{}: {e}", file.display()));
            tobj::LoadError::OpenFileFailed
        })?;
        defined.set(defined.get() + mtl_materials(&text));
        if defined.get() > MAX_MTL_MATERIALS {
            *too_many_materials.borrow_mut() = Some(format!(
                "its materials (MTL files, the last {}) define at least {} materials, more than the {MAX_MTL_MATERIALS} allowed",
                file.display(),
                defined.get()
            ));
            return Ok((Vec::new(), Default::default()));
        }
        tobj::load_mtl_buf(&mut std::io::Cursor::new(text))
    })
    .map_err(|e| format!("it is not a valid OBJ file ({e})"))?;
    if let Some(message) = too_many_materials.into_inner() {
        return Err(message);
    }

    let mut soup = Soup::default();
    let materials = match materials {
        Ok(materials) => materials,
        Err(e) => {
            let why = unread.into_inner().unwrap_or_else(|| e.to_string());
            soup.warnings.push(format!(
                "its materials (MTL) could not be read ({why}): the object's material is used"
            ));
            Vec::new()
        }
    };
    // Part 0: faces with no material; part i + 1: material i.
    soup.materials.push(None);
    for material in &materials {
        soup.materials
            .push(Some(mtl_material(material, dir, &mut soup.warnings)));
    }
    for model in &models {
        let mesh = &model.mesh;
        let part = match mesh.material_id {
            Some(id) if id < materials.len() => id as u32 + 1,
            _ => 0,
        };
        let has_normals = mesh.normals.len() == mesh.positions.len();
        let has_uvs = mesh.texcoords.len() / 2 == mesh.positions.len() / 3;
        let corner = |i: u32| -> Option<Corner> {
            let i = i as usize;
            let p = mesh.positions.get(3 * i..3 * i + 3)?;
            Some(Corner {
                position: Vec3::new(p[0], p[1], p[2]),
                normal: match has_normals {
                    true => Vec3::from_slice(&mesh.normals[3 * i..3 * i + 3]),
                    false => Vec3::ZERO,
                },
                // OBJ's v runs up the image; the texture's rows run down.
                uv: has_uvs
                    .then(|| Vec2::new(mesh.texcoords[2 * i], 1.0 - mesh.texcoords[2 * i + 1])),
                tangent: None,
            })
        };
        for triangle in mesh.indices.chunks_exact(3) {
            let corners = [0, 1, 2].map(|k| corner(triangle[k]));
            let [Some(a), Some(b), Some(c)] = corners else {
                return Err("it is damaged (a face names a vertex that is not there)".into());
            };
            soup.corners.extend([a, b, c]);
            soup.parts.push(part);
        }
    }
    Ok(soup)
}

/// An MTL material: Ka, Kd, Ks and Ns as OpenGL's, a diffuse map as the surface (its colour
/// then scaled by Kd, as MTL means it).
fn mtl_material(m: &tobj::Material, dir: &Path, warnings: &mut Vec<String>) -> FileMaterial {
    let texture = m.diffuse_texture.as_deref().and_then(|line| {
        let file = map_file(line, dir)?;
        if file.is_file() {
            Some(Surface::Texture(absolute(&file).display().to_string()))
        } else {
            warnings.push(format!(
                "material {}: its texture {} is not there; its colour is used",
                m.name,
                file.display()
            ));
            None
        }
    });
    // A value that is not a number (`Ns nan`) is the object's own instead, and said.
    let mut finite = |key: &str, v: Option<Vec3>| {
        let v = v?;
        if v.is_finite() {
            return Some(v);
        }
        warnings.push(format!(
            "material {}: {key} {v} is not a number; the object's own is used",
            m.name
        ));
        None
    };
    let ambient = finite("Ka", m.ambient.map(Vec3::from));
    let diffuse = finite("Kd", m.diffuse.map(Vec3::from));
    let specular = finite("Ks", m.specular.map(Vec3::from));
    let shininess = finite("Ns", m.shininess.map(Vec3::splat)).map(|n| n.x);
    FileMaterial {
        name: m.name.clone(),
        surface: Some(texture.unwrap_or(Surface::Color(Srgb::WHITE))),
        ambient,
        diffuse,
        specular,
        shininess,
        relief: mtl_relief(m, dir, warnings),
    }
}

/// An MTL material's relief map: `norm` is a normal map; `bump` (`map_Bump`) is a height map
/// by the standard, but Blender and others write their normal maps there: a picture that
/// looks like one (bluish, red and green about half) is taken as one. `-bm` is the strength.
fn mtl_relief(m: &tobj::Material, dir: &Path, warnings: &mut Vec<String>) -> Option<Relief> {
    let (line, said_normal) = match m.unknown_param.get("norm") {
        Some(norm) => (norm.as_str(), true),
        None => (m.normal_texture.as_deref()?, false),
    };
    let file = absolute(&map_file(line, dir)?);
    if !file.is_file() {
        warnings.push(format!(
            "material {}: its relief map {} is not there; it is drawn without",
            m.name,
            file.display()
        ));
        return None;
    }
    let words: Vec<&str> = line.split_whitespace().collect();
    let multiplier = words
        .windows(2)
        .find(|w| w[0] == "-bm")
        .and_then(|w| w[1].parse::<f32>().ok())
        .unwrap_or(1.0);
    let normal = said_normal
        || crate::assets::load_image(&TextureSource::File(file.clone()))
            .is_ok_and(|image| looks_like_normal_map(&image));
    let map = file.display().to_string();
    Some(if normal {
        Relief::normal(map).with_strength(multiplier)
    } else {
        Relief::bump(map).with_strength(multiplier * DEFAULT_BUMP_STRENGTH)
    })
}

/// The file an MTL map statement names: its last word (options such as `-s 1 1 1` or `-bm 2`
/// come before it), Windows' separators made `/`, in `dir`.
fn map_file(line: &str, dir: &Path) -> Option<std::path::PathBuf> {
    let name = line.split_whitespace().last()?;
    Some(dir.join(name.replace('\\', "/")))
}

/// Whether a picture holds normals: on average blue above 0.7, red and green within 0.1 of
/// half (a height map is grey, or any colour but that).
fn looks_like_normal_map(image: &image::DynamicImage) -> bool {
    let small = image.thumbnail(64, 64).to_rgb8();
    let count = small.pixels().len().max(1) as f32;
    let mean = small.pixels().fold([0.0f32; 3], |sum, p| {
        [0, 1, 2].map(|c| sum[c] + p.0[c] as f32 / 255.0)
    });
    let [r, g, b] = mean.map(|c| c / count);
    b > 0.7 && (r - 0.5).abs() < 0.1 && (g - 0.5).abs() < 0.1
}

//! Meshes from files: OBJ (triangulated, with its MTL materials) and glTF 2.0 (`.gltf` with
//! its buffers, `.glb`), read under the limits of [`crate::limits`] into one [`Model`]: a
//! [`Mesh`] and its parts, each drawn with its own material.
//!
//! Every file goes through the same steps after reading: degenerate triangles are skipped,
//! the model is fitted (centred, largest side 2) if asked, normals are the file's or computed
//! (smooth with a crease angle, or flat), and equal corners are shared.

use std::collections::HashMap;
use std::io::Read;
use std::path::{Path, PathBuf};

use glam::{Mat4, Vec2, Vec3};

use super::{FileMaterial, Mesh, Model, Part, Vertex};
use crate::limits::{MAX_MESH_FILE_BYTES, MAX_MESH_TRIANGLES};
use crate::scene::{MeshFile, MeshFormat, MeshNormals, Srgb, Surface, TextureSource};

/// Why a mesh file cannot be used, with the file named.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("mesh {path}: {message}")]
pub struct MeshFileError {
    pub path: String,
    pub message: String,
}

impl MeshFileError {
    /// The error of the file at `path`, given why.
    pub fn at(path: &Path) -> impl Fn(String) -> MeshFileError + Copy + '_ {
        move |message| MeshFileError {
            path: path.display().to_string(),
            message,
        }
    }
}

/// Reads the mesh file at `path` (already resolved) as `options` say. `progress` hears the
/// share done, 0 to 1, now and then.
pub fn load(
    path: &Path,
    options: &MeshFile,
    progress: &dyn Fn(f32),
) -> Result<Model, MeshFileError> {
    let fail = MeshFileError::at(path);
    MeshFormat::of(path).map_err(fail)?;
    let bytes = crate::limits::read_file(path, MAX_MESH_FILE_BYTES).map_err(fail)?;
    progress(0.05);
    from_bytes(&bytes, path, options, progress)
}

/// As [`load`], the file's bytes read already (`path` says its format, and where the files it
/// names are).
pub fn from_bytes(
    bytes: &[u8],
    path: &Path,
    options: &MeshFile,
    progress: &dyn Fn(f32),
) -> Result<Model, MeshFileError> {
    let fail = MeshFileError::at(path);
    let format = MeshFormat::of(path).map_err(fail)?;
    let dir = path.parent().unwrap_or(Path::new("."));
    let read = || match format {
        MeshFormat::Obj => read_obj(bytes, dir, progress),
        MeshFormat::Gltf => read_gltf(bytes, path, dir),
    };
    // A damaged file a reader panics on is refused like any other damaged file.
    let soup = crate::guard::without_panic(read)
        .unwrap_or_else(|| Err("it is damaged (its reader gave up on it)".into()))
        .map_err(fail)?;
    progress(0.8);
    let model = assemble(soup, options).map_err(fail)?;
    progress(1.0);
    Ok(model)
}

/// Triangles as read, before they are cleaned up and shared: three corners each.
#[derive(Default)]
struct Soup {
    corners: Vec<Corner>,
    /// Per triangle: its part.
    parts: Vec<u32>,
    /// Per part: its material.
    materials: Vec<Option<FileMaterial>>,
    warnings: Vec<String>,
    images: Vec<super::FileImage>,
}

#[derive(Clone, Copy)]
struct Corner {
    position: Vec3,
    /// Zero where the file gives none.
    normal: Vec3,
    uv: Option<Vec2>,
}

impl Soup {
    fn triangles(&self) -> usize {
        self.parts.len()
    }
}

fn too_many(triangles: u64) -> String {
    format!("it has {triangles} triangles, more than the {MAX_MESH_TRIANGLES} a mesh may have")
}

/// Counts the triangles of an OBJ's faces (a face of n corners makes n − 2) without parsing
/// it, so a file over the limit is refused before its meshes are built.
fn obj_triangles(bytes: &[u8]) -> u64 {
    bytes
        .split(|&b| b == b'\n')
        .filter(|line| line.starts_with(b"f ") || line.starts_with(b"f\t"))
        .map(|line| {
            let corners = line[1..]
                .split(|b| b.is_ascii_whitespace())
                .filter(|t| !t.is_empty())
                .count() as u64;
            corners.saturating_sub(2)
        })
        .sum()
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

fn read_obj(bytes: &[u8], dir: &Path, progress: &dyn Fn(f32)) -> Result<Soup, String> {
    // Text, as far as its start shows (a character cut at the end of the start is fine).
    let start = &bytes[..bytes.len().min(4096)];
    let invalid = matches!(std::str::from_utf8(start), Err(e) if e.error_len().is_some());
    if invalid || start.contains(&0) {
        return Err("it is not an OBJ file (an OBJ is text)".into());
    }
    let triangles = obj_triangles(bytes);
    if triangles > MAX_MESH_TRIANGLES {
        return Err(too_many(triangles));
    }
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
    let (models, materials) = tobj::load_obj_buf(&mut reader, &options, |mtl| {
        let file = dir.join(mtl);
        let text = crate::limits::read_file(&file, MAX_MESH_FILE_BYTES)
            .map_err(|_| tobj::LoadError::OpenFileFailed)?;
        tobj::load_mtl_buf(&mut std::io::Cursor::new(text))
    })
    .map_err(|e| format!("it is not a valid OBJ file ({e})"))?;

    let mut soup = Soup::default();
    let materials = match materials {
        Ok(materials) => materials,
        Err(e) => {
            soup.warnings.push(format!(
                "its materials (MTL) could not be read ({e}): the object's material is used"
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
    let texture = m.diffuse_texture.as_deref().and_then(|name| {
        // Options (-s 1 1 1 ...) come before the name.
        let name = name.split_whitespace().last()?;
        let file = dir.join(name.replace('\\', "/"));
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
    FileMaterial {
        name: m.name.clone(),
        surface: Some(texture.unwrap_or(Surface::Color(Srgb::WHITE))),
        ambient: m.ambient.map(Vec3::from),
        diffuse: m.diffuse.map(Vec3::from),
        specular: m.specular.map(Vec3::from),
        shininess: m.shininess,
    }
}

fn absolute(path: &Path) -> PathBuf {
    std::path::absolute(path).unwrap_or_else(|_| path.to_path_buf())
}

/// The bytes of a data: URI (base64 only), or None if `uri` is not one.
fn data_uri(uri: &str) -> Option<Result<Vec<u8>, String>> {
    use base64::Engine;
    let rest = uri.strip_prefix("data:")?;
    let (header, data) = rest.split_once(',').unwrap_or((rest, ""));
    if !header.ends_with(";base64") {
        return Some(Err("a data: URI that is not base64".into()));
    }
    Some(
        base64::engine::general_purpose::STANDARD
            .decode(data)
            .map_err(|e| format!("a data: URI that is not valid base64 ({e})")),
    )
}

/// A relative URI as a file beside the glTF (percent-escapes decoded).
fn uri_file(dir: &Path, uri: &str) -> PathBuf {
    let mut bytes = Vec::with_capacity(uri.len());
    let raw = uri.as_bytes();
    let mut i = 0;
    while i < raw.len() {
        let hex = |b: u8| (b as char).to_digit(16);
        if raw[i] == b'%'
            && let (Some(h), Some(l)) = (
                raw.get(i + 1).copied().and_then(hex),
                raw.get(i + 2).copied().and_then(hex),
            )
        {
            bytes.push((h * 16 + l) as u8);
            i += 3;
        } else {
            bytes.push(raw[i]);
            i += 1;
        }
    }
    dir.join(String::from_utf8_lossy(&bytes).as_ref())
}

/// A glTF's buffers, each checked to hold the bytes it declares.
fn gltf_buffers(gltf: &gltf::Gltf, dir: &Path) -> Result<Vec<Vec<u8>>, String> {
    let mut buffers = Vec::new();
    for buffer in gltf.document.buffers() {
        let data = match buffer.source() {
            gltf::buffer::Source::Bin => gltf
                .blob
                .clone()
                .ok_or("it names a binary chunk it does not have")?,
            gltf::buffer::Source::Uri(uri) => match data_uri(uri) {
                Some(data) => data?,
                None => {
                    let file = uri_file(dir, uri);
                    crate::limits::read_file(&file, MAX_MESH_FILE_BYTES)
                        .map_err(|e| format!("its buffer {} cannot be read: {e}", file.display()))?
                }
            },
        };
        if data.len() < buffer.length() {
            return Err(format!(
                "it is truncated: buffer {} has {} of the {} bytes it declares",
                buffer.index(),
                data.len(),
                buffer.length()
            ));
        }
        buffers.push(data);
    }
    Ok(buffers)
}

/// Every mesh the default scene (else the first, else none: every mesh) places, with its
/// node's transform.
fn gltf_instances(document: &gltf::Document) -> Vec<(gltf::Mesh<'_>, Mat4)> {
    fn walk<'a>(node: gltf::Node<'a>, parent: Mat4, out: &mut Vec<(gltf::Mesh<'a>, Mat4)>) {
        let world = parent * Mat4::from_cols_array_2d(&node.transform().matrix());
        if let Some(mesh) = node.mesh() {
            out.push((mesh, world));
        }
        for child in node.children() {
            walk(child, world, out);
        }
    }
    let mut out = Vec::new();
    match document
        .default_scene()
        .or_else(|| document.scenes().next())
    {
        Some(scene) => {
            for node in scene.nodes() {
                walk(node, Mat4::IDENTITY, &mut out);
            }
        }
        None => out.extend(document.meshes().map(|m| (m, Mat4::IDENTITY))),
    }
    out
}

fn read_gltf(bytes: &[u8], path: &Path, dir: &Path) -> Result<Soup, String> {
    let gltf = gltf::Gltf::from_slice(bytes).map_err(|e| match e {
        gltf::Error::Validation(errors) => {
            let (at, what) = &errors[0];
            format!("it is not a valid glTF file ({at}: {what})")
        }
        other => format!("it is not a valid glTF file ({other})"),
    })?;
    let instances = gltf_instances(&gltf.document);
    let mut triangles = 0u64;
    for (mesh, _) in &instances {
        for primitive in mesh.primitives() {
            let count = match (
                primitive.indices(),
                primitive.get(&gltf::Semantic::Positions),
            ) {
                (Some(indices), _) => indices.count(),
                (None, Some(positions)) => positions.count(),
                (None, None) => 0,
            };
            triangles += count as u64 / 3;
        }
    }
    if triangles > MAX_MESH_TRIANGLES {
        return Err(too_many(triangles));
    }
    let buffers = gltf_buffers(&gltf, dir)?;

    let mut soup = Soup::default();
    // Part 0: primitives with no material; part i + 1: material i.
    soup.materials.push(None);
    for material in gltf.document.materials() {
        soup.materials
            .push(Some(gltf_material(&material, path, dir)));
        if let Some(info) = material.pbr_metallic_roughness().base_color_texture() {
            let image = info.texture().source();
            if !soup.images.iter().any(|(i, _)| *i == image.index())
                && let Some(bytes) = embedded_image(&image, &buffers)
            {
                soup.images
                    .push((image.index(), bytes.map(std::sync::Arc::from)));
            }
        }
    }
    let mut skipped_modes = 0;
    for (mesh, world) in instances {
        let normal_matrix = Mat4::from_mat3(glam::Mat3::from_mat4(world).inverse().transpose());
        // A mirroring transform turns the triangles' winding over: turn it back.
        let mirrored = world.determinant() < 0.0;
        for primitive in mesh.primitives() {
            if primitive.mode() != gltf::mesh::Mode::Triangles {
                skipped_modes += 1;
                continue;
            }
            let reader = primitive.reader(|b| buffers.get(b.index()).map(Vec::as_slice));
            let Some(positions) = reader.read_positions() else {
                continue;
            };
            let positions: Vec<Vec3> = positions
                .map(|p| world.transform_point3(Vec3::from(p)))
                .collect();
            let normals: Option<Vec<Vec3>> = reader.read_normals().map(|n| {
                n.map(|n| normal_matrix.transform_vector3(Vec3::from(n)))
                    .collect()
            });
            let uvs: Option<Vec<Vec2>> = reader
                .read_tex_coords(0)
                .map(|uv| uv.into_f32().map(Vec2::from).collect());
            let indices: Vec<u32> = match reader.read_indices() {
                Some(indices) => indices.into_u32().collect(),
                None => (0..positions.len() as u32).collect(),
            };
            let part = primitive.material().index().map_or(0, |i| i as u32 + 1);
            for triangle in indices.chunks_exact(3) {
                let mut corners = [0, 1, 2].map(|k| {
                    let i = triangle[k] as usize;
                    Some(Corner {
                        position: *positions.get(i)?,
                        normal: normals
                            .as_ref()
                            .and_then(|n| n.get(i).copied())
                            .unwrap_or(Vec3::ZERO),
                        uv: uvs.as_ref().and_then(|uv| uv.get(i).copied()),
                    })
                });
                if mirrored {
                    corners.swap(1, 2);
                }
                let [Some(a), Some(b), Some(c)] = corners else {
                    return Err(
                        "it is damaged (a triangle names a vertex that is not there)".into(),
                    );
                };
                soup.corners.extend([a, b, c]);
                soup.parts.push(part);
            }
        }
    }
    if skipped_modes > 0 {
        soup.warnings.push(format!(
            "{skipped_modes} primitives are points, lines or strips, not triangles: skipped"
        ));
    }
    Ok(soup)
}

/// A glTF material: its base colour (factor and texture) as the surface; the rest (it has no
/// Phong terms) comes from the object's material.
fn gltf_material(material: &gltf::Material<'_>, path: &Path, dir: &Path) -> FileMaterial {
    let pbr = material.pbr_metallic_roughness();
    let [r, g, b, _] = pbr.base_color_factor();
    let factor = Vec3::new(r, g, b);
    let texture = pbr.base_color_texture().map(|info| {
        let image = info.texture().source();
        let spec = match image.source() {
            gltf::image::Source::Uri { uri, .. } if !uri.starts_with("data:") => {
                absolute(&uri_file(dir, uri)).display().to_string()
            }
            _ => TextureSource::Embedded {
                file: absolute(path),
                image: image.index(),
            }
            .to_string(),
        };
        Surface::Texture(spec)
    });
    match texture {
        // The factor scales the texture: as Ka and Kd, since the texture is the colour C.
        Some(surface) => FileMaterial {
            name: material.name().unwrap_or_default().to_string(),
            surface: Some(surface),
            ambient: Some(factor),
            diffuse: Some(factor),
            ..FileMaterial::default()
        },
        // The factor is linear; a colour is stored as sRGB.
        None => FileMaterial {
            name: material.name().unwrap_or_default().to_string(),
            surface: Some(Surface::Color(Srgb::from_linear(factor.to_array()))),
            ambient: Some(Vec3::ONE),
            diffuse: Some(Vec3::ONE),
            ..FileMaterial::default()
        },
    }
}

/// The encoded bytes of an image inside the glTF (in a buffer, or a data: URI); None for an
/// image in a file of its own, which is a texture file like any other.
fn embedded_image(image: &gltf::Image<'_>, buffers: &[Vec<u8>]) -> Option<Result<Vec<u8>, String>> {
    match image.source() {
        gltf::image::Source::Uri { uri, .. } => data_uri(uri),
        gltf::image::Source::View { view, .. } => {
            let range = view.offset()..view.offset() + view.length();
            Some(
                buffers
                    .get(view.buffer().index())
                    .and_then(|b| b.get(range))
                    .map(<[u8]>::to_vec)
                    .ok_or_else(|| "its image data is outside its buffer".into()),
            )
        }
    }
}

/// The box around the corners' finite positions: its least and greatest corner.
fn bounds(corners: &[Corner]) -> (Vec3, Vec3) {
    corners.iter().filter(|c| c.position.is_finite()).fold(
        (Vec3::splat(f32::INFINITY), Vec3::splat(f32::NEG_INFINITY)),
        |(lo, hi), c| (lo.min(c.position), hi.max(c.position)),
    )
}

/// Fits, skips degenerate triangles, makes the normals and shares equal corners.
fn assemble(mut soup: Soup, options: &MeshFile) -> Result<Model, String> {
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
    let mut shared: HashMap<[u32; 8], u32> = HashMap::with_capacity(soup.corners.len() / 2);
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
            };
            let key: [u32; 8] = bytemuck::cast(vertex);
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
        // A vertex shared by very many faces (a fan's centre) is averaged whole: comparing
        // every pair would take too long.
        let crease = run.len() <= 256;
        for &(_, i) in run {
            let i = i as usize;
            if out[i].is_some() {
                continue;
            }
            let own = faces[i / 3];
            let sum: Vec3 = run
                .iter()
                .map(|&(_, j)| j as usize)
                .filter(|&j| !crease || faces[j / 3].dot(own) >= cos_crease)
                .map(|j| weighted[j])
                .sum();
            out[i] = Some(if sum.length_squared() > 1e-20 {
                sum.normalize()
            } else {
                own
            });
        }
    }
}

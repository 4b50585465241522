//! A model as bytes and back, whole: its vertices, triangles, parts with their file
//! materials, warnings, the images inside its file and its ray casts' BVH. The web page's mesh
//! worker (`mesh::worker`) reads a file and hands the page the model this way: the page only
//! copies it in. Also the options a file is read with. Little-endian; lengths as u32.

use std::sync::Arc;

use glam::Vec3;

use super::bvh::Bvh;
use super::{FileMaterial, Mesh, Model, Part};
use crate::color::Srgb;
use crate::scene::{Checker, MeshFile, MeshNormals, NormalY, Relief, ReliefKind, Surface};

/// Why bytes are not a packed model: they were cut short or are not one.
const DAMAGED: &str = "the mesh worker's answer is damaged";

/// `model`, its BVH made first where it is not, as bytes for [`unpack`].
pub fn pack(model: &Model) -> Vec<u8> {
    let mut out = Writer(Vec::with_capacity(model.mesh.gpu_bytes() as usize * 2));
    out.bytes(bytemuck::cast_slice(&model.mesh.vertices));
    out.bytes(bytemuck::cast_slice(&model.mesh.indices));
    out.u32(model.parts.len() as u32);
    for part in &model.parts {
        out.u32(part.indices.start);
        out.u32(part.indices.end);
        out.option(part.material.as_ref(), Writer::material);
    }
    out.u32(model.warnings.len() as u32);
    for warning in &model.warnings {
        out.text(warning);
    }
    out.u32(model.images.len() as u32);
    for (index, image) in &model.images {
        out.u32(*index as u32);
        match image {
            Ok(bytes) => {
                out.u32(0);
                out.bytes(bytes);
            }
            Err(why) => {
                out.u32(1);
                out.text(why);
            }
        }
    }
    let [nodes, order] = model.bvh().as_bytes();
    out.bytes(nodes);
    out.bytes(order);
    out.0
}

/// The model [`pack`] made `bytes` of, its BVH ready.
pub fn unpack(bytes: &[u8]) -> Result<Model, String> {
    let mut r = Reader(bytes);
    let read = |r: &mut Reader| -> Option<Model> {
        let vertices = r.bytes()?;
        let indices = r.bytes()?;
        let fits = |b: &[u8], of: usize| b.len().is_multiple_of(of);
        if !fits(vertices, size_of::<super::Vertex>()) || !fits(indices, 4) {
            return None;
        }
        let mesh = Mesh {
            vertices: bytemuck::pod_collect_to_vec(vertices),
            indices: bytemuck::pod_collect_to_vec(indices),
        };
        let parts = r.list(|r| {
            let (start, end) = (r.u32()?, r.u32()?);
            let material = r.option(Reader::material)?;
            Some(Part {
                indices: start..end,
                material,
            })
        })?;
        let warnings = r.list(Reader::text)?;
        let images = r.list(|r| {
            let index = r.u32()? as usize;
            let image = match r.u32()? {
                0 => Ok(Arc::from(r.bytes()?)),
                1 => Err(r.text()?),
                _ => return None,
            };
            Some((index, image))
        })?;
        let (nodes, order) = (r.bytes()?, r.bytes()?);
        let corners = mesh.vertices.len() as u32;
        let whole = mesh.indices.iter().all(|&i| i < corners)
            && parts.iter().all(|p| {
                p.indices.start <= p.indices.end && p.indices.end as usize <= mesh.indices.len()
            });
        if !whole || !r.0.is_empty() {
            return None;
        }
        let bvh = Bvh::from_bytes(nodes, order, &mesh)?;
        let model = Model::new(mesh, parts, warnings, images);
        model.set_bvh(bvh);
        Some(model)
    };
    read(&mut r).ok_or_else(|| DAMAGED.to_string())
}

/// What reading a mesh file needs of `options` (its normals, crease angle and fit), as bytes
/// for [`unpack_options`].
pub fn pack_options(options: &MeshFile) -> Vec<u8> {
    let mut out = Writer(Vec::new());
    out.text(&options.path);
    out.u32(variant(MeshNormals::ALL, &options.normals));
    out.f32(options.crease_deg);
    out.u32(options.fit as u32);
    out.0
}

/// The options [`pack_options`] made `bytes` of (what it leaves out, the defaults).
pub fn unpack_options(bytes: &[u8]) -> Result<MeshFile, String> {
    let mut r = Reader(bytes);
    let read = |r: &mut Reader| -> Option<MeshFile> {
        let path = r.text()?;
        let normals = *MeshNormals::ALL.get(r.u32()? as usize)?;
        let crease_deg = r.f32()?;
        let fit = r.u32()? != 0;
        r.0.is_empty().then(|| MeshFile {
            path,
            normals,
            crease_deg,
            fit,
            ..Default::default()
        })
    };
    read(&mut r).ok_or_else(|| DAMAGED.to_string())
}

/// `value`'s place in `all`.
fn variant<T: PartialEq>(all: &[T], value: &T) -> u32 {
    all.iter().position(|v| v == value).unwrap_or(0) as u32
}

/// Bytes written little-endian, lengths as u32: the packing's (also a decoded picture's,
/// `render::answer_picture`).
#[derive(Default)]
pub struct Writer(Vec<u8>);

impl Writer {
    /// What was written.
    pub fn finish(self) -> Vec<u8> {
        self.0
    }

    pub fn u32(&mut self, value: u32) {
        self.0.extend_from_slice(&value.to_le_bytes());
    }

    pub fn f32(&mut self, value: f32) {
        self.u32(value.to_bits());
    }

    pub fn bytes(&mut self, bytes: &[u8]) {
        self.u32(bytes.len() as u32);
        self.0.extend_from_slice(bytes);
    }

    pub fn text(&mut self, text: &str) {
        self.bytes(text.as_bytes());
    }

    fn option<T>(&mut self, value: Option<T>, write: impl FnOnce(&mut Self, T)) {
        self.u32(value.is_some() as u32);
        if let Some(value) = value {
            write(self, value);
        }
    }

    fn vec3(&mut self, value: Vec3) {
        for c in value.to_array() {
            self.f32(c);
        }
    }

    fn srgb(&mut self, Srgb(rgb): Srgb) {
        self.0.extend_from_slice(&rgb);
    }

    fn material(&mut self, m: &FileMaterial) {
        self.text(&m.name);
        self.option(m.surface.as_ref(), |w, surface| match surface {
            Surface::Color(c) => {
                w.u32(0);
                w.srgb(*c);
            }
            Surface::Texture(path) => {
                w.u32(1);
                w.text(path);
            }
            Surface::Checker(checker) => {
                w.u32(2);
                for c in checker.cells {
                    w.u32(c);
                }
                w.srgb(checker.color);
                w.srgb(checker.other);
            }
        });
        for k in [m.ambient, m.diffuse, m.specular] {
            self.option(k, Writer::vec3);
        }
        self.option(m.shininess, Writer::f32);
        self.option(m.relief.as_ref(), |w, relief| {
            w.text(&relief.map);
            w.u32(match relief.kind {
                ReliefKind::Normal(y) => variant(NormalY::ALL, &y),
                ReliefKind::Bump => NormalY::ALL.len() as u32,
            });
            w.f32(relief.strength);
        });
    }
}

/// Reads what a [`Writer`] wrote; None where the bytes are cut short or damaged.
pub struct Reader<'a>(&'a [u8]);

impl<'a> Reader<'a> {
    pub fn new(bytes: &'a [u8]) -> Self {
        Reader(bytes)
    }

    /// Whether every byte has been read.
    pub fn done(&self) -> bool {
        self.0.is_empty()
    }

    fn take(&mut self, n: usize) -> Option<&'a [u8]> {
        let (taken, rest) = self.0.split_at_checked(n)?;
        self.0 = rest;
        Some(taken)
    }

    pub fn u32(&mut self) -> Option<u32> {
        Some(u32::from_le_bytes(self.take(4)?.try_into().ok()?))
    }

    pub fn f32(&mut self) -> Option<f32> {
        self.u32().map(f32::from_bits)
    }

    pub fn bytes(&mut self) -> Option<&'a [u8]> {
        let n = self.u32()? as usize;
        self.take(n)
    }

    pub fn text(&mut self) -> Option<String> {
        String::from_utf8(self.bytes()?.to_vec()).ok()
    }

    pub fn list<T>(&mut self, mut read: impl FnMut(&mut Self) -> Option<T>) -> Option<Vec<T>> {
        let n = self.u32()? as usize;
        // Each item takes a byte at least: a count larger than what is left is damage.
        if n > self.0.len() {
            return None;
        }
        (0..n).map(|_| read(self)).collect()
    }

    /// Some(None) for none; None where the bytes are damaged.
    fn option<T>(&mut self, read: impl FnOnce(&mut Self) -> Option<T>) -> Option<Option<T>> {
        match self.u32()? {
            0 => Some(None),
            1 => read(self).map(Some),
            _ => None,
        }
    }

    fn vec3(&mut self) -> Option<Vec3> {
        Some(Vec3::new(self.f32()?, self.f32()?, self.f32()?))
    }

    fn srgb(&mut self) -> Option<Srgb> {
        Some(Srgb(self.take(3)?.try_into().ok()?))
    }

    fn material(&mut self) -> Option<FileMaterial> {
        let name = self.text()?;
        let surface = self.option(|r| match r.u32()? {
            0 => Some(Surface::Color(r.srgb()?)),
            1 => Some(Surface::Texture(r.text()?)),
            2 => Some(Surface::Checker(Checker {
                cells: [r.u32()?, r.u32()?],
                color: r.srgb()?,
                other: r.srgb()?,
            })),
            _ => None,
        })?;
        let ambient = self.option(Reader::vec3)?;
        let diffuse = self.option(Reader::vec3)?;
        let specular = self.option(Reader::vec3)?;
        let shininess = self.option(Reader::f32)?;
        let relief = self.option(|r| {
            let map = r.text()?;
            let kind = match r.u32()? as usize {
                y if y < NormalY::ALL.len() => ReliefKind::Normal(NormalY::ALL[y]),
                y if y == NormalY::ALL.len() => ReliefKind::Bump,
                _ => return None,
            };
            Some(Relief {
                map,
                kind,
                strength: r.f32()?,
            })
        })?;
        Some(FileMaterial {
            name,
            surface,
            ambient,
            diffuse,
            specular,
            shininess,
            relief,
        })
    }
}

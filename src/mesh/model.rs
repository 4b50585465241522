//! A mesh ready to draw and to cast rays on: its triangles, its parts (each with the material
//! its file gave it), the images inside its file, and the BVH its ray casts use.

use std::ops::Range;
use std::sync::Arc;

use glam::Vec3;

use super::Mesh;
use crate::scene::{Material, Object, Relief, Surface};

/// An image inside a mesh file, by its number there: its encoded bytes, or why they cannot be
/// had.
pub type FileImage = (usize, Result<Arc<[u8]>, String>);

/// A mesh and its parts: index ranges of `mesh`, each with the material its file gave it.
#[derive(Clone, Debug, Default)]
pub struct Model {
    pub mesh: Mesh,
    pub parts: Vec<Part>,
    /// What was read but not used as given (faces without texture coordinates, skipped
    /// triangles), in a person's words.
    pub warnings: Vec<String>,
    /// The encoded images inside the file that its materials use (a glTF's binary chunk or
    /// data: URIs), by image number, taken as the file is read (or why one cannot be):
    /// textures named `FILE#imageN` are decoded from these.
    pub images: Vec<FileImage>,
    /// For ray casts, made the first time one is asked for.
    bvh: std::sync::OnceLock<super::bvh::Bvh>,
}

#[derive(Clone, Debug, PartialEq)]
pub struct Part {
    pub indices: Range<u32>,
    /// What the file says of this part's material; None where it says nothing.
    pub material: Option<FileMaterial>,
}

/// A material as a mesh file gives it: what it leaves out comes from the object's material.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct FileMaterial {
    pub name: String,
    pub surface: Option<Surface>,
    pub ambient: Option<Vec3>,
    pub diffuse: Option<Vec3>,
    pub specular: Option<Vec3>,
    pub shininess: Option<f32>,
    /// Its normal or bump map (MTL `norm`, `bump`; glTF `normalTexture` with its scale).
    pub relief: Option<Relief>,
}

impl FileMaterial {
    /// This material, over `base` where it says nothing.
    pub fn over(&self, base: &Material) -> Material {
        let unit = |k: Vec3| k.clamp(Vec3::ZERO, Vec3::ONE);
        Material {
            surface: self.surface.clone().unwrap_or_else(|| base.surface.clone()),
            ambient: self.ambient.map_or(base.ambient, unit),
            diffuse: self.diffuse.map_or(base.diffuse, unit),
            specular: self.specular.map_or(base.specular, unit),
            shininess: self
                .shininess
                .map_or(base.shininess, |n| n.clamp(1.0, 10_000.0)),
            roughness: base.roughness,
            uv_scale: base.uv_scale,
            relief: self.relief.clone().or_else(|| base.relief.clone()),
        }
    }
}

impl Model {
    /// One part, drawn with the object's material: a parametric shape.
    pub fn whole(mesh: Mesh) -> Model {
        let parts = vec![Part {
            indices: 0..mesh.indices.len() as u32,
            material: None,
        }];
        Model::new(mesh, parts, Vec::new(), Vec::new())
    }

    pub fn new(
        mesh: Mesh,
        parts: Vec<Part>,
        warnings: Vec<String>,
        images: Vec<FileImage>,
    ) -> Model {
        Model {
            mesh,
            parts,
            warnings,
            images,
            bvh: Default::default(),
        }
    }

    /// The material part `part` is drawn with: its file's over the object's where the object
    /// asks for the file's materials (with what the scene sets over them), else the object's.
    pub fn part_material(&self, part: usize, object: &Object) -> Material {
        let file = self.parts.get(part).and_then(|p| p.material.as_ref());
        match (file, object.shape.mesh_file()) {
            (Some(file), Some(mesh)) if mesh.file_materials => {
                mesh.over.over(file.over(&object.material))
            }
            _ => object.material.clone(),
        }
    }

    /// Whether part `part` of `object` is drawn with its file's material (whose textures may
    /// lie inside the file).
    pub fn uses_file_material(&self, part: usize, object: &Object) -> bool {
        let from_file = object.shape.mesh_file().is_some_and(|m| m.file_materials);
        from_file && self.parts.get(part).is_some_and(|p| p.material.is_some())
    }

    /// The part triangle `triangle` belongs to.
    pub fn part_of(&self, triangle: usize) -> usize {
        let first = (triangle * 3) as u32;
        self.parts
            .iter()
            .position(|p| p.indices.contains(&first))
            .unwrap_or(0)
    }

    /// Where a ray meets a face (of `faces`) of this model placed by `world_from_object`: t
    /// along `dir`, the triangle and its corners' weights (a BVH, made the first time).
    pub fn ray_hit(
        &self,
        world_from_object: glam::DMat4,
        origin: glam::DVec3,
        dir: glam::DVec3,
        faces: super::Faces,
    ) -> Option<(f64, usize, [f64; 3])> {
        self.bvh()
            .cast(&self.mesh, world_from_object, origin, dir, faces)
    }

    pub(super) fn bvh(&self) -> &super::bvh::Bvh {
        self.bvh.get_or_init(|| super::bvh::Bvh::new(&self.mesh))
    }

    /// Its BVH, made elsewhere from its mesh (`mesh::packed`).
    pub(super) fn set_bvh(&self, bvh: super::bvh::Bvh) {
        let _ = self.bvh.set(bvh);
    }

    /// The bounds of its triangles in object space (the BVH's, made the first time); None
    /// for none.
    pub fn bounds(&self) -> Option<(glam::Vec3, glam::Vec3)> {
        self.bvh().bounds()
    }

    /// Makes the ray casts' BVH now (on a thread that reads meshes, not at the first cast).
    pub fn prepare_ray_casts(&self) {
        self.bvh();
    }

    pub fn triangles(&self) -> u64 {
        self.mesh.indices.len() as u64 / 3
    }
}

impl Model {
    /// The encoded bytes of image `index` inside the file, as it was read.
    pub fn embedded_image(&self, index: usize) -> Result<Arc<[u8]>, String> {
        match self.images.iter().find(|(i, _)| *i == index) {
            Some((_, Ok(bytes))) => Ok(bytes.clone()),
            Some((_, Err(e))) => Err(e.clone()),
            None => Err(format!("it has no image {index} inside it")),
        }
    }
}

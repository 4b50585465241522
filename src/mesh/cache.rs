//! The meshes tessellated or read once, shared by every view on the CPU and the GPU.

use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex};

use super::{MeshFileError, Model, file, object_mesh};
use crate::scene::{MeshNormals, NormalSource, Object, Scene, Shape};

/// Everything that decides an object's triangles, each number by its bits: objects with equal
/// keys share one mesh, on the CPU and the GPU. Made from the whole shape (a new kind of shape
/// does not compile until it says what its mesh depends on).
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub enum MeshKey {
    /// A parametric shape: its dimensions, its segments and where its normals come from.
    Surface {
        shape: SurfaceShape,
        segments: [u32; 2],
        normals: NormalSource,
    },
    /// A mesh file (resolved), its normals, crease angle and fit; its materials do not change
    /// its triangles.
    File {
        path: PathBuf,
        normals: MeshNormals,
        crease_deg_bits: u32,
        fit: bool,
    },
}

/// A parametric shape's dimensions, by their bits.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum SurfaceShape {
    Plane {
        size: [u32; 2],
    },
    Sphere {
        radius: u32,
    },
    Torus {
        major_radius: u32,
        minor_radius: u32,
    },
    Teapot {
        size: u32,
    },
}

impl MeshKey {
    /// The key of `object`'s mesh, its file (if any) resolved against `base_dir`.
    pub fn of(object: &Object, normals: NormalSource, base_dir: &Path) -> MeshKey {
        let surface = |shape| MeshKey::Surface {
            shape,
            segments: object.segments,
            normals,
        };
        match &object.shape {
            Shape::Plane { size } => surface(SurfaceShape::Plane {
                size: size.map(f32::to_bits),
            }),
            Shape::Sphere { radius } => surface(SurfaceShape::Sphere {
                radius: radius.to_bits(),
            }),
            Shape::Torus {
                major_radius,
                minor_radius,
            } => surface(SurfaceShape::Torus {
                major_radius: major_radius.to_bits(),
                minor_radius: minor_radius.to_bits(),
            }),
            Shape::Teapot { size } => surface(SurfaceShape::Teapot {
                size: size.to_bits(),
            }),
            Shape::Mesh(mesh) => MeshKey::File {
                path: base_dir.join(&mesh.path),
                normals: mesh.normals,
                crease_deg_bits: mesh.crease_deg.to_bits(),
                fit: mesh.fit,
            },
        }
    }
}

/// Meshes tessellated or read once and shared: the renderer uploads them, picking and the
/// lobe's pointer ray cast on them. The most recently used few are kept.
#[derive(Clone, Default)]
pub struct Meshes(Arc<Mutex<Kept>>);

#[derive(Default)]
struct Kept {
    /// The most recently used first.
    models: Vec<(MeshKey, Arc<Model>)>,
    /// Files that could not be read, and why: not read again each frame.
    failed: Vec<(MeshKey, MeshFileError)>,
}

/// How many meshes [`Meshes`] keeps: a scene's few shapes, and the ones a slider just left;
/// and at most a scene's worth of quads among them, however large each is.
const KEPT_MESHES: usize = 16;

impl Meshes {
    /// The model of `object` (a mesh's file resolved against `base_dir`), made now if it is
    /// not kept already. Only a mesh file can fail.
    pub fn get(
        &self,
        object: &Object,
        normals: NormalSource,
        base_dir: &Path,
    ) -> Result<Arc<Model>, MeshFileError> {
        let key = MeshKey::of(object, normals, base_dir);
        if let Some(kept) = self.take_kept(&key) {
            return kept;
        }
        // Made outside the lock: other threads keep using the meshes they have.
        let made = match &object.shape {
            Shape::Mesh(mesh) => file::load(&base_dir.join(&mesh.path), mesh, &|_| {}),
            _ => Ok(Model::whole(object_mesh(object, normals))),
        };
        self.keep(key, made)
    }

    /// The kept model of `object`, if it is kept: nothing is read or tessellated.
    pub fn kept(
        &self,
        object: &Object,
        normals: NormalSource,
        base_dir: &Path,
    ) -> Option<Arc<Model>> {
        let key = MeshKey::of(object, normals, base_dir);
        let kept = self.lock();
        kept.models
            .iter()
            .find(|(k, _)| *k == key)
            .map(|(_, m)| m.clone())
    }

    /// Whether drawing `object` reads no file: it is parametric, or its file's model (or why
    /// it cannot be read) is kept.
    pub fn ready(&self, object: &Object, normals: NormalSource, base_dir: &Path) -> bool {
        if object.shape.mesh_file().is_none() {
            return true;
        }
        let key = MeshKey::of(object, normals, base_dir);
        let kept = self.lock();
        kept.models.iter().any(|(k, _)| *k == key) || kept.failed.iter().any(|(k, _)| *k == key)
    }

    /// Forgets that `object`'s file could not be read, so the next use tries again.
    pub fn forget_failure(&self, object: &Object, normals: NormalSource, base_dir: &Path) {
        let key = MeshKey::of(object, normals, base_dir);
        self.lock().failed.retain(|(k, _)| *k != key);
    }

    /// The models of `scene`'s objects, by index: a file's only where it is kept already
    /// unless `read_files` (the window's UI thread reads no file).
    pub fn of_scene(
        &self,
        scene: &Scene,
        base_dir: &Path,
        read_files: bool,
    ) -> Vec<Option<Arc<Model>>> {
        scene
            .objects
            .iter()
            .map(|o| match o.shape.mesh_file() {
                Some(_) if !read_files => self.kept(o, scene.normals, base_dir),
                _ => self.get(o, scene.normals, base_dir).ok(),
            })
            .collect()
    }

    fn lock(&self) -> std::sync::MutexGuard<'_, Kept> {
        self.0.lock().unwrap_or_else(|p| p.into_inner())
    }

    /// As [`Meshes::get`], telling `progress` how far a file being read is (0 to 1), and a
    /// file read where it does not hold the web page: there by the page's worker
    /// (`mesh::worker`), the page drawing meanwhile; at once elsewhere.
    pub async fn read(
        &self,
        object: &Object,
        normals: NormalSource,
        base_dir: &Path,
        progress: impl Fn(f32) + 'static,
    ) -> Result<Arc<Model>, MeshFileError> {
        let key = MeshKey::of(object, normals, base_dir);
        if let Some(kept) = self.take_kept(&key) {
            return kept;
        }
        let made = match &object.shape {
            #[cfg(target_arch = "wasm32")]
            Shape::Mesh(mesh) => {
                super::worker::read(&base_dir.join(&mesh.path), mesh, progress).await
            }
            #[cfg(not(target_arch = "wasm32"))]
            Shape::Mesh(mesh) => file::load(&base_dir.join(&mesh.path), mesh, &progress),
            _ => Ok(Model::whole(object_mesh(object, normals))),
        };
        self.keep(key, made)
    }

    /// The model kept for `key` (now the most recently used), or why its file failed.
    fn take_kept(&self, key: &MeshKey) -> Option<Result<Arc<Model>, MeshFileError>> {
        let mut kept = self.lock();
        if let Some(i) = kept.models.iter().position(|(k, _)| k == key) {
            let entry = kept.models.remove(i);
            let model = entry.1.clone();
            kept.models.insert(0, entry);
            return Some(Ok(model));
        }
        let failed = kept.failed.iter().find(|(k, _)| k == key);
        failed.map(|(_, e)| Err(e.clone()))
    }

    /// Keeps what was made for `key`: the model, or why its file failed.
    fn keep(
        &self,
        key: MeshKey,
        made: Result<Model, MeshFileError>,
    ) -> Result<Arc<Model>, MeshFileError> {
        // A file's ray casts are ready when it is (its thread, not the first pointer move).
        if let (Ok(model), MeshKey::File { .. }) = (&made, &key) {
            model.prepare_ray_casts();
        }
        let mut kept = self.lock();
        let model = match made {
            Ok(model) => Arc::new(model),
            Err(e) => {
                kept.failed.insert(0, (key, e.clone()));
                kept.failed.truncate(KEPT_MESHES);
                return Err(e);
            }
        };
        kept.models.insert(0, (key, model.clone()));
        kept.models.truncate(KEPT_MESHES);
        // The most recent first, until the triangles kept reach a scene's limit.
        let mut triangles = 0;
        kept.models.retain(|(_, m)| {
            triangles += m.triangles();
            triangles <= crate::limits::MAX_SCENE_TRIANGLES || Arc::ptr_eq(m, &model)
        });
        Ok(model)
    }
}

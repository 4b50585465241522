//! Meshes from files: OBJ (triangulated, with its MTL materials) and glTF 2.0 (`.gltf` with
//! its buffers, `.glb`), read under the limits of [`crate::limits`] into one [`Model`]: a
//! [`Mesh`] and its parts, each drawn with its own material.
//!
//! Every file goes through the same steps after reading: degenerate triangles are skipped,
//! the model is fitted (centred, largest side 2) if asked, normals are the file's or computed
//! (smooth with a crease angle, or flat), and equal corners are shared.

//!
//! `obj.rs` and `gltf.rs` read their formats into a [`soup::Soup`] of triangles;
//! `assemble.rs` makes the model of it.

mod assemble;
mod gltf;
mod obj;
mod soup;
mod tangents;

use std::path::Path;

use super::Model;
use crate::limits::MAX_MESH_FILE_BYTES;
use crate::scene::{MeshFile, MeshFormat};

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
    MeshFormat::of(path).map_err(|e| fail(e.to_string()))?;
    let bytes =
        crate::limits::read_file(path, MAX_MESH_FILE_BYTES).map_err(|e| fail(e.to_string()))?;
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
    let format = MeshFormat::of(path).map_err(|e| fail(e.to_string()))?;
    let dir = path.parent().unwrap_or(Path::new("."));
    let read = || match format {
        MeshFormat::Obj => obj::read_obj(bytes, dir, progress),
        MeshFormat::Gltf => gltf::read_gltf(bytes, path, dir),
    };
    // A damaged file a reader panics on is refused like any other damaged file.
    let soup = crate::guard::without_panic(read)
        .unwrap_or_else(|| Err("it is damaged (its reader gave up on it)".into()))
        .map_err(fail)?;
    progress(0.8);
    let model = assemble::assemble(soup, options).map_err(fail)?;
    progress(1.0);
    Ok(model)
}

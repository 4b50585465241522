//! What a reader hands over: the file's triangles as read, before they are cleaned up and
//! shared.

use std::path::{Path, PathBuf};

use glam::{Vec2, Vec3, Vec4};

use crate::limits::{MAX_MESH_TRIANGLES, MESH_BYTES_PER_TRIANGLE};
use crate::mesh::{FileImage, FileMaterial};

/// Triangles as read, before they are cleaned up and shared: three corners each.
#[derive(Default)]
pub(super) struct Soup {
    pub(super) corners: Vec<Corner>,
    /// Per triangle: its part.
    pub(super) parts: Vec<u32>,
    /// Per part: its material.
    pub(super) materials: Vec<Option<FileMaterial>>,
    pub(super) warnings: Vec<String>,
    pub(super) images: Vec<FileImage>,
}

#[derive(Clone, Copy)]
pub(super) struct Corner {
    pub(super) position: Vec3,
    /// Zero where the file gives none.
    pub(super) normal: Vec3,
    pub(super) uv: Option<Vec2>,
    /// The file's tangent with its handedness (glTF's TANGENT), transformed as the position.
    pub(super) tangent: Option<Vec4>,
}

impl Soup {
    pub(super) fn triangles(&self) -> usize {
        self.parts.len()
    }
}

/// A mesh of `triangles` is refused before it is parsed where it has more than a mesh may, or
/// would take more memory than the process has left.
pub(super) fn check_triangles(triangles: u64) -> Result<(), String> {
    if triangles > MAX_MESH_TRIANGLES {
        return Err(format!(
            "it has {triangles} triangles, more than the {MAX_MESH_TRIANGLES} a mesh may have"
        ));
    }
    let needed = triangles * MESH_BYTES_PER_TRIANGLE;
    match crate::limits::memory_left() {
        Some(left) if needed > left => Err(format!(
            "it has {triangles} triangles, which take about {:.1} GB to read, and this process \
             may take {:.1} GB more (its memory limit, or what the system has free): simplify \
             the mesh or free some memory",
            needed as f64 / 1e9,
            left as f64 / 1e9
        )),
        _ => Ok(()),
    }
}

pub(super) fn absolute(path: &Path) -> PathBuf {
    std::path::absolute(path).unwrap_or_else(|_| path.to_path_buf())
}

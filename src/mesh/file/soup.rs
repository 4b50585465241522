//! What a reader hands over: the file's triangles as read, before they are cleaned up and
//! shared.

use std::path::{Path, PathBuf};

use glam::{Vec2, Vec3};

use crate::limits::MAX_MESH_TRIANGLES;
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
}

impl Soup {
    pub(super) fn triangles(&self) -> usize {
        self.parts.len()
    }
}

pub(super) fn too_many(triangles: u64) -> String {
    format!("it has {triangles} triangles, more than the {MAX_MESH_TRIANGLES} a mesh may have")
}

pub(super) fn absolute(path: &Path) -> PathBuf {
    std::path::absolute(path).unwrap_or_else(|_| path.to_path_buf())
}

//! Mesh files read on a thread of their own, with progress, so the window keeps drawing: one
//! being added, or one the scene needs and the mesh cache does not hold (an edited normals
//! setting, an undo back to a mesh read long ago).

use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::sync::atomic::{AtomicU32, Ordering};
use std::sync::mpsc::{Receiver, channel};

use crate::mesh::{MeshFileError, Meshes, Model};
use crate::scene::{NormalSource, Object};

/// What to do with the mesh once it is read.
pub enum Purpose {
    /// Add this object to the scene.
    Add(Box<Object>),
    /// Only draw it (the scene has it already).
    Draw,
}

pub struct MeshLoad {
    pub path: PathBuf,
    pub purpose: Purpose,
    /// The share read, in millionths.
    progress: Arc<AtomicU32>,
    result: Receiver<Result<Arc<Model>, MeshFileError>>,
}

impl MeshLoad {
    /// Starts reading `object`'s file (resolved against `base_dir`) into `meshes`.
    pub fn start(
        meshes: &Meshes,
        object: &Object,
        normals: NormalSource,
        base_dir: &Path,
        purpose: Purpose,
        ctx: &egui::Context,
    ) -> MeshLoad {
        let path = object
            .shape
            .mesh_file()
            .map(|m| base_dir.join(&m.path))
            .unwrap_or_default();
        let progress = Arc::new(AtomicU32::new(0));
        let (sender, result) = channel();
        let (meshes, object, base_dir, ctx) = (
            meshes.clone(),
            object.clone(),
            base_dir.to_path_buf(),
            ctx.clone(),
        );
        let shared = progress.clone();
        std::thread::spawn(move || {
            let tell = |share: f32| {
                shared.store((share.clamp(0.0, 1.0) * 1e6) as u32, Ordering::Relaxed);
                ctx.request_repaint();
            };
            let outcome = meshes.get_with_progress(&object, normals, &base_dir, &tell);
            let _ = sender.send(outcome);
            ctx.request_repaint();
        });
        MeshLoad {
            path,
            purpose,
            progress,
            result,
        }
    }

    /// The share read so far, 0 to 1.
    pub fn progress(&self) -> f32 {
        self.progress.load(Ordering::Relaxed) as f32 / 1e6
    }

    /// The model (or why not), once it is read.
    pub fn poll(&self) -> Option<Result<Arc<Model>, MeshFileError>> {
        use std::sync::mpsc::TryRecvError;
        match self.result.try_recv() {
            Ok(outcome) => Some(outcome),
            Err(TryRecvError::Empty) => None,
            Err(TryRecvError::Disconnected) => Some(Err(MeshFileError {
                path: self.path.display().to_string(),
                message: "reading it stopped unexpectedly".into(),
            })),
        }
    }

    /// The file's name, for the status line.
    pub fn name(&self) -> String {
        self.path.file_name().map_or_else(
            || self.path.display().to_string(),
            |n| n.to_string_lossy().into_owned(),
        )
    }
}

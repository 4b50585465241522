//! The shader lab's folder, watched for saves (`notify`: the system's file events, no polling).

use std::path::Path;
use std::sync::mpsc::Sender;
use web_time::Instant;

#[cfg(not(target_arch = "wasm32"))]
use crate::render::shaders::{COMPOSITE_FILE, SCENE_FILE};

/// A folder watched for saves of the shaders while this is held.
#[cfg(not(target_arch = "wasm32"))]
pub(super) struct FolderWatch(notify::RecommendedWatcher);

#[cfg(not(target_arch = "wasm32"))]
impl FolderWatch {
    /// Watches `folder`: each save is sent, and `wake` asked to repaint.
    pub(super) fn start(
        folder: &Path,
        send: Sender<Instant>,
        wake: egui::Context,
    ) -> notify::Result<Self> {
        use notify::Watcher;
        let itself = folder.to_path_buf();
        notify::recommended_watcher(move |event: notify::Result<notify::Event>| {
            let Ok(event) = event else { return };
            // The shaders, or the folder itself (made again after it was deleted: its watch
            // went with it, and `poll` watches it again).
            let ours = event.paths.iter().any(|p| {
                *p == itself
                    || p.file_name()
                        .is_some_and(|n| n == SCENE_FILE || n == COMPOSITE_FILE)
            });
            // Reads do not change a file; everything else (a save, an editor's rename) may.
            if ours && !matches!(event.kind, notify::EventKind::Access(_)) {
                let _ = send.send(Instant::now());
                wake.request_repaint();
            }
        })
        .and_then(|mut w| {
            w.watch(folder, notify::RecursiveMode::NonRecursive)?;
            // Its parent too, to see the folder come back after it is deleted.
            if let Some(parent) = folder.parent().filter(|p| p.is_dir()) {
                let _ = w.watch(parent, notify::RecursiveMode::NonRecursive);
            }
            Ok(FolderWatch(w))
        })
    }

    /// Watches `folder` again (made again after it was deleted, it lost its watch).
    pub(super) fn again(&mut self, folder: &Path) {
        use notify::Watcher;
        let _ = self.0.watch(folder, notify::RecursiveMode::NonRecursive);
    }
}

/// The page has no folders to watch: its shader lab is an editor.
#[cfg(target_arch = "wasm32")]
pub(super) struct FolderWatch;

#[cfg(target_arch = "wasm32")]
impl FolderWatch {
    pub(super) fn start(
        _: &Path,
        _: Sender<Instant>,
        _: egui::Context,
    ) -> Result<Self, &'static str> {
        Err("the web page cannot watch a folder")
    }

    pub(super) fn again(&mut self, _: &Path) {}
}

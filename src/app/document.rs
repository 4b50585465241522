//! The document: the scene being edited (with compare mode's panes, which are edits too), the
//! file it came from, and its undo history. Opening, saving and texturing go through here; the
//! window only says what happened.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use super::history::History;
use crate::assets::TextureSource;
use crate::compare::Compare;
use crate::picture::Metadata;
use crate::render::GpuCache;
use crate::scene::{Camera, Material, Scene};

/// What an action did, for the status line: a message, or why it failed.
pub type Outcome = Result<String, String>;

pub struct Document {
    pub scene: Scene,
    /// Compare mode: panes of the scene, each with its own exponent and shading.
    pub compare: Compare,
    /// The file the scene came from or was saved to: relative textures resolve against its
    /// folder.
    pub path: Option<PathBuf>,
    /// Where "Reset view" puts the camera: the scene's own camera when it was opened.
    pub home_camera: Camera,
    history: History,
}

impl Default for Document {
    fn default() -> Document {
        Document::new(
            Scene::default(),
            Compare::default(),
            None,
            Camera::default(),
        )
    }
}

impl Document {
    pub fn new(
        scene: Scene,
        compare: Compare,
        path: Option<PathBuf>,
        home_camera: Camera,
    ) -> Document {
        Document {
            history: History::new(&scene, &compare),
            scene,
            compare,
            path,
            home_camera,
        }
    }

    /// The folder relative texture paths resolve against.
    pub fn base_dir(&self) -> PathBuf {
        self.path
            .as_deref()
            .and_then(Path::parent)
            .map(Path::to_path_buf)
            .unwrap_or_else(|| PathBuf::from("."))
    }

    /// Opens a scene file, or the scene a lightbench picture (.png) carries; on error the
    /// current scene stays as it was.
    pub fn open(&mut self, path: &Path, gpu: Option<&Arc<GpuCache>>) -> Outcome {
        let is_picture = path
            .extension()
            .is_some_and(|e| e.eq_ignore_ascii_case("png"));
        let read = if is_picture {
            crate::picture::read_metadata(path)
                .map(|m| (m.scene, m.compare))
                .map_err(|e| e.to_string())
        } else {
            Scene::load(path)
                .map(|scene| (scene, None))
                .map_err(|e| e.to_string())
        };
        match read {
            Ok((scene, panes)) => self.adopt(path, scene, panes, is_picture, gpu),
            Err(e) => Err(format!("Cannot open the scene: {e}")),
        }
    }

    /// Opens the scene (and a compare picture's panes) of a picture already read.
    pub fn open_picture(
        &mut self,
        path: &Path,
        metadata: Metadata,
        gpu: Option<&Arc<GpuCache>>,
    ) -> Outcome {
        self.adopt(path, metadata.scene, metadata.compare, true, gpu)
    }

    /// Makes `scene` the current one once every texture of it has loaded; each is decoded
    /// once, here, and handed to the GPU cache, so drawing it decodes nothing again.
    fn adopt(
        &mut self,
        path: &Path,
        scene: Scene,
        panes: Option<Compare>,
        is_picture: bool,
        gpu: Option<&Arc<GpuCache>>,
    ) -> Outcome {
        let dir = path.parent().unwrap_or(Path::new("."));
        for (i, object) in scene.objects.iter().enumerate() {
            if let Material::Texture(spec) = &object.material {
                let source = TextureSource::resolve(spec, dir);
                load_texture(i, &source, gpu).map_err(|e| {
                    let e = e.trim_start_matches(&format!("objects[{i}].material.texture: "));
                    format!(
                        "Cannot open the scene: {}: objects[{i}].material.texture: {e}",
                        path.display()
                    )
                })?;
            }
        }
        self.home_camera = scene.camera.clone();
        self.scene = scene;
        if let Some(compare) = panes {
            self.compare = compare;
        }
        // A picture is not a scene file: saving asks for a new name.
        self.path = (!is_picture).then(|| path.to_path_buf());
        Ok(format!("Opened {}", path.display()))
    }

    /// Saves the scene; textures inside the file's folder are stored relative to it.
    pub fn save(&mut self, path: &Path) -> Outcome {
        let dir = path.parent().unwrap_or(Path::new("."));
        let scene = self.scene.with_texture_paths(&self.base_dir(), Some(dir));
        match crate::output::write_atomically(path, scene.to_json().as_bytes()) {
            Ok(()) => {
                self.scene = scene;
                self.path = Some(path.to_path_buf());
                self.history = History::new(&self.scene, &self.compare);
                Ok(format!("Saved {}", path.display()))
            }
            Err(e) => Err(format!("Cannot save the scene: {e}")),
        }
    }

    /// Gives object `index` the texture at `path`, if it loads.
    pub fn set_texture(
        &mut self,
        index: usize,
        path: &Path,
        gpu: Option<&Arc<GpuCache>>,
    ) -> Outcome {
        if index >= self.scene.objects.len() {
            return Err(format!("There is no object {}", index + 1));
        }
        let absolute = std::path::absolute(path).unwrap_or(path.to_path_buf());
        let (width, height) = load_texture(index, &TextureSource::File(absolute.clone()), gpu)?;
        self.scene.objects[index].material = Material::Texture(absolute.display().to_string());
        Ok(format!("Texture {} ({width}x{height})", path.display()))
    }

    /// Takes back the last edit; whether there was one.
    pub fn undo(&mut self) -> bool {
        self.history.undo(&mut self.scene, &mut self.compare)
    }

    pub fn redo(&mut self) -> bool {
        self.history.redo(&mut self.scene, &mut self.compare)
    }

    pub fn can_undo(&self) -> bool {
        self.history.can_undo()
    }

    pub fn can_redo(&self) -> bool {
        self.history.can_redo()
    }

    /// Makes the current state the start of the history: nothing to undo.
    pub fn forget_history(&mut self) {
        self.history = History::new(&self.scene, &self.compare);
    }

    /// Records this frame's state as one edit if it changed (not while `interacting`).
    pub fn record(&mut self, interacting: bool) {
        self.history.record(&self.scene, &self.compare, interacting);
    }

    /// Puts the camera back where the scene had it.
    pub fn reset_view(&mut self) {
        self.scene.camera.eye = self.home_camera.eye;
        self.scene.camera.target = self.home_camera.target;
        self.scene.camera.up = self.home_camera.up;
    }

    /// The course's scene and light (undoable).
    pub fn reset_to_course(&mut self) {
        self.scene = Scene::default();
        self.home_camera = Camera::default();
    }

    /// Adopts the scene (and panes) of a picture in the gallery (undoable).
    pub fn restore(&mut self, metadata: &Metadata) {
        self.scene = metadata.scene.clone();
        if let Some(compare) = &metadata.compare {
            self.compare = compare.clone();
        }
    }

    /// The scene pane `i` shows: the scene itself unless comparing.
    pub fn pane_scene(&self, i: usize) -> Scene {
        match self.compare.panes.get(i).filter(|_| self.compare.on) {
            Some(pane) => pane.scene(&self.scene),
            None => self.scene.clone(),
        }
    }
}

/// Decodes the texture of `source` once and hands it to the GPU cache (if there is one); its
/// size, or why not.
fn load_texture(
    object: usize,
    source: &TextureSource,
    gpu: Option<&Arc<GpuCache>>,
) -> Result<(u32, u32), String> {
    let image = source.load().map_err(|e| e.to_string())?;
    if let Some(gpu) = gpu {
        gpu.add_texture(object, source, &image)
            .map_err(|e| e.to_string())?;
    }
    Ok(image.dimensions())
}

//! The document: the scene being edited (with compare mode's panes, which are edits too), the
//! file it came from, and its undo history. Opening, saving and texturing go through here; the
//! window only says what happened.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use super::history::History;
use crate::compare::Compare;
use crate::mesh::Meshes;
use crate::picture::Metadata;
use crate::render::{GpuCache, RenderError};
use crate::scene::TextureSource;
use crate::scene::{Camera, Relief, Role, Scene, Surface};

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
    /// The panes' scenes as they were last made, with what they were made of: each is made
    /// through the scene file's parser (50 µs for the course's scene, 12 ms for 1000 objects),
    /// so a frame's several uses share one, made again only when the scene or a pane changes.
    pane_scenes: std::cell::RefCell<Option<(Scene, Compare, Vec<Scene>)>>,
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
            pane_scenes: Default::default(),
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

    /// Makes an opened scene (its textures loaded) the current one.
    pub fn adopt(&mut self, opened: Opened) -> String {
        let message = format!("Opened {}", opened.path.display());
        self.home_camera = opened.scene.camera.clone();
        self.scene = opened.scene;
        if let Some(compare) = opened.panes {
            self.compare = compare;
        }
        // A picture is not a scene file: saving asks for a new name.
        self.path = (!opened.is_picture).then_some(opened.path);
        message
    }

    /// Saves the scene; textures and meshes inside the file's folder are stored relative to it.
    /// The undo history stays: its steps name their files as the saved scene does.
    pub fn save(&mut self, path: &Path) -> Outcome {
        let dir = path.parent().unwrap_or(Path::new("."));
        let base_dir = self.base_dir();
        let relative_to_file = |scene: &Scene| scene.with_file_paths(&base_dir, Some(dir));
        let scene = relative_to_file(&self.scene);
        match crate::output::write_atomically(path, scene.to_json().as_bytes()) {
            Ok(()) => {
                self.scene = scene;
                self.history.rewrite(relative_to_file);
                self.path = Some(path.to_path_buf());
                Ok(format!("Saved {}", path.display()))
            }
            Err(e) => Err(format!("Cannot save the scene: {e}")),
        }
    }

    /// How the picture at `path` is named in the scene (absolute, where the system says) and
    /// the source the renderer resolves that name to: what it is decoded and kept as.
    pub fn picture_source(&self, path: &Path) -> (String, TextureSource) {
        let spec = std::path::absolute(path)
            .unwrap_or(path.to_path_buf())
            .display()
            .to_string();
        let source = TextureSource::resolve(&spec, &self.base_dir());
        (spec, source)
    }

    /// Gives object `index` the texture at `path` (`decoded`: [`super::loading::PictureLoad`]'s), if it
    /// loaded.
    pub fn set_texture(
        &mut self,
        index: usize,
        path: &Path,
        decoded: Decoding,
        gpu: Option<&Arc<GpuCache>>,
    ) -> Outcome {
        if index >= self.scene.objects.len() {
            return Err(format!("There is no object {}", index + 1));
        }
        let (spec, source) = self.picture_source(path);
        let (width, height) =
            keep_texture(index, &source, Role::Colour, decoded, gpu).map_err(of_the_selected)?;
        self.scene.objects[index].material.surface = Surface::Texture(spec);
        Ok(format!("Texture {} ({width}x{height})", path.display()))
    }

    /// Gives object `index` the normal map (`bump` false) or bump map at `path`, if it loads;
    /// the strength and green's convention it had are kept where the kind is the same. A map
    /// that does not load changes nothing.
    pub fn set_relief(
        &mut self,
        index: usize,
        path: &Path,
        bump: bool,
        decoded: Decoding,
        gpu: Option<&Arc<GpuCache>>,
    ) -> Outcome {
        if index >= self.scene.objects.len() {
            return Err(format!("There is no object {}", index + 1));
        }
        let (map, source) = self.picture_source(path);
        let new = if bump {
            Relief::bump(map)
        } else {
            Relief::normal(map)
        };
        let relief = match &self.scene.objects[index].material.relief {
            Some(old) if old.kind.role() == new.kind.role() => Relief {
                map: new.map,
                ..old.clone()
            },
            _ => new,
        };
        let role = relief.kind.role();
        let (width, height) =
            keep_texture(index, &source, role, decoded, gpu).map_err(of_the_selected)?;
        let what = if bump { "Bump map" } else { "Normal map" };
        self.scene.objects[index].material.relief = Some(relief);
        Ok(format!("{what} {} ({width}x{height})", path.display()))
    }

    /// Takes back the last edit; what it changed, if there was one.
    pub fn undo(&mut self) -> Option<String> {
        self.history.undo(&mut self.scene, &mut self.compare)
    }

    /// Makes the last edit taken back again; what it changes, if there was one.
    pub fn redo(&mut self) -> Option<String> {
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

    /// Records this frame's state as one edit if it changed (not while `interacting`);
    /// whether it did.
    pub fn record(&mut self, interacting: bool) -> bool {
        self.history.record(&self.scene, &self.compare, interacting)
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

    /// The scene pane `i` shows in a viewport of `whole` pixels: the scene itself unless
    /// comparing.
    pub fn pane_scene(&self, i: usize, whole: [u32; 2]) -> Scene {
        if !(self.compare.on && i < self.compare.panes.len()) {
            return self.scene.clone();
        }
        // An orbit moves the camera alone: the panes' scenes stay, with the camera now.
        let sets_camera =
            |pane: &crate::compare::Pane| pane.edits.iter().any(|e| e.field.starts_with("camera."));
        let moved_only = !self.compare.panes.iter().any(sets_camera);
        let mut kept = self.pane_scenes.borrow_mut();
        let current = kept.as_ref().is_some_and(|(scene, compare, _)| {
            *compare == self.compare
                && if moved_only {
                    // Where the camera is aside, the same scene (its camera is copied below).
                    super::history::same_edit(scene, &self.scene)
                } else {
                    *scene == self.scene
                }
        });
        if !current {
            let scenes = (0..self.compare.panes.len())
                .map(|i| self.compare.pane_scene(i, &self.scene))
                .collect();
            *kept = Some((self.scene.clone(), self.compare.clone(), scenes));
        }
        let mut scene = kept.as_ref().expect("made above").2[i].clone();
        if moved_only {
            scene.camera = self.scene.camera.clone();
        }
        self.compare.frame(i, scene, whole)
    }
}

/// A scene read from its file (a scene file or a picture), its textures not yet loaded.
pub struct Opened {
    path: PathBuf,
    scene: Scene,
    panes: Option<Compare>,
    is_picture: bool,
    /// What a picture asks for beyond its scene (the window asks the user first); nothing for
    /// a scene file, which the user opened as their own.
    pub asks: crate::picture::Asks,
}

impl Opened {
    /// Reads a scene file, or the scene (and panes) a lightbench picture (.png, .exr) carries.
    pub fn read(path: &Path) -> Result<Opened, String> {
        let opened = if crate::picture::is_picture_name(path) {
            crate::picture::read_metadata(path)
                .map(|m| Opened::of_picture(path, m))
                .map_err(|e| e.to_string())
        } else {
            Scene::load(path)
                .map(|scene| Opened {
                    path: path.to_path_buf(),
                    scene,
                    panes: None,
                    is_picture: false,
                    asks: Default::default(),
                })
                .map_err(|e| e.to_string())
        };
        opened.map_err(|e| format!("Cannot open the scene: {e}"))
    }

    /// The scene of a picture whose metadata was read already.
    pub fn of_picture(path: &Path, metadata: Metadata) -> Opened {
        let asks = crate::picture::Asks {
            // The window draws at its own size, not the capture's.
            drawn_pixels: None,
            ..crate::picture::asks(&metadata, path)
        };
        Opened {
            path: path.to_path_buf(),
            scene: metadata.scene,
            panes: metadata.compare,
            is_picture: true,
            asks,
        }
    }

    pub fn path(&self) -> &Path {
        &self.path
    }

    pub(super) fn textures(&self) -> impl Iterator<Item = (usize, TextureSource, Role)> + '_ {
        let dir = self.path.parent().unwrap_or(Path::new(".")).to_path_buf();
        self.scene
            .objects
            .iter()
            .enumerate()
            .flat_map(move |(i, object)| {
                let pictures: Vec<_> = object.material.pictures(&dir).collect();
                pictures
                    .into_iter()
                    .map(move |(_, source, role)| (i, source, role))
            })
    }

    /// How many pixels its textures have, from their headers (nothing decoded).
    pub fn texture_pixels(&self) -> u64 {
        self.textures()
            .filter_map(|(_, source, _)| crate::assets::dimensions(&source))
            .map(|(w, h)| w as u64 * h as u64)
            .sum()
    }

    /// Whether it has mesh objects, whose files are read before it opens.
    pub fn has_meshes(&self) -> bool {
        self.scene
            .objects
            .iter()
            .any(|o| o.shape.mesh_file().is_some())
    }

    /// Reads each mesh file into `meshes` and decodes each texture once into the GPU cache,
    /// so drawing reads nothing again. The first that fails is the error. A step a file (the web
    /// page draws between them: `pace`).
    pub async fn load_assets(
        &self,
        gpu: Option<&Arc<GpuCache>>,
        meshes: &Meshes,
        pace: &mut crate::guard::Pace,
    ) -> Result<(), String> {
        let dir = self.path.parent().unwrap_or(Path::new("."));
        let normals = self.scene.normals;
        for (i, object) in self.scene.objects.iter().enumerate() {
            if object.shape.mesh_file().is_some() {
                // Opened again: a file that failed before may be fixed now.
                meshes.forget_failure(object, normals, dir);
                let read = meshes.read(object, normals, dir, |_| {}).await;
                read.map_err(|e| {
                    format!(
                        "Cannot open the scene: {}: objects[{i}].path: {e}",
                        self.path.display()
                    )
                })?;
                pace.breathe().await;
            }
        }
        for (i, source, role) in self.textures() {
            load_texture(i, &source, role, gpu)
                .await
                .map_err(|e| format!("Cannot open the scene: {}: {e}", self.path.display()))?;
            pace.breathe().await;
        }
        Ok(())
    }
}

/// A scene being opened on a thread of its own: its textures are large, or it has meshes, and
/// reading them on the UI thread would stop the window.
pub struct Opening {
    pub path: PathBuf,
    result: std::sync::mpsc::Receiver<Result<Opened, String>>,
}

impl Opening {
    pub fn start(
        opened: Opened,
        gpu: Option<Arc<GpuCache>>,
        meshes: Meshes,
        ctx: egui::Context,
    ) -> Opening {
        let (sender, result) = std::sync::mpsc::channel();
        let path = opened.path.clone();
        crate::guard::spawn_in_steps(move |mut pace| async move {
            let loaded = opened.load_assets(gpu.as_ref(), &meshes, &mut pace).await;
            let _ = sender.send(loaded.map(|()| opened));
            ctx.request_repaint();
        });
        Opening { path, result }
    }

    /// The opened scene, once its textures have loaded.
    pub fn poll(&self) -> Option<Result<Opened, String>> {
        self.result.try_recv().ok()
    }
}

/// A picture's error for the status line, where the object is the selected one: the file and
/// why are what to say.
fn of_the_selected(e: RenderError) -> String {
    match e {
        RenderError::Texture { source, .. } => source.to_string(),
        other => other.to_string(),
    }
}

/// Decodes the texture of `source` once (in the web page a large file by its worker) and
/// hands it to the GPU cache (if there is one); its size, or why not.
async fn load_texture(
    object: usize,
    source: &TextureSource,
    role: Role,
    gpu: Option<&Arc<GpuCache>>,
) -> Result<(u32, u32), RenderError> {
    let decoded = crate::render::decode_off_page(source, role).await;
    keep_texture(object, source, role, decoded, gpu)
}

/// A picture decoded, or why not.
pub type Decoding = Result<crate::render::Decoded, crate::assets::TextureError>;

/// Hands a texture decoded (or why not) to the GPU cache (if there is one): its size.
fn keep_texture(
    object: usize,
    source: &TextureSource,
    role: Role,
    decoded: Decoding,
    gpu: Option<&Arc<GpuCache>>,
) -> Result<(u32, u32), RenderError> {
    let decoded = decoded.map_err(|source| RenderError::Texture {
        object,
        field: role.field(),
        source,
    })?;
    if let Some(gpu) = gpu {
        gpu.add_texture(object, source, role, &decoded)?;
    }
    Ok(decoded.dimensions())
}

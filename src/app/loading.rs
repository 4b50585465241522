//! What the window reads in the background so that it keeps drawing: a scene being opened
//! (with its meshes and large textures), mesh files, with progress (one being added, or one the
//! scene needs and the mesh cache does not hold: an edited normals setting, an undo back to a
//! mesh read long ago), and a picture given to an object.

use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::sync::atomic::{AtomicU32, Ordering};
use std::sync::mpsc::{Receiver, channel};

use super::Workbench;
use crate::mesh::{MeshFileError, Meshes, Model};
use crate::scene::{MeshFile, NormalSource, Object, Shape, ShapeKind, Surface};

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
        // On a thread of its own; in the web page by its mesh worker, the page drawing.
        crate::guard::spawn_in_steps(move |_| async move {
            let asking = ctx.clone();
            let tell = move |share: f32| {
                shared.store((share.clamp(0.0, 1.0) * 1e6) as u32, Ordering::Relaxed);
                asking.request_repaint();
            };
            let outcome = meshes.read(&object, normals, &base_dir, tell).await;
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
            Err(TryRecvError::Disconnected) => Some(Err(MeshFileError::at(&self.path)(
                "reading it stopped unexpectedly".into(),
            ))),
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

/// A picture given to an object (Load texture…, Load map…, one dropped on it) being decoded
/// where it does not hold the window: on a thread of its own; in the web page by its worker.
pub struct PictureLoad {
    pub object: usize,
    pub path: PathBuf,
    /// None: the object's texture; Some(bump): its bump map (true) or normal map.
    pub relief: Option<bool>,
    result: std::sync::mpsc::Receiver<super::document::Decoding>,
}

impl PictureLoad {
    /// Starts decoding the picture at `path` for object `object` of `document`.
    pub fn start(
        document: &super::document::Document,
        object: usize,
        path: &Path,
        relief: Option<bool>,
        ctx: &egui::Context,
    ) -> Self {
        let role = match relief {
            None => crate::scene::Role::Colour,
            Some(true) => crate::scene::Role::Heights,
            Some(false) => crate::scene::Role::Normals,
        };
        let (_, source) = document.picture_source(path);
        let (sender, result) = std::sync::mpsc::channel();
        let ctx = ctx.clone();
        crate::guard::spawn_in_steps(move |_| async move {
            let _ = sender.send(crate::render::decode_off_page(&source, role).await);
            ctx.request_repaint();
        });
        PictureLoad {
            object,
            path: path.to_path_buf(),
            relief,
            result,
        }
    }

    /// The picture decoded (or why not), once it is.
    pub fn poll(&self) -> Option<super::document::Decoding> {
        use std::sync::mpsc::TryRecvError;
        match self.result.try_recv() {
            Ok(decoded) => Some(decoded),
            Err(TryRecvError::Empty) => None,
            Err(TryRecvError::Disconnected) => Some(Err(crate::assets::TextureError::Decode {
                path: self.path.display().to_string(),
                message: "decoding it stopped unexpectedly".into(),
            })),
        }
    }
}

/// Adding meshes, and reading those the scene needs, on the window's side.
impl Workbench {
    /// Reads the mesh file at `path` in the background, then adds it to the scene; or says
    /// why not and keeps the scene as it was.
    pub fn add_mesh(&mut self, path: &std::path::Path) {
        if let Some(load) = &self.mesh_load {
            return self.report(Err(format!(
                "Still reading {}: add {} when it is done",
                load.name(),
                path.display()
            )));
        }
        if self.document.scene.objects.len() >= crate::limits::MAX_OBJECTS {
            return self.report(Err(format!(
                "A scene has at most {} objects: remove one to add {}",
                crate::limits::MAX_OBJECTS,
                path.display()
            )));
        }
        let absolute = std::path::absolute(path).unwrap_or(path.to_path_buf());
        let mut object = Object::new(ShapeKind::Mesh, glam::Vec3::ZERO, Surface::default());
        object.shape = Shape::Mesh(MeshFile {
            path: absolute.display().to_string(),
            ..Default::default()
        });
        let (normals, base_dir) = (self.document.scene.normals, self.document.base_dir());
        // A file that failed before may be fixed now: read it again.
        self.meshes.forget_failure(&object, normals, &base_dir);
        let load = MeshLoad::start(
            &self.meshes,
            &object,
            normals,
            &base_dir,
            Purpose::Add(Box::new(object.clone())),
            &self.ctx,
        );
        self.report(Ok(format!("Reading {}…", load.name())));
        self.mesh_load = Some(load);
    }

    /// Takes in a mesh read in the background; starts reading one the scene needs and the
    /// mesh cache does not hold (the viewport keeps its last image until it is there).
    pub(super) fn mesh_loads(&mut self) {
        if let Some(outcome) = self.mesh_load.as_ref().and_then(MeshLoad::poll) {
            let load = self.mesh_load.take().expect("polled above");
            match (load.purpose, outcome) {
                (Purpose::Add(object), Ok(model)) => self.adopt_mesh(*object, &model),
                (Purpose::Add(_), Err(e)) => self.report(Err(format!("Cannot add the mesh: {e}"))),
                (Purpose::Draw, Ok(_)) => {}
                (Purpose::Draw, Err(e)) => self.report(Err(format!("Cannot draw {e}"))),
            }
        }
        if self.mesh_load.is_some() {
            return;
        }
        let doc = &self.document;
        let base_dir = doc.base_dir();
        let waiting = doc
            .scene
            .objects
            .iter()
            .find(|o| !self.meshes.ready(o, doc.scene.normals, &base_dir));
        if let Some(object) = waiting {
            self.mesh_load = Some(MeshLoad::start(
                &self.meshes,
                object,
                doc.scene.normals,
                &base_dir,
                Purpose::Draw,
                &self.ctx,
            ));
        }
    }

    /// Decodes a picture for object `index` off the UI thread (a later one given meanwhile
    /// takes its place); [`Workbench::picture_loads`] gives it to the object.
    pub(super) fn load_picture(
        &mut self,
        index: usize,
        path: &std::path::Path,
        relief: Option<bool>,
    ) {
        self.picture_load = Some(PictureLoad::start(
            &self.document,
            index,
            path,
            relief,
            &self.ctx,
        ));
        let name = path.file_name().map_or(path, std::path::Path::new);
        self.report(Ok(format!("Decoding {}…", name.display())));
    }

    /// A picture decoded for an object, given to it (or why not said).
    pub(super) fn picture_loads(&mut self) {
        let Some(decoded) = self.picture_load.as_ref().and_then(|l| l.poll()) else {
            return;
        };
        let load = self.picture_load.take().expect("polled above");
        let gpu = self.gpu.as_ref();
        let outcome = match load.relief {
            None => self
                .document
                .set_texture(load.object, &load.path, decoded, gpu),
            Some(bump) => self
                .document
                .set_relief(load.object, &load.path, bump, decoded, gpu),
        };
        self.report(outcome);
    }

    /// Adds a mesh object whose file has been read, with the file's materials if it has any.
    fn adopt_mesh(&mut self, mut object: Object, model: &Model) {
        let materials = model.parts.iter().filter(|p| p.material.is_some()).count();
        if let Shape::Mesh(mesh) = &mut object.shape {
            mesh.file_materials = materials > 0;
        }
        let name = std::path::Path::new(object.shape.mesh_file().map_or("", |m| m.path.as_str()))
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_default();
        let scene = &mut self.document.scene;
        // In view, on no other object (a fitted mesh fills the unit box).
        let [w, h] = self.view.viewport_px.map(|s| s.max(1) as f32);
        object.position = scene.free_place(&object.shape, w / h);
        scene.objects.push(object);
        self.view.selected = Some(scene.objects.len() - 1);
        let mut said = format!(
            "Added {name}: {} triangles, {}",
            model.triangles(),
            match materials {
                0 => "the Material panel's material".to_string(),
                1 => "its file's material".to_string(),
                n => format!("{n} materials from its file"),
            }
        );
        for warning in &model.warnings {
            said.push_str("; ");
            said.push_str(warning);
        }
        self.report(Ok(said));
    }
}

/// Opening scenes, on a thread of their own where they have meshes or large textures.
impl Workbench {
    /// Opens a scene file, or the scene a lightbench capture (.png) carries; or says why not
    /// and keeps the current scene.
    pub fn open_scene(&mut self, path: &std::path::Path) {
        match super::document::Opened::read(path) {
            Ok(opened) => self.open(opened),
            Err(e) => self.report(Err(e)),
        }
    }

    /// Loads an opened scene's meshes and textures, on a thread of its own when it has meshes or large textures (the
    /// window keeps drawing the current scene meanwhile), then makes it the current scene.
    pub(super) fn open(&mut self, opened: super::document::Opened) {
        if !opened.asks.is_empty() {
            self.asking = Some(opened);
            return;
        }
        // In the web page every scene with textures: its pictures are decoded by its worker,
        // which is waited for, never at once (their headers need not be read first).
        let textures_apart = cfg!(target_arch = "wasm32") && opened.textures().next().is_some()
            || opened.texture_pixels() > crate::limits::DECODE_IN_BACKGROUND_PIXELS;
        if textures_apart || opened.has_meshes() {
            let what = match (opened.has_meshes(), textures_apart) {
                (true, true) => "reading its meshes, decoding its textures",
                (true, false) => "reading its meshes",
                _ => "decoding its textures",
            };
            let message = format!("Opening {}: {what}…", opened.path().display());
            self.opening = Some(super::document::Opening::start(
                opened,
                self.gpu.clone(),
                self.meshes.clone(),
                self.ctx.clone(),
            ));
            return self.report(Ok(message));
        }
        let loaded = crate::guard::at_once(opened.load_assets(
            self.gpu.as_ref(),
            &self.meshes,
            &mut crate::guard::Pace::never(),
        ));
        let outcome = loaded.map(|()| opened);
        self.adopt(outcome);
    }

    pub(super) fn adopt(&mut self, opened: Result<super::document::Opened, String>) {
        let outcome = opened.map(|opened| self.document.adopt(opened));
        if outcome.is_ok() {
            self.view.selected = None;
        }
        self.report(outcome);
    }

    /// Whether a scene is being opened, a mesh read or a picture decoded, in the background.
    pub fn opening(&self) -> bool {
        self.opening.is_some() || self.mesh_load.is_some() || self.picture_load.is_some()
    }

    /// A scene opened in the background that has come in, made the current one.
    pub(super) fn scene_opened(&mut self) {
        if let Some(opened) = self
            .opening
            .as_ref()
            .and_then(super::document::Opening::poll)
        {
            self.opening = None;
            self.adopt(opened);
            if std::mem::take(&mut self.forget_history_when_open) {
                self.document.forget_history();
            }
        }
    }
}

//! The shader lab: the workbench draws with the WGSL of a folder the user edits, reloaded on
//! every save. The folder is watched (`notify`: the system's file events, no polling); a save
//! is checked with naga and the pipelines are made again on a thread; an error is shown with
//! its line and a caret while the last good shader keeps drawing.

use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::sync::mpsc::{Receiver, Sender, channel};
use std::time::Duration;
use web_time::Instant;

use crate::render::GpuCache;
use crate::render::shaders::{self, COMPOSITE_FILE, SCENE_FILE, ShaderError};

/// What a reload on the thread gives back.
struct Reloaded {
    scene: Result<(), ShaderError>,
    /// composite.wgsl's text, checked (the UI thread makes its pipeline); None where the
    /// folder has none.
    composite: Option<Result<String, ShaderError>>,
    /// When the save was seen.
    saved: Instant,
}

#[derive(Default)]
pub struct ShaderLab {
    /// The lab's window is shown.
    pub open: bool,
    /// The folder drawn from; None: the built-in shaders, or a picture's.
    pub folder: Option<PathBuf>,
    /// The picture whose own shader draws, where the user opened one trusting it.
    pub picture: Option<PathBuf>,
    /// The last save's problem (the shader before it keeps drawing).
    pub error: Option<ShaderError>,
    /// The last reload, said in the window ("reloaded in 40 ms").
    pub said: Option<String>,
    /// From a save seen to the shader in use, the last time.
    pub last_reload: Option<Duration>,
    /// A save seen and its reload not done yet: the frame after it is the new image.
    pub reloading: bool,
    watcher: Option<FolderWatch>,
    saves: Option<Receiver<Instant>>,
    results: Option<(Sender<Reloaded>, Receiver<Reloaded>)>,
    /// Another save came while a reload ran: one more after it.
    again: Option<Instant>,
}

impl ShaderLab {
    /// Draws from `folder` from now on, watching it; the built-in shaders are written there
    /// first where it has none (`write`, "Edit in folder…"). Errors are the lab's to show.
    pub fn use_folder(
        &mut self,
        folder: &Path,
        write: bool,
        cache: &Arc<GpuCache>,
        ctx: &egui::Context,
    ) {
        self.stop_watching();
        if write && let Err(e) = shaders::write_builtin(folder) {
            self.error = Some(ShaderError {
                file: folder.display().to_string(),
                at: None,
                message: format!("cannot write the shaders there: {e}"),
            });
            return;
        }
        let (send, saves) = channel();
        let folder = &std::path::absolute(folder).unwrap_or_else(|_| folder.to_path_buf());
        let watched = FolderWatch::start(folder, send, ctx.clone());
        match watched {
            Ok(watcher) => self.watcher = Some(watcher),
            // Still used, read once: the error says it will not follow saves.
            Err(e) => {
                log::warn!("cannot watch {}: {e}", folder.display());
                self.said = Some(format!(
                    "cannot watch the folder ({e}): saves are not followed"
                ));
            }
        }
        self.saves = Some(saves);
        self.folder = Some(folder.to_path_buf());
        self.reload(cache, ctx, Instant::now());
    }

    fn stop_watching(&mut self) {
        self.watcher = None;
        self.saves = None;
        self.again = None;
    }

    /// Draws with the scene shader `picture` carries (the user trusts it), made on a thread as
    /// a reload is; the folder, if any, is watched no more.
    pub fn use_picture_shader(
        &mut self,
        picture: &Path,
        shader: shaders::CustomShader,
        cache: &Arc<GpuCache>,
        ctx: &egui::Context,
    ) {
        self.stop_watching();
        self.folder = None;
        self.picture = Some(picture.to_path_buf());
        self.reloading = true;
        let (send, _) = self.results.get_or_insert_with(channel);
        let send = send.clone();
        let (cache, ctx) = (cache.clone(), ctx.clone());
        let saved = Instant::now();
        crate::guard::spawn(move || {
            let scene = cache.set_scene_shader(Some(shader));
            let _ = send.send(Reloaded {
                scene,
                composite: None,
                saved,
            });
            ctx.request_repaint();
        });
    }

    /// The built-in shaders again; the folder is left as it is.
    pub fn back_to_builtin(
        &mut self,
        cache: &Arc<GpuCache>,
        set_composite: &mut dyn FnMut(Option<&str>) -> Result<(), ShaderError>,
    ) {
        self.stop_watching();
        self.folder = None;
        self.picture = None;
        self.error = None;
        self.said = Some("the built-in shaders".into());
        if let Err(e) = cache.set_scene_shader(None) {
            self.error = Some(e);
        }
        let _ = set_composite(None);
    }

    /// Starts making the folder's shaders on a thread (one at a time; a save during it is
    /// reloaded after it).
    fn reload(&mut self, cache: &Arc<GpuCache>, ctx: &egui::Context, saved: Instant) {
        let Some(folder) = self.folder.clone() else {
            return;
        };
        if self.reloading {
            self.again = Some(saved);
            return;
        }
        self.reloading = true;
        let (send, _) = self.results.get_or_insert_with(channel);
        let send = send.clone();
        let (cache, ctx) = (cache.clone(), ctx.clone());
        crate::guard::spawn(move || {
            let scene = shaders::custom_from(&folder).and_then(|c| cache.set_scene_shader(Some(c)));
            let composite = folder
                .join(COMPOSITE_FILE)
                .exists()
                .then(|| shaders::read(&folder, COMPOSITE_FILE));
            let _ = send.send(Reloaded {
                scene,
                composite,
                saved,
            });
            ctx.request_repaint();
        });
    }

    /// Once a frame: starts a reload for the saves seen, and takes in the reloads done (the
    /// composite's pipeline is made here, by `set_composite`, only when one came in). Returns
    /// the time from a save
    /// to its shader in use, when one came in.
    pub fn poll(
        &mut self,
        cache: &Arc<GpuCache>,
        ctx: &egui::Context,
        set_composite: &mut dyn FnMut(Option<&str>) -> Result<(), ShaderError>,
    ) -> Option<Duration> {
        let latest = self.saves.as_ref().and_then(|r| r.try_iter().last());
        if let Some(saved) = latest {
            // A folder deleted and made again lost its watch: watching it again costs nothing
            // where it has one.
            if let (Some(watcher), Some(folder)) = (&mut self.watcher, &self.folder)
                && folder.is_dir()
            {
                watcher.again(folder);
            }
            self.reload(cache, ctx, saved);
        }
        let done = self.results.as_ref().and_then(|(_, r)| r.try_iter().last());
        let done = done?;
        self.reloading = false;
        let mut error = done.scene.err();
        if let Some(Ok(source)) = &done.composite
            && let Err(e) = set_composite(Some(source))
        {
            error.get_or_insert(e);
        }
        if let Some(Err(e)) = done.composite {
            error.get_or_insert(e);
        }
        let took = done.saved.elapsed();
        self.said = Some(match &error {
            Some(_) => "the last good shader keeps drawing".into(),
            None => format!("reloaded in {:.0} ms", took.as_secs_f64() * 1e3),
        });
        if error.is_none() {
            self.last_reload = Some(took);
        }
        self.error = error;
        if let Some(saved) = self.again.take() {
            self.reload(cache, ctx, saved);
        }
        self.error.is_none().then_some(took)
    }

    /// The lab's window.
    pub fn window(&mut self, ctx: &egui::Context) -> Option<LabAction> {
        let mut action = None;
        let mut open = self.open;
        egui::Window::new("Shader lab")
            .open(&mut open)
            .default_width(460.0)
            .default_pos([16.0, 48.0])
            .show(ctx, |ui| {
                match (&self.folder, &self.picture) {
                    (Some(folder), _) => {
                        ui.label(format!("Drawing with the shaders in {}", folder.display()));
                        ui.weak("Each save is checked and reloaded; the built-in formula's predictions (the inspector) no longer describe what is drawn.");
                    }
                    (None, Some(picture)) => {
                        ui.label(format!(
                            "Drawing with the scene shader {} carries",
                            picture.display()
                        ));
                    }
                    (None, None) => {
                        ui.label("Drawing with the built-in shaders.");
                    }
                }
                ui.horizontal(|ui| {
                    if ui
                        .button("Edit in folder…")
                        .on_hover_text(format!(
                            "Write {SCENE_FILE} and {COMPOSITE_FILE} into a folder (keeping any there) and draw with them; every save reloads"
                        ))
                        .clicked()
                    {
                        action = Some(LabAction::EditInFolder);
                    }
                    if ui
                        .add_enabled(
                            self.folder.is_some() || self.picture.is_some(),
                            egui::Button::new("Back to built-in"),
                        )
                        .clicked()
                    {
                        action = Some(LabAction::BackToBuiltIn);
                    }
                });
                if let Some(said) = &self.said {
                    ui.weak(said);
                }
                if let Some(error) = &self.error {
                    ui.colored_label(egui::Color32::from_rgb(255, 110, 100), error.to_string());
                    if let Some(caret) = error.caret() {
                        ui.label(
                            egui::RichText::new(caret)
                                .monospace()
                                .color(egui::Color32::from_rgb(255, 170, 160)),
                        );
                    }
                }
            });
        self.open = open;
        action
    }
}

/// What the lab's window asks the workbench to do.
pub enum LabAction {
    EditInFolder,
    BackToBuiltIn,
}

impl super::Workbench {
    /// The shader lab's reloads done, its window and what it asks for.
    pub(super) fn shader_lab_ui(&mut self, ctx: &egui::Context) {
        let Some(gpu) = self.gpu.clone() else { return };
        // The viewport's composite pipeline, made again only when a shader for it comes in
        // (egui's renderer is locked then, not every frame).
        let render_state = self.render_state.clone();
        let mut set_composite = |source: Option<&str>| -> Result<(), ShaderError> {
            let Some(render_state) = &render_state else {
                return Ok(());
            };
            let mut renderer = render_state.renderer.write();
            match renderer
                .callback_resources
                .get_mut::<super::viewport::ViewportResources>()
            {
                Some(viewport) => viewport.set_composite(source),
                None => Ok(()),
            }
        };
        // A shader the checks passed that the GPU refused for a pipeline made later (the
        // built-in one draws since): said, and the lab shows why.
        if let Some(failure) = gpu.take_shader_failure() {
            self.shader_lab.error = Some(failure.clone());
            self.shader_lab.said = Some("the built-in shader draws".into());
            self.shader_lab.picture = None;
            self.shader_lab.open = true;
            self.report(Err(format!(
                "The scene shader failed, and the built-in one draws: {failure}"
            )));
        }
        if self.shader_lab.folder.is_some() || self.shader_lab.reloading {
            let reloaded = self.shader_lab.poll(&gpu, ctx, &mut set_composite);
            // `--stats`: this frame draws the new shader's image.
            if let (Some(took), Some(_)) = (reloaded, &self.stats) {
                println!(
                    "shader reloaded: {:.1} ms from the save to the frame drawing it",
                    took.as_secs_f64() * 1e3
                );
            }
        }
        if !self.shader_lab.open {
            return;
        }
        match self.shader_lab.window(ctx) {
            Some(LabAction::EditInFolder) => {
                self.ask_for_file(super::file_request::FileRequest::ShaderFolder)
            }
            Some(LabAction::BackToBuiltIn) => {
                self.shader_lab.back_to_builtin(&gpu, &mut set_composite)
            }
            None => {}
        }
    }
}

/// A folder watched for saves of the shaders while this is held.
#[cfg(not(target_arch = "wasm32"))]
struct FolderWatch(notify::RecommendedWatcher);

#[cfg(not(target_arch = "wasm32"))]
impl FolderWatch {
    /// Watches `folder`: each save is sent, and `wake` asked to repaint.
    fn start(folder: &Path, send: Sender<Instant>, wake: egui::Context) -> notify::Result<Self> {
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
    fn again(&mut self, folder: &Path) {
        use notify::Watcher;
        let _ = self.0.watch(folder, notify::RecursiveMode::NonRecursive);
    }
}

/// The page has no folders to watch: its shader lab is an editor.
#[cfg(target_arch = "wasm32")]
struct FolderWatch;

#[cfg(target_arch = "wasm32")]
impl FolderWatch {
    fn start(_: &Path, _: Sender<Instant>, _: egui::Context) -> Result<Self, &'static str> {
        Err("the web page cannot watch a folder")
    }

    fn again(&mut self, _: &Path) {}
}

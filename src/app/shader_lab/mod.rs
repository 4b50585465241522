//! The shader lab: the workbench draws with WGSL the user edits, in a folder (reloaded on
//! every save) or in the lab's own editor (drawn on Apply; the web page's only way). The folder
//! is watched (`notify`: the system's file events, no polling); a save or an Apply is checked
//! with naga and the pipelines are made again on a thread; an error is shown with its line and
//! a caret while the last good shader keeps drawing.

use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::sync::mpsc::{Receiver, Sender, channel};
use std::time::Duration;
use web_time::Instant;

mod editor;
mod watch;

use editor::{ERROR_COLOUR, editor};
pub use editor::{EditedFile, Edits};
use watch::FolderWatch;

use crate::render::GpuCache;
use crate::render::shaders::{self, COMPOSITE_FILE, CustomShader, SCENE_FILE, ShaderError};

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
    /// The editor's texts (kept in the session), once it has been opened.
    pub edits: Option<Edits>,
    /// The editor is shown in the lab's window.
    pub editing: bool,
    /// The editor's texts draw (its last Apply that passed).
    pub from_editor: bool,
    /// An Apply's error just came: the editor shows its line once.
    show_error_line: bool,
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
        self.from_editor = false;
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
        self.from_editor = false;
        self.picture = Some(picture.to_path_buf());
        let cache_for_work = cache.clone();
        self.start(ctx, Instant::now(), move || {
            (cache_for_work.set_scene_shader(Some(shader)), None)
        });
    }

    /// Opens the editor (its texts, once: what draws now, the folder's or the picture's
    /// shader or the built-in ones) or closes it, keeping what was typed.
    pub fn toggle_editor(&mut self, cache: &GpuCache) {
        self.editing = !self.editing;
        if self.edits.is_some() {
            return;
        }
        let mut edits = Edits::default();
        if let Some(custom) = cache.custom_shader() {
            edits.scene = custom.source;
        }
        if let Some(Ok(composite)) = self
            .folder
            .as_ref()
            .map(|f| shaders::read(f, COMPOSITE_FILE))
        {
            edits.composite = composite;
        }
        self.edits = Some(edits);
    }

    /// Draws with the editor's texts: both checked with naga, the scene's pipelines made on a
    /// thread; an error keeps the shader in use. The folder, if any, is watched no more.
    pub fn apply_edits(&mut self, cache: &Arc<GpuCache>, ctx: &egui::Context) {
        let Some(edits) = self.edits.clone() else {
            return;
        };
        if self.reloading {
            return;
        }
        self.stop_watching();
        self.folder = None;
        self.picture = None;
        self.from_editor = true;
        let cache_for_work = cache.clone();
        self.start(ctx, Instant::now(), move || {
            let scene = cache_for_work.set_scene_shader(Some(CustomShader::edited(edits.scene)));
            let composite =
                shaders::check(COMPOSITE_FILE, &edits.composite).map(|_| edits.composite);
            (scene, Some(composite))
        });
    }

    /// Makes a shader on a thread (`make`: the scene's result, and the composite's text
    /// checked where there is one); `poll` takes it in.
    fn start(
        &mut self,
        ctx: &egui::Context,
        saved: Instant,
        make: impl FnOnce() -> (Result<(), ShaderError>, Option<Result<String, ShaderError>>)
        + Send
        + 'static,
    ) {
        self.reloading = true;
        let (send, _) = self.results.get_or_insert_with(channel);
        let send = send.clone();
        let ctx = ctx.clone();
        crate::guard::spawn(move || {
            let (scene, composite) = make();
            let _ = send.send(Reloaded {
                scene,
                composite,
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
        self.from_editor = false;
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
        let cache_for_work = cache.clone();
        self.start(ctx, saved, move || {
            let scene = shaders::custom_from(&folder)
                .and_then(|c| cache_for_work.set_scene_shader(Some(c)));
            let composite = folder
                .join(COMPOSITE_FILE)
                .exists()
                .then(|| shaders::read(&folder, COMPOSITE_FILE));
            (scene, composite)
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
        self.show_error_line = self.from_editor && error.is_some();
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
        // With the editor a window of its own size (egui keeps a window's size once shown).
        let (id, size) = match self.editing {
            true => ("shader lab, editing", [680.0, 620.0]),
            false => ("shader lab", [460.0, 0.0]),
        };
        egui::Window::new("Shader lab")
            .id(egui::Id::unique(id))
            .open(&mut open)
            .default_size(size)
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
                    (None, None) if self.from_editor => {
                        ui.label("Drawing with the editor's shaders.");
                        ui.weak("Apply draws what is typed; the built-in formula's predictions (the inspector) no longer describe what is drawn.");
                    }
                    (None, None) => {
                        ui.label("Drawing with the built-in shaders.");
                    }
                }
                ui.horizontal(|ui| {
                    if ui
                        .selectable_label(self.editing, "Edit here")
                        .on_hover_text(format!(
                            "Edit {SCENE_FILE} and {COMPOSITE_FILE} in this window; Apply (Ctrl+Enter) checks and draws them"
                        ))
                        .clicked()
                    {
                        action = Some(LabAction::ToggleEditor);
                    }
                    // The page has no folders: its editor is its lab.
                    if cfg!(not(target_arch = "wasm32"))
                        && ui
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
                            self.folder.is_some() || self.picture.is_some() || self.from_editor,
                            egui::Button::new("Back to built-in"),
                        )
                        .on_hover_text("Draw with the built-in shaders (the editor keeps its text)")
                        .clicked()
                    {
                        action = Some(LabAction::BackToBuiltIn);
                    }
                });
                if let Some(said) = &self.said {
                    ui.weak(said);
                }
                if let Some(error) = &self.error {
                    ui.colored_label(ERROR_COLOUR, error.to_string());
                    if let Some(caret) = error.caret() {
                        ui.label(
                            egui::RichText::new(caret)
                                .monospace()
                                .color(egui::Color32::from_rgb(255, 170, 160)),
                        );
                    }
                }
                if let (true, Some(edits)) = (self.editing, &mut self.edits) {
                    ui.separator();
                    let marked = self.error.as_ref().filter(|_| self.from_editor);
                    let show = std::mem::take(&mut self.show_error_line);
                    if editor(ui, edits, marked, show, self.reloading) {
                        action = Some(LabAction::Apply);
                    }
                }
            });
        self.open = open;
        action
    }
}

/// What the lab's window asks the workbench to do.
pub enum LabAction {
    ToggleEditor,
    Apply,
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
            Some(LabAction::ToggleEditor) => self.shader_lab.toggle_editor(&gpu),
            Some(LabAction::Apply) => self.shader_lab.apply_edits(&gpu, ctx),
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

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

use serde::{Deserialize, Serialize};

use crate::render::GpuCache;
use crate::render::shaders::{
    self, COMPOSITE_FILE, COMPOSITE_WGSL, CustomShader, SCENE_FILE, SCENE_WGSL, ShaderError,
};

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

/// Which of the two shaders the editor shows.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum EditedFile {
    #[default]
    Scene,
    Composite,
}

impl EditedFile {
    pub fn name(self) -> &'static str {
        match self {
            EditedFile::Scene => SCENE_FILE,
            EditedFile::Composite => COMPOSITE_FILE,
        }
    }
}

/// The shaders as typed in the lab's editor; the session keeps them, applied or not.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct Edits {
    pub scene: String,
    pub composite: String,
    #[serde(default)]
    pub showing: EditedFile,
}

impl Default for Edits {
    fn default() -> Self {
        Edits {
            scene: SCENE_WGSL.into(),
            composite: COMPOSITE_WGSL.into(),
            showing: EditedFile::Scene,
        }
    }
}

impl Edits {
    pub fn text_mut(&mut self, file: EditedFile) -> &mut String {
        match file {
            EditedFile::Scene => &mut self.scene,
            EditedFile::Composite => &mut self.composite,
        }
    }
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

const ERROR_COLOUR: egui::Color32 = egui::Color32::from_rgb(255, 110, 100);

/// The editor: a tab for each shader, Apply, and the text with its line numbers, the line of
/// `error` marked (and scrolled to, with its file's tab, where `show_error`). Whether Apply was
/// asked for (its button or Ctrl+Enter).
fn editor(
    ui: &mut egui::Ui,
    edits: &mut Edits,
    error: Option<&ShaderError>,
    show_error: bool,
    busy: bool,
) -> bool {
    if show_error
        && let Some(error) = error
        && let Some(file) = [EditedFile::Scene, EditedFile::Composite]
            .into_iter()
            .find(|f| error.file.ends_with(f.name()))
    {
        edits.showing = file;
    }
    let mut apply = false;
    // The tab of the file shown names the text box (for screen readers).
    let mut tab = None;
    ui.horizontal(|ui| {
        for file in [EditedFile::Scene, EditedFile::Composite] {
            let response = ui.selectable_value(&mut edits.showing, file, file.name());
            if edits.showing == file {
                tab = Some(response.id);
            }
        }
        ui.separator();
        apply |= ui
            .add_enabled(!busy, egui::Button::new("Apply").shortcut_text("Ctrl+Enter"))
            .on_hover_text("Check both shaders with naga and draw with them; on an error the last good shader keeps drawing")
            .clicked();
        if busy {
            ui.spinner();
            ui.weak("making the pipelines…");
        }
    });
    let id = ui.make_persistent_id("shader lab editor");
    if !busy
        && ui.memory(|m| m.has_focus(id))
        && ui.input_mut(|i| i.consume_key(egui::Modifiers::COMMAND, egui::Key::Enter))
    {
        apply = true;
    }
    let file = edits.showing;
    let marked = error
        .filter(|e| e.file.ends_with(file.name()))
        .and_then(|e| e.at.as_ref())
        .map(|at| at.0 as usize);
    let text = edits.text_mut(file);
    let font = egui::TextStyle::Monospace.resolve(ui.style());
    let lines = text.split('\n').count();
    let weak = ui.visuals().weak_text_color();
    let mut numbers = egui::text::LayoutJob::default();
    for n in 1..=lines {
        let color = if Some(n) == marked {
            ERROR_COLOUR
        } else {
            weak
        };
        numbers.append(
            &format!("{n:>4}\n"),
            0.0,
            egui::TextFormat::simple(font.clone(), color),
        );
    }
    let mut layouter = |ui: &egui::Ui, buf: &dyn egui::TextBuffer, _wrap: f32| {
        let job = marked_lines(buf.as_str(), marked, &font, ui.visuals());
        ui.fonts_mut(|f| f.layout_job(job))
    };
    egui::ScrollArea::both()
        .id_salt(("shader lab editor", file))
        .auto_shrink(false)
        .show(ui, |ui| {
            ui.horizontal_top(|ui| {
                let numbers = ui.vertical(|ui| {
                    // Level with the text edit's rows (its inner margin).
                    ui.add_space(2.0);
                    ui.add(egui::Label::new(numbers).selectable(false)).rect
                });
                if let (true, Some(line)) = (show_error, marked) {
                    let rows = numbers.inner;
                    let row = rows.height() / lines as f32;
                    let top = rows.top() + row * (line - 1) as f32;
                    let at = egui::Rect::from_x_y_ranges(rows.x_range(), top..=top + row);
                    ui.scroll_to_rect(at, Some(egui::Align::Center));
                }
                let response = ui.add(
                    egui::TextEdit::multiline(text)
                        .id(id)
                        .code_editor()
                        .lock_focus(true)
                        .desired_rows(24)
                        .desired_width(f32::INFINITY)
                        .layouter(&mut layouter),
                );
                if let Some(tab) = tab {
                    response.labelled_by(tab);
                }
            });
        });
    apply
}

/// `text` unwrapped (a row a line, as the numbers are), the 1-based line `marked` on red.
fn marked_lines(
    text: &str,
    marked: Option<usize>,
    font: &egui::FontId,
    visuals: &egui::Visuals,
) -> egui::text::LayoutJob {
    let mut job = egui::text::LayoutJob::default();
    job.wrap.max_width = f32::INFINITY;
    let plain = egui::TextFormat::simple(font.clone(), visuals.text_color());
    let Some(marked) = marked else {
        job.append(text, 0.0, plain);
        return job;
    };
    // Three sections: before the marked line, the line, after it.
    let start: usize = text
        .split_inclusive('\n')
        .take(marked - 1)
        .map(str::len)
        .sum();
    let start = start.min(text.len());
    let end = text[start..].find('\n').map_or(text.len(), |i| start + i);
    job.append(&text[..start], 0.0, plain.clone());
    job.append(
        &text[start..end],
        0.0,
        egui::TextFormat {
            background: egui::Color32::from_rgb(110, 30, 30),
            ..plain.clone()
        },
    );
    job.append(&text[end..], 0.0, plain);
    job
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

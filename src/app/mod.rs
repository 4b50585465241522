//! The workbench window: the lit scene in a wgpu viewport beside live panels.
//!
//! [`Workbench`] composes three parts, each with its own state and `ui`: the [`Document`]
//! (the scene, the single source of truth, with its file and undo history), the [`View`] (the
//! viewport: selection, navigation, panes on screen) and the [`Gallery`] (pictures taken, the
//! work making them, saving). Each frame the panels edit the document in place and the
//! viewport draws it; the renderer then writes only what changed (uniforms for lighting).

pub mod albedo;
mod asking;
pub mod document;
mod file_dialog;
mod file_request;
mod files;
mod frame_stats;
pub mod gallery;
mod history;
mod input;
pub mod inspector;
mod layout;
mod loading;
pub mod lobe;
mod navigation;
#[cfg(target_arch = "wasm32")]
mod page;
mod panels;
mod pictures;
pub mod quality;
pub mod shader_lab;
mod shadow_map;
pub mod sweep_dialog;
mod toolbar;
pub mod view;
pub mod viewport;
#[cfg(target_arch = "wasm32")]
pub mod web;
mod window;

use std::path::PathBuf;
use std::sync::{Arc, Mutex};
use web_time::Instant;

use serde::{Deserialize, Serialize};

pub use document::{Document, Outcome};
pub use file_request::{DialogSpec, Pick};
pub use files::{Answer, FileDialogs, NativeDialogs, NotingDialogErrors};
pub use gallery::{Gallery, PictureSettings, PictureSize, Shot};
pub use view::{Hover, View};
#[cfg(not(target_arch = "wasm32"))]
pub use window::run;
pub use window::{repair_session_file, wgpu_configuration};

use crate::compare::{self, Compare};
use crate::mesh::Meshes;
use crate::render::{GpuCache, ResourceCounts};
use crate::scene::{Camera, Scene};

/// What the window starts with.
pub struct Options {
    /// A scene file to open instead of the last session's scene.
    pub scene: Option<PathBuf>,
    pub dialogs: Box<dyn FileDialogs>,
    /// Print frames per second and the frames' stages to stdout, once a second while frames
    /// are drawn.
    pub stats: bool,
    /// The viewport's quality setting, over the last session's.
    pub quality: Option<quality::ViewportQuality>,
    /// When the window was asked for (`--stats` says how long the first frame took).
    pub launched: Instant,
    /// Meshes read already (the command line checks the scene's before the window opens).
    pub meshes: Meshes,
    /// Where captures not yet saved are kept across restarts; None keeps them in memory only.
    pub captures_dir: Option<PathBuf>,
    /// A folder to draw the shaders of (the shader lab), watched for saves.
    pub shaders: Option<PathBuf>,
}

/// What comes back at the next start (eframe persistence; egui keeps the panel layout).
#[derive(Serialize, Deserialize)]
struct Session {
    scene: Scene,
    scene_path: Option<PathBuf>,
    home_camera: Camera,
    msaa: u32,
    #[serde(default)]
    compare: Compare,
    #[serde(default)]
    quality: quality::ViewportQuality,
    #[serde(default)]
    show_frame_time: bool,
    /// Whether the gallery's strip shows its thumbnails.
    #[serde(default = "shown")]
    gallery_open: bool,
    /// The shader lab editor's texts, applied or not (not drawn at the start: Apply does).
    #[serde(default)]
    shader_edits: Option<shader_lab::Edits>,
}

fn shown() -> bool {
    true
}

const SESSION_KEY: &str = "lightbench session";

/// How long an error stays in the status line at least: after that, the next frame drawn (the
/// next thing done in the window) clears it.
const ERROR_SECONDS: f64 = 8.0;

/// What every session so far has had, whatever its scene's form: the scene's file.
#[derive(Deserialize)]
struct SessionFile {
    scene_path: Option<PathBuf>,
}

#[derive(Clone, Debug, PartialEq)]
pub struct Status {
    pub text: String,
    pub is_error: bool,
}

pub struct Workbench {
    document: Document,
    view: View,
    gallery: Gallery,
    sweep: sweep_dialog::SweepDialog,
    status: Option<Status>,
    /// When the status was said (egui's clock, seconds).
    status_since: f64,
    /// Errors from the render thread (a texture that vanished from disk, say).
    gpu_errors: Arc<Mutex<Option<crate::render::RenderError>>>,
    /// The file dialogs: the desktop's, or lightbench's own.
    files: files::Files,
    /// egui's GPU state, which holds the viewport's; None without wgpu.
    render_state: Option<egui_wgpu::RenderState>,
    /// The window device's GPU cache, shared by the panes, pictures and sweeps.
    gpu: Option<Arc<GpuCache>>,
    /// The meshes picking casts rays on: the GPU cache's, or the window's own without one.
    meshes: Meshes,
    /// A scene whose large textures or meshes are being read in the background.
    opening: Option<document::Opening>,
    /// A picture that asks for more than its scene, waiting for the user's answer.
    asking: Option<document::Opened>,
    /// A mesh file being read in the background.
    mesh_load: Option<loading::MeshLoad>,
    /// A picture being decoded for an object.
    picture_load: Option<loading::PictureLoad>,
    /// The scene being opened at start-up: once it is, undo starts there.
    forget_history_when_open: bool,
    /// Making the pipelines at start (warm start), on a thread of its own.
    warm_up: Option<crate::guard::Work<()>>,
    /// Where the Lights [0] and Objects [1] add buttons were when an item was added: the
    /// panels scroll so that they stay there (what opens above would push them down, and put
    /// another button under the pointer).
    keep_buttons_at: [Option<(f32, u32)>; 2],
    /// Woken by background work.
    ctx: egui::Context,
    /// `--stats`: the frame's stages, printed once a second.
    stats: Option<frame_stats::FrameStats>,
    /// What the viewport measures (GPU render time, prepare time).
    times: frame_stats::ViewportTimes,
    /// The shaders drawn with: built in, or a watched folder's.
    shader_lab: shader_lab::ShaderLab,
    /// The Shadows panel's picture of a light's depth map.
    shadow_map: shadow_map::ShadowMapView,
}

impl Workbench {
    pub fn new(cc: &eframe::CreationContext<'_>, options: Options) -> Workbench {
        let mut times = frame_stats::ViewportTimes::default();
        let gpu = cc.wgpu_render_state.as_ref().map(|render_state| {
            #[cfg(target_arch = "wasm32")]
            {
                let wake = cc.egui_ctx.clone();
                crate::render::say_late_errors(&render_state.device, move || {
                    wake.request_repaint()
                });
            }
            let cache = GpuCache::with_meshes(
                &render_state.device,
                &render_state.queue,
                options.meshes.clone(),
            );
            times = viewport::install(render_state, &cache);
            cache
        });
        let saved: Option<Session> = cc.storage.and_then(|s| eframe::get_value(s, SESSION_KEY));
        // A session an older lightbench saved, whose scene this one cannot read: its file, at
        // least, opens again (below).
        let older_session_file = match (&saved, cc.storage) {
            (None, Some(storage)) => {
                eframe::get_value::<SessionFile>(storage, SESSION_KEY).and_then(|s| s.scene_path)
            }
            _ => None,
        };
        let mut view = View::default();
        let mut gallery_open = true;
        let mut shader_lab = shader_lab::ShaderLab::default();
        let document = match saved.filter(|s| s.scene.validate().is_ok()) {
            Some(session) => {
                gallery_open = session.gallery_open;
                shader_lab.edits = session.shader_edits;
                view.msaa = if session.msaa == 1 { 1 } else { 4 };
                view.quality.setting = session.quality;
                view.show_frame_time = session.show_frame_time;
                // Panes a picture could not carry are not taken from a session either.
                let compare = Some(session.compare)
                    .filter(|c| c.check(&session.scene).is_ok())
                    .map(|c| compare::Compare {
                        // The window frames panes to fit the objects (a session from before
                        // says keep_width, or crop).
                        framing: compare::Framing::Fit,
                        ..c
                    })
                    .unwrap_or_default();
                Document::new(
                    session.scene,
                    compare,
                    session.scene_path,
                    session.home_camera,
                )
            }
            None => Document::default(),
        };
        if let Some(quality) = options.quality {
            view.quality.setting = quality;
        }
        let (mut gallery, problem) = Gallery::open(options.captures_dir);
        gallery.strip_open = gallery_open;
        let mut app = Workbench {
            document,
            view,
            gallery,
            sweep: sweep_dialog::SweepDialog::default(),
            status: None,
            status_since: 0.0,
            gpu_errors: Arc::default(),
            files: files::Files::new(options.dialogs),
            render_state: cc.wgpu_render_state.clone(),
            meshes: options.meshes,
            gpu,
            opening: None,
            mesh_load: None,
            picture_load: None,
            forget_history_when_open: false,
            asking: None,
            warm_up: None,
            keep_buttons_at: [None; 2],
            ctx: cc.egui_ctx.clone(),
            stats: options
                .stats
                .then(|| frame_stats::FrameStats::new(options.launched)),
            times,
            shader_lab,
            shadow_map: Default::default(),
        };
        if let (Some(folder), Some(gpu)) = (&options.shaders, &app.gpu) {
            app.shader_lab
                .use_folder(folder, false, &gpu.clone(), &cc.egui_ctx);
            app.shader_lab.open = true;
        }
        if let Some(path) = options.scene {
            app.open_scene(&path);
        } else if let Some(path) = older_session_file {
            app.open_scene(&path);
            app.report(Err(format!(
                "The last session was saved by an older lightbench: its scene was opened again from {} (edits not saved to it are not there)",
                path.display()
            )));
        }
        if let Some(problem) = problem {
            app.report(Err(problem));
        }
        // Warm start: the pipelines both sample counts need for this scene's lights, made on a
        // thread of their own while the first frames draw (the first uses MSAA 4; the first
        // movement, MSAA 1), so that neither waits for the driver's compiler later.
        if let Some(gpu) = &app.gpu {
            let (gpu, scene) = (gpu.clone(), app.document.scene.clone());
            let msaa = app.view.msaa;
            app.warm_up = Some(crate::guard::spawn(move || {
                gpu.warm_up(msaa, &scene);
                gpu.warm_up(1, &scene);
            }));
        }
        // The opened scene is where undo starts (once it is read, if that is in the background).
        app.document.forget_history();
        app.forget_history_when_open = app.opening.is_some();
        app
    }

    // What tests and the panels read; the parts' own state stays theirs.

    pub fn scene(&self) -> &Scene {
        &self.document.scene
    }
    pub fn scene_mut(&mut self) -> &mut Scene {
        &mut self.document.scene
    }
    pub fn compare(&self) -> &Compare {
        &self.document.compare
    }
    pub fn compare_mut(&mut self) -> &mut Compare {
        &mut self.document.compare
    }
    /// The file the scene came from or was saved to.
    pub fn scene_path(&self) -> Option<&std::path::Path> {
        self.document.path.as_deref()
    }
    pub fn view(&self) -> &View {
        &self.view
    }
    pub fn view_mut(&mut self) -> &mut View {
        &mut self.view
    }
    pub fn gallery(&self) -> &Gallery {
        &self.gallery
    }
    pub fn gallery_mut(&mut self) -> &mut Gallery {
        &mut self.gallery
    }
    pub fn picture_settings_mut(&mut self) -> &mut PictureSettings {
        &mut self.gallery.settings
    }
    pub fn sweep_dialog(&self) -> &sweep_dialog::SweepDialog {
        &self.sweep
    }
    pub fn sweep_dialog_mut(&mut self) -> &mut sweep_dialog::SweepDialog {
        &mut self.sweep
    }
    pub fn shader_lab(&self) -> &shader_lab::ShaderLab {
        &self.shader_lab
    }
    /// The window device's GPU cache (None without wgpu).
    pub fn gpu_cache(&self) -> Option<&Arc<GpuCache>> {
        self.gpu.as_ref()
    }

    pub fn status(&self) -> Option<&Status> {
        self.status.as_ref()
    }
    /// The scene pane `i` shows (framed for the viewport's size): the scene itself unless
    /// comparing.
    pub fn pane_scene(&self, i: usize) -> Scene {
        self.document.pane_scene(i, self.view.viewport_px)
    }
    /// Whether background work (a picture or a save) is still going.
    pub fn busy(&self) -> bool {
        self.gallery.busy()
    }

    /// The GPU resources the viewport has made (the shared cache's, with the first pane's bind
    /// groups), and how often its targets were allocated: what a slider drag must leave alone.
    pub fn viewport_counts(&self) -> Option<(ResourceCounts, u32)> {
        self.with_viewport(|v| (v.renderer().counts(), v.target_allocations()))
    }

    /// How many layer passes of shadow maps the viewport's (first) view has drawn.
    pub fn viewport_shadow_passes(&self) -> Option<u64> {
        self.with_viewport(|v| v.renderer().shadow_passes())
    }

    /// How many scenes the viewport has rendered: frames that change nothing render none.
    pub fn viewport_renders(&self) -> Option<u64> {
        self.with_viewport(viewport::ViewportResources::renders)
    }

    /// Waits until the pipelines made at start are there (tests count them).
    pub fn wait_for_warm_up(&mut self) {
        if let Some(thread) = self.warm_up.take() {
            let _ = thread.join();
        }
    }

    /// The size and sample count of the image the (first) pane shows now.
    pub fn viewport_image_format(&self) -> Option<([u32; 2], u32)> {
        self.with_viewport(|v| v.pane_image(0)).flatten()
    }

    fn with_viewport<T>(&self, read: impl FnOnce(&viewport::ViewportResources) -> T) -> Option<T> {
        let renderer = self.render_state.as_ref()?.renderer.read();
        renderer.callback_resources.get().map(read)
    }

    /// Says what an action did in the status line (and the log).
    fn report(&mut self, outcome: Outcome) {
        let (text, is_error) = match outcome {
            Ok(text) => (text, false),
            Err(text) => (text, true),
        };
        if is_error {
            log::error!("{text}");
        } else {
            log::info!("{text}");
        }
        self.status = Some(Status { text, is_error });
        self.status_since = self.ctx.input(|i| i.time);
    }

    /// Saves the scene; textures and meshes inside the file's folder are stored relative to it.
    pub fn save_scene(&mut self, path: &std::path::Path) {
        let outcome = self.document.save(path);
        self.report(outcome);
    }

    /// Gives object `index` the texture at `path` once it is decoded, if it loads.
    pub fn set_texture(&mut self, index: usize, path: &std::path::Path) {
        self.load_picture(index, path, None);
    }

    /// Gives object `index` the normal map (or bump map) at `path` once it is decoded, if it
    /// loads.
    pub fn set_relief(&mut self, index: usize, path: &std::path::Path, bump: bool) {
        self.load_picture(index, path, Some(bump));
    }

    /// Takes back the last edit, and says what it was.
    pub fn undo(&mut self) {
        if let Some(what) = self.document.undo() {
            self.view.keep_selection_in(&self.document.scene);
            self.report(Ok(format!("Undone: {what} (Ctrl+Shift+Z redoes it)")));
        }
    }

    /// Makes the last edit taken back again, and says what it was.
    pub fn redo(&mut self) {
        if let Some(what) = self.document.redo() {
            self.view.keep_selection_in(&self.document.scene);
            self.report(Ok(format!("Redone: {what}")));
        }
    }

    /// `--stats`: the frame's stages, once a second on stdout.
    fn count_frame(&mut self, started: Instant, render: Option<f64>, last_frame: Option<f32>) {
        let quality = self.view.quality.in_use.label();
        let changed = self.view.quality.changed;
        let Some(stats) = self.stats.as_mut() else {
            return;
        };
        use std::io::Write;
        // A closed pipe is no reason to stop the window.
        if let Some(line) = stats.firsts(changed, last_frame) {
            let _ = writeln!(std::io::stdout(), "{line}");
        }
        if let Some(line) = stats.end(started, render, &quality) {
            let _ = writeln!(std::io::stdout(), "{line}");
        }
    }
}

impl eframe::App for Workbench {
    fn ui(&mut self, ui: &mut egui::Ui, frame: &mut eframe::Frame) {
        let started = match &mut self.stats {
            Some(stats) => stats.start(&self.times),
            None => Instant::now(),
        };
        let render = self.times.take_render();
        let ctx = ui.ctx().clone();
        // The page's work started last frame (it has one thread), done now that its progress
        // bar is on the page.
        #[cfg(target_arch = "wasm32")]
        crate::guard::run_started();
        let selection = (self.view.selected, self.view.selected_light);
        self.shortcuts(&ctx);
        self.dropped_files(&ctx);
        egui::Panel::top("toolbar").show(ui, |ui| self.toolbar(ui));
        for outcome in self.gallery.collect() {
            self.report(outcome);
        }
        self.scene_opened();
        self.mesh_loads();
        self.picture_loads();
        egui::Panel::bottom("status").show(ui, |ui| self.status_line(ui));
        if !self.gallery.shots.is_empty() {
            let (said, request) = egui::Panel::bottom("gallery")
                .show(ui, |ui| self.gallery.strip_ui(ui))
                .inner;
            if let Some(said) = said {
                self.report(said);
            }
            if let Some(request) = request {
                self.gallery_request(request);
            }
        }
        egui::Panel::right("panels")
            .resizable(true)
            .default_size(340.0)
            .show(ui, |ui| self.side_panel(ui));
        let with = view::Surroundings {
            has_gpu: self.render_state.is_some(),
            meshes: &self.meshes,
            errors: &self.gpu_errors,
            render_seconds: render,
            cache: self.gpu.as_ref(),
            picture_size: self.gallery.settings.framed_size(),
        };
        egui::CentralPanel::no_frame().show(ui, |ui| self.view.ui(ui, &mut self.document, &with));
        let (said, request) = self.gallery.large_view(&ctx);
        if let Some(said) = said {
            self.report(said);
        }
        if let Some(request) = request {
            self.gallery_request(request);
        }
        self.sweep_window(&ctx);
        self.asking_ui(&ctx);
        self.shader_lab_ui(&ctx);
        self.inspector_window(&ctx);
        if let Some(ended) = self.files.show(&ctx) {
            self.file_ended(ended);
        }
        // A drag is one edit: record it when the button is released. An error said before it
        // is about something else now: it goes.
        let edited = self.document.record(ctx.input(|i| i.pointer.any_down()));
        if edited && self.status.as_ref().is_some_and(|s| s.is_error) {
            self.status = None;
        }
        // An edit made by a control drawn after what shows it (a light added below the list
        // of lights, a new selection) shows in the next frame: ask for it now, not at the
        // pointer's next move.
        if edited || selection != (self.view.selected, self.view.selected_light) {
            ctx.request_repaint();
        }
        self.count_frame(started, render, frame.info().cpu_usage);
        #[cfg(target_arch = "wasm32")]
        if crate::guard::waiting() {
            ctx.request_repaint();
        }
        #[cfg(target_arch = "wasm32")]
        page::tell_page(&page::PageState {
            frames: ctx.cumulative_frame_nr(),
            renders: self.viewport_renders().unwrap_or(0),
            status: self.status.as_ref().map(|s| (s.text.as_str(), s.is_error)),
            viewport: self.view.viewport_rect,
            pixels_per_point: ctx.pixels_per_point(),
            shader_error: self.shader_lab.error.as_ref().map(ToString::to_string),
            editing: self.shader_lab.open && self.shader_lab.editing,
            dialog: self.files.dialog_title(),
            backend: self
                .render_state
                .as_ref()
                .map(|r| r.adapter.get_info().backend),
            pins_read: (self.view.inspector.views.iter())
                .filter(|v| v.inspection.as_ref().is_some_and(|i| i.gpu.is_some()))
                .count(),
            typing: ctx.egui_wants_keyboard_input(),
        });
    }

    fn save(&mut self, storage: &mut dyn eframe::Storage) {
        // The pipelines compiled so far, for a faster next start.
        if let Some(gpu) = &self.gpu {
            gpu.save_pipeline_cache();
        }
        let doc = &self.document;
        let session = Session {
            scene: doc.scene.clone(),
            scene_path: doc.path.clone(),
            home_camera: doc.home_camera.clone(),
            msaa: self.view.msaa,
            compare: doc.compare.clone(),
            quality: self.view.quality.setting,
            show_frame_time: self.view.show_frame_time,
            gallery_open: self.gallery.strip_open,
            shader_edits: self.shader_lab.edits.clone(),
        };
        eframe::set_value(storage, SESSION_KEY, &session);
    }
}

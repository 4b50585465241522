//! The workbench window: the lit scene in a wgpu viewport beside live panels.
//!
//! [`Workbench`] holds the scene (the single source of truth), the undo history and what the
//! user selected. Each frame the panels edit the scene in place and the viewport callback draws
//! it; the renderer then writes only what changed (uniforms for lighting).

mod files;
pub mod gallery;
mod history;
mod lobe;
mod navigation;
mod panels;
pub mod sweep_dialog;
mod view;
pub mod viewport;

use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex};
use std::time::Instant;

use egui::{Color32, DragValue, Key, KeyboardShortcut, Modifiers, Rect};
use serde::{Deserialize, Serialize};

pub use files::{FileDialogs, NativeDialogs};
use history::History;
use panels::PanelAction;

use crate::assets::TextureSource;
use crate::compare::Compare;
use crate::picture::PictureError;
use crate::scene::{Camera, Material, Scene};

/// What the window starts with.
pub struct Options {
    /// A scene file to open instead of the last session's scene.
    pub scene: Option<PathBuf>,
    pub dialogs: Box<dyn FileDialogs>,
    /// Print frames per second to stdout, once a second while frames are drawn.
    pub stats: bool,
    /// Where captures not yet saved are kept across restarts; None keeps them in memory only.
    pub captures_dir: Option<PathBuf>,
}

/// The capture presets, as the menu lists them.
const PRESETS: [(u32, u32); 5] = [
    (1280, 720),
    (1920, 1080),
    (3840, 2160),
    (7680, 4320),
    (2048, 2048),
];

/// What size a picture is taken at.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PictureSize {
    /// The viewport's size in pixels.
    Viewport,
    /// A preset or typed size.
    Fixed(u32, u32),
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
}

const SESSION_KEY: &str = "lightbench session";

/// Said when a file dialog returns nothing: cancelled, or no dialog could be shown (rfd needs
/// the desktop's file-chooser portal).
const NO_FILE_CHOSEN: &str = "No file chosen. If no dialog appeared, drop the file on the window instead (or use --scene FILE)";

#[derive(Clone, Debug, PartialEq)]
pub struct Status {
    pub text: String,
    pub is_error: bool,
}

/// What the large view of a capture offers, in the order of its buttons.
#[derive(Clone, Copy, Debug, PartialEq, Eq, strum::VariantArray)]
enum ShotAction {
    Save,
    Copy,
    Restore,
    Delete,
}

impl ShotAction {
    const ALL: &'static [ShotAction] = <ShotAction as strum::VariantArray>::VARIANTS;

    fn label(self) -> &'static str {
        match self {
            ShotAction::Save => "Save…",
            ShotAction::Copy => "Copy",
            ShotAction::Restore => "Restore scene",
            ShotAction::Delete => "Delete",
        }
    }
}

/// What a drag in the viewport does, decided when it starts.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Drag {
    Orbit,
    Pan,
    /// The light of this pane (the scene's, unless the pane has its own position).
    MoveLight(usize),
    RotateObject(usize),
}

/// The pixel under the pointer, as the lobe plot marks it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Hover {
    pub pane: usize,
    /// Degrees from the mirror direction: R to V (Phong), N to H (Blinn-Phong).
    pub angle_deg: f32,
}

pub struct Workbench {
    pub scene: Scene,
    /// Compare mode: panes of the scene, each with its own exponent and shading.
    pub compare: Compare,
    /// Where each pane was on screen last frame, in points (one rect unless comparing).
    pub pane_rects: Vec<Rect>,
    /// The lit pixel under the pointer, if any.
    pub hover: Option<Hover>,
    pub sweep: sweep_dialog::SweepDialog,
    /// The file the scene came from or was saved to: relative textures resolve against its folder.
    pub scene_path: Option<PathBuf>,
    /// Where "Reset view" puts the camera: the scene's own camera when it was opened.
    home_camera: Camera,
    history: History,
    pub msaa: u32,
    pub selected: Option<usize>,
    /// The light's marker and the selection's outline over the image.
    pub show_markers: bool,
    pub status: Option<Status>,
    /// Errors from the render thread (a texture that vanished from disk, say).
    gpu_errors: Arc<Mutex<Option<String>>>,
    dialogs: Box<dyn FileDialogs>,
    /// Where the viewport was on screen last frame, in points (for tests and drops).
    pub viewport_rect: Option<Rect>,
    drag: Option<Drag>,
    /// egui's GPU state, which holds the viewport's; None without wgpu.
    render_state: Option<egui_wgpu::RenderState>,
    /// The window device's GPU cache, shared by the panes, captures and sweeps.
    gpu: Option<Arc<crate::render::GpuCache>>,
    /// The meshes picking casts rays on: the GPU cache's, or the window's own without one.
    meshes: crate::mesh::Meshes,
    /// The viewport's size in physical pixels last frame.
    viewport_px: [u32; 2],
    pub picture_size: PictureSize,
    pub supersample: u32,
    pub transparent: bool,
    pub jpeg_quality: u8,
    /// The gallery, oldest first.
    pub shots: Vec<gallery::Shot>,
    /// The capture being made.
    pub job: Option<gallery::Job>,
    /// The capture shown large.
    pub viewing: Option<usize>,
    /// Saving captures, in the background.
    pub saving: Option<gallery::SaveTask>,
    /// Where the gallery's captures live: the app's data folder (they survive a restart until
    /// saved), or a folder of this session's.
    capture_folder: PathBuf,
    /// Holds the session's folder when there is no data folder; removed at exit.
    _session_folder: Option<tempfile::TempDir>,
    next_number: usize,
    stats: Option<(Instant, u32)>,
}

impl Workbench {
    pub fn new(cc: &eframe::CreationContext<'_>, options: Options) -> Workbench {
        let gpu = cc.wgpu_render_state.as_ref().map(|render_state| {
            let cache = crate::render::GpuCache::new(&render_state.device, &render_state.queue);
            viewport::install(render_state, &cache);
            cache
        });
        let meshes = gpu.as_ref().map(|g| g.meshes().clone()).unwrap_or_default();
        let saved: Option<Session> = cc.storage.and_then(|s| eframe::get_value(s, SESSION_KEY));
        let mut app = Workbench {
            scene: Scene::default(),
            compare: Compare::default(),
            pane_rects: Vec::new(),
            hover: None,
            sweep: sweep_dialog::SweepDialog::default(),
            scene_path: None,
            home_camera: Camera::default(),
            history: History::new(&Scene::default(), &Compare::default()),
            msaa: 4,
            selected: None,
            show_markers: true,
            status: None,
            gpu_errors: Arc::default(),
            dialogs: options.dialogs,
            viewport_rect: None,
            drag: None,
            render_state: cc.wgpu_render_state.clone(),
            gpu,
            meshes,
            viewport_px: [0, 0],
            picture_size: PictureSize::Viewport,
            supersample: 1,
            transparent: false,
            jpeg_quality: 90,
            shots: Vec::new(),
            job: None,
            viewing: None,
            saving: None,
            capture_folder: PathBuf::new(),
            _session_folder: None,
            next_number: 1,
            stats: options.stats.then(|| (Instant::now(), 0)),
        };
        if let Some(session) = saved.filter(|s| s.scene.validate().is_ok()) {
            app.scene = session.scene;
            app.scene_path = session.scene_path;
            app.home_camera = session.home_camera;
            app.msaa = if session.msaa == 1 { 1 } else { 4 };
            if (2..=crate::compare::MAX_PANES).contains(&session.compare.panes.len()) {
                app.compare = session.compare;
            }
        }
        if let Some(path) = options.scene {
            app.open_scene(&path);
        }
        let kept = options
            .captures_dir
            .filter(|dir| std::fs::create_dir_all(dir).is_ok());
        match kept {
            Some(dir) => {
                let (shots, problems) = gallery::load_kept(&dir);
                app.next_number = shots
                    .iter()
                    .filter_map(|s| gallery::capture_number(&s.file))
                    .max()
                    .unwrap_or(0)
                    + 1;
                app.shots = shots;
                app.capture_folder = dir;
                if !problems.is_empty() {
                    app.fail(format!(
                        "Some kept captures could not be read: {}",
                        problems.join("; ")
                    ));
                }
            }
            None => match tempfile::Builder::new()
                .prefix("lightbench-captures-")
                .tempdir()
            {
                Ok(folder) => {
                    app.capture_folder = folder.path().to_path_buf();
                    app._session_folder = Some(folder);
                }
                Err(e) => app.fail(format!("No folder for captures: {e}")),
            },
        }
        app.history = History::new(&app.scene, &app.compare);
        app
    }

    /// The GPU resources the viewport's renderer has made, and how often its target was
    /// allocated: what a slider drag must leave alone.
    pub fn viewport_counts(&self) -> Option<(crate::render::ResourceCounts, u32)> {
        let renderer = self.render_state.as_ref()?.renderer.read();
        let viewport = renderer
            .callback_resources
            .get::<viewport::ViewportResources>()?;
        Some((viewport.renderer().counts(), viewport.target_allocations()))
    }

    /// How many scenes the viewport has rendered: frames that change nothing render none.
    pub fn viewport_renders(&self) -> Option<u64> {
        let renderer = self.render_state.as_ref()?.renderer.read();
        let viewport = renderer
            .callback_resources
            .get::<viewport::ViewportResources>()?;
        Some(viewport.renders())
    }

    fn base_dir(&self) -> PathBuf {
        self.scene_path
            .as_deref()
            .and_then(Path::parent)
            .map(Path::to_path_buf)
            .unwrap_or_else(|| PathBuf::from("."))
    }

    fn tell(&mut self, text: impl Into<String>) {
        let text = text.into();
        log::info!("{text}");
        self.status = Some(Status {
            text,
            is_error: false,
        });
    }

    fn fail(&mut self, text: impl Into<String>) {
        let text = text.into();
        log::error!("{text}");
        self.status = Some(Status {
            text,
            is_error: true,
        });
    }

    /// Opens a scene file, or the scene a lightbench capture (.png) carries; or says why not
    /// and keeps the current scene.
    pub fn open_scene(&mut self, path: &Path) {
        let is_capture = path
            .extension()
            .is_some_and(|e| e.eq_ignore_ascii_case("png"));
        if is_capture {
            match crate::picture::read_metadata(path) {
                Ok(metadata) => self.adopt_picture(path, metadata),
                Err(e) => self.fail(format!("Cannot open the scene: {e}")),
            }
        } else {
            match Scene::load(path) {
                Ok(scene) => self.adopt_scene(path, scene, None, false),
                Err(e) => self.fail(format!("Cannot open the scene: {e}")),
            }
        }
    }

    /// Opens the scene (and a compare picture's panes) a picture read from `path` carries.
    fn adopt_picture(&mut self, path: &Path, metadata: crate::picture::Metadata) {
        self.adopt_scene(path, metadata.scene, metadata.compare, true);
    }

    /// Makes `scene` the current one once every texture of it has loaded; each is decoded
    /// once, here, and handed to the GPU cache, so drawing it decodes nothing again.
    fn adopt_scene(&mut self, path: &Path, scene: Scene, panes: Option<Compare>, is_capture: bool) {
        let dir = path.parent().unwrap_or(Path::new("."));
        for (i, object) in scene.objects.iter().enumerate() {
            if let Material::Texture(spec) = &object.material {
                let source = TextureSource::resolve(spec, dir);
                let loaded = source
                    .load()
                    .map_err(|e| e.to_string())
                    .and_then(|image| match &self.gpu {
                        Some(gpu) => gpu
                            .add_texture(i, &source, &image)
                            .map_err(|e| e.to_string()),
                        None => Ok(()),
                    });
                if let Err(e) = loaded {
                    let e = e.trim_start_matches(&format!("objects[{i}].material.texture: "));
                    return self.fail(format!(
                        "Cannot open the scene: {}: objects[{i}].material.texture: {e}",
                        path.display()
                    ));
                }
            }
        }
        self.home_camera = scene.camera.clone();
        self.scene = scene;
        if let Some(compare) = panes {
            self.compare = compare;
        }
        // A capture is not a scene file: saving asks for a new name.
        self.scene_path = (!is_capture).then(|| path.to_path_buf());
        self.selected = None;
        self.tell(format!("Opened {}", path.display()));
    }

    /// Saves the scene; textures inside the file's folder are stored relative to it.
    pub fn save_scene(&mut self, path: &Path) {
        let dir = path.parent().unwrap_or(Path::new("."));
        let scene = self.scene.with_texture_paths(&self.base_dir(), Some(dir));
        match crate::output::write_atomically(path, scene.to_json().as_bytes()) {
            Ok(()) => {
                self.scene = scene;
                self.scene_path = Some(path.to_path_buf());
                self.history = History::new(&self.scene, &self.compare);
                self.tell(format!("Saved {}", path.display()));
            }
            Err(e) => self.fail(format!("Cannot save the scene: {e}")),
        }
    }

    /// Gives object `index` the texture at `path`, if it loads.
    pub fn set_texture(&mut self, index: usize, path: &Path) {
        let Some(object) = self.scene.objects.get_mut(index) else {
            return;
        };
        let absolute = std::path::absolute(path).unwrap_or(path.to_path_buf());
        let source = TextureSource::File(absolute.clone());
        let loaded = source.load().map_err(|e| e.to_string()).and_then(|image| {
            match &self.gpu {
                Some(gpu) => gpu
                    .add_texture(index, &source, &image)
                    .map_err(|e| e.to_string()),
                None => Ok(()),
            }?;
            Ok(image)
        });
        match loaded {
            Ok(image) => {
                object.material = Material::Texture(absolute.display().to_string());
                self.tell(format!(
                    "Texture {} ({}x{})",
                    path.display(),
                    image.width(),
                    image.height()
                ));
            }
            Err(e) => self.fail(e.to_string()),
        }
    }

    pub fn undo(&mut self) {
        if self.history.undo(&mut self.scene, &mut self.compare) {
            self.selected = self.selected.filter(|&i| i < self.scene.objects.len());
        }
    }

    pub fn redo(&mut self) {
        if self.history.redo(&mut self.scene, &mut self.compare) {
            self.selected = self.selected.filter(|&i| i < self.scene.objects.len());
        }
    }

    pub fn reset_view(&mut self) {
        self.scene.camera.eye = self.home_camera.eye;
        self.scene.camera.target = self.home_camera.target;
        self.scene.camera.up = self.home_camera.up;
    }

    /// The capture settings the panel shows, for the size the picture will have.
    pub fn picture_settings(&self) -> crate::capture::CaptureSettings {
        let (width, height) = match self.picture_size {
            PictureSize::Viewport => (self.viewport_px[0].max(1), self.viewport_px[1].max(1)),
            PictureSize::Fixed(w, h) => (w, h),
        };
        crate::capture::CaptureSettings {
            width,
            height,
            supersample: self.supersample,
            msaa: self.msaa,
            transparent: self.transparent,
            tile: crate::capture::DEFAULT_TILE,
        }
    }

    /// Starts a capture of the scene, without the UI, on a worker thread.
    pub fn take_picture(&mut self, ctx: &egui::Context) {
        if self.job.is_some() {
            return self.fail("A picture is being taken: wait for it, or cancel it");
        }
        let Some(gpu) = &self.gpu else {
            return self.fail("No GPU: no picture can be taken");
        };
        let settings = self.picture_settings();
        if let Err(e) = settings.check() {
            return self.fail(format!("Cannot take the picture: {e}"));
        }
        let file = gallery::file_for(&self.capture_folder, self.next_number);
        self.next_number += 1;
        // In compare mode, the picture is every pane, labelled.
        let work = if self.compare.on {
            gallery::Work::Compare {
                scene: self.scene.clone(),
                compare: self.compare.clone(),
                settings,
            }
        } else {
            gallery::Work::Capture {
                scene: self.scene.clone(),
                settings,
            }
        };
        self.job = Some(gallery::Job::start(
            gpu.clone(),
            work,
            self.base_dir(),
            file,
            ctx.clone(),
        ));
    }

    /// The sweep dialog, when open; a sweep renders like a picture, into the gallery.
    fn sweep_window(&mut self, ctx: &egui::Context) {
        if !self.sweep.open {
            return;
        }
        let progress = self.job.as_ref().map(gallery::Job::progress);
        match sweep_dialog::show(
            ctx,
            &mut self.sweep,
            &self.scene,
            self.msaa,
            self.compare.on,
            progress,
        ) {
            Some(sweep_dialog::Request::Render(spec)) => self.start_sweep(ctx, spec),
            Some(sweep_dialog::Request::Cancel) => {
                if let Some(job) = &self.job {
                    job.cancel();
                }
            }
            None => {}
        }
    }

    /// Starts rendering a contact sheet on a worker thread, into the gallery.
    pub fn start_sweep(&mut self, ctx: &egui::Context, spec: crate::sweep::SweepSpec) {
        if self.job.is_some() {
            return self.fail("A picture is being taken: wait for it, or cancel it");
        }
        let Some(gpu) = &self.gpu else {
            return self.fail("No GPU: no sweep can be rendered");
        };
        let file = gallery::file_for(&self.capture_folder, self.next_number);
        self.next_number += 1;
        self.job = Some(gallery::Job::start(
            gpu.clone(),
            gallery::Work::Sweep {
                scene: self.scene.clone(),
                spec,
            },
            self.base_dir(),
            file,
            ctx.clone(),
        ));
    }

    /// Takes a finished capture into the gallery; reports a save that finished.
    fn collect_background_work(&mut self) {
        if let Some(outcome) = self.job.as_ref().and_then(|job| job.poll()) {
            let job = self.job.take().expect("polled above");
            let (file, what) = (job.file, job.what);
            match outcome {
                Ok((preview, metadata)) => {
                    let shot = gallery::Shot::new(file, preview, metadata);
                    self.tell(format!("Captured {}", shot.describe()));
                    self.shots.push(shot);
                }
                Err(PictureError::Cancelled) if what == "sweep" => self.tell("Sweep cancelled"),
                Err(PictureError::Cancelled) => self.tell("Capture cancelled"),
                Err(e) if what == "sweep" => self.fail(format!("Cannot render the sweep: {e}")),
                Err(e) => self.fail(format!("Cannot take the picture: {e}")),
            }
        }
        if let Some(outcomes) = self.saving.as_ref().and_then(|task| task.poll()) {
            self.saving = None;
            let (mut saved, mut failures) = (Vec::new(), Vec::new());
            for (file, outcome) in outcomes {
                match outcome {
                    Ok(to) => {
                        let keeps_across_sessions = self._session_folder.is_none();
                        if let Some(shot) = self.shots.iter_mut().find(|s| s.file == file) {
                            shot.saved_to = Some(to.clone());
                            if keeps_across_sessions {
                                shot.file = gallery::mark_saved(&shot.file);
                            }
                        }
                        saved.push(to);
                    }
                    Err(e) => failures.push(e),
                }
            }
            match (saved.as_slice(), failures.first()) {
                (_, Some(e)) => self.fail(format!(
                    "Cannot save {} of {} captures (they stay in the gallery): {e}",
                    failures.len(),
                    failures.len() + saved.len()
                )),
                ([one], None) => self.tell(format!("Saved {}", one.display())),
                (many, None) => self.tell(format!("Saved {} captures", many.len())),
            }
        }
    }

    /// Saves captures in the background: `(index, destination)` pairs. The gallery keeps them
    /// either way; a failure says why.
    pub fn save_shots(&mut self, ctx: &egui::Context, destinations: Vec<(usize, PathBuf)>) {
        if self.saving.is_some() {
            return self.fail("Captures are being saved: wait for that to finish");
        }
        let pairs = destinations
            .into_iter()
            .filter_map(|(i, to)| Some((self.shots.get(i)?.file.clone(), to)))
            .collect();
        self.saving = Some(gallery::SaveTask::start(
            pairs,
            self.jpeg_quality,
            ctx.clone(),
        ));
    }

    /// Saves every capture into `folder` as capture-001.png, capture-002.png...
    pub fn save_all(&mut self, ctx: &egui::Context, folder: &Path) {
        let destinations = (0..self.shots.len())
            .map(|i| (i, folder.join(gallery::capture_name(i + 1))))
            .collect();
        self.save_shots(ctx, destinations);
    }

    /// Whether background work (a capture or a save) is still going.
    pub fn busy(&self) -> bool {
        self.job.is_some() || self.saving.is_some()
    }

    pub fn delete_shot(&mut self, index: usize) {
        if index < self.shots.len() {
            let shot = self.shots.remove(index);
            let _ = std::fs::remove_file(&shot.file);
            self.viewing = None;
        }
    }

    fn capture_ui(&mut self, ui: &mut egui::Ui) {
        ui.horizontal(|ui| {
            let name = ui
                .label("Size")
                .on_hover_text("The picture's size, whatever the window's");
            let label = match self.picture_size {
                PictureSize::Viewport => {
                    format!("viewport ({}x{})", self.viewport_px[0], self.viewport_px[1])
                }
                PictureSize::Fixed(w, h) => format!("{w}x{h}"),
            };
            egui::ComboBox::from_id_salt("picture size")
                .selected_text(label)
                .show_ui(ui, |ui| {
                    ui.selectable_value(
                        &mut self.picture_size,
                        PictureSize::Viewport,
                        "viewport size",
                    );
                    for (w, h) in PRESETS {
                        ui.selectable_value(
                            &mut self.picture_size,
                            PictureSize::Fixed(w, h),
                            format!("{w}x{h}"),
                        );
                    }
                })
                .response
                .labelled_by(name.id);
        });
        ui.horizontal(|ui| {
            ui.label("Typed");
            let (mut w, mut h) = match self.picture_size {
                PictureSize::Fixed(w, h) => (w, h),
                PictureSize::Viewport => (self.viewport_px[0].max(1), self.viewport_px[1].max(1)),
            };
            let max = crate::limits::MAX_PICTURE_SIDE;
            let changed = ui
                .add(DragValue::new(&mut w).range(1..=max).prefix("W "))
                .changed()
                | ui.add(DragValue::new(&mut h).range(1..=max).prefix("H "))
                    .changed();
            if changed {
                self.picture_size = PictureSize::Fixed(w, h);
            }
        });
        ui.horizontal(|ui| {
            ui.label("Supersample")
                .on_hover_text("Render larger and filter down, on top of MSAA");
            for (n, name) in [(1, "off"), (2, "2 × 2"), (4, "4 × 4")] {
                ui.radio_value(&mut self.supersample, n, name);
            }
        });
        ui.horizontal(|ui| {
            ui.label("Background");
            ui.radio_value(&mut self.transparent, false, "opaque");
            ui.radio_value(&mut self.transparent, true, "transparent")
                .on_hover_text("Alpha 0 where no object is (straight alpha, no dark edges)");
        });
        ui.horizontal(|ui| {
            let name = ui
                .label("JPEG quality")
                .on_hover_text("For captures saved as .jpg");
            ui.add(DragValue::new(&mut self.jpeg_quality).range(1..=100))
                .labelled_by(name.id);
        });
        if ui
            .button("Sweep…")
            .on_hover_text("A contact sheet that varies one or two fields, into the gallery")
            .clicked()
        {
            self.sweep.open = true;
        }
        match &self.job {
            Some(job) => {
                let share = job.progress();
                let mut cancel = false;
                ui.horizontal(|ui| {
                    ui.add(
                        egui::ProgressBar::new(share)
                            .show_percentage()
                            .desired_width(180.0),
                    );
                    cancel = ui.button("Cancel").clicked();
                });
                if cancel {
                    job.cancel();
                }
            }
            None => {
                if ui
                    .button("Take a picture")
                    .on_hover_text("Capture the scene without the UI (Ctrl+P)")
                    .clicked()
                {
                    self.take_picture(ui.ctx());
                }
            }
        }
    }

    fn gallery_ui(&mut self, ui: &mut egui::Ui) {
        ui.horizontal(|ui| {
            ui.strong("Gallery");
            if ui
                .add_enabled(!self.shots.is_empty(), egui::Button::new("Save all…"))
                .clicked()
            {
                match self.dialogs.pick_folder() {
                    Some(folder) => self.save_all(ui.ctx(), &folder),
                    None => self.tell(NO_FILE_CHOSEN),
                }
            }
        });
        egui::ScrollArea::horizontal().show(ui, |ui| {
            ui.horizontal(|ui| {
                for (i, shot) in self.shots.iter_mut().enumerate() {
                    let response = shot
                        .show(ui, gallery::THUMBNAIL, false)
                        .on_hover_text(format!(
                            "Capture {}: {} (click to see it large)",
                            i + 1,
                            shot.describe()
                        ));
                    response.widget_info(|| {
                        egui::WidgetInfo::labeled(
                            egui::Role::Image,
                            true,
                            format!("Capture {}", i + 1),
                        )
                    });
                    if response.clicked() {
                        self.viewing = Some(i);
                    }
                }
            });
        });
    }

    fn large_view(&mut self, ctx: &egui::Context) {
        let Some(i) = self.viewing.filter(|&i| i < self.shots.len()) else {
            self.viewing = None;
            return;
        };
        let mut open = true;
        let mut action = None;
        egui::Window::new(format!("Capture {}", i + 1))
            .open(&mut open)
            .show(ctx, |ui| {
                ui.label(self.shots[i].describe());
                if let Some(saved) = &self.shots[i].saved_to {
                    ui.weak(format!("saved as {}", saved.display()));
                }
                self.shots[i].show(ui, [720.0, 480.0], true);
                ui.horizontal(|ui| {
                    for &what in ShotAction::ALL {
                        if ui.button(what.label()).clicked() {
                            action = Some(what);
                        }
                    }
                });
            });
        match action {
            Some(ShotAction::Save) => {
                match self.dialogs.save_image(&gallery::capture_name(i + 1)) {
                    Some(path) => self.save_shots(ctx, vec![(i, path)]),
                    None => self.tell(NO_FILE_CHOSEN),
                }
            }
            Some(ShotAction::Copy) => match self.shots[i].full_image() {
                Ok(image) => {
                    ctx.copy_image(egui::ColorImage::from_rgba_unmultiplied(
                        [image.width() as usize, image.height() as usize],
                        image.as_raw(),
                    ));
                    self.tell("Copied the capture to the clipboard");
                }
                Err(e) => self.fail(format!("Cannot copy the capture: {e}")),
            },
            Some(ShotAction::Restore) => {
                self.scene = self.shots[i].metadata.scene.clone();
                if let Some(compare) = &self.shots[i].metadata.compare {
                    self.compare = compare.clone();
                }
                self.tell(format!(
                    "Restored the scene of capture {} (undo takes it back)",
                    i + 1
                ));
            }
            Some(ShotAction::Delete) => self.delete_shot(i),
            None => {}
        }
        if !open {
            self.viewing = None;
        }
    }

    fn shortcuts(&mut self, ctx: &egui::Context) {
        let redo = [
            KeyboardShortcut::new(Modifiers::COMMAND | Modifiers::SHIFT, Key::Z),
            KeyboardShortcut::new(Modifiers::COMMAND, Key::Y),
        ];
        let undo = KeyboardShortcut::new(Modifiers::COMMAND, Key::Z);
        // Redo first: Ctrl+Shift+Z also matches Ctrl+Z when shift is ignored.
        if redo
            .iter()
            .any(|s| ctx.input_mut(|i| i.consume_shortcut(s)))
        {
            self.redo();
        } else if ctx.input_mut(|i| i.consume_shortcut(&undo)) {
            self.undo();
        }
        if ctx.input_mut(|i| i.consume_shortcut(&KeyboardShortcut::new(Modifiers::COMMAND, Key::P)))
        {
            self.take_picture(ctx);
        }
    }

    /// Files dropped on the window: a scene opens; an image becomes the selected object's texture.
    fn dropped_files(&mut self, ctx: &egui::Context) {
        let dropped: Vec<PathBuf> = ctx.input(|i| {
            i.raw
                .dropped_files
                .iter()
                .map(|f| f.path().to_path_buf())
                .filter(|p| !p.as_os_str().is_empty())
                .collect()
        });
        for path in dropped {
            let extension = path
                .extension()
                .and_then(|e| e.to_str())
                .map(str::to_ascii_lowercase);
            match extension.as_deref() {
                Some("json") => self.open_scene(&path),
                // A lightbench capture brings its scene back.
                // A lightbench capture brings its scene back; read once.
                Some("png") if let Ok(metadata) = crate::picture::read_metadata(&path) => {
                    self.adopt_picture(&path, metadata)
                }
                Some("png" | "jpg" | "jpeg") => match self.selected {
                    Some(i) => self.set_texture(i, &path),
                    None => self.fail(
                        "Select an object first, then drop the image on it (a lightbench capture restores its scene)",
                    ),
                },
                _ => self.fail(format!(
                    "{}: drop a scene (.json) or an image (.png, .jpg)",
                    path.display()
                )),
            }
        }
    }

    fn top_bar(&mut self, ui: &mut egui::Ui) {
        ui.horizontal(|ui| {
            if ui
                .button("Open scene…")
                .on_hover_text("Open a lightbench scene file (.json)")
                .clicked()
            {
                match self.dialogs.open_scene() {
                    Some(path) => self.open_scene(&path),
                    None => self.tell(NO_FILE_CHOSEN),
                }
            }
            if ui
                .button("Save scene…")
                .on_hover_text("Save the scene as a .json file")
                .clicked()
            {
                let name = self
                    .scene_path
                    .as_deref()
                    .and_then(Path::file_name)
                    .map_or("scene.json".to_string(), |n| {
                        n.to_string_lossy().into_owned()
                    });
                match self.dialogs.save_scene(&name) {
                    Some(path) => self.save_scene(&path),
                    None => self.tell(NO_FILE_CHOSEN),
                }
            }
            ui.separator();
            if ui
                .add_enabled(self.history.can_undo(), egui::Button::new("Undo"))
                .on_hover_text("Ctrl+Z")
                .clicked()
            {
                self.undo();
            }
            if ui
                .add_enabled(self.history.can_redo(), egui::Button::new("Redo"))
                .on_hover_text("Ctrl+Shift+Z")
                .clicked()
            {
                self.redo();
            }
            ui.separator();
            if ui
                .button("Reset view")
                .on_hover_text("Put the camera back (or double-click the view)")
                .clicked()
            {
                self.reset_view();
            }
            ui.checkbox(&mut self.show_markers, "Markers")
                .on_hover_text(
                    "Show the light's marker and the selection's outline over the image",
                );
            if ui
                .button("Reset to course defaults")
                .on_hover_text("The course's scene and light (undoable)")
                .clicked()
            {
                self.scene = Scene::default();
                self.home_camera = Camera::default();
                self.selected = None;
            }
        });
    }

    fn side_panel(&mut self, ui: &mut egui::Ui) {
        egui::ScrollArea::vertical().show(ui, |ui| {
            let per_pane = self.compare.on;
            egui::CollapsingHeader::new("Light")
                .default_open(true)
                .show(ui, |ui| panels::light_ui(ui, &mut self.scene, per_pane));
            egui::CollapsingHeader::new("Shading")
                .default_open(true)
                .show(ui, |ui| {
                    panels::shading_ui(ui, &mut self.scene, &mut self.msaa, per_pane)
                });
            egui::CollapsingHeader::new("Specular lobe")
                .default_open(true)
                .show(ui, |ui| {
                    let curves = lobe::curves(&self.scene, &self.compare);
                    let hover = self.hover.map(|h| (h.pane, h.angle_deg));
                    lobe::lobe_ui(ui, &curves, hover);
                });
            egui::CollapsingHeader::new("Compare")
                .default_open(true)
                .show(ui, |ui| {
                    panels::compare_ui(ui, &mut self.compare, &self.scene.light)
                });
            let action = egui::CollapsingHeader::new("Objects")
                .default_open(true)
                .show(ui, |ui| {
                    panels::objects_ui(ui, &mut self.scene, self.selected)
                })
                .body_returned
                .flatten();
            egui::CollapsingHeader::new("Capture")
                .default_open(true)
                .show(ui, |ui| self.capture_ui(ui));
            egui::CollapsingHeader::new("Camera")
                .default_open(false)
                .show(ui, |ui| panels::camera_ui(ui, &mut self.scene));
            match action {
                Some(PanelAction::Select(i)) => {
                    self.selected = (i < self.scene.objects.len()).then_some(i)
                }
                Some(PanelAction::LoadTexture(i)) => match self.dialogs.open_texture() {
                    Some(path) => self.set_texture(i, &path),
                    None => self.tell(NO_FILE_CHOSEN),
                },
                None => {}
            }
        });
    }

    fn status_line(&mut self, ui: &mut egui::Ui) {
        if let Some(e) = self
            .gpu_errors
            .lock()
            .unwrap_or_else(|p| p.into_inner())
            .take()
        {
            self.status = Some(Status {
                text: e,
                is_error: true,
            });
        }
        ui.horizontal(|ui| {
            match &self.status {
                Some(Status { text, is_error: true }) => ui.colored_label(Color32::from_rgb(255, 110, 100), format!("Error: {text}")),
                Some(Status { text, .. }) => ui.label(text.as_str()),
                None => ui.weak("Left drag: orbit · right drag: pan · wheel: zoom · click: select · Ctrl-drag: turn it · drag the sun marker: move the light"),
            };
            ui.with_layout(egui::Layout::right_to_left(egui::Align::Center), |ui| {
                let name = self.scene_path.as_deref().map_or("course scene".to_string(), |p| p.display().to_string());
                ui.weak(name);
            });
        });
    }

    fn count_frame(&mut self) {
        if let Some((since, frames)) = &mut self.stats {
            *frames += 1;
            let elapsed = since.elapsed().as_secs_f64();
            if elapsed >= 1.0 {
                use std::io::Write;
                // A closed pipe is no reason to stop the window.
                let _ = writeln!(
                    std::io::stdout(),
                    "{:.1} frames/s",
                    *frames as f64 / elapsed
                );
                *since = Instant::now();
                *frames = 0;
            }
        }
    }
}

impl eframe::App for Workbench {
    fn ui(&mut self, ui: &mut egui::Ui, _frame: &mut eframe::Frame) {
        let ctx = ui.ctx().clone();
        self.shortcuts(&ctx);
        self.dropped_files(&ctx);
        egui::Panel::top("toolbar").show(ui, |ui| self.top_bar(ui));
        self.collect_background_work();
        egui::Panel::bottom("status").show(ui, |ui| self.status_line(ui));
        if !self.shots.is_empty() {
            egui::Panel::bottom("gallery").show(ui, |ui| self.gallery_ui(ui));
        }
        egui::Panel::right("panels")
            .resizable(true)
            .default_size(340.0)
            .show(ui, |ui| self.side_panel(ui));
        egui::CentralPanel::no_frame().show(ui, |ui| self.viewport(ui));
        self.large_view(&ctx);
        self.sweep_window(&ctx);
        // A drag is one edit: record it when the button is released.
        let interacting = ctx.input(|i| i.pointer.any_down());
        self.history.record(&self.scene, &self.compare, interacting);
        self.count_frame();
    }

    fn save(&mut self, storage: &mut dyn eframe::Storage) {
        let session = Session {
            scene: self.scene.clone(),
            scene_path: self.scene_path.clone(),
            home_camera: self.home_camera.clone(),
            msaa: self.msaa,
            compare: self.compare.clone(),
        };
        eframe::set_value(storage, SESSION_KEY, &session);
    }
}

/// Opens the workbench window and returns when it closes.
pub fn run(scene: Option<PathBuf>, stats: bool) -> Result<(), String> {
    let options = eframe::NativeOptions {
        viewport: egui::ViewportBuilder::default()
            .with_title("lightbench")
            .with_inner_size([1400.0, 900.0])
            .with_drag_and_drop(true),
        wgpu_options: wgpu_configuration(),
        ..Default::default()
    };
    eframe::run_native(
        "lightbench",
        options,
        Box::new(move |cc| {
            Ok(Box::new(Workbench::new(
                cc,
                Options {
                    scene,
                    dialogs: Box::new(NativeDialogs),
                    stats,
                    captures_dir: eframe::storage_dir("lightbench").map(|d| d.join("captures")),
                },
            )))
        }),
    )
    .map_err(|e| format!("cannot open the window: {e}"))
}

/// egui's wgpu setup, asking for the adapter's own limits (large textures for captures).
pub fn wgpu_configuration() -> egui_wgpu::WgpuConfiguration {
    let mut setup = egui_wgpu::WgpuSetupCreateNew::without_display_handle();
    setup.device_descriptor = Arc::new(|adapter| wgpu::DeviceDescriptor {
        label: Some("lightbench workbench"),
        required_limits: adapter.limits(),
        ..Default::default()
    });
    egui_wgpu::WgpuConfiguration {
        wgpu_setup: egui_wgpu::WgpuSetup::CreateNew(setup),
        ..Default::default()
    }
}

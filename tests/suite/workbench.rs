//! The workbench window, driven as a user drives it: egui_kittest builds the real app on a
//! wgpu adapter, finds controls by their labels and looks at the viewport's pixels.

use crate::common;

use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex};

use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;
use image::RgbaImage;
use lightbench::app::{Answer, DialogSpec, FileDialogs, Options, Workbench};
use lightbench::render::{Gpu, Renderer};
use lightbench::scene::{Scene, Shading};

/// Answers the file dialogs from a script; records the titles of the dialogs asked for, and
/// the folder each started in.
#[derive(Clone, Default)]
struct Scripted {
    answers: Arc<Mutex<Vec<Answer>>>,
    asked: Arc<Mutex<Vec<String>>>,
    folders: Arc<Mutex<Vec<PathBuf>>>,
}

impl Scripted {
    /// The next dialog chooses `path` (None: it is cancelled).
    fn answer(&self, path: Option<PathBuf>) {
        let answer = path.map_or(Answer::Cancelled, Answer::Chosen);
        self.answers.lock().unwrap().push(answer);
    }
    /// The next dialog cannot be shown (a desktop without the XDG portal or zenity).
    fn cannot_show(&self) {
        let answer = Answer::CannotShow("no portal, no zenity".into());
        self.answers.lock().unwrap().push(answer);
    }
}

impl FileDialogs for Scripted {
    fn ask(&mut self, spec: &DialogSpec, folder: &Path) -> Answer {
        self.asked.lock().unwrap().push(spec.title.to_string());
        self.folders.lock().unwrap().push(folder.to_path_buf());
        let mut answers = self.answers.lock().unwrap();
        if answers.is_empty() {
            Answer::Cancelled
        } else {
            answers.remove(0)
        }
    }
}

fn workbench(dialogs: Scripted) -> Harness<'static, Workbench> {
    workbench_with(dialogs, None, None)
}

/// The real app in a 1000x1000 window, with scripted dialogs, where captures are kept (None: a
/// folder of the session's) and what eframe's storage holds from an earlier session.
fn workbench_with(
    dialogs: Scripted,
    captures_dir: Option<PathBuf>,
    storage: Option<&'static dyn eframe::Storage>,
) -> Harness<'static, Workbench> {
    workbench_sized([1000.0, 1000.0], dialogs, captures_dir, storage)
}

/// As [`workbench_with`], in a window of `size` points.
fn workbench_sized(
    size: [f32; 2],
    dialogs: Scripted,
    captures_dir: Option<PathBuf>,
    storage: Option<&'static dyn eframe::Storage>,
) -> Harness<'static, Workbench> {
    let mut harness = Harness::builder()
        .with_size(size)
        .wgpu()
        .build_eframe(move |cc| {
            cc.storage = storage;
            Workbench::new(
                cc,
                Options {
                    scene: None,
                    dialogs: Box::new(dialogs),
                    stats: false,
                    quality: None,
                    launched: web_time::Instant::now(),
                    meshes: Default::default(),
                    captures_dir,
                    shaders: None,
                },
            )
        });
    harness.run();
    harness
}

/// A click of the primary button at `pos`, as a mouse makes it.
fn click_at(
    harness: &mut Harness<'static, Workbench>,
    pos: egui::Pos2,
    modifiers: egui::Modifiers,
) {
    harness.event(egui::Event::PointerMoved(pos));
    for pressed in [true, false] {
        harness.event(egui::Event::PointerButton {
            pos,
            button: egui::PointerButton::Primary,
            pressed,
            modifiers,
        });
        harness.step();
    }
    harness.run();
}

/// The viewport's part of the window as rendered, without the markers drawn over it.
fn viewport_image(harness: &mut Harness<'static, Workbench>) -> RgbaImage {
    let markers = harness.state().view().show_markers;
    harness.state_mut().view_mut().show_markers = false;
    harness.run();
    let rect = harness
        .state()
        .view()
        .viewport_rect
        .expect("the viewport was laid out");
    let window = harness.render().expect("the harness renders");
    harness.state_mut().view_mut().show_markers = markers;
    let ppp = 1.0; // the harness's pixels per point
    let (x, y) = (
        (rect.left() * ppp).round() as u32,
        (rect.top() * ppp).round() as u32,
    );
    let (w, h) = (
        (rect.width() * ppp).round() as u32,
        (rect.height() * ppp).round() as u32,
    );
    image::imageops::crop_imm(&window, x, y, w, h).to_image()
}

/// `lightbench render` of the same scene at the same size, on an adapter of its own.
fn reference_render(scene: &Scene, width: u32, height: u32) -> RgbaImage {
    let gpu = Gpu::new().unwrap_or_else(|e| panic!("{e}"));
    Renderer::new(&gpu.device, &gpu.queue)
        .render_image(scene, Path::new("."), width, height, 4)
        .unwrap()
}

fn max_difference(a: &RgbaImage, b: &RgbaImage) -> u8 {
    assert_eq!(a.dimensions(), b.dimensions());
    a.as_raw()
        .iter()
        .zip(b.as_raw())
        .map(|(x, y)| x.abs_diff(*y))
        .max()
        .unwrap_or(0)
}

/// Pixels of the specular highlight: near white.
fn highlight_pixels(image: &RgbaImage) -> usize {
    image
        .pixels()
        .filter(|p| p.0[..3].iter().all(|&c| c > 235))
        .count()
}

/// Pixels of the torus's orange checks.
fn orange_pixels(image: &RgbaImage) -> usize {
    image
        .pixels()
        .filter(|p| p.0[0] > 150 && p.0[1] > 90 && p.0[2] < 80)
        .count()
}

#[test]
fn the_viewport_shows_what_lightbench_render_draws() {
    let mut harness = workbench(Scripted::default());
    let image = viewport_image(&mut harness);
    assert!(
        image.width() > 400 && image.height() > 300,
        "viewport {}x{}",
        image.width(),
        image.height()
    );
    assert_viewport_is_render(&harness, &image, "the viewport");
}

/// `image`, the viewport's, is what `lightbench render` draws of the scene at its size.
fn assert_viewport_is_render(harness: &Harness<'static, Workbench>, image: &RgbaImage, what: &str) {
    let scene = harness.state().scene().clone();
    let reference = reference_render(&scene, image.width(), image.height());
    let diff = max_difference(image, &reference);
    assert!(
        diff <= 1,
        "{what} differs from `lightbench render` by {diff}"
    );
}

#[test]
fn raising_the_exponent_shrinks_the_highlight() {
    let mut harness = workbench(Scripted::default());
    let before = highlight_pixels(&viewport_image(&mut harness));
    harness
        .get_by_label("Shininess n")
        .set_value_accesskit(400.0);
    harness.run();
    assert_eq!(harness.state().scene().objects[0].material.shininess, 400.0);
    let after = highlight_pixels(&viewport_image(&mut harness));
    assert!(
        after > 0 && after * 2 < before,
        "highlight: {before} pixels at n = 20, {after} at n = 400"
    );
}

#[test]
fn a_lighting_change_writes_uniforms_only() {
    let mut harness = workbench(Scripted::default());
    let first = viewport_image(&mut harness);
    let (counts, allocations) = harness.state().viewport_counts().unwrap();
    assert!(
        counts.meshes == 3 && allocations == 1,
        "{counts:?}, {allocations} targets"
    );
    for n in [30.0, 60.0, 120.0, 240.0] {
        harness.get_by_label("Shininess n").set_value_accesskit(n);
        harness.run();
        viewport_image(&mut harness);
    }
    harness.get_by_label("Blinn-Phong").click();
    harness.run();
    let last = viewport_image(&mut harness);
    assert!(max_difference(&first, &last) > 20, "the image changed");
    assert_eq!(
        harness.state().viewport_counts().unwrap(),
        (counts, allocations),
        "nothing but uniforms was written"
    );
}

#[test]
fn unlit_removes_the_shading() {
    let mut harness = workbench(Scripted::default());
    harness.get_by_label("Unlit").click();
    harness.run();
    assert_eq!(harness.state().scene().shading, Shading::Unlit);
    let image = viewport_image(&mut harness);
    let reference = reference_render(
        &harness.state().scene().clone(),
        image.width(),
        image.height(),
    );
    assert!(
        max_difference(&image, &reference) <= 1,
        "the viewport shows the unlit scene"
    );
    // The torus's checks are exactly their colours: #e0a030 and black, not lit shades.
    let exact = image
        .pixels()
        .filter(|p| p.0[..3] == [0xe0, 0xa0, 0x30])
        .count();
    assert!(
        exact > 1000,
        "only {exact} pixels of the torus show its colour exactly"
    );
}

#[test]
fn hiding_the_torus_removes_its_pixels_and_undo_brings_them_back() {
    let mut harness = workbench(Scripted::default());
    let shown = viewport_image(&mut harness);
    assert!(orange_pixels(&shown) > 1000);
    scroll_and_click(&mut harness, "Visible: Torus 3");
    harness.run();
    let hidden = viewport_image(&mut harness);
    assert_eq!(orange_pixels(&hidden), 0, "the torus is gone");

    harness.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::Z);
    harness.run();
    assert!(harness.state().scene().objects[2].visible);
    assert_eq!(
        max_difference(&viewport_image(&mut harness), &shown),
        0,
        "undo restores the image"
    );

    harness.key_press_modifiers(
        egui::Modifiers::COMMAND | egui::Modifiers::SHIFT,
        egui::Key::Z,
    );
    harness.run();
    assert!(
        !harness.state().scene().objects[2].visible,
        "redo hides it again"
    );
}

#[test]
fn clicking_an_object_selects_it_and_ctrl_drag_turns_it() {
    let mut harness = workbench(Scripted::default());
    let rect = harness.state().view().viewport_rect.unwrap();
    // The course's sphere sits left of centre.
    let scene = harness.state().scene().clone();
    let aspect = rect.width() / rect.height();
    let clip = scene.camera.clip_from_world(aspect);
    let ndc = clip.project_point3(scene.objects[1].position);
    let at = egui::pos2(
        rect.left() + (ndc.x + 1.0) / 2.0 * rect.width(),
        rect.top() + (1.0 - ndc.y) / 2.0 * rect.height(),
    );
    click_at(&mut harness, at, egui::Modifiers::NONE);
    assert_eq!(
        harness.state().view().selected,
        Some(1),
        "the sphere is selected"
    );
    assert!(
        harness.query_by_label("Radius").is_some(),
        "its fields are shown"
    );

    let before = harness.state().scene().objects[1].rotation_deg;
    harness.event(egui::Event::ModifiersChanged(egui::Modifiers::COMMAND));
    harness.drag_at(at);
    harness.hover_at(at + egui::vec2(30.0, 0.0));
    harness.hover_at(at + egui::vec2(60.0, 0.0));
    harness.drop_at(at + egui::vec2(60.0, 0.0));
    harness.event(egui::Event::ModifiersChanged(egui::Modifiers::NONE));
    harness.run();
    let after = harness.state().scene().objects[1].rotation_deg;
    assert!(
        after.y > before.y + 10.0,
        "ctrl-drag turned the sphere: {before} -> {after}"
    );
    assert_eq!(
        harness.state().scene().camera,
        Scene::default().camera,
        "and did not orbit"
    );
}

#[test]
fn orbiting_moves_the_eye_but_is_not_an_edit() {
    let mut harness = workbench(Scripted::default());
    let rect = harness.state().view().viewport_rect.unwrap();
    let eye = harness.state().scene().camera.eye;
    harness.drag_at(rect.center());
    harness.hover_at(rect.center() + egui::vec2(80.0, 20.0));
    harness.drop_at(rect.center() + egui::vec2(80.0, 20.0));
    harness.run();
    let moved = harness.state().scene().camera.eye;
    assert!(moved.distance(eye) > 0.1, "the eye moved: {eye} -> {moved}");
    let target = harness.state().scene().camera.target;
    assert!(
        (moved - target).length() - (eye - target).length() < 1e-3,
        "orbit keeps the distance"
    );
    harness.get_by_label("Reset view").click();
    harness.run();
    assert_eq!(harness.state().scene().camera.eye, eye);
}

#[test]
fn open_and_save_go_through_the_dialog_seam() {
    let dir = tempfile::tempdir().unwrap();
    let dialogs = Scripted::default();
    let mut harness = workbench(dialogs.clone());

    // A bad scene: a message, and the current scene stays.
    let bad = dir.path().join("bad.json");
    std::fs::write(&bad, r#"{"light": {"exponent": -1}}"#).unwrap();
    dialogs.answer(Some(bad));
    harness.get_by_label("Open scene…").click();
    harness.run();
    let status = harness.state().status().cloned().expect("a message");
    assert!(
        status.is_error && status.text.contains("light.exponent"),
        "{status:?}"
    );
    assert_eq!(*harness.state().scene(), Scene::default());
    assert!(
        harness.query_by_label_contains("light.exponent").is_some(),
        "the message is on screen"
    );
    // A spot whose cone is inside out: the same.
    let bad = dir.path().join("bad-spot.json");
    std::fs::write(
        &bad,
        r#"{"lights": [{"kind": "spot", "inner_deg": 40, "outer_deg": 30}]}"#,
    )
    .unwrap();
    dialogs.answer(Some(bad));
    harness.get_by_label("Open scene…").click();
    harness.run();
    let status = harness.state().status().cloned().expect("a message");
    assert!(
        status.is_error && status.text.contains("lights[0].outer_deg"),
        "{status:?}"
    );
    assert_eq!(*harness.state().scene(), Scene::default());
    // Not an edit (the pointer moving, a frame drawn): the error stays a while, then goes.
    for _ in 0..20 {
        harness.hover_at(egui::pos2(300.0, 300.0));
        harness.step();
    }
    assert!(harness.state().status().is_some(), "5 s later, still said");
    for _ in 0..14 {
        harness.step();
    }
    assert_eq!(harness.state().status(), None, "8.5 s later, gone");
    dialogs.answer(Some(dir.path().join("bad-spot.json")));
    harness.get_by_label("Open scene…").click();
    harness.run();
    assert!(harness.state().status().unwrap().is_error);
    // The next edit is about something else: the error goes.
    harness.get_by_label("Gouraud").click();
    harness.run();
    assert_eq!(
        harness.state().status(),
        None,
        "the old error stays beside a new edit"
    );
    harness.get_by_label("Phong").click();
    harness.run();

    // A good one opens.
    let good = dir.path().join("good.json");
    std::fs::write(&good, r#"{"shading": "flat", "light": {"exponent": 7}}"#).unwrap();
    dialogs.answer(Some(good.clone()));
    harness.get_by_label("Open scene…").click();
    harness.run();
    assert_eq!(harness.state().scene().shading, Shading::Flat);
    assert_eq!(harness.state().scene().objects[0].material.shininess, 7.0);

    // Save writes the scene file whole.
    let saved = dir.path().join("saved.json");
    dialogs.answer(Some(saved.clone()));
    harness.get_by_label("Save scene…").click();
    harness.run();
    assert_eq!(
        Scene::load(&saved).unwrap().objects[0].material.shininess,
        7.0
    );

    // An unwritable place: a message, nothing lost.
    dialogs.answer(Some(dir.path().join("no/such/folder/x.json")));
    harness.get_by_label("Save scene…").click();
    harness.run();
    assert!(harness.state().status().unwrap().is_error);
    assert_eq!(harness.state().scene().objects[0].material.shininess, 7.0);
    assert_eq!(
        *dialogs.asked.lock().unwrap(),
        [
            "Open scene",
            "Open scene",
            "Open scene",
            "Open scene",
            "Save scene",
            "Save scene"
        ]
    );
}

#[test]
fn a_broken_texture_is_refused_with_a_message() {
    let dir = tempfile::tempdir().unwrap();
    let corrupt = dir.path().join("corrupt.png");
    std::fs::write(&corrupt, b"\x89PNG\r\n\x1a\nnope").unwrap();
    let dialogs = Scripted::default();
    let mut harness = workbench(dialogs.clone());
    scroll_and_click(&mut harness, "Sphere 2");
    harness.run();
    assert_eq!(harness.state().view().selected, Some(1));
    dialogs.answer(Some(corrupt));
    scroll_and_click(&mut harness, "Load texture…");
    harness.step();
    // Decoded off the UI thread, then said.
    wait_for_opening(&mut harness);
    assert_eq!(*dialogs.asked.lock().unwrap(), ["Load texture"]);
    let status = harness.state().status().cloned().unwrap();
    assert!(
        status.is_error && status.text.contains("corrupt.png"),
        "{status:?}"
    );
    assert_eq!(
        *harness.state().scene(),
        Scene::default(),
        "the sphere keeps its texture"
    );
}

/// The Material panel's relief map: a built-in one at a click, drawn as `lightbench render`
/// draws it; a broken file refused with a message, the map there kept; undo takes it away.
#[test]
fn a_normal_map_from_the_panel_is_drawn_and_a_broken_one_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let corrupt = dir.path().join("corrupt.png");
    std::fs::write(&corrupt, b"\x89PNG\r\n\x1a\nnope").unwrap();
    let dialogs = Scripted::default();
    let mut harness = workbench(dialogs.clone());
    scroll_and_click(&mut harness, "Sphere 2");
    harness.run();
    scroll_and_click(&mut harness, "normal map");
    harness.run();
    let relief = harness.state().scene().objects[1].material.relief.clone();
    assert_eq!(
        relief,
        Some(lightbench::scene::Relief::normal("builtin:bumps_normal"))
    );
    let image = viewport_image(&mut harness);
    assert_viewport_is_render(&harness, &image, "the bumped sphere");
    let without = reference_render(&Scene::default(), image.width(), image.height());
    assert!(max_difference(&image, &without) > 20, "the bumps show");

    dialogs.answer(Some(corrupt));
    scroll_and_click(&mut harness, "Load map…");
    harness.step();
    wait_for_opening(&mut harness);
    assert_eq!(*dialogs.asked.lock().unwrap(), ["Load normal map"]);
    let status = harness.state().status().cloned().unwrap();
    assert!(
        status.is_error && status.text.contains("corrupt.png"),
        "{status:?}"
    );
    assert_eq!(
        harness.state().scene().objects[1].material.relief,
        relief,
        "the map there is kept"
    );

    harness.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::Z);
    harness.run();
    assert_eq!(harness.state().scene().objects[1].material.relief, None);
}

#[test]
fn a_resize_reallocates_the_target_once() {
    let mut harness = workbench(Scripted::default());
    viewport_image(&mut harness);
    let (_, before) = harness.state().viewport_counts().unwrap();
    harness.set_size(egui::vec2(900.0, 600.0));
    harness.run();
    let resized = viewport_image(&mut harness);
    harness.run();
    viewport_image(&mut harness);
    let (_, after) = harness.state().viewport_counts().unwrap();
    let rect = harness.state().view().viewport_rect.unwrap();
    assert_eq!(resized.width(), rect.width().round() as u32);
    assert_eq!(after, before + 1, "one new target for one new size");
}

#[test]
fn whole_window_snapshots() {
    let mut harness = workbench(Scripted::default());
    harness.snapshot("workbench_course_scene");
    harness.get_by_label("Normals").click();
    harness.run();
    harness.snapshot("workbench_normals");
}

#[test]
fn dragging_the_light_marker_moves_the_light_across_the_view() {
    let mut harness = workbench(Scripted::default());
    harness.state_mut().scene_mut().lights[0].position = glam::Vec3::new(0.0, 2.0, 0.0);
    harness.run();
    let rect = harness.state().view().viewport_rect.unwrap();
    let scene = harness.state().scene().clone();
    let clip = scene.camera.clip_from_world(rect.width() / rect.height());
    let ndc = clip.project_point3(scene.lights[0].position);
    let at = egui::pos2(
        rect.left() + (ndc.x + 1.0) / 2.0 * rect.width(),
        rect.top() + (1.0 - ndc.y) / 2.0 * rect.height(),
    );
    harness.drag_at(at);
    harness.hover_at(at + egui::vec2(40.0, 0.0));
    harness.hover_at(at + egui::vec2(80.0, 0.0));
    harness.drop_at(at + egui::vec2(80.0, 0.0));
    harness.run();
    let after = harness.state().scene().clone();
    let moved = after.lights[0].position;
    assert!(moved.x > 0.3, "the light went right: {moved}");
    let forward = (scene.camera.target - scene.camera.eye).normalize();
    let depth = |p: glam::Vec3| (p - scene.camera.eye).dot(forward);
    assert!(
        (depth(moved) - depth(scene.lights[0].position)).abs() < 1e-3,
        "in the plane facing the camera"
    );
    assert_eq!(
        after.camera, scene.camera,
        "dragging the light does not orbit"
    );
    harness.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::Z);
    harness.run();
    assert_eq!(
        harness.state().scene().lights[0].position,
        scene.lights[0].position,
        "undo puts it back"
    );
}

/// eframe's storage, in memory.
#[derive(Default)]
struct MemoryStorage(std::collections::HashMap<String, String>);

impl eframe::Storage for MemoryStorage {
    fn get_string(&self, key: &str) -> Option<String> {
        self.0.get(key).cloned()
    }
    fn set_string(&mut self, key: &str, value: String) {
        self.0.insert(key.to_string(), value);
    }
    fn remove_string(&mut self, key: &str) {
        self.0.remove(key);
    }
    fn flush(&mut self) {}
}

#[test]
fn the_last_session_comes_back() {
    use eframe::App;
    let mut harness = workbench(Scripted::default());
    harness
        .get_by_label("Shininess n")
        .set_value_accesskit(77.0);
    harness.get_by_label("Gouraud").click();
    harness.get_by_label("1×").click();
    harness.run();
    let mut storage = MemoryStorage::default();
    harness.state_mut().save(&mut storage);
    let storage: &'static MemoryStorage = Box::leak(Box::new(storage));

    let mut again = workbench_with(Scripted::default(), None, Some(storage));
    again.run();
    let state = again.state();
    assert_eq!(state.scene().objects[0].material.shininess, 77.0);
    assert_eq!(state.scene().shading, Shading::Gouraud);
    assert_eq!(state.view().msaa, 1);
}

/// A file dropped on the window, as the windowing layer hands it to egui.
#[derive(Debug)]
struct Dropped(PathBuf);

impl egui::DroppedFile for Dropped {
    fn path(&self) -> &Path {
        &self.0
    }
    fn bytes(&self) -> Result<Vec<u8>, String> {
        std::fs::read(&self.0).map_err(|e| e.to_string())
    }
}

/// Drops a file on the window, and waits for what it starts (a picture decoded, a scene
/// opened) to be done.
fn drop_file(harness: &mut Harness<'static, Workbench>, path: &Path) {
    harness
        .input_mut()
        .dropped_files
        .push(Arc::new(Dropped(path.to_path_buf())));
    harness.step();
    wait_for_opening(harness);
}

#[test]
fn dropped_files_open_scenes_and_give_textures() {
    let dir = tempfile::tempdir().unwrap();
    let mut harness = workbench(Scripted::default());

    let red = dir.path().join("red.png");
    RgbaImage::from_pixel(8, 8, image::Rgba([255, 0, 0, 255]))
        .save(&red)
        .unwrap();
    drop_file(&mut harness, &red);
    let status = harness.state().status().cloned().unwrap();
    assert!(
        status.is_error && status.text.contains("Select an object"),
        "{status:?}"
    );

    scroll_and_click(&mut harness, "Sphere 2");
    harness.run();
    drop_file(&mut harness, &red);
    match &harness.state().scene().objects[1].material.surface {
        lightbench::scene::Surface::Texture(path) => assert!(path.ends_with("red.png"), "{path}"),
        other => panic!("the sphere should have the dropped texture, has {other:?}"),
    }
    let image = viewport_image(&mut harness);
    let red_pixels = image
        .pixels()
        .filter(|p| p.0[0] > 60 && p.0[1] < 30 && p.0[2] < 30)
        .count();
    assert!(
        red_pixels > 1000,
        "the sphere is red now ({red_pixels} pixels)"
    );

    // An OBJ dropped with its MTL and a picture: the mesh is added, and the others are its
    // own (no error, the selected sphere keeps its texture).
    for file in ["cube.obj", "cube.mtl"] {
        harness
            .input_mut()
            .dropped_files
            .push(Arc::new(Dropped(mesh_fixture(file))));
    }
    let blue = dir.path().join("blue.png");
    RgbaImage::from_pixel(8, 8, image::Rgba([0, 0, 255, 255]))
        .save(&blue)
        .unwrap();
    harness
        .input_mut()
        .dropped_files
        .push(Arc::new(Dropped(blue)));
    harness.step();
    wait_for_opening(&mut harness);
    let status = harness.state().status().cloned().unwrap();
    assert!(
        !status.is_error && status.text.starts_with("Added cube.obj"),
        "{status:?}"
    );
    assert!(matches!(
        &harness.state().scene().objects[1].material.surface,
        lightbench::scene::Surface::Texture(path) if path.ends_with("red.png")
    ));

    let scene = dir.path().join("dropped.json");
    std::fs::write(&scene, r#"{"shading": "normals"}"#).unwrap();
    drop_file(&mut harness, &scene);
    assert_eq!(harness.state().scene().shading, Shading::Normals);
    assert_eq!(harness.state().scene_path(), Some(scene.as_path()));
}

#[test]
fn a_collapsed_viewport_draws_nothing_and_survives() {
    let mut harness = workbench(Scripted::default());
    viewport_image(&mut harness);
    let (_, allocations) = harness.state().viewport_counts().unwrap();
    // Shorter than the toolbar and the status line: no room is left for the viewport.
    harness.set_size(egui::vec2(1000.0, 20.0));
    harness.run();
    harness.render().expect("renders without the viewport");
    let rect = harness.state().view().viewport_rect.unwrap();
    assert!(
        rect.width() < 1.0 || rect.height() < 1.0,
        "collapsed: {rect:?}"
    );
    assert_eq!(
        harness.state().viewport_counts().unwrap().1,
        allocations,
        "no target for an empty viewport"
    );
    harness.set_size(egui::vec2(1000.0, 760.0));
    harness.run();
    assert!(
        orange_pixels(&viewport_image(&mut harness)) > 1000,
        "and it comes back"
    );
}

/// Runs frames until the background work (a capture, a save) is done.
fn wait_for_picture(harness: &mut Harness<'static, Workbench>) {
    let started = web_time::Instant::now();
    while started.elapsed().as_secs() < HANG_SECONDS {
        harness.step();
        if !harness.state().busy() {
            break;
        }
        std::thread::sleep(std::time::Duration::from_millis(5));
    }
    assert!(!harness.state().busy(), "the background work finished");
    harness.run();
}

/// Runs frames until a scene opening in the background has opened (or failed).
fn wait_for_opening(harness: &mut Harness<'static, Workbench>) {
    let started = web_time::Instant::now();
    while started.elapsed().as_secs() < HANG_SECONDS {
        if !harness.state().opening() {
            break;
        }
        harness.step();
        std::thread::sleep(std::time::Duration::from_millis(5));
    }
    harness.run();
}

/// A capture's pixels, from its file.
fn shot_pixels(harness: &Harness<'static, Workbench>, index: usize) -> RgbaImage {
    image::open(&harness.state().gallery().shots[index].file)
        .unwrap()
        .to_rgba8()
}

fn workbench_keeping_captures_in(dir: &Path) -> Harness<'static, Workbench> {
    workbench_with(Scripted::default(), Some(dir.to_path_buf()), None)
}

#[test]
fn a_picture_is_the_scene_without_the_ui() {
    // A folder whose path is the same at every run and on every machine: the gallery's strip
    // shows it (and the snapshot below with it).
    let kept = Path::new("/tmp/lightbench-gallery-snapshot");
    let _ = std::fs::remove_dir_all(kept);
    let mut harness = workbench_keeping_captures_in(kept);
    // The viewport's size when the picture is taken (the gallery then takes some of its room).
    let rect = harness.state().view().viewport_rect.unwrap();
    harness.get_by_label("Take a picture").click();
    wait_for_picture(&mut harness);
    assert_eq!(harness.state().gallery().shots.len(), 1);
    let image = shot_pixels(&harness, 0);
    assert_eq!(
        image.dimensions(),
        (rect.width().round() as u32, rect.height().round() as u32),
        "the viewport's size"
    );
    let reference = reference_render(
        &harness.state().scene().clone(),
        image.width(),
        image.height(),
    );
    assert!(
        max_difference(&image, &reference) <= 2,
        "the capture is `lightbench render` of the scene"
    );
    assert!(
        harness.query_by_label("Capture 1").is_some(),
        "its thumbnail is in the gallery"
    );
    harness.snapshot("workbench_gallery");
}

#[test]
fn typed_size_and_transparency_go_into_the_picture() {
    let mut harness = workbench(Scripted::default());
    harness.state_mut().picture_settings_mut().size = lightbench::app::PictureSize::Fixed(97, 61);
    scroll_and_click(&mut harness, "transparent");
    harness.run();
    harness.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::P);
    wait_for_picture(&mut harness);
    let image = shot_pixels(&harness, 0);
    assert_eq!(image.dimensions(), (97, 61));
    assert_eq!(
        image.get_pixel(0, 0).0[3],
        0,
        "transparent where no object is"
    );
    assert!(
        harness.state().gallery().shots[0]
            .metadata
            .capture
            .transparent
    );
}

#[test]
fn saving_deleting_and_restoring_captures() {
    let dir = tempfile::tempdir().unwrap();
    let dialogs = Scripted::default();
    let mut harness = workbench(dialogs.clone());
    harness.state_mut().picture_settings_mut().size = lightbench::app::PictureSize::Fixed(64, 48);
    harness.get_by_label("Take a picture").click();
    wait_for_picture(&mut harness);
    harness.get_by_label("Capture 1").click();
    harness.run();

    // A failed save: a message, and the capture stays.
    dialogs.answer(Some(dir.path().join("no/such/folder/x.png")));
    harness.get_by_label("Save…").click();
    wait_for_picture(&mut harness);
    assert!(harness.state().status().unwrap().is_error);
    assert_eq!(
        harness.state().gallery().shots.len(),
        1,
        "the capture is kept"
    );

    // A good save writes a PNG that carries the scene.
    let saved = dir.path().join("shot.png");
    dialogs.answer(Some(saved.clone()));
    harness.get_by_label("Save…").click();
    wait_for_picture(&mut harness);
    assert_eq!(
        harness.state().gallery().shots[0].saved_to.as_deref(),
        Some(saved.as_path())
    );
    assert_eq!(
        lightbench::picture::read_metadata(&saved).unwrap().scene,
        *harness.state().scene()
    );

    // Restore its scene after an edit.
    harness
        .get_by_label("Shininess n")
        .set_value_accesskit(300.0);
    harness.run();
    harness.get_by_label("Restore scene").click();
    harness.run();
    assert_eq!(harness.state().scene().objects[0].material.shininess, 20.0);

    // Save all, numbered.
    let folder = dir.path().join("all");
    std::fs::create_dir(&folder).unwrap();
    dialogs.answer(Some(folder.clone()));
    harness.get_by_label("Save all…").click();
    wait_for_picture(&mut harness);
    assert!(folder.join("capture-001.png").exists());
    // Again into the same folder: nothing is replaced unasked.
    std::fs::write(folder.join("capture-001.png"), b"mine").unwrap();
    dialogs.answer(Some(folder.clone()));
    harness.get_by_label("Save all…").click();
    wait_for_picture(&mut harness);
    let status = harness.state().status().unwrap().clone();
    assert!(
        status.is_error && status.text.contains("has capture-001.png already"),
        "{status:?}"
    );
    assert_eq!(
        std::fs::read(folder.join("capture-001.png")).unwrap(),
        b"mine"
    );

    harness.get_by_label("Delete").click();
    harness.run();
    assert!(harness.state().gallery().shots.is_empty());
}

#[test]
fn without_the_desktop_s_dialog_lightbench_s_own_saves_opens_and_asks_before_replacing() {
    let dir = tempfile::tempdir().unwrap();
    let sub = dir.path().join("sub");
    std::fs::create_dir(&sub).unwrap();
    let dialogs = Scripted::default();
    dialogs.cannot_show();
    let mut harness = workbench(dialogs.clone());
    harness.state_mut().picture_settings_mut().size = lightbench::app::PictureSize::Fixed(64, 48);
    harness.get_by_label("Take a picture").click();
    wait_for_picture(&mut harness);
    harness.get_by_label("Capture 1").click();
    harness.run();

    // The desktop's dialog fails: lightbench's own opens, and the status line says so.
    harness.get_by_label("Save…").click();
    harness.run();
    assert!(
        harness
            .state()
            .status()
            .unwrap()
            .text
            .contains("lightbench's own is used")
    );
    harness.get_by_label("Save capture");
    // A folder's path typed goes there; a click on a folder goes into it.
    let name = harness.get_by_label("File name");
    assert_eq!(name.value().as_deref(), Some("capture-001.png"));
    name.set_text_value_accesskit(&dir.path().display().to_string());
    harness.run();
    harness.get_by_label("Save").click();
    harness.run();
    harness.get_by_label("sub/").click();
    harness.run();
    assert_eq!(
        harness.get_by_label("Folder").value().as_deref(),
        Some(sub.display().to_string().as_str())
    );
    // A name without an ending gets the type's (PNG).
    harness
        .get_by_label("File name")
        .set_text_value_accesskit("shot");
    harness.run();
    harness.get_by_label("Save").click();
    wait_for_picture(&mut harness);
    let saved = sub.join("shot.png");
    assert_eq!(
        lightbench::picture::read_metadata(&saved).unwrap().scene,
        *harness.state().scene()
    );

    // Saving over it asks first; "Keep it" goes back, "Replace" replaces.
    std::fs::write(&saved, b"not yet replaced").unwrap();
    harness.get_by_label("Save…").click();
    harness.run();
    harness
        .get_by_label("File name")
        .set_text_value_accesskit("shot.png");
    harness.run();
    harness.get_by_label("Save").click();
    harness.run();
    harness.get_by_label("shot.png is there already. Replace it?");
    harness.get_by_label("Keep it").click();
    harness.run();
    assert_eq!(std::fs::read(&saved).unwrap(), b"not yet replaced");
    harness.get_by_label("Save").click();
    harness.run();
    harness.get_by_label("Replace").click();
    wait_for_picture(&mut harness);
    assert!(lightbench::picture::read_metadata(&saved).is_ok());

    // The name's ending chooses the type.
    harness.get_by_label("Save…").click();
    harness.run();
    harness
        .get_by_label("File name")
        .set_text_value_accesskit("shot.jpg");
    harness.run();
    harness.get_by_label("Save").click();
    wait_for_picture(&mut harness);
    assert_eq!(
        &std::fs::read(sub.join("shot.jpg")).unwrap()[..2],
        [0xff, 0xd8]
    );
    // An EXR is the capture rendered again, in the background: its light, with its metadata.
    harness.get_by_label("Save…").click();
    harness.run();
    harness
        .get_by_label("File name")
        .set_text_value_accesskit("shot.exr");
    harness.run();
    harness.get_by_label("Save").click();
    wait_for_picture(&mut harness);
    let exr = sub.join("shot.exr");
    assert_eq!(&std::fs::read(&exr).unwrap()[..4], [0x76, 0x2f, 0x31, 0x01]);
    assert_eq!(
        lightbench::picture::read_metadata(&exr).unwrap(),
        lightbench::picture::read_metadata(&saved).unwrap()
    );
    assert!(harness.state().status().unwrap().text.contains("shot.exr"));
    // An ending of no type it saves is refused in the dialog, which stays open.
    harness.get_by_label("Save…").click();
    harness.run();
    harness
        .get_by_label("File name")
        .set_text_value_accesskit("shot.bmp");
    harness.run();
    harness.get_by_label("Save").click();
    harness.run();
    harness.get_by_label(
        "shot.bmp cannot be saved as that type: end the name with .png, .jpg, .jpeg or .exr",
    );
    harness.get_by_label("Cancel").click();
    harness.run();
    assert_eq!(harness.state().status().unwrap().text, "No file chosen");
    assert!(!sub.join("shot.bmp").exists());

    // Save all: a new folder made in the dialog, then chosen.
    harness.get_by_label("Save all…").click();
    harness.run();
    harness.get_by_label("New folder…").click();
    harness.run();
    harness
        .get_by_label("New folder's name")
        .set_text_value_accesskit("all");
    harness.run();
    harness.get_by_label("Make it").click();
    harness.run();
    harness.get_by_label("Choose this folder").click();
    wait_for_picture(&mut harness);
    assert!(sub.join("all/capture-001.png").exists());

    // Opening: a scene's dialog starts in the last folder a scene was chosen in (none yet,
    // and not the pictures' one); the folder typed goes there, then a click on a file and
    // Open.
    let mut scene = Scene::default();
    scene.objects[0].material.shininess = 77.0;
    std::fs::write(sub.join("all/mine.json"), scene.to_json()).unwrap();
    harness.get_by_label("Open scene…").click();
    harness.run();
    assert_ne!(
        harness.get_by_label("Folder").value().as_deref(),
        Some(sub.join("all").display().to_string().as_str()),
        "a scene is not looked for where the pictures went"
    );
    harness
        .get_by_label("File name")
        .set_text_value_accesskit(&sub.join("all").display().to_string());
    harness.run();
    harness.get_by_label("Open").click();
    harness.run();
    harness.get_by_label("mine.json").click();
    harness.run();
    harness.get_by_label("Open").click();
    harness.run();
    assert_eq!(harness.state().scene().objects[0].material.shininess, 77.0);
    assert_eq!(
        harness.state().scene_path(),
        Some(sub.join("all/mine.json").as_path())
    );

    // The desktop's dialog was tried once, and the change said once.
    assert_eq!(*dialogs.asked.lock().unwrap(), ["Save capture"]);
}

#[test]
fn unsaved_captures_survive_a_restart() {
    let dir = tempfile::tempdir().unwrap();
    let mut harness = workbench_keeping_captures_in(dir.path());
    harness.state_mut().picture_settings_mut().size = lightbench::app::PictureSize::Fixed(40, 30);
    harness.get_by_label("Take a picture").click();
    wait_for_picture(&mut harness);
    let image = shot_pixels(&harness, 0);
    drop(harness);

    let again = workbench_keeping_captures_in(dir.path());
    assert_eq!(again.state().gallery().shots.len(), 1);
    assert_eq!(max_difference(&shot_pixels(&again, 0), &image), 0);
    assert_eq!(
        *again.state().gallery().shots[0].preview,
        image,
        "a small capture is its own preview"
    );
}

#[test]
fn a_long_capture_can_be_cancelled_and_the_window_keeps_drawing() {
    let mut harness = workbench(Scripted::default());
    harness.state_mut().picture_settings_mut().size =
        lightbench::app::PictureSize::Fixed(3840, 2160);
    harness.state_mut().picture_settings_mut().supersample = 4;
    harness.run();
    harness.get_by_label("Take a picture").click();
    harness.step();
    assert!(harness.state().gallery().job.is_some());
    // The window draws while the capture renders.
    harness.get_by_label("Unlit").click();
    harness.step();
    assert_eq!(harness.state().scene().shading, Shading::Unlit);
    scroll_and_click(&mut harness, "Cancel");
    wait_for_picture(&mut harness);
    assert!(harness.state().gallery().shots.is_empty());
    assert_eq!(harness.state().status().unwrap().text, "Capture cancelled");
}

#[test]
fn dropping_or_opening_a_capture_restores_its_scene() {
    let dir = tempfile::tempdir().unwrap();
    let capture = dir.path().join("capture.png");
    let made = std::process::Command::new(env!("CARGO_BIN_EXE_lightbench"))
        .args(["render", "--size", "32x24", "--out"])
        .arg(&capture)
        .arg("--scene")
        .arg({
            let scene = dir.path().join("s.json");
            std::fs::write(
                &scene,
                r#"{"shading": "gouraud", "light": {"exponent": 5}}"#,
            )
            .unwrap();
            scene
        })
        .output()
        .unwrap();
    assert!(made.status.success());

    let dialogs = Scripted::default();
    let mut harness = workbench(dialogs.clone());
    drop_file(&mut harness, &capture);
    assert_eq!(harness.state().scene().shading, Shading::Gouraud);
    assert_eq!(harness.state().scene().objects[0].material.shininess, 5.0);

    harness.get_by_label("Reset to course defaults").click();
    harness.run();
    dialogs.answer(Some(capture));
    harness.get_by_label("Open scene…").click();
    harness.run();
    assert_eq!(harness.state().scene().objects[0].material.shininess, 5.0);
    assert_eq!(
        harness.state().scene_path(),
        None,
        "a capture is not a scene file to save over"
    );
}

/// The window's pixels inside `rect` (points; the harness draws one pixel a point).
fn window_part(harness: &mut Harness<'static, Workbench>, rect: egui::Rect) -> RgbaImage {
    let window = harness.render().expect("the harness renders");
    let (x, y) = (rect.left().round() as u32, rect.top().round() as u32);
    let (w, h) = (rect.width().round() as u32, rect.height().round() as u32);
    image::imageops::crop_imm(&window, x, y, w, h).to_image()
}

/// Each pane shows its own scene, as `lightbench render` draws it, below its label.
fn assert_panes_show_their_scenes(harness: &mut Harness<'static, Workbench>) {
    let markers = harness.state().view().show_markers;
    harness.state_mut().view_mut().show_markers = false;
    harness.run();
    let rects = harness.state().view().pane_rects.clone();
    for (i, rect) in rects.iter().enumerate() {
        let image = window_part(harness, *rect);
        let reference = reference_render(
            &harness.state().pane_scene(i),
            image.width(),
            image.height(),
        );
        // Below the label and the key-coloured bar.
        let top = 40;
        let (w, h) = image.dimensions();
        let cut =
            |im: &RgbaImage| image::imageops::crop_imm(im, 1, top, w - 2, h - top - 1).to_image();
        let diff = max_difference(&cut(&image), &cut(&reference));
        assert!(diff <= 1, "pane {i} differs from its render by {diff}");
    }
    harness.state_mut().view_mut().show_markers = markers;
    harness.run();
}

#[test]
fn compare_panes_show_their_own_exponents_and_orbit_together() {
    let mut harness = workbench(Scripted::default());
    harness.get_by_label("Compare panes").click();
    harness.run();
    assert!(harness.state().compare().on);
    assert_eq!(harness.state().view().pane_rects.len(), 2);
    // Labels in the panes' corners say their values.
    harness.get_by_label("A  Phong  n 10");
    harness.get_by_label("B  Phong  n 100");
    harness
        .get_by_label("B exponent n")
        .set_value_accesskit(400.0);
    harness.run();
    assert_eq!(harness.state().compare().panes[1].exponent(), Some(400.0));
    harness.get_by_label("B  Phong  n 400");
    assert_panes_show_their_scenes(&mut harness);
    let rects = harness.state().view().pane_rects.clone();
    let sharp = highlight_pixels(&window_part(&mut harness, rects[1]));
    let broad = highlight_pixels(&window_part(&mut harness, rects[0]));
    assert!(
        broad > 2 * sharp,
        "n 10: {broad} highlight pixels, n 400: {sharp}"
    );

    // Orbiting in pane B moves the shared camera: both panes follow.
    let eye = harness.state().scene().camera.eye;
    let b = harness.state().view().pane_rects[1];
    harness.drag_at(b.center());
    harness.hover_at(b.center() + egui::vec2(60.0, 15.0));
    harness.drop_at(b.center() + egui::vec2(60.0, 15.0));
    harness.run();
    assert!(harness.state().scene().camera.eye.distance(eye) > 0.1);
    assert_panes_show_their_scenes(&mut harness);

    // 4 panes: the 2 × 2 grid unless asked otherwise; undo takes the edits of the panes back
    // too.
    harness.get_by_label("4").click();
    harness.run();
    assert_eq!(
        harness.state().compare().arrangement,
        lightbench::compare::Arrangement::Grid
    );
    harness.get_by_label("side by side").click();
    harness.run();
    harness.get_by_label("2 × 2 grid").click();
    harness.run();
    let rects = harness.state().view().pane_rects.clone();
    assert_eq!(rects.len(), 4);
    assert!(
        (rects[0].top() - rects[1].top()).abs() < 0.5 && rects[2].top() > rects[0].bottom() - 1.0
    );
    harness.get_by_label("D  Phong  n 1000");
    harness.state_mut().undo();
    harness.run();
    assert_eq!(harness.state().compare().panes.len(), 4);
    assert_eq!(harness.state().view().pane_rects.len(), 4);
    harness.state_mut().undo();
    harness.state_mut().undo();
    harness.state_mut().undo();
    harness.run();
    assert_eq!(harness.state().compare().panes.len(), 2);
}

#[test]
fn the_lobe_plot_prints_each_panes_half_intensity_angle_and_marks_the_pointer() {
    let mut harness = workbench(Scripted::default());
    let half = |n: f32| 0.5f32.powf(1.0 / n).acos().to_degrees();
    harness.get_by_label(&format!(
        "Phong  n 20: half intensity at {:.1}° (R·V)",
        half(20.0)
    ));
    harness.get_by_label("Compare panes").click();
    harness.run();
    harness.state_mut().compare_mut().panes[1]
        .set(lightbench::compare::SHADING, Some(Shading::BlinnPhong));
    harness.run();
    harness.get_by_label(&format!(
        "A  Phong  n 10: half intensity at {:.1}° (R·V)",
        half(10.0)
    ));
    // Blinn-Phong on the same axis as Phong: twice its N·H angle from R.
    let b = lightbench::shading::half_intensity_angle(&lightbench::brdf::Lobe::from_shininess(
        lightbench::scene::SpecularModel::BlinnPhong,
        100.0,
    ));
    assert!((b - 2.0 * half(100.0)).abs() < 0.05);
    harness.get_by_label(&format!(
        "B  Blinn-Phong  n 100: half intensity at {b:.1}° (N·H {:.1}°)",
        b / 2.0
    ));

    // Point at the brightest pixel of pane A's sphere: its angle is small, and marked.
    let a = harness.state().view().pane_rects[0];
    let image = window_part(&mut harness, a);
    let (x, y, _) = image
        .enumerate_pixels()
        .filter(|(x, _, _)| *x < image.width() / 2)
        .max_by_key(|(_, _, p)| p.0[0] as u32 + p.0[1] as u32 + p.0[2] as u32)
        .unwrap();
    harness.hover_at(a.min + egui::vec2(x as f32 + 0.5, y as f32 + 0.5));
    harness.run();
    let hover = harness
        .state()
        .view()
        .hover
        .expect("a lit surface under the pointer");
    assert_eq!(hover.pane, 0);
    assert!(hover.angle_deg < 10.0, "{hover:?}");
    harness.get_by_label_contains("Pointer (A):");
    // Off the objects, nothing is marked.
    harness.hover_at(a.min + egui::vec2(20.0, 60.0));
    harness.run();
    assert_eq!(harness.state().view().hover, None);
}

#[test]
fn a_picture_in_compare_mode_is_every_pane_labelled() {
    let mut harness = workbench(Scripted::default());
    harness.get_by_label("Compare panes").click();
    harness.run();
    let rect = harness.state().view().viewport_rect.unwrap();
    harness.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::P);
    wait_for_picture(&mut harness);
    let shot = &harness.state().gallery().shots[0];
    assert_eq!(
        shot.metadata.compare.as_ref(),
        Some(harness.state().compare())
    );
    let image = shot_pixels(&harness, 0);
    assert_eq!(
        image.dimensions(),
        (rect.width().round() as u32, rect.height().round() as u32)
    );
    // Pane B's key colour along the top of its half.
    let [r, g, b] = lightbench::compare::COLOURS[1];
    assert_eq!(image.get_pixel(image.width() * 3 / 4, 0).0, [r, g, b, 255]);
    // Restoring it brings the panes back.
    harness.state_mut().compare_mut().on = false;
    harness.state_mut().compare_mut().panes[0].set(lightbench::compare::SHININESS, Some(3.0));
    harness.get_by_label("Capture 1").click();
    harness.run();
    harness.get_by_label("Restore scene").click();
    harness.run();
    assert!(harness.state().compare().on);
    assert_eq!(harness.state().compare().panes[0].exponent(), Some(10.0));
}

#[test]
fn the_sweep_dialog_checks_its_values_and_renders_a_sheet_into_the_gallery() {
    let mut harness = workbench(Scripted::default());
    scroll_and_click(&mut harness, "Sweep…");
    harness.run();
    assert!(harness.state().sweep_dialog().open);
    {
        let dialog = &mut harness.state_mut().sweep_dialog_mut();
        dialog.across_values = "1,abc".into();
        dialog.down_field.clear();
        dialog.cell = [64, 48];
    }
    harness.run();
    harness.get_by_label_contains("light.exponent=abc: not a number");
    harness.state_mut().sweep_dialog_mut().across_values = "1,16,256".into();
    harness.state_mut().sweep_dialog_mut().down_field = "shadng".into();
    harness.run();
    harness.get_by_label_contains("unknown field `shadng`");
    harness.state_mut().sweep_dialog_mut().down_field = "shading".into();
    harness.state_mut().sweep_dialog_mut().down_values = "phong,blinn_phong".into();
    harness.run();
    harness.get_by_label("3 × 2 cells of 64x48");
    harness.get_by_label("Render sweep").click();
    harness.run();
    wait_for_picture(&mut harness);
    let shot = &harness.state().gallery().shots[0];
    let spec = shot
        .metadata
        .sweep
        .clone()
        .expect("a sheet carries its sweep");
    assert_eq!(spec.across.field, "light.exponent");
    assert_eq!(spec.across.values, ["1", "16", "256"]);
    assert_eq!(spec.down.unwrap().values, ["phong", "blinn_phong"]);
    assert_eq!(spec.cell, [64, 48]);
    let sheet = shot_pixels(&harness, 0);
    assert!(sheet.width() > 3 * 64 && sheet.height() > 2 * 48);
}

/// A frame that changes nothing (the pointer crossing the panels) composites the last image
/// again; an edit renders once.
#[test]
fn frames_that_change_nothing_render_nothing() {
    let mut harness = workbench(Scripted::default());
    harness.render().unwrap();
    let before = harness.state().viewport_renders().unwrap();
    assert!(before >= 1);
    for y in [100.0, 200.0, 300.0, 400.0] {
        harness.hover_at(egui::pos2(900.0, y));
        harness.run();
        harness.render().unwrap();
    }
    assert_eq!(harness.state().viewport_renders().unwrap(), before);
    harness
        .get_by_label("Shininess n")
        .set_value_accesskit(50.0);
    harness.run();
    harness.render().unwrap();
    assert_eq!(harness.state().viewport_renders().unwrap(), before + 1);
}

/// Four panes draw through the window's one GPU cache: one set of pipelines, one copy of each
/// mesh and texture, however many panes there are; and a picture taken then shares it too.
#[test]
fn four_panes_share_one_set_of_pipelines_meshes_and_textures() {
    let mut harness = workbench(Scripted::default());
    harness.state_mut().wait_for_warm_up();
    viewport_image(&mut harness);
    let (single, _) = harness.state().viewport_counts().unwrap();
    // Made at start for both sample counts (a movement draws with MSAA 1).
    assert_eq!(
        (single.pipelines, single.meshes, single.textures),
        (4, 3, 2),
        "the course scene at MSAA 4 and 1: {single:?}"
    );
    harness.get_by_label("Compare panes").click();
    harness.run();
    harness.get_by_label("4").click();
    harness.run();
    assert_eq!(harness.state().view().pane_rects.len(), 4);
    viewport_image(&mut harness);
    let (four, _) = harness.state().viewport_counts().unwrap();
    assert_eq!(
        (four.pipelines, four.meshes, four.textures),
        (single.pipelines, single.meshes, single.textures),
        "four panes made GPU resources of their own: {four:?}"
    );
    // A picture of the panes renders through the same cache.
    // Called directly: with four panes' controls open the button is scrolled out of view.
    let ctx = harness.ctx.clone();
    harness.state_mut().take_picture(&ctx);
    wait_for_picture(&mut harness);
    assert_eq!(
        harness.state().gallery().shots.len(),
        1,
        "{:?}",
        harness.state().status()
    );
    let (after, _) = harness.state().viewport_counts().unwrap();
    assert_eq!(
        (after.pipelines, after.meshes, after.textures),
        (single.pipelines, single.meshes, single.textures),
        "the picture made GPU resources of its own: {after:?}"
    );
}

/// A scene with large textures opens in the background: the window keeps drawing the current
/// scene and says so, then the new scene comes in with its texture decoded once. A large
/// texture that fails to decode keeps the current scene, with a message.
#[test]
fn a_scene_with_large_textures_opens_without_stopping_the_window() {
    let dir = tempfile::tempdir().unwrap();
    // 2100 × 2100 noise: more pixels than the window decodes on its own thread.
    let big = image::RgbaImage::from_fn(2100, 2100, |x, y| {
        image::Rgba([
            (x * 7 % 256) as u8,
            (y * 13 % 256) as u8,
            ((x ^ y) % 256) as u8,
            255,
        ])
    });
    big.save(dir.path().join("big.png")).unwrap();
    let scene_file = dir.path().join("big.json");
    std::fs::write(
        &scene_file,
        r#"{"shading": "unlit", "objects": [{"kind": "sphere", "material": {"texture": "big.png"}}]}"#,
    )
    .unwrap();
    let mut harness = workbench(Scripted::default());
    viewport_image(&mut harness);
    let before = harness.state().viewport_counts().unwrap().0;
    harness.state_mut().open_scene(&scene_file);
    assert!(harness.state().opening(), "decoding in the background");
    assert_eq!(
        *harness.state().scene(),
        Scene::default(),
        "the current scene stays meanwhile"
    );
    assert!(
        harness
            .state()
            .status()
            .unwrap()
            .text
            .contains("decoding its textures"),
        "{:?}",
        harness.state().status()
    );
    wait_for_opening(&mut harness);
    assert!(!harness.state().opening(), "the scene opened");
    assert_eq!(harness.state().scene().shading, Shading::Unlit);
    assert_eq!(harness.state().scene().objects.len(), 1);
    let image = viewport_image(&mut harness);
    // Unlit shows the texture itself: the noise's many colours are on screen.
    let colours: std::collections::HashSet<[u8; 3]> =
        image.pixels().map(|p| [p.0[0], p.0[1], p.0[2]]).collect();
    assert!(colours.len() > 1000, "{} colours", colours.len());
    // Decoded once, when opening: drawing it uploaded nothing more.
    let after = harness.state().viewport_counts().unwrap().0;
    assert_eq!(
        after.textures,
        before.textures + 1,
        "{before:?} -> {after:?}"
    );

    // Cut short, the big texture fails to decode: the scene stays, with a message.
    let bytes = std::fs::read(dir.path().join("big.png")).unwrap();
    std::fs::write(dir.path().join("big.png"), &bytes[..bytes.len() / 2]).unwrap();
    std::fs::write(
        &scene_file,
        r#"{"shading": "flat", "objects": [{"kind": "torus", "material": {"texture": "big.png"}}]}"#,
    )
    .unwrap();
    harness.state_mut().open_scene(&scene_file);
    wait_for_opening(&mut harness);
    assert_eq!(
        harness.state().scene().shading,
        Shading::Unlit,
        "the scene stays"
    );
    let status = harness.state().status().unwrap();
    assert!(
        status.is_error && status.text.contains("big.png"),
        "{status:?}"
    );
}

/// When the captures folder cannot be used (here the path is a regular file), the window says
/// so at start and at each capture, and shows the capture large with its Save… at once.
#[test]
fn captures_that_cannot_be_kept_are_said_so_and_offered_for_saving() {
    let dir = tempfile::tempdir().unwrap();
    let not_a_folder = dir.path().join("captures");
    std::fs::write(&not_a_folder, b"a file, not a folder").unwrap();
    let mut harness = workbench_with(Scripted::default(), Some(not_a_folder.clone()), None);
    let status = harness
        .state()
        .status()
        .cloned()
        .expect("a message at start");
    assert!(
        status.is_error
            && status.text.contains("cannot be kept")
            && status.text.contains("captures"),
        "{status:?}"
    );
    harness.state_mut().picture_settings_mut().size = lightbench::app::PictureSize::Fixed(40, 30);
    let ctx = harness.ctx.clone();
    harness.state_mut().take_picture(&ctx);
    wait_for_picture(&mut harness);
    assert_eq!(
        harness.state().gallery().shots.len(),
        1,
        "the capture is in the gallery"
    );
    let status = harness.state().status().cloned().unwrap();
    assert!(
        status.text.contains("not kept across sessions"),
        "{status:?}"
    );
    assert_eq!(harness.state().gallery().viewing, Some(0), "shown large");
    harness.get_by_label("Save…");
    harness.get_by_label("Not kept across sessions: save the captures you want");
    assert!(
        std::fs::read(&not_a_folder).unwrap() == b"a file, not a folder",
        "left alone"
    );
}

/// Scrolls the side panel to the widget labelled `label`, as a person would, and clicks it.
fn scroll_and_click(harness: &mut Harness<'static, Workbench>, label: &str) {
    harness.get_by_label(label).scroll_to_me();
    harness.run();
    harness.get_by_label(label).click();
}

/// Where a world point shows in the viewport, in points.
fn on_screen(harness: &Harness<'static, Workbench>, world: glam::Vec3) -> egui::Pos2 {
    let rect = harness.state().view().viewport_rect.unwrap();
    let scene = harness.state().scene();
    let clip = scene.camera.clip_from_world(rect.width() / rect.height());
    let ndc = clip.project_point3(world);
    egui::pos2(
        rect.left() + (ndc.x + 1.0) / 2.0 * rect.width(),
        rect.top() + (1.0 - ndc.y) / 2.0 * rect.height(),
    )
}

fn drag(harness: &mut Harness<'static, Workbench>, from: egui::Pos2, by: egui::Vec2) {
    harness.drag_at(from);
    harness.hover_at(from + by / 2.0);
    harness.hover_at(from + by);
    harness.drop_at(from + by);
    harness.run();
}

#[test]
fn a_spot_light_added_in_the_panel_lights_the_view_drags_and_undoes() {
    use lightbench::scene::LightKind;
    let mut harness = workbench(Scripted::default());
    let before = viewport_image(&mut harness);
    harness.get_by_label("+ Spot").click();
    harness.run();
    let scene = harness.state().scene().clone();
    assert_eq!(scene.lights.len(), 2);
    assert_eq!(scene.lights[1].kind, LightKind::Spot);
    assert_eq!(harness.state().view().selected_light, 1);
    // Its fields are the panel's now.
    harness.get_by_role_and_label(egui::accesskit::Role::Slider, "Inner°");
    harness.get_by_role_and_label(egui::accesskit::Role::Slider, "Outer°");
    let lit = viewport_image(&mut harness);
    assert!(
        max_difference(&before, &lit) > 20,
        "the spot lights the floor"
    );
    // The viewport is still what `lightbench render` draws.
    let reference = reference_render(&scene, lit.width(), lit.height());
    assert!(max_difference(&lit, &reference) <= 1);

    // Drag its marker to the right: it moves in the plane facing the camera.
    let at = on_screen(&harness, scene.lights[1].position);
    drag(&mut harness, at, egui::vec2(60.0, 0.0));
    let moved = harness.state().scene().lights[1].position;
    assert!(
        moved.x > scene.lights[1].position.x + 0.3,
        "moved to {moved}"
    );
    assert_eq!(harness.state().scene().camera, scene.camera, "no orbit");
    assert_eq!(harness.state().scene().lights[0], scene.lights[0]);

    // Undo the drag, then the new light.
    harness.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::Z);
    harness.run();
    assert_eq!(
        harness.state().scene().lights[1].position,
        scene.lights[1].position
    );
    harness.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::Z);
    harness.run();
    assert_eq!(harness.state().scene().lights.len(), 1);
}

/// The course's light is out of view: its marker sits at the viewport's edge, and dragging
/// that marker moves the light into view (it used to orbit the camera).
#[test]
fn dragging_the_edge_marker_of_a_light_out_of_view_moves_the_light() {
    let mut harness = workbench(Scripted::default());
    let scene = harness.state().scene().clone();
    let rect = harness.state().view().viewport_rect.unwrap();
    // Where the marker is: from the centre towards the light, at the edge (14 points in).
    let view = scene
        .camera
        .view_from_world()
        .transform_point3(scene.lights[0].position);
    let towards = egui::vec2(view.x, -view.y).normalized();
    let inside = rect.shrink(14.0);
    let half = inside.size() / 2.0;
    let reach = (half.x / towards.x.abs().max(1e-6)).min(half.y / towards.y.abs().max(1e-6));
    let marker = inside.center() + towards * reach;
    let to = inside.center() + egui::vec2(100.0, -150.0);
    drag(&mut harness, marker, to - marker);
    let after = harness.state().scene();
    assert_eq!(after.camera, scene.camera, "the camera did not orbit");
    let moved = after.lights[0].position;
    assert_ne!(moved, scene.lights[0].position);
    // It is where the pointer let go.
    let shown = on_screen(&harness, moved);
    assert!(
        shown.distance(to) < 2.0,
        "the light shows at {shown:?}, dropped at {to:?}"
    );
}

/// A light's name keeps off the other lights' markers: with a spot just up and to the right of
/// the selected point light, where its name would go, the name goes elsewhere, in the view and
/// on no marker; the out-of-view light's label too.
#[test]
fn marker_labels_cover_no_other_marker() {
    use lightbench::scene::{Light, LightKind};
    let mut harness = workbench(Scripted::default());
    harness.run();
    let camera = harness.state().scene().camera.clone();
    let world_from_view = camera.view_from_world().inverse();
    let (right, up) = (
        world_from_view.transform_vector3(glam::Vec3::X),
        world_from_view.transform_vector3(glam::Vec3::Y),
    );
    let point = camera.target + up * 1.5;
    {
        let scene = harness.state_mut().scene_mut();
        scene.lights[0].position = point;
        let mut spot = Light::new(LightKind::Spot);
        spot.position = point + (right + up) * 0.3;
        scene.lights.push(spot);
        // A third, behind the camera: its marker at the view's edge.
        scene.lights.push(Light {
            position: camera.eye + (camera.eye - camera.target) + right * 4.0,
            ..Light::new(LightKind::Point)
        });
    }
    harness.state_mut().view_mut().selected_light = 0;
    harness.run();
    let lights = harness.state().scene().lights.clone();
    let (at, spot_at) = (
        on_screen(&harness, lights[0].position),
        on_screen(&harness, lights[1].position),
    );
    let offset = spot_at - at;
    assert!(
        (15.0..60.0).contains(&offset.x) && (-60.0..-15.0).contains(&offset.y),
        "the spot is up and to the right of the point light: {offset:?}"
    );
    let view = harness.state().view();
    let viewport = view.viewport_rect.unwrap();
    let labels = view.marker_labels.clone();
    let name = labels
        .iter()
        .find(|(text, _)| text == "Light 1 (point)")
        .map(|l| l.1)
        .expect("the selected light's name");
    let spot_marker = egui::Rect::from_center_size(spot_at, egui::Vec2::splat(26.0));
    assert!(
        !name.intersects(spot_marker),
        "{name:?} covers the spot's marker at {spot_at:?}"
    );
    let edge = labels
        .iter()
        .find(|(text, _)| text == "Light 3 (point): out of view, drag it in")
        .map(|l| l.1)
        .unwrap_or_else(|| panic!("the label of the light out of view in {labels:?}"));
    for label in [name, edge] {
        assert!(viewport.contains_rect(label), "{label:?} in {viewport:?}");
    }
    assert!(!edge.intersects(name));
}

/// A preset chosen in the Material panel's menu: the object's Ka, Kd, Ks and n become the
/// table's, and the viewport's pixels on it are the CPU formula's.
#[test]
fn a_preset_from_the_menu_renders_as_the_cpu_formula_says() {
    use lightbench::scene::{Material, Preset};
    let mut harness = workbench(Scripted::default());
    scroll_and_click(&mut harness, "Sphere 2");
    harness.run();
    harness.get_by_label("Preset").scroll_to_me();
    harness.run();
    harness.get_by_label("Preset").click();
    harness.run();
    harness.get_by_label("Gold").click();
    harness.run();
    let scene = harness.state().scene().clone();
    assert_eq!(scene.objects[1].material, Material::preset(Preset::Gold));

    let image = viewport_image(&mut harness);
    let (w, h) = image.dimensions();
    let inverse = (scene.camera.clip_from_world(w as f32 / h as f32)).inverse();
    let object = &scene.objects[1];
    let model = lightbench::mesh::Meshes::default()
        .get(object, scene.normals, std::path::Path::new("."))
        .unwrap();
    let mesh = &model.mesh;
    let world = object.world_from_object();
    let lighting = lightbench::shading::Lighting::new(&scene.lights, scene.color_space);
    let k = lightbench::shading::Reflectance::of(&object.material);
    let (mut compared, mut worst) = (0, 0u8);
    // Pixels across the sphere, away from its silhouette.
    let centre = on_screen(&harness, object.position);
    let rect = harness.state().view().viewport_rect.unwrap();
    for dy in (-40..=40).step_by(8) {
        for dx in (-40..=40).step_by(8) {
            let (x, y) = (
                (centre.x - rect.left()) as i32 + dx,
                (centre.y - rect.top()) as i32 + dy,
            );
            let ndc = glam::Vec2::new(
                2.0 * (x as f32 + 0.5) / w as f32 - 1.0,
                1.0 - 2.0 * (y as f32 + 0.5) / h as f32,
            );
            let near = inverse.project_point3(ndc.extend(0.0));
            let far = inverse.project_point3(ndc.extend(1.0));
            let dir = (far - near).normalize();
            let Some(hit) = lightbench::mesh::ray_hit_detail(mesh, world, near, dir) else {
                continue;
            };
            let corners = &mesh.indices[hit.triangle * 3..hit.triangle * 3 + 3];
            let normal: glam::Vec3 = corners
                .iter()
                .zip(hit.weights)
                .map(|(&i, w)| glam::Vec3::from(mesh.vertices[i as usize].normal) * w)
                .sum();
            let normal = world
                .inverse()
                .transpose()
                .transform_vector3(normal)
                .normalize();
            let fragment = lightbench::shading::Fragment {
                surface: glam::Vec3::ONE,
                normal,
                position: near + dir * hit.t,
                tangent: glam::Vec3::ZERO,
            };
            let expected = lightbench::shading::shade(
                scene.shading,
                &lightbench::shading::Output::of(&scene),
                &lighting,
                &k,
                scene.camera.eye,
                &fragment,
            );
            let actual = image.get_pixel(x as u32, y as u32).0;
            for c in 0..3 {
                let e = (expected[c] * 255.0).round() as u8;
                worst = worst.max(actual[c].abs_diff(e));
            }
            compared += 1;
        }
    }
    assert!(compared > 60, "{compared} pixels on the sphere");
    assert!(
        worst <= 2,
        "the gold sphere is {worst} steps from the formula"
    );
}

/// A directional light's arrow points at the camera's target from a third of the way to the
/// eye; dragging its tail turns the light, and nothing else moves.
#[test]
fn dragging_a_directional_lights_arrow_turns_it() {
    use lightbench::scene::LightKind;
    let mut harness = workbench(Scripted::default());
    harness.get_by_label("+ Directional").click();
    harness.run();
    let scene = harness.state().scene().clone();
    let light = &scene.lights[1];
    assert_eq!(light.kind, LightKind::Directional);
    let reach = (scene.camera.eye - scene.camera.target).length() / 3.0;
    let tail = scene.camera.target - light.direction.normalize() * reach;
    let at = on_screen(&harness, tail);
    drag(&mut harness, at, egui::vec2(-80.0, 30.0));
    let after = harness.state().scene();
    let turned = after.lights[1].direction;
    assert!(
        turned.normalize().dot(light.direction.normalize()) < 0.99,
        "the light turned: {} to {turned}",
        light.direction
    );
    assert!((turned.length() - 1.0).abs() < 1e-4);
    assert_eq!(after.camera, scene.camera);
    assert_eq!(after.lights[0], scene.lights[0]);
    // The tail went the pointer's way: left on screen, so the light travels more to the right.
    let right = (scene.camera.target - scene.camera.eye)
        .cross(scene.camera.up)
        .normalize();
    assert!(turned.dot(right) > light.direction.normalize().dot(right));
}

/// A double-click resets the view and selects nothing: its first click's pick is taken back.
#[test]
fn a_double_click_resets_the_view_without_selecting() {
    let mut harness = workbench(Scripted::default());
    let home = harness.state().scene().camera.clone();
    harness.state_mut().scene_mut().camera.eye = glam::Vec3::new(3.0, 4.0, 6.0);
    harness.run();
    let sphere = on_screen(&harness, harness.state().scene().objects[1].position);
    harness.event(egui::Event::PointerMoved(sphere));
    // The harness runs a frame of 0.25 s for each event: give the double-click the time its
    // four events take there.
    harness
        .ctx
        .options_mut(|o| o.input_options.max_double_click_delay = 1.0);
    for pressed in [true, false, true, false] {
        harness.event(egui::Event::PointerButton {
            pos: sphere,
            button: egui::PointerButton::Primary,
            pressed,
            modifiers: egui::Modifiers::NONE,
        });
    }
    harness.step();
    harness.run();
    assert_eq!(harness.state().scene().camera, home, "the view was reset");
    assert_eq!(harness.state().view().selected, None, "nothing selected");
    // One click still selects.
    click_at(&mut harness, sphere, egui::Modifiers::NONE);
    assert_eq!(harness.state().view().selected, Some(1));
}

/// A session saved by an older lightbench, whose scene this one cannot read (its materials
/// were another shape): the scene's file opens again, and the status line says so.
#[test]
fn a_session_from_an_older_version_opens_its_scene_file_again() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("mine.json");
    std::fs::write(&file, r#"{"shading": "flat", "light": {"exponent": 9}}"#).unwrap();
    let mut storage = MemoryStorage::default();
    // The older session's form: its scene's material an enum this version does not read.
    let old = format!(
        r#"(scene: (objects: [(kind: sphere, material: Color("ff0000"))]), scene_path: Some("{}"), home_camera: (), msaa: 4)"#,
        file.display()
    );
    eframe::Storage::set_string(&mut storage, "lightbench session", old);
    let storage: &'static MemoryStorage = Box::leak(Box::new(storage));
    let mut harness = workbench_with(Scripted::default(), None, Some(storage));
    harness.run();
    let state = harness.state();
    assert_eq!(state.scene().shading, Shading::Flat);
    assert_eq!(state.scene().objects[0].material.shininess, 9.0);
    assert_eq!(state.scene_path(), Some(file.as_path()));
    let status = state.status().cloned().expect("a message");
    assert!(status.text.contains("older lightbench"), "{status:?}");
}

/// The side panel's controls stay where they are when the pointer moves into the viewport and
/// its angle readout appears (it used to push every control below it down by a line or two).
#[test]
fn the_panel_stays_put_when_the_pointer_enters_the_viewport() {
    let mut harness = workbench(Scripted::default());
    let place = |harness: &Harness<'static, Workbench>| {
        ["Compare panes", "Plane 1", "+ Torus"].map(|label| harness.get_by_label(label).rect())
    };
    let before = place(&harness);
    let scene = harness.state().scene().clone();
    // On the sphere's lit side, on the floor far from any highlight, then away again.
    for at in [
        on_screen(
            &harness,
            scene.objects[1].position + glam::Vec3::new(0.4, 0.2, 0.8),
        ),
        on_screen(&harness, glam::Vec3::new(-1.0, -1.0, 3.0)),
    ] {
        harness.hover_at(at);
        harness.run();
        assert!(
            harness.state().view().hover.is_some(),
            "the pointer is on a surface at {at:?}"
        );
        assert_eq!(place(&harness), before, "the panel moved");
    }
    harness.hover_at(egui::pos2(5.0, 40.0));
    harness.run();
    assert_eq!(place(&harness), before, "the panel moved");
}

/// A colour can be typed as the scene file writes it, `#rrggbb`, and each colour's field shows
/// it so.
#[test]
fn colours_are_typed_and_shown_in_hex() {
    let mut harness = workbench(Scripted::default());
    assert_eq!(
        harness.get_by_label("Ambient La hex").value().as_deref(),
        Some("#646464")
    );
    harness
        .get_by_label("Diffuse Ld hex")
        .set_text_value_accesskit("#ff8000");
    harness.run();
    assert_eq!(
        harness.state().scene().lights[0].diffuse,
        lightbench::scene::Srgb([255, 128, 0])
    );
    // Not a colour (yet): nothing changes.
    harness
        .get_by_label("Specular Ls hex")
        .set_text_value_accesskit("#12");
    harness.run();
    assert_eq!(
        harness.state().scene().lights[0].specular,
        lightbench::scene::Srgb::WHITE
    );
}

/// Comparing with an object selected compares that object's material: the panes set its n (and
/// preset, Ka, Kd, Ks), the others keep their own; nothing selected compares every object.
#[test]
fn compare_mode_compares_the_selected_objects_material() {
    use lightbench::scene::Preset;
    let mut harness = workbench(Scripted::default());
    scroll_and_click(&mut harness, "Sphere 2");
    harness.run();
    scroll_and_click(&mut harness, "Compare panes");
    harness.run();
    assert_eq!(harness.state().compare().object, Some(1));
    harness.state_mut().compare_mut().panes[1]
        .set(lightbench::compare::PRESET, Some(Preset::Chrome));
    harness.run();
    let b = harness.state().pane_scene(1);
    assert_eq!(b.objects[1].material.shininess, 100.0);
    assert_eq!(
        b.objects[1].material.specular,
        lightbench::scene::Material::preset(Preset::Chrome).specular
    );
    assert_eq!(b.objects[0], harness.state().scene().objects[0]);
    assert_eq!(b.objects[2], harness.state().scene().objects[2]);
    // Labelled so in its pane and in the lobe plot's lines.
    assert!(
        harness
            .get_all_by_label_contains("B  Phong  n 100  Chrome")
            .count()
            >= 2
    );
}

fn mesh_fixture(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/fixtures/meshes")
        .join(name)
}

/// "+ Mesh…" reads the file on a thread of its own (the window keeps drawing), then adds it,
/// selected, with the file's materials; a bad file is an error and the scene stays.
#[test]
fn add_mesh_reads_the_file_in_the_background_and_keeps_the_scene_when_it_is_bad() {
    let dir = tempfile::tempdir().unwrap();
    let dialogs = Scripted::default();
    let bad = dir.path().join("bad.obj");
    std::fs::write(&bad, "v 0 0 0\nf 1 2 3\n").unwrap();
    dialogs.answer(Some(bad.clone()));
    dialogs.answer(Some(mesh_fixture("cube.obj")));
    let mut harness = workbench(dialogs);
    let before = harness.state().scene().clone();

    scroll_and_click(&mut harness, "+ Mesh…");
    harness.step();
    wait_for_opening(&mut harness);
    let status = harness.state().status().cloned().unwrap();
    assert!(
        status.is_error
            && status.text.contains("bad.obj")
            && status.text.contains("not a valid OBJ"),
        "{status:?}"
    );
    assert_eq!(
        *harness.state().scene(),
        before,
        "the scene stays as it was"
    );

    scroll_and_click(&mut harness, "+ Mesh…");
    // The click, then the reading in the background (stepped, not run to stillness: the
    // reading wakes the window until it is done).
    harness.step();
    wait_for_opening(&mut harness);
    let scene = harness.state().scene();
    assert_eq!(scene.objects.len(), before.objects.len() + 1);
    let added = scene.objects.last().unwrap();
    let mesh = added.shape.mesh_file().expect("a mesh object");
    assert!(
        mesh.path.ends_with("cube.obj") && mesh.file_materials,
        "{mesh:?}"
    );
    assert_eq!(
        harness.state().view().selected,
        Some(scene.objects.len() - 1)
    );
    let status = harness.state().status().cloned().unwrap();
    assert!(
        !status.is_error
            && status.text.contains("12 triangles")
            && status.text.contains("2 materials"),
        "{status:?}"
    );
    // It is drawn: the red and blue of its materials are on screen where the scene had none.
    let image = viewport_image(&mut harness);
    let blue = image
        .pixels()
        .filter(|p| p.0[2] > 120 && p.0[0] < 60 && p.0[1] < 90)
        .count();
    assert!(blue > 500, "the cube's blue faces show ({blue} pixels)");
    // Its normals rounded over every edge: a new mesh, read off the UI thread, then drawn.
    if let lightbench::scene::Shape::Mesh(mesh) = &mut harness
        .state_mut()
        .scene_mut()
        .objects
        .last_mut()
        .unwrap()
        .shape
    {
        mesh.crease_deg = 180.0;
    }
    harness.step();
    wait_for_opening(&mut harness);
    let rounded = viewport_image(&mut harness);
    assert_ne!(rounded, image, "the rounded cube is drawn");
    harness.state_mut().undo();
    // One edit: undo takes it away.
    harness.state_mut().undo();
    assert_eq!(harness.state().scene().objects.len(), before.objects.len());
}

/// Dropping a mesh file on the window adds it; + Teapot adds a teapot.
#[test]
fn a_dropped_mesh_is_added_and_teapot_is_a_button() {
    let dir = tempfile::tempdir().unwrap();
    let (positions, indices) = common::cube();
    let glb = dir.path().join("cube.glb");
    std::fs::write(&glb, common::glb(&positions, &indices, 1.0)).unwrap();
    let mut harness = workbench(Scripted::default());
    // Stepped, not run to stillness: the reading in the background wakes the window until done.
    harness
        .input_mut()
        .dropped_files
        .push(Arc::new(Dropped(glb.clone())));
    harness.step();
    wait_for_opening(&mut harness);
    let last = harness.state().scene().objects.last().unwrap().clone();
    assert!(
        last.shape
            .mesh_file()
            .is_some_and(|m| m.path.ends_with("cube.glb"))
    );
    scroll_and_click(&mut harness, "+ Teapot");
    harness.run();
    let last = harness.state().scene().objects.last().unwrap();
    assert_eq!(last.shape.kind(), lightbench::scene::ShapeKind::Teapot);
    assert_eq!(last.segments, [8, 8]);
    assert!(harness.query_all_by_label("Teapot 5").next().is_some());
}

/// Adaptive quality: while an orbit drag moves the camera, the view is drawn with 1 sample and
/// then fewer pixels; once the pointer is still for the settle time it is drawn in full again,
/// exactly what `lightbench render` draws. "Always full" never draws less.
#[test]
fn while_dragging_the_view_is_drawn_cheaper_and_in_full_once_still() {
    use lightbench::app::quality::ViewportQuality;
    let mut harness = workbench(Scripted::default());
    viewport_image(&mut harness);
    let full = harness.state().view().viewport_px;
    assert_eq!(harness.state().viewport_image_format(), Some((full, 4)));
    let center = harness.state().view().viewport_rect.unwrap().center();

    let drag = |harness: &mut Harness<'static, Workbench>| {
        let mut formats = Vec::new();
        harness.drag_at(center);
        harness.step();
        for k in 1..=8 {
            harness.hover_at(center + egui::vec2(8.0 * k as f32, 0.0));
            harness.step();
            harness.render().unwrap();
            formats.push(harness.state().viewport_image_format().unwrap());
        }
        harness.drop_at(center + egui::vec2(64.0, 0.0));
        harness.step();
        formats
    };
    let formats = drag(&mut harness);
    assert!(formats.iter().all(|(_, msaa)| *msaa == 1), "{formats:?}");
    // Each frame here takes a quarter second of the harness's clock: slow, so fewer pixels.
    let (smallest, _) = formats.last().unwrap();
    assert!(
        smallest[0] < full[0] && smallest[1] < full[1],
        "{formats:?} from {full:?}"
    );
    // Still: one settle time later (a step is a quarter second), full quality again.
    let image = viewport_image(&mut harness);
    assert_eq!(harness.state().viewport_image_format(), Some((full, 4)));
    assert_viewport_is_render(&harness, &image, "the settled view");

    harness.state_mut().view_mut().quality.setting = ViewportQuality::AlwaysFull;
    let formats = drag(&mut harness);
    assert!(formats.iter().all(|f| *f == (full, 4)), "{formats:?}");
}

/// Where the tests pin: left of the middle and below it (the inspector's window is on the
/// right), on the floor or the sphere.
fn pin_spot(rect: egui::Rect) -> egui::Pos2 {
    rect.left_center() + egui::vec2(0.3 * rect.width(), 0.2 * rect.height())
}

#[test]
fn inspecting_pins_a_pixel_shows_its_terms_draws_its_vectors_and_follows_an_orbit() {
    let mut harness = workbench(Scripted::default());
    harness.get_by_label("Inspect").click();
    harness.run();
    let before = harness.render().unwrap();
    let scene = harness.state().scene().clone();
    let rect = harness.state().view().viewport_rect.unwrap();
    let at = pin_spot(rect);
    // The pointer's readout, then the pin.
    harness.hover_at(at);
    harness.run();
    let hover = harness.state().view().inspector.hover.clone().unwrap();
    click_at(&mut harness, at, egui::Modifiers::NONE);
    let view = harness.state().view();
    assert_eq!(view.inspector.pins.len(), 1);
    assert_eq!(
        view.selected, None,
        "a click while inspecting pins, it does not select"
    );
    let pinned = view.inspector.views[0].inspection.clone().unwrap();
    let size = view.pane_sizes[0];
    assert_eq!(pinned.object, hover.object);
    // The GPU's pixel is in, and the formula predicts it.
    assert!(pinned.difference.unwrap() <= 1, "{pinned:?}");
    // It is the pixel the viewport shows (the harness draws one pixel a point).
    let [x, y] = pinned.pixel;
    let shown = before
        .get_pixel(rect.left() as u32 + x, rect.top() as u32 + y)
        .0;
    assert_eq!(Some(shown), pinned.gpu);

    // The same values as `lightbench inspect` of the scene at the viewport's size.
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("scene.json"), scene.to_json()).unwrap();
    let out = common::lightbench(
        &[
            "inspect",
            "--scene",
            "scene.json",
            "--size",
            &format!("{}x{}", size[0], size[1]),
            "--pixel",
            &format!("{},{}", pinned.pixel[0], pinned.pixel[1]),
        ],
        dir.path(),
    );
    assert!(out.status.success());
    let printed: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let shown = serde_json::to_string(&pinned).unwrap();
    assert_eq!(
        printed,
        serde_json::from_str::<serde_json::Value>(&shown).unwrap()
    );
    // And the panel shows every row.
    for (what, value) in lightbench::app::inspector::rows(&pinned) {
        assert!(
            harness.query_all_by_label(&value).next().is_some(),
            "the panel shows {what}: {value}"
        );
    }

    // The arrows (N, V, L, R) are drawn: pixels change along them.
    let after = harness.render().unwrap();
    let arrows = harness.state().view().inspector.drawn[0].1.clone();
    assert_eq!(arrows.len(), 4);
    let changed = arrows
        .iter()
        .filter(|a| {
            a.points.windows(2).any(|w| {
                let mid = w[0].0 + (w[1].0 - w[0].0) / 2.0;
                let (x, y) = (mid.x.round() as u32, mid.y.round() as u32);
                w[0].1
                    && w[0].0.distance(w[1].0) > 2.0
                    && before.get_pixel(x, y) != after.get_pixel(x, y)
            })
        })
        .count();
    assert!(changed >= 3, "{arrows:?}");

    // An orbit: the pin stays on its surface point; the arrows move with the view.
    let start = arrows[0].points[0].0;
    drag(
        &mut harness,
        at + egui::vec2(0.0, 150.0),
        egui::vec2(80.0, 0.0),
    );
    let inspector = &harness.state().view().inspector;
    let moved = inspector.views[0].inspection.clone().unwrap();
    assert!(moved.position.distance(pinned.position) < 0.02, "{moved:?}");
    assert_ne!(moved.pixel, pinned.pixel);
    assert!(inspector.drawn[0].1[0].points[0].0.distance(start) > 10.0);

    // Compare mode: the pin's values for every pane.
    scroll_and_click(&mut harness, "Compare panes");
    harness.run();
    harness.get_by_label("Clear pins").click();
    harness.run();
    let pane = harness.state().view().pane_rects[0];
    click_at(&mut harness, pin_spot(pane), egui::Modifiers::NONE);
    let inspector = &harness.state().view().inspector;
    assert_eq!(inspector.views.len(), 2);
    assert!(
        inspector.views.iter().all(|v| v.inspection.is_some()),
        "{:?}",
        inspector
            .views
            .iter()
            .map(|v| (v.pane, v.pixel))
            .collect::<Vec<_>>()
    );
    harness.get_by_label("Clear pins").click();
    harness.run();
    assert!(harness.state().view().inspector.pins.is_empty());
}

/// Compare mode's panel at 1280x720 is a table, one row a pane: going from 2 to 4 panes and
/// back leaves the Panes choice where it was; the lobe plot and every pane's exponent are on
/// screen together; a pane's details (preset, own values) open on demand, below the table,
/// moving none of its rows.
#[test]
fn the_compare_panel_is_a_table_of_panes_that_stays_put() {
    let mut harness = workbench_sized([1280.0, 720.0], Scripted::default(), None, None);
    harness.run();
    scroll_and_click(&mut harness, "Compare panes");
    harness.run();
    let panes = harness.get_by_label("Panes").rect();
    for count in ["4", "2", "4"] {
        harness.get_by_label(count).click();
        harness.run();
        assert_eq!(
            harness.get_by_label("Panes").rect(),
            panes,
            "choosing {count} panes moved the choice"
        );
    }
    let names = ["A", "B", "C", "D"];
    let row = |harness: &Harness<'static, Workbench>, name: &str| {
        harness.get_by_label(&format!("{name} exponent n")).rect()
    };
    let rows = names.map(|name| row(&harness, name));
    for pair in rows.windows(2) {
        let apart = pair[1].top() - pair[0].top();
        assert!(
            (10.0..=30.0).contains(&apart),
            "rows {apart} apart: {rows:?}"
        );
    }
    assert!(harness.query_by_label("A preset").is_none());
    // From the table's first row to the plot's last line, D's summary, fits in the panel's
    // height: scrolled to show the one, the other is on screen too.
    let curve = harness.state().compare().panes[3].exponent().unwrap();
    let last_curve = format!("D  Phong  n {curve}: half intensity at");
    let summary = harness.get_by_label_contains(&last_curve).rect();
    let plot = harness
        .get_by_label("Fit the angle axis to the highlights")
        .rect();
    let header = harness.get_by_label("Compare panes").rect();
    assert!(
        plot.top() > rows[3].bottom(),
        "the plot {plot:?} below the table"
    );
    let panel = harness.get_by_label("Lights").rect();
    let height = 720.0 - panel.top() - 25.0;
    let span = summary.bottom() - header.top();
    assert!(
        span < height,
        "from Compare panes to the plot's last line {span} points, the panel {height}"
    );
    // Details on demand: below the table, the rows where they were.
    let rows = names.map(|name| row(&harness, name));
    harness.get_by_label("A details").click();
    harness.run();
    let preset = harness.get_by_label("A preset").rect();
    assert!(preset.top() > rows[3].bottom(), "{preset:?} below {rows:?}");
    assert_eq!(names.map(|name| row(&harness, name)), rows);
    harness.get_by_label("A own Ks").click();
    harness.run();
    // The longest shading names and an exponent of six figures neither widen the panel nor
    // keep it moving (each part of a row has its width).
    for (i, mode) in [
        Shading::Specular,
        Shading::BlinnPhong,
        Shading::Ambient,
        Shading::Gouraud,
    ]
    .into_iter()
    .enumerate()
    {
        let pane = &mut harness.state_mut().compare_mut().panes[i];
        pane.set(lightbench::compare::SHADING, Some(mode));
        pane.set(lightbench::compare::SHININESS, Some(123_456.0f32));
    }
    harness.run();
    assert_eq!(
        harness.get_by_label("Panes").rect(),
        panes,
        "the panel widened"
    );
    let ks: Option<glam::Vec3> = harness.state().compare().panes[0].get(lightbench::compare::KS);
    assert!(ks.is_some());
    harness.get_by_label("A details").click();
    harness.run();
    assert!(harness.query_by_label("A preset").is_none());
}

/// The inspector at 1280x720 with four panes: a pin's four columns, titles and values, all
/// across inside its window, the values in the body's size (as tall as the names beside
/// them).
#[test]
fn the_inspector_shows_every_column_at_1280x720_with_four_panes() {
    let mut harness = workbench_sized([1280.0, 720.0], Scripted::default(), None, None);
    harness.run();
    scroll_and_click(&mut harness, "Compare panes");
    harness.run();
    harness.get_by_label("4").click();
    harness.run();
    harness.get_by_label("Inspect").click();
    harness.run();
    let pane = harness.state().view().pane_rects[0];
    click_at(&mut harness, pin_spot(pane), egui::Modifiers::NONE);
    harness.run();
    let views = harness.state().view().inspector.views.clone();
    assert_eq!(views.len(), 4);
    let window = harness
        .query_all_by_label("Inspector")
        .map(|n| n.rect())
        .max_by(|a, b| a.area().total_cmp(&b.area()))
        .unwrap();
    let inside =
        |r: egui::Rect| r.left() >= window.left() - 0.5 && r.right() <= window.right() + 0.5;
    for (k, view) in views.iter().enumerate() {
        let title = harness.get_by_label(&format!("#1 · pane {}", k + 1)).rect();
        assert!(inside(title), "column {k}'s title {title:?} in {window:?}");
        let inspection = view.inspection.clone().expect("the pin is on a surface");
        for (name, value) in lightbench::app::inspector::rows(&inspection) {
            for shown in harness.query_all_by_label(&value) {
                assert!(
                    inside(shown.rect()),
                    "{name} {value} at {:?} in {window:?}",
                    shown.rect()
                );
            }
        }
    }
    let name = harness
        .query_all_by_label("Position")
        .map(|n| n.rect())
        .find(|r| window.contains_rect(*r))
        .unwrap();
    let value = vector_text(views[0].inspection.as_ref().unwrap().position);
    let value = harness.get_all_by_label(&value).next().unwrap().rect();
    assert!(
        value.height() >= name.height() - 1.0,
        "a value {value:?} as tall as its name {name:?}"
    );
}

/// A vector as the inspector writes it.
fn vector_text(v: glam::Vec3) -> String {
    format!("{:+.3} {:+.3} {:+.3}", v.x, v.y, v.z)
}

/// How long [`step_until`] waits for a file event and a reload before it calls it a hang: a
/// bound against hangs, not a measure (the reload's time is bench/shader_reload.sh's; a busy
/// machine takes seconds).
const HANG_SECONDS: u64 = 120;

/// Steps the window until `done` holds (a file event and a reload on a thread).
fn step_until(harness: &mut Harness<'static, Workbench>, done: impl Fn(&Workbench) -> bool) {
    let started = web_time::Instant::now();
    while !done(harness.state()) {
        let lab = harness.state().shader_lab();
        assert!(
            started.elapsed().as_secs() < HANG_SECONDS,
            "not within {HANG_SECONDS} s: {:?} {} {:?}",
            lab.error,
            lab.reloading,
            harness.state().viewport_renders()
        );
        harness.step();
        // The harness draws (runs the paint callbacks) only when asked to.
        harness.render().expect("the harness renders");
        std::thread::sleep(std::time::Duration::from_millis(2));
    }
    harness.run();
}

/// The viewport's image with the shader lab's window closed (it lies over the viewport).
fn viewport_under_lab(harness: &mut Harness<'static, Workbench>) -> RgbaImage {
    harness.get_by_label("Shaders…").click();
    // The pointer off the button: its hover text lies over the viewport's top.
    harness.hover_at(egui::pos2(2.0, 995.0));
    harness.run();
    let image = viewport_image(harness);
    harness.get_by_label("Shaders…").click();
    harness.run();
    image
}

#[test]
fn the_shader_lab_reloads_each_save_shows_errors_and_keeps_the_last_good_shader() {
    let dialogs = Scripted::default();
    let dir = tempfile::tempdir().unwrap();
    dialogs.answer(Some(dir.path().to_path_buf()));
    let mut harness = workbench(dialogs);
    let builtin = viewport_image(&mut harness);
    harness.get_by_label("Shaders…").click();
    harness.run();
    harness.get_by_label("Edit in folder…").click();
    harness.run();
    // The built-in shaders, written out; drawing with them changes nothing.
    let scene_file = dir.path().join("scene.wgsl");
    let source = std::fs::read_to_string(&scene_file).unwrap();
    assert_eq!(source, lightbench::render::SCENE_WGSL);
    assert!(dir.path().join("composite.wgsl").exists());
    step_until(&mut harness, |w| !w.shader_lab().reloading);
    assert_eq!(harness.state().shader_lab().error, None);
    assert_eq!(
        max_difference(&viewport_under_lab(&mut harness), &builtin),
        0
    );

    // A save with an error at a known line: said with its line and column; the image stays.
    let mut lines: Vec<&str> = source.lines().collect();
    // A line inside a function, from line 200 on.
    let broken_line = 1
        + (199..lines.len())
            .find(|&i| lines[i].starts_with("    let "))
            .unwrap();
    lines[broken_line - 1] = "    let broken = ;";
    std::fs::write(&scene_file, lines.join("\n")).unwrap();
    step_until(&mut harness, |w| w.shader_lab().error.is_some());
    let error = harness.state().shader_lab().error.clone().unwrap();
    assert_eq!(
        error.at.as_ref().map(|a| (a.0, a.1)),
        Some((broken_line as u32, 18)),
        "{error}"
    );
    let said = error.to_string();
    assert!(
        said.contains(&format!("scene.wgsl:{broken_line}:18: expected expression")),
        "{said}"
    );
    harness.get_by_label(&said);
    assert_eq!(
        max_difference(&viewport_under_lab(&mut harness), &builtin),
        0
    );

    // The fix, which also drops the specular term: the new image within a second, the error gone.
    let without_specular = source.replace(
        "working = t.ambient * c + t.diffuse * c + t.specular;",
        "working = t.ambient * c + t.diffuse * c + t.specular * 0.0;",
    );
    assert_ne!(without_specular, source);
    let renders = harness.state().viewport_renders().unwrap();
    std::fs::write(&scene_file, &without_specular).unwrap();
    // The new image comes (how soon is bench/shader_reload.sh's to say).
    step_until(&mut harness, |w| {
        w.shader_lab().error.is_none() && w.viewport_renders().unwrap() > renders
    });
    let image = viewport_under_lab(&mut harness);
    assert!(highlight_pixels(&builtin) > 50);
    assert_eq!(highlight_pixels(&image), 0);
    // The inspector says the prediction is the built-in formula's.
    harness.get_by_label("Inspect").click();
    harness.run();
    let rect = harness.state().view().viewport_rect.unwrap();
    click_at(&mut harness, pin_spot(rect), egui::Modifiers::NONE);
    let pinned = harness.state().view().inspector.views[0]
        .inspection
        .clone()
        .unwrap();
    assert_eq!(
        pinned.formula,
        lightbench::inspect::BUILT_IN_FORMULA_CUSTOM_SHADER
    );
    harness.get_by_label("Clear pins").click();
    harness.run();
    harness.get_by_label("Inspect").click();
    harness.run();
    // A picture records the shader it was drawn with.
    harness.get_by_label("Take a picture").click();
    wait_for_picture(&mut harness);
    let shot = harness.state().gallery().shots.last().unwrap();
    let custom = shot
        .metadata
        .shader
        .clone()
        .expect("the picture records its shader");
    assert_eq!(custom.source, without_specular);

    // Back to built-in: what `lightbench render` draws again (the gallery's strip has made
    // the view shorter since the first image).
    harness.get_by_label("Back to built-in").click();
    harness.run();
    let image = viewport_under_lab(&mut harness);
    assert_viewport_is_render(&harness, &image, "back to built-in");
}

#[test]
fn the_shader_lab_s_editor_draws_what_is_typed_marks_the_error_s_line_and_keeps_its_text() {
    use eframe::App;
    let mut harness = workbench(Scripted::default());
    let builtin = viewport_image(&mut harness);
    harness.get_by_label("Shaders…").click();
    harness.run();
    harness.get_by_label("Edit here").click();
    harness.run();
    // It opens on what draws: the built-in shaders.
    let edits = harness.state().shader_lab().edits.clone().unwrap();
    assert_eq!(edits.scene, lightbench::render::SCENE_WGSL);
    assert_eq!(edits.composite, lightbench::render::shaders::COMPOSITE_WGSL);
    let lines = edits.scene.split('\n').count();

    // A line typed at the end that naga refuses, applied by Ctrl+Enter: the error names the
    // editor's file, its line and column; the image stays.
    let text_box = harness.get_by_role(egui::accesskit::Role::MultilineTextInput);
    text_box.focus();
    harness.run();
    harness.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::End);
    harness.run();
    harness
        .get_by_role(egui::accesskit::Role::MultilineTextInput)
        .type_text("\nfn broken( {");
    harness.run();
    harness.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::Enter);
    step_until(&mut harness, |w| w.shader_lab().error.is_some());
    let error = harness.state().shader_lab().error.clone().unwrap();
    assert_eq!(error.file, "scene.wgsl", "{error}");
    assert_eq!(
        error.at.as_ref().map(|a| a.0 as usize),
        Some(lines + 1),
        "{error}"
    );
    harness.get_by_label(&error.to_string());
    // The error's line number in the margin, and what was typed kept.
    harness.get_by_label_contains(&format!("{:>4}", lines + 1));
    assert!(
        harness
            .state()
            .shader_lab()
            .edits
            .as_ref()
            .unwrap()
            .scene
            .ends_with("\nfn broken( {")
    );
    assert_eq!(
        max_difference(&viewport_under_lab(&mut harness), &builtin),
        0
    );

    // The whole text replaced by one without the specular term, applied by the button: drawn,
    // and a picture records it as the editor's.
    let without_specular = lightbench::render::SCENE_WGSL.replace(
        "working = t.ambient * c + t.diffuse * c + t.specular;",
        "working = t.ambient * c + t.diffuse * c + t.specular * 0.0;",
    );
    let text_box = harness.get_by_role(egui::accesskit::Role::MultilineTextInput);
    text_box.focus();
    harness.run();
    harness.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::A);
    harness
        .get_by_role(egui::accesskit::Role::MultilineTextInput)
        .type_text(&without_specular);
    harness.run();
    let renders = harness.state().viewport_renders().unwrap();
    harness.get_by_label_contains("Ctrl+Enter").click();
    step_until(&mut harness, |w| {
        !w.shader_lab().reloading && w.viewport_renders().unwrap() > renders
    });
    assert_eq!(harness.state().shader_lab().error, None);
    assert!(harness.state().shader_lab().from_editor);
    harness.get_by_label("Drawing with the editor's shaders.");
    let image = viewport_under_lab(&mut harness);
    assert!(highlight_pixels(&builtin) > 50);
    assert_eq!(highlight_pixels(&image), 0);
    harness.get_by_label("Take a picture").click();
    wait_for_picture(&mut harness);
    let shot = harness.state().gallery().shots.last().unwrap();
    let custom = shot.metadata.shader.clone().unwrap();
    assert_eq!(custom.source, without_specular);
    assert_eq!(custom.origin(), "the shader lab's editor");

    // The next session has the text in the editor, not drawn until applied.
    let mut storage = MemoryStorage::default();
    harness.state_mut().save(&mut storage);
    let storage: &'static MemoryStorage = Box::leak(Box::new(storage));
    let mut again = workbench_with(Scripted::default(), None, Some(storage));
    again.run();
    let lab = again.state().shader_lab();
    assert_eq!(lab.edits.as_ref().unwrap().scene, without_specular);
    assert!(!lab.from_editor);

    // Back to built-in: what `lightbench render` draws.
    harness.get_by_label("Back to built-in").click();
    harness.run();
    let image = viewport_under_lab(&mut harness);
    assert_viewport_is_render(&harness, &image, "back to built-in from the editor");
}

#[test]
fn holding_i_inspects_while_it_is_held() {
    let mut harness = workbench(Scripted::default());
    let rect = harness.state().view().viewport_rect.unwrap();
    harness.hover_at(rect.center());
    let key = |pressed| egui::Event::Key {
        key: egui::Key::I,
        physical_key: None,
        pressed,
        repeat: false,
        modifiers: egui::Modifiers::NONE,
    };
    harness.event(key(true));
    harness.run();
    assert!(harness.state().view().inspector.active());
    // The inspector's window opens over the view: the view stays where it was.
    assert_eq!(harness.state().view().viewport_rect, Some(rect));
    click_at(&mut harness, pin_spot(rect), egui::Modifiers::NONE);
    assert_eq!(harness.state().view().inspector.pins.len(), 1);
    harness.event(key(false));
    harness.run();
    assert!(!harness.state().view().inspector.active());
    // A click selects again; the pin stays (and so does the panel).
    click_at(&mut harness, pin_spot(rect), egui::Modifiers::NONE);
    assert!(harness.state().view().selected.is_some());
    assert_eq!(harness.state().view().inspector.pins.len(), 1);
}

#[test]
fn the_selection_outline_is_hidden_behind_nearer_objects() {
    use lightbench::scene::ShapeKind;
    let mut harness = workbench(Scripted::default());
    let plain = harness.render().unwrap();
    let scene = harness.state().scene().clone();
    let floor = scene
        .objects
        .iter()
        .position(|o| o.shape.kind() == ShapeKind::Plane)
        .unwrap();
    // The floor, near the bottom of the view.
    let rect = harness.state().view().viewport_rect.unwrap();
    click_at(
        &mut harness,
        rect.center_bottom() - egui::vec2(0.0, 40.0),
        egui::Modifiers::NONE,
    );
    assert_eq!(harness.state().view().selected, Some(floor));
    let outlined = harness.render().unwrap();
    // Along the floor's far edge, which passes behind the sphere and the torus: whether each
    // point is hidden, by every triangle of every other object.
    let o = &scene.objects[floor];
    let half = o.shape.half_extents();
    let world = o.world_from_object();
    let eye = scene.camera.eye;
    let hidden = |p: glam::Vec3| {
        let to = p - eye;
        scene.objects.iter().enumerate().any(|(i, other)| {
            let model = lightbench::mesh::Meshes::default()
                .get(other, scene.normals, Path::new("."))
                .unwrap();
            i != floor
                && lightbench::mesh::ray_hit_detail(
                    &model.mesh,
                    other.world_from_object(),
                    eye,
                    to.normalize(),
                )
                .is_some_and(|h| h.t < to.length() * 0.999)
        })
    };
    let samples: Vec<(bool, bool)> = (0..=200)
        .filter_map(|k| {
            let x = -half.x + 2.0 * half.x * k as f32 / 200.0;
            let p = world.transform_point3(glam::Vec3::new(x, half.y, -half.z));
            let at = on_screen(&harness, p);
            rect.shrink(4.0).contains(at).then(|| {
                let (px, py) = (at.x.round() as u32, at.y.round() as u32);
                (
                    hidden(p),
                    plain.get_pixel(px, py) != outlined.get_pixel(px, py),
                )
            })
        })
        .collect();
    // Away from where hidden turns to seen (the line's width), hidden points are not drawn and
    // seen ones are.
    let (mut hidden_clear, mut seen_drawn) = (0, 0);
    for w in samples.windows(5) {
        let (h, drawn) = w[2];
        if w.iter().any(|s| s.0 != h) {
            continue;
        }
        if h {
            assert!(
                !drawn,
                "the outline is drawn over a nearer object: {samples:?}"
            );
            hidden_clear += 1;
        } else {
            seen_drawn += usize::from(drawn);
        }
    }
    assert!(
        hidden_clear > 5 && seen_drawn > 20,
        "{hidden_clear} {seen_drawn}"
    );
}

/// Every character outside ASCII in the string literals of `src/` (what the window may show).
fn characters_in_source_strings() -> std::collections::BTreeSet<char> {
    fn visit(dir: &Path, found: &mut std::collections::BTreeSet<char>) {
        for entry in std::fs::read_dir(dir).unwrap() {
            let path = entry.unwrap().path();
            if path.is_dir() {
                visit(&path, found);
            } else if path.extension().is_some_and(|e| e == "rs") {
                for line in std::fs::read_to_string(&path).unwrap().lines() {
                    if line.trim_start().starts_with("//") {
                        continue;
                    }
                    let (mut inside, mut escaped) = (false, false);
                    for c in line.chars() {
                        match c {
                            '"' if !escaped => inside = !inside,
                            c if inside && !c.is_ascii() => {
                                found.insert(c);
                            }
                            _ => {}
                        }
                        escaped = c == '\\' && !escaped;
                    }
                }
            }
        }
    }
    let mut found = std::collections::BTreeSet::new();
    visit(
        &Path::new(env!("CARGO_MANIFEST_DIR")).join("src"),
        &mut found,
    );
    found
}

#[test]
fn the_window_has_every_glyph_its_controls_use() {
    let harness = workbench(Scripted::default());
    let mut wanted = characters_in_source_strings();
    assert!(wanted.contains(&'Σ') && wanted.contains(&'…'), "{wanted:?}");
    // egui's colour picker's copy button.
    wanted.insert('📋');
    harness.ctx.fonts_mut(|fonts| {
        for font in [
            egui::FontId::proportional(14.0),
            egui::FontId::monospace(12.0),
        ] {
            for c in &wanted {
                assert!(fonts.has_glyph(&font, *c), "{font:?} has no {c}");
            }
        }
    });
}

#[test]
fn compare_panes_frame_the_scene_as_the_single_view_does() {
    let mut harness = workbench(Scripted::default());
    let whole = harness.state().view().viewport_rect.unwrap();
    let scene = harness.state().scene().clone();
    // Where an object's centre shows, as a share of the rect's width from its left.
    let across = |scene: &Scene, rect: egui::Rect, world: glam::Vec3| {
        let clip = scene.camera.clip_from_world(rect.width() / rect.height());
        (clip.project_point3(world).x + 1.0) / 2.0
    };
    let centres: Vec<glam::Vec3> = scene.objects.iter().skip(1).map(|o| o.position).collect();
    let single: Vec<f32> = centres.iter().map(|c| across(&scene, whole, *c)).collect();
    harness.get_by_label("Compare panes").click();
    harness.run();
    let rects = harness.state().view().pane_rects.clone();
    assert_eq!(rects.len(), 2);
    for (i, rect) in rects.iter().enumerate() {
        let pane = harness.state().pane_scene(i);
        for (c, s) in centres.iter().zip(&single) {
            let a = across(&pane, *rect, *c);
            assert!(
                (a - s).abs() < 0.01,
                "pane {i}: {a} across, the single view {s}"
            );
        }
    }
    // Panes still show what `lightbench render` draws of their scenes.
    assert_panes_show_their_scenes(&mut harness);
    // Four panes: the grid, and each pane shows the sphere's highlight.
    harness.get_by_label("4").click();
    harness.run();
    let rects = harness.state().view().pane_rects.clone();
    assert_eq!(rects.len(), 4);
    harness.state_mut().view_mut().show_markers = false;
    harness.run();
    for (i, rect) in rects.iter().enumerate() {
        let image = window_part(&mut harness, *rect);
        assert!(highlight_pixels(&image) > 0, "pane {i} shows no highlight");
    }
}

#[test]
fn the_gallery_says_where_its_captures_are_kept() {
    let dir = tempfile::tempdir().unwrap();
    let mut harness = workbench_keeping_captures_in(dir.path());
    harness.get_by_label("Take a picture").click();
    wait_for_picture(&mut harness);
    let folder = dir.path().display().to_string();
    harness.get_by_label(&format!("in {folder}"));
    harness.get_by_label("Copy folder path").click();
    harness.run();
    assert_eq!(
        harness.state().status().map(|s| s.text.clone()),
        Some(format!("Copied {folder}"))
    );
    // The large view names the capture's own file.
    harness.get_by_label("Capture 1").click();
    harness.run();
    let file = harness.state().gallery().shots[0].file.clone();
    assert!(file.starts_with(dir.path()));
    harness.get_by_label(&format!("kept as {}", file.display()));
    harness.get_by_label("Copy path");
}

#[test]
fn the_large_view_fills_its_window_zooms_about_the_pointer_and_moves() {
    let dir = tempfile::tempdir().unwrap();
    let mut harness = workbench_keeping_captures_in(dir.path());
    harness.get_by_label("Take a picture").click();
    wait_for_picture(&mut harness);
    harness.get_by_label("Capture 1").click();
    harness.run();
    let image = harness.get_by_label("The capture, large").rect();
    // Larger than the fixed 720x480 it had, in a 1000x1000 window.
    assert!(image.width() > 700.0 && image.height() > 500.0, "{image:?}");
    let at = image.center() + egui::vec2(100.0, 50.0);
    harness.hover_at(at);
    for _ in 0..5 {
        harness.event(egui::Event::MouseWheel {
            unit: egui::MouseWheelUnit::Point,
            delta: egui::vec2(0.0, 60.0),
            phase: egui::TouchPhase::Move,
            source: egui::MouseWheelSource::Unknown,
            modifiers: egui::Modifiers::NONE,
        });
        harness.step();
    }
    harness.run();
    let gallery = harness.state().gallery();
    assert!(gallery.zoom > 1.5, "zoom {}", gallery.zoom);
    // About the pointer: the view moved away from it, the more the more it zoomed.
    assert!(
        gallery.pan.x < 0.0 && gallery.pan.y < 0.0,
        "{:?}",
        gallery.pan
    );
    let pan = gallery.pan;
    drag(&mut harness, at, egui::vec2(-40.0, 30.0));
    let moved = harness.state().gallery().pan - pan;
    assert!(
        (moved - egui::vec2(-40.0, 30.0)).length() < 2.0,
        "{moved:?}"
    );
    harness.get_by_label("Fit").click();
    harness.run();
    assert_eq!(harness.state().gallery().zoom, 1.0);
    assert_eq!(harness.state().gallery().pan, egui::Vec2::ZERO);
}

/// One wheel notch over the large view.
fn wheel_notch(harness: &mut Harness<'static, Workbench>, lines: f32) {
    harness.event(egui::Event::MouseWheel {
        unit: egui::MouseWheelUnit::Line,
        delta: egui::vec2(0.0, lines),
        phase: egui::TouchPhase::Move,
        source: egui::MouseWheelSource::Unknown,
        modifiers: egui::Modifiers::NONE,
    });
    harness.run();
}

/// The large view says its true scale (screen pixels per capture pixel, from the size of the
/// area the capture fits), a wheel notch goes to the next of an image viewer's stops, and 1:1
/// shows the capture pixel for pixel.
#[test]
fn the_large_view_says_its_true_scale_and_the_wheel_steps_through_stops() {
    let dir = tempfile::tempdir().unwrap();
    let mut harness = workbench_keeping_captures_in(dir.path());
    harness.get_by_label("Take a picture").click();
    wait_for_picture(&mut harness);
    harness.get_by_label("Capture 1").click();
    harness.run();
    let area = harness.get_by_label("The capture, large").rect();
    let capture = harness.state().gallery().shots[0].metadata.capture.clone();
    let ppp = harness.ctx.pixels_per_point();
    let fit =
        (area.width() / capture.width as f32).min(area.height() / capture.height as f32) * ppp;
    let percent = |scale: f32| format!("{:.0}%", scale * 100.0);
    harness.get_by_label(&format!("{} (fit)", percent(fit)));
    let stops = [
        10.0, 25.0, 33.3, 50.0, 66.7, 100.0, 150.0, 200.0, 300.0, 400.0, 600.0, 800.0, 1200.0,
        1600.0, 2400.0, 3200.0,
    ]
    .map(|p: f32| p / 100.0);
    harness.hover_at(area.center());
    harness.run();
    wheel_notch(&mut harness, 1.0);
    let next = stops.into_iter().find(|&s| s > fit * 1.05).unwrap();
    harness.get_by_label(&percent(next));
    assert!((harness.state().gallery().zoom * fit - next).abs() < 1e-4);
    // Four more notches: four stops on, not a runaway factor.
    for _ in 0..4 {
        wheel_notch(&mut harness, 1.0);
    }
    let at = stops.iter().position(|&s| s == next).unwrap() + 4;
    harness.get_by_label(&percent(stops[at]));
    harness.get_by_label("1:1").click();
    harness.run();
    harness.get_by_label("100%");
    // Out past the fitted scale: it stops there.
    harness.hover_at(area.center());
    for _ in 0..stops.len() {
        wheel_notch(&mut harness, -1.0);
    }
    harness.get_by_label(&format!("{} (fit)", percent(fit)));
    assert_eq!(harness.state().gallery().zoom, 1.0);
}

#[test]
fn a_picture_of_another_shape_is_outlined_in_the_view() {
    use lightbench::app::PictureSize;
    let mut harness = workbench(Scripted::default());
    let plain = viewport_image(&mut harness);
    let rect = harness.state().view().viewport_rect.unwrap();
    // Narrower than the view (651x950 here): its middle, the sides dimmed.
    let (w, h) = (rect.width() as u32 / 2, rect.height() as u32);
    harness.state_mut().picture_settings_mut().size = PictureSize::Fixed(w, h);
    harness.run();
    let framed = viewport_image(&mut harness);
    let luma = |p: &image::Rgba<u8>| p.0[0] as u32 + p.0[1] as u32 + p.0[2] as u32;
    // A row across the floor: dimmed left of the frame, untouched inside it.
    let y = plain.height() * 3 / 4;
    let (left, middle) = (w / 4, plain.width() / 2);
    assert!(luma(framed.get_pixel(left, y)) < luma(plain.get_pixel(left, y)));
    assert_eq!(framed.get_pixel(middle, y), plain.get_pixel(middle, y));
    // And the picture is what the frame holds: the middle of the view, at the view's height.
    harness.get_by_label("Take a picture").click();
    wait_for_picture(&mut harness);
    let picture = shot_pixels(&harness, 0);
    assert_eq!(picture.dimensions(), (w, h));
    // Turned off, the view is what `lightbench render` draws, nothing over it.
    harness.state_mut().picture_settings_mut().show_frame = false;
    // The pointer off the toolbar's button (its hover text lies over the view).
    harness.hover_at(egui::pos2(2.0, 995.0));
    harness.run();
    let image = viewport_image(&mut harness);
    assert_viewport_is_render(&harness, &image, "the view without the frame");
}

#[test]
fn tab_through_a_number_field_keeps_its_value() {
    let mut harness = workbench(Scripted::default());
    harness.state_mut().scene_mut().lights[0].position = glam::Vec3::new(3.456789, -1.234567, 7.0);
    harness.run();
    let before = harness.state().scene().lights[0].position;
    harness
        .query_by(|n| n.value().is_some_and(|v| v == "x 3.46"))
        .expect("the light's x field")
        .click();
    harness.run();
    for _ in 0..3 {
        harness.key_press(egui::Key::Tab);
        harness.run();
    }
    harness.key_press(egui::Key::Escape);
    harness.run();
    assert_eq!(harness.state().scene().lights[0].position, before);

    // Every number field shows its one precision: the camera's clip distances and the
    // objects' sizes too.
    {
        let camera = &mut harness.state_mut().scene_mut().camera;
        (camera.near, camera.far) = (0.1234567, 250.0);
    }
    harness.run();
    scroll_and_click(&mut harness, "Camera");
    harness.run();
    scroll_and_click(&mut harness, "Plane 1");
    harness.run();
    for shown in ["near 0.123", "far 250.0", "x 10.00", "z 10.00"] {
        assert!(
            harness
                .query_by(|n| n.value().is_some_and(|v| v == shown))
                .is_some(),
            "no field shows {shown}"
        );
    }
}

#[test]
fn at_1280x720_every_control_can_be_reached() {
    use egui_kittest::kittest::NodeT;
    let dir = tempfile::tempdir().unwrap();
    let mut harness = workbench_sized(
        [1280.0, 720.0],
        Scripted::default(),
        Some(dir.path().into()),
        None,
    );
    let window = egui::Rect::from_min_size(egui::Pos2::ZERO, egui::vec2(1280.0, 720.0));
    // With a capture in the gallery, which takes room at the bottom.
    harness.get_by_label("Take a picture").click();
    wait_for_picture(&mut harness);
    let toolbar = harness.get_by_label("Take a picture").rect();
    assert!(window.contains_rect(toolbar), "{toolbar:?}");
    // Every button, checkbox, radio button and number field of the panels: scrolled to, it is
    // inside the window (and not under the gallery or the status line).
    let labels: Vec<String> = harness
        .query_all_by(|n| {
            use egui::accesskit::Role;
            matches!(
                n.role(),
                Role::Button | Role::CheckBox | Role::RadioButton | Role::SpinButton | Role::Slider
            )
        })
        .filter_map(|n| n.accesskit_node().label())
        .collect();
    assert!(labels.len() > 40, "{labels:?}");
    let gallery_top = harness.get_by_label("Capture 1").rect().top() - 30.0;
    let mut reached = 0;
    for label in labels {
        let Some(node) = harness.query_all_by_label(&label).next() else {
            continue;
        };
        node.scroll_to_me();
        harness.run();
        let Some(node) = harness.query_all_by_label(&label).next() else {
            continue;
        };
        let rect = node.rect();
        if rect.left() < 700.0 {
            continue; // the toolbar's and the gallery's own, checked above
        }
        assert!(
            window.contains_rect(rect) && rect.bottom() <= gallery_top + 30.0,
            "{label:?} at {rect:?}, out of reach"
        );
        reached += 1;
    }
    assert!(reached > 30, "{reached}");
}

/// Saving touches no history: an edit made before a save is undone after it (Undo stays
/// enabled), and a texture named relative to the old folder is still found once the scene's
/// file is elsewhere, in the steps undone too.
#[test]
fn saving_a_scene_keeps_its_undo_history() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::create_dir_all(dir.path().join("tex")).unwrap();
    std::fs::create_dir_all(dir.path().join("other")).unwrap();
    image::RgbaImage::from_pixel(4, 4, image::Rgba([200, 40, 40, 255]))
        .save(dir.path().join("tex/red.png"))
        .unwrap();
    let opened = dir.path().join("scene.json");
    std::fs::write(
        &opened,
        r#"{"objects": [{"kind": "sphere", "material": {"texture": "tex/red.png"}}]}"#,
    )
    .unwrap();
    let dialogs = Scripted::default();
    let mut harness = workbench(dialogs.clone());
    dialogs.answer(Some(opened));
    harness.get_by_label("Open scene…").click();
    harness.run();
    wait_for_opening(&mut harness);
    harness.get_by_label("Gouraud").click();
    harness.run();
    dialogs.answer(Some(dir.path().join("other/saved.json")));
    harness.get_by_label("Save scene…").click();
    harness.run();
    assert!(
        harness.state().status().unwrap().text.starts_with("Saved"),
        "{:?}",
        harness.state().status()
    );
    // The texture, named from the new file's folder (outside it: absolute).
    let red = std::path::absolute(dir.path().join("tex/red.png")).unwrap();
    let named = |harness: &Harness<'static, Workbench>| match &harness.state().scene().objects[0]
        .material
        .surface
    {
        lightbench::scene::Surface::Texture(path) => PathBuf::from(path),
        other => panic!("{other:?}"),
    };
    assert_eq!(named(&harness), red);
    harness.get_by_label("Undo").click();
    harness.run();
    assert_eq!(
        harness.state().scene().shading,
        Shading::Phong,
        "undone after the save"
    );
    assert_eq!(
        named(&harness),
        red,
        "the undone step names the file as the saved scene does"
    );
    harness.get_by_label("Redo").click();
    harness.run();
    assert_eq!(harness.state().scene().shading, Shading::Gouraud);
}

/// Each kind of file remembers its own folder: after a scene opened from one folder and a
/// shader folder chosen elsewhere, Save scene… starts where the scene came from.
#[test]
fn each_kind_of_file_remembers_its_own_folder() {
    let dir = tempfile::tempdir().unwrap();
    let (scenes, lab) = (dir.path().join("scenes"), dir.path().join("lab"));
    std::fs::create_dir_all(&scenes).unwrap();
    std::fs::create_dir_all(&lab).unwrap();
    let scene = scenes.join("a.json");
    std::fs::write(&scene, "{}").unwrap();
    let dialogs = Scripted::default();
    let mut harness = workbench(dialogs.clone());
    dialogs.answer(Some(scene.clone()));
    harness.get_by_label("Open scene…").click();
    harness.run();
    harness.get_by_label("Shaders…").click();
    harness.run();
    dialogs.answer(Some(lab.clone()));
    harness.get_by_label("Edit in folder…").click();
    harness.run();
    harness.get_by_label("Shaders…").click();
    harness.run();
    dialogs.answer(None);
    harness.get_by_label("Save scene…").click();
    harness.run();
    assert_eq!(
        *dialogs.asked.lock().unwrap(),
        ["Open scene", "Folder for the shaders", "Save scene"]
    );
    let folders = dialogs.folders.lock().unwrap().clone();
    assert_eq!(
        folders[2], scenes,
        "Save scene starts where the scene was opened"
    );
}

/// **+ Sphere** under the pointer: the new object is placed in view on no other object and
/// selected, and the button stays under the pointer (its material opening above does not push
/// the Objects panel down); **Remove** says so, and Ctrl+Z brings it back, saying what it undid.
#[test]
fn adding_keeps_the_pointer_on_its_button_and_removing_can_be_undone() {
    let mut harness = workbench_sized([1400.0, 900.0], Scripted::default(), None, None);
    harness.run();
    harness.get_by_label("+ Sphere").scroll_to_me();
    harness.run();
    let at = harness.get_by_label("+ Sphere").rect().center();
    click_at(&mut harness, at, egui::Modifiers::NONE);
    for _ in 0..4 {
        harness.step();
    }
    harness.run();
    let scene = harness.state().scene().clone();
    assert_eq!(scene.objects.len(), 4);
    assert_eq!(harness.state().view().selected, Some(3));
    assert!(
        harness.get_by_label("+ Sphere").rect().contains(at),
        "the pointer at {at:?} is on {:?}",
        harness.get_by_label("+ Sphere").rect()
    );
    // Its box touches no other's.
    let new = scene.objects[3].world_bounds();
    for other in &scene.objects[..3] {
        let (lo, hi) = other.world_bounds();
        let depth = new.1.min(hi) - new.0.max(lo);
        assert!(
            depth.min_element() <= 1e-3,
            "{new:?} overlaps {:?}",
            (lo, hi)
        );
    }
    // Plane 1's Remove, on its row of the Objects panel (the lights have theirs too).
    let row = harness.get_by_label("Plane 1").rect().center().y;
    let remove = harness
        .get_all_by_label("Remove")
        .map(|n| n.rect())
        .find(|r| (r.center().y - row).abs() < 4.0)
        .expect("Plane 1's Remove")
        .center();
    click_at(&mut harness, remove, egui::Modifiers::NONE);
    assert_eq!(harness.state().scene().objects.len(), 3);
    assert_eq!(
        harness.state().status().unwrap().text,
        "Removed Plane 1: Ctrl+Z brings it back"
    );
    harness.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::Z);
    harness.run();
    assert_eq!(harness.state().scene().objects.len(), 4);
    assert_eq!(harness.state().scene().objects[0], scene.objects[0]);
    assert_eq!(
        harness.state().status().unwrap().text,
        "Undone: Plane 1 removed (Ctrl+Shift+Z redoes it)"
    );
}

/// A panel control's hover text shows beside the panels, level with the control, covering no
/// control of theirs (egui's own opened below Remove, over + Point).
#[test]
fn hover_text_shows_beside_the_panels_covering_none_of_their_controls() {
    let mut harness = workbench(Scripted::default());
    harness.run();
    // The light's Remove, the top one (the objects have theirs).
    let remove = harness
        .get_all_by_label("Remove")
        .map(|n| n.rect())
        .min_by(|a, b| a.top().total_cmp(&b.top()))
        .unwrap();
    harness.hover_at(remove.center());
    for _ in 0..90 {
        harness.step();
    }
    let tip = harness.get_by_label("Remove Light 1 (point)").rect();
    let add = harness.get_by_label("+ Point").rect();
    assert!(!tip.intersects(add), "{tip:?} covers + Point at {add:?}");
    let panel_left = harness.get_by_label("Lights").rect().left();
    assert!(
        tip.right() < panel_left,
        "{tip:?} beside the panels, left of {panel_left}"
    );
    assert!(
        (tip.top() - remove.top()).abs() < 8.0,
        "{tip:?} level with Remove at {remove:?}"
    );
}

/// A light added below the list of lights shows in the list in the frame after the click, is
/// the one selected, and its add button stays under the pointer. (That the window asks for that frame, with the pointer still, is seen
/// in the real window: the harness runs every frame it is asked to, and egui asks for one
/// after a click of its own.)
#[test]
fn a_light_added_shows_in_the_list_the_frame_after() {
    let mut harness = workbench(Scripted::default());
    harness.run();
    let at = harness.get_by_label("+ Point").rect().center();
    harness.event(egui::Event::PointerMoved(at));
    harness.run();
    for pressed in [true, false] {
        harness.event(egui::Event::PointerButton {
            pos: at,
            button: egui::PointerButton::Primary,
            pressed,
            modifiers: egui::Modifiers::NONE,
        });
        harness.step();
    }
    assert_eq!(harness.state().scene().lights.len(), 2);
    harness.step();
    harness.get_by_label("Light 2 (point)");
    assert_eq!(harness.state().view().selected_light, 1);
    // The new row above the buttons and its fields below do not move them off the pointer.
    harness.run();
    assert!(
        harness.get_by_label("+ Point").rect().contains(at),
        "the pointer at {at:?} is on {:?}",
        harness.get_by_label("+ Point").rect()
    );
}

/// A colour typed without its `#` is taken; the background has its hex field too.
#[test]
fn hex_colours_without_the_hash_and_the_background_s_hex() {
    let mut harness = workbench(Scripted::default());
    harness.run();
    harness
        .get_by_label("Diffuse Ld hex")
        .set_text_value_accesskit("ff8000");
    harness.run();
    assert_eq!(
        harness.state().scene().lights[0].diffuse,
        lightbench::scene::Srgb([255, 128, 0])
    );
    scroll_and_click(&mut harness, "Camera");
    harness.run();
    harness.get_by_label("Background hex").scroll_to_me();
    harness.run();
    harness
        .get_by_label("Background hex")
        .set_text_value_accesskit("#10203040");
    harness.run();
    assert_eq!(
        harness.state().scene().background,
        lightbench::scene::Srgba([16, 32, 48, 64])
    );
}

/// The shininess slider takes the row the panel leaves (not egui's 100 points), says what it
/// is in the label's words, and with Shift held moves n a tenth as far.
#[test]
fn the_shininess_slider_is_wide_and_shift_drags_finely() {
    let mut harness = workbench(Scripted::default());
    harness.run();
    let row = harness.get_by_label("Shininess n").rect();
    let slider = harness
        .get_all_by_role(egui::accesskit::Role::Slider)
        .map(|s| s.rect())
        .find(|s| s.center().y > row.top() && s.center().y < row.bottom())
        .expect("the Shininess n slider");
    // egui's own is 100 points; here the row's width less the number's.
    assert!(slider.width() >= 150.0, "{slider:?}");
    let drag = |harness: &mut Harness<'static, Workbench>, modifiers: egui::Modifiers| {
        harness
            .state_mut()
            .scene_mut()
            .objects
            .iter_mut()
            .for_each(|o| o.material.shininess = 20.0);
        harness.run();
        let from = slider.center();
        // The modifiers held down through the drag.
        harness.event(egui::Event::ModifiersChanged(modifiers));
        harness.event(egui::Event::PointerMoved(from));
        harness.event(egui::Event::PointerButton {
            pos: from,
            button: egui::PointerButton::Primary,
            pressed: true,
            modifiers,
        });
        harness.step();
        for dx in [10.0, 20.0, 30.0, 40.0] {
            harness.event(egui::Event::PointerMoved(from + egui::vec2(dx, 0.0)));
            harness.step();
        }
        harness.event(egui::Event::PointerButton {
            pos: from + egui::vec2(40.0, 0.0),
            button: egui::PointerButton::Primary,
            pressed: false,
            modifiers,
        });
        harness.event(egui::Event::ModifiersChanged(egui::Modifiers::NONE));
        harness.run();
        harness.state().scene().objects[0].material.shininess
    };
    let plain = drag(&mut harness, egui::Modifiers::NONE);
    let fine = drag(&mut harness, egui::Modifiers::SHIFT);
    let doublings = |n: f32| (n / 20.0).log2();
    assert!(doublings(plain) > 0.5, "{plain}");
    assert!(
        doublings(fine) > 0.0 && doublings(fine) < doublings(plain) / 3.0,
        "plain {plain}, fine {fine}"
    );
}

/// The gallery's strip folds to one line (the view gets its height back) and stays folded
/// across a restart; a capture saved only as JPEG (no scene in it) comes back after a
/// restart, while one saved as PNG is kept by that file.
#[test]
fn the_gallery_folds_and_a_jpeg_saved_capture_comes_back() {
    use eframe::App;
    let dir = tempfile::tempdir().unwrap();
    let kept = dir.path().join("kept");
    let dialogs = Scripted::default();
    let mut harness = workbench_with(dialogs.clone(), Some(kept.clone()), None);
    harness.get_by_label("Take a picture").click();
    wait_for_picture(&mut harness);
    harness.get_by_label("Take a picture").click();
    wait_for_picture(&mut harness);
    let height = harness.state().view().viewport_rect.unwrap().height();
    harness.get_by_label("⏷ Gallery").click();
    harness.run();
    assert!(
        harness.query_by_label("Capture 1").is_none(),
        "folded: no thumbnails"
    );
    harness.get_by_label("2 pictures");
    assert!(harness.state().view().viewport_rect.unwrap().height() > height + 50.0);
    harness.get_by_label("⏵ Gallery").click();
    harness.run();
    // Capture 1 as JPEG, capture 2 as PNG.
    for (i, name) in [(1, "one.jpg"), (2, "two.png")] {
        dialogs.answer(Some(dir.path().join(name)));
        harness.get_by_label(&format!("Capture {i}")).click();
        harness.run();
        harness.get_by_label("Save…").click();
        wait_for_picture(&mut harness);
        harness.key_press(egui::Key::Escape);
        harness.run();
        harness.state_mut().gallery_mut().viewing = None;
        harness.run();
    }
    assert!(dir.path().join("one.jpg").exists() && dir.path().join("two.png").exists());
    harness.get_by_label("⏷ Gallery").click();
    harness.run();
    let mut storage = MemoryStorage::default();
    harness.state_mut().save(&mut storage);
    let storage: &'static MemoryStorage = Box::leak(Box::new(storage));
    let mut again = workbench_with(Scripted::default(), Some(kept), Some(storage));
    again.run();
    assert!(!again.state().gallery().strip_open, "still folded");
    let shots = &again.state().gallery().shots;
    assert_eq!(
        shots.len(),
        1,
        "the JPEG's capture is back, the PNG's is not"
    );
}

/// The course's material is called what it is: "Course" in the Material panel's preset and in
/// the inspector, "custom" once edited.
#[test]
fn the_course_material_is_named_course() {
    let mut harness = workbench(Scripted::default());
    scroll_and_click(&mut harness, "Sphere 2");
    harness.run();
    harness.get_by_label("Course");
    let material = &harness.state().scene().objects[1].material;
    assert_eq!(material.reflectance_name(), "Course");
    let mut edited = material.clone();
    edited.shininess = 33.0;
    assert_eq!(edited.reflectance_name(), "custom");
    edited.apply(lightbench::scene::Preset::Gold);
    assert_eq!(edited.reflectance_name(), "Gold");
}

/// False colour (EV) in the Shading panel: the view shows the stops (the floor in the bands
/// below 0 EV, the highlights striped), the legend in the view's corner, and undo puts the
/// picture back.
#[test]
fn false_colour_shows_the_stops_with_their_legend() {
    let mut harness = workbench(Scripted::default());
    let picture = viewport_image(&mut harness);
    scroll_and_click(&mut harness, "False colour (EV)");
    harness.run();
    assert!(harness.state().scene().false_colour);
    let rect = harness.state().view().viewport_rect.unwrap();
    let shown = window_part(&mut harness, rect);
    let band = |[r, g, b]: [u8; 3]| shown.pixels().filter(|p| p.0[..3] == [r, g, b]).count();
    // Every band's colour is somewhere (the legend's swatches, at least); the lit scene fills
    // the bands below 0 EV with many pixels.
    for (_, colour) in lightbench::tone::FALSE_COLOUR_BANDS {
        assert!(band(colour) > 50, "{colour:?}: {} pixels", band(colour));
    }
    let lit: usize = lightbench::tone::FALSE_COLOUR_BANDS[3..8]
        .iter()
        .map(|(_, c)| band(*c))
        .sum();
    assert!(lit > 20_000, "{lit} pixels in the bands from -5 to 0 EV");
    harness.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::Z);
    harness.run();
    assert!(!harness.state().scene().false_colour);
    assert!(max_difference(&viewport_image(&mut harness), &picture) <= 1);
}

/// The BRDF lab in the window: the modes in their groups, the energy audit's warning for brass
/// under normalized Phong (Kd 0.78 + Ks 0.99 in red at normal incidence), the albedo plot's
/// values, the roughness "from n" until set, the four model panes, the physical lobe view.
#[test]
fn the_brdf_lab_audits_brass_and_compares_the_models() {
    use lightbench::scene::{Material, Preset};
    let mut harness = workbench(Scripted::default());
    harness.get_by_label("Normalized Phong").click();
    harness.run();
    assert_eq!(harness.state().scene().shading, Shading::PhongNormalized);
    harness.state_mut().scene_mut().objects[1].material = Material::preset(Preset::Brass);
    harness.state_mut().view_mut().selected = Some(1);
    harness.run();
    let brass = Material::preset(Preset::Brass);
    let total = brass.diffuse.x + brass.specular.x;
    harness.get_by_label_contains(&format!(
        "⚠ Sphere 2, Normalized Phong: reflects {total:.2} of the light arriving at 0° (red), {:.0}% more",
        (total - 1.0) * 100.0
    ));
    // The albedo plot's own values for the models, the one shown marked.
    harness.get_by_label_contains(&format!("(shown) Normalized Phong: {total:.2} at 0°"));
    harness.get_by_label_contains("GGX: ");
    // Roughness follows n until set; "From n" gives it back.
    harness.get_by_label("from n");
    harness.state_mut().scene_mut().objects[1]
        .material
        .roughness = Some(0.2);
    harness.run();
    harness.get_by_label("From n").click();
    harness.run();
    assert_eq!(harness.state().scene().objects[1].material.roughness, None);
    // GGX with white Ks and no diffuse reflects no more than arrives.
    {
        let m = &mut harness.state_mut().scene_mut().objects[1].material;
        m.diffuse = glam::Vec3::ZERO;
        m.specular = glam::Vec3::ONE;
    }
    scroll_and_click(&mut harness, "GGX");
    harness.run();
    harness.get_by_label_contains("Sphere 2, GGX: reflects at most 0.");
    // The four models on one material, one a pane.
    scroll_and_click(&mut harness, "Compare panes");
    harness.run();
    scroll_and_click(&mut harness, "The models");
    harness.run();
    let shadings: Vec<Option<Shading>> = harness
        .state()
        .compare()
        .panes
        .iter()
        .map(|p| p.get(lightbench::compare::SHADING))
        .collect();
    assert_eq!(
        shadings,
        lightbench::compare::MODELS.map(Some).to_vec(),
        "the panes' modes"
    );
    assert_eq!(harness.state().view().pane_rects.len(), 4);
    // One line for the panes: the one that reflects the most (normalized Blinn-Phong, a little
    // over 1 at normal incidence).
    harness.get_by_label_contains("C: ⚠ Sphere 2, Normalized Blinn-Phong: reflects 1.0");
    // Pane D's own roughness: it starts from the one n stands for.
    scroll_and_click(&mut harness, "D details");
    harness.run();
    scroll_and_click(&mut harness, "D own roughness α");
    harness.run();
    let alpha: Option<f32> = harness.state().compare().panes[3].get(lightbench::compare::ROUGHNESS);
    let expected = lightbench::scene::alpha_from_shininess(brass.shininess);
    assert!(
        alpha.is_some_and(|a| (a - expected).abs() < 1e-6),
        "{alpha:?}"
    );
    harness.get_by_label("D roughness α");
    // The lobe plot at an incidence: each pane's peak.
    scroll_and_click(&mut harness, "At incidence");
    harness.run();
    harness.get_by_label_contains("D  GGX  n 27.9  α 0.26: peak");
    assert_eq!(
        harness.get_all_by_label_contains("(mirror 45°)").count(),
        4,
        "a peak for each pane"
    );
}

/// Shadows in the window: the Shadows panel turns the light's map on (the view darkens where
/// the sphere stands between the floor and the light), the diagnostic view paints acne red
/// with no bias and none with the defaults, the depth map is shown, and undo takes it back.
#[test]
fn the_shadows_panel_casts_shows_the_map_and_diagnoses_the_biases() {
    let mut harness = workbench(Scripted::default());
    // A spot straight above the sphere, so that its shadow falls in view.
    harness.state_mut().scene_mut().lights = vec![lightbench::scene::Light {
        position: glam::Vec3::new(-1.5, 4.0, 0.5),
        direction: glam::Vec3::new(0.0, -1.0, -0.1),
        inner_deg: 35.0,
        outer_deg: 45.0,
        ..lightbench::scene::Light::new(lightbench::scene::LightKind::Spot)
    }];
    harness.run();
    let lit = viewport_image(&mut harness);
    scroll_and_click(&mut harness, "Shadows");
    harness.run();
    scroll_and_click(&mut harness, "Casts shadows");
    harness.run();
    assert!(harness.state().scene().lights[0].shadows);
    let shadowed = viewport_image(&mut harness);
    let darker = lit
        .pixels()
        .zip(shadowed.pixels())
        .filter(|(a, b)| a.0[0] as i32 - b.0[0] as i32 > 30)
        .count();
    assert!(
        darker > 2000,
        "{darker} pixels darkened by the sphere's shadow"
    );
    // The map's picture.
    scroll_and_click(&mut harness, "Depth map");
    harness.run();
    harness.run();
    harness.get_by_label("The light's shadow map: near dark, far light");
    // No bias: acne, red in the diagnostic view; the defaults: none.
    scroll_and_click(&mut harness, "Show acne and gaps");
    harness.run();
    assert!(harness.state().scene().shadow_diagnostic);
    let red = |harness: &mut Harness<'static, Workbench>| {
        viewport_image(harness)
            .pixels()
            .filter(|p| p.0[0] > 150 && p.0[1] < 40 && p.0[2] < 40)
            .count()
    };
    let with_defaults = red(&mut harness);
    scroll_and_click(&mut harness, "No bias");
    harness.run();
    assert_eq!(harness.state().scene().lights[0].shadow.bias, 0.0);
    let without = red(&mut harness);
    assert!(
        without > 5000 && with_defaults < 100,
        "red pixels: {without} without biases, {with_defaults} with the defaults"
    );
    scroll_and_click(&mut harness, "Default biases");
    harness.run();
    assert_eq!(
        harness.state().scene().lights[0].shadow,
        lightbench::scene::Shadow::default()
    );
    // Undo takes the edits back, to the light casting none.
    for _ in 0..4 {
        harness.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::Z);
        harness.run();
    }
    assert!(!harness.state().scene().lights[0].shadows);
    assert!(!harness.state().scene().shadow_diagnostic);
    assert!(max_difference(&viewport_image(&mut harness), &lit) <= 1);
}

/// With the course's light casting shadows, a material slider and an orbit draw no shadow map
/// again (the map sees neither); moving the light does, once a frame.
#[test]
fn a_material_slider_and_an_orbit_draw_no_shadow_map() {
    let mut harness = workbench(Scripted::default());
    harness.state_mut().scene_mut().lights[0].shadows = true;
    harness.run();
    viewport_image(&mut harness);
    let drawn = harness.state().viewport_shadow_passes().unwrap();
    assert_eq!(drawn, 6, "the point light's six faces, once");
    for n in [30.0, 60.0, 120.0, 240.0] {
        harness.get_by_label("Shininess n").set_value_accesskit(n);
        harness.run();
    }
    let rect = harness.state().view().viewport_rect.unwrap();
    harness.drag_at(rect.center());
    harness.hover_at(rect.center() + egui::vec2(80.0, 10.0));
    harness.drop_at(rect.center() + egui::vec2(80.0, 10.0));
    harness.run();
    viewport_image(&mut harness);
    assert_eq!(harness.state().viewport_shadow_passes(), Some(drawn));
    harness.state_mut().scene_mut().lights[0].position.y += 1.0;
    harness.run();
    viewport_image(&mut harness);
    assert_eq!(harness.state().viewport_shadow_passes(), Some(drawn + 6));
}

#[test]
fn the_shader_lab_follows_its_folder_made_again_and_survives_a_pipeline_the_gpu_refuses() {
    let dialogs = Scripted::default();
    let parent = tempfile::tempdir().unwrap();
    let dir = parent.path().join("lab");
    std::fs::create_dir(&dir).unwrap();
    dialogs.answer(Some(dir.clone()));
    let mut harness = workbench(dialogs);
    harness.get_by_label("Shaders…").click();
    harness.run();
    harness.get_by_label("Edit in folder…").click();
    harness.run();
    step_until(&mut harness, |w| !w.shader_lab().reloading);
    assert_eq!(harness.state().shader_lab().error, None);
    let builtin = viewport_under_lab(&mut harness);
    assert!(highlight_pixels(&builtin) > 50);

    // The folder deleted and made again (as some editors and `git checkout` do): its watch
    // went with it, and the saves after are followed all the same.
    std::fs::remove_dir_all(&dir).unwrap();
    for _ in 0..20 {
        harness.step();
        std::thread::sleep(std::time::Duration::from_millis(5));
    }
    std::fs::create_dir(&dir).unwrap();
    step_until(&mut harness, |w| w.shader_lab().error.is_some());
    let renders = harness.state().viewport_renders().unwrap();
    std::fs::write(dir.join("scene.wgsl"), common::without_specular()).unwrap();
    step_until(&mut harness, |w| {
        w.shader_lab().error.is_none() && w.viewport_renders().unwrap() > renders
    });
    assert_eq!(highlight_pixels(&viewport_under_lab(&mut harness)), 0);

    // A shader every check passes whose Gouraud pipeline the GPU refuses: it draws Phong;
    // Gouraud says why in the lab and the status line, the built-in shader draws, and the
    // window and the session go on.
    std::fs::write(dir.join("scene.wgsl"), common::wide_gouraud()).unwrap();
    step_until(&mut harness, |w| {
        !w.shader_lab().reloading
            && w.shader_lab().error.is_none()
            && w.shader_lab().last_reload.is_some()
    });
    // One write can be seen as several saves (the file made, then written): the later ones
    // reload it again. Wait until they are done, so that the mode is switched on a shader
    // that has settled (a reload after the switch says the GPU refuses it, without the mode).
    for _ in 0..40 {
        harness.step();
        std::thread::sleep(std::time::Duration::from_millis(5));
    }
    step_until(&mut harness, |w| !w.shader_lab().reloading);
    harness.state_mut().scene_mut().shading = Shading::Gouraud;
    step_until(&mut harness, |w| w.shader_lab().error.is_some());
    let error = harness
        .state()
        .shader_lab()
        .error
        .clone()
        .unwrap()
        .to_string();
    assert!(
        error.contains("the GPU refuses it for")
            && error.contains("max_inter_stage_shader_variables"),
        "{error}"
    );
    assert!(!harness.state().gpu_cache().unwrap().has_custom_shader());
    let status = harness.state().status().unwrap();
    assert!(
        status.text.contains("the built-in one draws"),
        "{:?}",
        status.text
    );
    let image = viewport_under_lab(&mut harness);
    assert_viewport_is_render(&harness, &image, "Gouraud, built in");
}

#[test]
fn a_picture_asking_for_its_shader_or_outside_files_opens_only_as_the_user_answers() {
    use lightbench::picture::Metadata;
    use lightbench::render::shaders::CustomShader;
    let dir = tempfile::tempdir().unwrap();
    let settings = lightbench::capture::CaptureSettings {
        width: 64,
        height: 48,
        supersample: 1,
        msaa: 4,
        transparent: false,
        tile: 2048,
    };
    let mut scene = Scene::default();
    scene.objects.truncate(2);
    let picture = dir.path().join("shader.png");
    common::write_picture(
        &picture,
        &Metadata {
            shader: Some(CustomShader {
                folder: "/their/lab".into(),
                source: common::without_specular(),
            }),
            ..Metadata::of_capture(&scene, dir.path(), &settings)
        },
    );
    let mut harness = workbench(Scripted::default());

    // Asked; with the shader in use, its scene is opened and the built-in shader draws it.
    harness.state_mut().open_scene(&picture);
    harness.run();
    harness.get_by_label("This picture asks for more than its scene");
    harness.get_by_label_contains("drawn with a shader of its own (from /their/lab)");
    harness.get_by_label("Open with the shader in use").click();
    harness.run();
    assert_eq!(harness.state().scene().objects.len(), 2);
    assert!(!harness.state().gpu_cache().unwrap().has_custom_shader());
    assert!(highlight_pixels(&viewport_image(&mut harness)) > 50);

    // With its shader: the lab says whose shader draws, and the highlight is gone.
    harness.state_mut().open_scene(&picture);
    harness.run();
    harness.get_by_label("Open with its shader").click();
    harness.run();
    step_until(&mut harness, |w| !w.shader_lab().reloading);
    assert_eq!(
        harness.state().shader_lab().picture.as_deref(),
        Some(picture.as_path())
    );
    assert_eq!(harness.state().shader_lab().error, None);
    assert!(harness.state().gpu_cache().unwrap().has_custom_shader());
    assert_eq!(highlight_pixels(&viewport_under_lab(&mut harness)), 0);
    harness.get_by_label("Shaders…").click();
    harness.run();
    harness.get_by_label_contains("Drawing with the scene shader");
    harness.get_by_label("Back to built-in").click();
    harness.run();
    harness.get_by_label("Shaders…").click();
    harness.run();
    assert!(!harness.state().gpu_cache().unwrap().has_custom_shader());

    // A picture naming a file outside its folder: Cancel keeps the scene as it was; trusted,
    // the file is read.
    let texture = dir.path().join("wood.png");
    image::RgbaImage::from_pixel(4, 4, image::Rgba([180, 120, 60, 255]))
        .save(&texture)
        .unwrap();
    let sent = dir.path().join("sent");
    std::fs::create_dir(&sent).unwrap();
    let mut textured = scene.clone();
    textured.objects[0].material.surface =
        lightbench::scene::Surface::Texture(texture.display().to_string());
    let outside = sent.join("outside.png");
    common::write_picture(
        &outside,
        &Metadata::of_capture(&textured, dir.path(), &settings),
    );
    harness.state_mut().open_scene(&outside);
    harness.run();
    harness.get_by_label_contains(&format!(
        "it names {}, outside its folder",
        texture.display()
    ));
    assert!(
        harness
            .query_by_label("Open with the shader in use")
            .is_none()
    );
    harness.get_by_label("Cancel").click();
    harness.run();
    assert_eq!(harness.state().scene(), &scene);
    harness.state_mut().open_scene(&outside);
    harness.run();
    harness.get_by_label("Open, reading those files").click();
    harness.run();
    assert_eq!(harness.state().scene().objects[0], textured.objects[0]);
}

#[test]
fn opening_a_scene_whose_meshes_are_being_read_can_be_cancelled() {
    let dir = tempfile::tempdir().unwrap();
    // Large enough that its reading (about a second) outlasts the frames below.
    std::fs::write(dir.path().join("ball.obj"), common::sphere_obj(512, 256)).unwrap();
    let scene_file = dir.path().join("mesh.json");
    std::fs::write(
        &scene_file,
        r#"{"objects": [{"kind": "mesh", "path": "ball.obj"}]}"#,
    )
    .unwrap();
    let mut harness = workbench(Scripted::default());
    let before = harness.state().scene().clone();
    harness.state_mut().open_scene(&scene_file);
    assert!(harness.state().opening());
    harness.run();
    harness.get_by_label("Cancel").click();
    harness.run();
    assert!(!harness.state().opening());
    let status = harness.state().status().unwrap();
    assert!(
        status.text.starts_with("Stopped opening"),
        "{:?}",
        status.text
    );
    // What the reading thread brings after is dropped: the scene is as it was.
    std::thread::sleep(std::time::Duration::from_millis(300));
    harness.run();
    assert_eq!(harness.state().scene(), &before);
}

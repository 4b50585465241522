//! Opening the window: eframe's options and the wgpu setup it is given.

use std::sync::Arc;

/// Opens the workbench window and returns when it closes.
#[cfg(not(target_arch = "wasm32"))]
pub fn run(
    scene: Option<std::path::PathBuf>,
    stats: bool,
    quality: Option<super::quality::ViewportQuality>,
    shaders: Option<std::path::PathBuf>,
    meshes: crate::mesh::Meshes,
) -> Result<(), String> {
    let launched = web_time::Instant::now();
    // A session file that cannot be used never stops the window from opening.
    if let Some(file) = eframe::storage_dir("lightbench").map(|d| d.join("app.ron"))
        && let Some(said) = repair_session_file(&file)
    {
        log::warn!("{said}");
    }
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
            Ok(Box::new(super::Workbench::new(
                cc,
                super::Options {
                    scene,
                    dialogs: Box::new(super::NativeDialogs),
                    stats,
                    quality,
                    launched,
                    meshes,
                    captures_dir: eframe::storage_dir("lightbench").map(|d| d.join("captures")),
                    shaders,
                },
            )))
        }),
    )
    .map_err(|e| format!("cannot open the window: {e}"))
}

/// egui's wgpu setup, asking for the adapter's own limits (large textures for captures).
pub fn wgpu_configuration() -> egui_wgpu::WgpuConfiguration {
    let mut setup = egui_wgpu::WgpuSetupCreateNew::without_display_handle();
    // The web page draws with the browser's WebGPU where it has an adapter, else with WebGL 2.
    // WebGL's fences say the GPU is done only between the page's tasks: told they are done at
    // once, a readback (a picture, the inspector's pixel) is read in the same step, WebGL's
    // reading waiting for the GPU itself. WebGPU's readbacks come after the page yields, and
    // the work that waits for them is written as steps (`guard::spawn_in_steps`, `Soon`).
    #[cfg(target_arch = "wasm32")]
    {
        setup.instance_descriptor.backends = wgpu::Backends::BROWSER_WEBGPU | wgpu::Backends::GL;
        setup.instance_descriptor.backend_options.gl.fence_behavior =
            wgpu::GlFenceBehavior::AutoFinish;
    }
    setup.device_descriptor = Arc::new(|adapter| wgpu::DeviceDescriptor {
        label: Some("lightbench workbench"),
        required_limits: adapter.limits(),
        // Timing the viewport's renders on the GPU (adaptive quality, `--stats`), where the
        // adapter can.
        // Compiled pipelines kept between runs, for a faster second start.
        required_features: adapter.features()
            & (wgpu::Features::TIMESTAMP_QUERY
                | wgpu::Features::TIMESTAMP_QUERY_INSIDE_ENCODERS
                | wgpu::Features::PIPELINE_CACHE),
        ..Default::default()
    });
    egui_wgpu::WgpuConfiguration {
        wgpu_setup: egui_wgpu::WgpuSetup::CreateNew(setup),
        ..Default::default()
    }
}

/// The zoom factors the window accepts from a session file.
const ZOOM: std::ops::RangeInclusive<f32> = 0.25..=5.0;

/// Makes the session file eframe reads before the window exists (`app.ron`) safe to start
/// with: a zoom factor of 0, below 0, NaN or absurd (winit panics on it at every start) becomes
/// 1, window geometry that is not finite is dropped, and a file that does not parse is moved
/// aside as `app.ron.unreadable`. What was done, if anything, in one line for the log.
pub fn repair_session_file(file: &std::path::Path) -> Option<String> {
    use std::collections::HashMap;
    if !file.exists() {
        return None;
    }
    let shown = file.display();
    let text = crate::limits::read_file(file, crate::limits::MAX_SCENE_FILE_BYTES * 4)
        .ok()
        .and_then(|bytes| String::from_utf8(bytes).ok());
    let Some(mut entries) = text.and_then(|t| ron::from_str::<HashMap<String, String>>(&t).ok())
    else {
        let aside = file.with_extension("ron.unreadable");
        let _ = std::fs::rename(file, &aside);
        return Some(format!(
            "the session file {shown} could not be read; moved aside to {} and started afresh",
            aside.display()
        ));
    };
    let mut repairs = Vec::new();
    if let Some(memory) = entries.get("egui") {
        match ron::from_str::<egui::Memory>(memory) {
            Ok(mut memory) => {
                let zoom = memory.options.zoom_factor;
                if !ZOOM.contains(&zoom) {
                    memory.options.zoom_factor = 1.0;
                    if let Ok(text) = ron::to_string(&memory) {
                        entries.insert("egui".into(), text);
                    }
                    repairs.push(format!("a zoom factor of {zoom} became 1"));
                }
            }
            Err(_) => {
                entries.remove("egui");
                repairs.push("unreadable panel layout dropped".into());
            }
        }
    }
    // Window geometry: any number that is not finite (NaN, inf) makes it unusable.
    if let Some(window) = entries.get("window")
        && ["NaN", "inf"].iter().any(|bad| window.contains(bad))
    {
        entries.remove("window");
        repairs.push("window geometry that was not finite dropped".into());
    }
    if repairs.is_empty() {
        return None;
    }
    let text = ron::ser::to_string_pretty(&entries, Default::default()).ok()?;
    match crate::output::write_atomically(file, text.as_bytes()) {
        Ok(()) => Some(format!("the session file {shown}: {}", repairs.join("; "))),
        Err(e) => Some(format!("the session file {shown} needs repair but {e}")),
    }
}

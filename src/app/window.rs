//! Opening the window: eframe's options and the wgpu setup it is given.

use std::path::PathBuf;
use std::sync::Arc;

use super::{NativeDialogs, Options, Workbench};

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

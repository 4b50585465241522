//! The baseline for the workbench's frame rate: an eframe window of the same size with one
//! slider and no scene. `cargo run --release --example empty_window` prints frames per second
//! while something moves. `bench/window_floor` is the same window drawn by eframe's glow
//! renderer or its wgpu one.

use web_time::Instant;

struct Empty {
    value: f32,
    since: Instant,
    frames: u32,
}

impl eframe::App for Empty {
    fn ui(&mut self, ui: &mut egui::Ui, _frame: &mut eframe::Frame) {
        // The panel and the slider where the workbench has its Shininess n (one light), so
        // bench/slider_drag.sh drags both along the same path.
        egui::Panel::right("panel")
            .exact_size(342.0)
            .show(ui, |ui| {
                ui.add_space(343.0);
                ui.horizontal(|ui| {
                    ui.label("Shininess n");
                    ui.add(egui::Slider::new(&mut self.value, 1.0..=1024.0).logarithmic(true));
                });
            });
        egui::CentralPanel::default().show(ui, |_| {});
        self.frames += 1;
        let elapsed = self.since.elapsed().as_secs_f64();
        if elapsed >= 1.0 {
            println!("{:.1} frames/s", self.frames as f64 / elapsed);
            self.since = Instant::now();
            self.frames = 0;
        }
    }
}

fn main() -> eframe::Result {
    run(eframe::NativeOptions::default())
}

/// The window, with `options`' renderer (bench/window_floor runs it with glow's too).
pub fn run(options: eframe::NativeOptions) -> eframe::Result {
    let options = eframe::NativeOptions {
        viewport: egui::ViewportBuilder::default().with_inner_size([1400.0, 900.0]),
        ..options
    };
    eframe::run_native(
        "empty window",
        options,
        Box::new(|_| {
            Ok(Box::new(Empty {
                value: 20.0,
                since: Instant::now(),
                frames: 0,
            }))
        }),
    )
}

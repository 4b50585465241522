//! The baseline for the workbench's frame rate: an eframe window of the same size with one
//! slider and no scene. `cargo run --release --example empty_window` prints frames per second
//! while something moves. `bench/window_floor` is the same window drawn by eframe's glow
//! renderer or its wgpu one, and with a picture of a given size handed to egui each frame (as
//! a viewport drawn apart would be).

use web_time::Instant;

struct Empty {
    value: f32,
    since: Instant,
    frames: u32,
    /// The size of a picture made anew and uploaded each frame, shown over the central panel.
    picture: Option<[usize; 2]>,
    texture: Option<egui::TextureHandle>,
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
        egui::CentralPanel::default().show(ui, |ui| {
            if let Some(size) = self.picture {
                let grey = (self.value.ln() * 36.0) as u8 ^ self.frames as u8;
                let image = egui::ColorImage::filled(size, egui::Color32::from_gray(grey));
                let texture = self.texture.get_or_insert_with(|| {
                    ui.ctx()
                        .load_texture("picture", image.clone(), Default::default())
                });
                texture.set(image, Default::default());
                ui.add(egui::Image::new(&*texture).fit_to_exact_size(ui.available_size()));
            }
        });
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
    run(eframe::NativeOptions::default(), None)
}

/// The window, with `options`' renderer (bench/window_floor runs it with glow's too) and a
/// `picture` of that size uploaded each frame, if one is given.
pub fn run(options: eframe::NativeOptions, picture: Option<[usize; 2]>) -> eframe::Result {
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
                picture,
                texture: None,
            }))
        }),
    )
}

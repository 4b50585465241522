//! What the gallery shows: the Capture panel, the strip of pictures taken, and a picture's
//! large view with what can be done with it.

use egui::DragValue;

use super::shots::{THUMBNAIL, capture_name};
use super::{Gallery, PRESETS, PictureSize, Request, zoom};
use crate::app::document::Outcome;
use crate::limits::MAX_PICTURE_SIDE;

impl Gallery {
    /// The Capture panel: size, supersampling, background, JPEG quality, Sweep… and Take a
    /// picture (or the running job's progress and Cancel).
    pub fn capture_ui(&mut self, ui: &mut egui::Ui, viewport_px: [u32; 2]) -> Option<Request> {
        let mut request = None;
        let settings = &mut self.settings;
        ui.horizontal(|ui| {
            let name = ui
                .label("Size")
                .on_hover_text("The picture's size, whatever the window's");
            let label = match settings.size {
                PictureSize::Viewport => {
                    format!("viewport ({}x{})", viewport_px[0], viewport_px[1])
                }
                PictureSize::Fixed(w, h) => format!("{w}x{h}"),
            };
            egui::ComboBox::from_id_salt("picture size")
                .selected_text(label)
                .show_ui(ui, |ui| {
                    ui.selectable_value(&mut settings.size, PictureSize::Viewport, "viewport size");
                    for (w, h) in PRESETS {
                        ui.selectable_value(
                            &mut settings.size,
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
            let (mut w, mut h) = match settings.size {
                PictureSize::Fixed(w, h) => (w, h),
                PictureSize::Viewport => (viewport_px[0].max(1), viewport_px[1].max(1)),
            };
            let max = MAX_PICTURE_SIDE;
            let changed = ui
                .add(DragValue::new(&mut w).range(1..=max).prefix("W "))
                .changed()
                | ui.add(DragValue::new(&mut h).range(1..=max).prefix("H "))
                    .changed();
            if changed {
                settings.size = PictureSize::Fixed(w, h);
            }
        });
        #[cfg(target_arch = "wasm32")]
        ui.weak(format!(
            "In the page at most {} megapixels (8192 × 8192): it keeps its files in its memory",
            crate::limits::MAX_IN_MEMORY_PIXELS >> 20
        ));
        ui.horizontal(|ui| {
            ui.label("Supersample")
                .on_hover_text("Render larger and filter down, on top of MSAA");
            for (n, name) in [(1, "off"), (2, "2 × 2"), (4, "4 × 4")] {
                ui.radio_value(&mut settings.supersample, n, name);
            }
        });
        ui.horizontal(|ui| {
            ui.label("Background");
            ui.radio_value(&mut settings.transparent, false, "opaque");
            ui.radio_value(&mut settings.transparent, true, "transparent")
                .on_hover_text("Alpha 0 where no object is (straight alpha, no dark edges)");
        });
        ui.checkbox(&mut settings.show_frame, "Show the picture's frame")
            .on_hover_text(
                "When the picture's shape differs from the view's, outline in the view what it takes",
            );
        ui.horizontal(|ui| {
            let name = ui
                .label("JPEG quality")
                .on_hover_text("For captures saved as .jpg");
            ui.add(DragValue::new(&mut settings.jpeg_quality).range(1..=100))
                .labelled_by(name.id);
        });
        if ui
            .button("Sweep…")
            .on_hover_text("A contact sheet that varies one or two fields, into the gallery")
            .clicked()
        {
            request = Some(Request::OpenSweep);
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
                ui.weak("Take a picture is in the toolbar (Ctrl+P)");
            }
        }
        // An EXR is rendered again: its save takes a while, and can stop.
        if let Some(saving) = &self.saving {
            let mut cancel = false;
            ui.horizontal(|ui| {
                ui.add(
                    egui::ProgressBar::new(saving.progress())
                        .text(format!("Saving… {:.0}%", saving.progress() * 100.0))
                        .desired_width(180.0),
                );
                cancel = ui
                    .button("Cancel")
                    .on_hover_text("Stops an EXR being rendered: nothing of it is written")
                    .clicked();
            });
            if cancel {
                saving.cancel();
            }
        }
        request
    }

    /// The strip of thumbnails at the bottom of the window, with Save all….
    pub fn strip_ui(&mut self, ui: &mut egui::Ui) -> (Option<Outcome>, Option<Request>) {
        let (mut said, mut request) = (None, None);
        ui.horizontal(|ui| {
            // Folded, the strip is its one line: the view gets the thumbnails' height back.
            let (arrow, hover) = if self.strip_open {
                ("⏷ Gallery", "Fold the gallery to one line")
            } else {
                ("⏵ Gallery", "Show the gallery's pictures")
            };
            if ui
                .selectable_label(self.strip_open, egui::RichText::new(arrow).strong())
                .on_hover_text(hover)
                .clicked()
            {
                self.strip_open = !self.strip_open;
            }
            if !self.strip_open {
                ui.weak(match self.shots.len() {
                    1 => "1 picture".to_string(),
                    n => format!("{n} pictures"),
                });
            }
            if let Some(why) = &self.not_kept {
                ui.colored_label(
                    egui::Color32::from_rgb(255, 190, 90),
                    "Not kept across sessions: save the captures you want",
                )
                .on_hover_text(why.as_str());
            }
            // Where the captures not yet saved are, and their path for a file manager.
            let folder = self.folder.display().to_string();
            ui.weak(format!("in {folder}"));
            if ui
                .small_button("Copy folder path")
                .on_hover_text("Put the folder's path on the clipboard")
                .clicked()
            {
                ui.ctx().copy_text(folder.clone());
                said = Some(Ok(format!("Copied {folder}")));
            }
            if ui
                .add_enabled(!self.shots.is_empty(), egui::Button::new("Save all…"))
                .clicked()
            {
                request = Some(Request::SaveAll);
            }
        });
        if !self.strip_open {
            return (said, request);
        }
        egui::ScrollArea::horizontal().show(ui, |ui| {
            ui.horizontal(|ui| {
                for (i, shot) in self.shots.iter_mut().enumerate() {
                    let response = shot.show(ui, THUMBNAIL, false).on_hover_text(format!(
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
                        (self.zoom, self.pan) = (1.0, egui::Vec2::ZERO);
                    }
                }
            });
        });
        (said, request)
    }

    /// The capture shown large, with Save…, Copy, Restore scene and Delete.
    pub fn large_view(&mut self, ctx: &egui::Context) -> (Option<Outcome>, Option<Request>) {
        let Some(i) = self.viewing.filter(|&i| i < self.shots.len()) else {
            self.viewing = None;
            return (None, None);
        };
        let mut open = true;
        let mut action = None;
        let screen = ctx.content_rect();
        let (mut actual, mut readout) = (false, egui::Rect::NOTHING);
        egui::Window::new(format!("Capture {}", i + 1))
            .open(&mut open)
            .default_size(screen.size() * 0.75)
            .resizable(true)
            .show(ctx, |ui| {
                ui.label(self.shots[i].describe());
                ui.horizontal(|ui| {
                    // Its own file: the one it was saved as (a PNG), else where it is kept.
                    let shot = &self.shots[i];
                    let (said, file) = match &shot.saved_to {
                        Some(to) if shot.kept_elsewhere() => ("saved as", to),
                        _ => ("kept as", &shot.file),
                    };
                    let file = file.display().to_string();
                    ui.weak(format!("{said} {file}"));
                    if ui
                        .small_button("Copy path")
                        .on_hover_text("Put the capture's file path on the clipboard")
                        .clicked()
                    {
                        ui.ctx().copy_text(file);
                    }
                    // On the same line: the buttons below stay where they were.
                    if let Some(saved) = shot.saved_to.as_ref().filter(|_| !shot.kept_elsewhere()) {
                        ui.separator();
                        ui.weak(format!("saved as {}", saved.display()));
                    }
                });
                ui.horizontal(|ui| {
                    for &what in ShotAction::ALL {
                        if ui.button(what.label()).clicked() {
                            action = Some(what);
                        }
                    }
                    ui.separator();
                    if ui
                        .button("Fit")
                        .on_hover_text("The whole capture in the window")
                        .clicked()
                    {
                        (self.zoom, self.pan) = (1.0, egui::Vec2::ZERO);
                    }
                    actual = ui
                        .button("1:1")
                        .on_hover_text("One pixel of the capture on one pixel of the screen")
                        .clicked();
                    // The scale is said once the view's size is known, below.
                    let font = egui::TextStyle::Body.resolve(ui.style());
                    let widest = ui
                        .painter()
                        .layout_no_wrap(zoom::WIDEST.into(), font, egui::Color32::WHITE)
                        .size();
                    readout = ui.allocate_space(widest).1;
                    ui.weak("wheel: zoom · drag: move");
                });
                // The capture fills the window (resize it to see it larger); the wheel steps
                // its scale about the pointer, a drag moves it.
                let (rect, response) = ui.allocate_exact_size(
                    ui.available_size().max(egui::vec2(200.0, 150.0)),
                    egui::Sense::drag(),
                );
                response.widget_info(|| {
                    egui::WidgetInfo::labeled(egui::Role::Image, true, "The capture, large")
                });
                // Screen pixels per capture pixel with the capture fitted.
                let fit = self.shots[i].fitted_scale(rect) * ui.ctx().pixels_per_point();
                if actual {
                    (self.zoom, self.pan) = (1.0 / fit, egui::Vec2::ZERO);
                }
                if response.hovered() {
                    let line = ui.ctx().options(|o| o.input_options.line_scroll_speed);
                    self.wheel += ui.input(|input| {
                        let wheel = |e: &egui::Event| match e {
                            egui::Event::MouseWheel { unit, delta, .. } => match unit {
                                egui::MouseWheelUnit::Point => delta.y,
                                egui::MouseWheelUnit::Line | egui::MouseWheelUnit::Page => {
                                    delta.y * line
                                }
                            },
                            _ => 0.0,
                        };
                        input.events.iter().map(wheel).sum::<f32>()
                    });
                    let notches = zoom::notches(&mut self.wheel, line);
                    if notches != 0 {
                        let before = self.zoom;
                        self.zoom = zoom::step(fit * before, fit, notches) / fit;
                        // The point under the pointer stays under it.
                        if let Some(p) = response.hover_pos() {
                            let from_centre = p - rect.center() - self.pan;
                            self.pan -= from_centre * (self.zoom / before - 1.0);
                        }
                    }
                } else {
                    self.wheel = 0.0;
                }
                if response.dragged() {
                    self.pan += response.drag_delta();
                }
                if self.zoom <= 1.0 {
                    self.pan = egui::Vec2::ZERO;
                }
                let fitted = (self.zoom - 1.0).abs() < 1e-4;
                ui.scope_builder(
                    egui::UiBuilder::new()
                        .max_rect(readout)
                        .layout(egui::Layout::left_to_right(egui::Align::Center)),
                    |ui| {
                        ui.weak(zoom::readout(fit * self.zoom, fitted))
                            .on_hover_text(
                                "The capture's scale: at 100% one pixel of it is one of the screen",
                            )
                    },
                );
                self.shots[i].show_zoomed(ui, rect, self.zoom, self.pan);
            });
        if !open {
            self.viewing = None;
        }
        let said = match action {
            Some(ShotAction::Save) => {
                let name = capture_name(i + 1);
                return (None, Some(Request::Save { index: i, name }));
            }
            Some(ShotAction::Copy) => Some(match self.shots[i].full_image() {
                Ok(image) => {
                    ctx.copy_image(egui::ColorImage::from_rgba_unmultiplied(
                        [image.width() as usize, image.height() as usize],
                        image.as_raw(),
                    ));
                    Ok("Copied the capture to the clipboard".to_string())
                }
                Err(e) => Err(format!("Cannot copy the capture: {e}")),
            }),
            Some(ShotAction::Restore) => return (None, Some(Request::Restore(i))),
            Some(ShotAction::Delete) => {
                self.delete_shot(i);
                None
            }
            None => None,
        };
        (said, None)
    }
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

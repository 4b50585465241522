//! The Inspector window: one column per pin (per pin and pane when comparing), in the body's
//! size, as wide as its columns; columns that would not fit across the screen go on below, in
//! another block of rows.

use super::{Inspector, MAX_PINS, rows};

/// The widest a column of values grows; longer values wrap within it.
const COLUMN_WIDTH: f32 = 190.0;

/// How much of the screen's width and height the window takes at most.
const SCREEN_SHARE: f32 = 0.9;

/// One column: its title and rows (name, value).
type Column = (String, Vec<(String, String)>);

impl Inspector {
    /// The Inspector panel: the pins' columns, blocks of them as wide as the screen allows.
    pub fn panel_ui(&mut self, ui: &mut egui::Ui, pane_names: &[String]) {
        ui.horizontal(|ui| {
            ui.checkbox(&mut self.through_objects, "Arrows through objects")
                .on_hover_text("Draw the arrows where objects hide them too, fainter");
            if ui
                .add_enabled(!self.pins.is_empty(), egui::Button::new("Clear pins"))
                .clicked()
            {
                self.clear();
            }
        });
        if self.pins.is_empty() {
            ui.set_max_width(COLUMN_WIDTH * 1.5);
            ui.label(format!(
                "Click the viewport to pin a pixel (up to {MAX_PINS}): its colour taken apart \
                 in the formula's terms, with N, V, L and R drawn from the surface."
            ));
            return;
        }
        let columns: Vec<Column> = self
            .views
            .iter()
            .map(|v| {
                let mut title = format!("#{}", v.pin);
                if pane_names.len() > 1 {
                    title += &format!(" · {}", pane_names.get(v.pane).map_or("", String::as_str));
                }
                let rows = match (&v.inspection, v.pixel) {
                    (Some(i), _) => rows(i),
                    (None, Some(p)) => {
                        vec![("Pixel".into(), format!("{}, {}: background", p[0], p[1]))]
                    }
                    (None, None) => vec![("Pixel".into(), "out of view".into())],
                };
                (title, rows)
            })
            .collect();
        let names: Vec<String> = columns
            .iter()
            .max_by_key(|(_, rows)| rows.len())
            .map(|(_, rows)| rows.iter().map(|(n, _)| n.clone()).collect())
            .unwrap_or_default();
        // Each column as wide as its widest value (up to COLUMN_WIDTH), and as many side by
        // side as the screen has room for.
        let width_of = |text: &str, style: egui::TextStyle| {
            let font = style.resolve(ui.style());
            let galley = ui
                .painter()
                .layout_no_wrap(text.to_owned(), font, egui::Color32::WHITE);
            galley.size().x
        };
        let widths: Vec<f32> = columns
            .iter()
            .map(|(title, rows)| {
                let title = width_of(title, egui::TextStyle::Body) + 24.0;
                let widest = rows
                    .iter()
                    .map(|(_, v)| width_of(v, egui::TextStyle::Monospace))
                    .fold(title, f32::max);
                widest.min(COLUMN_WIDTH)
            })
            .collect();
        let names_width = names
            .iter()
            .map(|n| width_of(n, egui::TextStyle::Body))
            .fold(0.0, f32::max);
        let spacing = ui.spacing().item_spacing.x;
        let screen = ui.ctx().content_rect();
        let room = screen.width() * SCREEN_SHARE - names_width - 4.0 * spacing;
        let blocks = blocks(&widths, spacing, room);
        let mut remove = None;
        egui::ScrollArea::vertical()
            .max_height(screen.height() * SCREEN_SHARE - 80.0)
            .show(ui, |ui| {
                for (b, block) in blocks.into_iter().enumerate() {
                    if b > 0 {
                        ui.separator();
                    }
                    egui::Grid::new(("inspector grid", b))
                        .striped(true)
                        .num_columns(block.len() + 1)
                        .show(ui, |ui| {
                            ui.label("");
                            for k in block.clone() {
                                ui.horizontal(|ui| {
                                    ui.strong(&columns[k].0);
                                    if self.views[k].pane == 0
                                        && ui
                                            .small_button("×")
                                            .on_hover_text("Remove this pin")
                                            .clicked()
                                    {
                                        remove = Some(self.views[k].pin);
                                    }
                                });
                            }
                            ui.end_row();
                            for name in &names {
                                ui.label(name);
                                for k in block.clone() {
                                    let value = (columns[k].1.iter())
                                        .find(|(n, _)| n == name)
                                        .map_or("", |(_, v)| v);
                                    ui.scope(|ui| {
                                        ui.set_max_width(widths[k]);
                                        ui.add(
                                            egui::Label::new(
                                                egui::RichText::new(value).monospace(),
                                            )
                                            .wrap(),
                                        );
                                    });
                                }
                                ui.end_row();
                            }
                        });
                }
            });
        if let Some(number) = remove {
            self.remove(number);
        }
    }
}

/// The columns (of `widths`, `spacing` apart) in blocks that each fit in `room` across; one
/// column to a block at least.
fn blocks(widths: &[f32], spacing: f32, room: f32) -> Vec<std::ops::Range<usize>> {
    let mut blocks = Vec::new();
    let (mut start, mut across) = (0, 0.0);
    for (k, width) in widths.iter().enumerate() {
        if k > start && across + spacing + width > room {
            blocks.push(start..k);
            (start, across) = (k, 0.0);
        }
        across += if k > start { spacing } else { 0.0 } + width;
    }
    if start < widths.len() {
        blocks.push(start..widths.len());
    }
    blocks
}

impl super::super::Workbench {
    /// The inspector's window, while inspecting or while pins are left: over the view's right
    /// side at first (a window, so that opening it never moves the view under the pointer),
    /// as wide and as tall as its columns (up to most of the screen, then it scrolls).
    pub(in crate::app) fn inspector_window(&mut self, ctx: &egui::Context) {
        let inspector = &mut self.view.inspector;
        if !inspector.active() && inspector.pins.is_empty() {
            return;
        }
        let names: Vec<String> = if self.document.compare.on {
            (0..self.document.compare.panes.len())
                .map(|i| format!("pane {}", i + 1))
                .collect()
        } else {
            Vec::new()
        };
        let rect = self.view.viewport_rect.unwrap_or(ctx.content_rect());
        egui::Window::new("Inspector")
            .default_pos(rect.right_top() + egui::vec2(-350.0, 8.0))
            .resizable(false)
            .show(ctx, |ui| inspector.panel_ui(ui, &names));
    }
}

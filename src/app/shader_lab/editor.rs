//! The shader lab's editor: the two shaders in tabs, Apply, and the text with its line numbers,
//! an error's line marked.

use serde::{Deserialize, Serialize};

use crate::render::shaders::{COMPOSITE_FILE, COMPOSITE_WGSL, SCENE_FILE, SCENE_WGSL, ShaderError};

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

/// An error's colour, in the lab's window and on its line.
pub(super) const ERROR_COLOUR: egui::Color32 = egui::Color32::from_rgb(255, 110, 100);

/// The editor: a tab for each shader, Apply, and the text with its line numbers, the line of
/// `error` marked (and scrolled to, with its file's tab, where `show_error`). Whether Apply was
/// asked for (its button or Ctrl+Enter).
pub(super) fn editor(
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

//! The toolbar: open and save the scene, undo and redo, the view's reset and markers, the
//! course's defaults.

use std::path::Path;

use super::Workbench;
use super::file_request::FileRequest;

impl Workbench {
    pub(super) fn toolbar(&mut self, ui: &mut egui::Ui) {
        ui.horizontal(|ui| {
            if ui
                .button("Open scene…")
                .on_hover_text("Open a lightbench scene file (.json)")
                .clicked()
            {
                self.ask_for_file(FileRequest::OpenScene);
            }
            if ui
                .button("Save scene…")
                .on_hover_text("Save the scene as a .json file")
                .clicked()
            {
                let suggested = self
                    .document
                    .path
                    .as_deref()
                    .and_then(Path::file_name)
                    .map_or("scene.json".to_string(), |n| {
                        n.to_string_lossy().into_owned()
                    });
                self.ask_for_file(FileRequest::SaveScene { suggested });
            }
            ui.separator();
            if ui
                .add_enabled(self.document.can_undo(), egui::Button::new("Undo"))
                .on_hover_text("Ctrl+Z")
                .clicked()
            {
                self.undo();
            }
            if ui
                .add_enabled(self.document.can_redo(), egui::Button::new("Redo"))
                .on_hover_text("Ctrl+Shift+Z")
                .clicked()
            {
                self.redo();
            }
            ui.separator();
            let busy = self.gallery.job.is_some();
            if ui
                .add_enabled(!busy, egui::Button::new("Take a picture"))
                .on_hover_text(
                    "Capture the scene without the UI, at the Capture panel's size (Ctrl+P)",
                )
                .on_disabled_hover_text(
                    "A picture is being taken: see its progress in the Capture panel",
                )
                .clicked()
            {
                self.take_picture(ui.ctx());
            }
            ui.separator();
            if ui
                .button("Reset view")
                .on_hover_text("Put the camera back (or double-click the view)")
                .clicked()
            {
                self.document.reset_view();
            }
            ui.toggle_value(&mut self.shader_lab.open, "Shaders…")
                .on_hover_text("The shader lab: draw with WGSL you edit, reloaded on every save");
            ui.toggle_value(&mut self.view.inspector.on, "Inspect")
                .on_hover_text(
                    "Click the viewport to pin a pixel and take its colour apart (or hold I)",
                );
            ui.checkbox(&mut self.view.show_markers, "Markers")
                .on_hover_text(
                    "Show the light's marker and the selection's outline over the image",
                );
            if ui
                .button("Reset to course defaults")
                .on_hover_text("The course's scene and light (undoable)")
                .clicked()
            {
                self.document.reset_to_course();
                self.view.selected = None;
            }
        });
    }
}

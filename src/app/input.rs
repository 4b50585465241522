//! Input that is not a widget's: keyboard shortcuts, and files dropped on the window.

#[cfg(not(target_arch = "wasm32"))]
use std::path::PathBuf;

use egui::{Key, KeyboardShortcut, Modifiers};

use super::Workbench;

impl Workbench {
    pub(super) fn shortcuts(&mut self, ctx: &egui::Context) {
        // Lightbench's own file dialog has the keyboard while it is open.
        if self.files.showing() {
            return;
        }
        let redo = [
            KeyboardShortcut::new(Modifiers::COMMAND | Modifiers::SHIFT, Key::Z),
            KeyboardShortcut::new(Modifiers::COMMAND, Key::Y),
        ];
        let undo = KeyboardShortcut::new(Modifiers::COMMAND, Key::Z);
        let picture = KeyboardShortcut::new(Modifiers::COMMAND, Key::P);
        let quit = KeyboardShortcut::new(Modifiers::COMMAND, Key::Q);
        // Redo first: Ctrl+Shift+Z also matches Ctrl+Z when shift is ignored.
        if redo
            .iter()
            .any(|s| ctx.input_mut(|i| i.consume_shortcut(s)))
        {
            self.redo();
        } else if ctx.input_mut(|i| i.consume_shortcut(&undo)) {
            self.undo();
        }
        if ctx.input_mut(|i| i.consume_shortcut(&picture)) {
            self.take_picture(ctx);
        }
        // Closing saves the session, as the window's close button does.
        if ctx.input_mut(|i| i.consume_shortcut(&quit)) {
            ctx.send_viewport_cmd(egui::ViewportCommand::Close);
        }
    }

    /// Files dropped on the window: a scene opens; a mesh is added; an image becomes the
    /// selected object's texture. Each file is read once.
    pub(super) fn dropped_files(&mut self, ctx: &egui::Context) {
        #[cfg(not(target_arch = "wasm32"))]
        let dropped: Vec<PathBuf> = ctx.input(|i| {
            i.raw
                .dropped_files
                .iter()
                .map(|f| f.path().to_path_buf())
                .filter(|p| !p.as_os_str().is_empty())
                .collect()
        });
        // The browser reads dropped files in the background: they are handled once read.
        #[cfg(target_arch = "wasm32")]
        let dropped = {
            let new = ctx.input(|i| i.raw.dropped_files.clone());
            if !new.is_empty() {
                super::page::read_dropped(new, ctx);
            }
            let mut read = Vec::new();
            for file in super::page::dropped() {
                match file {
                    Ok(path) => read.push(path),
                    Err(e) => self.report(Err(e)),
                }
            }
            read
        };
        let extension = |path: &std::path::Path| {
            path.extension()
                .and_then(|e| e.to_str())
                .map(str::to_ascii_lowercase)
        };
        // Dropped with a scene or a mesh, an image or an MTL or glTF buffer is the file's own
        // (its texture, its materials), found by its name: nothing of its own to do.
        let companions = dropped.iter().any(|p| {
            matches!(
                extension(p).as_deref(),
                Some("json" | "obj" | "gltf" | "glb")
            )
        });
        for path in dropped {
            let extension = extension(&path);
            match extension.as_deref() {
                Some("mtl" | "bin") if companions => {}
                Some("png" | "jpg" | "jpeg")
                    if companions && crate::picture::read_metadata(&path).is_err() => {}
                Some("json") => self.open_scene(&path),
                Some("obj" | "gltf" | "glb") => self.add_mesh(&path),
                // A lightbench capture brings its scene back.
                Some("png") if let Ok(metadata) = crate::picture::read_metadata(&path) => {
                    self.open(super::document::Opened::of_picture(&path, metadata))
                }
                // An EXR is never a texture: a capture's, or an error that says why not.
                Some("exr") => match crate::picture::read_metadata(&path) {
                    Ok(metadata) => self.open(super::document::Opened::of_picture(&path, metadata)),
                    Err(e) => self.report(Err(format!("Cannot open the scene: {e}"))),
                },
                Some("png" | "jpg" | "jpeg") => match self.view.selected {
                    Some(i) => self.set_texture(i, &path),
                    None => self.report(Err(
                        "Select an object first, then drop the image on it (a lightbench capture restores its scene)".into(),
                    )),
                },
                _ => self.report(Err(format!(
                    "{}: drop a scene (.json), a capture (.png, .exr), a mesh (.obj, .gltf, .glb) or an image (.png, .jpg)",
                    path.display()
                ))),
            }
        }
    }
}

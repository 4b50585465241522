//! The one seam to the system's file dialogs: tests replace it, so they never open one.

use std::path::PathBuf;

/// Said when a file dialog returns nothing: cancelled, or no dialog could be shown (rfd needs
/// the desktop's file-chooser portal).
pub const NO_FILE_CHOSEN: &str = "No file chosen. If no dialog appeared, drop the file on the window instead (or use --scene FILE)";

pub trait FileDialogs {
    fn open_scene(&mut self) -> Option<PathBuf>;
    fn save_scene(&mut self, suggested_name: &str) -> Option<PathBuf>;
    fn open_texture(&mut self) -> Option<PathBuf>;
    fn open_mesh(&mut self) -> Option<PathBuf>;
    fn save_image(&mut self, suggested_name: &str) -> Option<PathBuf>;
    fn pick_folder(&mut self) -> Option<PathBuf>;
}

/// The desktop's dialogs, through rfd (the XDG portal on Linux: where there is none, the dialog
/// returns at once with nothing chosen).
pub struct NativeDialogs;

impl FileDialogs for NativeDialogs {
    fn open_scene(&mut self) -> Option<PathBuf> {
        rfd::FileDialog::new()
            .set_title("Open scene")
            .add_filter("lightbench scene or capture", &["json", "png"])
            .pick_file()
    }

    fn save_scene(&mut self, suggested_name: &str) -> Option<PathBuf> {
        rfd::FileDialog::new()
            .set_title("Save scene")
            .add_filter("lightbench scene", &["json"])
            .set_file_name(suggested_name)
            .save_file()
    }

    fn open_texture(&mut self) -> Option<PathBuf> {
        rfd::FileDialog::new()
            .set_title("Load texture")
            .add_filter("image", &["png", "jpg", "jpeg"])
            .pick_file()
    }

    fn open_mesh(&mut self) -> Option<PathBuf> {
        rfd::FileDialog::new()
            .set_title("Add mesh")
            .add_filter("mesh (OBJ, glTF)", &["obj", "gltf", "glb"])
            .pick_file()
    }

    fn save_image(&mut self, suggested_name: &str) -> Option<PathBuf> {
        rfd::FileDialog::new()
            .set_title("Save capture")
            .add_filter("PNG (keeps the scene)", &["png"])
            .add_filter("JPEG", &["jpg", "jpeg"])
            .set_file_name(suggested_name)
            .save_file()
    }

    fn pick_folder(&mut self) -> Option<PathBuf> {
        rfd::FileDialog::new()
            .set_title("Save all captures to…")
            .pick_folder()
    }
}

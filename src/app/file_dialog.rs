//! Lightbench's own file dialog, drawn in the window: used where the desktop's cannot be shown
//! (no XDG portal, no zenity). Browse folders, click or type a name, choose the file type (a
//! name's ending chooses it too), confirm before replacing a file.
// The web page asks the browser: lightbench's own dialog go unused there.
#![cfg_attr(target_arch = "wasm32", allow(dead_code))]

use std::ffi::OsString;
use std::path::{Path, PathBuf};

use egui::{Color32, Key, Modifiers};

use super::file_request::{DialogSpec, FileRequest, Pick};
use crate::limits::MAX_FOLDER_ENTRIES;

/// How the dialog ended.
#[derive(Clone, Debug, PartialEq)]
pub enum DialogEnd {
    Chosen(PathBuf),
    Cancelled,
}

/// What a folder holds, as listed: folders, then the files the type shows, each sorted.
struct Listing {
    folders: Vec<OsString>,
    files: Vec<OsString>,
    /// Entries past [`MAX_FOLDER_ENTRIES`], not listed.
    left_out: usize,
}

pub struct OwnDialog {
    request: FileRequest,
    spec: DialogSpec,
    folder: PathBuf,
    /// The folder field, as typed.
    folder_text: String,
    listing: Result<Listing, String>,
    name: String,
    /// The file clicked (its name as the file system has it, which may not be UTF-8).
    clicked: Option<OsString>,
    /// Which of the spec's filters shows; one past them: all files (opening only).
    filter: usize,
    show_hidden: bool,
    problem: Option<String>,
    /// A file that is there, to be replaced once confirmed.
    replace: Option<PathBuf>,
    focus_name: bool,
    /// A folder being named, to be made in the one shown.
    new_folder: Option<String>,
    /// The Home button's folder, if there is one.
    home: Option<PathBuf>,
    /// The web page's: no folders, the file is a download (the browser says where it goes).
    download: bool,
}

impl OwnDialog {
    pub fn new(request: FileRequest, spec: DialogSpec, folder: PathBuf) -> OwnDialog {
        let name = spec.suggested.clone().unwrap_or_default();
        let filter = filter_of(&spec, &name).unwrap_or(0);
        let mut dialog = OwnDialog {
            request,
            spec,
            folder_text: String::new(),
            folder: PathBuf::new(),
            listing: Err(String::new()),
            name,
            clicked: None,
            filter,
            show_hidden: false,
            problem: None,
            replace: None,
            focus_name: true,
            new_folder: None,
            home: std::env::var_os("HOME").map(PathBuf::from),
            download: false,
        };
        dialog.go(folder);
        dialog
    }

    /// The web page's Save: a name typed (its ending, or the type chosen, is the format) for a
    /// file in `folder` that the browser is handed as a download.
    #[cfg(target_arch = "wasm32")]
    pub fn download(request: FileRequest, spec: DialogSpec, folder: PathBuf) -> OwnDialog {
        let mut dialog = OwnDialog::new(request, spec, PathBuf::new());
        dialog.download = true;
        dialog.folder = folder;
        dialog
    }

    pub fn spec(&self) -> &DialogSpec {
        &self.spec
    }

    pub fn into_request(self) -> FileRequest {
        self.request
    }

    /// Shows the dialog over the window (nothing else takes input meanwhile): Some once it is
    /// answered.
    pub fn show(&mut self, ctx: &egui::Context) -> Option<DialogEnd> {
        let mut end = None;
        egui::Modal::new(egui::Id::unique("lightbench file dialog")).show(ctx, |ui| {
            ui.set_width(560.0);
            ui.heading(self.spec.title);
            let double_clicked = !self.download && {
                self.folder_row(ui);
                self.entries(ui)
            };
            if self.download {
                ui.label("A download: the browser puts it in its downloads folder, or asks where.");
            }
            if let Some(problem) = &self.problem {
                ui.colored_label(Color32::from_rgb(255, 110, 100), problem.as_str());
            }
            let typed_enter = self.name_row(ui);
            if self.spec.pick != Pick::Open && !self.download {
                self.new_folder_row(ui);
            }
            ui.separator();
            end = self.buttons(ui, double_clicked || typed_enter);
        });
        // Esc: back from "Replace it?", else cancel.
        if end.is_none()
            && ctx.input_mut(|i| i.consume_key(Modifiers::NONE, Key::Escape))
            && self.replace.take().is_none()
        {
            end = Some(DialogEnd::Cancelled);
        }
        end
    }

    fn folder_row(&mut self, ui: &mut egui::Ui) {
        ui.horizontal(|ui| {
            let label = ui.label("Folder");
            if ui
                .add_enabled(self.folder.parent().is_some(), egui::Button::new("Up"))
                .on_hover_text("The folder this one is in")
                .clicked()
                && let Some(parent) = self.folder.parent()
            {
                self.go(parent.to_path_buf());
            }
            if self.home.is_some()
                && ui
                    .button("Home")
                    .on_hover_text("Your home folder")
                    .clicked()
                && let Some(home) = self.home.clone()
            {
                self.go(home);
            }
            let field = ui
                .add(egui::TextEdit::singleline(&mut self.folder_text).desired_width(f32::INFINITY))
                .labelled_by(label.id)
                .on_hover_text("Type a folder and press Enter");
            if field.lost_focus() && ui.input(|i| i.key_pressed(Key::Enter)) {
                let typed = PathBuf::from(self.folder_text.trim());
                if typed.is_dir() {
                    self.go(typed);
                } else {
                    self.problem = Some(format!("There is no folder {}", typed.display()));
                }
            }
        });
    }

    /// The folder's entries: a click on a folder opens it, on a file takes its name; true when
    /// a file was double-clicked (chosen).
    fn entries(&mut self, ui: &mut egui::Ui) -> bool {
        let mut go_into = None;
        let mut open = None;
        egui::Frame::group(ui.style()).show(ui, |ui| {
            egui::ScrollArea::vertical()
                .max_height(260.0)
                .min_scrolled_height(260.0)
                .auto_shrink([false, false])
                .show(ui, |ui| match &self.listing {
                    Err(why) => {
                        ui.colored_label(Color32::from_rgb(255, 110, 100), why.as_str());
                    }
                    Ok(listing) => {
                        for name in &listing.folders {
                            let shown = format!("{}/", name.to_string_lossy());
                            if ui
                                .selectable_label(false, shown)
                                .on_hover_text("Open this folder")
                                .clicked()
                            {
                                go_into = Some(name.clone());
                            }
                        }
                        if self.spec.pick != Pick::Folder {
                            for name in &listing.files {
                                let selected = self.clicked.as_ref() == Some(name);
                                let row = ui.selectable_label(selected, name.to_string_lossy());
                                if row.double_clicked() {
                                    open = Some(name.clone());
                                } else if row.clicked() {
                                    self.name = name.to_string_lossy().into_owned();
                                    self.clicked = Some(name.clone());
                                    self.replace = None;
                                }
                            }
                        }
                        if listing.left_out > 0 {
                            ui.weak(format!(
                                "… and {} more not listed (type the name)",
                                listing.left_out
                            ));
                        }
                        if listing.folders.is_empty()
                            && (listing.files.is_empty() || self.spec.pick == Pick::Folder)
                        {
                            ui.weak(match self.spec.pick {
                                Pick::Folder => "No folders in here",
                                Pick::Open | Pick::Save => "Nothing of this type in here",
                            });
                        }
                    }
                });
        });
        if let Some(name) = go_into {
            self.go(self.folder.join(name));
        }
        match open {
            Some(name) => {
                self.name = name.to_string_lossy().into_owned();
                self.clicked = Some(name);
                true
            }
            None => false,
        }
    }

    /// "New folder…": a folder made in the one shown, then shown (to save into it).
    fn new_folder_row(&mut self, ui: &mut egui::Ui) {
        let Some(name) = &mut self.new_folder else {
            if ui
                .button("New folder…")
                .on_hover_text("Make a folder in this one")
                .clicked()
            {
                self.new_folder = Some(String::new());
            }
            return;
        };
        let mut make = false;
        let mut cancel = false;
        ui.horizontal(|ui| {
            let label = ui.label("New folder's name");
            let field = ui
                .add(egui::TextEdit::singleline(name).desired_width(200.0))
                .labelled_by(label.id);
            make = ui.button("Make it").clicked()
                || (field.lost_focus() && ui.input(|i| i.key_pressed(Key::Enter)));
            cancel = ui.button("Not now").clicked();
        });
        if cancel {
            self.new_folder = None;
        } else if make {
            let name = name.trim().to_string();
            let folder = self.folder.join(&name);
            if name.is_empty() || name.contains('/') || name == "." || name == ".." {
                self.problem = Some("Type the new folder's name (one name, no /)".into());
            } else {
                match std::fs::create_dir(&folder) {
                    Ok(()) => {
                        self.new_folder = None;
                        self.go(folder);
                    }
                    Err(e) => {
                        self.problem = Some(format!(
                            "Cannot make the folder {}: {}",
                            folder.display(),
                            e.kind()
                        ));
                    }
                }
            }
        }
    }

    /// The name field and the file type; true when Enter was pressed in the name.
    fn name_row(&mut self, ui: &mut egui::Ui) -> bool {
        let mut enter = false;
        if self.spec.pick != Pick::Folder {
            ui.horizontal(|ui| {
                let label = ui.label("File name");
                let field = ui
                    .add(
                        egui::TextEdit::singleline(&mut self.name)
                            .desired_width(300.0)
                            .hint_text(match self.spec.pick {
                                Pick::Save => "type a name",
                                _ => "click a file or type its name",
                            }),
                    )
                    .labelled_by(label.id);
                if std::mem::take(&mut self.focus_name) {
                    field.request_focus();
                }
                if field.changed() {
                    self.clicked = None;
                    self.replace = None;
                    // The type follows the name's ending.
                    if self.spec.pick == Pick::Save
                        && let Some(i) = filter_of(&self.spec, &self.name)
                    {
                        self.filter = i;
                    }
                }
                enter = field.lost_focus() && ui.input(|i| i.key_pressed(Key::Enter));
                self.type_choice(ui);
            });
        }
        if !self.download
            && ui
                .checkbox(&mut self.show_hidden, "Show hidden files")
                .on_hover_text("Files and folders whose names start with a dot")
                .changed()
        {
            self.relist();
        }
        enter
    }

    /// The file types to choose from: for saving, the type changes the name's ending.
    fn type_choice(&mut self, ui: &mut egui::Ui) {
        let filters = self.spec.filters;
        let all = self.spec.pick == Pick::Open;
        if filters.len() + usize::from(all) < 2 {
            return;
        }
        let name_of = |i: usize| filters.get(i).map_or("All files", |f| f.name);
        let before = self.filter;
        egui::ComboBox::from_id_salt("file type")
            .selected_text(name_of(self.filter))
            .show_ui(ui, |ui| {
                for i in 0..filters.len() + usize::from(all) {
                    ui.selectable_value(&mut self.filter, i, name_of(i));
                }
            })
            .response
            .on_hover_text("The type of file");
        if self.filter != before {
            if self.spec.pick == Pick::Save
                && let Some(filter) = filters.get(self.filter)
                && filter_of(&self.spec, &self.name).is_some()
            {
                let stem = Path::new(&self.name).with_extension("");
                self.name = format!("{}.{}", stem.display(), filter.extensions[0]);
            }
            self.relist();
        }
    }

    fn buttons(&mut self, ui: &mut egui::Ui, confirm_now: bool) -> Option<DialogEnd> {
        if let Some(path) = self.replace.clone() {
            let name = path.file_name().unwrap_or_default().to_string_lossy();
            ui.label(format!("{name} is there already. Replace it?"));
            let mut end = None;
            ui.horizontal(|ui| {
                if ui.button("Replace").clicked() {
                    end = Some(DialogEnd::Chosen(path));
                }
                if ui
                    .button("Keep it")
                    .on_hover_text("Choose another name")
                    .clicked()
                {
                    self.replace = None;
                }
            });
            return end;
        }
        let mut confirm = confirm_now;
        let mut end = None;
        ui.horizontal(|ui| {
            let verb = match self.spec.pick {
                Pick::Open => "Open",
                Pick::Save if self.download => "Download",
                Pick::Save => "Save",
                Pick::Folder => "Choose this folder",
            };
            confirm |= ui.button(verb).clicked();
            if ui.button("Cancel").on_hover_text("Esc").clicked() {
                end = Some(DialogEnd::Cancelled);
            }
        });
        if confirm && end.is_none() {
            end = self.confirm();
        }
        end
    }

    /// The file (or folder) the dialog's fields name, or why there is none yet.
    fn confirm(&mut self) -> Option<DialogEnd> {
        self.problem = None;
        let typed = self.name.trim();
        if self.download {
            let named = self.folder.join(typed);
            let result = if typed.is_empty() {
                Err("Type a name for the file".to_string())
            } else if typed.contains(['/', '\\']) {
                Err("A download's name has no folder in it: the browser says where it goes".into())
            } else {
                self.save_path(named)
            };
            return match result {
                Ok(path) => Some(DialogEnd::Chosen(path)),
                Err(problem) => {
                    self.problem = Some(problem);
                    None
                }
            };
        }
        let named = match &self.clicked {
            Some(clicked) if clicked.to_string_lossy() == typed => self.folder.join(clicked),
            _ => self.folder.join(typed),
        };
        let result = match self.spec.pick {
            Pick::Folder => Ok(self.folder.clone()),
            Pick::Open if typed.is_empty() => Err("Click a file or type its name".to_string()),
            // A folder's name (or path) goes there, as a click on it does.
            Pick::Open | Pick::Save if !typed.is_empty() && named.is_dir() => {
                self.go(named);
                self.name = self.spec.suggested.clone().unwrap_or_default();
                return None;
            }
            Pick::Open if named.is_file() => Ok(named),
            Pick::Open => Err(format!("There is no file {}", named.display())),
            Pick::Save if typed.is_empty() => Err("Type a name for the file".to_string()),
            Pick::Save => self.save_path(named),
        };
        match result {
            Ok(path) if self.spec.pick == Pick::Save && path.exists() => {
                self.replace = Some(path);
                None
            }
            Ok(path) => Some(DialogEnd::Chosen(path)),
            Err(problem) => {
                self.problem = Some(problem);
                None
            }
        }
    }

    /// A name to save as, with the type's ending added when it has none.
    fn save_path(&mut self, named: PathBuf) -> Result<PathBuf, String> {
        let filters = self.spec.filters;
        let path = match named.extension() {
            None => {
                let extension = filters.get(self.filter).map_or("", |f| f.extensions[0]);
                let mut name = named.clone().into_os_string();
                name.push(format!(".{extension}"));
                PathBuf::from(name)
            }
            Some(_) => match filter_of(&self.spec, &named.to_string_lossy()) {
                Some(i) => {
                    self.filter = i;
                    named
                }
                None => {
                    let endings: Vec<String> = filters
                        .iter()
                        .flat_map(|f| f.extensions.iter().map(|e| format!(".{e}")))
                        .collect();
                    let endings = match endings.split_last() {
                        Some((last, [])) => last.clone(),
                        Some((last, rest)) => format!("{} or {last}", rest.join(", ")),
                        None => String::new(),
                    };
                    return Err(format!(
                        "{} cannot be saved as that type: end the name with {endings}",
                        named.file_name().unwrap_or_default().to_string_lossy(),
                    ));
                }
            },
        };
        match path.parent() {
            _ if self.download => Ok(path),
            _ if path.is_dir() => Err(format!("{} is a folder", path.display())),
            Some(parent) if !parent.is_dir() => {
                Err(format!("There is no folder {}", parent.display()))
            }
            _ => Ok(path),
        }
    }

    /// Shows `folder` (made absolute: the field says where it is).
    fn go(&mut self, folder: PathBuf) {
        let folder = std::path::absolute(&folder).unwrap_or(folder);
        self.folder_text = folder.display().to_string();
        self.folder = folder;
        self.problem = None;
        self.clicked = None;
        self.relist();
    }

    fn relist(&mut self) {
        let filter = self.spec.filters.get(self.filter).copied();
        self.listing = list(&self.folder, filter.map(|f| f.extensions), self.show_hidden)
            .map_err(|e| format!("Cannot read {}: {}", self.folder.display(), e.kind()));
    }
}

/// Which of the spec's filters takes `name`'s ending.
fn filter_of(spec: &DialogSpec, name: &str) -> Option<usize> {
    let extension = Path::new(name).extension()?.to_str()?.to_ascii_lowercase();
    spec.filters
        .iter()
        .position(|f| f.extensions.contains(&extension.as_str()))
}

/// `folder`'s folders and the files with one of `extensions` (all files with None), at most
/// [`MAX_FOLDER_ENTRIES`] listed.
fn list(folder: &Path, extensions: Option<&[&str]>, show_hidden: bool) -> std::io::Result<Listing> {
    let mut listing = Listing {
        folders: Vec::new(),
        files: Vec::new(),
        left_out: 0,
    };
    for entry in std::fs::read_dir(folder)? {
        let Ok(entry) = entry else { continue };
        let name = entry.file_name();
        if !show_hidden && name.as_encoded_bytes().starts_with(b".") {
            continue;
        }
        if listing.folders.len() + listing.files.len() >= MAX_FOLDER_ENTRIES {
            listing.left_out += 1;
            continue;
        }
        // Links are followed: a link to a folder opens as one.
        let path = entry.path();
        if path.is_dir() {
            listing.folders.push(name);
        } else if extensions.is_none_or(|extensions| {
            path.extension()
                .and_then(|e| e.to_str())
                .is_some_and(|e| extensions.contains(&e.to_ascii_lowercase().as_str()))
        }) {
            listing.files.push(name);
        }
    }
    let by_name = |a: &OsString, b: &OsString| {
        let key = |s: &OsString| s.to_string_lossy().to_lowercase();
        key(a).cmp(&key(b)).then_with(|| a.cmp(b))
    };
    listing.folders.sort_by(by_name);
    listing.files.sort_by(by_name);
    Ok(listing)
}

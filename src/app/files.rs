//! Choosing files: the desktop's dialog where it can be shown, lightbench's own in the window
//! where it cannot. Each [`FileRequest`] is one purpose (its dialog's title, filters and kind);
//! what is done with the file chosen is the workbench's (`Workbench::file_chosen`).
// The web page asks the browser: the desktop's dialogs and lightbench's own go unused there.
#![cfg_attr(target_arch = "wasm32", allow(dead_code))]

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::sync::Mutex;

use super::Workbench;
use super::file_dialog::{DialogEnd, OwnDialog};
use super::file_request::{DialogSpec, FileKind, FileRequest, Pick};

/// Said when a file dialog was cancelled.
pub const NO_FILE_CHOSEN: &str = "No file chosen";

/// How a desktop dialog ended.
#[derive(Clone, Debug, PartialEq)]
pub enum Answer {
    Chosen(PathBuf),
    Cancelled,
    /// No dialog could be shown (why, for the log).
    CannotShow(String),
}

/// The one seam to the desktop's file dialogs: tests replace it, so they never open one.
pub trait FileDialogs {
    /// Shows the dialog `spec` describes, starting in `folder`, and waits for it.
    fn ask(&mut self, spec: &DialogSpec, folder: &Path) -> Answer;
}

/// The desktop's dialogs, through rfd: the XDG portal on Linux, else zenity. Where neither is
/// there, rfd returns nothing and logs an error: that error (seen through
/// [`NotingDialogErrors`], which the program's log must be) is how a dialog that could not be
/// shown is told from one cancelled.
pub struct NativeDialogs;

#[cfg(not(target_arch = "wasm32"))]
impl FileDialogs for NativeDialogs {
    fn ask(&mut self, spec: &DialogSpec, folder: &Path) -> Answer {
        let mut dialog = rfd::FileDialog::new()
            .set_title(spec.title)
            .set_directory(folder);
        for filter in spec.filters {
            dialog = dialog.add_filter(filter.name, filter.extensions);
        }
        if let Some(name) = &spec.suggested {
            dialog = dialog.set_file_name(name);
        }
        let dialog_error = || {
            DIALOG_ERROR
                .lock()
                .unwrap_or_else(|p| p.into_inner())
                .take()
        };
        dialog_error();
        let chosen = match spec.pick {
            Pick::Open => dialog.pick_file(),
            Pick::Save => dialog.save_file(),
            Pick::Folder => dialog.pick_folder(),
        };
        match (chosen, dialog_error()) {
            (Some(path), _) => Answer::Chosen(path),
            (None, Some(why)) => Answer::CannotShow(why),
            (None, None) => Answer::Cancelled,
        }
    }
}

/// No desktop dialog (the web page): lightbench's own is used.
#[cfg(target_arch = "wasm32")]
impl FileDialogs for NativeDialogs {
    fn ask(&mut self, _: &DialogSpec, _: &Path) -> Answer {
        Answer::CannotShow("the web page has no desktop dialog".into())
    }
}

/// What rfd last said when it could not show a dialog, set by the log.
static DIALOG_ERROR: Mutex<Option<String>> = Mutex::new(None);

/// A log that notes rfd's errors for [`NativeDialogs`] (whatever `inner` shows of them) and
/// passes every record on to `inner`.
pub struct NotingDialogErrors<L>(pub L);

impl<L: log::Log> log::Log for NotingDialogErrors<L> {
    fn enabled(&self, metadata: &log::Metadata) -> bool {
        is_dialog_error(metadata) || self.0.enabled(metadata)
    }

    fn log(&self, record: &log::Record) {
        if is_dialog_error(record.metadata()) {
            *DIALOG_ERROR.lock().unwrap_or_else(|p| p.into_inner()) =
                Some(record.args().to_string());
        }
        if self.0.enabled(record.metadata()) {
            self.0.log(record);
        }
    }

    fn flush(&self) {
        self.0.flush();
    }
}

fn is_dialog_error(metadata: &log::Metadata) -> bool {
    metadata.level() == log::Level::Error && metadata.target().starts_with("rfd")
}

/// The file dialogs of the window: the desktop's until it fails once, then lightbench's own,
/// which stays open across frames until it is answered.
pub struct Files {
    dialogs: Box<dyn FileDialogs>,
    /// The desktop's dialog could not be shown: lightbench's own is used from then on.
    native_failed: bool,
    own: Option<OwnDialog>,
    /// Where the last file of each kind was chosen (its dialogs start there).
    last_folders: HashMap<FileKind, PathBuf>,
    /// The web page's: the browser's file picker is open for this request.
    #[cfg(target_arch = "wasm32")]
    picking: Option<(FileRequest, super::page::Picked)>,
}

/// How asking for a file ended.
pub enum Ended {
    Chosen(FileRequest, PathBuf),
    Cancelled,
    /// The web page's: the browser's picker could not be shown (why).
    #[cfg(target_arch = "wasm32")]
    Failed(String),
}

/// What asking for a file did at once.
pub enum Asked {
    Now(Ended),
    /// Lightbench's own dialog is open: what to say the first time it is used instead.
    OwnDialog(Option<String>),
    /// The web page's: the browser's picker is open, with what to say about it.
    #[cfg(target_arch = "wasm32")]
    Browser(String),
}

impl Files {
    pub fn new(dialogs: Box<dyn FileDialogs>) -> Files {
        Files {
            dialogs,
            native_failed: false,
            own: None,
            last_folders: HashMap::new(),
            #[cfg(target_arch = "wasm32")]
            picking: None,
        }
    }

    /// Asks for a file for `request`, starting in the folder the last file of its kind was
    /// chosen in (else `near`'s folder, else the working folder).
    #[cfg(not(target_arch = "wasm32"))]
    pub fn ask(&mut self, request: FileRequest, near: Option<&Path>) -> Asked {
        let spec = request.spec();
        let kind = request.kind();
        let folder = self.start_folder(kind, near);
        let mut first = None;
        if !self.native_failed {
            match self.dialogs.ask(&spec, &folder) {
                Answer::Chosen(path) => {
                    self.remember(kind, &path, spec.pick);
                    return Asked::Now(Ended::Chosen(request, path));
                }
                Answer::Cancelled => return Asked::Now(Ended::Cancelled),
                Answer::CannotShow(why) => {
                    log::warn!("the desktop's file dialog cannot be shown: {why}");
                    self.native_failed = true;
                    first = Some(
                        "The desktop's file dialog cannot be shown here (it needs the XDG desktop portal or zenity): lightbench's own is used instead".to_string(),
                    );
                }
            }
        }
        self.own = Some(OwnDialog::new(request, spec, folder));
        Asked::OwnDialog(first)
    }

    /// The web page's: a file to open is picked in the browser's picker; a file saved is a
    /// download (the browser asks where, or puts it in its downloads folder).
    #[cfg(target_arch = "wasm32")]
    pub fn ask(&mut self, request: FileRequest, ctx: &egui::Context) -> Asked {
        use crate::page_files::DOWNLOADS;
        let spec = request.spec();
        match spec.pick {
            Pick::Open => {
                let extensions: Vec<&str> = spec
                    .filters
                    .iter()
                    .flat_map(|f| f.extensions.iter().copied())
                    .collect();
                match super::page::pick_files(&extensions, ctx) {
                    Ok(picked) => {
                        self.picking = Some((request, picked));
                        Asked::Browser(format!(
                            "{}: pick the file, with the files it names (several at once)",
                            spec.title
                        ))
                    }
                    Err(e) => Asked::Now(Ended::Failed(e)),
                }
            }
            Pick::Save => {
                self.own = Some(OwnDialog::download(request, spec, PathBuf::from(DOWNLOADS)));
                Asked::OwnDialog(None)
            }
            Pick::Folder => Asked::Now(Ended::Chosen(request, PathBuf::from(DOWNLOADS))),
        }
    }

    /// Lightbench's own dialog, while it is open: the request and file once one is chosen.
    pub fn show(&mut self, ctx: &egui::Context) -> Option<Ended> {
        #[cfg(target_arch = "wasm32")]
        if let Some((_, picked)) = &self.picking {
            let answer = picked.lock().unwrap_or_else(|p| p.into_inner()).take()?;
            let (request, _) = self.picking.take()?;
            return Some(match answer {
                Ok(Some(path)) => Ended::Chosen(request, path),
                Ok(None) => Ended::Cancelled,
                Err(why) => Ended::Failed(why),
            });
        }
        let end = self.own.as_mut()?.show(ctx)?;
        let own = self.own.take()?;
        let own_pick = own.spec().pick;
        Some(match end {
            DialogEnd::Chosen(path) => {
                let request = own.into_request();
                self.remember(request.kind(), &path, own_pick);
                Ended::Chosen(request, path)
            }
            DialogEnd::Cancelled => Ended::Cancelled,
        })
    }

    /// Whether lightbench's own dialog is open (it takes the keyboard).
    pub fn showing(&self) -> bool {
        self.own.is_some()
    }

    /// The title of lightbench's own dialog, while it is open.
    #[cfg(target_arch = "wasm32")]
    pub fn dialog_title(&self) -> Option<&'static str> {
        self.own.as_ref().map(|own| own.spec().title)
    }

    fn start_folder(&self, kind: FileKind, near: Option<&Path>) -> PathBuf {
        let near = near.and_then(Path::parent).filter(|p| p.is_dir());
        self.last_folders
            .get(&kind)
            .cloned()
            .filter(|p| p.is_dir())
            .or_else(|| near.map(Path::to_path_buf))
            .or_else(|| std::env::current_dir().ok())
            .unwrap_or_else(|| PathBuf::from("/"))
    }

    fn remember(&mut self, kind: FileKind, chosen: &Path, pick: Pick) {
        let folder = match pick {
            Pick::Folder => Some(chosen.to_path_buf()),
            Pick::Open | Pick::Save => chosen.parent().map(Path::to_path_buf),
        };
        if let Some(folder) = folder {
            self.last_folders.insert(kind, folder);
        }
    }
}

impl Workbench {
    /// Asks for the file `request` needs: what it is for is done once one is chosen (now, or
    /// in a later frame with lightbench's own dialog).
    pub(super) fn ask_for_file(&mut self, request: FileRequest) {
        #[cfg(not(target_arch = "wasm32"))]
        let asked = self.files.ask(request, self.document.path.as_deref());
        #[cfg(target_arch = "wasm32")]
        let asked = self.files.ask(request, &self.ctx);
        match asked {
            Asked::Now(ended) => self.file_ended(ended),
            Asked::OwnDialog(Some(first)) => self.report(Ok(first)),
            Asked::OwnDialog(None) => {}
            #[cfg(target_arch = "wasm32")]
            Asked::Browser(said) => self.report(Ok(said)),
        }
    }

    pub(super) fn file_ended(&mut self, ended: Ended) {
        let (request, path) = match ended {
            Ended::Chosen(request, path) => (request, path),
            Ended::Cancelled => return self.report(Ok(NO_FILE_CHOSEN.into())),
            #[cfg(target_arch = "wasm32")]
            Ended::Failed(why) => return self.report(Err(why)),
        };
        match request {
            FileRequest::OpenScene => self.open_scene(&path),
            FileRequest::SaveScene { .. } => self.save_scene(&path),
            FileRequest::LoadTexture { object } => self.set_texture(object, &path),
            FileRequest::LoadRelief { object, bump } => self.set_relief(object, &path, bump),
            FileRequest::AddMesh => self.add_mesh(&path),
            FileRequest::SaveCapture { shot, .. } => {
                let ctx = self.ctx.clone();
                let gpu = self.gpu.clone();
                if let Err(e) = self
                    .gallery
                    .save_shots(&ctx, gpu.as_ref(), vec![(shot, path)])
                {
                    self.report(Err(e));
                }
            }
            FileRequest::SaveAllCaptures => {
                let ctx = self.ctx.clone();
                let gpu = self.gpu.clone();
                if let Err(e) = self.gallery.save_all(&ctx, gpu.as_ref(), &path) {
                    self.report(Err(e));
                }
            }
            #[cfg(target_arch = "wasm32")]
            FileRequest::ShaderFolder => self.report(Err(
                "The web page cannot edit shaders in a folder: the desktop lightbench can".into(),
            )),
            #[cfg(not(target_arch = "wasm32"))]
            FileRequest::ShaderFolder => {
                if let Some(gpu) = self.gpu.clone() {
                    let ctx = self.ctx.clone();
                    self.shader_lab.use_folder(&path, true, &gpu, &ctx);
                }
            }
        }
    }
}

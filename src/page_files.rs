//! The web page's files. A page has no file system: the files the user gives it (picked or
//! dropped) and the files it writes are kept here in memory, by path, so the readers and
//! writers of the desktop work unchanged. A file written into [`DOWNLOADS`] is handed to the
//! browser as a download as well.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex};

/// Where the files the user gives the page are: one folder, so a scene finds the textures and
/// meshes given with it by their names.
pub const GIVEN: &str = "/given";
/// Where a file is saved to be downloaded: the browser asks where, or puts it in its own
/// downloads folder.
pub const DOWNLOADS: &str = "/downloads";

static FILES: Mutex<BTreeMap<PathBuf, Arc<[u8]>>> = Mutex::new(BTreeMap::new());

fn files() -> std::sync::MutexGuard<'static, BTreeMap<PathBuf, Arc<[u8]>>> {
    FILES.lock().unwrap_or_else(|p| p.into_inner())
}

/// The file at `path`, if the page has one there.
pub fn get(path: &Path) -> Option<Arc<[u8]>> {
    files().get(path).cloned()
}

/// Keeps `bytes` as the file at `path` (a download too, where `path` is in [`DOWNLOADS`]).
pub fn put(path: &Path, bytes: Arc<[u8]>) -> Result<(), String> {
    if path.parent() == Some(Path::new(DOWNLOADS)) {
        let name = path
            .file_name()
            .and_then(|n| n.to_str())
            .unwrap_or("lightbench");
        download(name, &bytes)?;
    }
    files().insert(path.to_path_buf(), bytes);
    Ok(())
}

/// Keeps a file the user gave the page, by its name; its path.
pub fn give(name: &str, bytes: Arc<[u8]>) -> PathBuf {
    // Only the name: a browser gives no folders, and a name never leads out of the page's.
    let name = Path::new(name)
        .file_name()
        .map_or("file".into(), |n| n.to_os_string());
    let path = Path::new(GIVEN).join(name);
    files().insert(path.clone(), bytes);
    path
}

pub fn remove(path: &Path) {
    files().remove(path);
}

/// Whether the page has a folder at `path`: one of its own, or one holding files.
pub fn is_folder(path: &Path) -> bool {
    path == Path::new(GIVEN)
        || path == Path::new(DOWNLOADS)
        || files().keys().any(|f| f.parent() == Some(path))
}

/// The files directly in `folder`.
pub fn list(folder: &Path) -> Vec<PathBuf> {
    files()
        .keys()
        .filter(|f| f.parent() == Some(folder))
        .cloned()
        .collect()
}

/// Hands `bytes` to the browser as a download called `name`.
fn download(name: &str, bytes: &[u8]) -> Result<(), String> {
    use wasm_bindgen::JsCast;
    let failed = |e: wasm_bindgen::JsValue| format!("the browser refused the download: {e:?}");
    let array = js_sys::Uint8Array::from(bytes);
    let parts = js_sys::Array::of1(&array);
    let blob = web_sys::Blob::new_with_u8_array_sequence(&parts).map_err(failed)?;
    let url = web_sys::Url::create_object_url_with_blob(&blob).map_err(failed)?;
    let document = web_sys::window()
        .and_then(|w| w.document())
        .ok_or("the page has no document")?;
    let link: web_sys::HtmlAnchorElement = document
        .create_element("a")
        .map_err(failed)?
        .dyn_into()
        .map_err(|_| "the page cannot make a link".to_string())?;
    link.set_href(&url);
    link.set_download(name);
    link.click();
    // The browser has the blob once the click is handled; the URL can go after.
    let _ = web_sys::Url::revoke_object_url(&url);
    Ok(())
}

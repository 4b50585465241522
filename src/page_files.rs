//! The web page's files. A page has no file system: the files the user gives it (picked or
//! dropped) and the files it writes are kept here in memory, by path, so the readers and
//! writers of the desktop work unchanged. A file written into [`DOWNLOADS`] is handed to the
//! browser as a download as well.

use std::collections::BTreeMap;
use std::path::{Component, Path, PathBuf};
use std::sync::{Arc, Mutex};

/// Where a file is saved to be downloaded: the browser asks where, or puts it in its own
/// downloads folder. The files the user gives the page (picked or dropped) are at the top, by
/// name, so a scene finds the textures and meshes given with it.
pub const DOWNLOADS: &str = "downloads";

static FILES: Mutex<BTreeMap<PathBuf, Arc<[u8]>>> = Mutex::new(BTreeMap::new());

fn files() -> std::sync::MutexGuard<'static, BTreeMap<PathBuf, Arc<[u8]>>> {
    FILES.lock().unwrap_or_else(|p| p.into_inner())
}

/// Where `path` is among the page's files: `./a`, `/a` and `a` are one file.
fn key(path: &Path) -> PathBuf {
    path.components()
        .filter(|c| matches!(c, Component::Normal(_) | Component::ParentDir))
        .collect()
}

/// The file at `path`, if the page has one there.
pub fn get(path: &Path) -> Option<Arc<[u8]>> {
    files().get(&key(path)).cloned()
}

/// Keeps `bytes` as the file at `path` (a download too, where `path` is in [`DOWNLOADS`]).
pub fn put(path: &Path, bytes: Arc<[u8]>) -> Result<(), String> {
    let path = key(path);
    if path.parent() == Some(Path::new(DOWNLOADS)) {
        let name = path
            .file_name()
            .and_then(|n| n.to_str())
            .unwrap_or("lightbench");
        download(name, &bytes)?;
    }
    files().insert(path, bytes);
    Ok(())
}

/// Keeps a file the user gave the page, by its name; its path.
pub fn give(name: &str, bytes: Arc<[u8]>) -> PathBuf {
    // Only the name: a browser gives no folders, and a name never leads out of the page's.
    let path = PathBuf::from(Path::new(name).file_name().unwrap_or("file".as_ref()));
    files().insert(path.clone(), bytes);
    path
}

pub fn remove(path: &Path) {
    files().remove(&key(path));
}

/// Whether the page has a folder at `path`: the top, its downloads, or one holding files.
pub fn is_folder(path: &Path) -> bool {
    let path = key(path);
    path.as_os_str().is_empty()
        || path == Path::new(DOWNLOADS)
        || files().keys().any(|f| f.parent() == Some(&path))
}

/// Hands `bytes` to the browser as a download called `name`.
fn download(name: &str, bytes: &[u8]) -> Result<(), String> {
    let failed = |e: wasm_bindgen::JsValue| format!("the browser refused the download: {e:?}");
    let array = js_sys::Uint8Array::from(bytes);
    let parts = js_sys::Array::of1(&array);
    let blob = web_sys::Blob::new_with_u8_array_sequence(&parts).map_err(failed)?;
    let url = web_sys::Url::create_object_url_with_blob(&blob).map_err(failed)?;
    let link: web_sys::HtmlAnchorElement = new_element("a")?;
    link.set_href(&url);
    link.set_download(name);
    link.click();
    // The browser has the blob once the click is handled; the URL can go after.
    let _ = web_sys::Url::revoke_object_url(&url);
    Ok(())
}

/// A new element `tag` of the page's document, as the type `T` it is (a link, an input).
pub fn new_element<T: wasm_bindgen::JsCast>(tag: &str) -> Result<T, String> {
    use wasm_bindgen::JsCast;
    web_sys::window()
        .and_then(|w| w.document())
        .ok_or("the page has no document")?
        .create_element(tag)
        .map_err(|e| format!("the page cannot make a <{tag}>: {e:?}"))?
        .dyn_into()
        .map_err(|_| format!("the page's <{tag}> is not the element expected"))
}

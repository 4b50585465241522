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

/// The most bytes of files the page keeps, together: 1 GiB (`limits::MAX_PAGE_FILES_BYTES`).
pub const MAX_FILES_BYTES: u64 = 1 << 30;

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

/// Paths asked for that the page did not have, the latest [`MAX_MISSED`] ([`take_missed`]).
static MISSED: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());
const MAX_MISSED: usize = 64;

/// The file at `path`, if the page has one there.
pub fn get(path: &Path) -> Option<Arc<[u8]>> {
    let path = key(path);
    let found = files().get(&path).cloned();
    if found.is_none() {
        let mut missed = MISSED.lock().unwrap_or_else(|p| p.into_inner());
        if missed.len() == MAX_MISSED {
            missed.remove(0);
        }
        missed.push(path);
    }
    found
}

/// The paths asked for since the last call that the page did not have: the mesh worker's
/// (`mesh::worker`), which is handed a file's companions (an OBJ's MTL, a glTF's buffers)
/// once it has found them missing.
pub fn take_missed() -> Vec<PathBuf> {
    std::mem::take(&mut *MISSED.lock().unwrap_or_else(|p| p.into_inner()))
}

/// Every file the page has, by path.
pub fn all() -> Vec<(PathBuf, Arc<[u8]>)> {
    files()
        .iter()
        .map(|(p, b)| (p.clone(), b.clone()))
        .collect()
}

/// The page's files made exactly `given` (the mesh worker's, for one file's reading).
pub fn replace_all(given: Vec<(PathBuf, Arc<[u8]>)>) {
    *files() = given.into_iter().map(|(p, b)| (key(&p), b)).collect();
}

/// Whether `bytes` more fit in the page's memory for files ([`MAX_FILES_BYTES`]), with the
/// file at `path` (if there is one) replaced; why not, in words after the file's name.
pub fn room_for(path: &Path, bytes: u64) -> Result<(), String> {
    let max = MAX_FILES_BYTES;
    let files = files();
    let replaced = files.get(&key(path)).map_or(0, |b| b.len() as u64);
    let held = files.values().map(|b| b.len() as u64).sum::<u64>() - replaced;
    if held + bytes <= max {
        return Ok(());
    }
    let mib = |b: u64| b.div_ceil(1 << 20);
    Err(format!(
        "{} MiB, and the page holds {} MiB of files already, more than the {} MiB it keeps in its memory: delete pictures from the gallery, or reload the page",
        mib(bytes),
        mib(held),
        mib(max)
    ))
}

/// Keeps `bytes` as the file at `path` (a download too, where `path` is in [`DOWNLOADS`]).
pub fn put(path: &Path, bytes: Arc<[u8]>) -> Result<(), String> {
    let path = key(path);
    room_for(&path, bytes.len() as u64).map_err(|e| format!("it is {e}"))?;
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

/// Where a file the user gives the page is kept: by its name alone (a browser gives no
/// folders, and a name never leads out of the page's).
pub fn given_path(name: &str) -> PathBuf {
    PathBuf::from(Path::new(name).file_name().unwrap_or("file".as_ref()))
}

/// Keeps a file the user gave the page, by its name; its path, or why it is not kept (a line
/// that names it).
pub fn give(name: &str, bytes: Arc<[u8]>) -> Result<PathBuf, String> {
    let path = given_path(name);
    room_for(&path, bytes.len() as u64).map_err(|e| format!("{name} is {e}"))?;
    files().insert(path.clone(), bytes);
    Ok(path)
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

//! The web page's mesh worker. The page has one thread, and reading a large mesh file (a
//! grid of 320,000 triangles: its OBJ parsed, its normals and MikkTSpace's tangents made, its
//! BVH built) holds it for seconds; a worker is a thread of the browser's. It runs a second
//! instance of the page's WebAssembly (`web/mesh_worker.js` starts it; `main` sees it is in a
//! worker and [`serve`]s), which is handed the file and its companions (an OBJ's MTL, a glTF's
//! buffers) and answers with the model packed (`mesh::packed`); the page only copies it in.
//!
//! A companion the worker finds missing is said in its answer, and the page hands it over and
//! asks again (the files named near the start of the mesh file are handed over at once).
//! Where the browser cannot start the worker (its script missing, a browser without module
//! workers) the page reads the file itself, holding still meanwhile, as before it had one. A
//! reader that gives up on a damaged file ends the worker's instance (WebAssembly cannot
//! unwind): that file is answered as damaged, and the next one gets a new worker. A worker
//! ends once it has nothing to read, giving its memory back.

use std::cell::RefCell;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::rc::Rc;
use std::sync::Arc;

use wasm_bindgen::closure::Closure;
use wasm_bindgen::{JsCast, JsValue};

use super::{MeshFileError, Model, file, packed};
use crate::scene::MeshFile;

/// The worker's script, beside the page's index.html (web/build puts it there).
const SCRIPT: &str = "mesh_worker.js";

/// How much of the start of a mesh file is searched for the names of the page's other files,
/// handed to the worker with it (an OBJ's `mtllib` and a glTF's buffers come first).
const NAMES_SEARCHED: usize = 1 << 20;

/// What the page's side answers a read with where the worker does not: read it in the page,
/// the reader gave up on it, ask again (a new worker, or none).
const NO_WORKER: &str = "no worker";
const GAVE_UP: &str = "gave up";
const AGAIN: &str = "again";

/// Whether this instance is the mesh worker, not the page.
pub fn in_worker() -> bool {
    js_sys::global().is_instance_of::<web_sys::DedicatedWorkerGlobalScope>()
}

/// Reads the mesh file at `path` as `options` say, in the worker; in the page itself where
/// there is none. `progress` hears the share done, 0 to 1.
pub async fn read(
    path: &Path,
    options: &MeshFile,
    progress: impl Fn(f32) + 'static,
) -> Result<Model, MeshFileError> {
    let fail = MeshFileError::at(path);
    let progress: Rc<dyn Fn(f32)> = Rc::new(progress);
    let mut files = first_files(path);
    // Each round hands over at least one more file: a file's companions are few.
    for _ in 0..MAX_ROUNDS {
        let Some(answer) = Page::ask(path, options, &files, progress.clone()) else {
            return file::load(path, options, &*progress);
        };
        let answer = wasm_bindgen_futures::JsFuture::from(answer)
            .await
            .unwrap_or_else(|e| e);
        match answer.as_string().as_deref() {
            Some(NO_WORKER) => return file::load(path, options, &*progress),
            Some(GAVE_UP) => return Err(fail("it is damaged (its reader gave up on it)".into())),
            Some(_) => continue,
            None => {}
        }
        ANSWERED.set(ANSWERED.get() + 1);
        let get = |name: &str| js_sys::Reflect::get(&answer, &name.into()).unwrap_or_default();
        // Files the worker missed that the page has and had not handed over: again, with them.
        let missed = js_sys::Array::from(&get("missing"));
        let more: Vec<(PathBuf, Arc<[u8]>)> = missed
            .iter()
            .filter_map(|p| p.as_string().map(PathBuf::from))
            .filter(|p| !files.iter().any(|(given, _)| given == p))
            .filter_map(|p| crate::page_files::get(&p).map(|bytes| (p, bytes)))
            .collect();
        if !more.is_empty() {
            files.extend(more);
            continue;
        }
        if let Some(error) = get("error").as_string() {
            return Err(fail(error));
        }
        let model = js_sys::Uint8Array::new(&get("model")).to_vec();
        return packed::unpack(&model).map_err(fail);
    }
    Err(fail(format!(
        "it names more files than the page hands over ({MAX_ROUNDS} rounds)"
    )))
}

/// How many times a file is asked for at most, each with files the worker found missing.
const MAX_ROUNDS: usize = 16;

/// How many times the worker has answered a read (each round of one, a file it found missing
/// handed over after).
pub fn answered() -> u64 {
    ANSWERED.get()
}

/// The mesh file and the page's files whose names are near its start.
fn first_files(path: &Path) -> Vec<(PathBuf, Arc<[u8]>)> {
    let Some(mesh) = crate::page_files::get(path) else {
        return Vec::new();
    };
    let head = &mesh[..mesh.len().min(NAMES_SEARCHED)];
    let named = |p: &Path| {
        let name = p
            .file_name()
            .map(|n| n.as_encoded_bytes())
            .unwrap_or_default();
        !name.is_empty() && head.windows(name.len()).any(|w| w == name)
    };
    let mut files: Vec<_> = crate::page_files::all()
        .into_iter()
        .filter(|(p, _)| !p.starts_with(crate::page_files::DOWNLOADS) && named(p))
        .filter(|(p, _)| p.as_path() != path)
        .collect();
    files.insert(0, (path.to_path_buf(), mesh));
    files
}

/// The page's side: its worker, the reads it was asked and not yet answered.
struct Page {
    worker: web_sys::Worker,
    /// Whether it has said it is serving: until then, what is asked waits in `queued`.
    ready: bool,
    queued: Vec<(u32, JsValue, js_sys::Array)>,
    waiting: BTreeMap<u32, Waiting>,
    next: u32,
    _on_message: Closure<dyn FnMut(web_sys::MessageEvent)>,
    _on_error: Closure<dyn FnMut(web_sys::Event)>,
}

struct Waiting {
    progress: Rc<dyn Fn(f32)>,
    answer: js_sys::Function,
}

thread_local! {
    /// Mesh files the worker has answered for (`window.lightbench.meshesInWorker`).
    static ANSWERED: std::cell::Cell<u64> = const { std::cell::Cell::new(0) };
    static PAGE: RefCell<Option<Page>> = const { RefCell::new(None) };
    /// The browser could not start the worker: the page reads files itself from then on.
    static NONE: std::cell::Cell<bool> = const { std::cell::Cell::new(false) };
}

impl Page {
    /// Asks the worker to read the file at `path` from `files`: its answer, once it has one;
    /// None where there is no worker.
    fn ask(
        path: &Path,
        options: &MeshFile,
        files: &[(PathBuf, Arc<[u8]>)],
        progress: Rc<dyn Fn(f32)>,
    ) -> Option<js_sys::Promise> {
        if NONE.get() {
            return None;
        }
        PAGE.with_borrow_mut(|page| {
            if page.is_none() {
                *page = Page::start();
            }
            let page = page.as_mut()?;
            let id = page.next;
            page.next += 1;
            let options = MeshFile {
                path: path.display().to_string(),
                ..options.clone()
            };
            let message = js_sys::Object::new();
            let given = js_sys::Array::new();
            let transfer = js_sys::Array::new();
            for (path, bytes) in files {
                let bytes = js_sys::Uint8Array::from(&bytes[..]);
                transfer.push(&bytes.buffer());
                given.push(&js_sys::Array::of2(
                    &path.display().to_string().into(),
                    &bytes,
                ));
            }
            let options = js_sys::Uint8Array::from(&packed::pack_options(&options)[..]);
            set(&message, "id", &id.into());
            set(&message, "options", &options);
            set(&message, "files", &given);
            let mut answer = None;
            let promise = js_sys::Promise::new(&mut |resolve, _| answer = Some(resolve));
            let answer = answer.expect("a promise's executor runs at once");
            page.waiting.insert(id, Waiting { progress, answer });
            page.post(id, message.into(), transfer);
            Some(promise)
        })
    }

    /// A new worker, None where the browser cannot make one (then there is none from now).
    fn start() -> Option<Page> {
        let options = web_sys::WorkerOptions::new();
        options.set_type(web_sys::WorkerType::Module);
        let Ok(worker) = web_sys::Worker::new_with_options(SCRIPT, &options) else {
            NONE.set(true);
            return None;
        };
        let on_message =
            Closure::<dyn FnMut(web_sys::MessageEvent)>::new(|e: web_sys::MessageEvent| {
                heard(e.data())
            });
        let on_error = Closure::<dyn FnMut(web_sys::Event)>::new(|e: web_sys::Event| {
            e.prevent_default();
            ended();
        });
        worker.set_onmessage(Some(on_message.as_ref().unchecked_ref()));
        worker.set_onerror(Some(on_error.as_ref().unchecked_ref()));
        Some(Page {
            worker,
            ready: false,
            queued: Vec::new(),
            waiting: BTreeMap::new(),
            next: 0,
            _on_message: on_message,
            _on_error: on_error,
        })
    }

    /// Hands read `id` to the worker once it serves; where it cannot be handed over, the
    /// page reads the file itself.
    fn post(&mut self, id: u32, message: JsValue, transfer: js_sys::Array) {
        if !self.ready {
            return self.queued.push((id, message, transfer));
        }
        if self
            .worker
            .post_message_with_transfer(&message, &transfer)
            .is_err()
            && let Some(waiting) = self.waiting.remove(&id)
        {
            let _ = waiting.answer.call1(&JsValue::NULL, &NO_WORKER.into());
        }
    }
}

/// What the worker said: it is ready (or could not start), how far a read is, or a read's
/// answer.
fn heard(data: JsValue) {
    let get = |name: &str| js_sys::Reflect::get(&data, &name.into()).unwrap_or_default();
    if get("failed").is_truthy() {
        log::warn!("the mesh worker cannot start: {:?}", get("failed"));
        return ended();
    }
    PAGE.with_borrow_mut(|page| {
        let Some(page) = page.as_mut() else { return };
        if get("ready").is_truthy() {
            page.ready = true;
            for (id, message, transfer) in std::mem::take(&mut page.queued) {
                page.post(id, message, transfer);
            }
            return;
        }
        let Some(id) = get("id").as_f64().map(|id| id as u32) else {
            return;
        };
        if let Some(share) = get("progress").as_f64() {
            if let Some(waiting) = page.waiting.get(&id) {
                (waiting.progress)(share as f32);
            }
        } else if let Some(waiting) = page.waiting.remove(&id) {
            let _ = waiting.answer.call1(&JsValue::NULL, &data);
        }
    });
    // Nothing more to read: the worker goes, and its memory (as large as the largest file's
    // reading: WebAssembly's memory only grows) with it. The next read starts a new one.
    let idle = PAGE.with_borrow(|p| p.as_ref().is_some_and(|p| p.ready && p.waiting.is_empty()));
    if idle && let Some(page) = PAGE.take() {
        page.worker.terminate();
    }
}

/// The worker has ended (an error it did not catch): before it served, the browser cannot
/// start it, and the page reads its files itself; after, a reader gave up on the file it was
/// reading, which is answered so, and what was asked after it goes to a new worker.
fn ended() {
    let Some(page) = PAGE.take() else { return };
    page.worker.terminate();
    if !page.ready {
        NONE.set(true);
    }
    let mut waiting = page.waiting.into_values();
    if page.ready
        && let Some(first) = waiting.next()
    {
        let _ = first.answer.call1(&JsValue::NULL, &GAVE_UP.into());
    }
    // Asked again by their futures: a new worker, or the page itself.
    for rest in waiting {
        let _ = rest.answer.call1(&JsValue::NULL, &AGAIN.into());
    }
}

fn set(object: &js_sys::Object, name: &str, value: &JsValue) {
    let _ = js_sys::Reflect::set(object, &name.into(), value);
}

/// The worker's side: answers each read the page asks, then says it is serving.
pub fn serve() {
    let scope: web_sys::DedicatedWorkerGlobalScope = js_sys::global().unchecked_into();
    let answering = scope.clone();
    let on_message =
        Closure::<dyn FnMut(web_sys::MessageEvent)>::new(move |e: web_sys::MessageEvent| {
            answer(&answering, e.data());
        });
    scope.set_onmessage(Some(on_message.as_ref().unchecked_ref()));
    on_message.forget();
    let ready = js_sys::Object::new();
    set(&ready, "ready", &true.into());
    let _ = scope.post_message(&ready);
}

/// Reads the file a message names from the files it hands over, and answers.
fn answer(scope: &web_sys::DedicatedWorkerGlobalScope, data: JsValue) {
    let get = |name: &str| js_sys::Reflect::get(&data, &name.into()).unwrap_or_default();
    let id = get("id");
    let reply = js_sys::Object::new();
    set(&reply, "id", &id);
    let options = js_sys::Uint8Array::new(&get("options")).to_vec();
    let files: Vec<(PathBuf, Arc<[u8]>)> = js_sys::Array::from(&get("files"))
        .iter()
        .filter_map(|pair| {
            let pair = js_sys::Array::from(&pair);
            let path = PathBuf::from(pair.get(0).as_string()?);
            Some((path, js_sys::Uint8Array::new(&pair.get(1)).to_vec().into()))
        })
        .collect();
    crate::page_files::replace_all(files);
    crate::page_files::take_missed();
    let told = std::cell::Cell::new(0.0f32);
    let progress = |share: f32| {
        if share - told.get() >= 0.01 || share >= 1.0 {
            told.set(share);
            let message = js_sys::Object::new();
            set(&message, "id", &id);
            set(&message, "progress", &share.into());
            let _ = scope.post_message(&message);
        }
    };
    let transfer = js_sys::Array::new();
    match packed::unpack_options(&options) {
        Err(e) => set(&reply, "error", &e.into()),
        Ok(options) => match file::load(Path::new(&options.path), &options, &progress) {
            Ok(model) => {
                let model = js_sys::Uint8Array::from(&packed::pack(&model)[..]);
                transfer.push(&model.buffer());
                set(&reply, "model", &model);
            }
            Err(e) => set(&reply, "error", &e.message.into()),
        },
    }
    let missing = js_sys::Array::new();
    for path in crate::page_files::take_missed() {
        missing.push(&path.display().to_string().into());
    }
    set(&reply, "missing", &missing);
    crate::page_files::replace_all(Vec::new());
    let _ = scope.post_message_with_transfer(&reply, &transfer);
}

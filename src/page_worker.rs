//! The web page's worker. The page has one thread, and some work holds it for seconds that no
//! steps can cut (a large mesh file read whole, a large picture decoded: the parsers and
//! decoders run to their end); a worker is a thread of the browser's. It runs a second
//! instance of the page's WebAssembly (`web/page_worker.js` starts it; `main` sees it is in a
//! worker and [`serve`]s), which is handed a job (its name and its bytes) with the files it
//! reads, and answers with bytes. What the jobs are is said above this layer: `main` hands
//! [`serve`] the function that does them (`mesh::worker`, `render::decode`), and each asks
//! with [`run`].
//!
//! A file the worker finds missing (an OBJ's MTL, a glTF's buffer) is said in its answer, and
//! the page hands it over and asks again. Where the browser cannot start the worker (its script
//! missing, a browser without module workers), [`run`] says so and the job is done in the page.
//! A parser that gives up on damaged input ends the worker's instance (WebAssembly cannot
//! unwind): that job is answered as given up, and the next gets a new worker. A worker ends
//! once it has had nothing to do for a few seconds, and its memory (as large as its largest
//! job's: WebAssembly's memory only grows) with it.

use std::cell::{Cell, RefCell};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::rc::Rc;
use std::sync::Arc;

use wasm_bindgen::closure::Closure;
use wasm_bindgen::{JsCast, JsValue};

/// The worker's script, beside the page's index.html (web/build puts it there).
const SCRIPT: &str = "page_worker.js";

/// How much of the start of a file is searched for the names of the page's other files, handed
/// over with it (an OBJ's `mtllib` and a glTF's buffers come first).
const NAMES_SEARCHED: usize = 1 << 20;

/// How many times a job is asked at most, each with files the worker found missing.
const MAX_ROUNDS: usize = 16;

/// What the page's side answers a job with where the worker does not: do it in the page, the
/// worker gave up on it, ask again (a new worker, or none).
const NO_WORKER: &str = "no worker";
const GAVE_UP: &str = "gave up";
const AGAIN: &str = "again";

/// How a job asked of the worker ended.
pub enum Outcome {
    /// Its answer: the bytes, or why not in words.
    Answer(Result<Vec<u8>, String>),
    /// The worker ended while doing it: a parser gave up on its input.
    GaveUp,
    /// There is no worker: do it in the page.
    NoWorker,
}

/// Whether this instance is the page's worker, not the page.
pub fn in_worker() -> bool {
    js_sys::global().is_instance_of::<web_sys::DedicatedWorkerGlobalScope>()
}

/// How many times the worker has answered (each round of a job, a file it found missing handed
/// over after): `window.lightbench.workerAnswers`.
pub fn answered() -> u64 {
    ANSWERED.get()
}

/// The page's files a job reads, by path ([`file`], [`file_and_named`]).
pub type Files = Vec<(PathBuf, Arc<[u8]>)>;

/// Asks the worker to do `job` on `input`, handing it `files`; files it finds missing are
/// handed over and it is asked again. `progress` hears the share done, 0 to 1.
pub async fn run(
    job: &'static str,
    input: &[u8],
    mut files: Files,
    progress: impl Fn(f32) + 'static,
) -> Outcome {
    let progress: Rc<dyn Fn(f32)> = Rc::new(progress);
    for _ in 0..MAX_ROUNDS {
        let Some(answer) = Page::ask(job, input, &files, progress.clone()) else {
            return Outcome::NoWorker;
        };
        let answer = wasm_bindgen_futures::JsFuture::from(answer)
            .await
            .unwrap_or_else(|e| e);
        match answer.as_string().as_deref() {
            Some(NO_WORKER) => return Outcome::NoWorker,
            Some(GAVE_UP) => return Outcome::GaveUp,
            Some(_) => continue,
            None => {}
        }
        ANSWERED.set(ANSWERED.get() + 1);
        let get = |name: &str| js_sys::Reflect::get(&answer, &name.into()).unwrap_or_default();
        // Files the worker missed that the page has and had not handed over: again, with them.
        let missed = js_sys::Array::from(&get("missing"));
        let more: Files = missed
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
            return Outcome::Answer(Err(error));
        }
        return Outcome::Answer(Ok(js_sys::Uint8Array::new(&get("output")).to_vec()));
    }
    Outcome::Answer(Err(format!(
        "it names more files than the page hands over ({MAX_ROUNDS} rounds)"
    )))
}

/// The file at `path`, if the page has it.
pub fn file(path: &Path) -> Files {
    let bytes = crate::page_files::get(path);
    bytes.map(|b| (path.to_path_buf(), b)).into_iter().collect()
}

/// The file at `path` and the page's files whose names are near its start (a mesh's
/// companions, most likely).
pub fn file_and_named(path: &Path) -> Files {
    let Some(bytes) = crate::page_files::get(path) else {
        return Vec::new();
    };
    let head = &bytes[..bytes.len().min(NAMES_SEARCHED)];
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
    files.insert(0, (path.to_path_buf(), bytes));
    files
}

/// The page's side: its worker, the jobs it was asked and has not yet answered.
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
    static ANSWERED: Cell<u64> = const { Cell::new(0) };
    static PAGE: RefCell<Option<Page>> = const { RefCell::new(None) };
    /// The browser could not start the worker: the page does its jobs itself from then on.
    static NONE: Cell<bool> = const { Cell::new(false) };
}

impl Page {
    /// Hands `job` to the worker with `files`: its answer, once it has one; None where there is
    /// no worker.
    fn ask(
        job: &str,
        input: &[u8],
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
            set(&message, "id", &id.into());
            set(&message, "job", &job.into());
            set(&message, "input", &js_sys::Uint8Array::from(input));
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

    /// Hands job `id` to the worker once it serves; where it cannot be handed over, the page
    /// does it itself.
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

/// What the worker said: it is ready (or could not start), how far a job is, or a job's
/// answer.
fn heard(data: JsValue) {
    let get = |name: &str| js_sys::Reflect::get(&data, &name.into()).unwrap_or_default();
    if get("failed").is_truthy() {
        log::warn!("the page's worker cannot start: {:?}", get("failed"));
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
    // Nothing more to do: the worker goes a while later if nothing more comes (a scene's
    // pictures come one after another), and its memory with it.
    let asked = PAGE.with_borrow(|p| p.as_ref().map(|p| (p.next, p.waiting.is_empty())));
    if let Some((asked, true)) = asked {
        let later = Closure::once_into_js(move || {
            let idle = PAGE.with_borrow(|p| {
                p.as_ref()
                    .is_some_and(|p| p.next == asked && p.waiting.is_empty())
            });
            if idle && let Some(page) = PAGE.take() {
                page.worker.terminate();
            }
        });
        if let Some(window) = web_sys::window() {
            let _ = window.set_timeout_with_callback_and_timeout_and_arguments_0(
                later.unchecked_ref(),
                IDLE_MS,
            );
        }
    }
}

/// How long a worker with nothing to do waits for more before it ends.
const IDLE_MS: i32 = 3000;

/// The worker has ended (an error it did not catch): before it served, the browser cannot
/// start it, and the page does its jobs itself; after, a parser gave up on the job it was
/// doing, which is answered so, and what was asked after it goes to a new worker.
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

/// What the worker does: a job by its name, on its bytes, the files it reads among the page's
/// (`page_files`); its answer, or why not in words.
pub type Jobs = fn(job: &str, input: &[u8], progress: &dyn Fn(f32)) -> Result<Vec<u8>, String>;

/// The worker's side: does each job the page asks with `jobs`, then says it is serving.
pub fn serve(jobs: Jobs) {
    let scope: web_sys::DedicatedWorkerGlobalScope = js_sys::global().unchecked_into();
    let answering = scope.clone();
    let on_message =
        Closure::<dyn FnMut(web_sys::MessageEvent)>::new(move |e: web_sys::MessageEvent| {
            answer(&answering, jobs, e.data());
        });
    scope.set_onmessage(Some(on_message.as_ref().unchecked_ref()));
    on_message.forget();
    let ready = js_sys::Object::new();
    set(&ready, "ready", &true.into());
    let _ = scope.post_message(&ready);
}

/// Does the job a message asks, with the files it hands over, and answers.
fn answer(scope: &web_sys::DedicatedWorkerGlobalScope, jobs: Jobs, data: JsValue) {
    let get = |name: &str| js_sys::Reflect::get(&data, &name.into()).unwrap_or_default();
    let id = get("id");
    let reply = js_sys::Object::new();
    set(&reply, "id", &id);
    let job = get("job").as_string().unwrap_or_default();
    let input = js_sys::Uint8Array::new(&get("input")).to_vec();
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
    let told = Cell::new(0.0f32);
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
    match jobs(&job, &input, &progress) {
        Ok(output) => {
            let output = js_sys::Uint8Array::from(&output[..]);
            transfer.push(&output.buffer());
            set(&reply, "output", &output);
        }
        Err(e) => set(&reply, "error", &e.into()),
    }
    let missing = js_sys::Array::new();
    for path in crate::page_files::take_missed() {
        missing.push(&path.display().to_string().into());
    }
    set(&reply, "missing", &missing);
    crate::page_files::replace_all(Vec::new());
    let _ = scope.post_message_with_transfer(&reply, &transfer);
}

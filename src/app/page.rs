//! The web page's side of the browser: its file picker, the files dropped on it, and what it
//! tells scripts after each frame. Wasm only; used by the parts of the window that differ in
//! the page (`files.rs`, `input.rs`, the frame's end), and using none of them.

use eframe::wasm_bindgen::JsCast;
use eframe::web_sys;

/// The browser's answer to [`pick_files`]: the file chosen (kept in the page's files), None
/// where the picker was cancelled, or why a file given could not be kept. Empty until it
/// answers.
pub type Picked =
    std::sync::Arc<std::sync::Mutex<Option<Result<Option<std::path::PathBuf>, String>>>>;

/// Reads a file the browser gives into the page's files, unless it would not fit there (told
/// before it is read).
async fn keep(file: &web_sys::File) -> Result<std::path::PathBuf, String> {
    let name = file.name();
    crate::page_files::room_for(&crate::page_files::given_path(&name), file.size() as u64)
        .map_err(|e| format!("{name} is {e}"))?;
    let buffer = wasm_bindgen_futures::JsFuture::from(file.array_buffer())
        .await
        .map_err(|e| format!("{name}: the browser cannot read it: {e:?}"))?;
    crate::page_files::give(&name, js_sys::Uint8Array::new(&buffer).to_vec().into())
}

/// Shows the browser's file picker for files with `extensions` (several may be given at once:
/// a scene with its textures, a mesh with its materials). Every file given is kept in the
/// page's files; the answer is the first with one of `extensions` (else the first).
pub fn pick_files(extensions: &[&str], ctx: &egui::Context) -> Result<Picked, String> {
    use eframe::wasm_bindgen::closure::Closure;
    let failed =
        |e: eframe::wasm_bindgen::JsValue| format!("the browser's file picker failed: {e:?}");
    let input: web_sys::HtmlInputElement = crate::page_files::new_element("input")?;
    input.set_type("file");
    input.set_multiple(true);
    let accept: Vec<String> = extensions.iter().map(|e| format!(".{e}")).collect();
    input.set_accept(&accept.join(","));
    let picked: Picked = Default::default();
    let wanted: Vec<String> = extensions.iter().map(|e| e.to_string()).collect();
    let (answer, wake, chosen) = (picked.clone(), ctx.clone(), input.clone());
    let on_change = Closure::<dyn FnMut()>::new(move || {
        let (answer, wake, wanted) = (answer.clone(), wake.clone(), wanted.clone());
        let files = chosen.files();
        chosen.remove();
        wasm_bindgen_futures::spawn_local(async move {
            let mut given = Vec::new();
            let mut refused = None;
            for file in
                (0..files.as_ref().map_or(0, |f| f.length())).filter_map(|i| files.as_ref()?.get(i))
            {
                match keep(&file).await {
                    Ok(path) => given.push(path),
                    Err(e) => refused = refused.or(Some(e)),
                }
            }
            let first_wanted = given.iter().find(|p| {
                p.extension()
                    .and_then(|e| e.to_str())
                    .is_some_and(|e| wanted.iter().any(|w| w.eq_ignore_ascii_case(e)))
            });
            let chosen = match (first_wanted.or(given.first()), refused) {
                // The file asked for, even where a file given with it was refused: that
                // file's own error comes when it is looked for.
                (Some(path), _) => Ok(Some(path.clone())),
                (None, Some(why)) => Err(why),
                (None, None) => Ok(None),
            };
            *answer.lock().unwrap_or_else(|p| p.into_inner()) = Some(chosen);
            wake.request_repaint();
        });
    });
    input.set_onchange(Some(on_change.as_ref().unchecked_ref()));
    on_change.forget();
    let (answer, wake, cancelled) = (picked.clone(), ctx.clone(), input.clone());
    let on_cancel = Closure::<dyn FnMut()>::new(move || {
        cancelled.remove();
        *answer.lock().unwrap_or_else(|p| p.into_inner()) = Some(Ok(None));
        wake.request_repaint();
    });
    input
        .add_event_listener_with_callback("cancel", on_cancel.as_ref().unchecked_ref())
        .map_err(failed)?;
    on_cancel.forget();
    // In the document, hidden, while the picker is open: some browsers open one only for an
    // input that is in the page, and a test's browser finds the picker by that element.
    input.set_hidden(true);
    web_sys::window()
        .and_then(|w| w.document())
        .and_then(|d| d.body())
        .ok_or("the page has no body to put its file picker in")?
        .append_child(&input)
        .map_err(failed)?;
    input.click();
    Ok(picked)
}

/// Files dropped on the page and read, by their paths in the page's files, or why one could not
/// be read.
static DROPPED: std::sync::Mutex<Vec<Result<std::path::PathBuf, String>>> =
    std::sync::Mutex::new(Vec::new());

/// Reads the files dropped together into the page's files (the browser reads them
/// asynchronously); [`dropped`] has them once all are read.
pub fn read_dropped(
    files: Vec<std::sync::Arc<dyn egui::DroppedFile + Send + Sync>>,
    ctx: &egui::Context,
) {
    let wake = ctx.clone();
    wasm_bindgen_futures::spawn_local(async move {
        let mut given = Vec::new();
        for file in &files {
            let name = file.path().to_string_lossy().into_owned();
            given.push(match file.web_file() {
                Some(file) => keep(file).await,
                None => match file.bytes_async().await {
                    Ok(bytes) => crate::page_files::give(&name, bytes.into()),
                    Err(e) => Err(format!("{name}: the browser cannot read it: {e}")),
                },
            });
        }
        DROPPED
            .lock()
            .unwrap_or_else(|p| p.into_inner())
            .extend(given);
        wake.request_repaint();
    });
}

/// The files dropped and read since the last call.
pub fn dropped() -> Vec<Result<std::path::PathBuf, String>> {
    std::mem::take(&mut *DROPPED.lock().unwrap_or_else(|p| p.into_inner()))
}

/// What the page says of itself to scripts (a course page's, a test's) after each frame, as
/// `window.lightbench`: `frames` (the page's frames drawn), `renders` (scenes the viewport has
/// drawn), `status` and `error` (the status line), `viewport` (`[x, y, width, height]` in CSS
/// pixels), `pixelsPerPoint`, `shaderError`, `editing`, `dialog`, `backend` ("WebGPU" or
/// "WebGL 2"), `pinsRead` (the inspector's pins whose GPU column is in), `typing` (a text
/// field has the keyboard) and `workerAnswers` (the page worker's answers: `page_worker`).
pub struct PageState<'a> {
    pub frames: u64,
    pub renders: u64,
    pub status: Option<(&'a str, bool)>,
    pub viewport: Option<egui::Rect>,
    pub pixels_per_point: f32,
    /// The shader lab's error, as its window says it.
    pub shader_error: Option<String>,
    /// The shader lab's editor is shown.
    pub editing: bool,
    /// The title of the dialog open over the page (a download's name asked), if one is.
    pub dialog: Option<&'a str>,
    /// What draws the page: the browser's WebGPU, or WebGL 2 where it has none.
    pub backend: Option<wgpu::Backend>,
    /// The inspector's pins (in each pane) whose GPU pixel has been read.
    pub pins_read: usize,
    /// A text field has the keyboard.
    pub typing: bool,
}

pub fn tell_page(state: &PageState<'_>) {
    use eframe::wasm_bindgen::JsValue;
    let Some(window) = web_sys::window() else {
        return;
    };
    let told = js_sys::Object::new();
    let set = |key: &str, value: JsValue| {
        let _ = js_sys::Reflect::set(&told, &key.into(), &value);
    };
    set("frames", JsValue::from_f64(state.frames as f64));
    set(
        "workerAnswers",
        JsValue::from_f64(crate::page_worker::answered() as f64),
    );
    set("renders", JsValue::from_f64(state.renders as f64));
    let (status, error) = state.status.unwrap_or(("", false));
    set("status", status.into());
    set("error", error.into());
    if let Some(r) = state.viewport {
        let numbers =
            [r.min.x, r.min.y, r.width(), r.height()].map(|v| JsValue::from_f64(v.into()));
        set("viewport", js_sys::Array::from_iter(numbers).into());
    }
    set(
        "pixelsPerPoint",
        JsValue::from_f64(state.pixels_per_point.into()),
    );
    set(
        "shaderError",
        state
            .shader_error
            .as_deref()
            .map_or(JsValue::NULL, JsValue::from),
    );
    set("editing", state.editing.into());
    set("dialog", state.dialog.map_or(JsValue::NULL, JsValue::from));
    let backend = match state.backend {
        Some(wgpu::Backend::BrowserWebGpu) => "WebGPU",
        Some(wgpu::Backend::Gl) => "WebGL 2",
        _ => "none",
    };
    set("backend", backend.into());
    set("pinsRead", JsValue::from_f64(state.pins_read as f64));
    set("typing", state.typing.into());
    let _ = js_sys::Reflect::set(&window, &"lightbench".into(), &told);
}

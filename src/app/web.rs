//! The workbench as a web page: eframe's web runner draws the same [`Workbench`] on the
//! page's canvas, through wgpu's WebGL 2 backend (see `window::wgpu_configuration`).

use eframe::wasm_bindgen::JsCast;
use eframe::web_sys;

use super::{Options, Workbench};

/// The id of the canvas the page gives the workbench (web/index.html).
const CANVAS_ID: &str = "lightbench";

/// Starts the workbench on the page's canvas; a failure is said on the page itself.
pub fn start() {
    eframe::WebLogger::init(log::LevelFilter::Warn).ok();
    let launched = web_time::Instant::now();
    wasm_bindgen_futures::spawn_local(async move {
        let said = match canvas() {
            Ok(canvas) => eframe::WebRunner::new()
                .start(
                    canvas,
                    eframe::WebOptions {
                        wgpu_options: super::wgpu_configuration(),
                        ..Default::default()
                    },
                    Box::new(move |cc| {
                        Ok(Box::new(Workbench::new(
                            cc,
                            Options {
                                scene: None,
                                dialogs: Box::new(super::NativeDialogs),
                                stats: false,
                                quality: None,
                                launched,
                                meshes: crate::mesh::Meshes::default(),
                                captures_dir: None,
                                shaders: None,
                            },
                        )))
                    }),
                )
                .await
                .map_err(|e| {
                    let why = e.as_string().unwrap_or_else(|| format!("{e:?}"));
                    if why.contains("webgl2 not available") {
                        "lightbench needs WebGL 2, which this browser does not give the page: turn on its hardware acceleration, or open the page in another browser".to_string()
                    } else {
                        format!("lightbench could not start: {why}")
                    }
                }),
            Err(e) => Err(e),
        };
        match said {
            Ok(()) => say_on_page(None),
            Err(e) => {
                log::error!("{e}");
                say_on_page(Some(&e));
            }
        }
    });
}

fn canvas() -> Result<web_sys::HtmlCanvasElement, String> {
    web_sys::window()
        .and_then(|w| w.document())
        .and_then(|d| d.get_element_by_id(CANVAS_ID))
        .and_then(|e| e.dyn_into().ok())
        .ok_or_else(|| format!("the page has no canvas with the id \"{CANVAS_ID}\""))
}

/// Puts `text` in the page's own status line (its element `status`: "Loading…" until then),
/// where the workbench cannot start; None takes the line away, the workbench drawing.
fn say_on_page(text: Option<&str>) {
    let Some(element) = web_sys::window()
        .and_then(|w| w.document())
        .and_then(|d| d.get_element_by_id("status"))
    else {
        return;
    };
    match text {
        Some(text) => element.set_text_content(Some(text)),
        None => element.remove(),
    }
}

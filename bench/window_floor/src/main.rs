//! `window-floor glow` or `window-floor wgpu`: the empty window of examples/empty_window.rs,
//! drawn by that renderer, printing its frames per second while something moves.

#[allow(dead_code)] // its own main is the example's
#[path = "../../../examples/empty_window.rs"]
mod empty_window;

fn main() -> eframe::Result {
    let renderer = match std::env::args().nth(1).as_deref() {
        Some("glow") => eframe::Renderer::Glow,
        Some("wgpu") => eframe::Renderer::Wgpu,
        _ => {
            eprintln!("usage: window-floor glow|wgpu");
            std::process::exit(1);
        }
    };
    empty_window::run(eframe::NativeOptions {
        renderer,
        ..Default::default()
    })
}

//! `window-floor glow|wgpu [WxH]`: the empty window of examples/empty_window.rs, drawn by that
//! renderer (with a WxH picture made and uploaded each frame, if given), printing its frames
//! per second while something moves.

#[allow(dead_code)] // its own main is the example's
#[path = "../../../examples/empty_window.rs"]
mod empty_window;

fn main() -> eframe::Result {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let renderer = match args.first().map(String::as_str) {
        Some("glow") => eframe::Renderer::Glow,
        Some("wgpu") => eframe::Renderer::Wgpu,
        _ => usage(),
    };
    // WxH: a picture of that size made and uploaded each frame (a viewport drawn apart).
    let picture = args.get(1).map(|size| match size.split_once('x') {
        Some((w, h)) => [
            w.parse().unwrap_or_else(|_| usage()),
            h.parse().unwrap_or_else(|_| usage()),
        ],
        None => usage(),
    });
    empty_window::run(
        eframe::NativeOptions {
            renderer,
            ..Default::default()
        },
        picture,
    )
}

fn usage() -> ! {
    eprintln!("usage: window-floor glow|wgpu [WxH]");
    std::process::exit(1);
}

//! How much memory drawing the course scene again and again takes: renders it N times (default
//! 1000) into one small target, waiting for the GPU each time, and prints how much the
//! process's memory (RSS) grew: on lavapipe's Vulkan about 25 MB in the first frames, then
//! nothing. Before Gouraud's lighting had a vertex entry point of its own, it grew about 190 KB
//! per object drawn, every frame (923 KB a frame of the course scene): the light loop behind a
//! branch in every mode's vertex stage, found by drawing with parts of the shader taken out
//! (`LIGHTBENCH_SHADERS=DIR` draws with DIR/scene.wgsl). With a scene file after N, that scene.
//! `cargo run --release --example draw_memory [N [SCENE.json]]`.

use lightbench::render::{Gpu, Renderer, uniforms};
use lightbench::scene::Scene;

fn rss_kb() -> u64 {
    let status = std::fs::read_to_string("/proc/self/status").unwrap_or_default();
    status
        .lines()
        .find_map(|l| l.strip_prefix("VmRSS:"))
        .and_then(|v| v.trim().trim_end_matches(" kB").trim().parse().ok())
        .unwrap_or(0)
}

fn main() {
    let frames: usize = std::env::args()
        .nth(1)
        .and_then(|a| a.parse().ok())
        .unwrap_or(1000);
    let gpu = Gpu::new().unwrap_or_else(|e| panic!("{e}"));
    let mut renderer = Renderer::new(&gpu.device, &gpu.queue);
    let scene = match std::env::args().nth(2) {
        Some(path) => Scene::load(std::path::Path::new(&path)).unwrap_or_else(|e| panic!("{e}")),
        None => Scene::default(),
    };
    // LIGHTBENCH_SHADERS=DIR: draw with DIR/scene.wgsl (to find which of the shader's parts
    // costs).
    if let Some(dir) = std::env::var_os("LIGHTBENCH_SHADERS") {
        let custom = lightbench::render::shaders::custom_from(std::path::Path::new(&dir))
            .unwrap_or_else(|e| panic!("{e}"));
        renderer
            .cache()
            .set_scene_shader(Some(custom))
            .unwrap_or_else(|e| panic!("{e}"));
    }
    renderer
        .prepare(&scene, std::path::Path::new("."))
        .expect("the scene prepares");
    let target = renderer
        .new_target(48, 48, 1, lightbench::render::Pixels::Display)
        .expect("a small target");
    let view = uniforms::View::whole(&scene, 48, 48);
    let before = rss_kb();
    for _ in 0..frames {
        renderer
            .submit_render_view(&scene, &target, &view)
            .expect("renders");
    }
    let grown = rss_kb().saturating_sub(before);
    println!(
        "{frames} frames on {}: RSS +{grown} KB ({:.1} KB a frame)",
        gpu.describe(),
        grown as f64 / frames as f64
    );
}

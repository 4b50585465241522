//! The steady-state time of one frame of the viewport's render: the course scene (or a scene
//! file) at 1060x850 with MSAA 4, drawn 5 times to warm up (the driver compiles shaders at the
//! first draws), then 30 times, waiting for the GPU each time; prints the median. With
//! `--lights N` the scene's first light is copied to N lights, each 1/N as bright.
//! `--size WxH` and `--msaa 1` measure another size or sample count (adaptive quality's
//! levels: `--size 795x638 --msaa 1` is 3/4 of the viewport, `--size 530x425 --msaa 1` half),
//! `--moving` samples textures as frames drawn while moving do (no anisotropic filtering);
//! `--orbit` turns the eye once round the target, 3° a frame, as an orbit drag does.
//! `--shadows N`: the first N lights cast shadows (their maps drawn once, then only read);
//! `--drag-light` moves the first light a little each frame, so its map is drawn every frame,
//! as dragging its marker does.
//! `cargo run --release --example frame_time [-- [--lights N] [--shadows N] [--drag-light]
//! [--size WxH] [--msaa N] [FILE.json]]`.

use lightbench::render::{Gpu, Renderer, uniforms};
use lightbench::scene::Scene;

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let mut lights = None;
    let mut file = None;
    let (mut width, mut height, mut msaa) = (1060, 850, 4);
    let mut moving = false;
    let mut orbit = false;
    let mut shadows = 0;
    let mut drag_light = false;
    let mut i = 0;
    while i < args.len() {
        match args[i].as_str() {
            "--lights" => {
                lights = args.get(i + 1).and_then(|n| n.parse::<usize>().ok());
                i += 1;
            }
            "--size" => {
                let size = args.get(i + 1).and_then(|s| s.split_once('x'));
                if let Some((w, h)) =
                    size.and_then(|(w, h)| Some((w.parse().ok()?, h.parse().ok()?)))
                {
                    (width, height) = (w, h);
                }
                i += 1;
            }
            "--moving" => moving = true,
            "--orbit" => orbit = true,
            "--drag-light" => drag_light = true,
            "--shadows" => {
                shadows = args.get(i + 1).and_then(|n| n.parse().ok()).unwrap_or(1);
                i += 1;
            }
            "--msaa" => {
                msaa = args.get(i + 1).and_then(|n| n.parse().ok()).unwrap_or(4);
                i += 1;
            }
            other => file = Some(other.to_string()),
        }
        i += 1;
    }
    let mut scene = match &file {
        Some(path) => Scene::load(std::path::Path::new(path)).unwrap_or_else(|e| panic!("{e}")),
        None => Scene::default(),
    };
    if let Some(n) = lights {
        let first = scene.lights[0].clone();
        scene.lights = (0..n)
            .map(|k| {
                let mut light = first.clone();
                light.position.x += k as f32;
                light
            })
            .collect();
    }
    for light in scene.lights.iter_mut().take(shadows) {
        light.shadows = true;
    }
    let gpu = Gpu::new().unwrap_or_else(|e| panic!("{e}"));
    let mut renderer = Renderer::new(&gpu.device, &gpu.queue);
    renderer
        .prepare(&scene, std::path::Path::new("."))
        .expect("the scene prepares");
    renderer.set_moving(moving);
    let target = renderer
        .new_target(width, height, msaa, lightbench::render::Pixels::Display)
        .expect("a target");
    let mut times = Vec::new();
    let frames = if orbit { 125 } else { 35 };
    for k in 0..frames {
        let started = web_time::Instant::now();
        let mut scene = scene.clone();
        if orbit {
            // Once round the target, 3° a frame, as an orbit drag moves the eye.
            let turn = glam::Quat::from_rotation_y((k as f32 * 3.0).to_radians());
            let c = &mut scene.camera;
            c.eye = c.target + turn * (c.eye - c.target);
        }
        if drag_light && let Some(light) = scene.lights.first_mut() {
            light.position.y += 0.01 * k as f32;
            light.direction.x += 0.001 * k as f32;
        }
        let view = uniforms::View::whole(&scene, width, height);
        renderer
            .submit_render_view(&scene, &target, &view)
            .expect("renders");
        if k >= 5 {
            times.push(started.elapsed().as_secs_f64() * 1e3);
        }
    }
    times.sort_by(f64::total_cmp);
    println!(
        "{} light(s), {shadows} casting shadows{}, {width}x{height} MSAA {msaa}{}, on {}: median {:.1} ms a frame (fastest {:.1}, slowest {:.1}); {} shadow map passes",
        scene.lights.len(),
        if drag_light {
            " (the first dragged)"
        } else {
            ""
        },
        if moving { " (moving)" } else { "" },
        gpu.describe(),
        times[times.len() / 2],
        times[0],
        times[times.len() - 1],
        renderer.shadow_passes()
    );
}

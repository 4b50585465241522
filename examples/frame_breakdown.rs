//! Where the offscreen frame goes on this device: the course scene as the render-speed
//! comparison draws it (`tests/fixtures/course-before-planks.json`: the floor's wood texture,
//! the textured sphere, the checkerboard torus, one point light) at 1920x1080 MSAA 4, in one
//! process: the scene's preparation, the first frame (its pipelines made, the driver compiling
//! its shader variants at the first draw), a second identical frame; then each variant's
//! steady frame (3 frames a round after 2 warm-ups, the median of all rounds), the variants
//! taken in turn round after round so that a drift of the machine's speed spreads over all of
//! them. Prints a Markdown table.
//! `cargo run --release --example frame_breakdown [-- [--size WxH] [--rounds N]]`.

use lightbench::render::{Gpu, Pixels, Renderer, uniforms};
use lightbench::scene::{Scene, Srgb, Surface};

/// One way of drawing the scene.
struct Variant {
    name: &'static str,
    scene: Scene,
    msaa: u32,
    /// Textures sampled as while moving: no anisotropic filtering.
    moving: bool,
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let (mut width, mut height, mut rounds) = (1920, 1080, 3);
    let mut i = 0;
    while i < args.len() {
        match args[i].as_str() {
            "--size" => {
                if let Some((w, h)) = args.get(i + 1).and_then(|s| s.split_once('x')) {
                    (width, height) = (w.parse().unwrap(), h.parse().unwrap());
                }
                i += 1;
            }
            "--rounds" => {
                rounds = args.get(i + 1).and_then(|n| n.parse().ok()).unwrap_or(3);
                i += 1;
            }
            other => panic!("unknown argument {other}"),
        }
        i += 1;
    }
    let fixture = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/fixtures/course-before-planks.json"
    );
    let scene = Scene::load(std::path::Path::new(fixture)).unwrap_or_else(|e| panic!("{e}"));
    let gpu = Gpu::new().unwrap_or_else(|e| panic!("{e}"));
    let mut renderer = Renderer::new(&gpu.device, &gpu.queue);
    let base = std::path::Path::new(".");

    // The first frame of a process, and a second one like it.
    let started = web_time::Instant::now();
    renderer.prepare(&scene, base).expect("the scene prepares");
    let prepare = ms(started);
    let target = renderer
        .new_target(width, height, 4, Pixels::Display)
        .expect("a target");
    let view = uniforms::View::whole(&scene, width, height);
    let started = web_time::Instant::now();
    renderer
        .submit_render_view(&scene, &target, &view)
        .expect("renders");
    let first = ms(started);
    let started = web_time::Instant::now();
    renderer
        .submit_render_view(&scene, &target, &view)
        .expect("renders");
    let second = ms(started);

    let plain = |mut scene: Scene, textures: bool, checker: bool| {
        for object in &mut scene.objects {
            let grey = Surface::Color(Srgb([200, 200, 200]));
            match object.material.surface {
                Surface::Texture(_) if textures => object.material.surface = grey,
                Surface::Checker(_) if checker => object.material.surface = grey,
                _ => {}
            }
        }
        scene
    };
    let alone = |i: usize| {
        let mut alone = scene.clone();
        alone.objects = vec![scene.objects[i].clone()];
        alone
    };
    let lights = |n: usize| {
        let mut lit = scene.clone();
        let first = lit.lights[0].clone();
        lit.lights = (0..n)
            .map(|k| {
                let mut light = first.clone();
                light.position.x += k as f32;
                light
            })
            .collect();
        lit
    };
    let variant = |name, scene, msaa, moving| Variant {
        name,
        scene,
        msaa,
        moving,
    };
    let variants = vec![
        variant("the scene, MSAA 4", scene.clone(), 4, false),
        variant("MSAA 1", scene.clone(), 1, false),
        variant(
            "no anisotropic filtering (as while moving)",
            scene.clone(),
            4,
            true,
        ),
        variant("the floor alone", alone(0), 4, false),
        variant("the sphere alone", alone(1), 4, false),
        variant("the torus alone", alone(2), 4, false),
        variant(
            "the checker as one colour",
            plain(scene.clone(), false, true),
            4,
            false,
        ),
        variant(
            "textures as one colour",
            plain(scene.clone(), true, false),
            4,
            false,
        ),
        variant(
            "a normal map on every object (builtin:bumps_normal)",
            {
                let mut mapped = scene.clone();
                for object in &mut mapped.objects {
                    object.material.relief =
                        Some(lightbench::scene::Relief::normal("builtin:bumps_normal"));
                }
                mapped
            },
            4,
            false,
        ),
        variant("no light on", lights(0), 4, false),
        variant("8 lights", lights(8), 4, false),
        variant(
            "nothing drawn (the clear)",
            {
                let mut empty = scene.clone();
                empty.objects.clear();
                empty
            },
            4,
            false,
        ),
    ];
    let mut targets = std::collections::HashMap::new();
    let mut times: Vec<Vec<f64>> = vec![Vec::new(); variants.len()];
    for _ in 0..rounds {
        for (k, v) in variants.iter().enumerate() {
            renderer
                .prepare(&v.scene, base)
                .expect("the variant prepares");
            renderer.set_moving(v.moving);
            let target = targets.entry(v.msaa).or_insert_with(|| {
                renderer
                    .new_target(width, height, v.msaa, Pixels::Display)
                    .expect("a target")
            });
            let view = uniforms::View::whole(&v.scene, width, height);
            for frame in 0..5 {
                let started = web_time::Instant::now();
                renderer
                    .submit_render_view(&v.scene, target, &view)
                    .expect("renders");
                if frame >= 2 {
                    times[k].push(ms(started));
                }
            }
        }
    }
    println!(
        "{width}x{height} on {}, {rounds} rounds alternating\n",
        gpu.describe()
    );
    println!("| stage or variant | ms |\n| --- | --- |");
    println!("| preparing the scene (meshes, textures) | {prepare:.0} |");
    println!("| first frame (pipelines made, first draw) | {first:.0} |");
    println!("| second frame, the same | {second:.0} |");
    for (v, t) in variants.iter().zip(&mut times) {
        t.sort_by(f64::total_cmp);
        println!("| {} | {:.0} |", v.name, t[t.len() / 2]);
    }
}

fn ms(since: web_time::Instant) -> f64 {
    since.elapsed().as_secs_f64() * 1e3
}

//! Drawing again costs no memory: the process's RSS after warming up stays put however many
//! frames are drawn. One test in its own binary, so that no other test's memory is counted.
//!
//! Found on lavapipe (Mesa 22.3): a vertex stage with the light loop behind a branch on a
//! uniform (Gouraud's, in every mode's pipeline) grew the process by about 190 KB per draw,
//! frame after frame: 100 one-quad planes took 19 MB a frame, a 2048² capture in 16-pixel
//! tiles 9.9 GB. Gouraud has its own vertex entry point now.

#[path = "suite/common.rs"]
mod common;

use std::path::Path;

use glam::Vec3;
use lightbench::render::{Renderer, uniforms};
use lightbench::scene::{Object, Scene, Shading, ShapeKind, Srgb, Surface};

fn rss_kb() -> u64 {
    std::fs::read_to_string("/proc/self/status")
        .ok()
        .and_then(|s| {
            s.lines()
                .find(|l| l.starts_with("VmRSS:"))
                .and_then(|l| l[6..].trim().trim_end_matches(" kB").trim().parse().ok())
        })
        .expect("the process's RSS in /proc/self/status")
}

#[test]
fn drawing_a_scene_again_and_again_grows_no_memory() {
    let gpu = common::gpu();
    let mut renderer = Renderer::new(&gpu.device, &gpu.queue);
    for shading in [Shading::Phong, Shading::Gouraud] {
        let mut scene = Scene {
            shading,
            ..Scene::default()
        };
        scene.objects = (0..100)
            .map(|i| {
                let mut plane = Object::new(
                    ShapeKind::Plane,
                    Vec3::new(i as f32 * 0.01, -1.0, 0.0),
                    Surface::Color(Srgb([128, 128, 128])),
                );
                plane.segments = [1, 1];
                plane
            })
            .collect();
        renderer.prepare(&scene, Path::new(".")).unwrap();
        let target = renderer
            .new_target(48, 48, 1, lightbench::render::Pixels::Display)
            .unwrap();
        let view = uniforms::View::whole(&scene, 48, 48);
        let mut draw = |frames: usize| {
            for _ in 0..frames {
                renderer.submit_render_view(&scene, &target, &view).unwrap();
            }
        };
        draw(40);
        let before = rss_kb();
        draw(60);
        let grown = rss_kb().saturating_sub(before);
        // Before the fix: about 1.1 GB for these 6,000 draws.
        assert!(
            grown < 32 * 1024,
            "{shading:?}: 60 frames of 100 objects grew the process by {grown} KB"
        );
    }
}

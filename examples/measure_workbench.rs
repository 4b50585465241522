//! Measures the workbench in egui_kittest's harness on the real wgpu adapter: the time from
//! building the app to its first drawn frame, and the time and memory (RSS) to turn on compare
//! mode with four panes. `cargo run --release --example measure_workbench`.

use web_time::Instant;

use egui_kittest::Harness;
use lightbench::app::{NativeDialogs, Options, Workbench};

fn rss_mb() -> f64 {
    let status = std::fs::read_to_string("/proc/self/status").unwrap_or_default();
    status
        .lines()
        .find_map(|l| l.strip_prefix("VmRSS:"))
        .and_then(|v| v.trim().trim_end_matches(" kB").trim().parse::<f64>().ok())
        .map_or(f64::NAN, |kb| kb / 1024.0)
}

fn main() {
    let started = Instant::now();
    let mut harness = Harness::builder()
        .with_size([1400.0, 900.0])
        .wgpu()
        .build_eframe(|cc| {
            Workbench::new(
                cc,
                Options {
                    scene: None,
                    dialogs: Box::new(NativeDialogs),
                    stats: false,
                    quality: None,
                    launched: web_time::Instant::now(),
                    meshes: Default::default(),
                    captures_dir: None,
                    shaders: None,
                },
            )
        });
    harness.run();
    harness.render().expect("renders");
    let first = started.elapsed();
    let before = rss_mb();
    let started = Instant::now();
    let compare = harness.state_mut().compare_mut();
    compare.on = true;
    compare.set_count(4);
    harness.run();
    harness.render().expect("renders");
    let compare = started.elapsed();
    let after = rss_mb();
    println!(
        "first frame: {:.0} ms; compare with 4 panes: {:.0} ms, RSS {before:.0} -> {after:.0} MB (+{:.0})",
        first.as_secs_f64() * 1e3,
        compare.as_secs_f64() * 1e3,
        after - before
    );
}

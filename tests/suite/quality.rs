//! The viewport quality governor (`app::quality`): the level each frame is drawn at.

use std::time::Duration;

use lightbench::app::quality::{Governor, LEVELS, Level, ViewportQuality};
use lightbench::scene::Scene;

/// A scene that differs each frame (its camera moves) at `frame`.
fn moved(frame: u32) -> Vec<Scene> {
    let mut scene = Scene::default();
    scene.camera.eye.x += frame as f32 * 0.01;
    vec![scene]
}

#[test]
fn slow_renders_step_down_fast_ones_up_and_stillness_is_full() {
    let mut governor = Governor::default();
    let dt = 0.02;
    // Still: full quality, nothing to wait for.
    assert_eq!(governor.frame(0.0, &moved(0), None), (Level::FULL, None));
    // Moving with renders of 30 ms on the GPU: MSAA 1, then 3/4, half, a third of a side.
    let mut levels = Vec::new();
    for f in 1..=15 {
        let (level, settle) = governor.frame(f as f64 * dt, &moved(f), Some(0.030));
        assert!(settle.is_some());
        levels.push(level);
    }
    assert_eq!(levels[0], LEVELS[1]);
    assert_eq!(*levels.last().unwrap(), LEVELS[4]);
    assert!(levels.contains(&LEVELS[2]) && levels.contains(&LEVELS[3]));
    // Renders of 1 ms: dearer again, but never full while moving.
    for f in 16..=40 {
        governor.frame(f as f64 * dt, &moved(f), Some(0.001));
    }
    assert_eq!(governor.in_use, LEVELS[1]);
    // The same scene for the settle time: full.
    let t = 40.0 * dt;
    let (level, settle) = governor.frame(t + 0.1, &moved(40), Some(0.001));
    assert_eq!(level, LEVELS[1]);
    assert!(settle.unwrap() <= Duration::from_millis(51), "{settle:?}");
    assert_eq!(
        governor.frame(t + 0.16, &moved(40), None),
        (Level::FULL, None)
    );
    // "Always full": full while moving too.
    governor.setting = ViewportQuality::AlwaysFull;
    assert_eq!(
        governor.frame(t + 0.2, &moved(41), Some(0.03)),
        (Level::FULL, None)
    );
}

#[test]
fn a_level_scales_a_pane_and_says_what_it_is() {
    assert_eq!(LEVELS[3].size([1061, 850]), [531, 425]);
    assert_eq!(LEVELS[4].size([1061, 850]), [371, 298]);
    assert_eq!(LEVELS[0].size([1061, 850]), [1061, 850]);
    assert_eq!(LEVELS[0].label(), "full");
    assert_eq!(LEVELS[1].label(), "MSAA 1");
    assert_eq!(LEVELS[2].label(), "MSAA 1, 75% size");
}

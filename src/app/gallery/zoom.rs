//! The large view's scale: what it says and where the wheel takes it. A scale is screen pixels
//! per capture pixel (1: 100%, one pixel of the capture on one of the screen).

/// Where a wheel notch stops, as an image viewer's zoom does: 10% to 3200%.
const STOPS: [f32; 16] = [
    0.1,
    0.25,
    1.0 / 3.0,
    0.5,
    2.0 / 3.0,
    1.0,
    1.5,
    2.0,
    3.0,
    4.0,
    6.0,
    8.0,
    12.0,
    16.0,
    24.0,
    32.0,
];

/// A stop nearer than this factor to the scale shown is passed over (from a fitted 64%, a notch
/// in goes to 100%, not to 67%).
const NEAR: f32 = 1.05;

/// The scale `notches` wheel notches (in: above 0) take the view to from `scale`, when the
/// capture fits the view at `fit`: from stop to stop, the fitted scale one of them; never
/// smaller than it fits (or 100%, for a capture smaller than the view) nor larger than 3200%
/// (or the fitted scale, for a tiny capture).
pub fn step(scale: f32, fit: f32, notches: i32) -> f32 {
    let least = fit.min(1.0);
    let most = fit.max(STOPS[STOPS.len() - 1]);
    // The fitted scale takes the place of a stop near it (so that it can be reached).
    let mut stops: Vec<f32> = STOPS
        .iter()
        .copied()
        .filter(|s| (least..=most).contains(s) && !(fit / NEAR..fit * NEAR).contains(s))
        .chain([fit])
        .collect();
    stops.sort_by(f32::total_cmp);
    let mut scale = scale.clamp(least, most);
    for _ in 0..notches.unsigned_abs() {
        scale = if notches > 0 {
            stops.iter().copied().find(|&s| s > scale * NEAR)
        } else {
            stops.iter().rev().copied().find(|&s| s < scale / NEAR)
        }
        .unwrap_or(if notches > 0 { most } else { least });
    }
    scale
}

/// The whole wheel notches in `wheel` points of scrolling (with what is left over kept there
/// for the next frame), a notch being `line` points: a mouse's notch is one, a touchpad's
/// stroke a few.
pub fn notches(wheel: &mut f32, line: f32) -> i32 {
    let whole = (*wheel / line).trunc();
    *wheel -= whole * line;
    whole as i32
}

/// What the view says of `scale`: "64%", and "(fit)" when the capture fits the view.
pub fn readout(scale: f32, fitted: bool) -> String {
    let percent = scale * 100.0;
    let said = if percent < 9.95 {
        format!("{percent:.1}%")
    } else {
        format!("{percent:.0}%")
    };
    if fitted {
        format!("{said} (fit)")
    } else {
        said
    }
}

/// The widest readout, for the room kept for it.
pub const WIDEST: &str = "3200% (fit)";

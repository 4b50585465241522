//! The lobe plot's curves and axis (`app::lobe`).

use egui::Color32;
use lightbench::app::lobe::{Curve, angle_range, angle_steps};
use lightbench::scene::Shading;

fn curve(n: f32, shading: Shading) -> Curve {
    Curve::new("A".into(), "A".into(), Color32::WHITE, n, shading)
}

/// On the common axis a Blinn-Phong highlight is twice as wide as Phong's at the same n
/// (its N·H angle is half the eye's angle from R), and says both angles.
#[test]
fn blinn_phong_is_plotted_against_the_angle_from_r() {
    let phong = curve(500.0, Shading::Phong);
    let blinn = curve(500.0, Shading::BlinnPhong);
    let nh = 0.5f32.powf(1.0 / 500.0).acos().to_degrees();
    assert!((phong.half_deg - nh).abs() < 0.01);
    assert!(
        (blinn.half_deg - 2.0 * nh).abs() < 0.02,
        "{}",
        blinn.half_deg
    );
    assert_eq!(
        blinn.summary(),
        format!(
            "A: half intensity at {:.1}° (N·H {:.1}°)",
            blinn.half_deg,
            blinn.half_deg / 2.0
        )
    );
    assert!(phong.summary().ends_with("(R·V)"));
}

#[test]
fn the_fitted_axis_spans_three_times_the_widest_highlight() {
    let curves = [
        curve(500.0, Shading::Phong),
        curve(500.0, Shading::BlinnPhong),
    ];
    assert_eq!(angle_range(&curves, false), 90.0);
    let fitted = angle_range(&curves, true);
    assert!((fitted - 3.0 * curves[1].half_deg).abs() < 1e-4, "{fitted}");
    assert_eq!(angle_steps(fitted), [1.0, 5.0, 10.0]);
    // Broad highlights keep 0 to 90; no highlight keeps 0 to 90.
    assert_eq!(angle_range(&[curve(1.0, Shading::Phong)], true), 90.0);
    assert_eq!(angle_range(&[curve(20.0, Shading::Unlit)], true), 90.0);
}

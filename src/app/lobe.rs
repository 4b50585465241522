//! The specular lobe plot: the specular term against the eye's angle from the mirror
//! direction R, 0 to 90°, the same axis for every mode (Blinn-Phong's N·H is cos of half that
//! angle), one curve per pane in the pane's colour (or one for the scene), each half-intensity
//! angle marked and printed, and the angle at the pixel under the pointer marked too.

use egui::{Color32, Ui};
use egui_plot::{Legend, Line, LineStyle, MarkerShape, Plot, Points, VLine};

use crate::compare::{self, Compare};
use crate::scene::{Scene, Shading, SpecularTerm};
use crate::shading;

/// One curve: whose it is and what it plots.
#[derive(Clone, Debug, PartialEq)]
pub struct Curve {
    /// The legend's short name: the pane's letter.
    pub key: String,
    /// The pane's full label.
    pub name: String,
    pub colour: Color32,
    pub exponent: f32,
    pub shading: Shading,
    /// Where the lobe falls to half, in degrees: found once, marked and printed.
    pub half_deg: f32,
}

impl Curve {
    pub fn new(
        key: String,
        name: String,
        colour: Color32,
        exponent: f32,
        shading: Shading,
    ) -> Curve {
        let blinn = shading.specular() == SpecularTerm::NormalHalf;
        Curve {
            key,
            name,
            colour,
            exponent,
            shading,
            half_deg: shading::half_intensity_angle(exponent, blinn),
        }
    }

    /// Blinn-Phong measures N to H; every other lit mode uses Phong's R to V.
    pub fn blinn(&self) -> bool {
        self.shading.specular() == SpecularTerm::NormalHalf
    }

    /// Whether the mode shows a specular highlight at all.
    pub fn has_highlight(&self) -> bool {
        self.shading.specular() != SpecularTerm::None
    }

    /// The printed line: "A  Phong  n 10: half intensity at 21.1° (R·V)", and for Blinn-Phong
    /// the N·H angle as well: "B  Blinn-Phong  n 10: half intensity at 42.2° (N·H 21.1°)".
    pub fn summary(&self) -> String {
        if !self.has_highlight() {
            return format!("{}: no highlight in this mode", self.name);
        }
        if self.blinn() {
            format!(
                "{}: half intensity at {:.1}° (N·H {:.1}°)",
                self.name,
                self.half_deg,
                self.half_deg / 2.0
            )
        } else {
            format!(
                "{}: half intensity at {:.1}° (R·V)",
                self.name, self.half_deg
            )
        }
    }
}

/// The curves to plot: one per pane when comparing (its exponent, from its scene as
/// `pane_scene` makes it: the window's, made once a change), else the shininess of `object`
/// (the selected one, or the first).
pub fn curves(
    scene: &Scene,
    compare: &Compare,
    object: Option<usize>,
    pane_scene: impl Fn(usize) -> Scene,
) -> Vec<Curve> {
    if compare.on {
        compare
            .panes
            .iter()
            .enumerate()
            .map(|(i, pane)| {
                let [r, g, b] = compare::COLOURS[i];
                // The exponent and the mode the pane's scene has (its own, or the scene's).
                let shown = pane_scene(i);
                let compared = compare.object.unwrap_or(0);
                let n = shown
                    .objects
                    .get(compared)
                    .map_or(crate::scene::DEFAULT_SHININESS, |o| o.material.shininess);
                Curve::new(
                    compare::NAMES[i].to_string(),
                    pane.label(i),
                    Color32::from_rgb(r, g, b),
                    n,
                    shown.shading,
                )
            })
            .collect()
    } else {
        let index = object.filter(|&i| i < scene.objects.len()).unwrap_or(0);
        let Some(object) = scene.objects.get(index) else {
            return Vec::new();
        };
        let n = object.material.shininess;
        // Which object's n, when they differ.
        let of = if scene.objects.iter().all(|o| o.material.shininess == n) {
            String::new()
        } else {
            format!(" ({} {})", object.shape.kind().label(), index + 1)
        };
        vec![Curve::new(
            format!("n {n}"),
            format!("{}  n {n}{of}", scene.shading.label()),
            Color32::from_rgb(255, 220, 80),
            n,
            scene.shading,
        )]
    }
}

/// The plot and, under it, each curve's half-intensity angle and the hovered pixel's angle.
/// What the pointer is on, for the plot: the curve (pane), the eye's angle from R there, the
/// angle from N to H (Blinn-Phong) and the shininess of the object there.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Pointed {
    pub curve: usize,
    pub from_mirror_deg: f32,
    pub half_vector_deg: Option<f32>,
    pub shininess: f32,
}

/// The angle axis's extent, in degrees: 0 to 90, or with `fit` three times the widest
/// half-intensity angle (at least 3°), so that a sharp highlight (n 500: 3°) is a curve, not a
/// spike at 0.
pub fn angle_range(curves: &[Curve], fit: bool) -> f32 {
    let widest = curves
        .iter()
        .filter(|c| c.has_highlight())
        .map(|c| c.half_deg)
        .fold(0.0, f32::max);
    if fit && widest > 0.0 {
        (3.0 * widest).clamp(3.0, 90.0)
    } else {
        90.0
    }
}

/// How far past its range the angle axis runs, so that the label at its end is drawn.
const AXIS_MARGIN: f64 = 1.03;

/// Grid steps that label useful angles over 0..`range`.
pub fn angle_steps(range: f32) -> [f64; 3] {
    match range {
        r if r <= 6.0 => [0.25, 1.0, 5.0],
        r if r <= 20.0 => [1.0, 5.0, 10.0],
        r if r <= 45.0 => [1.0, 5.0, 15.0],
        // Labelled every 30°: 0, 30, 60 and 90 (the axis runs a little past 90 so that its
        // last label shows).
        _ => [5.0, 15.0, 30.0],
    }
}

/// The plot, `fit` (a checkbox above it) narrowing its angle axis to the highlights.
pub fn lobe_ui(ui: &mut Ui, curves: &[Curve], hover: Option<Pointed>, fit: &mut bool) {
    ui.checkbox(fit, "Fit the angle axis to the highlights")
        .on_hover_text(
            "Angles from 0 to three times the widest half-intensity angle, instead of 0 to 90°",
        );
    let range = angle_range(curves, *fit);
    let steps = angle_steps(range);
    Plot::new("specular lobe")
        .height(170.0)
        .legend(Legend::default())
        .default_x_bounds(0.0, 90.0)
        .default_y_bounds(0.0, 1.05)
        .allow_zoom(false)
        .allow_drag(false)
        .allow_scroll(false)
        .allow_boxed_zoom(false)
        .allow_double_click_reset(false)
        .x_grid_spacer(egui_plot::uniform_grid_spacer(move |_| steps))
        .x_axis_label("degrees from the mirror direction R")
        .y_axis_label("specular / Ls")
        .show(ui, |plot| {
            plot.set_plot_bounds_x(0.0..=range as f64 * AXIS_MARGIN);
            plot.set_plot_bounds_y(0.0..=1.05);
            // Each curve's half-intensity marker its own shape: two panes' markers at nearly the
            // same angle (n 400 and 1000 on the whole axis) stay told apart.
            let shapes = [
                MarkerShape::Diamond,
                MarkerShape::Circle,
                MarkerShape::Square,
                MarkerShape::Up,
            ];
            for (i, curve) in curves.iter().enumerate().filter(|(_, c)| c.has_highlight()) {
                let points: Vec<[f64; 2]> = (0..=360)
                    .map(|k| {
                        let angle = k as f32 * range / 360.0;
                        let y = shading::specular_lobe(curve.exponent, curve.blinn(), angle);
                        [angle as f64, y as f64]
                    })
                    .collect();
                plot.line(Line::new(&curve.key, points).color(curve.colour).width(2.0));
                plot.points(
                    Points::new(&curve.key, vec![[curve.half_deg as f64, 0.5]])
                        .shape(shapes[i % shapes.len()])
                        .radius(4.0)
                        .color(curve.colour),
                );
            }
            if let Some(p) = hover
                && let Some(curve) = curves.get(p.curve)
                && p.from_mirror_deg <= range
            {
                let angle = p.from_mirror_deg;
                // No name: the legend lists the panes only.
                plot.vline(
                    VLine::new("", angle as f64)
                        .color(curve.colour)
                        .style(LineStyle::dashed_dense()),
                );
            }
        });
    for curve in curves {
        ui.colored_label(curve.colour, curve.summary());
    }
    // Two lines kept for the pointer's readout whether or not the pointer is on a surface,
    // so nothing below moves when it comes and goes.
    let line = ui.text_style_height(&egui::TextStyle::Body) + ui.spacing().item_spacing.y;
    ui.allocate_ui(egui::vec2(ui.available_width(), 2.0 * line), |ui| {
        ui.set_min_height(2.0 * line);
        match hover.and_then(|p| Some((curves.get(p.curve)?, p))) {
            Some((curve, p)) if curve.has_highlight() => {
                let angle = p.from_mirror_deg;
                // The pixel's own cosine, raised to its object's n: off the plane of incidence
                // N·H is not cos of half the angle from R.
                let (y, half) = match p.half_vector_deg.filter(|_| curve.blinn()) {
                    Some(nh) => (
                        nh.to_radians().cos().max(0.0).powf(p.shininess),
                        format!(" (N·H {nh:.1}°)"),
                    ),
                    None => (
                        shading::specular_lobe(p.shininess, false, angle),
                        String::new(),
                    ),
                };
                let text = if y < 0.005 {
                    format!(
                        "Pointer ({}): {angle:.0}° from the mirror direction{half}: no highlight there",
                        curve.key
                    )
                } else {
                    format!(
                        "Pointer ({}): {angle:.1}° from the mirror direction{half}, {y:.2} of the peak",
                        curve.key
                    )
                };
                ui.colored_label(curve.colour, text);
            }
            _ => {
                ui.weak("Point at a lit surface to mark its angle on the plot");
            }
        }
    });
}

//! The specular lobe plot: the specular term against the eye's angle from the mirror
//! direction (R to V for Phong, N to H for Blinn-Phong), 0 to 90°, one curve per pane in the
//! pane's colour (or one for the scene), each half-intensity angle marked and printed, and the
//! angle at the pixel under the pointer marked too.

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
    fn new(key: String, name: String, colour: Color32, exponent: f32, shading: Shading) -> Curve {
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

    /// The printed line: "A  Phong  n 10: half intensity at 21.0° (R·V)".
    pub fn summary(&self) -> String {
        if !self.has_highlight() {
            return format!("{}: no highlight in this mode", self.name);
        }
        format!(
            "{}: half intensity at {:.1}° ({})",
            self.name,
            self.half_deg,
            if self.blinn() { "N·H" } else { "R·V" }
        )
    }
}

/// The curves to plot: one per pane when comparing (its exponent), else the shininess of
/// `object` (the selected one, or the first).
pub fn curves(scene: &Scene, compare: &Compare, object: Option<usize>) -> Vec<Curve> {
    if compare.on {
        compare
            .panes
            .iter()
            .enumerate()
            .map(|(i, pane)| {
                let [r, g, b] = compare::COLOURS[i];
                Curve::new(
                    compare::NAMES[i].to_string(),
                    pane.label(i),
                    Color32::from_rgb(r, g, b),
                    pane.exponent,
                    pane.shading,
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
/// `hover`: the curve (pane) under the pointer, its angle in degrees and the shininess of the
/// object there.
pub fn lobe_ui(ui: &mut Ui, curves: &[Curve], hover: Option<(usize, f32, f32)>) {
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
        .x_grid_spacer(egui_plot::uniform_grid_spacer(|_| [5.0, 15.0, 45.0]))
        .x_axis_label("degrees from the mirror direction")
        .y_axis_label("specular / Ls")
        .show(ui, |plot| {
            for curve in curves.iter().filter(|c| c.has_highlight()) {
                let points: Vec<[f64; 2]> = (0..=360)
                    .map(|k| {
                        let angle = k as f32 * 0.25;
                        let y = shading::specular_lobe(curve.exponent, curve.blinn(), angle);
                        [angle as f64, y as f64]
                    })
                    .collect();
                plot.line(Line::new(&curve.key, points).color(curve.colour).width(2.0));
                plot.points(
                    Points::new(&curve.key, vec![[curve.half_deg as f64, 0.5]])
                        .shape(MarkerShape::Diamond)
                        .radius(4.0)
                        .color(curve.colour),
                );
            }
            if let Some((i, angle, _)) = hover
                && let Some(curve) = curves.get(i)
                && angle <= 90.0
            {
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
        match hover.and_then(|(i, angle, n)| Some((curves.get(i)?, angle, n))) {
            Some((curve, angle, _)) if curve.has_highlight() && angle > 90.0 => {
                ui.colored_label(
                    curve.colour,
                    format!(
                        "Pointer ({}): {angle:.0}° from the mirror direction: no highlight there",
                        curve.key
                    ),
                );
            }
            Some((curve, angle, n)) if curve.has_highlight() => {
                let y = shading::specular_lobe(n, curve.blinn(), angle);
                ui.colored_label(
                    curve.colour,
                    format!(
                        "Pointer ({}): {angle:.1}° from the mirror direction, {y:.2} of the peak",
                        curve.key
                    ),
                );
            }
            _ => {
                ui.weak("Point at a lit surface to mark its angle on the plot");
            }
        }
    });
}

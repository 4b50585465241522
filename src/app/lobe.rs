//! The specular lobe plot, one curve per pane in the pane's colour (or one for the scene), in
//! two views. Width: each highlight as a share of its peak against the eye's angle from the
//! mirror direction R, 0 to 90°, the same axis for every mode (the N·H models' N·H is cos of
//! half that angle), each half-intensity angle marked and printed. At incidence: the specular
//! term itself over the outgoing angle in the plane of incidence, for light at an angle
//! dragged on the plot (or the pointer's pixel's own). The pixel under the pointer is marked
//! in both.

use egui::{Color32, Ui};
use egui_plot::{Legend, Line, LineStyle, MarkerShape, Plot, Points, VLine};
use glam::Vec3;

use crate::brdf::Lobe;
use crate::compare::{self, Compare};
use crate::scene::{Material, Scene, Shading, alpha_from_shininess};
use crate::shading;

/// Which plot the panel draws.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum LobeView {
    /// The highlight's shape as a share of its peak, against the eye's angle from R with the
    /// light straight above: the widths compare.
    #[default]
    FromMirror,
    /// The specular term itself over the outgoing angle in the plane of incidence, for light
    /// arriving at an incidence angle: how much each model sends where.
    AtIncidence,
}

/// The plot's view, the physical view's incidence angle and its logarithmic scale.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LobeSettings {
    pub view: LobeView,
    /// Degrees from the normal, 0 to 89.
    pub incidence_deg: f32,
    pub log: bool,
}

impl Default for LobeSettings {
    fn default() -> Self {
        LobeSettings {
            view: LobeView::default(),
            incidence_deg: 45.0,
            log: false,
        }
    }
}

/// The incidence the physical view can be set to (at 90° the light grazes: nothing).
pub const MAX_INCIDENCE_DEG: f32 = 89.0;

/// One curve: whose it is and what it plots.
#[derive(Clone, Debug, PartialEq)]
pub struct Curve {
    /// The legend's short name: the pane's letter.
    pub key: String,
    /// The pane's full label.
    pub name: String,
    pub colour: Color32,
    pub exponent: f32,
    /// GGX's α (the roughness, or from n).
    pub alpha: f32,
    /// Ks, which colours the physical view's term (GGX's Fresnel starts from it).
    pub ks: Vec3,
    pub shading: Shading,
    /// Where the lobe falls to half, in degrees: found once, marked and printed.
    pub half_deg: f32,
}

impl Curve {
    /// A curve of exponent `exponent` in `shading`, Ks = 1 and α from n.
    pub fn new(
        key: String,
        name: String,
        colour: Color32,
        exponent: f32,
        shading: Shading,
    ) -> Curve {
        let alpha = alpha_from_shininess(exponent);
        Curve::made(key, name, colour, exponent, alpha, Vec3::ONE, shading)
    }

    /// The curve of `material` (its n, α and Ks) in `shading`.
    pub fn of(
        key: String,
        name: String,
        colour: Color32,
        material: &Material,
        shading: Shading,
    ) -> Curve {
        let (n, alpha, ks) = (material.shininess, material.alpha(), material.specular);
        Curve::made(key, name, colour, n, alpha, ks, shading)
    }

    /// The curve, its half-intensity angle found once.
    fn made(
        key: String,
        name: String,
        colour: Color32,
        exponent: f32,
        alpha: f32,
        ks: Vec3,
        shading: Shading,
    ) -> Curve {
        let mut curve = Curve {
            key,
            name,
            colour,
            exponent,
            alpha,
            ks,
            shading,
            half_deg: 0.0,
        };
        curve.half_deg = curve
            .lobe()
            .map_or(0.0, |l| shading::half_intensity_angle(&l));
        curve
    }

    /// Its highlight; None where the mode shows none.
    pub fn lobe(&self) -> Option<Lobe> {
        Some(Lobe {
            model: self.shading.specular()?,
            shininess: self.exponent,
            alpha: self.alpha,
        })
    }

    /// Whether it is measured from N to H; the others use Phong's R to V.
    pub fn blinn(&self) -> bool {
        self.lobe().is_some_and(|l| l.model.half_vector())
    }

    /// Whether the mode shows a specular highlight at all.
    pub fn has_highlight(&self) -> bool {
        self.lobe().is_some()
    }

    /// The specular term (light of value 1, the mean of its three channels) at `incidence_deg`,
    /// seen at `outgoing_deg`.
    pub fn at_incidence(&self, incidence_deg: f32, outgoing_deg: f32) -> f32 {
        self.lobe().map_or(0.0, |l| {
            shading::lobe_at_incidence(&l, self.ks, incidence_deg, outgoing_deg)
                .dot(Vec3::splat(1.0 / 3.0))
        })
    }

    /// The printed line: "A  Phong  n 10: half intensity at 21.1° (R·V)", and for the N·H
    /// models the N·H angle as well: "B  Blinn-Phong  n 10: half intensity at 42.2° (N·H 21.1°)".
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

    /// The term at `incidence_deg` over the outgoing angle, −90 to 90° every half degree, as
    /// (angle, term): the physical view's line, its peak and its axis, sampled once a frame.
    pub fn sampled(&self, incidence_deg: f32) -> Vec<[f32; 2]> {
        (0..=360)
            .map(|k| {
                let angle = -90.0 + k as f32 * 0.5;
                [angle, self.at_incidence(incidence_deg, angle)]
            })
            .collect()
    }

    /// The physical view's line: where the term peaks at this incidence (on whole degrees of
    /// `sampled`) and how high.
    pub fn peak_summary(&self, incidence_deg: f32, sampled: &[[f32; 2]]) -> String {
        if !self.has_highlight() {
            return format!("{}: no highlight in this mode", self.name);
        }
        let [at, peak] =
            whole_degrees(sampled).fold(
                [0.0, f32::MIN],
                |best, x| {
                    if x[1] > best[1] { x } else { best }
                },
            );
        format!(
            "{}: peak {} at {at:.0}° (mirror {incidence_deg:.0}°)",
            self.name,
            number(peak)
        )
    }
}

/// The samples at whole degrees (every other one).
fn whole_degrees(sampled: &[[f32; 2]]) -> impl Iterator<Item = [f32; 2]> + '_ {
    sampled.iter().step_by(2).copied()
}

/// 1, 2 or 5 times a power of ten, at least `x`: a step for an axis's marks.
fn nice_step(x: f64) -> f64 {
    let power = 10f64.powf(x.max(1e-9).log10().floor());
    [1.0, 2.0, 5.0, 10.0]
        .into_iter()
        .map(|m| m * power)
        .find(|&s| s >= x)
        .unwrap_or(10.0 * power)
}

/// A term's value as the plot's readout prints it: 0.123, 12.3, 1234.
fn number(v: f32) -> String {
    match v {
        v if v >= 100.0 => format!("{v:.0}"),
        v if v >= 10.0 => format!("{v:.1}"),
        v => format!("{v:.3}"),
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
                let material = shown
                    .objects
                    .get(compared)
                    .map_or_else(Material::default, |o| o.material.clone());
                Curve::of(
                    compare::NAMES[i].to_string(),
                    pane.label(i),
                    Color32::from_rgb(r, g, b),
                    &material,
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
        vec![Curve::of(
            format!("n {}", compare::trim_number(n)),
            format!(
                "{}  n {}{of}",
                scene.shading.label(),
                compare::trim_number(n)
            ),
            Color32::from_rgb(255, 220, 80),
            &object.material,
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
    /// From N to L, and from N to V (positive on the mirror's side).
    pub incidence_deg: f32,
    pub outgoing_deg: f32,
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

/// The plot with its view's choice above it: the highlight's shape against the angle from R
/// (`fit` narrowing that axis to the highlights), or the term over the outgoing angle at an
/// incidence (dragged on the plot, or the pointer's pixel's own).
pub fn lobe_ui(
    ui: &mut Ui,
    curves: &[Curve],
    hover: Option<Pointed>,
    fit: &mut bool,
    settings: &mut LobeSettings,
) {
    ui.horizontal(|ui| {
        ui.selectable_value(&mut settings.view, LobeView::FromMirror, "Width")
            .on_hover_text(
                "Each highlight as a share of its peak, against the eye's angle from the mirror direction R, the light straight above",
            );
        ui.selectable_value(&mut settings.view, LobeView::AtIncidence, "At incidence")
            .on_hover_text(
                "The specular term itself (light of value 1, the material's Ks) over the outgoing angle in the plane of incidence",
            );
    });
    match settings.view {
        LobeView::FromMirror => from_mirror_ui(ui, curves, hover, fit),
        LobeView::AtIncidence => at_incidence_ui(ui, curves, hover, settings),
    }
}

/// Each curve's half-intensity marker its own shape: two panes' markers at nearly the same
/// angle (n 400 and 1000 on the whole axis) stay told apart.
const SHAPES: [MarkerShape; 4] = [
    MarkerShape::Diamond,
    MarkerShape::Circle,
    MarkerShape::Square,
    MarkerShape::Up,
];

/// The physical view: the term over −90..90° (positive: the mirror's side of N), the incidence
/// marked where the light is and draggable, a logarithmic scale on request.
fn at_incidence_ui(ui: &mut Ui, curves: &[Curve], hover: Option<Pointed>, s: &mut LobeSettings) {
    // Over the scene, the pointer's pixel's own incidence.
    let pointed = hover.filter(|p| curves.get(p.curve).is_some_and(Curve::has_highlight));
    let incidence = pointed.map_or(s.incidence_deg, |p| p.incidence_deg.min(MAX_INCIDENCE_DEG));
    ui.horizontal(|ui| {
        let label = ui.label("Incidence θi");
        ui.add_enabled(
            pointed.is_none(),
            egui::Slider::new(&mut s.incidence_deg, 0.0..=MAX_INCIDENCE_DEG)
                .suffix("°")
                .fixed_decimals(0),
        )
        .labelled_by(label.id)
        .on_hover_text("The light's angle from the normal; drag on the plot to set it too")
        .on_disabled_hover_text("The pointer's pixel's own incidence while it is over the scene");
        ui.checkbox(&mut s.log, "Log scale").on_hover_text(
            "The term on a logarithmic axis: a sharp highlight's foot and a broad one's both show",
        );
    });
    let floor = 1e-3f64;
    let scale = |y: f32| -> f64 {
        if s.log {
            (y as f64).max(floor).log10()
        } else {
            y as f64
        }
    };
    // Each curve sampled once: its line, its peak and the axis's top come from these.
    let sampled: Vec<Vec<[f32; 2]>> = curves
        .iter()
        .map(|c| {
            if c.has_highlight() {
                c.sampled(incidence)
            } else {
                Vec::new()
            }
        })
        .collect();
    let top = sampled
        .iter()
        .flat_map(|points| whole_degrees(points).map(|p| p[1]))
        .fold(0.0, f32::max)
        .max(1e-3);
    let (y_min, y_max) = if s.log {
        (
            floor.log10(),
            (top as f64).log10().max(floor.log10() + 1.0) + 0.1,
        )
    } else {
        (0.0, top as f64 * 1.05)
    };
    let log = s.log;
    let mut plot = Plot::new("specular lobe at incidence")
        .height(170.0)
        .legend(Legend::default())
        .default_x_bounds(-90.0, 90.0)
        .default_y_bounds(y_min, y_max)
        .allow_zoom(false)
        .allow_drag(false)
        .allow_scroll(false)
        .allow_boxed_zoom(false)
        .allow_double_click_reset(false)
        .x_grid_spacer(egui_plot::uniform_grid_spacer(|_| [5.0, 15.0, 45.0]));
    if log {
        // The axis holds log10 of the term: its marks are powers of ten.
        plot = plot
            .y_grid_spacer(egui_plot::uniform_grid_spacer(|_| [1.0, 1.0, 1.0]))
            .y_axis_formatter(|mark, _| format!("1e{:.0}", mark.value));
    } else {
        // Four or five labelled marks whatever the peak (the default's powers of ten label
        // only 0 under a peak of 8).
        let step = nice_step(y_max / 5.0);
        plot = plot.y_grid_spacer(egui_plot::uniform_grid_spacer(move |_| {
            [step / 5.0, step, step * 5.0]
        }));
    }
    let response = plot
        .x_axis_label("outgoing angle from N (°; + the mirror's side)")
        .y_axis_label(if log {
            "specular / Ls (log)"
        } else {
            "specular / Ls"
        })
        .show(ui, |plot| {
            plot.set_plot_bounds_x(-90.0 * AXIS_MARGIN..=90.0 * AXIS_MARGIN);
            plot.set_plot_bounds_y(y_min..=y_max);
            for (curve, points) in curves.iter().zip(&sampled) {
                if !curve.has_highlight() {
                    continue;
                }
                let points: Vec<[f64; 2]> =
                    points.iter().map(|&[a, y]| [a as f64, scale(y)]).collect();
                plot.line(Line::new(&curve.key, points).color(curve.colour).width(2.0));
            }
            // The light's side and the mirror direction.
            plot.vline(
                VLine::new("", -incidence as f64)
                    .color(Color32::from_gray(200))
                    .width(2.0),
            );
            plot.vline(
                VLine::new("", incidence as f64)
                    .color(Color32::from_gray(140))
                    .style(LineStyle::dotted_dense()),
            );
            if let Some(p) = pointed {
                plot.vline(
                    VLine::new("", p.outgoing_deg as f64)
                        .color(curves[p.curve].colour)
                        .style(LineStyle::dashed_dense()),
                );
            }
        })
        .response;
    // Dragging (or clicking) on the plot moves the light to the pointer's angle.
    if pointed.is_none()
        && (response.dragged() || response.clicked())
        && let Some(pos) = response.interact_pointer_pos()
    {
        let rect = response.rect;
        let x = (pos.x - rect.left()) / rect.width().max(1.0);
        let angle = (-1.0 + 2.0 * x) * 90.0 * AXIS_MARGIN as f32;
        s.incidence_deg = angle.abs().clamp(0.0, MAX_INCIDENCE_DEG).round();
    }
    for (curve, points) in curves.iter().zip(&sampled) {
        ui.colored_label(curve.colour, curve.peak_summary(incidence, points));
    }
    let line = ui.text_style_height(&egui::TextStyle::Body) + ui.spacing().item_spacing.y;
    ui.allocate_ui(egui::vec2(ui.available_width(), 2.0 * line), |ui| {
        ui.set_min_height(2.0 * line);
        match pointed {
            Some(p) => {
                let curve = &curves[p.curve];
                let y = curve.at_incidence(incidence, p.outgoing_deg);
                ui.colored_label(
                    curve.colour,
                    format!(
                        "Pointer ({}): light {:.0}° from N, eye {:+.0}°: specular / Ls {} (in the plane of incidence)",
                        curve.key,
                        p.incidence_deg,
                        p.outgoing_deg,
                        number(y)
                    ),
                );
            }
            None => {
                ui.weak("Drag on the plot to move the light; point at a lit surface to take its angles");
            }
        }
    });
}

/// The width view, `fit` (a checkbox above it) narrowing its angle axis to the highlights.
fn from_mirror_ui(ui: &mut Ui, curves: &[Curve], hover: Option<Pointed>, fit: &mut bool) {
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
        .y_axis_label("share of the peak")
        .show(ui, |plot| {
            plot.set_plot_bounds_x(0.0..=range as f64 * AXIS_MARGIN);
            plot.set_plot_bounds_y(0.0..=1.05);
            for (i, curve) in curves.iter().enumerate() {
                let Some(lobe) = curve.lobe() else { continue };
                let points: Vec<[f64; 2]> = (0..=360)
                    .map(|k| {
                        let angle = k as f32 * range / 360.0;
                        let y = shading::specular_lobe(&lobe, angle);
                        [angle as f64, y as f64]
                    })
                    .collect();
                plot.line(Line::new(&curve.key, points).color(curve.colour).width(2.0));
                plot.points(
                    Points::new(&curve.key, vec![[curve.half_deg as f64, 0.5]])
                        .shape(SHAPES[i % SHAPES.len()])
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
            Some((curve, p)) if let Some(lobe) = curve.lobe() => {
                let angle = p.from_mirror_deg;
                // The pixel's own angle, with its object's n: off the plane of incidence N·H is
                // not cos of half the angle from R, so the N·H models take N·H's own angle
                // (twice it on the common axis).
                let lobe = Lobe {
                    shininess: p.shininess,
                    ..lobe
                };
                let (y, half) = match p.half_vector_deg.filter(|_| curve.blinn()) {
                    Some(nh) => (
                        shading::specular_lobe(&lobe, 2.0 * nh),
                        format!(" (N·H {nh:.1}°)"),
                    ),
                    None => (shading::specular_lobe(&lobe, angle), String::new()),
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

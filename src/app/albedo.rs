//! The albedo plot and the energy audit: for the material shown, how much of the light
//! arriving at each incidence angle each specular model sends back out (ρ_s), with Lambert's
//! Kd·C beside it, against the line at 1 (a surface that reflects more than it receives).
//! Curves are integrated on the CPU (`brdf::albedo`) and cached per material and model.

use std::collections::HashMap;

use egui::{Color32, Ui};
use egui_plot::{HLine, Line, LineStyle, Plot};
use glam::Vec3;

use super::document::Document;
use crate::brdf::{self, Excess, Lobe};
use crate::scene::{ColorSpace, Material, SpecularModel, Surface};
use crate::shading;

/// ρ_s curves already integrated, by model and material (n, α, Ks as bits).
#[derive(Default)]
pub struct AlbedoCache {
    curves: HashMap<(SpecularModel, [u32; 5]), Vec<Option<Vec3>>>,
}

/// The cache holds at most this many curves (a slider's drag makes one a step); past it, it
/// starts again.
const MAX_CURVES: usize = 64;

impl AlbedoCache {
    /// ρ_s of `material` under `model` at [`brdf::plot_angles`].
    pub fn curve(&mut self, model: SpecularModel, material: &Material) -> &[Option<Vec3>] {
        let (n, alpha, ks) = (material.shininess, material.alpha(), material.specular);
        let key = (model, [n, alpha, ks.x, ks.y, ks.z].map(f32::to_bits));
        if !self.curves.contains_key(&key) && self.curves.len() >= MAX_CURVES {
            self.curves.clear();
        }
        self.curves.entry(key).or_insert_with(|| {
            let lobe = Lobe {
                model,
                shininess: n,
                alpha,
            };
            brdf::albedo_curve(&lobe, ks, &brdf::plot_angles())
        })
    }
}

/// Lambert's share, Kd·C, with C at its brightest: the colour, the checker's brighter cell, or
/// 1 for a texture (whose texels are not read here). The words say which.
pub fn diffuse_albedo(material: &Material, space: ColorSpace) -> (Vec3, &'static str) {
    let (c, of) = match &material.surface {
        Surface::Color(c) => (shading::color_to_working(*c, space), "C"),
        Surface::Checker(ch) => (
            shading::color_to_working(ch.color, space)
                .max(shading::color_to_working(ch.other, space)),
            "C (the brighter check)",
        ),
        Surface::Texture(_) => (Vec3::ONE, "C taken as 1 (a texture)"),
    };
    (material.diffuse * c, of)
}

const CHANNELS: [&str; 3] = ["red", "green", "blue"];

/// The models' colours on the plot, in [`SpecularModel::ALL`]'s order.
const COLOURS: [Color32; 5] = [
    Color32::from_rgb(255, 200, 80),
    Color32::from_rgb(120, 200, 255),
    Color32::from_rgb(255, 120, 90),
    Color32::from_rgb(150, 230, 120),
    Color32::from_rgb(230, 140, 255),
];

fn colour_of(model: SpecularModel) -> Color32 {
    let i = SpecularModel::ALL
        .iter()
        .position(|&m| m == model)
        .unwrap_or(0);
    COLOURS[i % COLOURS.len()]
}

/// The energy audit's line for `materials` (named) under `model`: a warning (true) where one of
/// them reflects more than 1 (Kd·C + ρ_s) at some angle, naming the one that reflects the
/// most, where and by how much; else how much they reflect at most. With the most reflected.
/// None for no material.
pub fn audit(
    cache: &mut AlbedoCache,
    model: SpecularModel,
    materials: &[(String, Material)],
    space: ColorSpace,
) -> Option<(bool, f32, String)> {
    let angles = brdf::plot_angles();
    let (name, worst) = materials
        .iter()
        .filter_map(|(name, material)| {
            let (kd_c, _) = diffuse_albedo(material, space);
            let excess = brdf::most_reflected(&angles, cache.curve(model, material), kd_c)?;
            Some((name, excess))
        })
        .max_by(|a, b| a.1.total.total_cmp(&b.1.total))?;
    let Excess {
        angle_deg,
        channel,
        total,
    } = worst;
    let who = if materials.len() > 1 {
        format!("{name} (the most)")
    } else {
        name.clone()
    };
    let at = if !model.falls_with_n_dot_l() && angle_deg >= 88.0 {
        format!("{angle_deg:.0}°, and without bound toward 90°")
    } else {
        format!("{angle_deg:.0}°")
    };
    Some(if total > 1.0 {
        (
            true,
            total,
            format!(
                "⚠ {who}, {}: reflects {total:.2} of the light arriving at {at} ({}), {:.0}% more than it receives",
                model.label(),
                CHANNELS[channel],
                (total - 1.0) * 100.0
            ),
        )
    } else {
        (
            false,
            total,
            format!(
                "{who}, {}: reflects at most {total:.2} of the light arriving ({}, at {at})",
                model.label(),
                CHANNELS[channel]
            ),
        )
    })
}

/// One pane's (or the scene's) model and the materials of the objects it shows.
pub struct Shown {
    /// "A: " in compare mode, else "".
    pub key: String,
    pub model: SpecularModel,
    /// Each with its object's name ("Sphere 2").
    pub materials: Vec<(String, Material)>,
}

/// What the energy audit and the albedo plot are of: per pane (its letter and a colon, or
/// nothing outside compare mode) the model it shades with and the objects' materials, each
/// with its name (the selected object's alone, or every object's); none for a mode without a
/// highlight.
pub fn audited(doc: &Document, selected: Option<usize>, viewport_px: [u32; 2]) -> Vec<Shown> {
    let of = |scene: &crate::scene::Scene, key: String| {
        let model = scene.shading.specular()?;
        let named = |(i, o): (usize, &crate::scene::Object)| {
            (
                format!("{} {}", o.shape.kind().label(), i + 1),
                o.material.clone(),
            )
        };
        let materials: Vec<(String, Material)> = match selected {
            Some(i) if i < scene.objects.len() => vec![named((i, &scene.objects[i]))],
            _ => scene.objects.iter().enumerate().map(named).collect(),
        };
        (!materials.is_empty()).then_some(Shown {
            key,
            model,
            materials,
        })
    };
    if doc.compare.on {
        (0..doc.compare.panes.len())
            .filter_map(|i| {
                let key = format!("{}: ", crate::compare::NAMES[i]);
                of(&doc.pane_scene(i, viewport_px), key)
            })
            .collect()
    } else {
        of(&doc.scene, String::new()).into_iter().collect()
    }
}

/// What the plot shows of each model.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum AlbedoShows {
    /// Kd·C + ρ_s: everything the surface sends back.
    #[default]
    Total,
    /// ρ_s alone: the highlight's share.
    Specular,
}

/// The plot: one curve per model for `material` (the highest channel at each angle), the
/// line at 1, the models in use drawn thicker; `shows` picks the total or ρ_s alone.
pub fn albedo_ui(
    ui: &mut Ui,
    cache: &mut AlbedoCache,
    material: &Material,
    of: &str,
    space: ColorSpace,
    in_use: &[SpecularModel],
    shows: &mut AlbedoShows,
) {
    let (kd_c, c_is) = diffuse_albedo(material, space);
    ui.horizontal(|ui| {
        ui.selectable_value(shows, AlbedoShows::Total, "Kd·C + ρs")
            .on_hover_text(format!(
                "Everything the surface sends back of the light arriving at each angle: Lambert's Kd·C ({c_is}) and the highlight's ρ_s"
            ));
        ui.selectable_value(shows, AlbedoShows::Specular, "ρs alone")
            .on_hover_text("The highlight's directional albedo: ∫ f_s cos θo dω over the hemisphere");
    });
    ui.weak(format!(
        "{of}: Kd·C {:.2} {:.2} {:.2}",
        kd_c.x, kd_c.y, kd_c.z
    ));
    let angles = brdf::plot_angles();
    let base = match shows {
        AlbedoShows::Total => kd_c,
        AlbedoShows::Specular => Vec3::ZERO,
    };
    let lines: Vec<(SpecularModel, Vec<[f64; 2]>)> = SpecularModel::ALL
        .iter()
        .map(|&model| {
            let curve = cache.curve(model, material);
            let points = angles
                .iter()
                .zip(curve)
                .filter_map(|(&a, rho)| Some([a as f64, (base + (*rho)?).max_element() as f64]))
                .collect();
            (model, points)
        })
        .collect();
    // Up to the bounded models' highest (the course's grow without bound), at least 1.2.
    let top = lines
        .iter()
        .filter(|(m, _)| m.falls_with_n_dot_l())
        .flat_map(|(_, p)| p.iter().map(|p| p[1]))
        .fold(1.2f64, f64::max)
        * 1.05;
    Plot::new("albedo plot")
        .height(170.0)
        .allow_zoom(false)
        .allow_drag(false)
        .allow_scroll(false)
        .allow_boxed_zoom(false)
        .allow_double_click_reset(false)
        .x_grid_spacer(egui_plot::uniform_grid_spacer(|_| [5.0, 15.0, 30.0]))
        .x_axis_label("incidence θi from N (°)")
        .y_axis_label(match shows {
            AlbedoShows::Total => "reflected / received",
            AlbedoShows::Specular => "ρs",
        })
        .show(ui, |plot| {
            plot.set_plot_bounds_x(0.0..=92.0);
            plot.set_plot_bounds_y(0.0..=top);
            plot.hline(
                HLine::new("", 1.0)
                    .color(Color32::from_gray(160))
                    .style(LineStyle::dashed_loose()),
            );
            for (model, points) in &lines {
                let width = if in_use.contains(model) { 3.0 } else { 1.5 };
                plot.line(
                    Line::new(model.label(), points.clone())
                        .color(colour_of(*model))
                        .width(width),
                );
            }
        });
    // The legend below the plot (over it, it hid the curves near 1), each with its values.
    for (model, points) in &lines {
        let (Some(first), Some(most)) = (
            points.first(),
            points.iter().copied().max_by(|a, b| a[1].total_cmp(&b[1])),
        ) else {
            continue;
        };
        let grows = if model.falls_with_n_dot_l() {
            ""
        } else {
            ", without bound toward 90°"
        };
        let text = format!(
            "{}{}: {:.2} at 0°, the most {:.2} at {:.0}°{grows}",
            if in_use.contains(model) {
                "(shown) "
            } else {
                ""
            },
            model.label(),
            first[1],
            most[1],
            most[0]
        );
        ui.colored_label(colour_of(*model), text);
    }
    ui.weak("The highest of R, G, B at each angle (thick: the models shown); above the dashed line at 1 a surface reflects more than it receives");
}

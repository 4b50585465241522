//! The controls the panels share: labelled fields, colours with their hex, numbers that keep
//! their value, the exponent's slider, reflectances and preset swatches.

use egui::{DragValue, Slider, SliderClamping, Ui};
use glam::Vec3;

use crate::scene::{Material, Preset, Srgb};

/// Hover text for the panels' controls, shown beside the panels (over the view), level with
/// the control: egui's own opens below it, over the next row's buttons (Remove's over
/// + Sphere). The text also describes the control for screen readers, as egui's does.
pub(super) trait Hint {
    fn hint(self, ui: &Ui, text: impl Into<egui::WidgetText>) -> Self;
}

impl Hint for egui::Response {
    fn hint(self, ui: &Ui, text: impl Into<egui::WidgetText>) -> Self {
        let text = text.into();
        describe(&self, text.text());
        let edge = ui.clip_rect().left() - 6.0;
        let beside = egui::Rect::from_x_y_ranges(edge..=edge, self.rect.y_range());
        let mut tooltip = egui::containers::Tooltip::for_enabled(&self);
        tooltip.popup = tooltip
            .popup
            .anchor(beside)
            .align(egui::RectAlign::LEFT_START)
            .align_alternatives(&[egui::RectAlign::LEFT_END, egui::RectAlign::BOTTOM_START]);
        tooltip.show(|ui| {
            ui.set_max_width(ui.spacing().tooltip_width);
            ui.label(text);
        });
        self
    }
}

/// The hover text as the control's description, and its name where it has none (a colour
/// swatch): what egui's hover text does for screen readers and tests.
fn describe(response: &egui::Response, text: &str) {
    if !response.ctx.has_accesskit_node(response.id) {
        return;
    }
    response.ctx.accesskit_node_builder(response.id, |node| {
        if node.description().is_none() {
            node.set_description(text);
        }
        if node.role() != egui::accesskit::Role::Label
            && node.labelled_by().is_empty()
            && node.label().is_none_or(str::is_empty)
        {
            node.set_label(text);
        }
    });
}

/// A control with a label before it, the label naming it for screen readers and tests.
pub(super) fn labelled(
    ui: &mut Ui,
    label: &str,
    hover: &str,
    add: impl FnOnce(&mut Ui) -> egui::Response,
) -> egui::Response {
    ui.horizontal(|ui| {
        let label = ui.label(label).hint(ui, hover);
        add(ui).labelled_by(label.id).hint(ui, hover)
    })
    .inner
}

pub(super) fn colour(ui: &mut Ui, label: &str, hover: &str, colour: &mut Srgb) -> egui::Response {
    ui.horizontal(|ui| {
        let name = ui.label(label).hint(ui, hover);
        let picker = egui::color_picker::color_edit_button_srgb(ui, &mut colour.0)
            .labelled_by(name.id)
            .hint(ui, hover);
        hex_field(ui, label, colour);
        picker
    })
    .inner
}

/// The colour as the scene file writes it, `#rrggbb` (or `#rrggbbaa` with alpha), to read or
/// type, the `#` optional: what is typed is taken once it is a colour, and shown as written
/// again when the field is left; while it is none, the field says what it takes.
pub(super) fn hex_field<C>(ui: &mut Ui, label: &str, colour: &mut C)
where
    C: std::str::FromStr + std::fmt::Display,
    C::Err: std::fmt::Display,
{
    let id = ui.make_persistent_id(("hex", label));
    let mut text = ui
        .data(|d| d.get_temp::<String>(id))
        .unwrap_or_else(|| colour.to_string());
    let form = if text.trim_start_matches('#').len() > 6 || colour.to_string().len() > 7 {
        "#rrggbbaa"
    } else {
        "#rrggbb"
    };
    let response = ui.add(
        egui::TextEdit::singleline(&mut text)
            .desired_width(if form.len() > 7 { 90.0 } else { 72.0 })
            .char_limit(12)
            .font(egui::TextStyle::Monospace),
    );
    let response = response.hint(ui, format!("{label} as {form} (the # may be left out)"));
    response.widget_info(|| {
        let mut info = egui::WidgetInfo::text_edit(true, text.clone(), text.clone(), form);
        info.label = Some(format!("{label} hex"));
        info
    });
    let parsed = text.trim().parse::<C>();
    let why_not = parsed.as_ref().err().map(ToString::to_string);
    if response.changed()
        && let Ok(typed) = parsed
    {
        *colour = typed;
    }
    if response.has_focus() {
        if let Some(why_not) = why_not {
            ui.colored_label(ui.visuals().error_fg_color, "not a colour")
                .hint(ui, why_not);
        }
        ui.data_mut(|d| d.insert_temp(id, text));
    } else {
        ui.data_mut(|d| d.remove::<String>(id));
    }
}

/// A number field shown with `decimals` decimals whatever its value (a dragged light's
/// position as a typed one). Leaving it with Tab or a click elsewhere, untyped, keeps the value
/// as it was: egui's field would round it to what it shows.
pub(super) fn number(
    ui: &mut Ui,
    value: &mut f32,
    decimals: usize,
    field: impl for<'b> FnOnce(&'b mut f32) -> DragValue<'b>,
) -> egui::Response {
    let before = *value;
    let response = ui.add(field(value).fixed_decimals(decimals));
    let scale = 10f32.powi(decimals as i32);
    if response.lost_focus() && *value != before && *value == (before * scale).round() / scale {
        *value = before;
    }
    response
}

/// A labelled row of one value: its slider, as wide as the row leaves beside the number, and its
/// number with `decimals`; both named by the label and hinting `hover`.
pub(super) fn slider_row(
    ui: &mut Ui,
    label: &str,
    hover: &str,
    value: &mut f32,
    decimals: usize,
    slider: impl for<'b> FnOnce(&'b mut f32) -> Slider<'b>,
    field: impl for<'b> FnOnce(&'b mut f32) -> DragValue<'b>,
) {
    ui.horizontal(|ui| {
        let name = ui.label(label).hint(ui, hover);
        ui.spacing_mut().slider_width = (ui.available_width() - 76.0).max(120.0);
        ui.add(slider(value).show_value(false))
            .labelled_by(name.id)
            .hint(ui, hover);
        number(ui, value, decimals, field)
            .labelled_by(name.id)
            .hint(ui, hover);
    });
}

pub(super) fn vec3(ui: &mut Ui, label: &str, hover: &str, v: &mut Vec3, speed: f64) {
    ui.horizontal(|ui| {
        ui.label(label).hint(ui, hover);
        for (axis, value) in ["x", "y", "z"]
            .into_iter()
            .zip([&mut v.x, &mut v.y, &mut v.z])
        {
            number(ui, value, 2, |v| {
                DragValue::new(v).speed(speed).prefix(format!("{axis} "))
            })
            .hint(ui, format!("{hover} ({axis})"));
        }
    });
}

/// The specular exponent: a logarithmic slider and a number, labelled `label`.
pub(super) fn exponent_row(ui: &mut Ui, label: &str, exponent: &mut f32) {
    ui.horizontal(|ui| {
        let label = ui.label(label).hint(ui, EXPONENT_HOVER);
        // As wide as the row leaves beside the number: 1 to 1024 is ten doublings.
        let width = (ui.available_width() - 76.0).max(120.0);
        exponent_controls(ui, width, exponent).labelled_by(label.id);
    });
}

const EXPONENT_HOVER: &str = "Shininess n, the specular exponent: higher = smaller, sharper \
                              highlight. Hold Shift while dragging for fine steps";

/// The exponent's logarithmic slider, `slider_width` wide, and its number; returns the
/// number's response, for the caller to name.
pub(super) fn exponent_controls(
    ui: &mut Ui,
    slider_width: f32,
    exponent: &mut f32,
) -> egui::Response {
    ui.spacing_mut().slider_width = slider_width;
    let before = *exponent;
    let slider = ui
        .add(
            Slider::new(exponent, 1.0..=1024.0)
                .logarithmic(true)
                .show_value(false)
                .clamping(SliderClamping::Never),
        )
        .hint(ui, EXPONENT_HOVER);
    // Shift: the drag moves n a tenth as far (in doublings) as the slider would, from
    // where it was (the slider itself would jump to the pointer, on the press too).
    let held = slider.is_pointer_button_down_on() || slider.drag_stopped();
    if held && ui.input(|i| i.modifiers.shift) {
        let doublings_per_point = 10.0 / ui.spacing().slider_width;
        let dx = slider.drag_delta().x;
        *exponent = before * 2f32.powf(dx * doublings_per_point / 10.0);
    }
    number(ui, exponent, 1, |e| {
        DragValue::new(e)
            .speed(0.5)
            .range(0.001..=f32::MAX)
            // Never wider than 6 characters: 10000 and up as 1.0e4.
            .custom_formatter(|n, _| {
                if n < 10_000.0 {
                    format!("{n:.1}")
                } else {
                    format!("{n:.1e}")
                }
            })
    })
    .hint(ui, format!("{EXPONENT_HOVER}; type any value above 0"))
}

/// kc, kl, kq on one row, kept from all reaching 0 (att needs a denominator above 0).
pub(super) fn attenuation_row(ui: &mut Ui, label: &str, attenuation: &mut [f32; 3]) {
    ui.horizontal(|ui| {
        let hover = "att = 1 / (kc + kl·d + kq·d·d), d the distance to the light: kc constant, kl linear, kq quadratic";
        ui.label(label).hint(ui, hover);
        for (name, k) in ["kc", "kl", "kq"].into_iter().zip(attenuation.iter_mut()) {
            number(ui, k, 3, |k| {
                DragValue::new(k)
                    .speed(0.005)
                    .range(0.0..=1000.0)
                    .prefix(format!("{name} "))
            })
            .hint(ui, hover);
        }
    });
    if attenuation.iter().sum::<f32>() <= 0.0 {
        attenuation[0] = 0.001;
    }
}

/// Ka, Kd or Ks: three numbers 0..1 and a swatch of the colour they make.
pub(super) fn reflectance_values(ui: &mut Ui, what: &str, k: &mut Vec3) {
    for (channel, value) in ["r", "g", "b"]
        .into_iter()
        .zip([&mut k.x, &mut k.y, &mut k.z])
    {
        number(ui, value, 3, |value| {
            DragValue::new(value)
                .speed(0.005)
                .range(0.0..=1.0)
                .prefix(format!("{channel} "))
        })
        .hint(ui, format!("{what} ({channel}), 0..1"));
    }
    let Srgb([r, g, b]) = Srgb::from_linear(k.to_array());
    let (rect, _) = ui.allocate_exact_size(egui::vec2(14.0, 14.0), egui::Sense::hover());
    ui.painter()
        .rect_filled(rect, 2.0, egui::Color32::from_rgb(r, g, b));
}

/// A preset's swatch: a small ball lit by a white light from the upper left, its colour from
/// the preset's Ka, Kd and Ks at a few points of the sphere (the CPU formula, C white).
pub(super) fn preset_swatch(ui: &mut Ui, preset: Preset) {
    let m = Material::preset(preset);
    let k = crate::shading::Reflectance::of(&m);
    let (rect, _) = ui.allocate_exact_size(egui::vec2(16.0, 16.0), egui::Sense::hover());
    let painter = ui.painter();
    let light = Vec3::new(-0.5, 0.6, 1.0).normalize();
    let colour_at = |n: Vec3| {
        let n_dot_l = n.dot(light).max(0.0);
        let cosine = crate::shading::mirror_cosine(n, light, Vec3::Z, false).max(0.0);
        let c = k.ambient * 0.4 + k.diffuse * n_dot_l + k.specular * cosine.powf(k.shininess);
        let Srgb([r, g, b]) = Srgb::from_linear(c.to_array());
        egui::Color32::from_rgb(r, g, b)
    };
    // Rings from the rim in: each ring's colour at its normal, facing the light's side.
    let centre = rect.center();
    for step in 0..6 {
        let radius = 7.5 * (1.0 - step as f32 / 6.0);
        let offset = (1.0 - radius / 7.5) * egui::vec2(-2.5, -2.5);
        let z = (1.0 - (radius / 7.5).powi(2)).max(0.0).sqrt();
        let n = (Vec3::new(-0.5, 0.6, 0.0) * (1.0 - z) + Vec3::Z * z.max(0.3)).normalize();
        painter.circle_filled(centre + offset, radius, colour_at(n));
    }
}

/// GGX's α on a logarithmic slider over [`crate::scene::ROUGHNESS_RANGE`], three decimals shown by a
/// formatter (a slider with fixed decimals rounds the value it holds, and would set a roughness
/// nobody asked for).
pub fn roughness_slider(alpha: &mut f32) -> egui::Slider<'_> {
    egui::Slider::new(alpha, crate::scene::ROUGHNESS_RANGE)
        .logarithmic(true)
        .custom_formatter(|v, _| format!("{v:.3}"))
}

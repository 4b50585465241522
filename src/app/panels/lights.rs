//! The Lights panel.

use egui::{Slider, Ui};
use glam::Vec3;

use super::widgets::{Hint, attenuation_row, colour, labelled, slider_row, vec3};
use crate::scene::{Light, LightKind, MAX_INTENSITY, Scene};

/// Lights: the list (on/off, select, remove), buttons to add each kind or duplicate the
/// selected one, and the selected light's fields. Returns where the add buttons' row starts
/// (the app keeps it under the pointer when a light is added).
pub fn lights_ui(ui: &mut Ui, scene: &mut Scene, selected: &mut usize) -> f32 {
    let mut remove = None;
    for (i, light) in scene.lights.iter_mut().enumerate() {
        ui.horizontal(|ui| {
            let title = light.title(i);
            ui.checkbox(&mut light.on, "")
                .hint(ui, format!("Turn {title} on or off"))
                .widget_info(|| {
                    egui::WidgetInfo::selected(
                        egui::Role::CheckBox,
                        true,
                        light.on,
                        format!("On: {title}"),
                    )
                });
            if ui
                .selectable_label(*selected == i, &title)
                .hint(ui, "Edit this light (or drag its marker in the view)")
                .clicked()
            {
                *selected = i;
            }
            if ui
                .small_button("Remove")
                .hint(ui, format!("Remove {title}"))
                .clicked()
            {
                remove = Some(i);
            }
        });
    }
    if let Some(i) = remove {
        scene.lights.remove(i);
        *selected = (*selected).min(scene.lights.len().saturating_sub(1));
    }
    let buttons_at = ui.cursor().top();
    let room = scene.lights.len() < crate::limits::MAX_LIGHTS;
    let full = format!("A scene has at most {} lights", crate::limits::MAX_LIGHTS);
    ui.horizontal_wrapped(|ui| {
        for &kind in LightKind::ALL {
            if ui
                .add_enabled(room, egui::Button::new(format!("+ {}", kind.label())))
                .hint(ui, format!("Add a {} light", kind.name()))
                .on_disabled_hover_text(&full)
                .clicked()
            {
                scene.lights.push(Light::new(kind));
                *selected = scene.lights.len() - 1;
            }
        }
        let can_duplicate = room && *selected < scene.lights.len();
        if ui
            .add_enabled(can_duplicate, egui::Button::new("Duplicate"))
            .hint(ui, "Add a copy of the selected light")
            .on_disabled_hover_text(&full)
            .clicked()
        {
            let mut copy = scene.lights[*selected].clone();
            if !copy.name.is_empty() {
                copy.name += " copy";
            }
            scene.lights.push(copy);
            *selected = scene.lights.len() - 1;
        }
    });
    if scene.lights.is_empty() {
        ui.weak("No lights: only the unlit and normals modes show anything");
        return buttons_at;
    }
    let index = (*selected).min(scene.lights.len() - 1);
    ui.separator();
    light_ui(ui, &mut scene.lights[index], index);
    buttons_at
}

/// One light's fields: what its kind takes.
fn light_ui(ui: &mut Ui, light: &mut Light, index: usize) {
    ui.horizontal(|ui| {
        let label = ui.label("Name");
        ui.add(
            egui::TextEdit::singleline(&mut light.name)
                .hint_text(format!("Light {}", index + 1))
                .desired_width(120.0)
                .char_limit(40),
        )
        .labelled_by(label.id);
        let label = ui.label("Kind");
        egui::ComboBox::from_id_salt("light kind")
            .selected_text(light.kind.label())
            .show_ui(ui, |ui| {
                for &kind in LightKind::ALL {
                    ui.selectable_value(&mut light.kind, kind, kind.label());
                }
            })
            .response
            .labelled_by(label.id);
    });
    for (label, hover, c) in [
        (
            "Ambient La",
            "La, the ambient light: lights every surface evenly, facing the light or not",
            &mut light.ambient,
        ),
        (
            "Diffuse Ld",
            "Ld, the diffuse light: brightest where the surface faces the light (N·L)",
            &mut light.diffuse,
        ),
        (
            "Specular Ls",
            "Ls, the specular light: the highlight where the light's reflection meets the eye (R·V)",
            &mut light.specular,
        ),
    ] {
        colour(ui, label, hover, c);
    }
    intensity_row(ui, "Intensity", &mut light.intensity);
    if light.kind.has_position() {
        vec3(
            ui,
            "Position",
            "Where the light is, in world space (or drag its marker in the view)",
            &mut light.position,
            0.05,
        );
    }
    if light.kind.has_direction() {
        direction_ui(ui, &mut light.direction);
    }
    if light.kind.has_cone() {
        let hover =
            "Full light within the inner angle of the spot's axis, fading to none at the outer";
        labelled(ui, "Inner°", hover, |ui| {
            ui.add(Slider::new(&mut light.inner_deg, 0.5..=89.0).suffix("°"))
        });
        let inner = light.inner_deg;
        labelled(ui, "Outer°", hover, |ui| {
            ui.add(Slider::new(&mut light.outer_deg, 1.0..=89.5).suffix("°"))
        });
        // The cone needs inner < outer: the other gives way.
        if light.outer_deg <= light.inner_deg {
            if light.inner_deg != inner {
                light.outer_deg = (light.inner_deg + 0.5).min(89.5);
            } else {
                light.inner_deg = (light.outer_deg - 0.5).max(0.25);
            }
        }
    }
    if light.kind.has_position() {
        attenuation_row(ui, "Attenuation", &mut light.attenuation);
    }
}

/// The light's intensity: a logarithmic slider (0, then 0.01 to 1000) and its number.
pub(super) fn intensity_row(ui: &mut Ui, label: &str, intensity: &mut f32) {
    let hover = "What La, Ld and Ls are multiplied by: above 1 the light is brighter than white \
                 (see Exposure and Tone mapping in the Shading panel); 0 turns it dark";
    slider_row(
        ui,
        label,
        hover,
        intensity,
        2,
        |i| {
            Slider::new(i, 0.0..=MAX_INTENSITY)
                .logarithmic(true)
                .smallest_positive(0.01)
        },
        |i| {
            egui::DragValue::new(i)
                .speed(0.01)
                .range(0.0..=MAX_INTENSITY)
        },
    );
}

/// Where a directional or spot light travels: x, y, z, or its azimuth and elevation.
fn direction_ui(ui: &mut Ui, direction: &mut Vec3) {
    vec3(
        ui,
        "Direction",
        "Where the light travels (L = −direction); or drag a directional light's arrow in the view",
        direction,
        0.01,
    );
    let d = direction.normalize_or(Vec3::NEG_Y);
    let mut azimuth = d.z.atan2(d.x).to_degrees();
    let mut elevation = d.y.clamp(-1.0, 1.0).asin().to_degrees();
    let hover = "The direction as angles: azimuth about the y axis, elevation above the horizon (negative: downwards)";
    let turned = labelled(ui, "Azimuth°", hover, |ui| {
        ui.add(Slider::new(&mut azimuth, -180.0..=180.0).suffix("°"))
    })
    .changed()
        | labelled(ui, "Elevation°", hover, |ui| {
            ui.add(Slider::new(&mut elevation, -90.0..=90.0).suffix("°"))
        })
        .changed();
    if turned {
        let (a, e) = (azimuth.to_radians(), elevation.to_radians());
        *direction = Vec3::new(e.cos() * a.cos(), e.sin(), e.cos() * a.sin());
    }
    if direction.length() < 1e-6 {
        *direction = Vec3::NEG_Y;
    }
}

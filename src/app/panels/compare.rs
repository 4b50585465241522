//! The Compare panel.

use egui::Ui;
use glam::Vec3;

use super::widgets::{
    Hint, attenuation_row, exponent_row, hex_field, preset_swatch, reflectance_values, vec3,
};
use crate::compare::{self, Arrangement, Compare};
use crate::scene::{Material, Preset, Scene, Shading, Srgb};

/// Compare mode: on or off, how many panes and how they sit, and each pane's exponent, mode
/// and any light value of its own, colour-keyed to the pane.
/// `selected`: the object selected in the view; turning compare mode on compares that one.
pub fn compare_ui(ui: &mut Ui, compare: &mut Compare, scene: &Scene, selected: Option<usize>) {
    if ui
        .checkbox(&mut compare.on, "Compare panes")
        .hint(ui,
            "Split the view into panes that share the scene, camera and lights, each with its own exponent, material and shading",
        )
        .changed()
        && compare.on
        && let Some(i) = selected
    {
        compare.object = Some(i);
    }
    if !compare.on {
        return;
    }
    let light = scene.lights.first().cloned().unwrap_or_default();
    let compared = compare.object.filter(|&i| i < scene.objects.len());
    let object_name = |i: usize| format!("{} {}", scene.objects[i].shape.kind().label(), i + 1);
    let base_material = compared.map_or(Material::default(), |i| scene.objects[i].material.clone());
    {
        ui.horizontal(|ui| {
            let hover = "The object whose material (exponent, preset, Ka, Kd, Ks) each pane sets; the others keep theirs";
            let label = ui.label("Panes set").hint(ui, hover);
            egui::ComboBox::from_id_salt("compared object")
                .selected_text(compared.map_or("every object".to_string(), object_name))
                .show_ui(ui, |ui| {
                    ui.selectable_value(&mut compare.object, None, "every object");
                    for i in 0..scene.objects.len() {
                        ui.selectable_value(&mut compare.object, Some(i), object_name(i));
                    }
                })
                .response
                .labelled_by(label.id)
                .hint(ui, hover);
        });
        ui.horizontal(|ui| {
            ui.label("Panes");
            let mut count = compare.panes.len();
            for n in 2..=compare::MAX_PANES {
                ui.radio_value(&mut count, n, n.to_string());
            }
            compare.set_count(count);
        });
        ui.horizontal(|ui| {
            ui.label("Arrangement");
            ui.radio_value(
                &mut compare.arrangement,
                Arrangement::SideBySide,
                "side by side",
            );
            ui.add_enabled_ui(compare.panes.len() > 2, |ui| {
                ui.radio_value(&mut compare.arrangement, Arrangement::Grid, "2 × 2 grid")
            });
        });
        for (i, pane) in compare.panes.iter_mut().enumerate() {
            let shown = PaneFields::of(pane, scene, compared);
            let mut fields = shown.clone();
            let pane_ref = pane;
            let pane = &mut fields;
            let [r, g, b] = compare::COLOURS[i];
            let key = egui::Color32::from_rgb(r, g, b);
            let name = compare::NAMES[i];
            ui.separator();
            ui.colored_label(key, egui::RichText::new(format!("Pane {name}")).strong());
            exponent_row(ui, &format!("{name} exponent n"), &mut pane.exponent);
            ui.horizontal(|ui| {
                let label = ui.label(format!("{name} shading"));
                egui::ComboBox::from_id_salt(("pane shading", i))
                    .selected_text(pane.shading.label())
                    .show_ui(ui, |ui| {
                        for &mode in Shading::ALL {
                            ui.selectable_value(&mut pane.shading, mode, mode.label())
                                .hint(ui, mode.info().hover);
                        }
                    })
                    .response
                    .labelled_by(label.id);
            });
            ui.horizontal(|ui| {
                let label = ui.label(format!("{name} preset"));
                let text = pane.preset.map_or("the object's own".to_string(), Preset::label);
                egui::ComboBox::from_id_salt(("pane preset", i))
                    .selected_text(text)
                    .height(400.0)
                    .show_ui(ui, |ui| {
                        ui.selectable_value(&mut pane.preset, None, "the object's own");
                        for &preset in Preset::ALL {
                            let chosen = ui
                                .horizontal(|ui| {
                                    preset_swatch(ui, preset);
                                    ui.selectable_value(&mut pane.preset, Some(preset), preset.label())
                                })
                                .inner;
                            if chosen.clicked() {
                                // The preset's shininess becomes the pane's exponent.
                                pane.exponent = Material::preset(preset).shininess;
                            }
                        }
                    })
                    .response
                    .labelled_by(label.id)
                    .hint(ui, "Ka, Kd, Ks and n from the classic OpenGL table for the compared object, in this pane");
            });
            let mut base = base_material.clone();
            if let Some(preset) = pane.preset {
                base.apply(preset);
            }
            for (what, own, shared) in [
                ("Ka", &mut pane.ka, base.ambient),
                ("Kd", &mut pane.kd, base.diffuse),
                ("Ks", &mut pane.ks, base.specular),
            ] {
                ui.horizontal(|ui| {
                    let mut on = own.is_some();
                    if ui
                        .checkbox(&mut on, format!("{name} own {what}"))
                        .hint(
                            ui,
                            format!("This pane's own {what} for the compared object"),
                        )
                        .changed()
                    {
                        *own = on.then_some(shared);
                    }
                    if let Some(k) = own {
                        reflectance_values(ui, what, k);
                    }
                });
            }
            ui.horizontal_wrapped(|ui| {
                for (what, own, shared) in [
                    ("La", &mut pane.ambient, light.ambient),
                    ("Ld", &mut pane.diffuse, light.diffuse),
                    ("Ls", &mut pane.specular, light.specular),
                ] {
                    let mut on = own.is_some();
                    if ui
                        .checkbox(&mut on, format!("{name} own {what}"))
                        .hint(
                            ui,
                            format!("This pane's own {what} instead of the first light's"),
                        )
                        .changed()
                    {
                        *own = on.then_some(shared);
                    }
                    if let Some(c) = own {
                        egui::color_picker::color_edit_button_srgb(ui, &mut c.0);
                        hex_field(ui, &format!("{name} {what}"), c);
                    }
                }
            });
            let mut on = pane.position.is_some();
            if ui
                .checkbox(&mut on, format!("{name} own light position"))
                .hint(
                    ui,
                    "This pane's first light sits elsewhere (drag its marker in the pane)",
                )
                .changed()
            {
                pane.position = on.then_some(light.position);
            }
            if let Some(p) = &mut pane.position {
                vec3(
                    ui,
                    &format!("{name} light"),
                    "This pane's light position",
                    p,
                    0.05,
                );
            }
            let mut on = pane.attenuation.is_some();
            if ui
                .checkbox(&mut on, format!("{name} own attenuation"))
                .hint(ui, "This pane's own kc, kl, kq")
                .changed()
            {
                pane.attenuation = on.then_some(light.attenuation);
            }
            if let Some(k) = &mut pane.attenuation {
                attenuation_row(ui, &format!("{name} attenuation"), k);
            }
            if fields != shown {
                fields.write(pane_ref);
            }
        }
    }
}

/// What the panel shows of one pane: its fields' values, read from its edits (the scene's own
/// where the pane sets none) and written back when one changes.
#[derive(Clone, Debug, PartialEq)]
struct PaneFields {
    exponent: f32,
    shading: Shading,
    preset: Option<Preset>,
    ka: Option<Vec3>,
    kd: Option<Vec3>,
    ks: Option<Vec3>,
    ambient: Option<Srgb>,
    diffuse: Option<Srgb>,
    specular: Option<Srgb>,
    position: Option<Vec3>,
    attenuation: Option<[f32; 3]>,
}

impl PaneFields {
    fn of(pane: &compare::Pane, scene: &Scene, compared: Option<usize>) -> PaneFields {
        let own_n = compared
            .or(Some(0))
            .and_then(|i| scene.objects.get(i))
            .map_or(crate::scene::DEFAULT_SHININESS, |o| o.material.shininess);
        PaneFields {
            exponent: pane.exponent().unwrap_or(own_n),
            shading: pane.get(compare::SHADING).unwrap_or(scene.shading),
            preset: pane.get(compare::PRESET),
            ka: pane.get(compare::KA),
            kd: pane.get(compare::KD),
            ks: pane.get(compare::KS),
            ambient: pane.get(compare::LA),
            diffuse: pane.get(compare::LD),
            specular: pane.get(compare::LS),
            position: pane.get(compare::LIGHT_POSITION),
            attenuation: pane.get(compare::ATTENUATION),
        }
    }

    /// Writes these values into `pane`'s edits (each in its place; a new one last).
    fn write(&self, pane: &mut compare::Pane) {
        pane.set(compare::SHININESS, Some(self.exponent));
        pane.set(compare::SHADING, Some(self.shading));
        pane.set(compare::PRESET, self.preset);
        pane.set(compare::KA, self.ka);
        pane.set(compare::KD, self.kd);
        pane.set(compare::KS, self.ks);
        pane.set(compare::LA, self.ambient);
        pane.set(compare::LD, self.diffuse);
        pane.set(compare::LS, self.specular);
        pane.set(compare::LIGHT_POSITION, self.position);
        pane.set(compare::ATTENUATION, self.attenuation);
    }
}

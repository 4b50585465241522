//! The Compare panel.

use egui::Ui;
use glam::Vec3;

use super::lights::intensity_row;
use super::shading::{FALSE_COLOUR_HOVER, exposure_row, tone_mapping_row};
use super::widgets::{
    Hint, attenuation_row, exponent_controls, hex_field, preset_swatch, reflectance_values,
    roughness_slider, vec3,
};
use crate::compare::{self, Arrangement, Compare};
use crate::scene::{Material, Preset, Scene, Shading, ShadingGroup, Srgb, ToneMapping};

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
        ui.horizontal(|ui| {
            ui.label("Start from");
            let n = base_material.shininess;
            if ui
                .button("The models")
                .hint(ui, format!(
                    "Four panes on one material (n {n}): Phong, normalized Phong, normalized Blinn-Phong and GGX (α from n, or the roughness)"
                ))
                .clicked()
            {
                compare.set_models(n);
            }
        });
        // One row a pane: its exponent and shading, and a toggle for the rest of its values,
        // which open below the whole table, so no row moves when details open or close.
        let mut fields: Vec<PaneFields> = compare
            .panes
            .iter()
            .map(|pane| PaneFields::of(pane, scene, compared))
            .collect();
        let shown = fields.clone();
        let mut open: Vec<bool> = (0..fields.len())
            .map(|i| ui.data(|d| d.get_temp(details_id(i)).unwrap_or(false)))
            .collect();
        // The sliders take what the rows leave: every other part of a row has a fixed width
        // (the number's text at most 6 characters, the shading's cut short), so the table
        // never pushes the panel wider, which would widen the sliders, and so on.
        let rest = KEY_WIDTH + NUMBER_WIDTH + SHADING_WIDTH + ROW_GAPS;
        let slider_width = (ui.available_width() - rest).clamp(30.0, 240.0);
        let details_hover = "Click a pane's letter for the rest of its values: its preset, its own \
                             Ka, Kd, Ks, light values, exposure and tone mapper, shown below the \
                             table (·2: the pane sets two of them)";
        egui::Grid::new("compare panes")
            .num_columns(3)
            .spacing([6.0, 4.0])
            .show(ui, |ui| {
                ui.weak("Pane").hint(ui, details_hover);
                ui.weak("Exponent n");
                ui.weak("Shading");
                ui.end_row();
                for (i, pane) in fields.iter_mut().enumerate() {
                    let name = compare::NAMES[i];
                    // The pane's letter, in its colour, opens and closes its details.
                    let text = match pane.own_count() {
                        0 => name.to_string(),
                        n => format!("{name}·{n}"),
                    };
                    let toggle = ui
                        .add_sized(
                            [KEY_WIDTH, 20.0],
                            egui::Button::selectable(
                                open[i],
                                egui::RichText::new(text).strong().color(key(i)),
                            ),
                        )
                        .hint(ui, details_hover);
                    named(&toggle, format!("{name} details"));
                    if toggle.clicked() {
                        open[i] = !open[i];
                        ui.data_mut(|d| d.insert_temp(details_id(i), open[i]));
                    }
                    ui.horizontal(|ui| {
                        ui.spacing_mut().interact_size.x = NUMBER_WIDTH;
                        let number = exponent_controls(ui, slider_width, &mut pane.exponent);
                        named(&number, format!("{name} exponent n"));
                    });
                    shading_choice(ui, i, &mut pane.shading);
                    ui.end_row();
                }
            });
        for (i, pane) in fields.iter_mut().enumerate() {
            if open[i] {
                pane_details(ui, i, pane, &base_material, scene);
            }
        }
        for ((pane, fields), shown) in compare.panes.iter_mut().zip(&fields).zip(&shown) {
            if fields != shown {
                fields.write(pane);
            }
        }
    }
}

/// The widths of the table's parts beside the slider: the pane's letter ("A", "A·2"), the
/// exponent's number (room for "1024.0" and "1.5e4"), the shading choice.
const KEY_WIDTH: f32 = 34.0;
const NUMBER_WIDTH: f32 = 54.0;
const SHADING_WIDTH: f32 = 88.0;
/// What a row spends besides its parts: the grid's spacing between columns, the slider's
/// margins and the space between it and its number (measured 44 with egui's default spacing,
/// and a little to spare).
const ROW_GAPS: f32 = 50.0;

/// Pane `i`'s key colour, as its label in the view and its curve in the lobe plot.
fn key(i: usize) -> egui::Color32 {
    let [r, g, b] = compare::COLOURS[i % compare::MAX_PANES];
    egui::Color32::from_rgb(r, g, b)
}

/// Where the panel remembers whether pane `i`'s details are open.
fn details_id(i: usize) -> egui::Id {
    egui::Id::unique(("compare pane details", i))
}

fn shading_choice(ui: &mut Ui, i: usize, shading: &mut Shading) {
    let name = compare::NAMES[i];
    let choice = egui::ComboBox::from_id_salt(("pane shading", i))
        .selected_text(shading.label())
        .width(SHADING_WIDTH)
        .truncate()
        .show_ui(ui, |ui| {
            for &group in ShadingGroup::ALL {
                ui.weak(group.label());
                for mode in Shading::ALL.iter().filter(|m| m.info().group == group) {
                    ui.selectable_value(shading, *mode, mode.label())
                        .hint(ui, mode.info().hover);
                }
            }
        })
        .response;
    named(&choice, format!("{name} shading"));
    choice.hint(ui, format!("Pane {name}'s shading mode"));
}

/// Names a control that has no label beside it (the table's header names its column), for
/// screen readers and tests.
fn named(response: &egui::Response, name: String) {
    response
        .ctx
        .accesskit_node_builder(response.id, |node| node.set_label(name));
}

/// Pane `i`'s values beyond its exponent and shading: its preset, its own Ka, Kd, Ks for the
/// compared object and its own values of the first light.
fn pane_details(
    ui: &mut Ui,
    i: usize,
    pane: &mut PaneFields,
    base_material: &Material,
    scene: &Scene,
) {
    let light = &scene.lights.first().cloned().unwrap_or_default();
    let name = compare::NAMES[i];
    ui.separator();
    ui.colored_label(key(i), egui::RichText::new(format!("Pane {name}")).strong());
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
            .hint(
                ui,
                "Ka, Kd, Ks and n from the classic OpenGL table for the compared object, in this pane",
            );
    });
    let mut base = base_material.clone();
    if let Some(preset) = pane.preset {
        base.apply(preset);
    }
    for (what, value, shared) in [
        ("Ka", &mut pane.ka, base.ambient),
        ("Kd", &mut pane.kd, base.diffuse),
        ("Ks", &mut pane.ks, base.specular),
    ] {
        ui.horizontal(|ui| {
            let hint = format!("This pane's own {what} for the compared object");
            if let Some(k) = own(ui, format!("{name} own {what}"), hint, value, shared) {
                reflectance_values(ui, what, k);
            }
        });
    }
    ui.horizontal(|ui| {
        let hint = "This pane's own GGX roughness α for the compared object";
        let label = format!("{name} own roughness α");
        // The shared value: the material's own, or the one the pane's n stands for.
        let shared = base
            .roughness
            .unwrap_or_else(|| crate::scene::alpha_from_shininess(pane.exponent));
        if let Some(alpha) = own(ui, label, hint, &mut pane.roughness, shared) {
            named(
                &ui.add(roughness_slider(alpha)),
                format!("{name} roughness α"),
            );
        }
    });
    ui.horizontal_wrapped(|ui| {
        for (what, value, shared) in [
            ("La", &mut pane.ambient, light.ambient),
            ("Ld", &mut pane.diffuse, light.diffuse),
            ("Ls", &mut pane.specular, light.specular),
        ] {
            let hint = format!("This pane's own {what} instead of the first light's");
            if let Some(c) = own(ui, format!("{name} own {what}"), hint, value, shared) {
                egui::color_picker::color_edit_button_srgb(ui, &mut c.0);
                hex_field(ui, &format!("{name} {what}"), c);
            }
        }
    });
    let hint = "This pane's first light sits elsewhere (drag its marker in the pane)";
    let label = format!("{name} own light position");
    if let Some(p) = own(ui, label, hint, &mut pane.position, light.position) {
        let label = format!("{name} light");
        vec3(ui, &label, "This pane's light position", p, 0.05);
    }
    let label = format!("{name} own attenuation");
    let hint = "This pane's own kc, kl, kq";
    if let Some(k) = own(ui, label, hint, &mut pane.attenuation, light.attenuation) {
        attenuation_row(ui, &format!("{name} attenuation"), k);
    }
    let label = format!("{name} own intensity");
    let hint = "This pane's first light's intensity (what La, Ld, Ls are multiplied by)";
    if let Some(i) = own(ui, label, hint, &mut pane.intensity, light.intensity) {
        intensity_row(ui, &format!("{name} intensity"), i);
    }
    let label = format!("{name} own shadow filter and biases");
    let hint = "This pane reads the first light's shadow map its own way: its filter and biases \
                (Shadows panel: the light must cast shadows; the map itself is the same)";
    if let Some(shadow) = own(ui, label, hint, &mut pane.shadow, light.shadow) {
        super::shadows::reading_ui(ui, &format!("{name} shadow "), shadow);
    }
    let label = format!("{name} own exposure");
    let hint = "This pane's exposure, in stops, instead of the scene's";
    if let Some(ev) = own(ui, label, hint, &mut pane.exposure, scene.exposure_ev) {
        exposure_row(ui, &format!("{name} exposure EV"), ev);
    }
    let label = format!("{name} own tone mapping");
    let hint = "This pane's tone mapper instead of the scene's: four panes can show one highlight under four";
    if let Some(tone) = own(ui, label, hint, &mut pane.tone_mapping, scene.tone_mapping) {
        let label = format!("{name} tone mapping");
        tone_mapping_row(ui, &label, &format!("pane tone {i}"), tone);
    }
    ui.horizontal(|ui| {
        let label = ui
            .label(format!("{name} shows"))
            .hint(ui, FALSE_COLOUR_HOVER);
        let text = |v: Option<bool>| match v {
            None => "what the scene shows",
            Some(false) => "the picture",
            Some(true) => "false colour (EV)",
        };
        egui::ComboBox::from_id_salt(("pane shows", i))
            .selected_text(text(pane.false_colour))
            .show_ui(ui, |ui| {
                for v in [None, Some(false), Some(true)] {
                    ui.selectable_value(&mut pane.false_colour, v, text(v));
                }
            })
            .response
            .labelled_by(label.id)
            .hint(ui, FALSE_COLOUR_HOVER);
    });
}

/// A checkbox `label` that gives the pane a value of its own (starting from the scene's,
/// `shared`) or takes it back; the pane's value while it has one, to edit.
fn own<'a, T>(
    ui: &mut Ui,
    label: String,
    hint: impl Into<egui::WidgetText>,
    value: &'a mut Option<T>,
    shared: T,
) -> Option<&'a mut T> {
    let mut on = value.is_some();
    if ui.checkbox(&mut on, label).hint(ui, hint).changed() {
        *value = on.then_some(shared);
    }
    value.as_mut()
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
    roughness: Option<f32>,
    ambient: Option<Srgb>,
    diffuse: Option<Srgb>,
    specular: Option<Srgb>,
    position: Option<Vec3>,
    attenuation: Option<[f32; 3]>,
    intensity: Option<f32>,
    exposure: Option<f32>,
    tone_mapping: Option<ToneMapping>,
    false_colour: Option<bool>,
    /// How the pane reads the first light's shadow map: its filter and biases (the map size is
    /// the light's).
    shadow: Option<crate::scene::Shadow>,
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
            roughness: pane.get(compare::ROUGHNESS),
            ambient: pane.get(compare::LA),
            diffuse: pane.get(compare::LD),
            specular: pane.get(compare::LS),
            position: pane.get(compare::LIGHT_POSITION),
            attenuation: pane.get(compare::ATTENUATION),
            intensity: pane.get(compare::LIGHT_INTENSITY),
            exposure: pane.get(compare::EXPOSURE),
            tone_mapping: pane.get(compare::TONE_MAPPING),
            false_colour: pane.get(compare::FALSE_COLOUR),
            shadow: {
                let light = scene.lights.first().map(|l| l.shadow).unwrap_or_default();
                let filter = pane.get(compare::SHADOW_FILTER);
                let bias = pane.get(compare::SHADOW_BIAS);
                let slope_bias = pane.get(compare::SHADOW_SLOPE_BIAS);
                let normal_bias = pane.get(compare::SHADOW_NORMAL_BIAS);
                let own = filter.is_some()
                    || bias.is_some()
                    || slope_bias.is_some()
                    || normal_bias.is_some();
                own.then(|| crate::scene::Shadow {
                    filter: filter.unwrap_or(light.filter),
                    bias: bias.unwrap_or(light.bias),
                    slope_bias: slope_bias.unwrap_or(light.slope_bias),
                    normal_bias: normal_bias.unwrap_or(light.normal_bias),
                    ..light
                })
            },
        }
    }

    /// How many of the values behind "more" the pane sets.
    fn own_count(&self) -> usize {
        [
            self.preset.is_some(),
            self.ka.is_some(),
            self.kd.is_some(),
            self.ks.is_some(),
            self.roughness.is_some(),
            self.ambient.is_some(),
            self.diffuse.is_some(),
            self.specular.is_some(),
            self.position.is_some(),
            self.attenuation.is_some(),
            self.intensity.is_some(),
            self.exposure.is_some(),
            self.tone_mapping.is_some(),
            self.false_colour.is_some(),
            self.shadow.is_some(),
        ]
        .into_iter()
        .filter(|&own| own)
        .count()
    }

    /// Writes these values into `pane`'s edits (each in its place; a new one last).
    fn write(&self, pane: &mut compare::Pane) {
        pane.set(compare::SHININESS, Some(self.exponent));
        pane.set(compare::SHADING, Some(self.shading));
        pane.set(compare::PRESET, self.preset);
        pane.set(compare::KA, self.ka);
        pane.set(compare::KD, self.kd);
        pane.set(compare::KS, self.ks);
        pane.set(compare::ROUGHNESS, self.roughness);
        pane.set(compare::LA, self.ambient);
        pane.set(compare::LD, self.diffuse);
        pane.set(compare::LS, self.specular);
        pane.set(compare::LIGHT_POSITION, self.position);
        pane.set(compare::ATTENUATION, self.attenuation);
        pane.set(compare::LIGHT_INTENSITY, self.intensity);
        pane.set(compare::EXPOSURE, self.exposure);
        pane.set(compare::TONE_MAPPING, self.tone_mapping);
        pane.set(compare::FALSE_COLOUR, self.false_colour);
        let shadow = self.shadow;
        pane.set(compare::SHADOW_FILTER, shadow.map(|s| s.filter));
        pane.set(compare::SHADOW_BIAS, shadow.map(|s| s.bias));
        pane.set(compare::SHADOW_SLOPE_BIAS, shadow.map(|s| s.slope_bias));
        pane.set(compare::SHADOW_NORMAL_BIAS, shadow.map(|s| s.normal_bias));
    }
}

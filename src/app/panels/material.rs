//! The Material panel.

use egui::{DragValue, Ui};

use super::PanelAction;
use super::widgets::{
    Hint, colour, exponent_row, number, preset_swatch, reflectance_values, roughness_slider,
};
use crate::scene::{
    BuiltinTexture, Checker, MAX_UV_SCALE, MIN_UV_SCALE, Material, NormalY, Preset, Relief,
    ReliefKind, Scene, Shape, Surface,
};

/// With no object selected: the shininess of every object at once (the course's one exponent).
fn every_object_ui(ui: &mut Ui, scene: &mut Scene, per_pane: bool) {
    ui.weak("Every object (select one, in the view or in Objects, to edit its own material)");
    let Some(first) = scene.objects.first() else {
        return;
    };
    let mut n = first.material.shininess;
    let differ = scene.objects.iter().any(|o| o.material.shininess != n);
    let before = n;
    ui.add_enabled_ui(!per_pane, |ui| {
        exponent_row(ui, "Shininess n", &mut n);
    })
    .response
    .on_disabled_hover_text("Compare mode: each pane has its own exponent (Compare panel)");
    if differ {
        ui.weak("The objects' shininesses differ: this sets them all");
    }
    if n != before {
        for object in &mut scene.objects {
            object.material.shininess = n;
        }
    }
}

/// The selected object's material: its surface colour C (a colour, a texture, a checkerboard),
/// a preset from the classic OpenGL table, Ka, Kd, Ks and the shininess n. `compared` is the
/// object compare mode's panes set (Some(None) for every object) while comparing: their
/// exponent is each pane's, and this one is shown disabled.
pub fn material_ui(
    ui: &mut Ui,
    scene: &mut Scene,
    selected: Option<usize>,
    compared: Option<Option<usize>>,
) -> Option<PanelAction> {
    let Some(index) = selected.filter(|&i| i < scene.objects.len()) else {
        every_object_ui(ui, scene, compared.is_some());
        return None;
    };
    let object = &mut scene.objects[index];
    let mut action = None;
    ui.strong(format!("{} {}", object.shape.kind().label(), index + 1));
    if let Shape::Mesh(mesh) = &mut object.shape
        && mesh.file_materials
    {
        ui.horizontal_wrapped(|ui| {
            ui.weak("Drawn with its file's materials; these apply where the file says nothing.");
            if ui
                .small_button("Use these everywhere")
                .hint(ui, "Turn off \"Materials from the file\" (in Objects)")
                .clicked()
            {
                mesh.file_materials = false;
            }
        });
    }
    ui.horizontal(|ui| {
        ui.label("Surface C").hint(
            ui,
            "The surface colour C: a colour, a texture or a checkerboard",
        );
        let current = match &object.material.surface {
            Surface::Color(_) => 0,
            Surface::Texture(_) => 1,
            Surface::Checker(_) => 2,
        };
        if ui.selectable_label(current == 0, "colour").clicked() && current != 0 {
            object.material.surface = Surface::default();
        }
        if ui
            .selectable_label(current == 1, "texture")
            .hint(ui, "Load a PNG or JPEG, or drop one on the view")
            .clicked()
        {
            action = Some(PanelAction::LoadTexture(index));
        }
        if ui.selectable_label(current == 2, "checker").clicked() && current != 2 {
            object.material.surface = Surface::Checker(Checker::default());
        }
    });
    match &mut object.material.surface {
        Surface::Color(c) => {
            colour(ui, "Colour C", "The surface colour", c);
        }
        Surface::Texture(path) => {
            ui.horizontal(|ui| {
                ui.label("Texture").hint(ui, "Mapped by (s, t)");
                ui.monospace(path.as_str());
                if ui.button("Load texture…").clicked() {
                    action = Some(PanelAction::LoadTexture(index));
                }
            });
            repeat_row(ui, &mut object.material.uv_scale);
        }
        Surface::Checker(checker) => {
            colour(
                ui,
                "Checker colour",
                "Where floor(cells.x·s) + floor(cells.y·t) is even",
                &mut checker.color,
            );
            colour(ui, "Checker other", "Where it is odd", &mut checker.other);
            ui.horizontal(|ui| {
                ui.label("Cells")
                    .hint(ui, "How many checks along s and along t");
                ui.add(
                    DragValue::new(&mut checker.cells[0])
                        .range(1..=1000)
                        .prefix("s "),
                );
                ui.add(
                    DragValue::new(&mut checker.cells[1])
                        .range(1..=1000)
                        .prefix("t "),
                );
            });
        }
    }
    if let Some(relief) = relief_ui(ui, index, &mut object.material) {
        action = Some(relief);
    }
    let m = &mut object.material;
    ui.horizontal(|ui| {
        let label = ui.label("Preset").hint(ui,
            "Ka, Kd, Ks and n from the classic OpenGL material table (teapots.c, Kilgard 1994); C becomes white",
        );
        let current = m.matching_preset();
        let text = m.reflectance_name();
        egui::ComboBox::from_id_salt("material preset")
            .selected_text(text)
            .height(400.0)
            .show_ui(ui, |ui| {
                for &preset in Preset::ALL {
                    ui.horizontal(|ui| {
                        preset_swatch(ui, preset);
                        if ui
                            .selectable_label(current == Some(preset), preset.label())
                            .clicked()
                        {
                            *m = Material::preset(preset);
                        }
                    });
                }
            })
            .response
            .labelled_by(label.id);
        if ui
            .small_button("Course")
            .hint(ui, "Ka = Kd = Ks = 1, n 20: the course's material (the surface kept)")
            .clicked()
        {
            // The surface and its repeat kept: the course's floor stays tiled.
            let surface = std::mem::take(&mut m.surface);
            *m = Material {
                uv_scale: m.uv_scale,
                ..Material::of(surface)
            };
        }
    });
    for (what, hover, k) in [
        (
            "Ambient Ka",
            "Ka: how much of La the surface reflects, per channel",
            &mut m.ambient,
        ),
        (
            "Diffuse Kd",
            "Kd: how much of Ld the surface reflects, per channel",
            &mut m.diffuse,
        ),
        (
            "Specular Ks",
            "Ks: how much of Ls the highlight reflects, per channel",
            &mut m.specular,
        ),
    ] {
        ui.horizontal(|ui| {
            ui.label(what).hint(ui, hover);
            reflectance_values(ui, what, k);
        });
    }
    let per_pane = compared.is_some_and(|c| c.is_none_or(|i| i == index));
    ui.add_enabled_ui(!per_pane, |ui| {
        exponent_row(ui, "Shininess n", &mut m.shininess);
    })
    .response
    .on_disabled_hover_text(
        "Compare mode: each pane has its own exponent for this object (Compare panel)",
    );
    roughness_row(ui, m);
    action
}

/// How many times the texture (and the relief map) repeats along s and t.
fn repeat_row(ui: &mut Ui, uv_scale: &mut [f32; 2]) {
    ui.horizontal(|ui| {
        let hover = "How many times the texture and the relief map repeat across the surface along s and t (1: once)";
        ui.label("Repeat").hint(ui, hover);
        for (axis, repeat) in ["s", "t"].into_iter().zip(uv_scale.iter_mut()) {
            number(ui, repeat, 2, |r| {
                DragValue::new(r)
                    .speed(0.05)
                    .range(MIN_UV_SCALE..=MAX_UV_SCALE)
                    .prefix(format!("{axis} "))
            })
            .hint(ui, format!("{hover} ({axis})"));
        }
    });
}

/// The relief map: none, a normal map or a bump map (a built-in one or a file), its strength
/// and, for a normal map, which way its green points.
fn relief_ui(ui: &mut Ui, index: usize, m: &mut Material) -> Option<PanelAction> {
    let mut action = None;
    ui.horizontal(|ui| {
        ui.label("Relief").hint(
            ui,
            "A map that bends the normal N per pixel through the surface's tangent frame (T along s, B up the texture): a normal map, or a bump map of heights",
        );
        let current = m.relief.as_ref().map(|r| r.kind.role());
        if ui.selectable_label(current.is_none(), "none").clicked() {
            m.relief = None;
        }
        for (chosen, label, hover) in [
            (
                Relief::normal("builtin:bumps_normal"),
                "normal map",
                "RGB holds the tangent-space normal",
            ),
            (
                Relief::bump("builtin:bumps_height"),
                "bump map",
                "Grey holds a height; its slopes bend N",
            ),
        ] {
            let role = Some(chosen.kind.role());
            if ui
                .selectable_label(current == role, label)
                .hint(ui, hover)
                .clicked()
                && current != role
            {
                m.relief = Some(chosen);
            }
        }
    });
    let Some(relief) = &mut m.relief else {
        return None;
    };
    let bump = relief.kind == ReliefKind::Bump;
    ui.horizontal(|ui| {
        let label = ui.label(if bump { "Bump map" } else { "Normal map" });
        egui::ComboBox::from_id_salt("relief map")
            .selected_text(relief.map.as_str())
            .show_ui(ui, |ui| {
                let role = relief.kind.role();
                for texture in BuiltinTexture::ALL.iter().filter(|t| t.role() == role) {
                    let name = format!("builtin:{}", texture.name());
                    if ui
                        .selectable_label(relief.map == name, name.as_str())
                        .clicked()
                    {
                        relief.map = name;
                    }
                }
            })
            .response
            .labelled_by(label.id);
        if ui
            .button("Load map…")
            .hint(ui, "A PNG or JPEG (16-bit PNGs keep their precision)")
            .clicked()
        {
            action = Some(PanelAction::LoadRelief {
                object: index,
                bump,
            });
        }
    });
    ui.horizontal(|ui| {
        let (label, hover) = if bump {
            (
                "Bump strength",
                "How high white stands above black, in texels of the map",
            )
        } else {
            (
                "Normal strength",
                "How far the map tilts N: 0 flat, 1 as the map has it, 2 twice",
            )
        };
        let label = ui.label(label).hint(ui, hover);
        let range = relief.strength_range();
        ui.add(egui::Slider::new(&mut relief.strength, range))
            .labelled_by(label.id);
    });
    // With a texture, its Repeat row is above.
    if !matches!(m.surface, Surface::Texture(_)) {
        repeat_row(ui, &mut m.uv_scale);
    }
    let Some(relief) = &mut m.relief else {
        return action;
    };
    if let ReliefKind::Normal(y) = &mut relief.kind {
        ui.horizontal(|ui| {
            let label = ui.label("Green").hint(
                ui,
                "Which way the map's green channel points: up (OpenGL, glTF, Blender) or down (DirectX, Unreal)",
            );
            egui::ComboBox::from_id_salt("normal y")
                .selected_text(y.label())
                .show_ui(ui, |ui| {
                    for &choice in NormalY::ALL {
                        ui.selectable_value(y, choice, choice.label());
                    }
                })
                .response
                .labelled_by(label.id);
        });
    }
    action
}

/// GGX's α: a slider that shows the one n stands for ("from n") until it is moved, and a
/// button that gives it back to n.
fn roughness_row(ui: &mut Ui, m: &mut Material) {
    ui.horizontal(|ui| {
        let label = ui.label("Roughness α").hint(
            ui,
            "GGX's microfacet width α: 0.01 a near mirror, 1 matte. Until set it follows the shininess, α = √(2/(n + 2)), so one material drives every model",
        );
        let mut alpha = m.alpha();
        let moved = ui
            .add(roughness_slider(&mut alpha))
            .labelled_by(label.id)
            .changed();
        if moved && alpha != m.alpha() {
            m.roughness = Some(alpha);
        }
        if m.roughness.is_some() {
            if ui
                .small_button("From n")
                .hint(ui, "Take α from the shininess again")
                .clicked()
            {
                m.roughness = None;
            }
        } else {
            ui.weak("from n");
        }
    });
}

//! The panels: every field of the scene, each control labelled and explained in the course's
//! terms. They edit the scene in place; the app records edits for undo.

use egui::{DragValue, Slider, SliderClamping, Ui};
use glam::Vec3;

use crate::compare::{self, Arrangement, Compare};
use crate::scene::{
    Checker, ColorSpace, Light, LightKind, MAX_UV_SCALE, MIN_UV_SCALE, Material, MeshFile,
    MeshNormals, NormalSource, Object, Preset, Scene, Shading, Shape, ShapeKind, Srgb, Srgba,
    Surface,
};

/// What a panel asks the app to do beyond editing the scene.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PanelAction {
    /// Pick a texture file for this object.
    LoadTexture(usize),
    /// Pick a mesh file (OBJ, glTF) to add.
    AddMesh,
    Select(usize),
}

/// A control with a label before it, the label naming it for screen readers and tests.
fn labelled(
    ui: &mut Ui,
    label: &str,
    hover: &str,
    add: impl FnOnce(&mut Ui) -> egui::Response,
) -> egui::Response {
    ui.horizontal(|ui| {
        let label = ui.label(label).on_hover_text(hover);
        add(ui).labelled_by(label.id).on_hover_text(hover)
    })
    .inner
}

fn colour(ui: &mut Ui, label: &str, hover: &str, colour: &mut Srgb) -> egui::Response {
    ui.horizontal(|ui| {
        let name = ui.label(label).on_hover_text(hover);
        let picker = egui::color_picker::color_edit_button_srgb(ui, &mut colour.0)
            .labelled_by(name.id)
            .on_hover_text(hover);
        hex_field(ui, label, colour);
        picker
    })
    .inner
}

/// The colour as the scene file writes it, `#rrggbb`, to read or type: what is typed is taken
/// once it is a colour, and shown as written again when the field is left.
fn hex_field(ui: &mut Ui, label: &str, colour: &mut Srgb) {
    let id = ui.make_persistent_id(("hex", label));
    let mut text = ui
        .data(|d| d.get_temp::<String>(id))
        .unwrap_or_else(|| colour.to_string());
    let response = ui.add(
        egui::TextEdit::singleline(&mut text)
            .desired_width(72.0)
            .char_limit(7)
            .font(egui::TextStyle::Monospace),
    );
    let response = response.on_hover_text(format!("{label} as #rrggbb"));
    response.widget_info(|| {
        let mut info = egui::WidgetInfo::text_edit(true, text.clone(), text.clone(), "#rrggbb");
        info.label = Some(format!("{label} hex"));
        info
    });
    if response.changed()
        && let Ok(typed) = text.trim().parse::<Srgb>()
    {
        *colour = typed;
    }
    if response.has_focus() {
        ui.data_mut(|d| d.insert_temp(id, text));
    } else {
        ui.data_mut(|d| d.remove::<String>(id));
    }
}

/// A number field shown with `decimals` decimals whatever its value (a dragged light's
/// position as a typed one). Leaving it with Tab or a click elsewhere, untyped, keeps the value
/// as it was: egui's field would round it to what it shows.
fn number(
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

fn vec3(ui: &mut Ui, label: &str, hover: &str, v: &mut Vec3, speed: f64) {
    ui.horizontal(|ui| {
        ui.label(label).on_hover_text(hover);
        for (axis, value) in ["x", "y", "z"]
            .into_iter()
            .zip([&mut v.x, &mut v.y, &mut v.z])
        {
            number(ui, value, 2, |v| {
                DragValue::new(v).speed(speed).prefix(format!("{axis} "))
            })
            .on_hover_text(format!("{hover} ({axis})"));
        }
    });
}

/// The specular exponent: a logarithmic slider and a number, labelled `label`.
fn exponent_row(ui: &mut Ui, label: &str, exponent: &mut f32) {
    let hover = "n_s, the specular exponent: higher = smaller, sharper highlight";
    ui.horizontal(|ui| {
        let label = ui.label(label).on_hover_text(hover);
        ui.add(
            Slider::new(exponent, 1.0..=1024.0)
                .logarithmic(true)
                .show_value(false)
                .clamping(SliderClamping::Never),
        )
        .on_hover_text(hover);
        number(ui, exponent, 1, |e| {
            DragValue::new(e).speed(0.5).range(0.001..=f32::MAX)
        })
        .labelled_by(label.id)
        .on_hover_text(format!("{hover}; type any value above 0"));
    });
}

/// kc, kl, kq on one row, kept from all reaching 0 (att needs a denominator above 0).
fn attenuation_row(ui: &mut Ui, label: &str, attenuation: &mut [f32; 3]) {
    ui.horizontal(|ui| {
        let hover = "att = 1 / (kc + kl·d + kq·d·d), d the distance to the light: kc constant, kl linear, kq quadratic";
        ui.label(label).on_hover_text(hover);
        for (name, k) in ["kc", "kl", "kq"].into_iter().zip(attenuation.iter_mut()) {
            number(ui, k, 3, |k| {
                DragValue::new(k)
                    .speed(0.005)
                    .range(0.0..=1000.0)
                    .prefix(format!("{name} "))
            })
            .on_hover_text(hover);
        }
    });
    if attenuation.iter().sum::<f32>() <= 0.0 {
        attenuation[0] = 0.001;
    }
}

/// Lights: the list (on/off, select, remove), buttons to add each kind or duplicate the
/// selected one, and the selected light's fields.
pub fn lights_ui(ui: &mut Ui, scene: &mut Scene, selected: &mut usize) {
    let mut remove = None;
    for (i, light) in scene.lights.iter_mut().enumerate() {
        ui.horizontal(|ui| {
            let title = light.title(i);
            ui.checkbox(&mut light.on, "")
                .on_hover_text(format!("Turn {title} on or off"))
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
                .on_hover_text("Edit this light (or drag its marker in the view)")
                .clicked()
            {
                *selected = i;
            }
            if ui
                .small_button("Remove")
                .on_hover_text(format!("Remove {title}"))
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
    let room = scene.lights.len() < crate::limits::MAX_LIGHTS;
    let full = format!("A scene has at most {} lights", crate::limits::MAX_LIGHTS);
    ui.horizontal_wrapped(|ui| {
        for &kind in LightKind::ALL {
            if ui
                .add_enabled(room, egui::Button::new(format!("+ {}", kind.label())))
                .on_hover_text(format!("Add a {} light", kind.name()))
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
            .on_hover_text("Add a copy of the selected light")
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
        return;
    }
    let index = (*selected).min(scene.lights.len() - 1);
    ui.separator();
    light_ui(ui, &mut scene.lights[index], index);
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

/// Shading mode, colour space, normal source, MSAA. With `per_pane` (compare mode) the mode is
/// each pane's and these are shown disabled.
pub fn shading_ui(ui: &mut Ui, scene: &mut Scene, msaa: &mut u32, per_pane: bool) {
    ui.add_enabled_ui(!per_pane, |ui| {
        egui::Grid::new("shading modes")
            .num_columns(3)
            .show(ui, |ui| {
                for (i, &mode) in Shading::ALL.iter().enumerate() {
                    ui.radio_value(&mut scene.shading, mode, mode.label())
                        .on_hover_text(mode.info().hover);
                    if i % 3 == 2 {
                        ui.end_row();
                    }
                }
            });
    })
    .response
    .on_disabled_hover_text("Compare mode: each pane has its own shading mode (Compare panel)");
    ui.horizontal(|ui| {
        ui.label("Colours");
        ui.radio_value(&mut scene.color_space, ColorSpace::Linear, "linear")
            .on_hover_text(
                "Decode sRGB colours and textures, light in linear, encode once: physically right",
            );
        ui.radio_value(&mut scene.color_space, ColorSpace::Gamma, "gamma")
            .on_hover_text(
                "The course's arithmetic on the stored values (byte / 255), written as is",
            );
    });
    ui.horizontal(|ui| {
        ui.label("Normal source");
        ui.radio_value(
            &mut scene.normals,
            NormalSource::FiniteDifference,
            "finite difference",
        )
        .on_hover_text("The course's way: N = −(dpos/ds × dpos/dt), by small differences");
        ui.radio_value(&mut scene.normals, NormalSource::Analytic, "analytic")
            .on_hover_text("The exact normal of the surface");
    });
    ui.horizontal(|ui| {
        ui.label("MSAA");
        ui.radio_value(msaa, 1, "1×")
            .on_hover_text("One sample a pixel: edges are jagged");
        ui.radio_value(msaa, 4, "4×")
            .on_hover_text("Four samples a pixel: smooth edges");
    });
}

/// The viewport's quality while something moves, and the frame-time readout.
pub fn viewport_quality_ui(
    ui: &mut Ui,
    quality: &mut super::quality::ViewportQuality,
    show_frame_time: &mut bool,
) {
    use super::quality::ViewportQuality;
    ui.horizontal(|ui| {
        ui.label("Viewport quality").on_hover_text(
            "Adaptive: while a drag or a slider moves the scene, the view is drawn cheaper (MSAA 1, then fewer pixels) to keep up, and in full once it is still. Pictures are always full quality",
        );
        for &q in <ViewportQuality as strum::VariantArray>::VARIANTS {
            ui.radio_value(quality, q, q.label());
        }
    });
    ui.checkbox(show_frame_time, "Frame time").on_hover_text(
        "The last frame's time and the quality it was drawn at, in the view's corner",
    );
}

/// Compare mode: on or off, how many panes and how they sit, and each pane's exponent, mode
/// and any light value of its own, colour-keyed to the pane.
/// `selected`: the object selected in the view; turning compare mode on compares that one.
pub fn compare_ui(ui: &mut Ui, compare: &mut Compare, scene: &Scene, selected: Option<usize>) {
    if ui
        .checkbox(&mut compare.on, "Compare panes")
        .on_hover_text(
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
            let label = ui.label("Panes set").on_hover_text(hover);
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
                .on_hover_text(hover);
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
                                .on_hover_text(mode.info().hover);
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
                    .on_hover_text("Ka, Kd, Ks and n from the classic OpenGL table for the compared object, in this pane");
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
                        .on_hover_text(format!("This pane's own {what} for the compared object"))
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
                        .on_hover_text(format!(
                            "This pane's own {what} instead of the first light's"
                        ))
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
                .on_hover_text(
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
                .on_hover_text("This pane's own kc, kl, kq")
                .changed()
            {
                pane.attenuation = on.then_some(light.attenuation);
            }
            if let Some(k) = &mut pane.attenuation {
                attenuation_row(ui, &format!("{name} attenuation"), k);
            }
        }
    }
}

/// Field of view, near and far, the camera's placement, background.
pub fn camera_ui(ui: &mut Ui, scene: &mut Scene) {
    let camera = &mut scene.camera;
    labelled(
        ui,
        "Field of view",
        "The camera's vertical field of view, in degrees",
        |ui| ui.add(Slider::new(&mut camera.fov_y_deg, 5.0..=150.0).suffix("°")),
    );
    vec3(
        ui,
        "Eye",
        "Where the camera is (or orbit with a left drag)",
        &mut camera.eye,
        0.05,
    );
    vec3(
        ui,
        "Target",
        "The point the camera looks at (or pan with a right drag)",
        &mut camera.target,
        0.05,
    );
    vec3(
        ui,
        "Up",
        "Which way is up in the image",
        &mut camera.up,
        0.01,
    );
    ui.horizontal(|ui| {
        ui.label("Clip")
            .on_hover_text("Nothing nearer than near or farther than far is drawn");
        number(ui, &mut camera.near, 3, |near| {
            DragValue::new(near)
                .speed(0.01)
                .range(0.001..=1000.0)
                .prefix("near ")
        });
        let near = camera.near;
        number(ui, &mut camera.far, 1, |far| {
            DragValue::new(far)
                .speed(0.5)
                .range(near * 1.01..=1.0e6)
                .prefix("far ")
        });
    });
    let hover = "The colour where no object is, with its alpha";
    labelled(ui, "Background", hover, |ui| {
        let [r, g, b, a] = scene.background.0;
        let mut colour = egui::Color32::from_rgba_unmultiplied(r, g, b, a);
        let response = egui::color_picker::color_edit_button_srgba(
            ui,
            &mut colour,
            egui::color_picker::Alpha::OnlyBlend,
        );
        if response.changed() {
            scene.background = Srgba(colour.to_srgba_unmultiplied());
        }
        response
    });
}

/// One line per object (select, show or hide), the selected one's fields in full, and buttons
/// to add or remove objects.
pub fn objects_ui(ui: &mut Ui, scene: &mut Scene, selected: Option<usize>) -> Option<PanelAction> {
    let mut action = None;
    let mut remove = None;
    for (i, object) in scene.objects.iter_mut().enumerate() {
        ui.horizontal(|ui| {
            let name = format!("{} {}", object.shape.kind().label(), i + 1);
            ui.checkbox(&mut object.visible, "")
                .on_hover_text(format!("Show or hide {name}"))
                .widget_info(|| {
                    egui::WidgetInfo::selected(
                        egui::Role::CheckBox,
                        true,
                        object.visible,
                        format!("Visible: {name}"),
                    )
                });
            if ui
                .selectable_label(selected == Some(i), &name)
                .on_hover_text("Select (or click it in the view)")
                .clicked()
            {
                action = Some(PanelAction::Select(i));
            }
            if ui
                .small_button("Remove")
                .on_hover_text(format!("Remove {name}"))
                .clicked()
            {
                remove = Some(i);
            }
        });
    }
    if let Some(i) = remove {
        scene.objects.remove(i);
        return Some(PanelAction::Select(usize::MAX));
    }
    let full = scene.objects.len() >= crate::limits::MAX_OBJECTS;
    let budget = crate::limits::MAX_SCENE_QUADS.saturating_sub(scene.quads());
    // Wrapped: five buttons would widen the panel (and shrink the view).
    ui.horizontal_wrapped(|ui| {
        for &kind in ShapeKind::ALL {
            if kind == ShapeKind::Mesh {
                if ui
                    .add_enabled(!full, egui::Button::new("+ Mesh…"))
                    .on_hover_text("Add an OBJ, .gltf or .glb file (or drop one on the window)")
                    .on_disabled_hover_text(format!(
                        "A scene has at most {} objects",
                        crate::limits::MAX_OBJECTS
                    ))
                    .clicked()
                {
                    action = Some(PanelAction::AddMesh);
                }
                continue;
            }
            let [s, t] = kind.default_segments();
            let fits = !full && kind.grids() * s as u64 * t as u64 <= budget;
            if ui
                .add_enabled(fits, egui::Button::new(format!("+ {}", kind.label())))
                .on_hover_text("Add one at the origin")
                .on_disabled_hover_text(format!(
                    "A scene has at most {} objects and {} quads in all",
                    crate::limits::MAX_OBJECTS,
                    crate::limits::MAX_SCENE_QUADS
                ))
                .clicked()
            {
                scene
                    .objects
                    .push(Object::new(kind, Vec3::ZERO, Surface::default()));
                action = Some(PanelAction::Select(scene.objects.len() - 1));
            }
        }
    });
    if let Some(i) = selected.filter(|&i| i < scene.objects.len()) {
        ui.separator();
        // The quads this object may have: what the others leave of the scene's limit.
        let others = scene.quads() - scene.objects[i].quads();
        let budget = crate::limits::MAX_SCENE_QUADS.saturating_sub(others);
        object_ui(ui, &mut scene.objects[i], i, budget);
    }
    action
}

/// A mesh object's file, normals and materials.
fn mesh_ui(ui: &mut Ui, mesh: &mut MeshFile) {
    let name = std::path::Path::new(&mesh.path)
        .file_name()
        .map_or(mesh.path.clone(), |n| n.to_string_lossy().into_owned());
    labelled(ui, "File", &mesh.path, |ui| ui.label(name));
    labelled(
        ui,
        "Normals",
        "The file's own (computed smooth where it has none), smooth, or one per face",
        |ui| {
            egui::ComboBox::from_id_salt("mesh normals")
                .selected_text(mesh_normals_label(mesh.normals))
                .show_ui(ui, |ui| {
                    for &normals in <MeshNormals as strum::VariantArray>::VARIANTS {
                        ui.selectable_value(
                            &mut mesh.normals,
                            normals,
                            mesh_normals_label(normals),
                        );
                    }
                })
                .response
        },
    );
    ui.add_enabled_ui(mesh.normals != MeshNormals::Flat, |ui| {
        labelled(
            ui,
            "Crease°",
            "Computed smooth normals keep edges sharper than this hard (180: smooth everywhere)",
            |ui| {
                number(ui, &mut mesh.crease_deg, 1, |crease| {
                    DragValue::new(crease)
                        .speed(0.5)
                        .range(0.0..=180.0)
                        .suffix("°")
                })
            },
        );
    });
    ui.checkbox(&mut mesh.fit, "Fit to a unit size")
        .on_hover_text("Centred on its position, its largest side 2, whatever the file's units");
    ui.checkbox(&mut mesh.file_materials, "Materials from the file")
        .on_hover_text("The file's own materials (MTL, glTF base colour), part by part; off: the Material panel's");
}

fn mesh_normals_label(normals: MeshNormals) -> &'static str {
    match normals {
        MeshNormals::File => "From the file",
        MeshNormals::Smooth => "Smooth",
        MeshNormals::Flat => "Flat",
    }
}

fn object_ui(ui: &mut Ui, object: &mut Object, index: usize, quad_budget: u64) {
    ui.strong(format!("{} {}", object.shape.kind().label(), index + 1));
    match &mut object.shape {
        Shape::Plane { size } => {
            ui.horizontal(|ui| {
                ui.label("Size").on_hover_text("Along x and z");
                for (axis, side) in ["x", "z"].into_iter().zip(size.iter_mut()) {
                    number(ui, side, 2, |side| {
                        DragValue::new(side)
                            .speed(0.05)
                            .range(0.01..=1000.0)
                            .prefix(format!("{axis} "))
                    });
                }
            });
        }
        Shape::Sphere { radius } => {
            labelled(ui, "Radius", "The sphere's radius", |ui| {
                number(ui, radius, 2, |r| {
                    DragValue::new(r).speed(0.01).range(0.001..=1000.0)
                })
            });
        }
        Shape::Torus {
            major_radius,
            minor_radius,
        } => {
            labelled(
                ui,
                "Ring radius",
                "From the centre to the middle of the tube",
                |ui| {
                    number(ui, major_radius, 2, |r| {
                        DragValue::new(r).speed(0.01).range(0.001..=1000.0)
                    })
                },
            );
            labelled(ui, "Tube radius", "The tube's own radius", |ui| {
                number(ui, minor_radius, 2, |r| {
                    DragValue::new(r).speed(0.01).range(0.001..=1000.0)
                })
            });
        }
        Shape::Teapot { size } => {
            labelled(ui, "Size", "1 gives a body of radius 1", |ui| {
                number(ui, size, 2, |s| {
                    DragValue::new(s).speed(0.01).range(0.001..=1000.0)
                })
            });
        }
        Shape::Mesh(mesh) => mesh_ui(ui, mesh),
    }
    let kind = object.shape.kind();
    if kind.grids() > 0 {
        let min = kind.min_segments();
        ui.horizontal(|ui| {
            let hover = match kind.grids() {
                1 => "Tessellation: quads along s and along t. More is smoother (and Gouraud closer to Phong)".to_string(),
                n => format!("Tessellation of each of its {n} patches: quads along s and along t"),
            };
            ui.label("Segments").on_hover_text(&hover);
            ui.add(DragValue::new(&mut object.segments[0]).range(min[0]..=2048).prefix("s ")).on_hover_text(&hover);
            ui.add(DragValue::new(&mut object.segments[1]).range(min[1]..=2048).prefix("t ")).on_hover_text(&hover);
        });
        // Within the scene's limit on quads: t gives way.
        let grids = kind.grids();
        let [s, t] = &mut object.segments;
        if grids * *s as u64 * *t as u64 > quad_budget {
            *t = ((quad_budget / (grids * *s as u64)) as u32).max(min[1]);
        }
    }
    vec3(
        ui,
        "Position",
        "Where the object's centre is",
        &mut object.position,
        0.05,
    );
    vec3(
        ui,
        "Rotation°",
        "Turns about x, then y, then z, in degrees (or Ctrl-drag it in the view)",
        &mut object.rotation_deg,
        1.0,
    );
    vec3(
        ui,
        "Scale",
        "Stretch along x, y, z",
        &mut object.scale,
        0.01,
    );
    object.scale = object.scale.max(Vec3::splat(0.001));
    labelled(
        ui,
        "Opacity",
        "The course's u_opacity: 1 is opaque, lower blends with what is behind",
        |ui| ui.add(Slider::new(&mut object.opacity, 0.0..=1.0)),
    );
}

/// Ka, Kd or Ks: three numbers 0..1 and a swatch of the colour they make.
fn reflectance_values(ui: &mut Ui, what: &str, k: &mut Vec3) {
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
        .on_hover_text(format!("{what} ({channel}), 0..1"));
    }
    let Srgb([r, g, b]) = Srgb::from_linear(k.to_array());
    let (rect, _) = ui.allocate_exact_size(egui::vec2(14.0, 14.0), egui::Sense::hover());
    ui.painter()
        .rect_filled(rect, 2.0, egui::Color32::from_rgb(r, g, b));
}

/// A preset's swatch: a small ball lit by a white light from the upper left, its colour from
/// the preset's Ka, Kd and Ks at a few points of the sphere (the CPU formula, C white).
fn preset_swatch(ui: &mut Ui, preset: Preset) {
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
                .on_hover_text("Turn off \"Materials from the file\" (in Objects)")
                .clicked()
            {
                mesh.file_materials = false;
            }
        });
    }
    ui.horizontal(|ui| {
        ui.label("Surface C")
            .on_hover_text("The surface colour C: a colour, a texture or a checkerboard");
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
            .on_hover_text("Load a PNG or JPEG, or drop one on the view")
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
                ui.label("Texture").on_hover_text("Mapped by (s, t)");
                ui.monospace(path.as_str());
                if ui.button("Load texture…").clicked() {
                    action = Some(PanelAction::LoadTexture(index));
                }
            });
            ui.horizontal(|ui| {
                let hover =
                    "How many times the texture repeats across the surface along s and t (1: once)";
                ui.label("Repeat").on_hover_text(hover);
                for (axis, repeat) in ["s", "t"]
                    .into_iter()
                    .zip(object.material.uv_scale.iter_mut())
                {
                    number(ui, repeat, 2, |r| {
                        DragValue::new(r)
                            .speed(0.05)
                            .range(MIN_UV_SCALE..=MAX_UV_SCALE)
                            .prefix(format!("{axis} "))
                    })
                    .on_hover_text(format!("{hover} ({axis})"));
                }
            });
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
                    .on_hover_text("How many checks along s and along t");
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
    let m = &mut object.material;
    ui.horizontal(|ui| {
        let label = ui.label("Preset").on_hover_text(
            "Ka, Kd, Ks and n from the classic OpenGL material table (teapots.c, Kilgard 1994); C becomes white",
        );
        let current = m.matching_preset();
        let text = current.map_or("custom".to_string(), Preset::label);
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
            .on_hover_text("Ka = Kd = Ks = 1, n 20: the course's material (the surface kept)")
            .clicked()
        {
            let surface = std::mem::take(&mut m.surface);
            *m = Material::of(surface);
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
            ui.label(what).on_hover_text(hover);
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
    action
}

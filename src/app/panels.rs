//! The panels: every field of the scene, each control labelled and explained in the course's
//! terms. They edit the scene in place; the app records edits for undo.

use egui::{DragValue, Slider, SliderClamping, Ui};
use glam::Vec3;

use crate::compare::{self, Arrangement, Compare};
use crate::scene::{
    Checker, ColorSpace, Material, NormalSource, Object, Scene, Shading, Shape, ShapeKind, Srgb,
    Srgba,
};

/// What a panel asks the app to do beyond editing the scene.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PanelAction {
    /// Pick a texture file for this object.
    LoadTexture(usize),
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
    labelled(ui, label, hover, |ui| {
        egui::color_picker::color_edit_button_srgb(ui, &mut colour.0)
    })
}

fn vec3(ui: &mut Ui, label: &str, hover: &str, v: &mut Vec3, speed: f64) {
    ui.horizontal(|ui| {
        ui.label(label).on_hover_text(hover);
        for (axis, value) in ["x", "y", "z"]
            .into_iter()
            .zip([&mut v.x, &mut v.y, &mut v.z])
        {
            ui.add(
                DragValue::new(value)
                    .speed(speed)
                    .prefix(format!("{axis} ")),
            )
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
        ui.add(DragValue::new(exponent).speed(0.5).range(0.001..=f32::MAX))
            .labelled_by(label.id)
            .on_hover_text(format!("{hover}; type any value above 0"));
    });
}

/// Light: La, Ld, Ls, n, position, attenuation. With `per_pane` (compare mode) the exponent is
/// each pane's and this one is shown disabled.
pub fn light_ui(ui: &mut Ui, scene: &mut Scene, per_pane: bool) {
    let light = &mut scene.light;
    colour(
        ui,
        "Ambient La",
        "La, the ambient light: lights every surface evenly, facing the light or not",
        &mut light.ambient,
    );
    colour(
        ui,
        "Diffuse Ld",
        "Ld, the diffuse light: brightest where the surface faces the light (N·L)",
        &mut light.diffuse,
    );
    colour(
        ui,
        "Specular Ls",
        "Ls, the specular light: the highlight where the light's reflection meets the eye (R·V)",
        &mut light.specular,
    );
    ui.add_enabled_ui(!per_pane, |ui| {
        exponent_row(ui, "Exponent n", &mut light.exponent);
    })
    .response
    .on_disabled_hover_text("Compare mode: each pane has its own exponent (Compare panel)");
    vec3(
        ui,
        "Position",
        "Where the point light is, in world space (or drag its marker in the view)",
        &mut light.position,
        0.05,
    );
    ui.horizontal(|ui| {
        let hover = "att = 1 / (kc + kl·d + kq·d·d), d the distance to the light: kc constant, kl linear, kq quadratic";
        ui.label("Attenuation").on_hover_text(hover);
        let [kc, kl, kq] = &mut light.attenuation;
        for (name, k) in [("kc", kc), ("kl", kl), ("kq", kq)] {
            ui.add(DragValue::new(k).speed(0.005).range(0.0..=1000.0).prefix(format!("{name} ")))
                .on_hover_text(hover);
        }
    });
    // att needs a denominator above 0: keep kc + kl + kq from all reaching 0.
    if light.attenuation.iter().sum::<f32>() <= 0.0 {
        light.attenuation[0] = 0.001;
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

/// Compare mode: on or off, how many panes and how they sit, and each pane's exponent, mode
/// and any light value of its own, colour-keyed to the pane.
pub fn compare_ui(ui: &mut Ui, compare: &mut Compare, light: &crate::scene::Light) {
    ui.checkbox(&mut compare.on, "Compare panes").on_hover_text(
        "Split the view into panes that share the scene, camera and light, each with its own exponent and shading",
    );
    if !compare.on {
        return;
    }
    {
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
            ui.horizontal_wrapped(|ui| {
                for (what, own, shared) in [
                    ("La", &mut pane.ambient, light.ambient),
                    ("Ld", &mut pane.diffuse, light.diffuse),
                    ("Ls", &mut pane.specular, light.specular),
                ] {
                    let mut on = own.is_some();
                    if ui
                        .checkbox(&mut on, format!("{name} own {what}"))
                        .on_hover_text(format!("This pane's own {what} instead of the light's"))
                        .changed()
                    {
                        *own = on.then_some(shared);
                    }
                    if let Some(c) = own {
                        egui::color_picker::color_edit_button_srgb(ui, &mut c.0);
                    }
                }
            });
            let mut on = pane.position.is_some();
            if ui
                .checkbox(&mut on, format!("{name} own light position"))
                .on_hover_text("This pane's light sits elsewhere (drag its marker in the pane)")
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
                ui.horizontal(|ui| {
                    for (name, k) in ["kc", "kl", "kq"].into_iter().zip(k.iter_mut()) {
                        ui.add(
                            DragValue::new(k)
                                .speed(0.005)
                                .range(0.0..=1000.0)
                                .prefix(format!("{name} ")),
                        );
                    }
                });
                // att needs a denominator above 0.
                if k.iter().sum::<f32>() <= 0.0 {
                    k[0] = 0.001;
                }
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
        ui.add(
            DragValue::new(&mut camera.near)
                .speed(0.01)
                .range(0.001..=1000.0)
                .prefix("near "),
        );
        let near = camera.near;
        ui.add(
            DragValue::new(&mut camera.far)
                .speed(0.5)
                .range(near * 1.01..=1.0e6)
                .prefix("far "),
        );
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
    ui.horizontal(|ui| {
        for &kind in ShapeKind::ALL {
            let [s, t] = kind.default_segments();
            let fits = !full && s as u64 * t as u64 <= budget;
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
                    .push(Object::new(kind, Vec3::ZERO, Material::default()));
                action = Some(PanelAction::Select(scene.objects.len() - 1));
            }
        }
    });
    if let Some(i) = selected.filter(|&i| i < scene.objects.len()) {
        ui.separator();
        // The quads this object may have: what the others leave of the scene's limit.
        let others = scene.quads() - scene.objects[i].quads();
        let budget = crate::limits::MAX_SCENE_QUADS.saturating_sub(others);
        if let Some(a) = object_ui(ui, &mut scene.objects[i], i, budget) {
            action = Some(a);
        }
    }
    action
}

fn object_ui(
    ui: &mut Ui,
    object: &mut Object,
    index: usize,
    quad_budget: u64,
) -> Option<PanelAction> {
    let mut action = None;
    ui.strong(format!("{} {}", object.shape.kind().label(), index + 1));
    match &mut object.shape {
        Shape::Plane { size } => {
            ui.horizontal(|ui| {
                ui.label("Size").on_hover_text("Along x and z");
                ui.add(
                    DragValue::new(&mut size[0])
                        .speed(0.05)
                        .range(0.01..=1000.0)
                        .prefix("x "),
                );
                ui.add(
                    DragValue::new(&mut size[1])
                        .speed(0.05)
                        .range(0.01..=1000.0)
                        .prefix("z "),
                );
            });
        }
        Shape::Sphere { radius } => {
            labelled(ui, "Radius", "The sphere's radius", |ui| {
                ui.add(DragValue::new(radius).speed(0.01).range(0.001..=1000.0))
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
                    ui.add(
                        DragValue::new(major_radius)
                            .speed(0.01)
                            .range(0.001..=1000.0),
                    )
                },
            );
            labelled(ui, "Tube radius", "The tube's own radius", |ui| {
                ui.add(
                    DragValue::new(minor_radius)
                        .speed(0.01)
                        .range(0.001..=1000.0),
                )
            });
        }
    }
    let min = object.shape.kind().min_segments();
    ui.horizontal(|ui| {
        let hover = "Tessellation: quads along s and along t. More is smoother (and Gouraud closer to Phong)";
        ui.label("Segments").on_hover_text(hover);
        ui.add(DragValue::new(&mut object.segments[0]).range(min[0]..=2048).prefix("s ")).on_hover_text(hover);
        ui.add(DragValue::new(&mut object.segments[1]).range(min[1]..=2048).prefix("t ")).on_hover_text(hover);
    });
    // Within the scene's limit on quads: t gives way.
    let [s, t] = &mut object.segments;
    if *s as u64 * *t as u64 > quad_budget {
        *t = ((quad_budget / *s as u64) as u32).max(min[1]);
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

    ui.horizontal(|ui| {
        ui.label("Material").on_hover_text("The surface colour C");
        let is = |m: &Material| match m {
            Material::Color(_) => 0,
            Material::Texture(_) => 1,
            Material::Checker(_) => 2,
        };
        let current = is(&object.material);
        if ui.selectable_label(current == 0, "colour").clicked() && current != 0 {
            object.material = Material::default();
        }
        if ui
            .selectable_label(current == 1, "texture")
            .on_hover_text("Load a PNG or JPEG, or drop one on the view")
            .clicked()
        {
            action = Some(PanelAction::LoadTexture(index));
        }
        if ui.selectable_label(current == 2, "checker").clicked() && current != 2 {
            object.material = Material::Checker(Checker::default());
        }
    });
    match &mut object.material {
        Material::Color(c) => {
            colour(ui, "Colour C", "The surface colour", c);
        }
        Material::Texture(path) => {
            ui.horizontal(|ui| {
                ui.label("Texture").on_hover_text("Mapped by (s, t)");
                ui.monospace(path.as_str());
                if ui.button("Load texture…").clicked() {
                    action = Some(PanelAction::LoadTexture(index));
                }
            });
        }
        Material::Checker(checker) => {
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
    action
}

//! The Objects panel: the list, adding and removing, the selected object's fields.

use egui::{DragValue, Slider, Ui};
use glam::Vec3;

use super::PanelAction;
use super::widgets::{Hint, labelled, number, vec3};
use crate::scene::{MeshFile, MeshNormals, Object, Scene, Shape, ShapeKind, Surface};

/// One line per object (select, show or hide), the selected one's fields in full, and buttons
/// to add or remove objects.
/// `aspect` is the view's: a new object is placed where it is seen. Returns what the app is
/// asked to do, and where the add buttons' row starts (the app keeps it under the pointer).
pub fn objects_ui(
    ui: &mut Ui,
    scene: &mut Scene,
    selected: Option<usize>,
    aspect: f32,
) -> (Option<PanelAction>, f32) {
    let mut action = None;
    let mut remove = None;
    for (i, object) in scene.objects.iter_mut().enumerate() {
        ui.horizontal(|ui| {
            let name = format!("{} {}", object.shape.kind().label(), i + 1);
            ui.checkbox(&mut object.visible, "")
                .hint(ui, format!("Show or hide {name}"))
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
                .hint(ui, "Select (or click it in the view)")
                .clicked()
            {
                action = Some(PanelAction::Select(i));
            }
            if ui
                .small_button("Remove")
                .hint(ui, format!("Remove {name} (Ctrl+Z brings it back)"))
                .clicked()
            {
                remove = Some((i, name));
            }
        });
    }
    if let Some((i, name)) = remove {
        scene.objects.remove(i);
        return (Some(PanelAction::Removed(name)), ui.cursor().top());
    }
    let buttons_at = ui.cursor().top();
    let full = scene.objects.len() >= crate::limits::MAX_OBJECTS;
    let budget = crate::limits::MAX_SCENE_QUADS.saturating_sub(scene.quads());
    // Wrapped: five buttons would widen the panel (and shrink the view).
    ui.horizontal_wrapped(|ui| {
        for &kind in ShapeKind::ALL {
            if kind == ShapeKind::Mesh {
                if ui
                    .add_enabled(!full, egui::Button::new("+ Mesh…"))
                    .hint(
                        ui,
                        "Add an OBJ, .gltf or .glb file (or drop one on the window)",
                    )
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
                .hint(ui, "Add one in view, where it touches no other object")
                .on_disabled_hover_text(format!(
                    "A scene has at most {} objects and {} quads in all",
                    crate::limits::MAX_OBJECTS,
                    crate::limits::MAX_SCENE_QUADS
                ))
                .clicked()
            {
                let place = scene.free_place(&kind.default_shape(), aspect);
                scene
                    .objects
                    .push(Object::new(kind, place, Surface::default()));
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
    (action, buttons_at)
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
    ui.checkbox(&mut mesh.fit, "Fit to a unit size").hint(
        ui,
        "Centred on its position, its largest side 2, whatever the file's units",
    );
    ui.checkbox(&mut mesh.file_materials, "Materials from the file")
        .hint(ui, "The file's own materials (MTL, glTF base colour), part by part; off: the Material panel's");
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
                ui.label("Size").hint(ui, "Along x and z");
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
            ui.label("Segments").hint(ui, &hover);
            ui.add(DragValue::new(&mut object.segments[0]).range(min[0]..=2048).prefix("s ")).hint(ui, &hover);
            ui.add(DragValue::new(&mut object.segments[1]).range(min[1]..=2048).prefix("t ")).hint(ui, &hover);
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

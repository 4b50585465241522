//! The sweep dialog: a field to vary across (and optionally one down), their values, the cell
//! size; checked as it is typed, rendered in the background into the gallery.

use egui::{Color32, DragValue, Ui};

use crate::scene::Scene;
use crate::sweep::{SweepSpec, Vary};

/// Fields people sweep most, with values to start from.
const COMMON: [(&str, &str); 14] = [
    ("exponent", "1,4,16,64,256"),
    // The course's Phong beside its normalized forms and GGX.
    (
        "shading",
        "phong,phong_normalized,blinn_phong_normalized,ggx",
    ),
    ("color_space", "linear,gamma"),
    ("normals", "finite_difference,analytic"),
    ("light.ambient", "#202020,#646464,#a0a0a0"),
    ("light.diffuse", "#ffffff,#ff8080,#80a0ff"),
    ("light.specular", "#ffffff,#ffd080,#404040"),
    ("light.position", "10,0,10;0,10,0;-10,5,5"),
    ("light.attenuation", "1,0,0;1,0.1,0;1,0,0.02"),
    ("camera.fov_y_deg", "30,45,60"),
    ("objects.1.material.preset", "brass,gold,chrome,ruby,jade"),
    ("objects.1.material.shininess", "5,20,80,320"),
    ("objects.1.material.roughness", "0.05,0.15,0.4,1"),
    ("lights.0.on", "true,false"),
];

/// What the dialog holds between frames.
#[derive(Clone, Debug, PartialEq)]
pub struct SweepDialog {
    pub open: bool,
    pub across_field: String,
    pub across_values: String,
    /// Empty: one row only.
    pub down_field: String,
    pub down_values: String,
    pub cell: [u32; 2],
}

impl Default for SweepDialog {
    fn default() -> SweepDialog {
        SweepDialog {
            open: false,
            across_field: "exponent".into(),
            across_values: COMMON[0].1.into(),
            down_field: "shading".into(),
            down_values: "phong,blinn_phong".into(),
            cell: [320, 240],
        }
    }
}

impl SweepDialog {
    /// The spec the dialog describes, or the one line that says what is wrong.
    pub fn spec(&self, scene: &Scene, msaa: u32) -> Result<SweepSpec, String> {
        let vary = |field: &str, values: &str| {
            Vary::parse(&format!("{}={}", field.trim(), values), scene).map_err(|e| e.to_string())
        };
        let spec = SweepSpec {
            across: vary(&self.across_field, &self.across_values)?,
            down: if self.down_field.trim().is_empty() {
                None
            } else {
                Some(vary(&self.down_field, &self.down_values)?)
            },
            cell: self.cell,
            msaa,
            wrap: None,
            title: Default::default(),
        };
        spec.check().map_err(|e| e.to_string())?;
        Ok(spec)
    }
}

/// What the dialog asks for this frame.
pub enum Request {
    Render(SweepSpec),
    Cancel,
}

/// The dialog's window. `progress`: the share done of a job under way, if any.
pub fn show(
    ctx: &egui::Context,
    dialog: &mut SweepDialog,
    scene: &Scene,
    msaa: u32,
    comparing: bool,
    progress: Option<f32>,
) -> Option<Request> {
    let mut request = None;
    let mut open = dialog.open;
    egui::Window::new("Sweep")
        .open(&mut open)
        .resizable(false)
        .show(ctx, |ui| {
            ui.label(
                "A contact sheet: the scene rendered with each value, labelled, into the gallery.",
            );
            field_row(
                ui,
                "Across",
                &mut dialog.across_field,
                &mut dialog.across_values,
                false,
            );
            field_row(
                ui,
                "Down",
                &mut dialog.down_field,
                &mut dialog.down_values,
                true,
            );
            ui.horizontal(|ui| {
                ui.label("Cell");
                ui.add(
                    DragValue::new(&mut dialog.cell[0])
                        .range(16..=4096)
                        .prefix("W "),
                );
                ui.add(
                    DragValue::new(&mut dialog.cell[1])
                        .range(16..=4096)
                        .prefix("H "),
                );
            });
            ui.weak(
                "Values are separated by commas; a list field (a position) takes ; between values.",
            );
            if comparing {
                ui.weak("The sweep varies the scene itself, not the compare panes.");
            }
            let spec = dialog.spec(scene, msaa);
            match (&spec, progress) {
                (_, Some(share)) => {
                    ui.horizontal(|ui| {
                        ui.add(
                            egui::ProgressBar::new(share)
                                .show_percentage()
                                .desired_width(180.0),
                        );
                        if ui.button("Cancel").clicked() {
                            request = Some(Request::Cancel);
                        }
                    });
                }
                (Ok(spec), None) => {
                    let summary = format!(
                        "{} × {} cells of {}x{}",
                        spec.columns(),
                        spec.rows(),
                        spec.cell[0],
                        spec.cell[1]
                    );
                    ui.horizontal(|ui| {
                        if ui.button("Render sweep").clicked() {
                            request = Some(Request::Render(spec.clone()));
                        }
                        ui.weak(summary);
                    });
                }
                (Err(e), None) => {
                    ui.add_enabled(false, egui::Button::new("Render sweep"));
                    ui.colored_label(Color32::from_rgb(255, 110, 100), e);
                }
            }
        });
    dialog.open = open;
    request
}

/// A field (typed, or picked from the common ones, which fills in example values) and its
/// values.
fn field_row(ui: &mut Ui, what: &str, field: &mut String, values: &mut String, optional: bool) {
    ui.horizontal(|ui| {
        let label = ui.label(format!("{what} field"));
        ui.add(
            egui::TextEdit::singleline(field)
                .desired_width(130.0)
                .hint_text(if optional { "(none)" } else { "exponent" }),
        )
        .labelled_by(label.id);
        let common = ui.label("or");
        egui::ComboBox::from_id_salt((what, "common fields"))
            .selected_text("a common one…")
            .show_ui(ui, |ui| {
                if optional && ui.selectable_label(field.is_empty(), "(none)").clicked() {
                    field.clear();
                    values.clear();
                }
                for (name, example) in COMMON {
                    if ui.selectable_label(field == name, name).clicked() {
                        *field = name.to_string();
                        *values = example.to_string();
                    }
                }
            })
            .response
            .labelled_by(common.id);
    });
    ui.horizontal(|ui| {
        let label = ui.label(format!("{what} values"));
        ui.add(egui::TextEdit::singleline(values).desired_width(260.0))
            .labelled_by(label.id);
    });
}

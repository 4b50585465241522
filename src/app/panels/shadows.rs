//! The Shadows panel: the selected light's shadow map, how it is made and read (its size, its
//! filter, the three biases), the diagnostic view that colours acne and the lit gap at a
//! contact, and a picture of the map itself.

use egui::{Color32, Slider, Ui};

use super::widgets::{Hint, labelled, slider_row};
use crate::scene::{LightKind, MAX_MAP_SIZE, Scene, Shadow, ShadowFilter};

/// The map sizes offered (the file takes any power of two from 16).
const MAP_SIZES: [u32; 6] = [256, 512, 1024, 2048, 4096, 8192];

/// What the panel asks of the app: to show the map's picture (it has the GPU).
pub struct ShadowsShown {
    /// The light whose map is to be shown, when its picture is open.
    pub show_map_of: Option<usize>,
}

/// The shadow fields of light `selected` (the Lights panel's), and the diagnostic view.
pub fn shadows_ui(ui: &mut Ui, scene: &mut Scene, selected: usize) -> ShadowsShown {
    let mut shown = ShadowsShown { show_map_of: None };
    let Some(light) = scene.lights.get_mut(selected) else {
        ui.weak("No light: add one in Lights");
        return shown;
    };
    let title = light.title(selected);
    ui.label(format!("{title} (select another in Lights)"));
    ui.checkbox(&mut light.shadows, "Casts shadows").hint(
        ui,
        "Objects between a point and this light keep its diffuse and specular light off the \
         point: in their shadow only its ambient term is left. A map of depths seen from the \
         light says what is nearest it",
    );
    if !light.shadows {
        ui.weak("Off: this light reaches every surface facing it, as in the course");
        return shown;
    }
    let kind = light.kind;
    let shadow = &mut light.shadow;
    let per = match kind {
        LightKind::Point => " (each of the cube's six faces)",
        LightKind::Directional | LightKind::Spot => "",
    };
    labelled(
        ui,
        "Map size",
        &format!(
            "Texels a side of the shadow map{per}: larger is sharper and costs more memory and time"
        ),
        |ui| {
            egui::ComboBox::from_id_salt("shadow map size")
                .selected_text(format!("{0}×{0}", shadow.map_size))
                .show_ui(ui, |ui| {
                    for size in MAP_SIZES.into_iter().filter(|&s| s <= MAX_MAP_SIZE) {
                        ui.selectable_value(&mut shadow.map_size, size, format!("{size}×{size}"));
                    }
                })
                .response
        },
    );
    reading_ui(ui, "", shadow);
    ui.horizontal(|ui| {
        let defaults = Shadow::default();
        let at_defaults = (shadow.bias, shadow.slope_bias, shadow.normal_bias)
            == (defaults.bias, defaults.slope_bias, defaults.normal_bias);
        if ui
            .add_enabled(!at_defaults, egui::Button::new("Default biases"))
            .hint(ui, "Bias 0.0005, slope bias 1.5, normal bias 0.02: no acne on the course's floor, and a lit gap under 2 texels where an object stands on it")
            .clicked()
        {
            shadow.bias = defaults.bias;
            shadow.slope_bias = defaults.slope_bias;
            shadow.normal_bias = defaults.normal_bias;
        }
        if ui
            .add_enabled(shadow.bias > 0.0 || shadow.slope_bias > 0.0 || shadow.normal_bias > 0.0, egui::Button::new("No bias"))
            .hint(ui, "Every bias 0: see the acne they are there for")
            .clicked()
        {
            shadow.bias = 0.0;
            shadow.slope_bias = 0.0;
            shadow.normal_bias = 0.0;
        }
    });
    ui.checkbox(&mut scene.shadow_diagnostic, "Show acne and gaps").hint(
        ui,
        "The lit modes show what the shadow maps do instead of the picture: red where a surface \
         shadows itself (acne: raise a bias), orange where something stands in front but the \
         biases let the light through (the lit gap at a contact: lower them), blue in shadow, \
         grey lit",
    );
    if scene.shadow_diagnostic {
        ui.horizontal_wrapped(|ui| {
            for (colour, words) in [
                (Color32::from_rgb(230, 20, 20), "acne"),
                (Color32::from_rgb(255, 153, 0), "lit gap"),
                (Color32::from_rgb(20, 30, 90), "shadow"),
                (Color32::from_gray(217), "lit"),
            ] {
                ui.colored_label(colour, "■");
                ui.label(words);
            }
        });
    }
    egui::CollapsingHeader::new("Depth map")
        .id_salt("shadow depth map")
        .default_open(false)
        .show(ui, |ui| {
            ui.weak(match kind {
                LightKind::Point => {
                    "The six faces of the cube around the light, unfolded (+Y above, −X +Z +X −Z \
                     across, −Y below): near dark, far light"
                }
                LightKind::Directional => {
                    "Seen along the light over a box around the scene: near dark, far light"
                }
                LightKind::Spot => "Seen from the spot within its outer cone: near dark, far light",
            });
            shown.show_map_of = Some(selected);
        });
    shown
}

/// How a shadow map is read: its filter and three biases (a compare pane's own too, `name`
/// before each label: "B shadow ").
pub(super) fn reading_ui(ui: &mut Ui, name: &str, shadow: &mut Shadow) {
    labelled(
        ui,
        &format!("{name}Filter"),
        "How the map is read: one texel (hard edges, in steps of a texel), or the share of lit \
         texels around the point (soft edges, as wide as the taps reach)",
        |ui| {
            egui::ComboBox::from_id_salt(("shadow filter", name))
                .selected_text(shadow.filter.label())
                .show_ui(ui, |ui| {
                    for &filter in ShadowFilter::ALL {
                        ui.selectable_value(&mut shadow.filter, filter, filter.label());
                    }
                })
                .response
        },
    );
    let max = crate::scene::MAX_SHADOW_BIAS;
    slider_row(
        ui,
        &format!("{name}Bias"),
        "A constant depth offset, as a share of the map's depth range: too little and surfaces \
         shadow themselves (acne), too much and shadows leave their objects (peter-panning)",
        &mut shadow.bias,
        5,
        |v| {
            Slider::new(v, 0.0..=0.05f32.min(max))
                .logarithmic(true)
                .smallest_positive(1e-5)
        },
        |v| egui::DragValue::new(v).speed(1e-5).range(0.0..=max),
    );
    slider_row(
        ui,
        &format!("{name}Slope bias"),
        "A depth offset of this many texels' width times tan θ (θ between N and L): a surface \
         tilted from the light spans more depth across a texel",
        &mut shadow.slope_bias,
        2,
        |v| Slider::new(v, 0.0..=10.0),
        |v| {
            egui::DragValue::new(v)
                .speed(0.01)
                .range(0.0..=crate::scene::MAX_SLOPE_BIAS)
        },
    );
    slider_row(
        ui,
        &format!("{name}Normal bias"),
        "The point looked up moves this far along its normal, in scene units: off its own \
         surface, towards the light",
        &mut shadow.normal_bias,
        3,
        |v| Slider::new(v, 0.0..=0.5),
        |v| {
            egui::DragValue::new(v)
                .speed(0.001)
                .range(0.0..=crate::scene::MAX_NORMAL_BIAS)
        },
    );
}

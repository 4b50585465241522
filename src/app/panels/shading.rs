//! The Shading panel: mode, colours, normals, MSAA, viewport quality.

use egui::Ui;

use super::widgets::{Hint, slider_row};
use crate::scene::{
    ColorSpace, EXPOSURE_EV_RANGE, NormalSource, Scene, Shading, ShadingGroup, ToneMapping,
};

/// Shading mode, colour space, normal source, MSAA. With `per_pane` (compare mode) the mode is
/// each pane's and these are shown disabled.
pub fn shading_ui(ui: &mut Ui, scene: &mut Scene, msaa: &mut u32, per_pane: bool) {
    ui.add_enabled_ui(!per_pane, |ui| {
        for &group in ShadingGroup::ALL {
            ui.weak(group.label());
            egui::Grid::new(("shading modes", group.label()))
                .num_columns(3)
                .show(ui, |ui| {
                    let modes = Shading::ALL.iter().filter(|m| m.info().group == group);
                    for (i, &mode) in modes.enumerate() {
                        ui.radio_value(&mut scene.shading, mode, mode.label())
                            .hint(ui, mode.info().hover);
                        if i % 3 == 2 {
                            ui.end_row();
                        }
                    }
                });
        }
    })
    .response
    .on_disabled_hover_text("Compare mode: each pane has its own shading mode (Compare panel)");
    ui.horizontal(|ui| {
        ui.label("Colours");
        ui.radio_value(&mut scene.color_space, ColorSpace::Linear, "linear")
            .hint(
                ui,
                "Decode sRGB colours and textures, light in linear, encode once: physically right",
            );
        ui.radio_value(&mut scene.color_space, ColorSpace::Gamma, "gamma")
            .hint(
                ui,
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
        .hint(
            ui,
            "The course's way: N = −(dpos/ds × dpos/dt), by small differences",
        );
        ui.radio_value(&mut scene.normals, NormalSource::Analytic, "analytic")
            .hint(ui, "The exact normal of the surface");
    });
    exposure_row(ui, "Exposure EV", &mut scene.exposure_ev);
    tone_mapping_row(ui, "Tone mapping", "tone mapping", &mut scene.tone_mapping);
    ui.checkbox(&mut scene.false_colour, "False colour (EV)")
        .hint(ui, FALSE_COLOUR_HOVER);
    ui.horizontal(|ui| {
        ui.label("MSAA");
        ui.radio_value(msaa, 1, "1×")
            .hint(ui, "One sample a pixel: edges are jagged");
        ui.radio_value(msaa, 4, "4×")
            .hint(ui, "Four samples a pixel: smooth edges");
    });
}

pub(super) const EXPOSURE_HOVER: &str = "Stops of exposure: the lit modes' value is multiplied by \
     2^EV before tone mapping (+1 doubles it, −1 halves it). Unlit and Normals show colours as they are";

pub(super) const FALSE_COLOUR_HOVER: &str = "Show the lit value after exposure, before tone \
     mapping, as its luminance in stops from 1.0: one colour a stop (the legend is in the view's \
     corner), white stripes where a channel passed 1";

/// The exposure in stops: a slider from −10 to 10 and its number.
pub(super) fn exposure_row(ui: &mut Ui, label: &str, ev: &mut f32) {
    slider_row(
        ui,
        label,
        EXPOSURE_HOVER,
        ev,
        1,
        |ev| egui::Slider::new(ev, EXPOSURE_EV_RANGE).step_by(0.1),
        |ev| {
            egui::DragValue::new(ev)
                .speed(0.05)
                .range(EXPOSURE_EV_RANGE)
        },
    );
}

/// The tone mapper: what takes the exposed value, which may pass 1, into the picture's 0..1.
pub(super) fn tone_mapping_row(ui: &mut Ui, label: &str, salt: &str, tone: &mut ToneMapping) {
    let hover = "What takes the lit value (after exposure), which may pass 1, into the 0..1 a \
                 picture holds. None clamps, as the course does";
    ui.horizontal(|ui| {
        let name = ui.label(label).hint(ui, hover);
        egui::ComboBox::from_id_salt(salt)
            .selected_text(tone.label())
            .show_ui(ui, |ui| {
                for &t in ToneMapping::ALL {
                    ui.selectable_value(tone, t, t.label()).hint(ui, t.hover());
                }
            })
            .response
            .labelled_by(name.id)
            .hint(ui, hover);
    });
}

/// The viewport's quality while something moves, and the frame-time readout.
pub fn viewport_quality_ui(
    ui: &mut Ui,
    quality: &mut crate::app::quality::ViewportQuality,
    show_frame_time: &mut bool,
) {
    use crate::app::quality::ViewportQuality;
    ui.horizontal(|ui| {
        ui.label("Viewport quality").hint(ui,
            "Adaptive: while a drag or a slider moves the scene, the view is drawn cheaper (MSAA 1, then fewer pixels) to keep up, and in full once it is still. Pictures are always full quality",
        );
        for &q in <ViewportQuality as strum::VariantArray>::VARIANTS {
            ui.radio_value(quality, q, q.label());
        }
    });
    ui.checkbox(show_frame_time, "Frame time").hint(
        ui,
        "The last frame's time and the quality it was drawn at, in the view's corner",
    );
}

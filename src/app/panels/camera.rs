//! The Camera panel.

use egui::{DragValue, Slider, Ui};

use super::widgets::{Hint, hex_field, labelled, number, vec3};
use crate::scene::{Scene, Srgba};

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
            .hint(ui, "Nothing nearer than near or farther than far is drawn");
        number(ui, &mut camera.near, 3, |near| {
            DragValue::new(near)
                .speed(0.01)
                .range(0.001..=1000.0)
                .prefix("near ")
        });
        // Far stays within what the depth buffer can tell apart: near moved down takes it along.
        let near = camera.near;
        let farthest = (near * crate::scene::MAX_FAR_OVER_NEAR).min(1.0e6);
        camera.far = camera.far.min(farthest);
        number(ui, &mut camera.far, 1, |far| {
            DragValue::new(far)
                .speed(0.5)
                .range(near * 1.01..=farthest)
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
        hex_field(ui, "Background", &mut scene.background);
        response
    });
}

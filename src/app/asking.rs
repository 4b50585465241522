//! A picture opened in the window that asks for more than its scene's values (a shader of its
//! own, files outside its folder: [`crate::picture::asks`]): a picture may come from anyone, so
//! the window says what it asks and opens it only as the user answers.

/// What the user answers.
enum Answer {
    /// Open it with everything it asks for.
    Trust,
    /// Open it with the shader in use (its files are all in its folder).
    WithoutShader,
    Cancel,
}

impl super::Workbench {
    /// The question, while a picture waits for its answer.
    pub(super) fn asking_ui(&mut self, ctx: &egui::Context) {
        let Some(opened) = &self.asking else { return };
        let path = opened.path().to_path_buf();
        let asks = opened.asks.clone();
        let mut answer = None;
        egui::Modal::new(egui::Id::unique("lightbench picture asks")).show(ctx, |ui| {
            ui.set_max_width(560.0);
            ui.heading("This picture asks for more than its scene");
            ui.label(format!(
                "{} may come from anyone, and opening it as it asks would:",
                path.display()
            ));
            for line in asks.lines(&path) {
                ui.label(format!("• {line}"));
            }
            ui.add_space(6.0);
            ui.horizontal(|ui| {
                let trust = match (&asks.shader, asks.outside.is_empty()) {
                    (Some(_), true) => "Open with its shader",
                    (Some(_), false) => "Open with its shader and files",
                    (None, _) => "Open, reading those files",
                };
                if ui
                    .button(trust)
                    .on_hover_text("You trust where the picture came from")
                    .clicked()
                {
                    answer = Some(Answer::Trust);
                }
                if asks.shader.is_some()
                    && asks.outside.is_empty()
                    && ui
                        .button("Open with the shader in use")
                        .on_hover_text("Its scene, drawn as the window draws now")
                        .clicked()
                {
                    answer = Some(Answer::WithoutShader);
                }
                if ui.button("Cancel").clicked() || ui.input(|i| i.key_pressed(egui::Key::Escape)) {
                    answer = Some(Answer::Cancel);
                }
            });
        });
        let Some(answer) = answer else { return };
        let Some(mut opened) = self.asking.take() else {
            return;
        };
        let shader = std::mem::take(&mut opened.asks).shader;
        match answer {
            Answer::Trust => {
                if let (Some(shader), Some(gpu)) = (shader, self.gpu.clone()) {
                    self.shader_lab.use_picture_shader(&path, shader, &gpu, ctx);
                }
                self.open(opened);
            }
            Answer::WithoutShader => self.open(opened),
            Answer::Cancel => self.report(Ok(format!("Did not open {}", path.display()))),
        }
    }
}

//! Compare mode: the same scene, camera and lights in 2 to 4 panes, each with its own specular
//! exponent and shading mode (and, if wanted, its own material preset or reflectances, and its
//! own colours or position for the first light). The window shows the panes side by side or
//! 2×2; a picture of them is one image with each pane labelled.

mod pane;

use image::RgbaImage;
use serde::{Deserialize, Serialize};

use crate::capture::{self, CaptureError, CaptureSettings, Control};
use crate::render::Renderer;
use crate::scene::edit::EditError;
use crate::scene::{Scene, Shading};

use crate::text::Font;
pub use pane::{
    ATTENUATION, COLOURS, EXPOSURE, FALSE_COLOUR, KA, KD, KS, LA, LD, LIGHT_INTENSITY,
    LIGHT_POSITION, LS, MAX_PANES, NAMES, PRESET, Pane, ROUGHNESS, SHADING, SHADOW_BIAS,
    SHADOW_FILTER, SHADOW_NORMAL_BIAS, SHADOW_SLOPE_BIAS, SHININESS, TONE_MAPPING, trim_number,
};

/// The widest vertical field of view a narrow pane is given.
const MAX_FRAMED_FOV_DEG: f32 = 170.0;

/// How the panes share the viewport.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Arrangement {
    #[default]
    SideBySide,
    /// Two rows of two (with three panes, the last place stays empty).
    Grid,
}

/// How a pane narrower than the whole view frames the scene.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Framing {
    /// The objects as large as the pane allows: the camera's own vertical field of view where
    /// every object the whole view shows across (the ground and backdrops aside) fits, else
    /// widened just enough for them, up to [`Framing::KeepWidth`].
    #[default]
    Fit,
    /// As the whole view does: the same horizontal field of view, more seen above and below
    /// (the window's framing before `fit`; its pictures keep it).
    KeepWidth,
    /// The camera's vertical field of view, cropped at the sides: how compare pictures were
    /// framed before `framing` was stored (those pictures keep it).
    Crop,
}

impl Framing {
    /// What a compare setting stored without a `framing` had.
    fn before_it_was_stored() -> Framing {
        Framing::Crop
    }
}

/// Compare mode's settings: on or off, the panes, their arrangement.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Compare {
    pub on: bool,
    pub panes: Vec<Pane>,
    pub arrangement: Arrangement,
    /// Pictures and sessions from before it was stored crop; new compare settings keep width.
    #[serde(default = "Framing::before_it_was_stored")]
    pub framing: Framing,
    /// The object whose material the panes set; None for every object.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub object: Option<usize>,
}

impl Default for Compare {
    /// Two panes, a broad and a tight highlight.
    fn default() -> Compare {
        Compare {
            on: false,
            panes: vec![
                Pane::new(10.0, Shading::Phong),
                Pane::new(100.0, Shading::Phong),
            ],
            arrangement: Arrangement::SideBySide,
            framing: Framing::Fit,
            object: None,
        }
    }
}

/// Why panes (read from a picture, a session or the command line) cannot be shown.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum CompareError {
    #[error("{0} panes, 2 to {MAX_PANES} allowed")]
    Count(usize),
    #[error("the panes compare object {object}, and the scene has {count} (numbered from 0)")]
    NoObject { object: usize, count: usize },
    #[error("pane {name}: {source}")]
    Pane {
        name: &'static str,
        source: EditError,
    },
}

/// The models the "Models" panes compare, one a pane: the course's, its normalized forms and
/// GGX.
pub const MODELS: [Shading; 4] = [
    Shading::Phong,
    Shading::PhongNormalized,
    Shading::BlinnPhongNormalized,
    Shading::Ggx,
];

/// Exponents new panes start with, each a step sharper.
const NEW_PANE_EXPONENTS: [f32; 4] = [10.0, 100.0, 400.0, 1000.0];

impl Compare {
    /// Four panes, one a model of [`MODELS`], all at exponent `n` (so on one material), in the
    /// 2 × 2 grid.
    pub fn set_models(&mut self, n: f32) {
        self.panes = MODELS.iter().map(|&m| Pane::new(n, m)).collect();
        self.arrangement = Arrangement::Grid;
    }

    /// 2 to 4 panes: new ones start from the last, with a sharper exponent. Going from two
    /// panes to more lays them out in the 2 × 2 grid (side by side, a third or fourth pane is
    /// too narrow to show the scene); the arrangement can be changed back.
    pub fn set_count(&mut self, count: usize) {
        let count = count.clamp(2, MAX_PANES);
        if self.panes.len() <= 2 && count > 2 {
            self.arrangement = Arrangement::Grid;
        }
        while self.panes.len() < count {
            let mut pane = self.panes.last().cloned().unwrap_or_default();
            pane.set(SHININESS, Some(NEW_PANE_EXPONENTS[self.panes.len()]));
            self.panes.push(pane);
        }
        self.panes.truncate(count);
    }

    /// 2 to 4 panes, each of which makes a valid scene of `scene` (its exponent, its own
    /// light values): what panes read from a picture must pass.
    pub fn check(&self, scene: &Scene) -> Result<(), CompareError> {
        let count = self.panes.len();
        if !(2..=MAX_PANES).contains(&count) {
            return Err(CompareError::Count(count));
        }
        if let Some(object) = self.object
            && object >= scene.objects.len()
        {
            return Err(CompareError::NoObject {
                object,
                count: scene.objects.len(),
            });
        }
        for (pane, name) in self.panes.iter().zip(NAMES) {
            pane.scene(scene, self.object)
                .map_err(|source| CompareError::Pane { name, source })?;
        }
        Ok(())
    }

    /// The scene as pane `i` shows it. Panes are checked when they are read
    /// ([`Compare::check`]) and the window sets only values a scene takes; one that still makes
    /// no scene (an object it named removed since) shows the scene as it is, and says so once.
    pub fn pane_scene(&self, i: usize, base: &Scene) -> Scene {
        let Some(pane) = self.panes.get(i) else {
            return base.clone();
        };
        pane.scene(base, self.object).unwrap_or_else(|e| {
            log::warn!("pane {}: {e}", NAMES[i % MAX_PANES]);
            base.clone()
        })
    }

    /// The scene pane `i` shows in a view (or picture) of `whole` pixels: its own values, and,
    /// where the pane is narrower than the whole, the camera's vertical field of view widened
    /// as its [`Framing`] says (to fit the objects, or to see as far across as the whole).
    pub fn framed_scene(&self, i: usize, base: &Scene, whole: [u32; 2]) -> Scene {
        self.frame(i, self.pane_scene(i, base), whole)
    }

    /// Pane `i`'s `scene` framed for a view (or picture) of `whole` pixels (see
    /// [`Compare::framed_scene`]).
    pub fn frame(&self, i: usize, mut scene: Scene, whole: [u32; 2]) -> Scene {
        let Some([_, _, w, h]) = self.boxes(whole[0], whole[1]).get(i).copied() else {
            return scene;
        };
        let whole_aspect = whole[0].max(1) as f32 / whole[1].max(1) as f32;
        let pane_aspect = w as f32 / h as f32;
        if pane_aspect >= whole_aspect {
            return scene;
        }
        // tan of half the vertical field of view: the camera's, and the one that sees as far
        // across as the whole view.
        let half = (scene.camera.fov_y_deg.to_radians() / 2.0).tan();
        let keep_width = half * whole_aspect / pane_aspect;
        let framed = match self.framing {
            Framing::Crop => return scene,
            Framing::KeepWidth => keep_width,
            Framing::Fit => match objects_across(&scene) {
                Some(across) => {
                    (across.min(half * whole_aspect) / pane_aspect).clamp(half, keep_width)
                }
                None => keep_width,
            },
        };
        // Below 180°, as a camera must be (a sliver of a pane sees what it can).
        scene.camera.fov_y_deg = (2.0 * framed.atan()).to_degrees().min(MAX_FRAMED_FOV_DEG);
        scene
    }

    /// Columns × rows of the arrangement.
    pub fn grid(&self) -> (u32, u32) {
        let count = self.panes.len().max(1) as u32;
        match self.arrangement {
            Arrangement::Grid if count > 2 => (2, 2),
            _ => (count, 1),
        }
    }

    /// Each pane's box in a `width`×`height` image, in whole pixels: [x, y, w, h]. Columns and
    /// rows share out the pixels; a pane has at least 1×1.
    pub fn boxes(&self, width: u32, height: u32) -> Vec<[u32; 4]> {
        let (columns, rows) = self.grid();
        let edges =
            |size: u32, parts: u32| -> Vec<u32> { (0..=parts).map(|i| size * i / parts).collect() };
        let (xs, ys) = (edges(width, columns), edges(height, rows));
        (0..self.panes.len() as u32)
            .map(|i| {
                let (c, r) = (i % columns, i / columns);
                let (x, y) = (xs[c as usize], ys[r as usize]);
                [
                    x,
                    y,
                    (xs[c as usize + 1] - x).max(1),
                    (ys[r as usize + 1] - y).max(1),
                ]
            })
            .collect()
    }
}

/// A picture of every pane, `settings`' size in all, each pane labelled in its colour in its
/// top-left corner (text drawn by lightbench, sized to the picture).
pub async fn render_picture(
    renderer: &mut Renderer,
    scene: &Scene,
    base_dir: &std::path::Path,
    compare: &Compare,
    settings: &CaptureSettings,
    control: &mut Control<'_>,
) -> Result<RgbaImage, CaptureError> {
    settings.check()?;
    crate::limits::check_in_memory(
        settings.width,
        settings.height,
        crate::limits::COMPOSED_BYTES_PER_PIXEL,
        "picture of the panes",
        "choose a smaller size",
    )?;
    // A 2 × 2 grid of three panes leaves a place empty: dark, or clear when transparent.
    let empty = if settings.transparent {
        [0, 0, 0, 0]
    } else {
        [24, 24, 27, 255]
    };
    let mut picture = RgbaImage::from_pixel(settings.width, settings.height, image::Rgba(empty));
    let font = Font::default();
    let boxes = compare.boxes(settings.width, settings.height);
    let px = (settings.height as f32 / 40.0).clamp(12.0, 64.0).round();
    for (i, (pane, [x, y, w, h])) in compare.panes.iter().zip(&boxes).enumerate() {
        let pane_settings = CaptureSettings {
            width: *w,
            height: *h,
            ..settings.clone()
        };
        let mut image = capture::capture_quietly(
            renderer,
            &compare.framed_scene(i, scene, [settings.width, settings.height]),
            base_dir,
            &pane_settings,
        )
        .await?;
        // Drawn on the pane's own image: a label longer than the pane is cut at its edge.
        draw_label(&font, &mut image, px, &pane.label(i), COLOURS[i]);
        image::imageops::replace(&mut picture, &image, *x as i64, *y as i64);
        (control.progress)((i + 1) as f32 / boxes.len() as f32);
        if control.cancel.load(std::sync::atomic::Ordering::Relaxed) {
            return Err(CaptureError::Cancelled);
        }
        control.breathe().await;
    }
    Ok(picture)
}

/// A pane's label: its text in the pane's colour on a dark plate, a key-coloured bar on top.
fn draw_label(font: &Font, image: &mut RgbaImage, px: f32, text: &str, colour: [u8; 3]) {
    let (w, h) = image.dimensions();
    let pad = (px / 3.0).ceil() as u32;
    let plate_w = ((font.width(text, px) as u32) + 2 * pad).min(w);
    let plate_h = ((font.line_height(px) as u32) + 2 * pad).min(h);
    for y in 0..plate_h {
        for x in 0..plate_w {
            let p = image.get_pixel_mut(x, y);
            for c in &mut p.0[..3] {
                *c = (*c as u32 * 2 / 5) as u8;
            }
            p.0[3] = 255;
        }
    }
    let bar = ((px / 8.0).ceil() as u32).min(h);
    for y in 0..bar {
        for x in 0..w {
            image.put_pixel(x, y, image::Rgba([colour[0], colour[1], colour[2], 255]));
        }
    }
    font.draw(image, pad as f32, pad as f32, px, text, colour);
}

/// How far across the scene's objects reach as the camera sees them: the largest |x| / depth of
/// the corners of their boxes in front of it (tan of the half-angle), the ground and backdrops
/// (flat boxes) and hidden objects aside; None where nothing is left.
fn objects_across(scene: &Scene) -> Option<f32> {
    let view = scene.camera.view_from_world();
    scene
        .objects
        .iter()
        .filter(|o| o.visible)
        .filter(|o| {
            let half = o.shape.half_extents();
            half.min_element() > half.max_element() * 0.01
        })
        .flat_map(|o| o.world_corners())
        .map(|corner| view.transform_point3(corner))
        .filter(|v| -v.z > scene.camera.near)
        .map(|v| v.x.abs() / -v.z)
        .reduce(f32::max)
}

//! The Shadows panel's picture of a light's depth map: drawn by a view of its own on the shared
//! GPU cache (as the inspector's pixel is), read back and shown in grey, near dark and far
//! light; a point light's six faces unfolded as a cross. Read again only when the map was
//! drawn again (its light or what it sees changed).

use std::path::Path;
use std::sync::Arc;

use crate::render::{GpuCache, Renderer, ShadowMapDepths};
use crate::scene::{LightKind, Scene};

/// The side of the picture of one map (a face of a point light's cube) in the panel.
pub const SHOWN_SIDE: u32 = 192;

#[derive(Default)]
pub struct ShadowMapView {
    renderer: Option<Renderer>,
    /// What the picture shows: the light (by its index), its map's size, and the view's map
    /// passes when it was read.
    key: Option<(usize, u32, u64)>,
    texture: Option<egui::TextureHandle>,
    /// The scene it was drawn for.
    scene: Option<Scene>,
    /// Why there is no picture, in a person's words.
    pub message: Option<String>,
}

impl ShadowMapView {
    /// The picture of light `light`'s map in `scene`, made again when its map was drawn again;
    /// None while it cannot be (no GPU, a mesh still being read, the light casts none).
    pub fn texture(
        &mut self,
        ctx: &egui::Context,
        cache: Option<&Arc<GpuCache>>,
        scene: &Scene,
        base_dir: &Path,
        light: usize,
    ) -> Option<&egui::TextureHandle> {
        let Some(cache) = cache else {
            self.message = Some("No GPU: no map to show".into());
            return None;
        };
        let on = scene.lights.get(light).filter(|l| l.on && l.shadows)?;
        let Some(place) = scene.drawn_place(light) else {
            self.message = Some("Only the first 8 lights that are on are drawn".into());
            return None;
        };
        // Nothing changed since the last frame: the picture stands.
        if self.scene.as_ref() == Some(scene) && self.key.is_some_and(|k| k.0 == light) {
            return self.texture.as_ref();
        }
        let renderer = self.renderer.get_or_insert_with(|| Renderer::on(cache));
        if !renderer.ready(scene, base_dir) {
            return self.texture.as_ref();
        }
        self.scene = Some(scene.clone());
        // A one-pixel render draws the maps whose light or geometry changed, and only them.
        let drawn = renderer
            .prepare(scene, base_dir)
            .and_then(|()| renderer.new_target(1, 1, 1, crate::render::Pixels::Display))
            .and_then(|target| renderer.submit_render(scene, &target));
        if let Err(e) = drawn {
            self.message = Some(format!("the map cannot be drawn: {e}"));
            return None;
        }
        let key = (light, on.shadow.map_size, renderer.shadow_passes());
        if self.key != Some(key) || self.texture.is_none() {
            match renderer.read_shadow_map(place, None) {
                Ok(Some(depths)) => {
                    let size = on.shadow.map_size;
                    let image = picture(&depths, size, on.kind);
                    self.texture =
                        Some(ctx.load_texture("shadow map", image, egui::TextureOptions::NEAREST));
                    self.message = None;
                }
                Ok(None) => self.texture = None,
                Err(e) => {
                    self.message = Some(format!("the map cannot be read: {e}"));
                    self.texture = None;
                }
            }
            self.key = Some(key);
        }
        self.texture.as_ref()
    }
}

/// The map in grey: depth 0 (at the light, or the near side of a directional light's box)
/// black, 1 (nothing seen) white, each layer shrunk to [`SHOWN_SIDE`] by taking its nearest
/// depth in each cell (so a thin caster stays in the picture). A point light's faces as a
/// cross: +Y above, −X +Z +X −Z across, −Y below.
pub fn picture(depths: &ShadowMapDepths, map_size: u32, kind: LightKind) -> egui::ColorImage {
    let side = SHOWN_SIDE.min(map_size);
    let cell = map_size / side;
    let face = |layer: usize| -> Vec<u8> {
        let mut out = vec![0u8; (side * side) as usize];
        for y in 0..side {
            for x in 0..side {
                let mut nearest = 1.0f32;
                for dy in 0..cell {
                    for dx in 0..cell {
                        nearest = nearest.min(depths.at(layer, x * cell + dx, y * cell + dy));
                    }
                }
                out[(y * side + x) as usize] = (nearest.clamp(0.0, 1.0).sqrt() * 255.0) as u8;
            }
        }
        out
    };
    let (columns, rows, places): (u32, u32, Vec<(usize, u32, u32)>) = match kind {
        LightKind::Directional | LightKind::Spot => (1, 1, vec![(0, 0, 0)]),
        // +X 0, −X 1, +Y 2, −Y 3, +Z 4, −Z 5.
        LightKind::Point => (
            4,
            3,
            vec![
                (2, 1, 0),
                (1, 0, 1),
                (4, 1, 1),
                (0, 2, 1),
                (5, 3, 1),
                (3, 1, 2),
            ],
        ),
    };
    let (w, h) = (columns * side, rows * side);
    let mut image =
        egui::ColorImage::filled([w as usize, h as usize], egui::Color32::from_gray(40));
    for (layer, column, row) in places {
        let grey = face(layer);
        for y in 0..side {
            for x in 0..side {
                let v = grey[(y * side + x) as usize];
                let at = ((row * side + y) * w + column * side + x) as usize;
                image.pixels[at] = egui::Color32::from_gray(v);
            }
        }
    }
    image
}

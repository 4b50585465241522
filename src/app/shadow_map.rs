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
    /// The map being read ([`crate::guard::Soon`]: at once but on the browser's WebGPU), the
    /// renderer coming back with it.
    reading: Option<Reading>,
}

/// A map being read, for the picture's key, of a light of `kind` with maps of `size`.
struct Reading {
    key: (usize, u32, u64),
    size: u32,
    kind: LightKind,
    soon: crate::guard::Soon<(
        Renderer,
        Result<Option<ShadowMapDepths>, crate::render::RenderError>,
    )>,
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
        if let Some(reading) = &mut self.reading {
            match reading.soon.take() {
                Some((renderer, read)) => {
                    let reading = self.reading.take().expect("looked at above");
                    self.renderer = Some(renderer);
                    self.take_up(ctx, &reading, read);
                }
                // The picture before stands while the map is read.
                None => return self.texture.as_ref(),
            }
        }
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
            let renderer = self.renderer.take().expect("made above");
            let work = async move {
                let read = renderer.read_shadow_map(place, None).await;
                (renderer, read)
            };
            let wake = ctx.clone();
            let mut reading = Reading {
                key,
                size: on.shadow.map_size,
                kind: on.kind,
                soon: crate::guard::Soon::start(work, move || wake.request_repaint()),
            };
            match reading.soon.take() {
                Some((renderer, read)) => {
                    self.renderer = Some(renderer);
                    self.take_up(ctx, &reading, read);
                }
                None => self.reading = Some(reading),
            }
        }
        self.texture.as_ref()
    }

    /// The picture of a map read.
    fn take_up(
        &mut self,
        ctx: &egui::Context,
        reading: &Reading,
        read: Result<Option<ShadowMapDepths>, crate::render::RenderError>,
    ) {
        match read {
            Ok(Some(depths)) => {
                let image = picture(&depths, reading.size, reading.kind);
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
        self.key = Some(reading.key);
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

//! Captures: a scene rendered at any size, beyond the device's texture limit in tiles (each
//! with its own offset projection), supersampled, with an opaque or transparent background,
//! handed on row band by row band. What a picture file is (metadata, PNG, previews) is the
//! `picture` module's.

use std::path::Path;
use std::sync::atomic::{AtomicBool, Ordering};

use image::RgbaImage;
use serde::{Deserialize, Serialize};

use crate::limits::MAX_PICTURE_SIDE;
use crate::render::{Pixels, RenderError, Renderer, Target, uniforms, unpremultiply};
use crate::scene::Scene;

/// The default side of a tile, in rendered pixels (before supersampling is filtered down).
pub const DEFAULT_TILE: u32 = 2048;

/// The side of the window's pictures' tiles: the default; a quarter of its pixels in the web
/// page, where a tile's draw holds the page (one thread: 0.5 s for 2048 on llvmpipe). The
/// picture keeps its tile, so `render --from` splits it the same way.
pub const WINDOW_TILE: u32 = if cfg!(target_arch = "wasm32") {
    1024
} else {
    DEFAULT_TILE
};

/// How a capture is made.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CaptureSettings {
    pub width: u32,
    pub height: u32,
    /// Rendered at this many times the size, then box-filtered down: 1, 2 or 4.
    pub supersample: u32,
    /// Samples a pixel on the GPU: 1 or 4.
    pub msaa: u32,
    /// Alpha 0 where no object is, instead of the scene's background.
    pub transparent: bool,
    /// The side of a tile, in rendered pixels (at most the device's limit is used). Kept so a
    /// capture renders again exactly as it was split.
    pub tile: u32,
}

#[derive(Debug, thiserror::Error)]
pub enum CaptureError {
    #[error("impossible size {width}x{height}: each side must be 1 to {MAX_PICTURE_SIDE}")]
    Size { width: u32, height: u32 },
    #[error("supersampling must be 1, 2 or 4, got {0}")]
    Supersample(u32),
    #[error("a tile must be at least 16 pixels, got {0}")]
    Tile(u32),
    #[error("MSAA must be 1 or 4, got {0}")]
    Msaa(u32),
    #[error(transparent)]
    Render(#[from] RenderError),
    #[error(transparent)]
    TooLarge(#[from] crate::limits::TooLargeForMemory),
    #[error("cancelled")]
    Cancelled,
}

impl CaptureSettings {
    pub fn check(&self) -> Result<(), CaptureError> {
        if self.width == 0
            || self.height == 0
            || self.width > MAX_PICTURE_SIDE
            || self.height > MAX_PICTURE_SIDE
        {
            return Err(CaptureError::Size {
                width: self.width,
                height: self.height,
            });
        }
        if !matches!(self.supersample, 1 | 2 | 4) {
            return Err(CaptureError::Supersample(self.supersample));
        }
        if self.tile < 16 {
            return Err(CaptureError::Tile(self.tile));
        }
        if !matches!(self.msaa, 1 | 4) {
            return Err(CaptureError::Msaa(self.msaa));
        }
        // The page writes a PNG into its memory: it is a picture held whole there.
        #[cfg(target_arch = "wasm32")]
        crate::limits::check_in_memory(
            self.width,
            self.height,
            crate::limits::RGBA_BYTES_PER_PIXEL,
            "picture in the web page",
            "take a smaller one (the page keeps its files in its memory), or use lightbench on the desktop",
        )?;
        Ok(())
    }
}

/// One tile of the rendered (supersampled) image: where it is and its size, in rendered pixels.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Tile {
    pub x: u32,
    pub y: u32,
    pub width: u32,
    pub height: u32,
}

/// Pixels rendered around each tile and thrown away: the rasterizer clips triangles at a
/// render target's edges, and the new vertices it makes there move edges by a hair; with the
/// margin, that happens outside the pixels kept.
pub const TILE_MARGIN: u32 = 16;

/// Splits a `width`×`height` rendered image into bands of tiles no larger than `side`, each
/// side a multiple of `multiple`. Captures use a multiple of the supersampling factor (no tile
/// straddles an output pixel) and of 2: the GPU shades pixels in 2×2 quads for texture
/// derivatives, and quads that line up across tiles pick the same mipmap levels.
pub fn tiles(width: u32, height: u32, side: u32, multiple: u32) -> Vec<Vec<Tile>> {
    let side = (side / multiple).max(1) * multiple;
    (0..height.div_ceil(side))
        .map(|row| {
            let y = row * side;
            (0..width.div_ceil(side))
                .map(|column| {
                    let x = column * side;
                    Tile {
                        x,
                        y,
                        width: side.min(width - x),
                        height: side.min(height - y),
                    }
                })
                .collect()
        })
        .collect()
}

/// What a capture's bands hold: bytes as PNG files show them, or radiance (half floats, as the
/// target holds it: a band of a 16384-pixel-wide capture is 256 MiB) as EXR files keep it.
pub trait Sample: Copy + Default {
    /// The target's pixels rendered for this kind of sample.
    const PIXELS: Pixels;
    /// What a box of samples sums into.
    type Sum: Copy + Default + std::ops::AddAssign;
    /// The target's samples as rendered (premultiplied), RGBA, row after row.
    fn read(
        renderer: &Renderer,
        target: &Target,
    ) -> impl std::future::Future<Output = Result<Vec<Self>, RenderError>>;
    fn widen(self) -> Self::Sum;
    fn mean(sum: Self::Sum, count: u32) -> Self;
    /// A finished band, before it is handed on: bytes become straight alpha (what PNG files
    /// hold) and `tap` sees them; radiance stays premultiplied (what EXR files hold).
    fn finish(band: &mut [Self], tap: &mut dyn FnMut(&[u8]));
}

impl Sample for u8 {
    const PIXELS: Pixels = Pixels::Display;
    type Sum = u32;
    async fn read(renderer: &Renderer, target: &Target) -> Result<Vec<u8>, RenderError> {
        Ok(renderer.read_premultiplied(target).await?.into_raw())
    }
    fn widen(self) -> u32 {
        self as u32
    }
    fn mean(sum: u32, count: u32) -> u8 {
        ((sum + count / 2) / count) as u8
    }
    fn finish(band: &mut [u8], tap: &mut dyn FnMut(&[u8])) {
        unpremultiply(band);
        tap(band);
    }
}

impl Sample for half::f16 {
    const PIXELS: Pixels = Pixels::Radiance;
    type Sum = f32;
    async fn read(renderer: &Renderer, target: &Target) -> Result<Vec<half::f16>, RenderError> {
        renderer.read_radiance(target).await
    }
    fn widen(self) -> f32 {
        self.to_f32()
    }
    fn mean(sum: f32, count: u32) -> half::f16 {
        half::f16::from_f32(sum / count as f32)
    }
    fn finish(_: &mut [half::f16], _: &mut dyn FnMut(&[u8])) {}
}

/// The `width`×`height` rectangle at (`x`, `y`) of RGBA `pixels` `full_width` wide.
fn crop<T: Copy>(pixels: &[T], full_width: u32, [x, y, width, height]: [u32; 4]) -> Vec<T> {
    let mut out = Vec::with_capacity(width as usize * height as usize * 4);
    for row in y..y + height {
        let at = (row * full_width + x) as usize * 4;
        out.extend_from_slice(&pixels[at..at + width as usize * 4]);
    }
    out
}

/// Averages `factor`×`factor` blocks of premultiplied RGBA: the supersampling filter.
fn box_filter<T: Sample>(
    pixels: &[T],
    width: u32,
    height: u32,
    factor: u32,
) -> std::borrow::Cow<'_, [T]>
where
    [T]: ToOwned<Owned = Vec<T>>,
{
    if factor == 1 {
        return pixels.into();
    }
    let (out_w, out_h) = (width / factor, height / factor);
    let mut out = vec![T::default(); (out_w * out_h * 4) as usize];
    let n = factor * factor;
    for y in 0..out_h {
        for x in 0..out_w {
            let mut sum = [T::Sum::default(); 4];
            for dy in 0..factor {
                let row = ((y * factor + dy) * width + x * factor) as usize * 4;
                for dx in 0..factor as usize {
                    for c in 0..4 {
                        sum[c] += pixels[row + dx * 4 + c].widen();
                    }
                }
            }
            let at = ((y * out_w + x) * 4) as usize;
            for c in 0..4 {
                out[at + c] = T::mean(sum[c], n);
            }
        }
    }
    out.into()
}

/// How a running capture is followed and stopped: `progress` gets the share done after each
/// tile; setting `cancel` stops it before the next tile.
pub struct Control<'a> {
    pub cancel: &'a AtomicBool,
    pub progress: &'a mut dyn FnMut(f32),
    /// Sees every finished band of output rows (straight RGBA), e.g. to make a preview.
    pub tap: &'a mut dyn FnMut(&[u8]),
    /// Where the web page draws between tiles, cells and panes (its one thread).
    pub pace: crate::guard::Pace,
}

impl Control<'_> {
    /// Not cancellable, reporting nothing, never waiting.
    pub fn quiet<R>(work: impl FnOnce(&mut Control<'_>) -> R) -> R {
        work(&mut Control {
            cancel: &AtomicBool::new(false),
            progress: &mut |_| {},
            tap: &mut |_| {},
            pace: crate::guard::Pace::never(),
        })
    }

    /// Between two steps of the work: see [`crate::guard::Pace`].
    pub async fn breathe(&mut self) {
        self.pace.breathe().await
    }
}

/// What a capture measured, stage by stage (seconds).
#[derive(Clone, Copy, Debug, Default)]
pub struct CaptureTimes {
    pub render: f64,
    pub readback: f64,
    pub encode: f64,
    pub write: f64,
    pub tiles: usize,
}

/// Renders `scene` as `settings` say and hands each finished band of output rows (RGBA,
/// `settings.width` wide: bytes with straight alpha, or premultiplied radiance, as
/// [`Sample::finish`] says) to `rows`, top to bottom.
/// `rows` may fail with an error of its own (writing a file, say). A step a tile: the web
/// page draws between them ([`Control::breathe`]).
pub async fn render_bands<T: Sample, E: From<CaptureError>>(
    renderer: &mut Renderer,
    scene: &Scene,
    base_dir: &Path,
    settings: &CaptureSettings,
    control: &mut Control<'_>,
    rows: &mut dyn FnMut(&[T]) -> Result<(), E>,
    times: &mut CaptureTimes,
) -> Result<(), E> {
    settings.check()?;
    let ss = settings.supersample;
    let (width, height) = (settings.width * ss, settings.height * ss);
    let mut scene = scene.clone();
    if settings.transparent {
        scene.background.0[3] = 0;
    }
    renderer
        .prepare(&scene, base_dir)
        .map_err(CaptureError::from)?;
    let bands = tiles(
        width,
        height,
        settings
            .tile
            .min(renderer.max_texture_side() - 2 * TILE_MARGIN),
        ss.max(2),
    );
    let total: usize = bands.iter().map(Vec::len).sum();
    // A single tile is the whole image: no neighbour to agree with, no margin.
    let m = if total > 1 { TILE_MARGIN } else { 0 };
    let mut done = 0;
    let mut target = None;
    let out_width = settings.width as usize;
    for band in bands {
        let band_height = (band[0].height / ss) as usize;
        let mut band_pixels = vec![T::default(); out_width * band_height * 4];
        for tile in band {
            if control.cancel.load(Ordering::Relaxed) {
                return Err(CaptureError::Cancelled.into());
            }
            let started = web_time::Instant::now();
            let (target_w, target_h) = (tile.width + 2 * m, tile.height + 2 * m);
            // One target for every tile of its size (all but the last column and row): memory
            // stays that of one tile, however many there are.
            if target
                .as_ref()
                .is_none_or(|t: &crate::render::Target| [t.width, t.height] != [target_w, target_h])
            {
                drop(target.take());
                target = Some(
                    renderer
                        .new_target(target_w, target_h, settings.msaa, T::PIXELS)
                        .map_err(CaptureError::from)?,
                );
            }
            let target = target.as_ref().expect("made above");
            let view = uniforms::View::tile(
                &scene,
                width,
                height,
                [tile.x as i32 - m as i32, tile.y as i32 - m as i32],
                [target_w, target_h],
            );
            renderer
                .submit_render_view(&scene, target, &view)
                .map_err(CaptureError::from)?;
            times.render += started.elapsed().as_secs_f64();
            let started = web_time::Instant::now();
            let pixels = T::read(renderer, target)
                .await
                .map_err(CaptureError::from)?;
            let pixels = if m == 0 {
                pixels
            } else {
                crop(&pixels, target_w, [m, m, tile.width, tile.height])
            };
            let filtered = box_filter(&pixels, tile.width, tile.height, ss);
            let (tile_w, tile_x) = ((tile.width / ss) as usize, (tile.x / ss) as usize);
            for (row, line) in filtered.chunks_exact(tile_w * 4).enumerate() {
                let at = (row * out_width + tile_x) * 4;
                band_pixels[at..at + tile_w * 4].copy_from_slice(line);
            }
            times.readback += started.elapsed().as_secs_f64();
            done += 1;
            times.tiles += 1;
            (control.progress)(done as f32 / total as f32);
            control.breathe().await;
        }
        T::finish(&mut band_pixels, control.tap);
        rows(&band_pixels)?;
    }
    Ok(())
}

/// Renders a capture into memory (compare's panes, sweeps' cells): not followed, not
/// cancellable, and drawing nowhere between its tiles.
pub async fn capture_quietly(
    renderer: &mut Renderer,
    scene: &Scene,
    base_dir: &Path,
    settings: &CaptureSettings,
) -> Result<RgbaImage, CaptureError> {
    let mut control = Control {
        cancel: &AtomicBool::new(false),
        progress: &mut |_| {},
        tap: &mut |_| {},
        pace: crate::guard::Pace::never(),
    };
    capture_image_with(renderer, scene, base_dir, settings, &mut control).await
}

/// [`capture_quietly`] done at once: the command line's and the tests' way.
#[cfg(not(target_arch = "wasm32"))]
pub fn capture_image(
    renderer: &mut Renderer,
    scene: &Scene,
    base_dir: &Path,
    settings: &CaptureSettings,
) -> Result<RgbaImage, CaptureError> {
    crate::guard::at_once(capture_quietly(renderer, scene, base_dir, settings))
}

/// As [`capture_quietly`], followed and cancellable (the window's captures), in steps.
pub async fn capture_image_with(
    renderer: &mut Renderer,
    scene: &Scene,
    base_dir: &Path,
    settings: &CaptureSettings,
    control: &mut Control<'_>,
) -> Result<RgbaImage, CaptureError> {
    crate::limits::check_in_memory(
        settings.width,
        settings.height,
        crate::limits::RGBA_BYTES_PER_PIXEL,
        "capture held whole",
        "write a PNG (streamed in tiles) instead",
    )?;
    let mut pixels = Vec::with_capacity(settings.width as usize * settings.height as usize * 4);
    render_bands::<u8, CaptureError>(
        renderer,
        scene,
        base_dir,
        settings,
        control,
        &mut |rows| {
            pixels.extend_from_slice(rows);
            Ok(())
        },
        &mut CaptureTimes::default(),
    )
    .await?;
    Ok(RgbaImage::from_raw(settings.width, settings.height, pixels).expect("every row arrived"))
}

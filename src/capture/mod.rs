//! Captures: a scene rendered at any size, beyond the device's texture limit in tiles (each
//! with its own offset projection), supersampled, with an opaque or transparent background,
//! streamed into a PNG row band by row band, with the scene and the settings embedded so the
//! capture can reproduce itself.

use std::io::Write;
use std::path::Path;
use std::sync::atomic::{AtomicBool, Ordering};

use image::RgbaImage;
use serde::{Deserialize, Serialize};

use crate::assets::TextureSource;
use crate::output::{ImageFormat, OutputError};
use crate::render::{RenderError, Renderer, uniforms};
use crate::scene::{Material, Scene, SceneError};

/// The PNG text chunk (iTXt) keyword that holds a capture's [`Metadata`].
pub const METADATA_KEYWORD: &str = "lightbench";
/// The largest metadata chunk read back: a scene is a few kilobytes.
pub const MAX_METADATA_BYTES: usize = 4 << 20;
/// The largest side of a capture, in pixels.
pub const MAX_SIDE: u32 = 65_536;
/// The default side of a tile, in rendered pixels (before supersampling is filtered down).
pub const DEFAULT_TILE: u32 = 2048;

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

/// What a capture's PNG carries: enough to render it again.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Metadata {
    pub lightbench_version: String,
    pub capture: CaptureSettings,
    pub scene: Scene,
    /// A contact sheet's sweep; its cells render with `capture`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sweep: Option<crate::sweep::SweepSpec>,
    /// A picture of compare mode's panes.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub compare: Option<crate::compare::Compare>,
}

#[derive(Debug, thiserror::Error)]
pub enum CaptureError {
    #[error("impossible size {width}x{height}: each side must be 1 to {MAX_SIDE}")]
    Size { width: u32, height: u32 },
    #[error("supersampling must be 1, 2 or 4, got {0}")]
    Supersample(u32),
    #[error("a tile must be at least 16 pixels, got {0}")]
    Tile(u32),
    #[error(
        "a {width}x{height} JPEG would need {gib:.1} GiB at once; write a PNG (streamed in tiles) instead"
    )]
    JpegTooLarge { width: u32, height: u32, gib: f64 },
    #[error(
        "a {width}x{height} picture of the panes would need {gib:.1} GiB at once (at most 1): choose a smaller size"
    )]
    PanesTooLarge { width: u32, height: u32, gib: f64 },
    #[error(transparent)]
    Render(#[from] RenderError),
    #[error(transparent)]
    Output(#[from] OutputError),
    #[error("cancelled")]
    Cancelled,
    #[error("{path}: {message}")]
    Metadata { path: String, message: String },
}

impl CaptureSettings {
    pub fn check(&self) -> Result<(), CaptureError> {
        if self.width == 0 || self.height == 0 || self.width > MAX_SIDE || self.height > MAX_SIDE {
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

/// The renderer's images hold premultiplied colour (the background is cleared premultiplied and
/// blending is "over"); files want straight alpha.
pub fn unpremultiply(pixels: &mut [u8]) {
    for p in pixels.chunks_exact_mut(4) {
        let a = p[3] as u32;
        if a == 0 {
            p[..3].fill(0);
        } else if a < 255 {
            for c in &mut p[..3] {
                *c = ((*c as u32 * 255 + a / 2) / a).min(255) as u8;
            }
        }
    }
}

/// Averages `factor`×`factor` blocks of premultiplied RGBA: the supersampling filter.
fn box_filter(pixels: &[u8], width: u32, height: u32, factor: u32) -> std::borrow::Cow<'_, [u8]> {
    if factor == 1 {
        return pixels.into();
    }
    let (out_w, out_h) = (width / factor, height / factor);
    let mut out = vec![0u8; (out_w * out_h * 4) as usize];
    let n = factor * factor;
    for y in 0..out_h {
        for x in 0..out_w {
            let mut sum = [0u32; 4];
            for dy in 0..factor {
                let row = ((y * factor + dy) * width + x * factor) as usize * 4;
                for dx in 0..factor as usize {
                    for c in 0..4 {
                        sum[c] += pixels[row + dx * 4 + c] as u32;
                    }
                }
            }
            let at = ((y * out_w + x) * 4) as usize;
            for c in 0..4 {
                out[at + c] = ((sum[c] + n / 2) / n) as u8;
            }
        }
    }
    out.into()
}

/// The scene as it is embedded: texture paths made absolute, so `--from` finds them anywhere.
fn portable(scene: &Scene, base_dir: &Path) -> Scene {
    let mut scene = scene.clone();
    for object in &mut scene.objects {
        if let Material::Texture(spec) = &mut object.material
            && let TextureSource::File(path) = TextureSource::resolve(spec, base_dir)
        {
            *spec = std::path::absolute(&path)
                .unwrap_or(path)
                .display()
                .to_string();
        }
    }
    scene
}

/// How a running capture is followed and stopped: `progress` gets the share done after each
/// tile; setting `cancel` stops it before the next tile.
pub struct Control<'a> {
    pub cancel: &'a AtomicBool,
    pub progress: &'a mut dyn FnMut(f32),
    /// Sees every finished band of output rows (straight RGBA), e.g. to make a preview.
    pub tap: &'a mut dyn FnMut(&[u8]),
}

impl Control<'_> {
    /// Not cancellable, reporting nothing.
    pub fn quiet<R>(work: impl FnOnce(&mut Control<'_>) -> R) -> R {
        work(&mut Control {
            cancel: &AtomicBool::new(false),
            progress: &mut |_| {},
            tap: &mut |_| {},
        })
    }
}

/// A small copy of an image made from its rows as they stream past (nearest sampling), so a
/// capture of any size gets a thumbnail without ever being whole in memory.
pub struct Preview {
    source: (u32, u32),
    pub image: RgbaImage,
    /// The next source row to arrive, and the next preview row to fill.
    source_row: u32,
    preview_row: u32,
}

impl Preview {
    /// A preview of a `width`×`height` image, fitted in `max`×`max`.
    pub fn new(width: u32, height: u32, max: u32) -> Preview {
        let scale = (max as f64 / width.max(height) as f64).min(1.0);
        let (w, h) = (
            ((width as f64 * scale).round() as u32).max(1),
            ((height as f64 * scale).round() as u32).max(1),
        );
        Preview {
            source: (width, height),
            image: RgbaImage::new(w, h),
            source_row: 0,
            preview_row: 0,
        }
    }

    /// Takes the next rows of the source, `width` pixels each.
    pub fn push(&mut self, rows: &[u8]) {
        let (width, height) = self.source;
        let (w, h) = self.image.dimensions();
        // The source row under the centre of preview row `py` (and likewise for columns).
        let source_row = |py: u32| ((2 * py as u64 + 1) * height as u64 / (2 * h as u64)) as u32;
        for line in rows.chunks_exact(width as usize * 4) {
            let y = self.source_row;
            self.source_row += 1;
            while self.preview_row < h && source_row(self.preview_row) == y {
                for px in 0..w {
                    let sx = ((2 * px as u64 + 1) * width as u64 / (2 * w as u64)) as usize;
                    let pixel = &line[sx * 4..sx * 4 + 4];
                    self.image.put_pixel(
                        px,
                        self.preview_row,
                        image::Rgba([pixel[0], pixel[1], pixel[2], pixel[3]]),
                    );
                }
                self.preview_row += 1;
            }
        }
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

/// Renders `scene` as `settings` say and hands each finished band of output rows (straight
/// RGBA, `settings.width` wide) to `rows`, top to bottom.
pub fn render_bands(
    renderer: &mut Renderer,
    scene: &Scene,
    base_dir: &Path,
    settings: &CaptureSettings,
    control: &mut Control<'_>,
    rows: &mut dyn FnMut(&[u8]) -> Result<(), CaptureError>,
    times: &mut CaptureTimes,
) -> Result<(), CaptureError> {
    settings.check()?;
    let ss = settings.supersample;
    let (width, height) = (settings.width * ss, settings.height * ss);
    let mut scene = scene.clone();
    if settings.transparent {
        scene.background.0[3] = 0;
    }
    renderer.prepare(&scene, base_dir)?;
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
    let out_width = settings.width as usize;
    for band in bands {
        let band_height = (band[0].height / ss) as usize;
        let mut band_pixels = vec![0u8; out_width * band_height * 4];
        for tile in band {
            if control.cancel.load(Ordering::Relaxed) {
                return Err(CaptureError::Cancelled);
            }
            let started = std::time::Instant::now();
            let (target_w, target_h) = (tile.width + 2 * m, tile.height + 2 * m);
            let target = renderer.new_target(target_w, target_h, settings.msaa)?;
            let view = uniforms::View::tile(
                &scene,
                width,
                height,
                [tile.x as i32 - m as i32, tile.y as i32 - m as i32],
                [target_w, target_h],
            );
            renderer.submit_render_view(&scene, &target, &view)?;
            times.render += started.elapsed().as_secs_f64();
            let started = std::time::Instant::now();
            let pixels = renderer.read_premultiplied(&target)?;
            let pixels = if m == 0 {
                pixels
            } else {
                image::imageops::crop_imm(&pixels, m, m, tile.width, tile.height).to_image()
            };
            let filtered = box_filter(pixels.as_raw(), tile.width, tile.height, ss);
            let (tile_w, tile_x) = ((tile.width / ss) as usize, (tile.x / ss) as usize);
            for (row, line) in filtered.chunks_exact(tile_w * 4).enumerate() {
                let at = (row * out_width + tile_x) * 4;
                band_pixels[at..at + tile_w * 4].copy_from_slice(line);
            }
            times.readback += started.elapsed().as_secs_f64();
            done += 1;
            times.tiles += 1;
            (control.progress)(done as f32 / total as f32);
        }
        unpremultiply(&mut band_pixels);
        (control.tap)(&band_pixels);
        rows(&band_pixels)?;
    }
    Ok(())
}

/// Renders a capture into memory (for JPEG and tests).
pub fn capture_image(
    renderer: &mut Renderer,
    scene: &Scene,
    base_dir: &Path,
    settings: &CaptureSettings,
) -> Result<RgbaImage, CaptureError> {
    Control::quiet(|control| capture_image_with(renderer, scene, base_dir, settings, control))
}

/// As [`capture_image`], followed and cancellable (the window's captures).
pub fn capture_image_with(
    renderer: &mut Renderer,
    scene: &Scene,
    base_dir: &Path,
    settings: &CaptureSettings,
    control: &mut Control<'_>,
) -> Result<RgbaImage, CaptureError> {
    let mut pixels = Vec::with_capacity(settings.width as usize * settings.height as usize * 4);
    render_bands(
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
    )?;
    Ok(RgbaImage::from_raw(settings.width, settings.height, pixels).expect("every row arrived"))
}

/// Renders a capture straight into a file: a PNG streamed band by band with the metadata
/// embedded (memory stays at one band of tiles), or a JPEG. Written whole or not at all.
pub fn capture_to_file(
    renderer: &mut Renderer,
    scene: &Scene,
    base_dir: &Path,
    settings: &CaptureSettings,
    path: &Path,
    format: ImageFormat,
    control: &mut Control<'_>,
) -> Result<CaptureTimes, CaptureError> {
    settings.check()?;
    let mut times = CaptureTimes::default();
    let metadata = metadata_for(scene, base_dir, settings);
    match format {
        ImageFormat::Jpeg { .. } => {
            check_jpeg_size(settings.width, settings.height)?;
            let image = capture_image_with(renderer, scene, base_dir, settings, control)?;
            let started = std::time::Instant::now();
            let encoded =
                crate::output::encode(&image, format).map_err(|message| OutputError::Encode {
                    path: path.display().to_string(),
                    message,
                })?;
            times.encode = started.elapsed().as_secs_f64();
            let started = std::time::Instant::now();
            crate::output::write_atomically(path, &encoded)?;
            times.write = started.elapsed().as_secs_f64();
            Ok(times)
        }
        ImageFormat::Png => {
            let write_error = |message: String| OutputError::Write {
                path: path.display().to_string(),
                message,
            };
            let mut file = crate::output::AtomicFile::create(path)?;
            {
                let mut writer = png_writer(
                    std::io::BufWriter::new(file.as_file_mut()),
                    settings.width,
                    settings.height,
                    &metadata,
                )
                .map_err(write_error)?;
                let mut stream = writer
                    .stream_writer()
                    .map_err(|e| write_error(e.to_string()))?;
                let mut encode = 0.0;
                render_bands(
                    renderer,
                    scene,
                    base_dir,
                    settings,
                    control,
                    &mut |rows| {
                        let started = std::time::Instant::now();
                        stream
                            .write_all(rows)
                            .map_err(|e| write_error(e.to_string()))?;
                        encode += started.elapsed().as_secs_f64();
                        Ok(())
                    },
                    &mut times,
                )?;
                times.encode += encode;
                let started = std::time::Instant::now();
                stream.finish().map_err(|e| write_error(e.to_string()))?;
                times.encode += started.elapsed().as_secs_f64();
            }
            let started = std::time::Instant::now();
            file.commit()?;
            times.write = started.elapsed().as_secs_f64();
            Ok(times)
        }
    }
}

/// A JPEG is encoded from the whole image in memory: at most 1 GiB of RGBA pixels.
pub fn check_jpeg_size(width: u32, height: u32) -> Result<(), CaptureError> {
    match gib_over_one(width, height) {
        Some(gib) => Err(CaptureError::JpegTooLarge { width, height, gib }),
        None => Ok(()),
    }
}

/// A picture of compare mode's panes is composed in memory: at most 1 GiB of RGBA pixels.
pub fn check_panes_size(width: u32, height: u32) -> Result<(), CaptureError> {
    match gib_over_one(width, height) {
        Some(gib) => Err(CaptureError::PanesTooLarge { width, height, gib }),
        None => Ok(()),
    }
}

/// The GiB an RGBA image of this size needs, when that is over 1.
fn gib_over_one(width: u32, height: u32) -> Option<f64> {
    let gib = width as f64 * height as f64 * 4.0 / (1u64 << 30) as f64;
    (gib > 1.0).then_some(gib)
}

/// The metadata to embed for `scene` captured with `settings`.
pub fn metadata_for(scene: &Scene, base_dir: &Path, settings: &CaptureSettings) -> Metadata {
    Metadata {
        lightbench_version: env!("CARGO_PKG_VERSION").to_string(),
        capture: settings.clone(),
        scene: portable(scene, base_dir),
        sweep: None,
        compare: None,
    }
}

/// A PNG writer for an RGBA image of `width`×`height` whose header carries `metadata`.
fn png_writer<W: Write>(
    out: W,
    width: u32,
    height: u32,
    metadata: &Metadata,
) -> Result<png::Writer<W>, String> {
    let mut encoder = png::Encoder::new(out, width, height);
    encoder.set_color(png::ColorType::Rgba);
    encoder.set_depth(png::BitDepth::Eight);
    encoder.set_compression(png::Compression::Fast);
    let json = serde_json::to_string(metadata).expect("metadata serialises");
    encoder
        .add_itxt_chunk(METADATA_KEYWORD.to_string(), json)
        .map_err(|e| e.to_string())?;
    encoder.write_header().map_err(|e| e.to_string())
}

/// A finished capture as PNG bytes, with its metadata.
pub fn png_bytes(image: &RgbaImage, metadata: &Metadata) -> Result<Vec<u8>, String> {
    let mut bytes = Vec::new();
    let mut writer = png_writer(&mut bytes, image.width(), image.height(), metadata)?;
    writer
        .write_image_data(image.as_raw())
        .map_err(|e| e.to_string())?;
    writer.finish().map_err(|e| e.to_string())?;
    Ok(bytes)
}

/// A preview of a capture's PNG (RGBA, 8 bits), fitted in `max`×`max`, read a row at a time.
pub fn preview_from_file(path: &Path, max: u32) -> Result<RgbaImage, CaptureError> {
    let error = |message: String| CaptureError::Metadata {
        path: path.display().to_string(),
        message,
    };
    let file = std::fs::File::open(path).map_err(|e| error(format!("cannot read it: {e}")))?;
    let mut reader = png::Decoder::new(std::io::BufReader::new(file))
        .read_info()
        .map_err(|e| error(format!("not a readable PNG ({e})")))?;
    let info = reader.info();
    if info.color_type != png::ColorType::Rgba || info.bit_depth != png::BitDepth::Eight {
        return Err(error("not an RGBA capture".into()));
    }
    let mut preview = Preview::new(info.width, info.height, max);
    while let Some(row) = reader
        .next_row()
        .map_err(|e| error(format!("the PNG is truncated or damaged ({e})")))?
    {
        preview.push(row.data());
    }
    Ok(preview.image)
}

/// Reads the metadata a capture carries. A PNG without it, a truncated file or an oversized
/// chunk is an error that says so.
pub fn read_metadata(path: &Path) -> Result<Metadata, CaptureError> {
    let error = |message: String| CaptureError::Metadata {
        path: path.display().to_string(),
        message,
    };
    let file = std::fs::File::open(path).map_err(|e| error(format!("cannot read it: {e}")))?;
    let mut decoder = png::Decoder::new_with_limits(
        std::io::BufReader::new(file),
        png::Limits {
            bytes: MAX_METADATA_BYTES,
        },
    );
    decoder.set_ignore_text_chunk(false);
    let mut reader = decoder.read_info().map_err(|e| match e {
        png::DecodingError::LimitsExceeded => error(format!(
            "its metadata is larger than {} MiB",
            MAX_METADATA_BYTES >> 20
        )),
        other => error(format!("not a readable PNG ({other})")),
    })?;
    let metadata_text = reader
        .info()
        .utf8_text
        .iter()
        .find(|c| c.keyword == METADATA_KEYWORD)
        .map(|chunk| chunk.get_text());
    // The image data must be whole too: read it through, a row at a time.
    loop {
        match reader.next_row() {
            Ok(Some(_)) => {}
            Ok(None) => break,
            Err(e) => return Err(error(format!("the PNG is truncated or damaged ({e})"))),
        }
    }
    let text = metadata_text
        .ok_or_else(|| error("not a lightbench capture: it carries no lightbench metadata".into()))?
        .map_err(|e| error(format!("unreadable metadata ({e})")))?;
    if text.len() > MAX_METADATA_BYTES {
        return Err(error(format!(
            "its metadata is larger than {} MiB",
            MAX_METADATA_BYTES >> 20
        )));
    }
    let metadata: Metadata = serde_json::from_str(&text)
        .map_err(|e| error(format!("malformed lightbench metadata: {e}")))?;
    metadata
        .scene
        .validate()
        .map_err(|e: SceneError| error(format!("its scene is invalid: {e}")))?;
    metadata.capture.check().map_err(|e| error(e.to_string()))?;
    Ok(metadata)
}

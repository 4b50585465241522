//! Pictures: what a picture file lightbench writes is, and making one. The metadata every PNG
//! (and EXR) carries (the scene, the capture settings, and a compare picture's panes or a
//! sheet's sweep as plain data), PNG with metadata in and out (EXR in `exr.rs`), previews, and
//! "make this picture and write it to this path" for a capture, a compare picture and a sweep
//! sheet. The command line and the gallery both call it; `capture`, `compare` and `sweep` make
//! pixels and know nothing of files.

mod openexr;
mod preview;

pub use preview::{PREVIEW_SIDE, Preview, preview_of};

use std::io::Write;
use std::path::Path;
use std::sync::Arc;

use image::RgbaImage;
use serde::{Deserialize, Serialize};

use crate::capture::{self, CaptureError, CaptureSettings, CaptureTimes, Control};
use crate::compare::Compare;
use crate::limits::{self, MAX_METADATA_BYTES};
use crate::output::{ExrFloat, ImageFormat, OutputError};
use crate::render::{GpuCache, Renderer};
use crate::scene::{Scene, SceneError};
use crate::sweep::{SweepError, SweepSpec, SweepTimes};

/// The PNG text chunk (iTXt) keyword, and the EXR header's string attribute, that holds a
/// picture's [`Metadata`].
pub const METADATA_KEYWORD: &str = "lightbench";

/// What a picture's PNG carries: enough to make it again.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Metadata {
    pub lightbench_version: String,
    pub capture: CaptureSettings,
    pub scene: Scene,
    /// A contact sheet's sweep; its cells render with `capture`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sweep: Option<SweepSpec>,
    /// A picture of compare mode's panes.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub compare: Option<Compare>,
    /// The scene shader, where it was not the built-in one (the shader lab): `--from` draws
    /// with it again.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub shader: Option<crate::render::shaders::CustomShader>,
}

impl Metadata {
    /// A capture of `scene` with `settings`; texture paths made absolute, so `--from` finds
    /// them from anywhere.
    pub fn of_capture(scene: &Scene, base_dir: &Path, settings: &CaptureSettings) -> Metadata {
        Metadata {
            lightbench_version: env!("CARGO_PKG_VERSION").to_string(),
            capture: settings.clone(),
            scene: scene.with_file_paths(base_dir, None),
            sweep: None,
            compare: None,
            shader: None,
        }
    }

    /// A picture of compare mode's panes.
    pub fn of_compare(
        scene: &Scene,
        base_dir: &Path,
        compare: &Compare,
        settings: &CaptureSettings,
    ) -> Metadata {
        Metadata {
            compare: Some(compare.clone()),
            ..Metadata::of_capture(scene, base_dir, settings)
        }
    }

    /// A contact sheet: the base scene, the cells' settings and the spec.
    pub fn of_sweep(scene: &Scene, base_dir: &Path, spec: &SweepSpec) -> Metadata {
        Metadata {
            sweep: Some(spec.clone()),
            ..Metadata::of_capture(scene, base_dir, &spec.cell_settings())
        }
    }

    /// What the picture shows, in a few words: "1280x720, no supersampling, opaque".
    pub fn describe(&self) -> String {
        let c = &self.capture;
        if let Some(spec) = &self.sweep {
            return format!(
                "a sweep of {} cells of {}x{}",
                spec.columns() * spec.rows(),
                spec.cell[0],
                spec.cell[1]
            );
        }
        if let Some(compare) = &self.compare {
            return format!("{} panes in {}x{}", compare.panes.len(), c.width, c.height);
        }
        let supersample = if c.supersample == 1 {
            "no supersampling".to_string()
        } else {
            format!("supersample {0}×{0}", c.supersample)
        };
        format!(
            "{}x{}, {supersample}, {}",
            c.width,
            c.height,
            if c.transparent {
                "transparent"
            } else {
                "opaque"
            }
        )
    }
}

/// Why a picture was not made, read or written. A cancel is its own variant.
#[derive(Debug, thiserror::Error)]
pub enum PictureError {
    #[error("cancelled")]
    Cancelled,
    #[error(transparent)]
    Capture(CaptureError),
    #[error(transparent)]
    Sweep(SweepError),
    #[error(transparent)]
    Output(#[from] OutputError),
    #[error(transparent)]
    TooLarge(#[from] limits::TooLargeForMemory),
    #[error(transparent)]
    Metadata(#[from] PngError),
    /// A picture file that cannot be used: the path, and why.
    #[error("{path}: {message}")]
    File { path: String, message: String },
}

impl From<CaptureError> for PictureError {
    fn from(e: CaptureError) -> PictureError {
        match e {
            CaptureError::Cancelled => PictureError::Cancelled,
            other => PictureError::Capture(other),
        }
    }
}

impl From<SweepError> for PictureError {
    fn from(e: SweepError) -> PictureError {
        match e {
            SweepError::Capture(CaptureError::Cancelled) => PictureError::Cancelled,
            other => PictureError::Sweep(other),
        }
    }
}

/// Renders a capture straight into a file: a PNG or an EXR streamed band by band with the
/// metadata embedded (memory stays at one band of tiles), or a JPEG. Written whole or not at
/// all.
/// Returns what each stage took and the metadata written.
pub fn write_capture(
    renderer: &mut Renderer,
    scene: &Scene,
    base_dir: &Path,
    settings: &CaptureSettings,
    path: &Path,
    format: ImageFormat,
    control: &mut Control<'_>,
) -> Result<(CaptureTimes, Metadata), PictureError> {
    settings.check()?;
    let mut times = CaptureTimes::default();
    let metadata = Metadata {
        shader: renderer.cache().custom_shader(),
        ..Metadata::of_capture(scene, base_dir, settings)
    };
    match format {
        ImageFormat::Jpeg { .. } => {
            check_jpeg_size(settings.width, settings.height)?;
            let image = capture::capture_image_with(renderer, scene, base_dir, settings, control)?;
            [times.encode, times.write] = write_whole(&image, &metadata, path, format)?;
            Ok((times, metadata))
        }
        ImageFormat::Exr { float } => {
            times = write_exr(
                renderer, scene, base_dir, settings, path, float, &metadata, control,
            )?;
            Ok((times, metadata))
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
                .map_err(|e| write_error(e.to_string()))?;
                let mut stream = writer
                    .stream_writer()
                    .map_err(|e| write_error(e.to_string()))?;
                let mut encode = 0.0;
                capture::render_bands::<u8, PictureError>(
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
            Ok((times, metadata))
        }
    }
}

/// Renders a capture's radiance into an EXR of `float`s, a block of lines at a time as the
/// bands arrive. Returns what each stage took.
#[allow(clippy::too_many_arguments)]
fn write_exr(
    renderer: &mut Renderer,
    scene: &Scene,
    base_dir: &Path,
    settings: &CaptureSettings,
    path: &Path,
    float: ExrFloat,
    metadata: &Metadata,
    control: &mut Control<'_>,
) -> Result<CaptureTimes, PictureError> {
    if !renderer.cache().draws_radiance() {
        return Err(PictureError::File {
            path: path.display().to_string(),
            message: "the scene shader in use was written before EXR captures (it has no \
                      `override RADIANCE`): write the shaders again from the shader lab, or \
                      capture a PNG"
                .into(),
        });
    }
    let json = metadata_json(metadata)?;
    let mut times = CaptureTimes::default();
    let mut file = crate::output::AtomicFile::create(path)?;
    let encode_error = |message: String| {
        PictureError::from(OutputError::Encode {
            path: path.display().to_string(),
            message,
        })
    };
    let mut encode = 0.0;
    openexr::write(
        std::io::BufWriter::new(file.as_file_mut()),
        [settings.width, settings.height],
        float,
        &json,
        |rows| {
            capture::render_bands::<half::f16, PictureError>(
                renderer,
                scene,
                base_dir,
                settings,
                control,
                &mut |band| {
                    let started = std::time::Instant::now();
                    rows(band)?;
                    encode += started.elapsed().as_secs_f64();
                    Ok(())
                },
                &mut times,
            )
        },
        encode_error,
    )?;
    times.encode += encode;
    let started = std::time::Instant::now();
    file.commit()?;
    times.write = started.elapsed().as_secs_f64();
    Ok(times)
}

/// A picture of compare mode's panes, written as one PNG (with the panes in its metadata) or
/// JPEG; the picture (the gallery previews it) and its metadata are returned.
#[allow(clippy::too_many_arguments)]
pub fn write_compare(
    renderer: &mut Renderer,
    scene: &Scene,
    base_dir: &Path,
    compare: &Compare,
    settings: &CaptureSettings,
    path: &Path,
    format: ImageFormat,
    control: &mut Control<'_>,
) -> Result<(RgbaImage, Metadata), PictureError> {
    // Refused before the work, not after.
    if let ImageFormat::Exr { .. } = format {
        return Err(exr_of_one_capture(path));
    }
    let image =
        crate::compare::render_picture(renderer, scene, base_dir, compare, settings, control)?;
    let metadata = Metadata {
        shader: renderer.cache().custom_shader(),
        ..Metadata::of_compare(scene, base_dir, compare, settings)
    };
    write_whole(&image, &metadata, path, format)?;
    Ok((image, metadata))
}

/// A contact sheet rendered on `jobs` workers sharing `cache`, written as a PNG that carries
/// its sweep and scene.
pub fn write_sweep(
    cache: &Arc<GpuCache>,
    scene: &Scene,
    base_dir: &Path,
    spec: &SweepSpec,
    jobs: usize,
    path: &Path,
    control: &mut Control<'_>,
) -> Result<(RgbaImage, SweepTimes, Metadata), PictureError> {
    let (sheet, times) = crate::sweep::render_sheet(cache, scene, base_dir, spec, jobs, control)?;
    let metadata = Metadata {
        shader: cache.custom_shader(),
        ..Metadata::of_sweep(scene, base_dir, spec)
    };
    write_whole(&sheet, &metadata, path, ImageFormat::Png)?;
    Ok((sheet, times, metadata))
}

/// Writes a picture made whole in memory: PNG with its metadata, or JPEG. Whole or not at all.
/// Returns the seconds encoding and writing took.
fn write_whole(
    image: &RgbaImage,
    metadata: &Metadata,
    path: &Path,
    format: ImageFormat,
) -> Result<[f64; 2], PictureError> {
    let encode_error = |e: &dyn std::fmt::Display| OutputError::Encode {
        path: path.display().to_string(),
        message: e.to_string(),
    };
    let started = std::time::Instant::now();
    let bytes = match format {
        ImageFormat::Png => png_bytes(image, metadata).map_err(|e| encode_error(&e))?,
        ImageFormat::Jpeg { quality } => {
            crate::output::encode_jpeg(image, quality).map_err(|e| encode_error(&e))?
        }
        ImageFormat::Exr { .. } => return Err(exr_of_one_capture(path)),
    };
    let encoded = started.elapsed().as_secs_f64();
    let started = std::time::Instant::now();
    crate::output::write_atomically(path, &bytes)?;
    Ok([encoded, started.elapsed().as_secs_f64()])
}

/// An EXR holds one capture's light: compare pictures and sweep sheets are made of labelled
/// 8-bit pictures.
fn exr_of_one_capture(path: &Path) -> PictureError {
    PictureError::File {
        path: path.display().to_string(),
        message: "an EXR holds a single capture's light: compare pictures and sweep sheets are \
                  PNG or JPEG (--single renders a compare picture's scene alone)"
            .into(),
    }
}

/// Writes picture `file` to `to`: PNG (a copy, metadata included), JPEG, or EXR (the capture
/// rendered again from its metadata on `cache`'s device, followed by `control`), by the
/// extension. Written whole or not at all.
pub fn save_copy(
    file: &Path,
    to: &Path,
    jpeg_quality: u8,
    cache: Option<&Arc<GpuCache>>,
    control: &mut Control<'_>,
) -> Result<(), PictureError> {
    match ImageFormat::from_path(to, jpeg_quality)? {
        exr @ ImageFormat::Exr { .. } => {
            let Some(cache) = cache else {
                return Err(PictureError::File {
                    path: to.display().to_string(),
                    message: "an EXR is the capture rendered again, and there is no GPU".into(),
                });
            };
            let metadata = read_metadata(file)?;
            if metadata.compare.is_some() || metadata.sweep.is_some() {
                return Err(exr_of_one_capture(to));
            }
            // Drawn with the shader the picture was: the window's own, or a device cache of
            // its own with the picture's.
            let cache = if cache.custom_shader() == metadata.shader {
                cache.clone()
            } else {
                let own = GpuCache::new(cache.device(), cache.queue());
                own.set_scene_shader(metadata.shader.clone())
                    .map_err(|e| PictureError::File {
                        path: file.display().to_string(),
                        message: e.to_string(),
                    })?;
                own
            };
            let mut renderer = Renderer::on(&cache);
            let base_dir = file.parent().unwrap_or(Path::new("."));
            write_capture(
                &mut renderer,
                &metadata.scene,
                base_dir,
                &metadata.capture,
                to,
                exr,
                control,
            )?;
            Ok(())
        }
        ImageFormat::Png => {
            let mut source = std::fs::File::open(file).map_err(|e| PictureError::File {
                path: file.display().to_string(),
                message: format!("cannot read it: {e}"),
            })?;
            let mut out = crate::output::AtomicFile::create(to)?;
            std::io::copy(&mut source, out.as_file_mut()).map_err(|e| OutputError::Write {
                path: to.display().to_string(),
                message: e.to_string(),
            })?;
            out.commit()?;
            Ok(())
        }
        ImageFormat::Jpeg { quality } => {
            let metadata = read_metadata(file)?;
            check_jpeg_size(metadata.capture.width, metadata.capture.height)?;
            let image = read_image(file)?;
            crate::output::save_jpeg(&image, to, quality)?;
            Ok(())
        }
    }
}

/// Whether `path` is named as a picture lightbench writes with its scene in it (a PNG or an
/// EXR, by its ending): opening one opens that scene.
pub fn is_picture_name(path: &Path) -> bool {
    path.extension()
        .and_then(|e| e.to_str())
        .is_some_and(|e| e.eq_ignore_ascii_case("png") || e.eq_ignore_ascii_case("exr"))
}

/// A picture file's pixels, whole (for the clipboard and JPEG copies).
pub fn read_image(file: &Path) -> Result<RgbaImage, PictureError> {
    crate::assets::load(&crate::scene::TextureSource::File(file.to_path_buf())).map_err(|e| {
        PictureError::File {
            path: file.display().to_string(),
            message: e.to_string(),
        }
    })
}

/// A JPEG is encoded from the whole image in memory.
pub fn check_jpeg_size(width: u32, height: u32) -> Result<(), limits::TooLargeForMemory> {
    limits::check_in_memory(
        width,
        height,
        "JPEG",
        "write a PNG (streamed in tiles) instead",
    )
}

/// A PNG writer for an RGBA image of `width`×`height` whose header carries `metadata`.
fn png_writer<W: Write>(
    out: W,
    width: u32,
    height: u32,
    metadata: &Metadata,
) -> Result<png::Writer<W>, PngError> {
    let mut encoder = png::Encoder::new(out, width, height);
    encoder.set_color(png::ColorType::Rgba);
    encoder.set_depth(png::BitDepth::Eight);
    encoder.set_compression(png::Compression::Fast);
    encoder.add_itxt_chunk(METADATA_KEYWORD.to_string(), metadata_json(metadata)?)?;
    Ok(encoder.write_header()?)
}

/// `metadata` as the JSON a picture carries: what lightbench writes, it reads back, so the
/// reader's limit is the writer's.
fn metadata_json(metadata: &Metadata) -> Result<String, PngError> {
    let json = serde_json::to_string(metadata).expect("metadata serialises");
    if json.len() > MAX_METADATA_BYTES {
        return Err(PngError::MetadataTooLarge { bytes: json.len() });
    }
    Ok(json)
}

/// Why a picture's PNG (or EXR) cannot be made.
#[derive(Debug, thiserror::Error)]
pub enum PngError {
    #[error(
        "the scene is too large to embed in the picture ({:.1} MiB of metadata, at most {} MiB)",
        *.bytes as f64 / (1 << 20) as f64,
        MAX_METADATA_BYTES >> 20
    )]
    MetadataTooLarge { bytes: usize },
    #[error("{0}")]
    Png(#[from] png::EncodingError),
}

/// A finished picture as PNG bytes, with its metadata.
pub fn png_bytes(image: &RgbaImage, metadata: &Metadata) -> Result<Vec<u8>, PngError> {
    let mut bytes = Vec::new();
    let mut writer = png_writer(&mut bytes, image.width(), image.height(), metadata)?;
    writer.write_image_data(image.as_raw())?;
    writer.finish()?;
    Ok(bytes)
}

/// A preview of a capture's PNG (RGBA, 8 bits), fitted in `max`×`max`, read a row at a time.
pub fn preview_from_file(path: &Path, max: u32) -> Result<RgbaImage, PictureError> {
    let error = |message: String| PictureError::File {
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
pub fn read_metadata(path: &Path) -> Result<Metadata, PictureError> {
    let file = std::fs::File::open(path).map_err(|e| PictureError::File {
        path: path.display().to_string(),
        message: format!("cannot read it: {e}"),
    })?;
    metadata_from(std::io::BufReader::new(file), &path.display().to_string())
}

/// As [`read_metadata`], from a picture's bytes (PNG or EXR); `name` names it in errors.
pub fn metadata_from(
    mut reader: impl std::io::BufRead + std::io::Seek,
    name: &str,
) -> Result<Metadata, PictureError> {
    let error = |message: String| PictureError::File {
        path: name.to_string(),
        message,
    };
    let too_large = || {
        error(format!(
            "its metadata is larger than {} MiB",
            MAX_METADATA_BYTES >> 20
        ))
    };
    let is_exr = reader
        .fill_buf()
        .is_ok_and(|start| start.starts_with(&openexr::MAGIC));
    let text = if is_exr {
        openexr::metadata_text(reader, MAX_METADATA_BYTES).map_err(|e| match e {
            openexr::MetadataError::NotACapture => {
                error("not a lightbench capture: it carries no lightbench metadata".into())
            }
            openexr::MetadataError::TooLarge => too_large(),
            openexr::MetadataError::Damaged(message) => error(message),
        })?
    } else {
        png_metadata_text(reader, name)?
    };
    metadata_of(&text, name)
}

/// The text of a PNG's metadata chunk, the whole file read through.
fn png_metadata_text(
    reader: impl std::io::BufRead + std::io::Seek,
    name: &str,
) -> Result<String, PictureError> {
    let error = |message: String| PictureError::File {
        path: name.to_string(),
        message,
    };
    // The decoder holds a text chunk more than once while it reads it; the text's own size is
    // checked against the limit below, with a message that states it.
    let mut decoder = png::Decoder::new_with_limits(
        reader,
        png::Limits {
            bytes: 3 * MAX_METADATA_BYTES + (1 << 20),
        },
    );
    decoder.set_ignore_text_chunk(false);
    let too_large = || {
        error(format!(
            "its metadata is larger than {} MiB",
            MAX_METADATA_BYTES >> 20
        ))
    };
    let mut reader = decoder.read_info().map_err(|e| match e {
        png::DecodingError::LimitsExceeded => too_large(),
        other => error(format!("not a readable PNG ({other})")),
    })?;
    let chunk = reader
        .info()
        .utf8_text
        .iter()
        .find(|c| c.keyword == METADATA_KEYWORD)
        .cloned();
    // The image data must be whole too: read it through, a row at a time.
    loop {
        match reader.next_row() {
            Ok(Some(_)) => {}
            Ok(None) => break,
            Err(e) => return Err(error(format!("the PNG is truncated or damaged ({e})"))),
        }
    }
    let mut chunk = chunk.ok_or_else(|| {
        error("not a lightbench capture: it carries no lightbench metadata".into())
    })?;
    // A compressed chunk is inflated with a cap: a small file must not take gigabytes.
    chunk
        .decompress_text_with_limit(MAX_METADATA_BYTES)
        .map_err(|e| match e {
            // png names running out of its cap only in the message ("Out of decompression
            // space"): its error kinds are private.
            png::DecodingError::Format(_) if e.to_string().contains("space") => too_large(),
            other => error(format!("unreadable metadata ({other})")),
        })?;
    let text = chunk
        .get_text()
        .map_err(|e| error(format!("unreadable metadata ({e})")))?;
    if text.len() > MAX_METADATA_BYTES {
        return Err(too_large());
    }
    Ok(text)
}

/// A picture's metadata from its JSON `text`, checked as what a person types is.
fn metadata_of(text: &str, name: &str) -> Result<Metadata, PictureError> {
    let error = |message: String| PictureError::File {
        path: name.to_string(),
        message,
    };
    let metadata: Metadata = serde_json::from_str(text)
        .map_err(|e| error(format!("malformed lightbench metadata: {e}")))?;
    metadata
        .scene
        .validate()
        .map_err(|e: SceneError| error(format!("its scene is invalid: {e}")))?;
    // What a picture says passes the same checks as what a person types.
    metadata.capture.check().map_err(|e| error(e.to_string()))?;
    if let Some(spec) = &metadata.sweep {
        spec.check_against(&metadata.scene)
            .map_err(|e| error(format!("its sweep is invalid: {e}")))?;
    }
    if let Some(compare) = &metadata.compare {
        compare
            .check(&metadata.scene)
            .map_err(|e| error(format!("its compare panes are invalid: {e}")))?;
    }
    Ok(metadata)
}

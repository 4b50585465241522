//! Pictures: what a picture file lightbench writes is, and making one. The metadata every PNG
//! and EXR carries (`metadata.rs`), PNG with metadata in and out (`png.rs`), EXR
//! (`openexr.rs`), previews (`preview.rs`), and here "make this picture and write it to this
//! path" for a capture, a compare picture and a sweep sheet, and reading a picture's metadata
//! whichever format it is. The command line and the gallery both call it; `capture`, `compare` and `sweep` make
//! pixels and know nothing of files.

mod metadata;
mod openexr;
mod png;
mod preview;
mod trust;

pub use self::png::{png_bytes, preview_from_file};
pub use metadata::{METADATA_KEYWORD, Metadata, PictureError, PngError};
pub use preview::{PREVIEW_SIDE, Preview, preview_of};
pub use trust::{Asks, MAX_UNASKED_DRAWN_PIXELS, asks};

use std::io::Write;
use std::path::Path;
use std::sync::Arc;

use image::RgbaImage;

use self::png::{png_metadata_text, png_writer};
use crate::capture::{self, CaptureSettings, CaptureTimes, Control};
use crate::compare::Compare;
use crate::limits::{self, MAX_METADATA_BYTES};
use crate::output::{ExrFloat, ImageFormat, OutputError};
use crate::render::{GpuCache, Renderer};
use crate::scene::Scene;
use crate::sweep::{SweepSpec, SweepTimes};
use metadata::{metadata_json, metadata_of};

/// Renders a capture straight into a file: a PNG or an EXR streamed band by band with the
/// metadata embedded (memory stays at one band of tiles), or a JPEG. Written whole or not at
/// all.
/// Returns what each stage took and the metadata written. In steps (a tile each); the command
/// line runs it [`crate::guard::at_once`].
pub async fn write_capture(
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
            let image =
                capture::capture_image_with(renderer, scene, base_dir, settings, control).await?;
            [times.encode, times.write] = write_whole(&image, &metadata, path, format)?;
            Ok((times, metadata))
        }
        ImageFormat::Exr { float } => {
            times = write_exr(
                renderer, scene, base_dir, settings, path, float, &metadata, control,
            )
            .await?;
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
                        let started = web_time::Instant::now();
                        stream
                            .write_all(rows)
                            .map_err(|e| write_error(e.to_string()))?;
                        encode += started.elapsed().as_secs_f64();
                        Ok(())
                    },
                    &mut times,
                )
                .await?;
                times.encode += encode;
                let started = web_time::Instant::now();
                stream.finish().map_err(|e| write_error(e.to_string()))?;
                times.encode += started.elapsed().as_secs_f64();
            }
            let started = web_time::Instant::now();
            file.commit()?;
            times.write = started.elapsed().as_secs_f64();
            Ok((times, metadata))
        }
    }
}

/// Renders a capture's radiance into an EXR of `float`s, a block of lines at a time as the
/// bands arrive. Returns what each stage took.
#[allow(clippy::too_many_arguments)]
async fn write_exr(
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
    // The page renders the whole capture first: the EXR writer's loop cannot wait for the GPU,
    // which the page's WebGPU answers only after it yields (a picture in the page is whole in
    // its memory anyway: `crate::limits`).
    #[cfg(target_arch = "wasm32")]
    let whole = {
        let mut whole = Vec::new();
        capture::render_bands::<half::f16, PictureError>(
            renderer,
            scene,
            base_dir,
            settings,
            control,
            &mut |band| {
                whole.extend_from_slice(band);
                Ok(())
            },
            &mut times,
        )
        .await?;
        whole
    };
    openexr::write(
        std::io::BufWriter::new(file.as_file_mut()),
        [settings.width, settings.height],
        float,
        &json,
        |rows| {
            #[cfg(target_arch = "wasm32")]
            {
                let started = web_time::Instant::now();
                rows(&whole)?;
                encode += started.elapsed().as_secs_f64();
                Ok(())
            }
            // Inside the EXR writer's own loop, which cannot wait: done at once, a block of
            // lines at a time as the bands arrive.
            #[cfg(not(target_arch = "wasm32"))]
            crate::guard::at_once(capture::render_bands::<half::f16, PictureError>(
                renderer,
                scene,
                base_dir,
                settings,
                control,
                &mut |band| {
                    let started = web_time::Instant::now();
                    rows(band)?;
                    encode += started.elapsed().as_secs_f64();
                    Ok(())
                },
                &mut times,
            ))
        },
        encode_error,
    )?;
    times.encode += encode;
    let started = web_time::Instant::now();
    file.commit()?;
    times.write = started.elapsed().as_secs_f64();
    Ok(times)
}

/// A picture of compare mode's panes, written as one PNG (with the panes in its metadata) or
/// JPEG; the picture (the gallery previews it) and its metadata are returned. In steps (a pane
/// each).
#[allow(clippy::too_many_arguments)]
pub async fn write_compare(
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
        crate::compare::render_picture(renderer, scene, base_dir, compare, settings, control)
            .await?;
    let metadata = Metadata {
        shader: renderer.cache().custom_shader(),
        ..Metadata::of_compare(scene, base_dir, compare, settings)
    };
    write_whole(&image, &metadata, path, format)?;
    Ok((image, metadata))
}

/// A contact sheet rendered on `jobs` workers sharing `cache`, written as a PNG that carries
/// its sweep and scene. In steps (a cell each, in the web page).
pub async fn write_sweep(
    cache: &Arc<GpuCache>,
    scene: &Scene,
    base_dir: &Path,
    spec: &SweepSpec,
    jobs: usize,
    path: &Path,
    control: &mut Control<'_>,
) -> Result<(RgbaImage, SweepTimes, Metadata), PictureError> {
    let (sheet, times) =
        crate::sweep::render_sheet(cache, scene, base_dir, spec, jobs, control).await?;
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
    let started = web_time::Instant::now();
    let bytes = match format {
        ImageFormat::Png => png_bytes(image, metadata).map_err(|e| encode_error(&e))?,
        ImageFormat::Jpeg { quality } => {
            crate::output::encode_jpeg(image, quality).map_err(|e| encode_error(&e))?
        }
        ImageFormat::Exr { .. } => return Err(exr_of_one_capture(path)),
    };
    let encoded = started.elapsed().as_secs_f64();
    let started = web_time::Instant::now();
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
/// extension. Written whole or not at all. In steps (an EXR's tiles).
pub async fn save_copy(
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
            )
            .await?;
            Ok(())
        }
        ImageFormat::Png => {
            let mut source = crate::limits::open_file(file).map_err(|e| PictureError::File {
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
        limits::JPEG_BYTES_PER_PIXEL,
        "JPEG",
        "write a PNG (streamed in tiles) instead",
    )
}

/// Reads the metadata a capture carries. A PNG without it, a truncated file or an oversized
/// chunk is an error that says so.
pub fn read_metadata(path: &Path) -> Result<Metadata, PictureError> {
    let file = crate::limits::open_file(path).map_err(|e| PictureError::File {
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

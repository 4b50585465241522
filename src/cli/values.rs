//! The command line's values (sizes, pixels, choices, tiles) and what the commands share of
//! their files: a scene's folder, the shader to draw with.

use std::path::Path;

use super::CliError;
use crate::render::GpuCache;

/// "1280x720" → (1280, 720): each side 1 to [`MAX_PICTURE_SIDE`], the one rule for an
/// image's size in every command.
///
/// [`MAX_PICTURE_SIDE`]: crate::limits::MAX_PICTURE_SIDE
pub fn parse_size(text: &str) -> Result<(u32, u32), String> {
    let parsed = text
        .split_once(['x', 'X'])
        .and_then(|(w, h)| Some((w.trim().parse::<u64>().ok()?, h.trim().parse::<u64>().ok()?)));
    match parsed {
        Some((w, h)) => check_size(w, h),
        None => Err(format!("expected WxH such as 1280x720, got \"{text}\"")),
    }
}

/// An image's size, each side 1 to [`MAX_PICTURE_SIDE`](crate::limits::MAX_PICTURE_SIDE).
pub fn check_size(width: u64, height: u64) -> Result<(u32, u32), String> {
    let max = crate::limits::MAX_PICTURE_SIDE;
    let fits = |side: u64| (1..=u64::from(max)).contains(&side);
    if fits(width) && fits(height) {
        Ok((width as u32, height as u32))
    } else {
        Err(format!(
            "impossible size {width}x{height}: each side must be 1 to {max} pixels"
        ))
    }
}

/// "120,80" → (120, 80).
pub(super) fn parse_pixel(text: &str) -> Result<(u32, u32), String> {
    text.split_once(',')
        .and_then(|(x, y)| Some((x.trim().parse().ok()?, y.trim().parse().ok()?)))
        .ok_or_else(|| format!("expected X,Y such as 120,80 (from the top left), got \"{text}\""))
}

/// One of `allowed`, or an error that lists them ("must be 1, 2 or 4").
pub(super) fn parse_choice(text: &str, allowed: &[u32]) -> Result<u32, String> {
    match text.parse::<u32>() {
        Ok(n) if allowed.contains(&n) => Ok(n),
        _ => {
            let names: Vec<String> = allowed.iter().map(u32::to_string).collect();
            let (last, rest) = names.split_last().expect("choices are given");
            let list = if rest.is_empty() {
                last.clone()
            } else {
                format!("{} or {last}", rest.join(", "))
            };
            Err(format!("must be {list}, got \"{text}\""))
        }
    }
}

/// A tile's side: 16 pixels or more.
pub(super) fn parse_tile(text: &str) -> Result<u32, String> {
    match text.trim().parse::<u32>() {
        Ok(n) if n >= 16 => Ok(n),
        Ok(n) => Err(format!("the tile side must be 16 pixels or more, got {n}")),
        Err(_) => Err(format!(
            "expected a number of pixels, 16 or more, got \"{text}\""
        )),
    }
}

pub(super) fn parse_supersample(text: &str) -> Result<u32, String> {
    parse_choice(text, &[1, 2, 4])
}

pub(super) fn parse_msaa(text: &str) -> Result<u32, String> {
    parse_choice(text, &[1, 4])
}

/// Draws with the scene shader of `folder`, else the one a picture was drawn with, else the
/// built-in one; the pipelines `scene` needs with `msaa` are made now, so a shader the GPU
/// refuses for them is an error here, not a picture drawn with the built-in one instead.
pub(super) fn use_shader(
    cache: &GpuCache,
    folder: Option<&Path>,
    stored: Option<crate::render::shaders::CustomShader>,
    msaa: u32,
    scene: &crate::scene::Scene,
) -> Result<(), CliError> {
    let custom = match folder {
        Some(folder) => Some(crate::render::shaders::custom_from(folder)?),
        None => stored,
    };
    if custom.is_some() {
        cache.set_scene_shader(custom)?;
    }
    cache.warm_up(msaa, scene);
    match cache.take_shader_failure() {
        Some(failure) => Err(failure.into()),
        None => Ok(()),
    }
}

pub(super) use crate::scene::folder_of;

/// The metadata of a picture given with `--from`, as far as the user trusts it (`trust`:
/// `--trust-picture`): files its scene names outside its folder and a capture that costs more
/// than a picture may ask are refused with what to do, and its own shader is dropped with a
/// note (the built-in one draws). With `size_given` the user chose the size, so the
/// picture's is not drawn.
pub(super) fn open_picture(
    path: &Path,
    trust: bool,
    size_given: bool,
) -> Result<crate::picture::Metadata, CliError> {
    let mut metadata = crate::picture::read_metadata(path)?;
    if trust {
        return Ok(metadata);
    }
    let asks = crate::picture::asks(&metadata, path);
    let refuse = |what: String| {
        CliError::Usage(format!(
            "{}: {what}; a picture may come from anyone: give --trust-picture if you trust \
             where it came from",
            path.display()
        ))
    };
    if let Some(file) = asks.outside.first() {
        return Err(refuse(format!(
            "its scene names {file}, outside the picture's folder, and a picture reads files \
             only from its own folder"
        )));
    }
    if let (Some(pixels), false) = (asks.drawn_pixels, size_given) {
        let c = &metadata.capture;
        return Err(refuse(format!(
            "it asks for a {}x{} capture supersampled {}x: {} megapixels drawn, more than the \
             {} a picture may ask unasked (--size draws another size)",
            c.width,
            c.height,
            c.supersample,
            pixels / 1_000_000,
            crate::picture::MAX_UNASKED_DRAWN_PIXELS / 1_000_000
        )));
    }
    if let Some(shader) = metadata.shader.take() {
        eprintln!(
            "note: {} was drawn with a shader of its own (from {}); drawing with the built-in \
             one (--trust-picture draws with the picture's)",
            path.display(),
            shader.origin()
        );
    }
    Ok(metadata)
}

//! Pictures decoded for the GPU: a surface colour texture as RGBA bytes, or a relief map as
//! the tangent-space vectors the shader reads, whose CPU copy (the inspector's) is the one the
//! GPU's texture was made from.

use std::collections::HashMap;
use std::sync::{Arc, LazyLock, Mutex, Weak};
use std::time::SystemTime;

use crate::assets::TextureError;
use crate::mesh::Model;
use crate::relief::ReliefMap;
use crate::scene::{ReliefKind, Role, TextureSource};

/// A texture decoded, ready to upload.
pub enum Decoded {
    /// The picture and its mip chain ([`mip_chain`]), made where it is decoded (in the web page
    /// a large one's by its worker: filtering the levels takes as long as decoding).
    Colour(Vec<image::RgbaImage>),
    Relief(Arc<ReliefMap>),
}

impl Decoded {
    pub fn dimensions(&self) -> (u32, u32) {
        match self {
            Decoded::Colour(levels) => levels.first().map_or((0, 0), |l| l.dimensions()),
            Decoded::Relief(map) => (map.width, map.height),
        }
    }

    /// The bytes it takes on the GPU (a colour's mip chain a third more).
    pub(super) fn gpu_bytes(&self) -> u64 {
        match self {
            Decoded::Colour(levels) => levels
                .first()
                .map_or(0, |l| l.as_raw().len() as u64 * 4 / 3),
            Decoded::Relief(map) => map.gpu_bytes(),
        }
    }
}

/// `image` and each mip level below it, to 1×1: each half the one before (rounded down, at
/// least 1), filtered on the CPU with a triangle filter.
pub fn mip_chain(image: image::RgbaImage) -> Vec<image::RgbaImage> {
    let levels = 32 - image.width().max(image.height()).leading_zeros();
    let mut chain = vec![image];
    for _ in 1..levels {
        let last = chain.last().expect("the picture itself is first");
        let (w, h) = ((last.width() / 2).max(1), (last.height() / 2).max(1));
        let next = image::imageops::resize(last, w, h, image::imageops::FilterType::Triangle);
        chain.push(next);
    }
    chain
}

/// Decodes the picture of `source` as `role` says (see [`decode_texture`], [`relief_map`]).
pub fn decode(
    source: &TextureSource,
    role: Role,
    file: Option<&Model>,
) -> Result<Decoded, TextureError> {
    Ok(match role {
        Role::Colour => Decoded::Colour(mip_chain(decode_texture(source, file)?)),
        Role::Normals => Decoded::Relief(relief_map(
            source,
            ReliefKind::Normal(Default::default()),
            file,
        )?),
        Role::Heights => Decoded::Relief(relief_map(source, ReliefKind::Bump, file)?),
    })
}

/// The picture of `source` as it was stored: a built-in one, a file, or an image inside the
/// mesh file `file` was read from.
fn decode_image(
    source: &TextureSource,
    file: Option<&Model>,
) -> Result<image::DynamicImage, TextureError> {
    match (source, file) {
        (TextureSource::Embedded { image, .. }, Some(model)) => {
            match model.embedded_image(*image) {
                Ok(bytes) => crate::assets::decode_image_named(source, &bytes),
                Err(message) => Err(TextureError::Read {
                    path: source.to_string(),
                    message,
                }),
            }
        }
        _ => crate::assets::load_image(source),
    }
}

/// Decodes the texture of `source` into RGBA, 8 bits a channel (see [`decode_image`]).
pub fn decode_texture(
    source: &TextureSource,
    file: Option<&Model>,
) -> Result<image::RgbaImage, TextureError> {
    Ok(decode_image(source, file)?.to_rgba8())
}

/// The relief maps decoded and still held (by a GPU texture's cache entry, an inspector), with
/// when their file was changed: the window's inspector asks for the map under the pointer as it
/// moves, and gets this one.
type ReliefMemo = HashMap<(TextureSource, Role), (Option<SystemTime>, Weak<ReliefMap>)>;
static RELIEF_MAPS: LazyLock<Mutex<ReliefMemo>> = LazyLock::new(Default::default);

/// The relief map of `source` read as `kind` says (see [`decode_image`]); a file is decoded
/// again when it has changed. Larger than [`crate::limits::MAX_RELIEF_SIDE`]: an error.
pub fn relief_map(
    source: &TextureSource,
    kind: ReliefKind,
    file: Option<&Model>,
) -> Result<Arc<ReliefMap>, TextureError> {
    let key = (source.clone(), kind.role());
    let modified = match source {
        TextureSource::File(path) | TextureSource::Embedded { file: path, .. } => {
            std::fs::metadata(path).and_then(|m| m.modified()).ok()
        }
        TextureSource::Builtin(_) => None,
    };
    let memo = || RELIEF_MAPS.lock().unwrap_or_else(|e| e.into_inner());
    if let Some((when, map)) = memo().get(&key)
        && *when == modified
        && let Some(map) = map.upgrade()
    {
        return Ok(map);
    }
    let image = decode_image(source, file)?;
    let max = crate::limits::MAX_RELIEF_SIDE;
    if image.width() > max || image.height() > max {
        return Err(TextureError::Decode {
            path: source.to_string(),
            message: format!(
                "it is {}x{}; a relief map may be at most {max}x{max}",
                image.width(),
                image.height()
            ),
        });
    }
    let map = Arc::new(ReliefMap::new(&image, kind));
    let mut memo = memo();
    memo.retain(|_, (_, map)| map.strong_count() > 0);
    memo.insert(key, (modified, Arc::downgrade(&map)));
    Ok(map)
}

/// The web page's worker's job that decodes a picture file (`page_worker`): a large picture's
/// decoding holds the page for a second or more (a 4096×4096 JPEG: 1.4 s), in one call.
pub const PICTURE_JOB: &str = "picture";

/// As [`decode`] for a picture outside a mesh file; in the web page a file is decoded by its
/// worker, the page drawing meanwhile (and a decoder's panic on a damaged file ending the
/// worker, not the page); by the page itself where there is no worker.
pub async fn decode_off_page(source: &TextureSource, role: Role) -> Result<Decoded, TextureError> {
    #[cfg(target_arch = "wasm32")]
    if let TextureSource::File(path) = source {
        use crate::page_worker::Outcome;
        let failed = |message: String| TextureError::Decode {
            path: source.to_string(),
            message,
        };
        let input = [&[role_tag(role)], path.display().to_string().as_bytes()].concat();
        match crate::page_worker::run(PICTURE_JOB, &input, path, |_| {}).await {
            Outcome::Answer(Ok(output)) => return unpack_picture(source, role, &output),
            Outcome::Answer(Err(message)) => return Err(failed(message)),
            Outcome::GaveUp => return Err(failed("it is damaged (its decoder gave up)".into())),
            Outcome::NoWorker => {}
        }
    }
    decode(source, role, None)
}

fn role_tag(role: Role) -> u8 {
    match role {
        Role::Colour => 0,
        Role::Normals => 1,
        Role::Heights => 2,
    }
}

/// Why bytes are not a decoded picture.
const DAMAGED: &str = "the worker's answer is damaged";

/// The worker's side of [`PICTURE_JOB`]: decodes the file `input` names (after its role's
/// tag) from the files handed over: the decoded picture, or why not, as bytes.
pub fn answer_picture(input: &[u8]) -> Result<Vec<u8>, String> {
    let (&tag, path) = input.split_first().ok_or(DAMAGED)?;
    let role = [Role::Colour, Role::Normals, Role::Heights]
        .into_iter()
        .find(|r| role_tag(*r) == tag)
        .ok_or(DAMAGED)?;
    let path = std::str::from_utf8(path).map_err(|_| DAMAGED)?;
    let source = TextureSource::File(path.into());
    Ok(pack_decoded(decode(&source, role, None)))
}

/// A decoded picture (or why not) as bytes: its kind, then its size and pixels (or the path
/// and the message).
fn pack_decoded(decoded: Result<Decoded, TextureError>) -> Vec<u8> {
    let sized = |kind: u8, (w, h): (u32, u32), pixels: &[u8]| {
        [&[kind], &w.to_le_bytes()[..], &h.to_le_bytes(), pixels].concat()
    };
    let error = |kind: u8, path: &str, message: &str| {
        let length = (path.len() as u32).to_le_bytes();
        [&[kind], &length[..], path.as_bytes(), message.as_bytes()].concat()
    };
    match decoded {
        Ok(Decoded::Colour(levels)) => levels
            .iter()
            .flat_map(|l| sized(0, l.dimensions(), l.as_raw()))
            .collect(),
        Ok(Decoded::Relief(map)) => sized(
            1,
            (map.width, map.height),
            bytemuck::cast_slice(&map.texels),
        ),
        Err(TextureError::Read { path, message }) => error(2, &path, &message),
        Err(TextureError::Decode { path, message }) => error(3, &path, &message),
    }
}

/// The decoded picture of `source` (or why not) that [`answer_picture`] gave as `bytes`; a
/// relief map is remembered as [`relief_map`] remembers what it decodes.
pub fn unpack_picture(
    source: &TextureSource,
    role: Role,
    bytes: &[u8],
) -> Result<Decoded, TextureError> {
    let damaged = || TextureError::Decode {
        path: source.to_string(),
        message: DAMAGED.into(),
    };
    let (&kind, rest) = bytes.split_first().ok_or_else(damaged)?;
    let word = |at: usize| -> Option<u32> {
        Some(u32::from_le_bytes(rest.get(at..at + 4)?.try_into().ok()?))
    };
    if kind >= 2 {
        let length = word(0).ok_or_else(damaged)? as usize;
        let path = rest.get(4..4 + length).ok_or_else(damaged)?;
        let text = |b: &[u8]| String::from_utf8_lossy(b).into_owned();
        let (path, message) = (text(path), text(&rest[4 + length..]));
        return Err(match kind {
            2 => TextureError::Read { path, message },
            _ => TextureError::Decode { path, message },
        });
    }
    if kind == 0 {
        // Level after level, each its kind, size and pixels.
        let mut levels = Vec::new();
        let mut bytes = bytes;
        while let Some((0, rest)) = bytes.split_first() {
            let word = |at: usize| -> Option<usize> {
                Some(u32::from_le_bytes(rest.get(at..at + 4)?.try_into().ok()?) as usize)
            };
            let (w, h) = (word(0).ok_or_else(damaged)?, word(4).ok_or_else(damaged)?);
            let end = w
                .checked_mul(h)
                .and_then(|n| n.checked_mul(4)?.checked_add(8))
                .ok_or_else(damaged)?;
            let pixels = rest.get(8..end).ok_or_else(damaged)?;
            let level = image::RgbaImage::from_raw(w as u32, h as u32, pixels.to_vec());
            levels.push(level.ok_or_else(damaged)?);
            bytes = &rest[end..];
        }
        if !bytes.is_empty() || levels.is_empty() {
            return Err(damaged());
        }
        return Ok(Decoded::Colour(levels));
    }
    let (width, height) = (word(0).ok_or_else(damaged)?, word(4).ok_or_else(damaged)?);
    let pixels = &rest[8..];
    let texels = (width as usize).checked_mul(height as usize);
    if texels.and_then(|n| n.checked_mul(8)) != Some(pixels.len()) {
        return Err(damaged());
    }
    let map = Arc::new(ReliefMap {
        width,
        height,
        texels: bytemuck::pod_collect_to_vec(pixels),
    });
    let mut memo = RELIEF_MAPS.lock().unwrap_or_else(|e| e.into_inner());
    memo.retain(|_, (_, map)| map.strong_count() > 0);
    memo.insert((source.clone(), role), (None, Arc::downgrade(&map)));
    Ok(Decoded::Relief(map))
}

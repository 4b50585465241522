//! Pictures decoded for the GPU: a surface colour texture as RGBA bytes, or a relief map as
//! the tangent-space vectors the shader reads, whose CPU copy (the inspector's) is the one the
//! GPU's texture was made from.

use std::collections::HashMap;
use std::sync::{Arc, LazyLock, Mutex, Weak};
use std::time::SystemTime;

use crate::assets::TextureError;
use crate::mesh::Model;
use crate::mesh::packed::{Reader, Writer};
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
    remember_relief(key, modified, &map);
    Ok(map)
}

/// Keeps `map` for the inspector's later asks ([`relief_map`]), while something holds it.
fn remember_relief(key: (TextureSource, Role), modified: Option<SystemTime>, map: &Arc<ReliefMap>) {
    let mut memo = RELIEF_MAPS.lock().unwrap_or_else(|e| e.into_inner());
    memo.retain(|_, (_, map)| map.strong_count() > 0);
    memo.insert(key, (modified, Arc::downgrade(map)));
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
        let files = crate::page_worker::file(path);
        match crate::page_worker::run(PICTURE_JOB, &input, files, |_| {}).await {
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

/// A decoded picture (or why not) as bytes: its kind, then its levels' sizes and pixels (or
/// the path and the message).
fn pack_decoded(decoded: Result<Decoded, TextureError>) -> Vec<u8> {
    let mut out = Writer::default();
    let sized = |out: &mut Writer, (w, h): (u32, u32), pixels: &[u8]| {
        out.u32(w);
        out.u32(h);
        out.bytes(pixels);
    };
    match decoded {
        Ok(Decoded::Colour(levels)) => {
            out.u32(0);
            out.u32(levels.len() as u32);
            for level in &levels {
                sized(&mut out, level.dimensions(), level.as_raw());
            }
        }
        Ok(Decoded::Relief(map)) => {
            out.u32(1);
            sized(
                &mut out,
                (map.width, map.height),
                bytemuck::cast_slice(&map.texels),
            );
        }
        Err(e) => {
            let (kind, path, message) = match e {
                TextureError::Read { path, message } => (2, path, message),
                TextureError::Decode { path, message } => (3, path, message),
            };
            out.u32(kind);
            out.text(&path);
            out.text(&message);
        }
    }
    out.finish()
}

/// The decoded picture of `source` (or why not) that [`answer_picture`] gave as `bytes`; a
/// relief map is remembered as [`relief_map`] remembers what it decodes.
pub fn unpack_picture(
    source: &TextureSource,
    role: Role,
    bytes: &[u8],
) -> Result<Decoded, TextureError> {
    let read = |r: &mut Reader| -> Option<Result<Decoded, TextureError>> {
        Some(match r.u32()? {
            0 => {
                let levels = r.list(|r| {
                    let (w, h) = (r.u32()?, r.u32()?);
                    let pixels = r.bytes()?;
                    let size = (w as usize).checked_mul(h as usize)?.checked_mul(4)?;
                    (pixels.len() == size).then_some(())?;
                    image::RgbaImage::from_raw(w, h, pixels.to_vec())
                })?;
                (!levels.is_empty()).then_some(())?;
                Ok(Decoded::Colour(levels))
            }
            1 => {
                let (width, height) = (r.u32()?, r.u32()?);
                let texels = r.bytes()?;
                let size = (width as usize)
                    .checked_mul(height as usize)?
                    .checked_mul(8)?;
                (texels.len() == size).then_some(())?;
                let texels = bytemuck::pod_collect_to_vec(texels);
                let map = Arc::new(ReliefMap {
                    width,
                    height,
                    texels,
                });
                remember_relief((source.clone(), role), None, &map);
                Ok(Decoded::Relief(map))
            }
            2 => Err(TextureError::Read {
                path: r.text()?,
                message: r.text()?,
            }),
            3 => Err(TextureError::Decode {
                path: r.text()?,
                message: r.text()?,
            }),
            _ => return None,
        })
    };
    let mut r = Reader::new(bytes);
    match read(&mut r) {
        Some(outcome) if r.done() => outcome,
        _ => Err(TextureError::Decode {
            path: source.to_string(),
            message: DAMAGED.into(),
        }),
    }
}

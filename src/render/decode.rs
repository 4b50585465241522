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
    Colour(image::RgbaImage),
    Relief(Arc<ReliefMap>),
}

impl Decoded {
    pub fn dimensions(&self) -> (u32, u32) {
        match self {
            Decoded::Colour(image) => image.dimensions(),
            Decoded::Relief(map) => (map.width, map.height),
        }
    }

    /// The bytes it takes on the GPU (a colour's mip chain a third more).
    pub(super) fn gpu_bytes(&self) -> u64 {
        match self {
            Decoded::Colour(image) => image.as_raw().len() as u64 * 4 / 3,
            Decoded::Relief(map) => map.gpu_bytes(),
        }
    }
}

/// Decodes the picture of `source` as `role` says (see [`decode_texture`], [`relief_map`]).
pub fn decode(
    source: &TextureSource,
    role: Role,
    file: Option<&Model>,
) -> Result<Decoded, TextureError> {
    Ok(match role {
        Role::Colour => Decoded::Colour(decode_texture(source, file)?),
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

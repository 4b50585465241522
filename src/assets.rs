//! Textures decoded: the built-in ones (made by [`generate`], committed under `assets/` and
//! built into the binary) and files a user names, under limits, with errors that name the
//! path. What a texture is called lives in the scene ([`TextureSource`]); an image inside a
//! mesh file comes as bytes from the mesh that holds it ([`decode_named`]).

use std::io::Cursor;

use image::RgbaImage;

use crate::scene::{BuiltinTexture, TextureSource};

/// The largest texture side accepted from a file.
pub use crate::limits::MAX_TEXTURE_SIDE;

/// The encoded bytes of a built-in texture.
pub fn builtin_bytes(texture: BuiltinTexture) -> &'static [u8] {
    match texture {
        BuiltinTexture::Wood => include_bytes!("../assets/wood.png"),
        BuiltinTexture::Planks => include_bytes!("../assets/planks.png"),
        BuiltinTexture::Sphere => include_bytes!("../assets/sphere.png"),
    }
}

#[derive(Debug, thiserror::Error)]
pub enum TextureError {
    #[error("cannot read texture {path}: {message}")]
    Read { path: String, message: String },
    #[error("cannot decode texture {path}: {message}")]
    Decode { path: String, message: String },
}

/// The texture's size in pixels from its header alone (no decoding), if it can be read; None
/// for an image inside a mesh file.
pub fn dimensions(source: &TextureSource) -> Option<(u32, u32)> {
    match source {
        TextureSource::Builtin(name) => {
            let bytes = builtin_bytes(BuiltinTexture::named(name)?);
            image::ImageReader::new(Cursor::new(bytes))
                .with_guessed_format()
                .ok()?
                .into_dimensions()
                .ok()
        }
        TextureSource::File(file) => image::ImageReader::open(file)
            .ok()?
            .with_guessed_format()
            .ok()?
            .into_dimensions()
            .ok(),
        TextureSource::Embedded { .. } => None,
    }
}

/// Reads and decodes a built-in texture or a texture file (PNG or JPEG) into RGBA, 8 bits a
/// channel. An image inside a mesh file is read with its mesh: give its bytes to
/// [`decode_named`].
pub fn load(source: &TextureSource) -> Result<RgbaImage, TextureError> {
    let path = source.to_string();
    let read_error = |message: String| TextureError::Read {
        path: path.clone(),
        message,
    };
    let bytes: std::borrow::Cow<[u8]> = match source {
        TextureSource::Builtin(name) => BuiltinTexture::named(name)
            .map(builtin_bytes)
            .ok_or_else(|| {
                read_error(format!(
                    "no such built-in texture (there are {})",
                    BuiltinTexture::names()
                ))
            })?
            .into(),
        TextureSource::File(file) => {
            crate::limits::read_file(file, crate::limits::MAX_TEXTURE_FILE_BYTES)
                .map_err(|e| read_error(e.to_string()))?
                .into()
        }
        TextureSource::Embedded { .. } => {
            return Err(read_error(
                "it is an image inside a mesh file, read with the mesh".into(),
            ));
        }
    };
    decode_named(source, &bytes)
}

/// Decodes the encoded bytes of the texture `source` names, the error naming it.
pub fn decode_named(source: &TextureSource, bytes: &[u8]) -> Result<RgbaImage, TextureError> {
    decode(bytes).map_err(|e| TextureError::Decode {
        path: source.to_string(),
        message: e.to_string(),
    })
}

/// Whether JPEG bytes end with the end-of-image marker, allowing the padding some writers add.
fn ends_with_jpeg_end(bytes: &[u8]) -> bool {
    let end = bytes
        .iter()
        .rposition(|&b| b != 0 && b != b'\n' && b != b'\r' && b != b' ')
        .map_or(0, |i| i + 1);
    bytes[..end].ends_with(&[0xff, 0xd9])
}

/// Why bytes are no texture.
#[derive(Debug, thiserror::Error)]
pub enum DecodeError {
    #[error("{0:?} is not supported (use PNG or JPEG)")]
    Unsupported(image::ImageFormat),
    #[error("not a PNG or JPEG file")]
    NotAnImage,
    #[error("the JPEG is truncated (it has no end-of-image marker)")]
    TruncatedJpeg,
    /// Its decoder panicked on it (see [`crate::guard`]).
    #[error("the image's data is damaged (its decoder gave up)")]
    Damaged,
    #[error("{0}")]
    Image(#[from] image::ImageError),
    #[error("{0}")]
    Io(#[from] std::io::Error),
}

/// Decodes PNG or JPEG bytes under limits that keep a hostile file from exhausting memory.
pub fn decode(bytes: &[u8]) -> Result<RgbaImage, DecodeError> {
    let mut reader = image::ImageReader::new(Cursor::new(bytes)).with_guessed_format()?;
    let mut limits = image::Limits::default();
    limits.max_image_width = Some(MAX_TEXTURE_SIDE);
    limits.max_image_height = Some(MAX_TEXTURE_SIDE);
    limits.max_alloc = Some(crate::limits::MAX_TEXTURE_BYTES);
    reader.limits(limits);
    match reader.format() {
        Some(image::ImageFormat::Png | image::ImageFormat::Jpeg) => {}
        Some(other) => return Err(DecodeError::Unsupported(other)),
        None => return Err(DecodeError::NotAnImage),
    }
    // The JPEG decoder fills in what is missing from a file cut short; lightbench does not
    // draw half a texture: a JPEG must end with its end-of-image marker (FF D9).
    if reader.format() == Some(image::ImageFormat::Jpeg) && !ends_with_jpeg_end(bytes) {
        return Err(DecodeError::TruncatedJpeg);
    }
    let image = crate::guard::without_panic(|| reader.decode()).ok_or(DecodeError::Damaged)??;
    Ok(image.to_rgba8())
}

/// The generator of the built-in textures. Deterministic: integer hashing and IEEE-exact
/// arithmetic only (no trigonometry), so every machine makes the same bytes.
/// `cargo run --example make_assets` writes them to `assets/`.
pub mod generate {
    use image::{Rgba, RgbaImage};

    /// A hash of a lattice point, in 0..1.
    fn hash(x: i32, y: i32, seed: u32) -> f32 {
        let mut h = (x as u32).wrapping_mul(0x8da6_b343)
            ^ (y as u32).wrapping_mul(0xd816_3841)
            ^ seed.wrapping_mul(0xcb1a_b31f);
        h ^= h >> 13;
        h = h.wrapping_mul(0x5bd1_e995);
        h ^= h >> 15;
        (h & 0xff_ffff) as f32 / 16_777_216.0
    }

    /// Smooth value noise in 0..1; the lattice wraps every `period_x` cells along x.
    fn value_noise(x: f32, y: f32, period_x: i32, seed: u32) -> f32 {
        let (x0, y0) = (x.floor(), y.floor());
        let (fx, fy) = (x - x0, y - y0);
        let (sx, sy) = (fx * fx * (3.0 - 2.0 * fx), fy * fy * (3.0 - 2.0 * fy));
        let (ix, iy) = (x0 as i32, y0 as i32);
        let wrap = |i: i32| i.rem_euclid(period_x);
        let at = |dx: i32, dy: i32| hash(wrap(ix + dx), iy + dy, seed);
        let top = at(0, 0) + (at(1, 0) - at(0, 0)) * sx;
        let bottom = at(0, 1) + (at(1, 1) - at(0, 1)) * sx;
        top + (bottom - top) * sy
    }

    /// Fractal noise: `octaves` of value noise, each twice as fine and half as strong.
    fn fbm(x: f32, y: f32, period_x: i32, octaves: u32, seed: u32) -> f32 {
        let (mut sum, mut weight, mut total, mut scale) = (0.0, 1.0, 0.0, 1.0);
        for octave in 0..octaves {
            sum +=
                weight * value_noise(x * scale, y * scale, period_x * scale as i32, seed + octave);
            total += weight;
            weight *= 0.5;
            scale *= 2.0;
        }
        sum / total
    }

    fn mix(a: [f32; 3], b: [f32; 3], t: f32) -> [f32; 3] {
        let t = t.clamp(0.0, 1.0);
        [0, 1, 2].map(|i| a[i] + (b[i] - a[i]) * t)
    }

    fn pixel(c: [f32; 3]) -> Rgba<u8> {
        let [r, g, b] = c.map(|v| (v.clamp(0.0, 1.0) * 255.0 + 0.5) as u8);
        Rgba([r, g, b, 255])
    }

    /// A floor of wooden planks running along s, with growth rings and fine grain.
    pub fn wood(size: u32) -> RgbaImage {
        planks_with(size, [1 << 20; 2])
    }

    /// The wood floor's planks made to tile along s as well as t (its noise wraps), for a
    /// floor with its texture repeated (`uv_scale`).
    pub fn planks(size: u32) -> RgbaImage {
        planks_with(size, [3, 64])
    }

    /// Planks whose ring warp and grain noise wrap every `periods` lattice cells along s.
    fn planks_with(size: u32, periods: [i32; 2]) -> RgbaImage {
        const PLANKS: u32 = 5;
        let light = [0.80, 0.58, 0.36];
        let dark = [0.50, 0.30, 0.15];
        RgbaImage::from_fn(size, size, |x, y| {
            let u = x as f32 / size as f32;
            let v = y as f32 / size as f32;
            let plank = (v * PLANKS as f32).floor() as i32;
            let across = v * PLANKS as f32 - plank as f32;
            // Each plank is cut at its own depth and offset from its log's heart.
            let depth = 0.3 + 1.2 * hash(plank, 0, 7);
            let offset = hash(plank, 1, 7) * 10.0;
            let centre = across - 0.5 + 0.8 * (hash(plank, 2, 7) - 0.5);
            let warp = 0.25 * fbm(u * 3.0 + offset, across * 2.0, periods[0], 3, 11);
            let radius = (centre * centre + depth * depth).sqrt();
            let ring = (radius * 14.0 + warp * 6.0).fract();
            let ring = ring * ring * (3.0 - 2.0 * ring);
            let grain = fbm(u * 64.0 + offset, across * 4.0, periods[1], 2, 13);
            let mut colour = mix(light, dark, 0.15 + 0.55 * ring + 0.3 * (grain - 0.5));
            // Dark joints between planks.
            let seam = across.min(1.0 - across) * size as f32 / PLANKS as f32;
            if seam < 1.0 {
                colour = mix(colour, [0.2, 0.11, 0.05], 1.0 - seam);
            }
            pixel(colour)
        })
    }

    /// A planet in equirectangular projection (s round the equator, t pole to pole): oceans,
    /// land, ice caps, and a faint grid every 30° that shows how the map wraps.
    pub fn sphere(width: u32) -> RgbaImage {
        let height = width / 2;
        let deep = [0.03, 0.10, 0.32];
        let shallow = [0.10, 0.35, 0.60];
        let lowland = [0.20, 0.45, 0.15];
        let highland = [0.55, 0.45, 0.28];
        let ice = [0.92, 0.95, 0.97];
        RgbaImage::from_fn(width, height, |x, y| {
            let u = (x as f32 + 0.5) / width as f32;
            let v = (y as f32 + 0.5) / height as f32;
            let h = fbm(u * 8.0, v * 4.0, 8, 6, 3);
            let mut colour = if h < 0.5 {
                mix(deep, shallow, (h - 0.3) / 0.2)
            } else {
                mix(lowland, highland, (h - 0.5) / 0.2)
            };
            let polar = (v - 0.5).abs() * 2.0 + 0.1 * (fbm(u * 16.0, v * 8.0, 16, 3, 5) - 0.5);
            if polar > 0.85 {
                colour = ice;
            }
            // Distance in pixels to the nearest line of a grid with `cells` cells over `pixels`.
            let grid = |w: f32, cells: f32, pixels: u32| {
                let f = (w * cells).fract();
                f.min(1.0 - f) * (pixels as f32 / cells)
            };
            if grid(u, 12.0, width) < 0.8 || grid(v, 6.0, height) < 0.8 {
                colour = mix(colour, [1.0, 1.0, 1.0], 0.35);
            }
            pixel(colour)
        })
    }

    /// Encodes an image as PNG bytes.
    pub fn png_bytes(image: &RgbaImage) -> Vec<u8> {
        let mut bytes = Vec::new();
        image
            .write_to(
                &mut std::io::Cursor::new(&mut bytes),
                image::ImageFormat::Png,
            )
            .expect("encoding to memory cannot fail");
        bytes
    }
}

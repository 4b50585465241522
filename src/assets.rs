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
        BuiltinTexture::BricksNormal => include_bytes!("../assets/bricks_normal.png"),
        BuiltinTexture::BumpsNormal => include_bytes!("../assets/bumps_normal.png"),
        BuiltinTexture::BumpsHeight => include_bytes!("../assets/bumps_height.png"),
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
        // From the page's files in the web page.
        TextureSource::File(file) => image::ImageReader::new(std::io::BufReader::new(
            crate::limits::open_file(file).ok()?,
        ))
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
    Ok(load_image(source)?.to_rgba8())
}

/// As [`load`], the image as it was stored (a 16-bit PNG keeps its 16 bits: a normal map's).
pub fn load_image(source: &TextureSource) -> Result<image::DynamicImage, TextureError> {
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
    decode_image_named(source, &bytes)
}

/// Decodes the encoded bytes of the texture `source` names, the error naming it.
pub fn decode_named(source: &TextureSource, bytes: &[u8]) -> Result<RgbaImage, TextureError> {
    Ok(decode_image_named(source, bytes)?.to_rgba8())
}

/// As [`decode_named`], the image as it was stored.
pub fn decode_image_named(
    source: &TextureSource,
    bytes: &[u8],
) -> Result<image::DynamicImage, TextureError> {
    decode_image(bytes).map_err(|e| TextureError::Decode {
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
    Ok(decode_image(bytes)?.to_rgba8())
}

/// As [`decode`], the image as it was stored (8 or 16 bits a channel, grey or colour).
pub fn decode_image(bytes: &[u8]) -> Result<image::DynamicImage, DecodeError> {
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
    Ok(crate::guard::without_panic(|| reader.decode()).ok_or(DecodeError::Damaged)??)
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

    /// A height field's normal map, as 8-bit RGB with 128 standing for 0 (`relief`'s
    /// convention): `slope(x, y)` is the height's gradient in texels (x right, y down the
    /// picture), heights in texels too.
    fn normal_map(width: u32, height: u32, slope: impl Fn(f32, f32) -> [f32; 2]) -> RgbaImage {
        RgbaImage::from_fn(width, height, |x, y| {
            let [dx, dy] = slope(x as f32 + 0.5, y as f32 + 0.5);
            // y up the picture: the slope down it, negated twice.
            let n = [-dx, dy, 1.0];
            let length = (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt();
            let [r, g, b] = n.map(|c| (128.0 + 127.0 * c / length + 0.5).floor() as u8);
            Rgba([r, g, b, 255])
        })
    }

    /// The bumps' height at a point of a cell, 0..1: (1 − r²)², r the distance from the
    /// cell's centre over its half width; and its gradient per cell half width.
    fn bump(cx: f32, cy: f32) -> (f32, [f32; 2]) {
        let r2 = cx * cx + cy * cy;
        if r2 >= 1.0 {
            return (0.0, [0.0, 0.0]);
        }
        let fall = 1.0 - r2;
        (fall * fall, [-4.0 * cx * fall, -4.0 * cy * fall])
    }

    /// Where a texel is in its bump's cell, −1..1 each way, for `cells` × `cells` bumps.
    fn bump_cell(x: f32, y: f32, size: u32, cells: u32) -> (f32, f32) {
        let cell = size as f32 / cells as f32;
        let at = |v: f32| (v / cell).fract() * 2.0 - 1.0;
        (at(x), at(y))
    }

    /// The bumps' cells across the map, and how high a bump stands, in texels.
    const BUMP_CELLS: u32 = 8;
    const BUMP_DEPTH: f32 = 8.0;

    /// `builtin:bumps_normal`: 8 × 8 round bumps, each (1 − r²)² high, tiling.
    pub fn bumps_normal(size: u32) -> RgbaImage {
        let per_texel = 2.0 * BUMP_CELLS as f32 / size as f32;
        normal_map(size, size, |x, y| {
            let (cx, cy) = bump_cell(x, y, size, BUMP_CELLS);
            let (_, [gx, gy]) = bump(cx, cy);
            [BUMP_DEPTH * gx * per_texel, BUMP_DEPTH * gy * per_texel]
        })
    }

    /// `builtin:bumps_height`: the same bumps as heights (black low, white high), for a
    /// `bump_map`.
    pub fn bumps_height(size: u32) -> RgbaImage {
        RgbaImage::from_fn(size, size, |x, y| {
            let (cx, cy) = bump_cell(x as f32 + 0.5, y as f32 + 0.5, size, BUMP_CELLS);
            let (h, _) = bump(cx, cy);
            pixel([h, h, h])
        })
    }

    /// `builtin:bricks_normal`: bricks in running bond, 4 across and 8 high, their edges
    /// bevelled down into recessed mortar; tiling.
    pub fn bricks_normal(size: u32) -> RgbaImage {
        let (brick_w, brick_h) = (size as f32 / 4.0, size as f32 / 8.0);
        let mortar = size as f32 / 128.0;
        let bevel = size as f32 / 64.0;
        let depth = size as f32 / 64.0;
        normal_map(size, size, |x, y| {
            let row = (y / brick_h).floor();
            let shift = if row as i32 % 2 == 1 {
                brick_w * 0.5
            } else {
                0.0
            };
            let u = (x + shift).rem_euclid(brick_w);
            let v = y - row * brick_h;
            // The nearest edge of the brick, and which way is up the bevel from it.
            let edges = [
                (u, [1.0, 0.0]),
                (brick_w - u, [-1.0, 0.0]),
                (v, [0.0, 1.0]),
                (brick_h - v, [0.0, -1.0]),
            ];
            let (distance, inward) =
                edges.into_iter().fold(
                    (f32::MAX, [0.0, 0.0]),
                    |best, e| if e.0 < best.0 { e } else { best },
                );
            // Height rises from 0 at the mortar's edge to 1 over the bevel: 3t² − 2t³.
            let t = (distance - 0.5 * mortar) / bevel;
            if !(0.0..1.0).contains(&t) {
                return [0.0, 0.0];
            }
            let rise = depth * 6.0 * t * (1.0 - t) / bevel;
            [rise * inward[0], rise * inward[1]]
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

//! Relief maps: a normal map or a bump map made into what the shader reads (a tangent-space
//! vector per texel, as half floats), and the CPU reference of how the shader samples it and
//! bends N with it (`relief_sample` and `relief_normal` in shaders/scene.wgsl: keep in sync).
//!
//! The shader reads the four texels itself (`textureLoad`) and weighs them with the same f32
//! arithmetic as [`ReliefMap::sample`], so GPU and CPU agree on every GPU, whatever its
//! filtering hardware's precision.

use glam::{Vec2, Vec3, Vec4};
use half::f16;
use image::DynamicImage;

use crate::scene::ReliefKind;

/// A relief map as the GPU holds it: per texel the tangent-space vector (x along T, y along B,
/// z along N, green up), row by row from the top of the picture.
#[derive(Clone, Debug, PartialEq)]
pub struct ReliefMap {
    pub width: u32,
    pub height: u32,
    /// (x, y, z, 0), rounded to half floats: the bytes uploaded, and what the CPU samples.
    pub texels: Vec<[f16; 4]>,
}

/// A channel of `bits` bits as a signed value: the middle code (128, or 32768) is exactly 0,
/// the top one 1, so a flat map (128, 128, 255) bends nothing.
fn signed(value: u16, bits: u32) -> f32 {
    let middle = (1u32 << (bits - 1)) as f32;
    ((value as f32 - middle) / (middle - 1.0)).clamp(-1.0, 1.0)
}

fn texel(v: Vec3) -> [f16; 4] {
    [v.x, v.y, v.z, 0.0].map(f16::from_f32)
}

impl ReliefMap {
    /// The map that bends nothing: what an object without one is drawn with.
    pub fn flat() -> ReliefMap {
        ReliefMap {
            width: 1,
            height: 1,
            texels: vec![texel(Vec3::Z)],
        }
    }

    /// `image` read as `kind` says: a normal map's channels as signed values (16-bit images
    /// keep their precision), or a bump map's heights made into normals.
    pub fn new(image: &DynamicImage, kind: ReliefKind) -> ReliefMap {
        if image.width() == 0 || image.height() == 0 {
            return ReliefMap::flat();
        }
        match kind {
            ReliefKind::Normal(_) => ReliefMap::from_normals(image),
            ReliefKind::Bump => ReliefMap::from_heights(image),
        }
    }

    /// A normal map: RGB 0..1 standing for −1..1.
    pub fn from_normals(image: &DynamicImage) -> ReliefMap {
        let (width, height) = (image.width(), image.height());
        let texels = if is_16_bit(image) {
            image
                .to_rgb16()
                .pixels()
                .map(|p| texel(Vec3::from(p.0.map(|c| signed(c, 16)))))
                .collect()
        } else {
            image
                .to_rgb8()
                .pixels()
                .map(|p| texel(Vec3::from(p.0.map(|c| signed(c.into(), 8)))))
                .collect()
        };
        ReliefMap {
            width,
            height,
            texels,
        }
    }

    /// A bump map: its grey (Rec. 709 luma, 0 low to 1 high) as a height one texel high at
    /// white, its slopes by central differences (wrapping at the edges, as a repeated map
    /// does) made into the normal (−∂h/∂x, −∂h/∂y, 1) with y up the picture. The material's
    /// `bump_strength` scales x and y in the shader: the height of white in texels.
    pub fn from_heights(image: &DynamicImage) -> ReliefMap {
        let (width, height) = (image.width(), image.height());
        let rgb = image.to_rgb32f();
        let heights: Vec<f32> = rgb
            .pixels()
            .map(|p| 0.2126 * p.0[0] + 0.7152 * p.0[1] + 0.0722 * p.0[2])
            .collect();
        let (w, h) = (width as i64, height as i64);
        let at = |x: i64, y: i64| heights[(y.rem_euclid(h) * w + x.rem_euclid(w)) as usize];
        let mut texels = Vec::with_capacity(heights.len());
        for y in 0..h {
            for x in 0..w {
                let along_x = (at(x + 1, y) - at(x - 1, y)) * 0.5;
                // Rows run down the picture; y up is the other way.
                let along_up = (at(x, y - 1) - at(x, y + 1)) * 0.5;
                texels.push(texel(Vec3::new(-along_x, -along_up, 1.0).normalize()));
            }
        }
        ReliefMap {
            width,
            height,
            texels,
        }
    }

    /// The bytes the GPU texture (`Rgba16Float`) is made of.
    pub fn bytes(&self) -> &[u8] {
        bytemuck::cast_slice(&self.texels)
    }

    /// The bytes it takes on the GPU.
    pub fn gpu_bytes(&self) -> u64 {
        self.bytes().len() as u64
    }

    fn at(&self, x: i32, y: i32) -> Vec3 {
        let t = self.texels[(y as u32 * self.width + x as u32) as usize];
        Vec3::new(t[0].to_f32(), t[1].to_f32(), t[2].to_f32())
    }

    /// The bilinear sample at `uv` (texel centres at half-texels, as a sampler's): s wraps; t
    /// wraps when `repeat_t`, else stops at the first and last rows (a texture shown once, as
    /// the colour texture's sampler does at a sphere's poles). Not normalised.
    pub fn sample(&self, uv: Vec2, repeat_t: bool) -> Vec3 {
        let size = Vec2::new(self.width as f32, self.height as f32);
        let at = uv * size - 0.5;
        let base = at.floor();
        let f = at - base;
        let (w, h) = (self.width as i32, self.height as i32);
        let x0 = (base.x as i32).rem_euclid(w);
        let x1 = (x0 + 1).rem_euclid(w);
        let row = |y: i32| {
            if repeat_t {
                y.rem_euclid(h)
            } else {
                y.clamp(0, h - 1)
            }
        };
        let (y0, y1) = (row(base.y as i32), row(base.y as i32 + 1));
        let top = self.at(x0, y0).lerp(self.at(x1, y0), f.x);
        let bottom = self.at(x0, y1).lerp(self.at(x1, y1), f.x);
        top.lerp(bottom, f.y)
    }
}

fn is_16_bit(image: &DynamicImage) -> bool {
    matches!(
        image,
        DynamicImage::ImageLuma16(_)
            | DynamicImage::ImageLumaA16(_)
            | DynamicImage::ImageRgb16(_)
            | DynamicImage::ImageRgba16(_)
    )
}

/// A point's tangent frame, from the interpolated N and tangent (xyz and the handedness w):
/// T made perpendicular to N, B = w·(N × T). None where the tangent has no direction there (a
/// mesh without texture coordinates).
pub fn frame(n: Vec3, tangent: Vec4) -> Option<(Vec3, Vec3)> {
    let t = tangent.truncate() - n * n.dot(tangent.truncate());
    if t.length_squared() < 1e-12 {
        return None;
    }
    let t = t.normalize();
    Some((t, n.cross(t) * tangent.w))
}

/// N bent by a map's sample `m`: its x and y scaled by `strength` (y by `y_sign` too, for a
/// DirectX map), then taken from tangent space to the world through (T, B, N). N itself where
/// there is no frame or the scaled sample vanishes.
pub fn bent_normal(n: Vec3, tangent: Vec4, m: Vec3, strength: f32, y_sign: f32) -> Vec3 {
    let Some((t, b)) = frame(n, tangent) else {
        return n;
    };
    let local = Vec3::new(m.x * strength, m.y * strength * y_sign, m.z);
    if local.length_squared() < 1e-12 {
        return n;
    }
    (t * local.x + b * local.y + n * local.z).normalize()
}

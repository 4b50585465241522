//! Exposure and the tone mappers: what takes a lit value, which may pass 1, into the 0..1 a
//! picture holds. The CPU reference of `tone_map` in shaders/scene.wgsl, line for line.

use glam::{Mat3, Vec3};

use crate::scene::ToneMapping;

/// What the lit value is multiplied by at `ev` stops: 2^ev (exactly 1 at 0).
pub fn exposure_scale(ev: f32) -> f32 {
    ev.exp2()
}

/// `x` (linear, exposed, each channel ≥ 0) through `tone`; the result is clamped to 0..1
/// afterwards by the colour space's encoding.
pub fn tone_map(tone: ToneMapping, x: Vec3) -> Vec3 {
    match tone {
        ToneMapping::None => x,
        ToneMapping::Reinhard => x / (Vec3::ONE + x),
        ToneMapping::Aces => aces(x),
        ToneMapping::Agx => agx(x),
        ToneMapping::KhronosNeutral => khronos_neutral(x),
    }
}

/// Krzysztof Narkowicz, "ACES Filmic Tone Mapping Curve" (2015): x(2.51x + 0.03) /
/// (x(2.43x + 0.59) + 0.14).
fn aces(x: Vec3) -> Vec3 {
    let curve = (x * (2.51 * x + 0.03)) / (x * (2.43 * x + 0.59) + 0.14);
    curve.clamp(Vec3::ZERO, Vec3::ONE)
}

/// AgX as three.js's `tonemapping_pars_fragment` has it from r160 (Filament's, after
/// Blender's, in Rec. 2020 primaries): the published matrices (columns, as GLSL's `mat3`
/// takes them), a log2 encoding from −12.47393 to 4.026069 EV and the sigmoid polynomial
/// fitted by Benjamin Wrensch ("Minimal AgX implementation", iolite, 2023).
fn agx(x: Vec3) -> Vec3 {
    let srgb_to_rec2020 = Mat3::from_cols(
        Vec3::new(0.6274, 0.0691, 0.0164),
        Vec3::new(0.3293, 0.9195, 0.0880),
        Vec3::new(0.0433, 0.0113, 0.8956),
    );
    let rec2020_to_srgb = Mat3::from_cols(
        Vec3::new(1.6605, -0.1246, -0.0182),
        Vec3::new(-0.5876, 1.1329, -0.1006),
        Vec3::new(-0.0728, -0.0083, 1.1187),
    );
    let inset = Mat3::from_cols(
        Vec3::new(0.856_627_15, 0.137_318_97, 0.111_898_21),
        Vec3::new(0.095_121_24, 0.761_242, 0.076_799_42),
        Vec3::new(0.048_251_61, 0.101_439_04, 0.811_302_37),
    );
    let outset = Mat3::from_cols(
        Vec3::new(1.127_100_6, -0.141_329_76, -0.141_329_76),
        Vec3::new(-0.110_606_64, 1.157_823_7, -0.110_606_64),
        Vec3::new(-0.016_493_939, -0.016_493_939, 1.251_936_4),
    );
    const MIN_EV: f32 = -12.47393;
    const MAX_EV: f32 = 4.026069;
    let c = inset * (srgb_to_rec2020 * x);
    let encoded = ((c.max(Vec3::splat(1e-10)).map(f32::log2) - Vec3::splat(MIN_EV))
        / (MAX_EV - MIN_EV))
        .clamp(Vec3::ZERO, Vec3::ONE);
    let x2 = encoded * encoded;
    let x4 = x2 * x2;
    let sigmoid = 15.5 * x4 * x2 - 40.14 * x4 * encoded + 31.96 * x4 - 6.868 * x2 * encoded
        + 0.4298 * x2
        + 0.1191 * encoded
        - Vec3::splat(0.00232);
    let linear = (outset * sigmoid).max(Vec3::ZERO).powf(2.2);
    (rec2020_to_srgb * linear).clamp(Vec3::ZERO, Vec3::ONE)
}

/// Khronos PBR Neutral (the Khronos 3D Formats Working Group's reference, 2024): start of
/// compression 0.8 − 0.04, desaturation 0.15.
fn khronos_neutral(x: Vec3) -> Vec3 {
    const START: f32 = 0.8 - 0.04;
    const DESATURATION: f32 = 0.15;
    let low = x.min_element();
    let offset = if low < 0.08 {
        low - 6.25 * low * low
    } else {
        0.04
    };
    let c = x - Vec3::splat(offset);
    let peak = c.max_element();
    if peak < START {
        return c;
    }
    let d = 1.0 - START;
    let new_peak = 1.0 - d * d / (peak + d - START);
    let c = c * (new_peak / peak);
    let g = 1.0 - 1.0 / (DESATURATION * (peak - new_peak) + 1.0);
    c.lerp(Vec3::splat(new_peak), g)
}

/// The false-colour view's bands: the Rec. 709 luminance of the exposed value, in stops (EV)
/// from 1.0, each band the colour it is shown in (sRGB bytes, written as they are). A band
/// holds the luminances from its stop up to the next band's; the first takes everything
/// darker, the last everything brighter.
pub const FALSE_COLOUR_BANDS: [(f32, [u8; 3]); 10] = [
    (f32::NEG_INFINITY, [16, 16, 32]),
    (-7.0, [48, 24, 112]),
    (-6.0, [32, 64, 200]),
    (-5.0, [24, 140, 230]),
    (-4.0, [40, 190, 170]),
    (-3.0, [70, 180, 70]),
    (-2.0, [170, 210, 60]),
    (-1.0, [240, 220, 70]),
    (0.0, [240, 120, 40]),
    (2.0, [230, 40, 140]),
];

/// Where a pixel whose value passed 1 in some channel (before tone mapping) is striped:
/// diagonal stripes of white, 4 pixels wide, 4 apart (x + y, in 4s, even).
pub const STRIPE_SHIFT: i32 = 2;

/// Rec. 709 luminance of a linear value.
pub fn luminance(x: Vec3) -> f32 {
    x.dot(Vec3::new(0.2126, 0.7152, 0.0722))
}

/// The luminance of `exposed` in stops from 1.0 (−∞ for black).
pub fn stops(exposed: Vec3) -> f32 {
    luminance(exposed).max(0.0).log2()
}

/// The false-colour view of the exposed value at image pixel `pixel`: its band's colour, or
/// white on the stripes where a channel passed 1. Stored values (0..1), not encoded again.
pub fn false_colour(exposed: Vec3, pixel: [i32; 2]) -> Vec3 {
    let past_one = exposed.max_element() > 1.0;
    if past_one && ((pixel[0] + pixel[1]) >> STRIPE_SHIFT) & 1 == 0 {
        return Vec3::ONE;
    }
    let ev = stops(exposed);
    let band = FALSE_COLOUR_BANDS
        .iter()
        .rev()
        .find(|(from, _)| ev >= *from)
        .unwrap_or(&FALSE_COLOUR_BANDS[0]);
    Vec3::from(band.1.map(|c| c as f32 / 255.0))
}

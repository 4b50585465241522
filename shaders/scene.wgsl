// The lit scene: the course's Phong model and its variants, one pipeline for every mode.
// The CPU reference of the same maths is src/shading.rs: keep the two in sync.

// Keep in sync with `LightUniform` in src/render/uniforms.rs. Colours in the working colour
// space.
struct Light {
    position: vec3<f32>,
    kind: u32,
    // Unit; where the light travels.
    direction: vec3<f32>,
    cos_inner: f32,
    ambient: vec3<f32>,
    cos_outer: f32,
    diffuse: vec4<f32>,
    specular: vec4<f32>,
    // kc, kl, kq, unused
    attenuation: vec4<f32>,
}

// Keep in sync with `limits::MAX_LIGHTS` (a test reads it).
const MAX_LIGHTS: u32 = 8u;

// How many lights are on (`frame.light_count`): each count has its pipelines, so the light
// loop has a constant length (llvmpipe runs a loop of unknown length under masks, which cost
// the course's one light a third of a frame).
override LIGHT_COUNT: u32 = 1u;

// True for a float target (EXR captures): the lit modes write their value after exposure and
// before tone mapping, unclamped (at most a half float's largest), and the unlit ones theirs;
// nothing is encoded. Colours made for the screen (normals, false colour) are written as the
// working values their bytes stand for. `Pixels::Radiance` in src/render/target.rs; the CPU
// reference is `shading::Output` with `radiance`, and RADIANCE_MAX is `shading::RADIANCE_MAX`.
override RADIANCE: bool = false;
const RADIANCE_MAX: f32 = 65504.0;

// The most taps a shadowed light's filter reads (1, 9, 16 or 25); 0 where no light that is on
// casts shadows: then the shader has no shadow lookup at all (on a CPU rasteriser the code
// alone, never run, costs most of a frame). A constant, so the taps' loop has a fixed length.
// `SHADOW_TAPS` in src/render/pipelines.rs.
override SHADOW_TAPS: u32 = 0u;
// True for the diagnostic view (`shadow_diagnostic`): the lit modes show what the maps do.
override SHADOW_DIAGNOSIS: bool = false;
// True where some part drawn has a relief map: without one the shader reads none at all (on
// a CPU rasteriser the code alone, never run, cost a fifth of the course's frame).
override RELIEF: bool = false;

const LIGHT_POINT: u32 = 0u;
const LIGHT_DIRECTIONAL: u32 = 1u;
const LIGHT_SPOT: u32 = 2u;

// Keep in sync with `FrameUniform` in src/render/uniforms.rs.
struct Frame {
    view_from_world: mat4x4<f32>,
    clip_from_view: mat4x4<f32>,
    eye: vec4<f32>,
    // The whole image's size and this tile's origin in it, in pixels: (W, H, x, y).
    image_origin: vec4<f32>,
    // This tile's size in pixels (the whole image's when not tiled).
    tile_size: vec2<f32>,
    mode: u32,
    color_space: u32,
    // The lights that are on: the first `light_count` of `lights`.
    light_count: u32,
    // The lit modes' value is multiplied by this (2^exposure_ev), then tone mapped (`TONE_*`).
    // Where a shader written before these fields had padding: it still reads `lights` right.
    exposure: f32,
    tone_mapping: u32,
    // 1: the lit modes show the exposed value's luminance in false colour (`false_colour`).
    false_colour: u32,
    lights: array<Light, MAX_LIGHTS>,
}

// Keep in sync with `ObjectUniform` in src/render/uniforms.rs.
struct Object {
    world_from_object: mat4x4<f32>,
    // Inverse-transpose of world_from_object: normals stay perpendicular under any scale.
    world_from_object_normal: mat4x4<f32>,
    // Solid colour, or the checker's `color`; working colour space.
    color: vec4<f32>,
    other: vec4<f32>,
    // Ka, Kd; Ks with the shininess n in w.
    ambient: vec4<f32>,
    diffuse: vec4<f32>,
    specular_shininess: vec4<f32>,
    cells: vec2<f32>,
    material: u32,
    opacity: f32,
    // The texture's repeats along s and t.
    uv_scale: vec2<f32>,
    // GGX's α: the roughness, or the one the shininess stands for.
    alpha: f32,
    // The relief map: (1 where there is one, its strength, its green's sign, −1 where the
    // transform mirrors). A shader written before it reads only what comes before.
    relief: vec4<f32>,
}

// Keep in sync with `Shading::info` (src/scene/mod.rs): a test reads these constants and checks
// each against the Rust table.
const MODE_PHONG: u32 = 0u;
const MODE_BLINN_PHONG: u32 = 1u;
const MODE_GOURAUD: u32 = 2u;
const MODE_FLAT: u32 = 3u;
const MODE_UNLIT: u32 = 4u;
const MODE_NORMALS: u32 = 5u;
const MODE_AMBIENT: u32 = 6u;
const MODE_DIFFUSE: u32 = 7u;
const MODE_SPECULAR: u32 = 8u;
const MODE_PHONG_NORMALIZED: u32 = 9u;
const MODE_BLINN_PHONG_NORMALIZED: u32 = 10u;
const MODE_GGX: u32 = 11u;
const MODE_TANGENTS: u32 = 12u;

const PI: f32 = 3.14159265358979;

const SPACE_LINEAR: u32 = 0u;

// Keep in sync with `ToneMapping::gpu_index` (src/scene/mode.rs): a test checks them.
const TONE_NONE: u32 = 0u;
const TONE_REINHARD: u32 = 1u;
const TONE_ACES: u32 = 2u;
const TONE_AGX: u32 = 3u;
const TONE_KHRONOS_NEUTRAL: u32 = 4u;

const MATERIAL_COLOR: u32 = 0u;
const MATERIAL_TEXTURE: u32 = 1u;
const MATERIAL_CHECKER: u32 = 2u;

@group(0) @binding(0) var<uniform> frame: Frame;
// The frame's: anisotropic, or plain for the cheaper frames drawn while the scene moves.
@group(0) @binding(1) var surface_sampler: sampler;
// For a texture repeated (`uv_scale` not 1, 1): wraps along t too.
@group(0) @binding(2) var repeat_sampler: sampler;
@group(1) @binding(0) var<uniform> object: Object;
@group(1) @binding(1) var surface_texture: texture_2d<f32>;
// Tangent-space normals (x along T, y along B, z along N), read texel by texel: keep
// `relief_sample` in sync with `ReliefMap::sample` (src/relief.rs).
@group(1) @binding(2) var relief_map: texture_2d<f32>;
// `surface_texture` again, for the repeat sampler: OpenGL (WebGL 2) pairs each texture with one
// sampler.
@group(1) @binding(3) var surface_texture_repeated: texture_2d<f32>;

// Keep in sync with `ShadowLightUniform` in src/render/uniforms.rs: one light's shadow map and
// how it is read (the CPU twin is src/shadow.rs).
struct ShadowLight {
    // Its first layer in `shadow_maps` (a point light's six follow); 0 with `on` 0: no map.
    layer: u32,
    // Its filter's taps: `tap_count` of `shadows.taps` from `first_tap`.
    first_tap: u32,
    on: u32,
    kind: u32,
    bias: f32,
    slope_bias: f32,
    normal_bias: f32,
    // Depths are divided by it.
    range: f32,
    // A texel's width in the world (directional), or at unit distance (point, spot).
    texel: f32,
    map_size: f32,
    tap_count: u32,
    // The light's position, or a directional light's box's near-side centre.
    origin: vec3<f32>,
    direction: vec3<f32>,
}

// Keep in sync with `limits::MAX_LIGHTS` × 6 (a point light's cube).
const MAX_SHADOW_LAYERS: u32 = 48u;
// Every filter's taps, one after another: `uniforms::SHADOW_TAPS`.
const SHADOW_TAP_TABLE: u32 = 51u;

// Keep in sync with `ShadowUniform` in src/render/uniforms.rs.
struct Shadows {
    lights: array<ShadowLight, MAX_LIGHTS>,
    clip_from_world: array<mat4x4<f32>, MAX_SHADOW_LAYERS>,
    // Each filter's taps in texels from the point (xy): `ShadowFilter::taps`.
    taps: array<vec4<f32>, SHADOW_TAP_TABLE>,
    // The side of every layer of `shadow_maps`; a light's map fills `map_size` of it.
    array_side: f32,
}

// `shadow::MAX_SLOPE` and `shadow::NEAR`, `shadow::OWN_DEPTH`.
const MAX_SLOPE: f32 = 10.0;
const SHADOW_NEAR: f32 = 0.01;
const OWN_DEPTH: f32 = 1e-5;

@group(0) @binding(3) var<uniform> shadows: Shadows;
@group(0) @binding(4) var shadow_maps: texture_depth_2d_array;
// Nearest, LessEqual: 1 where the reference is at most the stored depth (lit).
@group(0) @binding(5) var shadow_sampler: sampler_comparison;

struct VertexIn {
    @location(0) position: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) uv: vec2<f32>,
    // T along s, and in w the handedness: B = w·(N × T) points up the texture.
    @location(3) tangent: vec4<f32>,
}

struct VertexOut {
    @builtin(position) clip_position: vec4<f32>,
    @location(0) world_position: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) uv: vec2<f32>,
    // Gouraud only: the light terms evaluated at the vertex.
    @location(3) vertex_diffuse: vec3<f32>,
    @location(4) vertex_specular: vec3<f32>,
    // In the world, not normalised; w with the transform's mirroring in it.
    @location(5) tangent: vec4<f32>,
}

fn srgb_to_linear(c: vec3<f32>) -> vec3<f32> {
    return select(pow((c + 0.055) / 1.055, vec3(2.4)), c / 12.92, c <= vec3(0.04045));
}

fn linear_to_srgb(c: vec3<f32>) -> vec3<f32> {
    return select(1.055 * pow(c, vec3(1.0 / 2.4)) - 0.055, c * 12.92, c <= vec3(0.0031308));
}

fn to_working(stored: vec3<f32>) -> vec3<f32> {
    if frame.color_space == SPACE_LINEAR {
        return srgb_to_linear(stored);
    }
    return stored;
}

fn to_stored(working: vec3<f32>) -> vec3<f32> {
    let clamped = clamp(working, vec3(0.0), vec3(1.0));
    if frame.color_space == SPACE_LINEAR {
        return linear_to_srgb(clamped);
    }
    return clamped;
}

// Exposure and the tone mapper (the CPU reference is src/tone.rs, line for line); `to_stored`
// clamps and encodes afterwards.
fn tone_map(working: vec3<f32>) -> vec3<f32> {
    let x = working * frame.exposure;
    switch frame.tone_mapping {
        case TONE_REINHARD: {
            return x / (vec3(1.0) + x);
        }
        case TONE_ACES: {
            return clamp((x * (2.51 * x + 0.03)) / (x * (2.43 * x + 0.59) + 0.14), vec3(0.0), vec3(1.0));
        }
        case TONE_AGX: {
            return agx(x);
        }
        case TONE_KHRONOS_NEUTRAL: {
            return khronos_neutral(x);
        }
        default: {
            return x;
        }
    }
}

// AgX as three.js draws it from r160: see `agx` in src/tone.rs for where its numbers come from.
fn agx(x: vec3<f32>) -> vec3<f32> {
    let srgb_to_rec2020 = mat3x3<f32>(
        vec3(0.6274, 0.0691, 0.0164),
        vec3(0.3293, 0.9195, 0.0880),
        vec3(0.0433, 0.0113, 0.8956),
    );
    let rec2020_to_srgb = mat3x3<f32>(
        vec3(1.6605, -0.1246, -0.0182),
        vec3(-0.5876, 1.1329, -0.1006),
        vec3(-0.0728, -0.0083, 1.1187),
    );
    let inset = mat3x3<f32>(
        vec3(0.85662715, 0.13731897, 0.11189821),
        vec3(0.09512124, 0.761242, 0.07679942),
        vec3(0.04825161, 0.10143904, 0.81130237),
    );
    let outset = mat3x3<f32>(
        vec3(1.1271006, -0.14132976, -0.14132976),
        vec3(-0.11060664, 1.1578237, -0.11060664),
        vec3(-0.016493939, -0.016493939, 1.2519364),
    );
    let min_ev = -12.47393;
    let max_ev = 4.026069;
    let c = inset * (srgb_to_rec2020 * x);
    let e = clamp((log2(max(c, vec3(1e-10))) - min_ev) / (max_ev - min_ev), vec3(0.0), vec3(1.0));
    let e2 = e * e;
    let e4 = e2 * e2;
    let sigmoid = 15.5 * e4 * e2 - 40.14 * e4 * e + 31.96 * e4 - 6.868 * e2 * e + 0.4298 * e2
        + 0.1191 * e - 0.00232;
    let linear = pow(max(outset * sigmoid, vec3(0.0)), vec3(2.2));
    return clamp(rec2020_to_srgb * linear, vec3(0.0), vec3(1.0));
}

// Khronos PBR Neutral: compression from 0.76, desaturation 0.15.
fn khronos_neutral(x: vec3<f32>) -> vec3<f32> {
    let start = 0.8 - 0.04;
    let desaturation = 0.15;
    let low = min(x.r, min(x.g, x.b));
    let offset = select(0.04, low - 6.25 * low * low, low < 0.08);
    let c = x - offset;
    let peak = max(c.r, max(c.g, c.b));
    if peak < start {
        return c;
    }
    let d = 1.0 - start;
    let new_peak = 1.0 - d * d / (peak + d - start);
    let g = 1.0 - 1.0 / (desaturation * (peak - new_peak) + 1.0);
    return mix(c * (new_peak / peak), vec3(new_peak), g);
}

// The false-colour view: the exposed value's Rec. 709 luminance in stops from 1.0, one colour a
// band, white stripes where a channel passed 1. `false_colour` in src/tone.rs, whose
// FALSE_COLOUR_BANDS these are (a test renders every band).
fn false_colour(exposed: vec3<f32>, pixel: vec2<i32>) -> vec3<f32> {
    if max(exposed.r, max(exposed.g, exposed.b)) > 1.0 && ((pixel.x + pixel.y) >> 2u) % 2 == 0 {
        return vec3(1.0);
    }
    var stops = array<f32, 10>(-1e30, -7.0, -6.0, -5.0, -4.0, -3.0, -2.0, -1.0, 0.0, 2.0);
    var colours = array<vec3<f32>, 10>(
        vec3(16.0, 16.0, 32.0),
        vec3(48.0, 24.0, 112.0),
        vec3(32.0, 64.0, 200.0),
        vec3(24.0, 140.0, 230.0),
        vec3(40.0, 190.0, 170.0),
        vec3(70.0, 180.0, 70.0),
        vec3(170.0, 210.0, 60.0),
        vec3(240.0, 220.0, 70.0),
        vec3(240.0, 120.0, 40.0),
        vec3(230.0, 40.0, 140.0),
    );
    let ev = log2(max(dot(exposed, vec3(0.2126, 0.7152, 0.0722)), 0.0));
    var colour = colours[0];
    for (var i = 1u; i < 10u; i++) {
        if ev >= stops[i] {
            colour = colours[i];
        }
    }
    return colour / 255.0;
}

struct LightTerms {
    ambient: vec3<f32>,
    diffuse: vec3<f32>,
    specular: vec3<f32>,
}

// L, the unit vector from p towards the light, and att · spot, the share of Ld and Ls that
// reaches p (1 / (kc + kl·d + kq·d²), 1 for a directional light, times the spot's cone factor).
// Keep in sync with `shading::incidence`.
struct Incidence {
    l: vec3<f32>,
    weight: f32,
}

// Reads the light's fields one by one from the uniform (copying the whole struct costs
// llvmpipe a third of a frame).
fn incidence(i: u32, p: vec3<f32>) -> Incidence {
    // Without branches: every kind's values are worked out and the light's picked (on a CPU
    // rasteriser a branch costs more than the arithmetic it skips).
    let kind = frame.lights[i].kind;
    let direction = frame.lights[i].direction;
    let to_light = frame.lights[i].position - p;
    let d = length(to_light);
    let towards = to_light / d;
    let k = frame.lights[i].attenuation;
    let att = 1.0 / max(k.x + k.y * d + k.z * d * d, 1e-6);
    let cos_inner = frame.lights[i].cos_inner;
    let cos_outer = frame.lights[i].cos_outer;
    let cone = clamp((dot(towards, -direction) - cos_outer) / (cos_inner - cos_outer), 0.0, 1.0);
    let spot = select(1.0, cone, kind == LIGHT_SPOT);
    let directional = kind == LIGHT_DIRECTIONAL;
    return Incidence(select(towards, -direction, directional), select(att * spot, 1.0, directional));
}

// One light's specular term, before its value and att·spot multiply in: what colours it (Ks,
// or GGX's Fresnel F) in rgb, its number in w, for N·L > 0. `mode` picks the model; modes of
// no model of their own (Gouraud, flat, the single terms) take the course's Phong. Keep in
// sync with `brdf::specular`.
fn specular(mode: u32, n: vec3<f32>, l: vec3<f32>, v: vec3<f32>, n_dot_l: f32) -> vec4<f32> {
    let ks = object.specular_shininess.rgb;
    let shininess = object.specular_shininess.w;
    switch mode {
        case MODE_BLINN_PHONG: {
            return vec4(ks, power(dot(n, normalize(l + v)), shininess));
        }
        case MODE_PHONG_NORMALIZED: {
            let c = dot(2.0 * n_dot_l * n - l, v);
            return vec4(ks, (shininess + 2.0) * 0.5 * power(c, shininess) * n_dot_l);
        }
        case MODE_BLINN_PHONG_NORMALIZED: {
            let c = dot(n, normalize(l + v));
            return vec4(ks, (shininess + 8.0) * 0.125 * power(c, shininess) * n_dot_l);
        }
        case MODE_GGX: {
            let h = normalize(l + v);
            let n_dot_h = dot(n, h);
            let n_dot_v = dot(n, v);
            let a2 = object.alpha * object.alpha;
            let spread = n_dot_h * n_dot_h * (a2 - 1.0) + 1.0;
            let d = a2 / (PI * spread * spread);
            let vis = 0.5 / (n_dot_l * sqrt(n_dot_v * n_dot_v * (1.0 - a2) + a2)
                + n_dot_v * sqrt(n_dot_l * n_dot_l * (1.0 - a2) + a2));
            let m = 1.0 - max(dot(v, h), 0.0);
            let m2 = m * m;
            let f = ks + (vec3(1.0) - ks) * (m2 * m2 * m);
            // Behind the eye's horizon nothing (and no NaN from a half vector of L = −V).
            let seen = n_dot_v > 0.0;
            return vec4(select(vec3(0.0), f, seen), select(0.0, PI * d * vis * n_dot_l, seen));
        }
        default: {
            return vec4(ks, power(dot(2.0 * n_dot_l * n - l, v), shininess));
        }
    }
}

// The Phong models' cosine raised to n, 0 where the cosine is not positive.
fn power(cosine: f32, n: f32) -> f32 {
    return select(0.0, pow(cosine, n), cosine > 0.0);
}

// The depth a light's map stores for world point p: along a directional light's direction from
// its box's near side, else the distance from the light; over the map's range. Keep in sync
// with `LightView::depth`.
fn light_depth(kind: u32, origin: vec3<f32>, direction: vec3<f32>, range: f32, p: vec3<f32>) -> f32 {
    if kind == LIGHT_DIRECTIONAL {
        return dot(p - origin, direction) / range;
    }
    return distance(p, origin) / range;
}

// The cube face along the largest component of d: 0 +X, 1 −X, 2 +Y, 3 −Y, 4 +Z, 5 −Z.
fn cube_face(d: vec3<f32>) -> u32 {
    let a = abs(d);
    if a.x >= a.y && a.x >= a.z {
        return select(1u, 0u, d.x >= 0.0);
    }
    if a.y >= a.z {
        return select(3u, 2u, d.y >= 0.0);
    }
    return select(5u, 4u, d.z >= 0.0);
}

// One light's shadow map read at p: the share of the filter's taps that let the light through,
// and for the diagnostic view what the point's own texel says. Keep in sync with
// `shadow::look_up` and `Lookup::diagnosis`.
struct ShadowLookup {
    visibility: f32,
    reached: bool,
    // The centre tap let the light through (the biases taken off).
    centre_lit: bool,
    // The map holds something nearer than the surface's own slope across a texel allows; never
    // where the surface is lit at more than the slope bias's largest angle (its own depth across
    // a texel passes what the biases allow, and the diagnosis says nothing of it).
    in_front: bool,
}

fn shadow_lookup(i: u32, p: vec3<f32>, n: vec3<f32>, diagnose: bool) -> ShadowLookup {
    var found = ShadowLookup(1.0, false, true, false);
    if shadows.lights[i].on == 0u {
        return found;
    }
    let kind = shadows.lights[i].kind;
    let origin = shadows.lights[i].origin;
    let direction = shadows.lights[i].direction;
    let range = shadows.lights[i].range;
    let l = select(normalize(origin - p), -direction, kind == LIGHT_DIRECTIONAL);
    let moved = p + n * shadows.lights[i].normal_bias;
    var layer = shadows.lights[i].layer;
    if kind == LIGHT_POINT {
        layer += cube_face(moved - origin);
    }
    let clip = shadows.clip_from_world[layer] * vec4(moved, 1.0);
    if clip.w <= 0.0 {
        return found;
    }
    let ndc = clip.xy / clip.w;
    let size = shadows.lights[i].map_size;
    let at = vec2((ndc.x * 0.5 + 0.5) * size, (0.5 - ndc.y * 0.5) * size);
    let depth = light_depth(kind, origin, direction, range, moved);
    if any(at < vec2(0.0)) || any(at > vec2(size)) || depth < 0.0 || depth > 1.0 {
        return found;
    }
    let c = max(abs(dot(n, l)), 1e-3);
    let tan_theta = min(sqrt(max(1.0 - c * c, 0.0)) / c, MAX_SLOPE);
    let d = moved - origin;
    var texel = shadows.lights[i].texel;
    if kind == LIGHT_SPOT {
        texel *= max(dot(d, direction), SHADOW_NEAR);
    } else if kind == LIGHT_POINT {
        texel *= max(max(abs(d.x), max(abs(d.y), abs(d.z))), SHADOW_NEAR);
    }
    let own_slope = texel * tan_theta / range;
    // The receiver's plane: how its stored depth changes a texel right and a texel down.
    let m = shadows.clip_from_world[layer];
    let right = normalize(vec3(m[0].x, m[1].x, m[2].x));
    let up = normalize(vec3(m[0].y, m[1].y, m[2].y));
    let limit = MAX_SLOPE * texel / range;
    // A plane's depth across a texel: its tilt, (n·R)/(n·L), and for a perspective the ray's
    // own turn off the axis, −L·R (0 for a directional light).
    let n_dot_l = max(dot(n, l), 1e-3);
    let across = vec2(dot(n, right) / n_dot_l - dot(l, right), dot(l, up) - dot(n, up) / n_dot_l);
    let gradient = clamp(across * (texel / range), vec2(-limit), vec2(limit));
    let reference = depth - shadows.lights[i].bias - shadows.lights[i].slope_bias * own_slope;
    // The filter's taps, in a loop of the pipeline's fixed length.
    let first = shadows.lights[i].first_tap;
    let count = shadows.lights[i].tap_count;
    var lit = 0.0;
    for (var k = 0u; k < SHADOW_TAPS; k++) {
        if k < count {
            lit += shadow_tap(at, shadows.taps[first + k].xy, size, layer, reference, gradient);
        }
    }
    found.visibility = lit / f32(max(count, 1u));
    found.reached = true;
    if diagnose {
        // The centre tap's texel, its depth compared, not loaded: GLSL (WebGL 2) cannot load a
        // depth texel.
        let centre = floor(clamp(at, vec2(0.5), vec2(size - 0.5)));
        let uv = (centre + 0.5) / shadows.array_side;
        let plane = dot(centre + 0.5 - at, gradient);
        found.centre_lit = textureSampleCompareLevel(shadow_maps, shadow_sampler, uv, layer, reference + plane) > 0.5;
        let own = depth + plane - (own_slope + OWN_DEPTH);
        found.in_front = textureSampleCompareLevel(shadow_maps, shadow_sampler, uv, layer, own) < 0.5
            && tan_theta < MAX_SLOPE;
    }
    return found;
}

// One tap `offset` texels from `at`: 1 where the reference depth (the biases taken off), moved
// along the receiver's plane to the tap's texel centre, is at most the map's depth there.
fn shadow_tap(at: vec2<f32>, offset: vec2<f32>, size: f32, layer: u32, reference: f32, gradient: vec2<f32>) -> f32 {
    let texel = floor(clamp(at + offset, vec2(0.5), vec2(size - 0.5)));
    let uv = (texel + 0.5) / shadows.array_side;
    let plane = dot(texel + 0.5 - at, gradient);
    return textureSampleCompareLevel(shadow_maps, shadow_sampler, uv, layer, reference + plane);
}

// The diagnostic view at p: acne (red) where a light's map shadows a surface with itself, the lit
// gap at a contact (orange) where something stands in front but the biases let the light
// through, else from dark blue (every shadowed light kept off) to light grey (all reach),
// shaded by N·V so that the shapes show. Keep in sync with `shadow::Lookup::diagnosis`.
fn shadow_diagnosis(p: vec3<f32>, n: vec3<f32>) -> vec3<f32> {
    var acne = false;
    var gap = false;
    var reached = 0.0;
    var shadowed = 0.0;
    for (var i = 0u; i < min(LIGHT_COUNT, MAX_LIGHTS); i++) {
        if shadows.lights[i].on == 0u {
            continue;
        }
        shadowed += 1.0;
        let found = shadow_lookup(i, p, n, true);
        if !found.reached {
            reached += 1.0;
            continue;
        }
        acne = acne || (!found.centre_lit && !found.in_front);
        gap = gap || (found.centre_lit && found.in_front);
        reached += found.visibility;
    }
    if acne {
        return vec3(0.9, 0.08, 0.08);
    }
    if gap {
        return vec3(1.0, 0.6, 0.0);
    }
    let share = select(1.0, reached / shadowed, shadowed > 0.0);
    let facing = abs(dot(n, normalize(frame.eye.xyz - p)));
    return mix(vec3(0.08, 0.12, 0.35), vec3(0.85), share) * (0.55 + 0.45 * facing);
}

// Every light's terms, summed; the surface colour multiplies in afterwards. Keep in sync with
// `shading::light_terms`.
// `g` is the surface's own normal, which places the shadow lookup (a relief map bends `n`
// for the lighting; the surface stays where it is).
fn light_terms(n: vec3<f32>, g: vec3<f32>, p: vec3<f32>, mode: u32) -> LightTerms {
    let v = normalize(frame.eye.xyz - p);
    let ka = object.ambient.rgb;
    let kd = object.diffuse.rgb;
    var terms = LightTerms(vec3(0.0), vec3(0.0), vec3(0.0));
    for (var i = 0u; i < min(LIGHT_COUNT, MAX_LIGHTS); i++) {
        let inc = incidence(i, p);
        let l = inc.l;
        let n_dot_l = dot(n, l);
        terms.ambient += ka * frame.lights[i].ambient;
        // In shadow only the ambient term is left; without a map the visibility is exactly 1.
        var visibility = 1.0;
        if SHADOW_TAPS > 0u {
            visibility = shadow_lookup(i, p, g, false).visibility;
        }
        let w = inc.weight * visibility;
        terms.diffuse += w * frame.lights[i].diffuse.rgb * max(n_dot_l, 0.0) * kd;
        if n_dot_l > 0.0 {
            let s = specular(mode, n, l, v, n_dot_l);
            // In this order the course's Phong is w·Ls·(R·V)^n·Ks, as it always was.
            terms.specular += w * frame.lights[i].specular.rgb * s.w * s.rgb;
        }
    }
    return terms;
}

// The whole image's clip position moved into this tile. A vertex in front of the camera is
// snapped to 1/256 pixel of the whole image first (the rasterizer's own grid on Mesa and
// common GPUs), so each tile's rasterizer gets the whole image's positions shifted by whole
// pixels and covers the same samples as an untiled render. Vertices behind the eye or far
// outside the image get the exact affine crop.
fn in_tile(clip: vec4<f32>) -> vec4<f32> {
    let image = frame.image_origin.xy;
    let origin = frame.image_origin.zw;
    let tile = frame.tile_size;
    let ndc = clip.xy / clip.w;
    if clip.w > 0.0 && max(abs(ndc.x), abs(ndc.y)) < 64.0 {
        let pixel = vec2((ndc.x * 0.5 + 0.5) * image.x, (0.5 - ndc.y * 0.5) * image.y);
        let local = round(pixel * 256.0) / 256.0 - origin;
        let tile_ndc = vec2(local.x / tile.x * 2.0 - 1.0, 1.0 - local.y / tile.y * 2.0);
        return vec4(tile_ndc * clip.w, clip.zw);
    }
    let scale = image / tile;
    let offset = vec2(image.x - 2.0 * origin.x - tile.x, 2.0 * origin.y + tile.y - image.y) / tile;
    return vec4(clip.xy * scale + offset * clip.w, clip.zw);
}

// The vertex in the world and on screen, with no lighting.
fn placed(in: VertexIn) -> VertexOut {
    let world = object.world_from_object * vec4(in.position, 1.0);
    var out: VertexOut;
    let clip = frame.clip_from_view * frame.view_from_world * world;
    out.clip_position = in_tile(clip);
    out.world_position = world.xyz;
    out.normal = normalize((object.world_from_object_normal * vec4(in.normal, 0.0)).xyz);
    out.uv = in.uv;
    // A tangent turns with the surface (not by the inverse-transpose, as a normal does).
    out.tangent = vec4((object.world_from_object * vec4(in.tangent.xyz, 0.0)).xyz, in.tangent.w * object.relief.w);
    out.vertex_diffuse = vec3(0.0);
    out.vertex_specular = vec3(0.0);
    return out;
}

// Every mode but Gouraud: the lighting is the fragment stage's.
@vertex
fn vs_main(in: VertexIn) -> VertexOut {
    return placed(in);
}

// Gouraud: the terms per vertex, interpolated. An entry point (and pipelines) of its own: with
// the light loop in the vertex stage, lavapipe (Mesa 22.3) grows the process by about 190 KB a
// draw, even where the loop is not run.
@vertex
fn vs_gouraud(in: VertexIn) -> VertexOut {
    var out = placed(in);
    let terms = light_terms(out.normal, out.normal, out.world_position, MODE_PHONG);
    out.vertex_diffuse = terms.diffuse;
    out.vertex_specular = terms.specular;
    return out;
}

// How much of a pixel's footprint, `width` wide, centred on x, lies on the odd cells of a row
// of unit cells: the box filter of the row's square wave, by its integral (the odd cells'
// length in 0..t). Keep in sync with `shading::odd_share`.
fn odd_share(x: f32, width: f32) -> f32 {
    let a = x - 0.5 * width;
    let b = x + 0.5 * width;
    if floor(a) == floor(b) || width < 1e-6 {
        // Within one cell: exactly 0 or 1.
        return step(1.0, x - 2.0 * floor(x * 0.5));
    }
    let odd_a = floor(a * 0.5) + max(2.0 * fract(a * 0.5) - 1.0, 0.0);
    let odd_b = floor(b * 0.5) + max(2.0 * fract(b * 0.5) - 1.0, 0.0);
    return clamp((odd_b - odd_a) / width, 0.0, 1.0);
}

// C, the surface colour at (s, t), in the working colour space. `footprint` is the pixel's
// extent in (s, t): the checkerboard is box-filtered over it, so its edges are smooth and a
// hair's change of (s, t) (another tile of a capture) changes the colour by a hair.
fn surface_colour(uv: vec2<f32>, footprint: vec2<f32>, texel: vec3<f32>) -> vec3<f32> {
    switch object.material {
        case MATERIAL_TEXTURE: {
            return to_working(texel);
        }
        case MATERIAL_CHECKER: {
            let cells = object.cells;
            let a = odd_share(uv.x * cells.x, footprint.x * cells.x);
            let b = odd_share(uv.y * cells.y, footprint.y * cells.y);
            // The cells where exactly one of the two rows is odd show `other`.
            return mix(object.color.rgb, object.other.rgb, a + b - 2.0 * a * b);
        }
        default: {
            return object.color.rgb;
        }
    }
}

// One texel of the relief map, as a vector.
fn relief_texel(x: i32, y: i32) -> vec3<f32> {
    return textureLoad(relief_map, vec2(x, y), 0).xyz;
}

// The relief map's bilinear sample at `uv`, texel centres at half texels: s wraps; t wraps
// when the texture repeats, else stops at the first and last rows. Not normalised. Keep in
// sync with `ReliefMap::sample`.
fn relief_sample(uv: vec2<f32>, repeat_t: bool) -> vec3<f32> {
    let size = vec2<i32>(textureDimensions(relief_map));
    let at = uv * vec2<f32>(size) - 0.5;
    let base = floor(at);
    let f = at - base;
    let x0 = ((i32(base.x) % size.x) + size.x) % size.x;
    let x1 = (x0 + 1) % size.x;
    var y0 = i32(base.y);
    var y1 = y0 + 1;
    if repeat_t {
        y0 = ((y0 % size.y) + size.y) % size.y;
        y1 = ((y1 % size.y) + size.y) % size.y;
    } else {
        y0 = clamp(y0, 0, size.y - 1);
        y1 = clamp(y1, 0, size.y - 1);
    }
    let top = mix(relief_texel(x0, y0), relief_texel(x1, y0), f.x);
    let bottom = mix(relief_texel(x0, y1), relief_texel(x1, y1), f.x);
    return mix(top, bottom, f.y);
}

// The tangent T made perpendicular to n, unit; zero where it has no direction (a mesh
// without texture coordinates). Keep in sync with `relief::frame`.
fn tangent_of(n: vec3<f32>, tangent: vec4<f32>) -> vec3<f32> {
    let t = tangent.xyz - n * dot(n, tangent.xyz);
    if dot(t, t) < 1e-12 {
        return vec3(0.0);
    }
    return normalize(t);
}

// n bent by the relief map at `uv`: the sample's x and y scaled by the strength (y by the
// green's sign too), through (T, B, N). Keep in sync with `relief::bent_normal`.
fn relief_normal(n: vec3<f32>, tangent: vec4<f32>, uv: vec2<f32>) -> vec3<f32> {
    let t = tangent_of(n, tangent);
    if all(t == vec3(0.0)) {
        return n;
    }
    let b = cross(n, t) * tangent.w;
    let m = relief_sample(uv * object.uv_scale, any(object.uv_scale != vec2(1.0)));
    let strength = object.relief.y;
    let local = vec3(m.x * strength, m.y * strength * object.relief.z, m.z);
    if dot(local, local) < 1e-12 {
        return n;
    }
    return normalize(t * local.x + b * local.y + n * local.z);
}

// Σ Ka⊙La over the lights: the same at every point.
fn ambient_sum() -> vec3<f32> {
    var sum = vec3(0.0);
    for (var i = 0u; i < min(LIGHT_COUNT, MAX_LIGHTS); i++) {
        sum += object.ambient.rgb * frame.lights[i].ambient;
    }
    return sum;
}

@fragment
fn fs_main(in: VertexOut) -> @location(0) vec4<f32> {
    // Derivatives and texture sampling need uniform control flow: take them before any branch.
    let face = normalize(cross(dpdx(in.world_position), dpdy(in.world_position)));
    var texel: vec3<f32>;
    // Repeated, t wraps too; once, t stops at the sphere's poles (the sampler of pictures made
    // before repeats existed).
    if any(object.uv_scale != vec2(1.0)) {
        texel = textureSample(surface_texture_repeated, repeat_sampler, in.uv * object.uv_scale).rgb;
    } else {
        texel = textureSample(surface_texture, surface_sampler, in.uv).rgb;
    }
    let footprint = fwidth(in.uv);

    var g = normalize(in.normal);
    if frame.mode == MODE_FLAT {
        // The triangle's own normal, turned to the side the vertex normals face.
        g = select(-face, face, dot(face, g) >= 0.0);
    }
    if frame.mode == MODE_TANGENTS {
        return vec4(shown(clamp(tangent_of(g, in.tangent) * 0.5 + 0.5, vec3(0.0), vec3(1.0))), object.opacity);
    }
    // The normal the lighting uses: the surface's, bent by the relief map where there is one
    // (Gouraud lights per vertex, where no map is read).
    var n = g;
    if RELIEF && object.relief.x != 0.0 && frame.mode != MODE_GOURAUD {
        n = relief_normal(g, in.tangent, in.uv);
    }
    if frame.mode == MODE_NORMALS {
        return vec4(shown(clamp(n * 0.5 + 0.5, vec3(0.0), vec3(1.0))), object.opacity);
    }
    if SHADOW_DIAGNOSIS && frame.mode != MODE_UNLIT {
        return vec4(shown(shadow_diagnosis(in.world_position, g)), object.opacity);
    }
    let c = surface_colour(in.uv, footprint, texel);
    var working: vec3<f32>;
    switch frame.mode {
        case MODE_UNLIT: {
            working = c;
        }
        case MODE_GOURAUD: {
            working = ambient_sum() * c + in.vertex_diffuse * c + in.vertex_specular;
        }
        case MODE_AMBIENT: {
            working = ambient_sum() * c;
        }
        case MODE_DIFFUSE: {
            working = light_terms(n, g, in.world_position, MODE_PHONG).diffuse * c;
        }
        case MODE_SPECULAR: {
            working = light_terms(n, g, in.world_position, MODE_PHONG).specular;
        }
        case MODE_PHONG, MODE_BLINN_PHONG, MODE_FLAT, MODE_PHONG_NORMALIZED,
            MODE_BLINN_PHONG_NORMALIZED, MODE_GGX: {
            let t = light_terms(n, g, in.world_position, frame.mode);
            working = t.ambient * c + t.diffuse * c + t.specular;
        }
        default: {
            // A mode this shader does not know: magenta, never another mode's image.
            working = vec3(1.0, 0.0, 1.0);
        }
    }
    // The lit modes through exposure and the tone mapper (or shown in false colour); the
    // surface colour C as it is.
    if frame.mode != MODE_UNLIT {
        if frame.false_colour != 0u {
            let pixel = vec2<i32>(floor(in.clip_position.xy)) + vec2<i32>(frame.image_origin.zw);
            return vec4(shown(false_colour(working * frame.exposure, pixel)), object.opacity);
        }
        if RADIANCE {
            working *= frame.exposure;
        } else {
            working = tone_map(working);
        }
    }
    if RADIANCE {
        return vec4(min(working, vec3(RADIANCE_MAX)), object.opacity);
    }
    return vec4(to_stored(working), object.opacity);
}

// A colour made for the screen (stored values): as it is, or in a float target the working
// value it stands for.
fn shown(stored: vec3<f32>) -> vec3<f32> {
    if RADIANCE {
        return to_working(stored);
    }
    return stored;
}

// The shadow pass: each layer of a light's map, drawn from the light with the built-in shader
// (whatever the scene shader). Keep in sync with `ShadowPassUniform` in src/render/uniforms.rs.
struct ShadowPass {
    clip_from_world: mat4x4<f32>,
    origin: vec3<f32>,
    range: f32,
    direction: vec3<f32>,
    kind: u32,
}

@group(2) @binding(0) var<uniform> shadow_pass: ShadowPass;

struct ShadowVertex {
    @builtin(position) clip_position: vec4<f32>,
    @location(0) world_position: vec3<f32>,
}

@vertex
fn vs_shadow(in: VertexIn) -> ShadowVertex {
    let world = object.world_from_object * vec4(in.position, 1.0);
    return ShadowVertex(shadow_pass.clip_from_world * world, world.xyz);
}

// The map stores `light_depth`, the same measure the lookup takes (a perspective's own depth
// is not linear; this is).
@fragment
fn fs_shadow(in: ShadowVertex) -> @builtin(frag_depth) f32 {
    let p = shadow_pass;
    return clamp(light_depth(p.kind, p.origin, p.direction, p.range, in.world_position), 0.0, 1.0);
}

//! The GPU's view of the scene: uniform structs mirrored in `shaders/scene.wgsl`.

use bytemuck::Zeroable;
use glam::{Mat4, Vec3, Vec4};

use crate::limits::MAX_LIGHTS;
use crate::scene::{ColorSpace, Material, Object, Scene, ShadowFilter, Surface};
use crate::shading::{Lighting, Source, color_to_working};

/// Keep in sync with `Frame` in shaders/scene.wgsl.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
pub struct FrameUniform {
    pub view_from_world: Mat4,
    pub clip_from_view: Mat4,
    pub eye: Vec4,
    /// The whole image's size and this tile's origin in it, in pixels: (W, H, x, y).
    pub image_origin: Vec4,
    /// This tile's size in pixels; the whole image's when not tiled.
    pub tile_size: [f32; 2],
    pub mode: u32,
    pub color_space: u32,
    /// The lights that are on: the first `light_count` of `lights`.
    pub light_count: u32,
    /// The lit modes' value is multiplied by this (2^exposure_ev), then tone mapped.
    pub exposure: f32,
    /// `TONE_*` in shaders/scene.wgsl.
    pub tone_mapping: u32,
    /// 1: the lit modes in false colour.
    pub false_colour: u32,
    pub lights: [LightUniform; MAX_LIGHTS],
}

/// Keep in sync with `Light` in shaders/scene.wgsl. Colours in the working colour space.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
pub struct LightUniform {
    pub position: [f32; 3],
    /// `LIGHT_*` in shaders/scene.wgsl.
    pub kind: u32,
    /// Unit; where the light travels.
    pub direction: [f32; 3],
    pub cos_inner: f32,
    pub ambient: [f32; 3],
    pub cos_outer: f32,
    pub diffuse: Vec4,
    pub specular: Vec4,
    /// kc, kl, kq, unused
    pub attenuation: Vec4,
}

/// Keep in sync with `Object` in shaders/scene.wgsl.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
pub struct ObjectUniform {
    pub world_from_object: Mat4,
    pub world_from_object_normal: Mat4,
    pub color: Vec4,
    pub other: Vec4,
    /// Ka, Kd; Ks with the shininess n in w.
    pub ambient: Vec4,
    pub diffuse: Vec4,
    pub specular_shininess: Vec4,
    pub cells: [f32; 2],
    pub material: u32,
    pub opacity: f32,
    /// The texture's repeats along s and t (not [1, 1]: the shader samples with a sampler that
    /// wraps t too; once, with the one that stops at the sphere's poles).
    pub uv_scale: [f32; 2],
    /// GGX's α: the roughness, or the one the shininess stands for (a shader written before it
    /// reads padding here).
    pub alpha: f32,
    pub _pad: u32,
    /// The relief map: (1 where there is one, its strength, its green's sign, −1 where the
    /// object's transform mirrors: the bitangent turns over with it).
    pub relief: Vec4,
}

const _: () = assert!(std::mem::size_of::<LightUniform>() == 96);
const _: () = assert!(std::mem::size_of::<FrameUniform>() == 192 + 96 * MAX_LIGHTS);
const _: () = assert!(std::mem::size_of::<ObjectUniform>() == 256);

/// What part of the camera's view a render fills: all of it, or one tile of a larger image.
///
/// The shader snaps each vertex to 1/256 pixel of the *whole* image and only then moves it into
/// the tile, so every tile's rasterizer sees the whole image's vertex positions shifted by
/// whole pixels, and tiles agree with the untiled render on which samples each triangle covers.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct View {
    /// The whole image's projection.
    pub clip_from_view: Mat4,
    /// The whole image's size in pixels.
    pub image: [u32; 2],
    /// The tile's top-left pixel in the whole image (it may start outside) and its size.
    pub origin: [i32; 2],
    pub size: [u32; 2],
}

impl View {
    /// The whole view, as an image of `width`×`height` pixels.
    pub fn whole(scene: &Scene, width: u32, height: u32) -> View {
        View::tile(scene, width, height, [0, 0], [width, height])
    }

    /// The tile of `size` pixels at `origin` (from the top left) of a `width`×`height` image.
    pub fn tile(scene: &Scene, width: u32, height: u32, origin: [i32; 2], size: [u32; 2]) -> View {
        View {
            clip_from_view: scene.camera.clip_from_view(width as f32 / height as f32),
            image: [width, height],
            origin,
            size,
        }
    }
}

/// The lights of `scene` that are on, as many as the shader takes: its `LIGHT_COUNT`.
pub fn lights_on(scene: &Scene) -> u32 {
    scene.lights_drawn().count() as u32
}

impl FrameUniform {
    pub fn new(scene: &Scene, view: &View) -> FrameUniform {
        let lighting = Lighting::new(&scene.lights, scene.color_space);
        let mut lights = [LightUniform::zeroed(); MAX_LIGHTS];
        for (slot, source) in lights.iter_mut().zip(&lighting.sources) {
            *slot = LightUniform::new(source);
        }
        FrameUniform {
            view_from_world: scene.camera.view_from_world(),
            clip_from_view: view.clip_from_view,
            eye: scene.camera.eye.extend(1.0),
            image_origin: Vec4::new(
                view.image[0] as f32,
                view.image[1] as f32,
                view.origin[0] as f32,
                view.origin[1] as f32,
            ),
            tile_size: view.size.map(|s| s as f32),
            mode: scene.shading.info().gpu_index,
            color_space: match scene.color_space {
                ColorSpace::Linear => 0,
                ColorSpace::Gamma => 1,
            },
            light_count: lights_on(scene),
            exposure: crate::tone::exposure_scale(scene.exposure_ev),
            tone_mapping: scene.tone_mapping.gpu_index(),
            false_colour: u32::from(scene.false_colour),
            lights,
        }
    }
}

impl LightUniform {
    pub fn new(source: &Source) -> LightUniform {
        let [kc, kl, kq] = source.attenuation;
        LightUniform {
            position: source.position.to_array(),
            kind: source.kind.gpu_index(),
            direction: source.direction.to_array(),
            cos_inner: source.cos_inner,
            ambient: source.ambient.to_array(),
            cos_outer: source.cos_outer,
            diffuse: source.diffuse.extend(1.0),
            specular: source.specular.extend(1.0),
            attenuation: Vec4::new(kc, kl, kq, 0.0),
        }
    }
}

impl ObjectUniform {
    /// `object`'s placement and opacity, with `material` (its own, or one of its file's).
    pub fn new(object: &Object, material: &Material, space: ColorSpace) -> ObjectUniform {
        let world_from_object = object.world_from_object();
        let m = material;
        let (material, color, other, cells) = match &m.surface {
            Surface::Color(c) => (0, color_to_working(*c, space), Vec3::ZERO, [0.0; 2]),
            Surface::Texture(_) => (1, Vec3::ONE, Vec3::ZERO, [0.0; 2]),
            Surface::Checker(ch) => (
                2,
                color_to_working(ch.color, space),
                color_to_working(ch.other, space),
                ch.cells.map(|c| c as f32),
            ),
        };
        ObjectUniform {
            world_from_object,
            world_from_object_normal: world_from_object.inverse().transpose(),
            color: color.extend(1.0),
            other: other.extend(1.0),
            ambient: m.ambient.extend(1.0),
            diffuse: m.diffuse.extend(1.0),
            specular_shininess: m.specular.extend(m.shininess),
            cells,
            material,
            opacity: object.opacity,
            uv_scale: m.uv_scale,
            alpha: m.alpha(),
            _pad: 0,
            relief: match &m.relief {
                Some(relief) => Vec4::new(
                    1.0,
                    relief.strength,
                    relief.y_sign(),
                    world_from_object.determinant().signum(),
                ),
                None => Vec4::new(0.0, 0.0, 1.0, 1.0),
            },
        }
    }
}

/// The most layers the shadow maps have: a cube (six) for each light.
pub const MAX_SHADOW_LAYERS: usize = 6 * MAX_LIGHTS;

/// Every filter's taps, one after another (`SHADOW_TAP_TABLE` in shaders/scene.wgsl).
pub const SHADOW_TAPS: usize = 51;

/// Where filter `filter`'s taps start in [`ShadowUniform::taps`], and how many it has.
pub fn taps_of(filter: ShadowFilter) -> (u32, u32) {
    let mut first = 0;
    for &f in ShadowFilter::ALL {
        let count = f.taps().len() as u32;
        if f == filter {
            return (first, count);
        }
        first += count;
    }
    (0, 1)
}

/// The table of every filter's taps.
pub fn tap_table() -> [Vec4; SHADOW_TAPS] {
    let mut table = [Vec4::ZERO; SHADOW_TAPS];
    let taps = ShadowFilter::ALL.iter().flat_map(|f| f.taps());
    for (slot, [x, y]) in table.iter_mut().zip(taps) {
        *slot = Vec4::new(x, y, 0.0, 0.0);
    }
    table
}

/// Keep in sync with `ShadowLight` in shaders/scene.wgsl: one light's map and how it is read.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
pub struct ShadowLightUniform {
    /// Its first layer; `on` 0: no map, visibility 1.
    pub layer: u32,
    /// Its filter's taps: `tap_count` of [`ShadowUniform::taps`] from `first_tap`.
    pub first_tap: u32,
    pub on: u32,
    pub kind: u32,
    pub bias: f32,
    pub slope_bias: f32,
    pub normal_bias: f32,
    pub range: f32,
    pub texel: f32,
    pub map_size: f32,
    pub tap_count: u32,
    pub _pad: f32,
    pub origin: Vec4,
    pub direction: Vec4,
}

/// Keep in sync with `Shadows` in shaders/scene.wgsl.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
pub struct ShadowUniform {
    pub lights: [ShadowLightUniform; MAX_LIGHTS],
    pub clip_from_world: [Mat4; MAX_SHADOW_LAYERS],
    /// Every filter's taps (xy, in texels), in [`ShadowFilter::ALL`]'s order.
    pub taps: [Vec4; SHADOW_TAPS],
    pub array_side: f32,
    pub _pad: [u32; 3],
}

/// Keep in sync with `ShadowPass` in shaders/scene.wgsl: one layer of a map being drawn.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
pub struct ShadowPassUniform {
    pub clip_from_world: Mat4,
    pub origin: [f32; 3],
    pub range: f32,
    pub direction: [f32; 3],
    pub kind: u32,
}

const _: () = assert!(std::mem::size_of::<ShadowLightUniform>() == 80);
const _: () = assert!(
    std::mem::size_of::<ShadowUniform>()
        == 80 * MAX_LIGHTS + 64 * MAX_SHADOW_LAYERS + 16 * SHADOW_TAPS + 16
);
const _: () = assert!(
    SHADOW_TAPS == 1 + 9 + 25 + crate::scene::POISSON16.len(),
    "every filter's taps"
);
const _: () = assert!(std::mem::size_of::<ShadowPassUniform>() == 96);

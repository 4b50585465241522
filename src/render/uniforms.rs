//! The GPU's view of the scene: uniform structs mirrored in `shaders/scene.wgsl`.

use glam::{Mat4, Vec3, Vec4};

use crate::scene::{ColorSpace, Material, Object, Scene};
use crate::shading::{Lighting, color_to_working};

/// Keep in sync with `Frame` in shaders/scene.wgsl.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
pub struct FrameUniform {
    pub view_from_world: Mat4,
    pub clip_from_view: Mat4,
    pub eye: Vec4,
    pub light_position: Vec4,
    pub ambient: Vec4,
    pub diffuse: Vec4,
    pub specular: Vec4,
    /// kc, kl, kq, exponent
    pub attenuation_exponent: Vec4,
    /// The whole image's size and this tile's origin in it, in pixels: (W, H, x, y).
    pub image_origin: Vec4,
    pub mode: u32,
    pub color_space: u32,
    /// This tile's size in pixels; the whole image's when not tiled.
    pub tile_size: [f32; 2],
}

/// Keep in sync with `Object` in shaders/scene.wgsl.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
pub struct ObjectUniform {
    pub world_from_object: Mat4,
    pub world_from_object_normal: Mat4,
    pub color: Vec4,
    pub other: Vec4,
    pub cells: [f32; 2],
    pub material: u32,
    pub opacity: f32,
}

const _: () = assert!(std::mem::size_of::<FrameUniform>() == 256);
const _: () = assert!(std::mem::size_of::<ObjectUniform>() == 176);

/// clip_from_view for a camera of the scene at an image of `aspect` = width / height.
pub fn clip_from_view(scene: &Scene, aspect: f32) -> Mat4 {
    let c = &scene.camera;
    // Right-handed view space, NDC z in 0..1 and y up: wgpu's (and Direct3D's) convention.
    glam::camera::rh::proj::directx::perspective(c.fov_y_deg.to_radians(), aspect, c.near, c.far)
}

pub fn view_from_world(scene: &Scene) -> Mat4 {
    let c = &scene.camera;
    glam::camera::rh::view::look_at_mat4(c.eye, c.target, c.up)
}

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
            clip_from_view: clip_from_view(scene, width as f32 / height as f32),
            image: [width, height],
            origin,
            size,
        }
    }
}

impl FrameUniform {
    pub fn new(scene: &Scene, view: &View) -> FrameUniform {
        let lighting = Lighting::new(&scene.light, scene.color_space);
        let [kc, kl, kq] = lighting.attenuation;
        FrameUniform {
            view_from_world: view_from_world(scene),
            clip_from_view: view.clip_from_view,
            eye: scene.camera.eye.extend(1.0),
            light_position: lighting.position.extend(1.0),
            ambient: lighting.ambient.extend(1.0),
            diffuse: lighting.diffuse.extend(1.0),
            specular: lighting.specular.extend(1.0),
            attenuation_exponent: Vec4::new(kc, kl, kq, lighting.exponent),
            image_origin: Vec4::new(
                view.image[0] as f32,
                view.image[1] as f32,
                view.origin[0] as f32,
                view.origin[1] as f32,
            ),
            mode: scene.shading.info().gpu_index,
            color_space: match scene.color_space {
                ColorSpace::Linear => 0,
                ColorSpace::Gamma => 1,
            },
            tile_size: view.size.map(|s| s as f32),
        }
    }
}

impl ObjectUniform {
    pub fn new(object: &Object, space: ColorSpace) -> ObjectUniform {
        let world_from_object = object.world_from_object();
        let (material, color, other, cells) = match &object.material {
            Material::Color(c) => (0, color_to_working(*c, space), Vec3::ZERO, [0.0; 2]),
            Material::Texture(_) => (1, Vec3::ONE, Vec3::ZERO, [0.0; 2]),
            Material::Checker(ch) => (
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
            cells,
            material,
            opacity: object.opacity,
        }
    }
}

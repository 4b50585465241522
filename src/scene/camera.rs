//! The camera: where the eye is, what it looks at, and the matrices that make its view.

use glam::{DVec3, Mat4, Vec3};
use serde::{Deserialize, Serialize};

/// A perspective camera, right-handed, looking from `eye` to `target`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Camera {
    pub eye: Vec3,
    pub target: Vec3,
    pub up: Vec3,
    /// Vertical field of view; the aspect ratio is the image's.
    pub fov_y_deg: f32,
    pub near: f32,
    pub far: f32,
}

impl Default for Camera {
    fn default() -> Self {
        Camera {
            eye: Vec3::new(0.0, 3.0, 8.0),
            target: Vec3::ZERO,
            up: Vec3::Y,
            fov_y_deg: 45.0,
            near: 0.1,
            far: 100.0,
        }
    }
}

impl Camera {
    /// view_from_world: right-handed, from the eye towards the target.
    pub fn view_from_world(&self) -> Mat4 {
        glam::camera::rh::view::look_at_mat4(self.eye, self.target, self.up)
    }

    /// clip_from_view for an image of `aspect` = width / height: NDC z in 0..1 and y up,
    /// wgpu's (and Direct3D's) convention.
    pub fn clip_from_view(&self, aspect: f32) -> Mat4 {
        glam::camera::rh::proj::directx::perspective(
            self.fov_y_deg.to_radians(),
            aspect,
            self.near,
            self.far,
        )
    }

    pub fn clip_from_world(&self, aspect: f32) -> Mat4 {
        self.clip_from_view(aspect) * self.view_from_world()
    }

    /// The ray through the point at `ndc` (x right, y up, −1 to 1) of an image of `aspect`,
    /// from the near plane: its origin and unit direction (unprojected in f32 as the GPU
    /// projects, the direction made unit in f64).
    pub fn ray(&self, aspect: f32, ndc: [f32; 2]) -> (DVec3, DVec3) {
        let inverse = self.clip_from_world(aspect).inverse();
        let [x, y] = ndc;
        let near = inverse.project_point3(Vec3::new(x, y, 0.0)).as_dvec3();
        let far = inverse.project_point3(Vec3::new(x, y, 1.0)).as_dvec3();
        (near, (far - near).normalize())
    }
}

//! The scene's objects: the kinds of shape, each with its row of one table (name, defaults,
//! bounds, segments), the placement, and a mesh file's settings.

use std::path::Path;

use glam::Vec3;
use serde::{Deserialize, Serialize};

use super::{Material, MaterialOver, Surface, TextureSource};

/// One object of the scene: a parametric shape, its placement and its material.
#[derive(Clone, Debug, PartialEq)]
pub struct Object {
    pub shape: Shape,
    pub visible: bool,
    pub position: Vec3,
    /// Rotation about x, then y, then z, in degrees.
    pub rotation_deg: Vec3,
    pub scale: Vec3,
    /// 1 is opaque; below 1 the object blends over what is behind it.
    pub opacity: f32,
    /// Quads along s and along t.
    pub segments: [u32; 2],
    pub material: Material,
}

#[derive(Clone, Debug, PartialEq)]
pub enum Shape {
    /// A grid in the xz plane, normal up (+y), `size` along x and z.
    Plane {
        size: [f32; 2],
    },
    Sphere {
        radius: f32,
    },
    /// A ring around the y axis.
    Torus {
        major_radius: f32,
        minor_radius: f32,
    },
    /// Newell's teapot, 32 Bézier patches; `size` 1 gives a body of radius 1. `segments` are
    /// per patch.
    Teapot {
        size: f32,
    },
    /// Triangles read from a file (OBJ, glTF).
    Mesh(MeshFile),
}

/// A mesh object's file and how its normals and materials are made.
#[derive(Clone, Debug, PartialEq)]
pub struct MeshFile {
    /// An OBJ, `.gltf` or `.glb` file: relative to the scene file's folder, or absolute.
    pub path: String,
    pub normals: MeshNormals,
    /// For smooth normals: faces meeting at a sharper angle than this keep a hard edge.
    pub crease_deg: f32,
    /// Centred on the object's position and scaled so its largest side is 2 (a sphere of
    /// radius 1), whatever the file's units.
    pub fit: bool,
    /// The file's own materials (an OBJ's MTL, a glTF's base colour), part by part, rather
    /// than the object's material.
    pub file_materials: bool,
    /// With the file's materials: values the scene sets in place of theirs (a compare pane's
    /// exponent over a model's materials, say); none by default.
    pub over: MaterialOver,
}

impl Default for MeshFile {
    fn default() -> MeshFile {
        MeshFile {
            path: String::new(),
            normals: MeshNormals::File,
            crease_deg: DEFAULT_CREASE_DEG,
            fit: true,
            file_materials: false,
            over: MaterialOver::default(),
        }
    }
}

/// Where a mesh's vertex normals come from.
#[derive(
    Clone, Copy, Debug, PartialEq, Eq, Hash, Default, Serialize, Deserialize, strum::VariantArray,
)]
#[serde(rename_all = "snake_case")]
pub enum MeshNormals {
    /// The file's own; smooth ones are computed where it has none.
    #[default]
    File,
    /// Computed: each vertex averages the faces around it, except across a crease.
    Smooth,
    /// Computed: each triangle its face normal.
    Flat,
}

impl MeshNormals {
    pub const ALL: &'static [MeshNormals] = <MeshNormals as strum::VariantArray>::VARIANTS;
}

/// Smooth normals keep edges sharper than this hard by default (a cube stays a cube).
pub const DEFAULT_CREASE_DEG: f32 = 60.0;

pub(super) const DEFAULT_PLANE_SIZE: [f32; 2] = [10.0, 10.0];
pub(super) const DEFAULT_SPHERE_RADIUS: f32 = 1.0;
/// [major, minor]
pub(super) const DEFAULT_TORUS_RADII: [f32; 2] = [1.0, 0.35];
pub(super) const DEFAULT_TEAPOT_SIZE: f32 = 1.0;

/// Newell's teapot is 32 Bézier patches (`mesh::teapot` holds them).
pub const TEAPOT_PATCHES: u64 = 32;
/// Half the sides of the box around Newell's teapot, in his units, centred on the origin: the
/// spout reaches x = 3.525, the handle −3, the body ±2 in z, and it is 3.15 high. A teapot of
/// `size` is these times size / 2 (a body of radius `size`).
pub const TEAPOT_HALF_EXTENTS: Vec3 = Vec3::new(3.525, 3.15 / 2.0, 2.0);

#[derive(
    Clone,
    Copy,
    Debug,
    PartialEq,
    Eq,
    Hash,
    Serialize,
    Deserialize,
    strum::VariantArray,
    strum::IntoStaticStr,
)]
#[serde(rename_all = "snake_case")]
#[strum(serialize_all = "snake_case")]
pub enum ShapeKind {
    Plane,
    Sphere,
    Torus,
    Teapot,
    Mesh,
}

impl Shape {
    pub fn kind(&self) -> ShapeKind {
        match self {
            Shape::Plane { .. } => ShapeKind::Plane,
            Shape::Sphere { .. } => ShapeKind::Sphere,
            Shape::Torus { .. } => ShapeKind::Torus,
            Shape::Teapot { .. } => ShapeKind::Teapot,
            Shape::Mesh(_) => ShapeKind::Mesh,
        }
    }

    /// Half the sides of the shape's bounding box in object space, centred on the origin.
    pub fn half_extents(&self) -> Vec3 {
        match *self {
            Shape::Plane { size } => Vec3::new(size[0] / 2.0, 0.0, size[1] / 2.0),
            Shape::Sphere { radius } => Vec3::splat(radius),
            Shape::Torus {
                major_radius,
                minor_radius,
            } => Vec3::new(
                major_radius + minor_radius,
                minor_radius,
                major_radius + minor_radius,
            ),
            Shape::Teapot { size } => TEAPOT_HALF_EXTENTS * (size / 2.0),
            // Fitted, a mesh lies within the unit box; unfitted, its size is the file's.
            Shape::Mesh(_) => Vec3::ONE,
        }
    }

    /// The file of a mesh; None for the parametric shapes.
    pub fn mesh_file(&self) -> Option<&MeshFile> {
        match self {
            Shape::Mesh(file) => Some(file),
            _ => None,
        }
    }
}

impl ShapeKind {
    /// Every kind, in the order the panels offer them.
    pub const ALL: &'static [ShapeKind] = <ShapeKind as strum::VariantArray>::VARIANTS;

    /// The kind as the scene file writes it: "plane".
    pub fn name(self) -> &'static str {
        self.into()
    }

    /// The kind as the panels name it: "Plane".
    pub fn label(self) -> &'static str {
        match self {
            ShapeKind::Plane => "Plane",
            ShapeKind::Sphere => "Sphere",
            ShapeKind::Torus => "Torus",
            ShapeKind::Teapot => "Teapot",
            ShapeKind::Mesh => "Mesh",
        }
    }

    /// The shape with its default dimensions.
    pub fn default_shape(self) -> Shape {
        match self {
            ShapeKind::Plane => Shape::Plane {
                size: DEFAULT_PLANE_SIZE,
            },
            ShapeKind::Sphere => Shape::Sphere {
                radius: DEFAULT_SPHERE_RADIUS,
            },
            ShapeKind::Torus => Shape::Torus {
                major_radius: DEFAULT_TORUS_RADII[0],
                minor_radius: DEFAULT_TORUS_RADII[1],
            },
            ShapeKind::Teapot => Shape::Teapot {
                size: DEFAULT_TEAPOT_SIZE,
            },
            ShapeKind::Mesh => Shape::Mesh(MeshFile::default()),
        }
    }

    /// Quads along s and t: a teapot's per patch; a mesh has its file's triangles.
    pub fn default_segments(self) -> [u32; 2] {
        match self {
            ShapeKind::Plane => [32, 32],
            ShapeKind::Sphere | ShapeKind::Torus => [64, 32],
            ShapeKind::Teapot => [8, 8],
            ShapeKind::Mesh => [1, 1],
        }
    }

    /// How many grids of `segments` the shape is made of (a teapot's 32 patches); 0 for a
    /// mesh, whose triangles come from its file.
    pub fn grids(self) -> u64 {
        match self {
            ShapeKind::Plane | ShapeKind::Sphere | ShapeKind::Torus => 1,
            ShapeKind::Teapot => TEAPOT_PATCHES,
            ShapeKind::Mesh => 0,
        }
    }

    /// The fewest segments that still make the shape (a sphere needs 3 around and 2 down).
    pub fn min_segments(self) -> [u32; 2] {
        match self {
            ShapeKind::Plane => [1, 1],
            ShapeKind::Sphere => [3, 2],
            ShapeKind::Torus => [3, 3],
            ShapeKind::Teapot | ShapeKind::Mesh => [1, 1],
        }
    }
}

impl Object {
    /// An object of `kind` with every other field at its default.
    pub fn new(kind: ShapeKind, position: Vec3, surface: Surface) -> Object {
        Object {
            shape: kind.default_shape(),
            visible: true,
            position,
            rotation_deg: Vec3::ZERO,
            scale: Vec3::ONE,
            opacity: 1.0,
            segments: kind.default_segments(),
            material: Material::of(surface),
        }
    }

    /// Where its texture is, relative paths resolved against `base_dir`; None without one.
    pub fn texture(&self, base_dir: &Path) -> Option<TextureSource> {
        self.material.texture(base_dir)
    }

    /// The quads its tessellation makes (none for a mesh: its triangles are its file's).
    pub fn quads(&self) -> u64 {
        self.shape.kind().grids() * self.segments[0] as u64 * self.segments[1] as u64
    }

    /// world_from_object: scale, then rotate about x, y, z, then translate.
    pub fn world_from_object(&self) -> glam::Mat4 {
        let r = self.rotation_deg * (std::f32::consts::PI / 180.0);
        let rotation = glam::Quat::from_euler(glam::EulerRot::ZYX, r.z, r.y, r.x);
        glam::Mat4::from_scale_rotation_translation(self.scale, rotation, self.position)
    }
}

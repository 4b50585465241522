//! The lit scene as plain data: what the scene file holds, what the panels edit, what captures
//! embed. It knows nothing of wgpu or egui.
//!
//! JSON rules: missing fields take the defaults (the course's scene), an unknown field is an
//! error naming it, and every value is range-checked by [`Scene::validate`] with the field's
//! path in the message.

mod color;
mod light;
mod material;

use std::path::Path;

use glam::Vec3;
use serde::{Deserialize, Serialize};

use crate::assets::TextureSource;

pub use color::{Srgb, Srgba};
pub use light::{Light, LightKind};
pub use material::{
    Checker, DEFAULT_SHININESS, MAX_UV_SCALE, MIN_UV_SCALE, Material, Preset, PresetValues,
    Surface, UV_ONCE,
};

use light::OldLight;

pub use crate::limits::MAX_QUADS;

#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Scene {
    pub camera: Camera,
    /// Up to [`crate::limits::MAX_LIGHTS`]; those that are on add up.
    pub lights: Vec<Light>,
    pub shading: Shading,
    pub color_space: ColorSpace,
    pub normals: NormalSource,
    /// Clear colour where no object is, written to the image as given.
    pub background: Srgba,
    pub objects: Vec<Object>,
}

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

#[derive(
    Clone, Copy, Debug, PartialEq, Eq, Hash, Default, Serialize, Deserialize, strum::VariantArray,
)]
#[serde(rename_all = "snake_case")]
pub enum Shading {
    /// Ambient + diffuse + specular per fragment, specular from R·V.
    #[default]
    Phong,
    /// As Phong, specular from N·H with H the half vector.
    BlinnPhong,
    /// Phong terms per vertex, interpolated; texture sampled per fragment.
    Gouraud,
    /// One normal per triangle.
    Flat,
    /// The surface colour alone.
    Unlit,
    /// The world-space normal as a colour, N·0.5 + 0.5.
    Normals,
    Ambient,
    Diffuse,
    Specular,
}

/// Which specular term a shading mode shows: the angle its highlight is measured by.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SpecularTerm {
    /// max(R·V, 0)^n, R the light mirrored about N (Phong).
    ReflectionView,
    /// max(N·H, 0)^n, H the half vector between L and V (Blinn-Phong).
    NormalHalf,
    /// No highlight in this mode.
    None,
}

/// Everything the program says and does per shading mode, in one table.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct ShadingInfo {
    /// The name the panels, pane labels and the lobe plot show.
    pub label: &'static str,
    /// What the mode does, in the course's terms (hover text).
    pub hover: &'static str,
    /// The shader's number for the mode: `MODE_*` in shaders/scene.wgsl (a test checks them).
    pub gpu_index: u32,
    pub specular: SpecularTerm,
    /// Whether the light changes what the mode shows.
    pub lit: bool,
    /// Whether the lighting is worked out per vertex (the shader's `vs_gouraud`, with pipelines
    /// of its own).
    pub per_vertex: bool,
}

impl Shading {
    /// Every mode, in the order the panels list them.
    pub const ALL: &'static [Shading] = <Shading as strum::VariantArray>::VARIANTS;

    /// The mode's row of the table; a new mode does not compile until it has one.
    pub const fn info(self) -> ShadingInfo {
        use SpecularTerm::{NormalHalf, ReflectionView};
        let (label, hover, gpu_index, specular, lit, per_vertex) = match self {
            Shading::Phong => (
                "Phong",
                "Ambient + diffuse + specular per fragment, specular from R·V",
                0,
                ReflectionView,
                true,
                false,
            ),
            Shading::BlinnPhong => (
                "Blinn-Phong",
                "As Phong, specular from N·H, H the half vector between L and V",
                1,
                NormalHalf,
                true,
                false,
            ),
            Shading::Gouraud => (
                "Gouraud",
                "The Phong terms per vertex, interpolated across each triangle",
                2,
                ReflectionView,
                true,
                true,
            ),
            Shading::Flat => (
                "Flat",
                "One normal per triangle: the facets show",
                3,
                ReflectionView,
                true,
                false,
            ),
            Shading::Unlit => (
                "Unlit",
                "The surface colour C alone: the scene before lighting",
                4,
                SpecularTerm::None,
                false,
                false,
            ),
            Shading::Normals => (
                "Normals",
                "The world-space normal N as a colour, N·0.5 + 0.5",
                5,
                SpecularTerm::None,
                false,
                false,
            ),
            Shading::Ambient => (
                "Ambient only",
                "Σ Ka·La·C alone, over the lights (per colour channel)",
                6,
                SpecularTerm::None,
                true,
                false,
            ),
            Shading::Diffuse => (
                "Diffuse only",
                "Σ att·spot · Kd·Ld·C · max(N·L, 0) alone, over the lights",
                7,
                SpecularTerm::None,
                true,
                false,
            ),
            Shading::Specular => (
                "Specular only",
                "Σ att·spot · Ks·Ls · max(R·V, 0)^n alone, over the lights",
                8,
                ReflectionView,
                true,
                false,
            ),
        };
        ShadingInfo {
            label,
            hover,
            gpu_index,
            specular,
            lit,
            per_vertex,
        }
    }

    /// The mode's name as the panels, pane labels and the lobe plot show it.
    pub const fn label(self) -> &'static str {
        self.info().label
    }

    /// The specular term the mode shows, if any.
    pub const fn specular(self) -> SpecularTerm {
        self.info().specular
    }
}

/// How colours are handled.
#[derive(
    Clone, Copy, Debug, PartialEq, Eq, Hash, Default, Serialize, Deserialize, strum::VariantArray,
)]
#[serde(rename_all = "snake_case")]
pub enum ColorSpace {
    /// Decode sRGB inputs, light in linear, encode the result once.
    #[default]
    Linear,
    /// The course's arithmetic on stored values (byte / 255), written as is.
    Gamma,
}

/// Where the vertex normals come from.
#[derive(
    Clone, Copy, Debug, PartialEq, Eq, Hash, Default, Serialize, Deserialize, strum::VariantArray,
)]
#[serde(rename_all = "snake_case")]
pub enum NormalSource {
    /// The course's way: N = −(∂pos/∂s × ∂pos/∂t) by finite differences.
    #[default]
    FiniteDifference,
    /// The exact normal of the surface.
    Analytic,
}

/// One object of the scene: a parametric shape, its placement and its material.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(into = "ObjectFile")]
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
    /// What a compare pane sets over the file's materials (its exponent, its Ka, Kd, Ks): made
    /// for the pane's scene, never written to a file.
    pub pane: PaneMaterial,
}

/// A compare pane's values over a mesh's own materials; None keeps the file's.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct PaneMaterial {
    pub ambient: Option<Vec3>,
    pub diffuse: Option<Vec3>,
    pub specular: Option<Vec3>,
    pub shininess: Option<f32>,
}

impl Default for MeshFile {
    fn default() -> MeshFile {
        MeshFile {
            path: String::new(),
            normals: MeshNormals::File,
            crease_deg: DEFAULT_CREASE_DEG,
            fit: true,
            file_materials: false,
            pane: PaneMaterial::default(),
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

/// Smooth normals keep edges sharper than this hard by default (a cube stays a cube).
pub const DEFAULT_CREASE_DEG: f32 = 60.0;

const DEFAULT_PLANE_SIZE: [f32; 2] = [10.0, 10.0];
const DEFAULT_SPHERE_RADIUS: f32 = 1.0;
/// [major, minor]
const DEFAULT_TORUS_RADII: [f32; 2] = [1.0, 0.35];
const DEFAULT_TEAPOT_SIZE: f32 = 1.0;

#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize, strum::VariantArray)]
#[serde(rename_all = "snake_case")]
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
            Shape::Teapot { size } => crate::mesh::teapot::half_extents(size),
            // Fitted, a mesh lies within the unit box; unfitted, its size is the file's.
            Shape::Mesh(_) => Vec3::ONE,
        }
    }

    /// The dimensions that decide the shape's mesh, as exact bits: equal shapes share a mesh.
    /// A mesh's are its crease angle (its file is part of its key).
    pub fn dimension_bits(&self) -> [u32; 2] {
        let dims = match self {
            Shape::Plane { size } => *size,
            Shape::Sphere { radius } => [*radius, 0.0],
            Shape::Torus {
                major_radius,
                minor_radius,
            } => [*major_radius, *minor_radius],
            Shape::Teapot { size } => [*size, 0.0],
            Shape::Mesh(file) => [file.crease_deg, 0.0],
        };
        dims.map(f32::to_bits)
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

    /// The kind as the scene file writes it.
    pub fn name(self) -> &'static str {
        match self {
            ShapeKind::Plane => "plane",
            ShapeKind::Sphere => "sphere",
            ShapeKind::Torus => "torus",
            ShapeKind::Teapot => "teapot",
            ShapeKind::Mesh => "mesh",
        }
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
            ShapeKind::Teapot => crate::mesh::teapot::PATCH_COUNT as u64,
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

impl Default for Scene {
    /// The course's scene: wooden floor, textured sphere, checkerboard torus.
    fn default() -> Self {
        Scene {
            camera: Camera::default(),
            lights: vec![Light::default()],
            shading: Shading::default(),
            color_space: ColorSpace::default(),
            normals: NormalSource::default(),
            background: Srgba([0, 0, 0, 255]),
            objects: vec![
                // Planks that tile, repeated so that the floor is not magnified in a window:
                // 2 × 4 of the texture (20 planks across the 10 × 10 floor).
                Object {
                    material: Material {
                        uv_scale: [2.0, 4.0],
                        ..Material::of(Surface::Texture("builtin:planks".into()))
                    },
                    ..Object::new(
                        ShapeKind::Plane,
                        Vec3::new(0.0, -1.0, 0.0),
                        Surface::default(),
                    )
                },
                Object::new(
                    ShapeKind::Sphere,
                    Vec3::new(-1.5, 0.0, 0.0),
                    Surface::Texture("builtin:sphere".into()),
                ),
                Object::new(
                    ShapeKind::Torus,
                    Vec3::new(1.5, 0.0, 0.0),
                    Surface::Checker(Checker::default()),
                ),
            ],
        }
    }
}

/// What went wrong with a scene, in one line a person can act on.
#[derive(Debug, thiserror::Error)]
pub enum SceneError {
    #[error("cannot read scene file {path}: {message}")]
    Read { path: String, message: String },
    /// Malformed JSON, a wrong type or an unknown field.
    #[error("{origin}{location}: {message}")]
    Parse {
        origin: String,
        location: String,
        message: String,
    },
    /// A value outside its range.
    #[error("{origin}{field}: {message}")]
    Invalid {
        origin: String,
        field: String,
        message: String,
    },
}

impl SceneError {
    fn invalid(field: impl Into<String>, message: impl Into<String>) -> SceneError {
        SceneError::Invalid {
            origin: String::new(),
            field: field.into(),
            message: message.into(),
        }
    }

    /// Prefixes the message with the file it came from.
    fn in_file(mut self, file: &Path) -> SceneError {
        let prefix = format!("{}: ", file.display());
        match &mut self {
            SceneError::Parse { origin, .. } | SceneError::Invalid { origin, .. } => {
                *origin = prefix
            }
            SceneError::Read { .. } => {}
        }
        self
    }
}

impl Scene {
    /// Parses and validates a scene from JSON text: one JSON object and nothing after it (a
    /// byte-order mark before it is allowed).
    pub fn from_json(text: &str) -> Result<Scene, SceneError> {
        let text = text.strip_prefix('\u{feff}').unwrap_or(text);
        let parse_error = |location: String, message: String| SceneError::Parse {
            origin: String::new(),
            location,
            message,
        };
        // Syntax first (and content after the scene), with where it is.
        let value: serde_json::Value = serde_json::from_str(text).map_err(|e| {
            let message = without_location(&e.to_string());
            let message = match message.as_str() {
                "trailing characters" => {
                    "more after the end of the scene (a file holds one scene, one JSON object)"
                        .to_string()
                }
                _ => message,
            };
            parse_error(format!("line {} column {}", e.line(), e.column()), message)
        })?;
        if !value.is_object() {
            return Err(parse_error(
                "line 1 column 1".into(),
                format!(
                    "a scene is a JSON object ({{\"camera\": ..., \"objects\": [...]}}), got {}",
                    describe_json(&value)
                ),
            ));
        }
        let file: SceneFile = deserialize_in_words(text, &value).map_err(|m| {
            let at = format!("line {} column {}", m.line, m.column);
            let location = match m.path.as_str() {
                "." => at,
                path => format!("{path} ({at})"),
            };
            parse_error(location, m.message)
        })?;
        let scene = file.into_scene()?;
        scene.validate()?;
        Ok(scene)
    }

    /// Reads, parses and validates a scene file: a regular file of at most
    /// [`MAX_SCENE_FILE_BYTES`], in UTF-8.
    pub fn load(path: &Path) -> Result<Scene, SceneError> {
        let read_error = |message: String| SceneError::Read {
            path: path.display().to_string(),
            message,
        };
        let bytes = crate::limits::read_file(path, crate::limits::MAX_SCENE_FILE_BYTES)
            .map_err(read_error)?;
        let text = match String::from_utf8(bytes) {
            Ok(text) => text,
            Err(e) => {
                let bytes = e.into_bytes();
                let image = bytes.starts_with(b"\x89PNG") || bytes.starts_with(&[0xff, 0xd8]);
                return Err(read_error(if image {
                    "it is an image, not a scene file (a lightbench PNG opens with --from, or in the window)".into()
                } else {
                    "it is not a text file (a scene file is JSON, in UTF-8)".into()
                }));
            }
        };
        Scene::from_json(&text).map_err(|e| e.in_file(path))
    }

    /// The scene with its texture and mesh files (relative ones resolved against `base_dir`) named
    /// relative to `folder` when they lie inside it, else by absolute path; with no folder,
    /// all absolute (what a picture embeds, so it renders again from anywhere).
    pub fn with_file_paths(&self, base_dir: &Path, folder: Option<&Path>) -> Scene {
        let folder = folder.map(|f| std::path::absolute(f).unwrap_or(f.to_path_buf()));
        let mut scene = self.clone();
        let rename = |file: std::path::PathBuf| {
            let absolute = std::path::absolute(&file).unwrap_or(file);
            match folder.as_deref().map(|f| absolute.strip_prefix(f)) {
                Some(Ok(relative)) => relative.display().to_string(),
                _ => absolute.display().to_string(),
            }
        };
        for object in &mut scene.objects {
            if let Surface::Texture(spec) = &mut object.material.surface
                && let TextureSource::File(file) = TextureSource::resolve(spec, base_dir)
            {
                *spec = rename(file);
            }
            if let Shape::Mesh(mesh) = &mut object.shape {
                mesh.path = rename(base_dir.join(&mesh.path));
            }
        }
        scene
    }

    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).expect("a scene always serialises")
    }

    /// Checks every value against its range; the error names the field and the value.
    pub fn validate(&self) -> Result<(), SceneError> {
        let c = &self.camera;
        finite_vec("camera.eye", c.eye)?;
        finite_vec("camera.target", c.target)?;
        finite_vec("camera.up", c.up)?;
        if !(c.fov_y_deg > 0.0 && c.fov_y_deg < 180.0) {
            return Err(SceneError::invalid(
                "camera.fov_y_deg",
                format!("must be between 0 and 180 degrees, got {}", c.fov_y_deg),
            ));
        }
        positive("camera.near", c.near)?;
        if !(c.far.is_finite() && c.far > c.near) {
            return Err(SceneError::invalid(
                "camera.far",
                format!("must be greater than near ({}), got {}", c.near, c.far),
            ));
        }
        let forward = c.target - c.eye;
        if c.target == c.eye {
            return Err(SceneError::invalid(
                "camera.target",
                format!(
                    "must differ from the eye, got {:?} for both",
                    c.eye.to_array()
                ),
            ));
        }
        if forward.length() < 1e-6 {
            return Err(SceneError::invalid(
                "camera.target",
                format!(
                    "is too close to the eye ({:?} and {:?}): they must be at least 1e-6 apart",
                    c.target.to_array(),
                    c.eye.to_array()
                ),
            ));
        }
        if forward.normalize().cross(c.up).length() < 1e-4 {
            return Err(SceneError::invalid(
                "camera.up",
                format!(
                    "must not point along the view direction, got {:?}",
                    c.up.to_array()
                ),
            ));
        }

        if self.lights.len() > crate::limits::MAX_LIGHTS {
            return Err(SceneError::invalid(
                "lights",
                format!(
                    "{} lights, at most {} allowed",
                    self.lights.len(),
                    crate::limits::MAX_LIGHTS
                ),
            ));
        }
        for (i, light) in self.lights.iter().enumerate() {
            validate_light(&format!("lights[{i}]"), light)?;
        }

        if self.objects.len() > crate::limits::MAX_OBJECTS {
            return Err(SceneError::invalid(
                "objects",
                format!(
                    "{} objects, at most {} allowed",
                    self.objects.len(),
                    crate::limits::MAX_OBJECTS
                ),
            ));
        }
        for (i, object) in self.objects.iter().enumerate() {
            object.validate(&format!("objects[{i}]"))?;
        }
        let quads = self.quads();
        if quads > crate::limits::MAX_SCENE_QUADS {
            return Err(SceneError::invalid(
                "objects",
                format!(
                    "{quads} quads in all (the segments of every object), at most {} allowed",
                    crate::limits::MAX_SCENE_QUADS
                ),
            ));
        }
        Ok(())
    }

    /// The quads of all objects together: what their meshes cost.
    pub fn quads(&self) -> u64 {
        self.objects.iter().map(Object::quads).sum()
    }
}

impl Object {
    fn validate(&self, at: &str) -> Result<(), SceneError> {
        finite_vec(&format!("{at}.position"), self.position)?;
        finite_vec(&format!("{at}.rotation_deg"), self.rotation_deg)?;
        if !self.scale.is_finite() || self.scale.min_element() <= 0.0 {
            return Err(SceneError::invalid(
                format!("{at}.scale"),
                format!(
                    "each component must be a finite number > 0, got {:?}",
                    self.scale.to_array()
                ),
            ));
        }
        if !(0.0..=1.0).contains(&self.opacity) {
            return Err(SceneError::invalid(
                format!("{at}.opacity"),
                format!("must be between 0 and 1, got {}", self.opacity),
            ));
        }
        match &self.shape {
            Shape::Plane { size } => {
                if !size.iter().all(|s| s.is_finite() && *s > 0.0) {
                    return Err(SceneError::invalid(
                        format!("{at}.size"),
                        format!("each side must be a finite number > 0, got {size:?}"),
                    ));
                }
            }
            Shape::Sphere { radius } => positive(&format!("{at}.radius"), *radius)?,
            Shape::Torus {
                major_radius,
                minor_radius,
            } => {
                positive(&format!("{at}.major_radius"), *major_radius)?;
                positive(&format!("{at}.minor_radius"), *minor_radius)?;
            }
            Shape::Teapot { size } => positive(&format!("{at}.size"), *size)?,
            Shape::Mesh(file) => {
                if file.path.trim().is_empty() {
                    return Err(SceneError::invalid(
                        format!("{at}.path"),
                        "must name an OBJ, .gltf or .glb file, got \"\"",
                    ));
                }
                if !(0.0..=180.0).contains(&file.crease_deg) {
                    return Err(SceneError::invalid(
                        format!("{at}.crease_deg"),
                        format!("must be between 0 and 180 degrees, got {}", file.crease_deg),
                    ));
                }
            }
        }
        let kind = self.shape.kind();
        let min = kind.min_segments();
        let [s, t] = self.segments;
        if s < min[0] || t < min[1] {
            return Err(SceneError::invalid(
                format!("{at}.segments"),
                format!("a {} needs at least {min:?}, got [{s}, {t}]", kind.name()),
            ));
        }
        if self.quads() > MAX_QUADS {
            let per_patch = match kind.grids() {
                1 => String::new(),
                n => format!(" (on each of its {n} patches)"),
            };
            return Err(SceneError::invalid(
                format!("{at}.segments"),
                format!("[{s}, {t}]{per_patch} is more than {MAX_QUADS} quads"),
            ));
        }
        let m = &self.material;
        match &m.surface {
            Surface::Color(_) => {}
            Surface::Texture(path) => {
                if path.trim().is_empty() {
                    return Err(SceneError::invalid(
                        format!("{at}.material.texture"),
                        "must name a file or builtin:NAME, got \"\"",
                    ));
                }
                if let Some(name) = path.strip_prefix("builtin:")
                    && crate::assets::builtin_texture(name).is_none()
                {
                    return Err(SceneError::invalid(
                        format!("{at}.material.texture"),
                        format!(
                            "no built-in texture \"{path}\" (there are {})",
                            crate::assets::builtin_names()
                        ),
                    ));
                }
            }
            Surface::Checker(checker) => {
                if checker.cells.contains(&0) {
                    return Err(SceneError::invalid(
                        format!("{at}.material.checker.cells"),
                        format!("each count must be at least 1, got {:?}", checker.cells),
                    ));
                }
            }
        }
        for (name, k) in [
            ("ambient", m.ambient),
            ("diffuse", m.diffuse),
            ("specular", m.specular),
        ] {
            if !k.to_array().iter().all(|c| (0.0..=1.0).contains(c)) {
                return Err(SceneError::invalid(
                    format!("{at}.material.{name}"),
                    format!(
                        "each of the 3 reflectances must be between 0 and 1, got {:?}",
                        k.to_array()
                    ),
                ));
            }
        }
        positive(&format!("{at}.material.shininess"), m.shininess)?;
        if !m
            .uv_scale
            .iter()
            .all(|r| r.is_finite() && (MIN_UV_SCALE..=MAX_UV_SCALE).contains(r))
        {
            return Err(SceneError::invalid(
                format!("{at}.material.uv_scale"),
                format!(
                    "the texture's repeats along s and t must each be between {MIN_UV_SCALE} and {MAX_UV_SCALE}, got {:?}",
                    m.uv_scale
                ),
            ));
        }
        Ok(())
    }
}

/// serde_json's message without its " at line L column C" (the error says where already).
fn without_location(message: &str) -> String {
    match message.rfind(" at line ") {
        Some(i) => message[..i].to_string(),
        None => message.to_string(),
    }
}

/// serde's message for a value of the wrong type or range in the file's words: "expected a
/// number, got \"x\"", not "invalid type: string \"x\", expected f32".
fn in_users_words(message: &str, got: Option<&serde_json::Value>) -> String {
    // "invalid length 2, expected a sequence of 3 f32 values" (or "an array of length 3").
    if let Some((length, expected)) = message
        .strip_prefix("invalid length ")
        .and_then(|m| m.split_once(", expected "))
    {
        let count = expected
            .strip_prefix("a sequence of ")
            .and_then(|e| e.split_once(' '))
            .map(|(k, _)| k)
            .or_else(|| expected.strip_prefix("an array of length "));
        if let Some(count) = count {
            return format!("expected {count} numbers, got {length}");
        }
    }
    let unexpected = message
        .strip_prefix("invalid type: ")
        .or_else(|| message.strip_prefix("invalid value: "));
    let Some((unexpected, expected)) = unexpected.and_then(|m| m.split_once(", expected ")) else {
        return message.to_string();
    };
    let expected = match expected {
        "f32" | "f64" => "a number",
        "u8" | "u16" | "u32" | "u64" | "usize" => "a whole number, 0 or more",
        "i8" | "i16" | "i32" | "i64" | "isize" => "a whole number",
        other => other,
    };
    match got {
        Some(got) => format!("expected {expected}, got {}", describe_json(got)),
        None => format!("expected {expected}, got {unexpected}"),
    }
}

/// A short JSON text given on the command line (a compare pane) as a `T`, or what is wrong with
/// it in the scene file's words, with the field it is at.
pub fn from_json_in_words<T: serde::de::DeserializeOwned>(text: &str) -> Result<T, String> {
    let value: serde_json::Value =
        serde_json::from_str(text).map_err(|e| without_location(&e.to_string()))?;
    deserialize_in_words(text, &value).map_err(|m| match m.path.as_str() {
        "." => m.message,
        path => format!("{path}: {}", m.message),
    })
}

/// Where `text` (parsed already as `value`) does not make the value asked for, and why.
struct Misfit {
    /// "objects[0].material.uv_scale", or "." for the whole.
    path: String,
    line: usize,
    column: usize,
    /// In the file's words.
    message: String,
}

fn deserialize_in_words<T: serde::de::DeserializeOwned>(
    text: &str,
    value: &serde_json::Value,
) -> Result<T, Misfit> {
    let mut de = serde_json::Deserializer::from_str(text);
    serde_path_to_error::deserialize(&mut de).map_err(|e| {
        let path = e.path().to_string();
        let inner = e.into_inner();
        let message = expected_message(&path, value).unwrap_or_else(|| {
            in_users_words(&without_location(&inner.to_string()), at_path(value, &path))
        });
        Misfit {
            path,
            line: inner.line(),
            column: inner.column(),
            message,
        }
    })
}

/// A JSON value as an error shows it: short, and its kind when it is long.
fn describe_json(value: &serde_json::Value) -> String {
    use serde_json::Value;
    let text = value.to_string();
    match value {
        Value::Array(items) if text.len() > 40 => format!("an array of {}", items.len()),
        Value::Object(_) if text.len() > 40 => "an object".into(),
        Value::Array(items) if items.is_empty() => "an array, []".into(),
        _ if text.len() > 40 => format!("{}...", &text[..text.floor_char_boundary(40)]),
        _ => text,
    }
}

/// The value at a path as serde_path_to_error writes it (`objects[0].material`).
fn at_path<'a>(value: &'a serde_json::Value, path: &str) -> Option<&'a serde_json::Value> {
    let mut node = value;
    for part in path.split('.') {
        let (name, indices) = match part.find('[') {
            Some(i) => (&part[..i], &part[i..]),
            None => (part, ""),
        };
        if !name.is_empty() {
            node = node.get(name)?;
        }
        for index in indices.split(['[', ']']).filter(|s| !s.is_empty()) {
            node = node.get(index.parse::<usize>().ok()?)?;
        }
    }
    Some(node)
}

/// What a field expects, in the scene file's words, when its value has the wrong shape: the
/// choices of an enum, the count of a vector, the forms of a material.
fn expected_message(path: &str, value: &serde_json::Value) -> Option<String> {
    let got = at_path(value, path)?;
    let last = path.rsplit('.').next()?;
    let field = last.split('[').next()?;
    // One of a field's numbers ("segments[1]"): what serde says, in the file's words.
    if last.contains('[') {
        return None;
    }
    // The names the scene file writes, from the enums themselves.
    fn file_names<T: Serialize + strum::VariantArray>() -> Option<String> {
        let names: Vec<String> = T::VARIANTS
            .iter()
            .filter_map(|v| serde_json::to_value(v).ok()?.as_str().map(str::to_string))
            .collect();
        Some(names.join(", "))
    }
    let choices = match field {
        "kind" if path.starts_with("lights") => file_names::<LightKind>(),
        "kind" => file_names::<ShapeKind>(),
        "preset" => file_names::<Preset>(),
        "shading" => file_names::<Shading>(),
        "color_space" => file_names::<ColorSpace>(),
        "normals" if path.starts_with("objects") => file_names::<MeshNormals>(),
        "normals" => file_names::<NormalSource>(),
        _ => None,
    };
    if let Some(choices) = choices {
        return Some(format!(
            "expected one of {choices}, got {}",
            describe_json(got)
        ));
    }
    if field == "material" && !got.is_object() && got != FROM_FILE {
        return Some(format!(
            "expected an object such as {{\"color\": \"#rrggbb\"}}, {{\"texture\": \"PATH\"}}, {{\"checker\": {{...}}}} or {{\"preset\": \"gold\"}} (or \"file\" for a mesh's own materials), got {}",
            describe_json(got)
        ));
    }
    let in_material = path.contains("material");
    let count = match field {
        "position" | "rotation_deg" | "scale" | "eye" | "target" | "up" | "attenuation"
        | "direction" => 3,
        "ambient" | "diffuse" | "specular" if in_material => 3,
        "size" | "segments" | "cells" | "uv_scale" => 2,
        _ => return None,
    };
    match got {
        serde_json::Value::Array(items) if items.len() != count => {
            Some(format!("expected {count} numbers, got {}", items.len()))
        }
        serde_json::Value::Array(_) => None,
        other => Some(format!(
            "expected {count} numbers in [ ], got {}",
            describe_json(other)
        )),
    }
}

/// A light's values, named under `at` ("lights[2]", or "light" for the old single light).
fn validate_light(at: &str, light: &Light) -> Result<(), SceneError> {
    let kind = light.kind;
    if kind.has_position() {
        finite_vec(&format!("{at}.position"), light.position)?;
        let [kc, kl, kq] = light.attenuation;
        if !light.attenuation.iter().all(|k| k.is_finite() && *k >= 0.0) || kc + kl + kq <= 0.0 {
            return Err(SceneError::invalid(
                format!("{at}.attenuation"),
                format!("[kc, kl, kq] must be finite, >= 0 and not all 0, got [{kc}, {kl}, {kq}]"),
            ));
        }
    }
    if kind.has_direction() {
        finite_vec(&format!("{at}.direction"), light.direction)?;
        if light.direction.length() < 1e-6 {
            return Err(SceneError::invalid(
                format!("{at}.direction"),
                format!(
                    "must not be zero (it is where the light travels), got {:?}",
                    light.direction.to_array()
                ),
            ));
        }
    }
    if kind.has_cone() {
        let (inner, outer) = (light.inner_deg, light.outer_deg);
        if !(inner > 0.0 && inner < 90.0) {
            return Err(SceneError::invalid(
                format!("{at}.inner_deg"),
                format!("must be between 0 and 90 degrees, got {inner}"),
            ));
        }
        if !(outer > inner && outer < 90.0) {
            return Err(SceneError::invalid(
                format!("{at}.outer_deg"),
                format!(
                    "must be greater than inner_deg ({inner}) and less than 90 degrees, got {outer}"
                ),
            ));
        }
    }
    Ok(())
}

fn finite_vec(field: &str, v: Vec3) -> Result<(), SceneError> {
    if v.is_finite() {
        Ok(())
    } else {
        Err(SceneError::invalid(
            field,
            format!("must be finite, got {:?}", v.to_array()),
        ))
    }
}

fn positive(field: &str, value: f32) -> Result<(), SceneError> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(SceneError::invalid(
            field,
            format!("must be a finite number > 0, got {value}"),
        ))
    }
}

/// The object as it is written in a scene file: every shape's fields, the kind's alone allowed.
#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct ObjectFile {
    kind: ShapeKind,
    #[serde(default = "yes")]
    visible: bool,
    #[serde(default)]
    position: Vec3,
    #[serde(default)]
    rotation_deg: Vec3,
    #[serde(default = "ones")]
    scale: Vec3,
    #[serde(default = "one")]
    opacity: f32,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    size: Option<SizeField>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    radius: Option<f32>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    major_radius: Option<f32>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    minor_radius: Option<f32>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    path: Option<String>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    normals: Option<MeshNormals>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    crease_deg: Option<f32>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    fit: Option<bool>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    segments: Option<[u32; 2]>,
    #[serde(default)]
    material: MaterialEntry,
}

/// `size`: [x, z] for a plane, one number for a teapot.
#[derive(Clone, Copy, Serialize, Deserialize)]
#[serde(untagged)]
enum SizeField {
    Sides([f32; 2]),
    One(f32),
}

/// An object's `material`: a material object, or "file", short for `{"file": true}` (a mesh's
/// own materials over the default one).
#[derive(Default, Serialize)]
#[serde(transparent)]
struct MaterialEntry(MaterialFile);

/// What `material` says for a mesh's own materials.
const FROM_FILE: &str = "file";

impl<'de> Deserialize<'de> for MaterialEntry {
    fn deserialize<D: serde::Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        struct Entry;
        impl<'de> serde::de::Visitor<'de> for Entry {
            type Value = MaterialEntry;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                write!(f, "a material object, or \"{FROM_FILE}\" for a mesh's own")
            }
            fn visit_str<E: serde::de::Error>(self, text: &str) -> Result<MaterialEntry, E> {
                match text {
                    FROM_FILE => Ok(MaterialEntry(MaterialFile {
                        file: Some(true),
                        ..MaterialFile::default()
                    })),
                    _ => Err(E::invalid_value(serde::de::Unexpected::Str(text), &self)),
                }
            }
            fn visit_map<A: serde::de::MapAccess<'de>>(
                self,
                map: A,
            ) -> Result<MaterialEntry, A::Error> {
                MaterialFile::deserialize(serde::de::value::MapAccessDeserializer::new(map))
                    .map(MaterialEntry)
            }
        }
        deserializer.deserialize_any(Entry)
    }
}

fn yes() -> bool {
    true
}
fn one() -> f32 {
    1.0
}
fn ones() -> Vec3 {
    Vec3::ONE
}

impl ShapeKind {
    /// The fields of the scene file that only this kind takes.
    fn own_fields(self) -> &'static [&'static str] {
        match self {
            ShapeKind::Plane | ShapeKind::Teapot => &["size"],
            ShapeKind::Sphere => &["radius"],
            ShapeKind::Torus => &["major_radius", "minor_radius"],
            ShapeKind::Mesh => &["path", "normals", "crease_deg", "fit"],
        }
    }
}

impl TryFrom<ObjectFile> for ObjectEntry {
    type Error = String;

    fn try_from(file: ObjectFile) -> Result<ObjectEntry, String> {
        let kind = file.kind;
        let given = [
            ("size", file.size.is_some()),
            ("radius", file.radius.is_some()),
            ("major_radius", file.major_radius.is_some()),
            ("minor_radius", file.minor_radius.is_some()),
            ("path", file.path.is_some()),
            ("normals", file.normals.is_some()),
            ("crease_deg", file.crease_deg.is_some()),
            ("fit", file.fit.is_some()),
            (
                "segments",
                file.segments.is_some() && kind == ShapeKind::Mesh,
            ),
        ];
        let own = kind.own_fields();
        if let Some((name, _)) = given
            .iter()
            .find(|(name, present)| *present && !own.contains(name))
        {
            let takes: Vec<String> = own.iter().map(|f| format!("`{f}`")).collect();
            let takes = match takes.split_last() {
                Some((last, [])) => last.clone(),
                Some((last, rest)) => format!("{} and {last}", rest.join(", ")),
                None => String::new(),
            };
            return Err(format!(
                "a {} has no field `{name}` (it takes {takes})",
                kind.name()
            ));
        }
        let shape = match kind {
            ShapeKind::Plane => Shape::Plane {
                size: match file.size {
                    None => DEFAULT_PLANE_SIZE,
                    Some(SizeField::Sides(size)) => size,
                    Some(SizeField::One(size)) => {
                        return Err(format!(
                            "a plane's `size` is its two sides, [x, z], got {size}"
                        ));
                    }
                },
            },
            ShapeKind::Sphere => Shape::Sphere {
                radius: file.radius.unwrap_or(DEFAULT_SPHERE_RADIUS),
            },
            ShapeKind::Torus => Shape::Torus {
                major_radius: file.major_radius.unwrap_or(DEFAULT_TORUS_RADII[0]),
                minor_radius: file.minor_radius.unwrap_or(DEFAULT_TORUS_RADII[1]),
            },
            ShapeKind::Teapot => Shape::Teapot {
                size: match file.size {
                    None => DEFAULT_TEAPOT_SIZE,
                    Some(SizeField::One(size)) => size,
                    Some(SizeField::Sides(sides)) => {
                        return Err(format!(
                            "a teapot's `size` is one number (1: a body of radius 1), got {sides:?}"
                        ));
                    }
                },
            },
            ShapeKind::Mesh => Shape::Mesh(MeshFile {
                path: file
                    .path
                    .clone()
                    .ok_or("a mesh needs `path`: its OBJ, .gltf or .glb file")?,
                normals: file.normals.unwrap_or_default(),
                crease_deg: file.crease_deg.unwrap_or(DEFAULT_CREASE_DEG),
                fit: file.fit.unwrap_or(true),
                file_materials: file.material.0.file == Some(true),
                pane: PaneMaterial::default(),
            }),
        };
        if file.material.0.file.is_some() && kind != ShapeKind::Mesh {
            return Err(format!(
                "a material's `file` is for meshes (their file's own materials); a {} has none",
                kind.name()
            ));
        }
        let from_file = file.material.0.file == Some(true);
        let (material, shininess_given) = file.material.0.into_material()?;
        // A mesh's own materials give their shininess, not the old light's exponent.
        let shininess_given = shininess_given || from_file;
        Ok(ObjectEntry {
            object: Object {
                shape,
                visible: file.visible,
                position: file.position,
                rotation_deg: file.rotation_deg,
                scale: file.scale,
                opacity: file.opacity,
                segments: file.segments.unwrap_or(kind.default_segments()),
                material,
            },
            shininess_given,
        })
    }
}

impl From<Object> for ObjectFile {
    fn from(object: Object) -> ObjectFile {
        let from_file = object.shape.mesh_file().is_some_and(|m| m.file_materials);
        let mut file = ObjectFile {
            kind: object.shape.kind(),
            visible: object.visible,
            position: object.position,
            rotation_deg: object.rotation_deg,
            scale: object.scale,
            opacity: object.opacity,
            size: None,
            radius: None,
            major_radius: None,
            minor_radius: None,
            path: None,
            normals: None,
            crease_deg: None,
            fit: None,
            segments: Some(object.segments),
            material: MaterialEntry(MaterialFile {
                file: from_file.then_some(true),
                ..MaterialFile::from(object.material)
            }),
        };
        match object.shape {
            Shape::Plane { size } => file.size = Some(SizeField::Sides(size)),
            Shape::Sphere { radius } => file.radius = Some(radius),
            Shape::Torus {
                major_radius,
                minor_radius,
            } => {
                file.major_radius = Some(major_radius);
                file.minor_radius = Some(minor_radius);
            }
            Shape::Teapot { size } => file.size = Some(SizeField::One(size)),
            Shape::Mesh(mesh) => {
                file.path = Some(mesh.path);
                file.normals = Some(mesh.normals);
                file.crease_deg = Some(mesh.crease_deg);
                file.fit = Some(mesh.fit);
                file.segments = None;
            }
        }
        file
    }
}

/// An object as read from a file, before the scene gives a shininess to a material without one.
#[derive(Deserialize)]
#[serde(try_from = "ObjectFile")]
struct ObjectEntry {
    object: Object,
    /// Whether the file gave its material's shininess (itself or through a preset).
    shininess_given: bool,
}

impl<'de> Deserialize<'de> for Object {
    /// An object alone: a material without a shininess gets [`DEFAULT_SHININESS`].
    fn deserialize<D: serde::Deserializer<'de>>(deserializer: D) -> Result<Object, D::Error> {
        Ok(ObjectEntry::deserialize(deserializer)?.object)
    }
}

/// A material as the scene file writes it: one surface colour (`color`, `texture` or
/// `checker`), a `preset`, and Ka, Kd, Ks and n, each overriding the preset's.
#[derive(Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct MaterialFile {
    /// A mesh's own materials (its file's) over this one, part by part.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    file: Option<bool>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    color: Option<Srgb>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    texture: Option<String>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    checker: Option<Checker>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    preset: Option<Preset>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    ambient: Option<Vec3>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    diffuse: Option<Vec3>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    specular: Option<Vec3>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    shininess: Option<f32>,
    /// Written only where it is not [1, 1], so that files are what they were without it.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    uv_scale: Option<[f32; 2]>,
}

impl MaterialFile {
    /// The material, and whether its shininess was given.
    fn into_material(self) -> Result<(Material, bool), String> {
        let surfaces: Vec<(&str, Surface)> = [
            self.color.map(|c| ("color", Surface::Color(c))),
            self.texture.map(|t| ("texture", Surface::Texture(t))),
            self.checker.map(|c| ("checker", Surface::Checker(c))),
        ]
        .into_iter()
        .flatten()
        .collect();
        if surfaces.len() > 1 {
            let names: Vec<&str> = surfaces.iter().map(|(name, _)| *name).collect();
            return Err(format!(
                "a material has one surface colour, `color`, `texture` or `checker`; this one has {}",
                names.join(" and ")
            ));
        }
        let mut material = match self.preset {
            Some(preset) => Material::preset(preset),
            None => Material::default(),
        };
        if let Some((_, surface)) = surfaces.into_iter().next() {
            material.surface = surface;
        }
        material.ambient = self.ambient.unwrap_or(material.ambient);
        material.diffuse = self.diffuse.unwrap_or(material.diffuse);
        material.specular = self.specular.unwrap_or(material.specular);
        material.shininess = self.shininess.unwrap_or(material.shininess);
        material.uv_scale = self.uv_scale.unwrap_or(material.uv_scale);
        Ok((material, self.shininess.is_some() || self.preset.is_some()))
    }
}

impl From<Material> for MaterialFile {
    fn from(material: Material) -> MaterialFile {
        let mut file = MaterialFile {
            ambient: Some(material.ambient),
            diffuse: Some(material.diffuse),
            specular: Some(material.specular),
            shininess: Some(material.shininess),
            uv_scale: Some(material.uv_scale).filter(|&r| r != UV_ONCE),
            ..MaterialFile::default()
        };
        match material.surface {
            Surface::Color(c) => file.color = Some(c),
            Surface::Texture(t) => file.texture = Some(t),
            Surface::Checker(c) => file.checker = Some(c),
        }
        file
    }
}

/// The scene as a file holds it: the lights as a list, or the old single `light`.
#[derive(Deserialize)]
#[serde(deny_unknown_fields, default)]
struct SceneFile {
    camera: Camera,
    #[serde(deserialize_with = "present")]
    light: Option<OldLight>,
    #[serde(deserialize_with = "present")]
    lights: Option<Vec<Light>>,
    shading: Shading,
    color_space: ColorSpace,
    normals: NormalSource,
    background: Srgba,
    #[serde(deserialize_with = "present")]
    objects: Option<Vec<ObjectEntry>>,
}

/// A field that is there, as the value itself (not RON's `Some(...)`): None only when absent.
fn present<'de, D: serde::Deserializer<'de>, T: Deserialize<'de>>(
    deserializer: D,
) -> Result<Option<T>, D::Error> {
    T::deserialize(deserializer).map(Some)
}

impl Default for SceneFile {
    fn default() -> Self {
        let scene = Scene::default();
        SceneFile {
            camera: scene.camera,
            light: None,
            lights: None,
            shading: scene.shading,
            color_space: scene.color_space,
            normals: scene.normals,
            background: scene.background,
            objects: None,
        }
    }
}

impl SceneFile {
    fn into_scene(self) -> Result<Scene, SceneError> {
        // The old single light's exponent is the shininess of every material without one.
        let exponent = match &self.light {
            Some(old) => {
                positive("light.exponent", old.exponent)?;
                validate_light("light", &old.light())?;
                old.exponent
            }
            None => DEFAULT_SHININESS,
        };
        let lights = match (self.light, self.lights) {
            (Some(_), Some(_)) => {
                return Err(SceneError::invalid(
                    "light",
                    "a scene has `light` (the one point light of older files) or `lights` (a list), not both",
                ));
            }
            (Some(old), None) => vec![old.light()],
            (None, Some(lights)) => lights,
            (None, None) => vec![Light::default()],
        };
        let objects = match self.objects {
            Some(entries) => entries
                .into_iter()
                .map(|entry| {
                    let mut object = entry.object;
                    if !entry.shininess_given {
                        object.material.shininess = exponent;
                    }
                    object
                })
                .collect(),
            None => Scene::default()
                .objects
                .into_iter()
                .map(|mut object| {
                    object.material.shininess = exponent;
                    object
                })
                .collect(),
        };
        Ok(Scene {
            camera: self.camera,
            lights,
            shading: self.shading,
            color_space: self.color_space,
            normals: self.normals,
            background: self.background,
            objects,
        })
    }
}

impl<'de> Deserialize<'de> for Scene {
    /// As [`Scene::from_json`] reads it, without the range checks of [`Scene::validate`].
    fn deserialize<D: serde::Deserializer<'de>>(deserializer: D) -> Result<Scene, D::Error> {
        SceneFile::deserialize(deserializer)?
            .into_scene()
            .map_err(serde::de::Error::custom)
    }
}

//! The lit scene as plain data: what the scene file holds, what the panels edit, what captures
//! embed. It knows nothing of wgpu or egui, and reads no file but the scene file itself: the
//! textures and meshes it names are names and paths ([`TextureSource`], [`MeshFile`]).
//!
//! JSON rules: missing fields take the defaults (the course's scene), an unknown field is an
//! error naming it, and every value is range-checked by [`Scene::validate`] with the field's
//! path in the message.
//!
//! One file a concept: [`camera`] (the view and its matrices), [`light`] and [`material`] (one
//! table each), [`mode`] (the shading modes' table, colour spaces, normal sources),
//! [`object`] (the object kinds' table), [`place`] (where a new object goes), [`source`] (what a scene names outside itself),
//! [`validate`] (every range), [`file`] (the file format and its migrations), [`words`] (errors
//! in the file's words) and [`edit`] (one field of a scene set to a value: sweeps, compare panes).

mod camera;
pub mod edit;
mod file;
mod light;
mod material;
mod mode;
mod object;
mod place;
mod source;
mod validate;
mod words;

use std::path::Path;

use glam::Vec3;
use serde::Serialize;

pub use crate::color::{Srgb, Srgba};
pub use crate::limits::MAX_QUADS;
pub use camera::Camera;
pub use file::folder_of;
pub use light::{
    Light, LightKind, MAX_INTENSITY, MAX_MAP_SIZE, MAX_NORMAL_BIAS, MAX_SHADOW_BIAS,
    MAX_SLOPE_BIAS, MIN_MAP_SIZE, POISSON16, Shadow, ShadowFilter,
};
pub use material::{
    BUMP_STRENGTH_RANGE, Checker, DEFAULT_BUMP_STRENGTH, DEFAULT_NORMAL_STRENGTH,
    DEFAULT_SHININESS, FROM_FILE, MAX_UV_SCALE, MIN_UV_SCALE, Material, MaterialOver,
    NORMAL_STRENGTH_RANGE, NormalY, Preset, PresetValues, ROUGHNESS_RANGE, Relief, ReliefKind,
    Surface, UV_ONCE, alpha_from_shininess,
};
pub use mode::{
    ColorSpace, EXPOSURE_EV_RANGE, NormalSource, Shading, ShadingGroup, ShadingInfo, Shows,
    SpecularModel, ToneMapping,
};
pub use object::{
    DEFAULT_CREASE_DEG, MeshFile, MeshNormals, Object, Shape, ShapeKind, TEAPOT_HALF_EXTENTS,
    TEAPOT_PATCHES,
};
pub use source::{BuiltinTexture, MeshFormat, NotAMesh, Role, TextureSource};
pub use validate::MAX_FAR_OVER_NEAR;
pub use words::{Misfit, from_json_in_words};

#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Scene {
    pub camera: Camera,
    /// Up to [`crate::limits::MAX_LIGHTS`]; those that are on add up.
    pub lights: Vec<Light>,
    pub shading: Shading,
    pub color_space: ColorSpace,
    /// The lit modes' value is multiplied by 2^exposure_ev before tone mapping. Written only
    /// when not 0, as `tone_mapping` only when not `none`: files and pictures from before are
    /// what they were.
    #[serde(skip_serializing_if = "is_zero")]
    pub exposure_ev: f32,
    #[serde(skip_serializing_if = "is_no_tone_mapping")]
    pub tone_mapping: ToneMapping,
    /// The lit modes show the exposed value's luminance in stops, in false colour, instead of
    /// the picture (written only when on).
    #[serde(skip_serializing_if = "is_false")]
    pub false_colour: bool,
    /// The lit modes show the shadow maps' diagnosis instead of the picture: acne red, the lit
    /// gap at a contact orange, shadow blue (written only when on).
    #[serde(skip_serializing_if = "is_false")]
    pub shadow_diagnostic: bool,
    pub normals: NormalSource,
    /// Clear colour where no object is, written to the image as given.
    pub background: Srgba,
    pub objects: Vec<Object>,
}

fn is_zero(x: &f32) -> bool {
    *x == 0.0
}

fn is_false(b: &bool) -> bool {
    !*b
}

fn is_no_tone_mapping(t: &ToneMapping) -> bool {
    *t == ToneMapping::None
}

impl Default for Scene {
    /// The course's scene: wooden floor, textured sphere, checkerboard torus.
    fn default() -> Self {
        Scene {
            camera: Camera::default(),
            lights: vec![Light::default()],
            shading: Shading::default(),
            color_space: ColorSpace::default(),
            exposure_ev: 0.0,
            tone_mapping: ToneMapping::None,
            false_colour: false,
            shadow_diagnostic: false,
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
    /// The lights that are on, as many as the shader takes ([`crate::limits::MAX_LIGHTS`]),
    /// each with its index in `lights`: what a frame is lit by, in the shader's order.
    pub fn lights_drawn(&self) -> impl Iterator<Item = (usize, &Light)> {
        self.lights
            .iter()
            .enumerate()
            .filter(|(_, l)| l.on)
            .take(crate::limits::MAX_LIGHTS)
    }

    /// Where light `index` is among [`Scene::lights_drawn`] (the shader's and the shadow maps'
    /// order); None when it is off or past the lights the shader takes.
    pub fn drawn_place(&self, index: usize) -> Option<usize> {
        self.lights_drawn().position(|(i, _)| i == index)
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

    /// The quads of all objects together: what their meshes cost.
    pub fn quads(&self) -> u64 {
        self.objects.iter().map(Object::quads).sum()
    }
}

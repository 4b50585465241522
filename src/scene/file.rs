//! The scene file: JSON in, JSON out, with the forms older files used read as they were (the
//! single `light` with its `exponent`; materials without reflectances).

use std::path::Path;

use glam::Vec3;
use serde::{Deserialize, Serialize};

use super::light::OldLight;
use super::object::{
    DEFAULT_PLANE_SIZE, DEFAULT_SPHERE_RADIUS, DEFAULT_TEAPOT_SIZE, DEFAULT_TORUS_RADII,
};
use super::validate::{positive, validate_light};
use super::words::{describe_json, deserialize_in_words, without_location};
use super::{
    Camera, Checker, ColorSpace, DEFAULT_BUMP_STRENGTH, DEFAULT_CREASE_DEG,
    DEFAULT_NORMAL_STRENGTH, DEFAULT_SHININESS, FROM_FILE, Light, Material, MaterialOver, MeshFile,
    MeshNormals, NormalSource, NormalY, Object, Preset, Relief, ReliefKind, Scene, SceneError,
    Shading, Shape, ShapeKind, Srgb, Srgba, Surface, ToneMapping, UV_ONCE,
};

/// The folder a file's relative paths resolve against: the one it is in (`.` for a bare
/// name).
pub fn folder_of(file: &Path) -> std::path::PathBuf {
    match file.parent() {
        Some(dir) if !dir.as_os_str().is_empty() => dir.to_path_buf(),
        _ => std::path::PathBuf::from("."),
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
            .map_err(|e| read_error(e.to_string()))?;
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
                over: file.material.0.over.clone().unwrap_or_default(),
            }),
        };
        if file.material.0.file.is_some() && kind != ShapeKind::Mesh {
            return Err(format!(
                "a material's `file` is for meshes (their file's own materials); a {} has none",
                kind.name()
            ));
        }
        if file.material.0.over.is_some() && file.material.0.file != Some(true) {
            return Err(
                "a material's `over` sets values over a mesh's own materials: it goes with `\"file\": true`"
                    .into(),
            );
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
                over: object
                    .shape
                    .mesh_file()
                    .map(|m| m.over.clone())
                    .filter(|o| from_file && !o.is_empty()),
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

impl Serialize for Object {
    /// As the scene file writes it: the kind, then the kind's own fields.
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        ObjectFile::from(self.clone()).serialize(serializer)
    }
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
    /// With `file`: values in place of the file's.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    over: Option<MaterialOver>,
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
    /// Written only where it is set (files from before it are as they were).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    roughness: Option<f32>,
    /// Written only where it is not [1, 1], so that files are what they were without it.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    uv_scale: Option<[f32; 2]>,
    /// A relief map: `normal_map` (with `normal_strength` and `normal_y`) or `bump_map` (with
    /// `bump_strength`), written only where there is one, with its strength.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    normal_map: Option<String>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    normal_strength: Option<f32>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    normal_y: Option<NormalY>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    bump_map: Option<String>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    bump_strength: Option<f32>,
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
        material.roughness = self.roughness.or(material.roughness);
        material.uv_scale = self.uv_scale.unwrap_or(material.uv_scale);
        material.relief = match (self.normal_map, self.bump_map) {
            (Some(_), Some(_)) => {
                return Err(
                    "a material has one relief map, `normal_map` or `bump_map`; this one has both"
                        .into(),
                );
            }
            (Some(map), None) => {
                if self.bump_strength.is_some() {
                    return Err("`bump_strength` goes with a `bump_map`; this material has a `normal_map` (its strength is `normal_strength`)".into());
                }
                Some(Relief {
                    map,
                    kind: ReliefKind::Normal(self.normal_y.unwrap_or_default()),
                    strength: self.normal_strength.unwrap_or(DEFAULT_NORMAL_STRENGTH),
                })
            }
            (None, Some(map)) => {
                if self.normal_strength.is_some() || self.normal_y.is_some() {
                    return Err("`normal_strength` and `normal_y` go with a `normal_map`; this material has a `bump_map` (its strength is `bump_strength`)".into());
                }
                Some(Relief {
                    map,
                    kind: ReliefKind::Bump,
                    strength: self.bump_strength.unwrap_or(DEFAULT_BUMP_STRENGTH),
                })
            }
            (None, None) => {
                let stray = [
                    ("normal_strength", self.normal_strength.is_some()),
                    ("normal_y", self.normal_y.is_some()),
                    ("bump_strength", self.bump_strength.is_some()),
                ];
                if let Some((name, _)) = stray.iter().find(|(_, set)| *set) {
                    return Err(format!(
                        "`{name}` needs a relief map: give the material a `normal_map` or a `bump_map` (a file or builtin:NAME)"
                    ));
                }
                None
            }
        };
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
            roughness: material.roughness,
            uv_scale: Some(material.uv_scale).filter(|&r| r != UV_ONCE),
            ..MaterialFile::default()
        };
        // The strength is written with its map, so a sweep or a pane finds it to vary.
        match material.relief {
            Some(Relief {
                map,
                kind: ReliefKind::Normal(y),
                strength,
            }) => {
                file.normal_map = Some(map);
                file.normal_strength = Some(strength);
                file.normal_y = Some(y);
            }
            Some(Relief {
                map,
                kind: ReliefKind::Bump,
                strength,
            }) => {
                file.bump_map = Some(map);
                file.bump_strength = Some(strength);
            }
            None => {}
        }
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
    exposure_ev: f32,
    tone_mapping: ToneMapping,
    false_colour: bool,
    #[serde(default)]
    shadow_diagnostic: bool,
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
            exposure_ev: scene.exposure_ev,
            tone_mapping: scene.tone_mapping,
            false_colour: scene.false_colour,
            shadow_diagnostic: scene.shadow_diagnostic,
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
            exposure_ev: self.exposure_ev,
            tone_mapping: self.tone_mapping,
            false_colour: self.false_colour,
            shadow_diagnostic: self.shadow_diagnostic,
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

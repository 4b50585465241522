//! One field of a scene set to a value: what a sweep's cell, a compare pane and `--pane` do to
//! a scene. The scene is edited as the scene file would be, then read back through its own
//! parser and checks, so a value is taken exactly when a scene file with it would be.
//!
//! Fields are the scene file's paths (`shading`, `objects.2.opacity`, `lights.1.diffuse`,
//! `objects.1.material.shininess`), and three of a scene's own: `light.exponent` (every
//! object's shininess, as the old single light's exponent was), `light.FIELD` (the first
//! light's field, as the old single light named it) and `objects.N.material.preset` (the
//! object gets that preset's material, C white).

use serde::{Deserialize, Serialize};
use serde_json::Value;

use super::{Scene, SceneError};

/// A field and the value it takes, as the scene file writes it (`20`, `"#ff8000"`,
/// `[0, 5, 5]`, `"blinn_phong"`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Edit {
    pub field: String,
    pub value: Value,
}

impl Edit {
    pub fn new(field: impl Into<String>, value: impl Serialize) -> Edit {
        Edit {
            field: field.into(),
            value: serde_json::to_value(value).expect("a scene value always serialises"),
        }
    }
}

/// Why an edit cannot be made, in the words of the field it names.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum EditError {
    #[error("unknown field `{field}`; fields that can vary: {known}")]
    UnknownField { field: String, known: String },
    #[error("`{field}` is a group of fields; vary one of them: {known}")]
    Group { field: String, known: String },
    #[error("{field}: there is no object {object} (the scene has {count}, numbered from 0)")]
    NoObject {
        field: String,
        object: usize,
        count: usize,
    },
    #[error("{field}={value}: {message}")]
    Value {
        field: String,
        value: String,
        message: String,
    },
}

/// The first light's fields under the old single light's names (`light.diffuse`), and its
/// shadow's (`light.shadow.bias`).
const OLD_LIGHT_FIELDS: [&str; 8] = [
    "ambient",
    "diffuse",
    "specular",
    "position",
    "attenuation",
    "intensity",
    "shadows",
    "shadow",
];

/// What a field sets: a path of the scene's JSON, or one of the scene's own fields.
enum Target {
    Path(String),
    /// `light.exponent`: every object's shininess.
    EveryShininess,
    /// `objects.N.material.preset`: object N's whole material.
    Preset(usize),
}

fn target(field: &str) -> Target {
    if field == "light.exponent" {
        return Target::EveryShininess;
    }
    if let Some(name) = field.strip_prefix("light.")
        && OLD_LIGHT_FIELDS.contains(&name.split('.').next().unwrap_or(name))
    {
        return Target::Path(format!("lights.0.{name}"));
    }
    let parts: Vec<&str> = field.split('.').collect();
    if let ["objects", n, "material", "preset"] = parts[..]
        && let Ok(n) = n.parse()
    {
        return Target::Preset(n);
    }
    Target::Path(field.to_string())
}

/// A scene as the scene file writes it, to be edited.
#[derive(Clone, Debug)]
pub struct SceneJson(Value);

impl SceneJson {
    pub fn of(scene: &Scene) -> SceneJson {
        let mut json = serde_json::to_value(scene).expect("a scene always serialises");
        // Fields the file leaves out at their defaults are there to be found and varied.
        if let Value::Object(top) = &mut json {
            top.entry("exposure_ev")
                .or_insert(serde_json::json!(scene.exposure_ev));
            top.entry("tone_mapping")
                .or_insert(serde_json::json!(scene.tone_mapping));
            top.entry("false_colour")
                .or_insert(serde_json::json!(scene.false_colour));
            top.entry("shadow_diagnostic")
                .or_insert(serde_json::json!(scene.shadow_diagnostic));
            // A material's roughness left to its shininess is there too, as null ("from n"):
            // a sweep or a pane may set it, and an edit of n moves it as before.
            if let Some(Value::Array(objects)) = top.get_mut("objects") {
                for object in objects {
                    if let Some(Value::Object(material)) = object.get_mut("material") {
                        material.entry("roughness").or_insert(Value::Null);
                    }
                }
            }
            if let Some(Value::Array(lights)) = top.get_mut("lights") {
                for (light, of) in lights.iter_mut().zip(&scene.lights) {
                    if let Value::Object(fields) = light {
                        fields
                            .entry("intensity")
                            .or_insert(serde_json::json!(of.intensity));
                        fields
                            .entry("shadows")
                            .or_insert(serde_json::json!(of.shadows));
                        fields
                            .entry("shadow")
                            .or_insert(serde_json::json!(of.shadow));
                    }
                }
            }
        }
        SceneJson(json)
    }

    /// The field `name` names (as given, or under `light.` or `camera.`, which a field may
    /// leave out) and its current value; a preset has none (`Null`).
    pub fn resolve(&self, name: &str) -> Result<(String, &Value), EditError> {
        let json = &self.0;
        if name == "light" {
            let known: Vec<String> = OLD_LIGHT_FIELDS
                .iter()
                .map(|f| format!("light.{f}"))
                .chain(["light.exponent".to_string()])
                .collect();
            return Err(EditError::Group {
                field: name.to_string(),
                known: known.join(", "),
            });
        }
        let candidates = [
            name.to_string(),
            format!("light.{name}"),
            format!("camera.{name}"),
        ];
        for path in candidates {
            if let Some(value) = self.current(&path) {
                if let Value::Object(fields) = value {
                    let known: Vec<String> = fields.keys().map(|k| format!("{path}.{k}")).collect();
                    return Err(EditError::Group {
                        field: path,
                        known: known.join(", "),
                    });
                }
                return Ok((path, value));
            }
        }
        // objects.N.FIELD with no object N: say how many there are.
        let mut parts = name.split('.');
        if let (Some("objects"), Some(Ok(object))) =
            (parts.next(), parts.next().map(str::parse::<usize>))
        {
            let count = json["objects"].as_array().map_or(0, Vec::len);
            if object >= count {
                return Err(EditError::NoObject {
                    field: name.to_string(),
                    object,
                    count,
                });
            }
        }
        Err(EditError::UnknownField {
            field: name.to_string(),
            known: self.known_fields(),
        })
    }

    /// The leaves a person is likely to vary, for error messages.
    pub fn known_fields(&self) -> String {
        let mut known = Vec::new();
        if let Value::Object(top) = &self.0 {
            for (key, value) in top {
                match value {
                    Value::Object(group) => {
                        known.extend(group.keys().map(|k| format!("{key}.{k}")));
                    }
                    Value::Array(_) => known.push(format!("{key}.N.FIELD")),
                    _ => known.push(key.clone()),
                }
            }
        }
        known.push("objects.N.material.preset".into());
        known.push("light.exponent (every object's shininess)".into());
        format!(
            "{} (light.* is the first light; light.* and camera.* may drop their prefix)",
            known.join(", ")
        )
    }

    /// The current value of `field`, None where there is no such field.
    pub fn current(&self, field: &str) -> Option<&Value> {
        /// A preset has no current value in the JSON (the material is written out): any text
        /// goes to the scene's parser.
        static NO_VALUE: Value = Value::Null;
        let json = &self.0;
        match target(field) {
            Target::Path(path) => lookup(json, &path),
            Target::EveryShininess => lookup(json, "objects.0.material.shininess"),
            Target::Preset(n) => lookup(json, &format!("objects.{n}")).map(|_| &NO_VALUE),
        }
    }

    /// Every object's value at `field` below it (`material.shininess`).
    pub fn each_object(&self, field: &str) -> Vec<&Value> {
        self.0["objects"]
            .as_array()
            .map(|objects| objects.iter().filter_map(|o| lookup(o, field)).collect())
            .unwrap_or_default()
    }

    /// Sets the edit's field; an object named on its path that is not there yet is made (the
    /// scene's parser refuses a field it does not know). None where the path leads nowhere.
    fn set(&mut self, edit: &Edit) -> Option<()> {
        let json = &mut self.0;
        match target(&edit.field) {
            Target::Path(path) => {
                *make_path(json, &path)? = edit.value.clone();
            }
            Target::EveryShininess => {
                let objects = json.get_mut("objects").and_then(Value::as_array_mut)?;
                for object in objects {
                    *make_path(object, "material.shininess")? = edit.value.clone();
                }
            }
            Target::Preset(n) => {
                let object = lookup_mut(json, &format!("objects.{n}"))?;
                object["material"] = serde_json::json!({ "preset": edit.value });
            }
        }
        Some(())
    }

    /// The scene with `edits` made, in order, read back through the scene file's parser and
    /// checks. An error names the edit it is about (the last one, for an error the parser finds
    /// in the whole).
    pub fn scene_with(&self, edits: &[Edit]) -> Result<Scene, EditError> {
        let mut json = self.clone();
        let value_error = |edit: &Edit, message: String| EditError::Value {
            field: edit.field.clone(),
            value: shown(&edit.value),
            message,
        };
        for edit in edits {
            json.set(edit)
                .ok_or_else(|| value_error(edit, "no such field".into()))?;
        }
        Scene::from_json(&json.0.to_string()).map_err(|e| {
            let message = match e {
                // The JSON was made here: its line and column mean nothing to the person.
                SceneError::Parse { message, .. } => message,
                SceneError::Invalid { field, message, .. } => format!("{field}: {message}"),
                read @ SceneError::Read { .. } => read.to_string(),
            };
            match edits.last() {
                Some(edit) => value_error(edit, message),
                None => EditError::Value {
                    field: String::new(),
                    value: String::new(),
                    message,
                },
            }
        })
    }
}

impl Scene {
    /// This scene with `edits` made, in order (see [`SceneJson::scene_with`]).
    pub fn with_edits(&self, edits: &[Edit]) -> Result<Scene, EditError> {
        SceneJson::of(self).scene_with(edits)
    }
}

/// A value as an edit's error shows it: as it was typed (`0.5`, `#ff8000`, `0,5,5`).
fn shown(value: &Value) -> String {
    match value {
        Value::String(s) => s.clone(),
        Value::Array(items) => items.iter().map(shown).collect::<Vec<_>>().join(","),
        other => other.to_string(),
    }
}

fn lookup<'a>(json: &'a Value, path: &str) -> Option<&'a Value> {
    path.split('.')
        .try_fold(json, |value, segment| match value {
            Value::Object(fields) => fields.get(segment),
            Value::Array(items) => items.get(segment.parse::<usize>().ok()?),
            _ => None,
        })
}

fn lookup_mut<'a>(json: &'a mut Value, path: &str) -> Option<&'a mut Value> {
    path.split('.')
        .try_fold(json, |value, segment| match value {
            Value::Object(fields) => fields.get_mut(segment),
            Value::Array(items) => items.get_mut(segment.parse::<usize>().ok()?),
            _ => None,
        })
}

/// The place at `path`, objects along it made where they are missing (an array's items are
/// never made).
fn make_path<'a>(json: &'a mut Value, path: &str) -> Option<&'a mut Value> {
    path.split('.')
        .try_fold(json, |value, segment| match value {
            Value::Object(fields) => Some(
                fields
                    .entry(segment)
                    .or_insert_with(|| Value::Object(Default::default())),
            ),
            Value::Array(items) => items.get_mut(segment.parse::<usize>().ok()?),
            _ => None,
        })
}

/// Why a typed value is not of its field's kind.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum TypedValueError {
    #[error("not a number")]
    NotANumber,
    #[error("expected true or false")]
    NotTrueOrFalse,
    #[error("expected {0} values separated by commas (and `;` between the sweep's values)")]
    Count(usize),
}

/// `text` as a JSON value of the same kind as `current`: how a sweep's typed values become an
/// edit's. A field with no value now (a preset, a roughness from n) takes a number where the
/// text is one, else the text.
pub fn value_like(current: &Value, text: &str) -> Result<Value, TypedValueError> {
    match current {
        Value::Null => {
            Ok(value_like(&Value::from(0), text)
                .unwrap_or_else(|_| Value::String(text.to_string())))
        }
        Value::Number(_) => {
            if let Ok(n) = text.parse::<i64>() {
                return Ok(Value::from(n));
            }
            text.parse::<f64>()
                .ok()
                .and_then(serde_json::Number::from_f64)
                .map(Value::Number)
                .ok_or(TypedValueError::NotANumber)
        }
        Value::Bool(_) => text
            .parse::<bool>()
            .map(Value::Bool)
            .map_err(|_| TypedValueError::NotTrueOrFalse),
        Value::Array(items) => {
            let parts: Vec<&str> = text.split(',').map(str::trim).collect();
            if parts.len() != items.len() {
                return Err(TypedValueError::Count(items.len()));
            }
            parts
                .iter()
                .zip(items)
                .map(|(part, item)| value_like(item, part))
                .collect::<Result<Vec<_>, _>>()
                .map(Value::Array)
        }
        _ => Ok(Value::String(text.to_string())),
    }
}

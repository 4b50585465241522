//! What serde says of a scene file that does not parse, in the file's words: "expected a
//! number, got \"x\"", the choices of a field, the count of a vector, where it is.

use serde::Serialize;

use super::{
    ColorSpace, FROM_FILE, LightKind, MeshNormals, NormalSource, Preset, Shading, ShapeKind,
};

/// serde_json's message without its " at line L column C" (the error says where already).
pub(super) fn without_location(message: &str) -> String {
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
pub fn from_json_in_words<T: serde::de::DeserializeOwned>(text: &str) -> Result<T, Misfit> {
    let value: serde_json::Value = serde_json::from_str(text).map_err(|e| Misfit {
        path: ".".into(),
        line: e.line(),
        column: e.column(),
        message: without_location(&e.to_string()),
    })?;
    deserialize_in_words(text, &value)
}

/// Where a JSON text does not make the value asked for, and why, in the scene file's words:
/// said as `path: message` (the message alone for the whole).
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("{}", match self.path.as_str() { "." => self.message.clone(), path => format!("{path}: {}", self.message) })]
pub struct Misfit {
    /// "objects[0].material.uv_scale", or "." for the whole.
    pub path: String,
    pub line: usize,
    pub column: usize,
    /// In the file's words.
    pub message: String,
}

pub(super) fn deserialize_in_words<T: serde::de::DeserializeOwned>(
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
pub(super) fn describe_json(value: &serde_json::Value) -> String {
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

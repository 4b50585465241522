//! What a sweep varies and how its cells are made: each cell is the scene with one or two
//! [`Edit`]s, their values typed as text and parsed against the field's current value.

use serde::{Deserialize, Serialize};

use crate::capture::{self, CaptureError, CaptureSettings};
use crate::limits::MAX_IN_MEMORY_PIXELS;
use crate::scene::Scene;
use crate::scene::edit::{Edit, EditError, SceneJson, value_like};

/// The most values one field may take in a sweep.
pub const MAX_VALUES: usize = 64;
/// The most cells a sheet may have: each costs a draw and a readback, about 25 ms on a CPU
/// rasteriser however small it is (1,024 cells: half a minute).
pub const MAX_CELLS: u64 = 1024;
/// Cell sides, in pixels.
pub const MIN_CELL: u32 = 16;
pub const MAX_CELL: u32 = 4096;

/// One varied field and the values it takes, in order, as they were given.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Vary {
    /// The field's full path in the scene file.
    pub field: String,
    pub values: Vec<String>,
}

/// What a sweep renders: `across` varies along each row, `down` (if any) from row to row.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SweepSpec {
    pub across: Vary,
    pub down: Option<Vary>,
    /// Each cell's size in pixels.
    pub cell: [u32; 2],
    pub msaa: u32,
    /// With one varied field: its values in rows of this many cells (a grid of the 24
    /// presets, say) instead of one long row.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub wrap: Option<u32>,
    /// How the title is laid out and written; a sheet keeps the form it was made with, so
    /// that it renders again as it was (sheets made before it was stored: one line).
    #[serde(default = "TitleLayout::before_it_was_stored")]
    pub title: TitleLayout,
}

/// How a sheet's title lays out what varies, and writes what stays fixed.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum TitleLayout {
    /// Wrapped to the sheet's width; numbers at the panels' precision (positions and
    /// directions 2 decimals, attenuation 3, others at most 2), and a first light that is off
    /// said so, not its values.
    #[default]
    Rounded,
    /// Wrapped between its parts to the sheet's width, numbers as the scene file writes them
    /// (sheets made before titles were rounded).
    Wrapped,
    /// One line, however narrow the sheet, numbers as written.
    OneLine,
}

impl TitleLayout {
    fn before_it_was_stored() -> TitleLayout {
        TitleLayout::OneLine
    }
}

#[derive(Debug, thiserror::Error)]
pub enum SweepError {
    #[error("--vary {0}: expected FIELD=VALUE,VALUE,... such as exponent=1,16,256")]
    Syntax(String),
    #[error(transparent)]
    Edit(#[from] EditError),
    #[error("{0}")]
    Spec(String),
    #[error(transparent)]
    Capture(#[from] CaptureError),
}

impl Vary {
    /// Parses `FIELD=V1,V2,...` against `scene`. A field whose value is a list (a position, a
    /// colour triple, attenuation) takes its values separated by `;`: `light.position=0,5,5;5,5,0`.
    pub fn parse(text: &str, scene: &Scene) -> Result<Vary, SweepError> {
        let syntax = || SweepError::Syntax(text.to_string());
        let (field, values) = text.split_once('=').ok_or_else(syntax)?;
        let json = SceneJson::of(scene);
        let (field, current) = json.resolve(field.trim())?;
        let separator = if current.is_array() { ';' } else { ',' };
        let values: Vec<String> = values
            .split(separator)
            .map(|v| v.trim().to_string())
            .collect();
        if values.iter().any(String::is_empty) {
            return Err(syntax());
        }
        let vary = Vary { field, values };
        vary.check_values(&json)?;
        Ok(vary)
    }

    /// Checks a vary that was not typed (one a sheet stored) as a typed one is checked: the
    /// field exists, 1 to 64 values, each of which makes a valid scene.
    pub fn check(&self, scene: &Scene) -> Result<(), SweepError> {
        let json = SceneJson::of(scene);
        let (field, _) = json.resolve(&self.field)?;
        if field != self.field {
            return Err(EditError::UnknownField {
                field: self.field.clone(),
                known: json.known_fields(),
            }
            .into());
        }
        self.check_values(&json)
    }

    fn check_values(&self, json: &SceneJson) -> Result<(), SweepError> {
        self.check_count()?;
        // Every value must make a valid scene on its own.
        for value in &self.values {
            scene_with(json, &[(&self.field, value)])?;
        }
        Ok(())
    }

    /// 1 to [`MAX_VALUES`] values: the one rule for typed and stored sweeps.
    fn check_count(&self) -> Result<(), SweepError> {
        if self.values.is_empty() || self.values.len() > MAX_VALUES {
            return Err(SweepError::Spec(format!(
                "{}: {} values, 1 to {MAX_VALUES} allowed",
                self.field,
                self.values.len()
            )));
        }
        Ok(())
    }
}

/// One cell of a sweep: where it sits, its scene, and the values that made it.
#[derive(Clone, Debug)]
pub struct Cell {
    pub column: u32,
    pub row: u32,
    pub scene: Scene,
    /// `field value` for each varied field.
    pub label: Vec<String>,
}

impl SweepSpec {
    pub fn columns(&self) -> u32 {
        let count = self.across.values.len() as u32;
        match self.wrap {
            Some(wrap) if self.down.is_none() => count.min(wrap.max(1)),
            _ => count,
        }
    }

    pub fn rows(&self) -> u32 {
        match (&self.down, self.wrap) {
            (Some(d), _) => d.values.len() as u32,
            (None, Some(_)) => (self.across.values.len() as u32).div_ceil(self.columns().max(1)),
            (None, None) => 1,
        }
    }

    /// Checks the spec's own limits (the values were checked when parsed).
    pub fn check(&self) -> Result<(), SweepError> {
        for vary in std::iter::once(&self.across).chain(&self.down) {
            vary.check_count()?;
        }
        let [w, h] = self.cell;
        if !(MIN_CELL..=MAX_CELL).contains(&w) || !(MIN_CELL..=MAX_CELL).contains(&h) {
            return Err(SweepError::Spec(format!(
                "impossible cell size {w}x{h}: each side must be {MIN_CELL} to {MAX_CELL}"
            )));
        }
        if !matches!(self.msaa, 1 | 4) {
            return Err(SweepError::Spec(format!(
                "MSAA must be 1 or 4, got {}",
                self.msaa
            )));
        }
        let cells = self.columns() as u64 * self.rows() as u64;
        if cells > MAX_CELLS {
            return Err(SweepError::Spec(format!(
                "{} x {} values make {cells} cells, more than the {MAX_CELLS} a sheet may have: use fewer values",
                self.across.values.len(),
                self.down.as_ref().map_or(1, |d| d.values.len()),
            )));
        }
        if cells * w as u64 * h as u64 > MAX_IN_MEMORY_PIXELS {
            return Err(SweepError::Spec(format!(
                "{cells} cells of {w}x{h} make a sheet over {} megapixels: use fewer values or smaller cells",
                MAX_IN_MEMORY_PIXELS >> 20
            )));
        }
        if let Some(wrap) = self.wrap {
            if self.down.is_some() {
                return Err(SweepError::Spec(
                    "wrap is for one varied field; with two, the second already makes the rows"
                        .into(),
                ));
            }
            if wrap == 0 {
                return Err(SweepError::Spec(
                    "wrap must be at least 1 cell a row".into(),
                ));
            }
        }
        if let Some(down) = &self.down
            && down.field == self.across.field
        {
            return Err(SweepError::Spec(format!(
                "`{}` is varied twice; vary two different fields",
                down.field
            )));
        }
        Ok(())
    }

    /// The spec's limits and every varied field and value against `scene`: what a stored
    /// spec must pass before it renders.
    pub fn check_against(&self, scene: &Scene) -> Result<(), SweepError> {
        self.check()?;
        self.across.check(scene)?;
        if let Some(down) = &self.down {
            down.check(scene)?;
        }
        Ok(())
    }

    /// Every cell's scene, row by row.
    pub fn cells(&self, scene: &Scene) -> Result<Vec<Cell>, SweepError> {
        self.check()?;
        let json = SceneJson::of(scene);
        let down: Vec<Option<&String>> = match &self.down {
            Some(d) => d.values.iter().map(Some).collect(),
            None => vec![None],
        };
        let mut cells = Vec::new();
        for (row, down_value) in down.iter().enumerate() {
            for (column, across_value) in self.across.values.iter().enumerate() {
                let mut edits = vec![(self.across.field.as_str(), across_value.as_str())];
                if let (Some(d), Some(v)) = (&self.down, down_value) {
                    edits.push((d.field.as_str(), v.as_str()));
                }
                // One field wrapped: the values flow into rows.
                let (column, row) = match (self.wrap, &self.down) {
                    (Some(_), None) => {
                        let columns = self.columns() as usize;
                        (column % columns, column / columns)
                    }
                    _ => (column, row),
                };
                cells.push(Cell {
                    column: column as u32,
                    row: row as u32,
                    scene: scene_with(&json, &edits)?,
                    label: edits.iter().map(|(f, v)| caption(f, v)).collect(),
                });
            }
        }
        Ok(cells)
    }

    /// The capture settings each cell renders with.
    pub fn cell_settings(&self) -> CaptureSettings {
        CaptureSettings {
            width: self.cell[0],
            height: self.cell[1],
            supersample: 1,
            msaa: self.msaa,
            transparent: false,
            tile: capture::DEFAULT_TILE,
        }
    }

    /// The varied fields, for the title: "light.exponent across × shading down".
    pub(super) fn describe(&self) -> String {
        match &self.down {
            Some(d) => format!("{} across × {} down", self.across.field, d.field),
            None => format!("{} across", self.across.field),
        }
    }
}

/// A cell's caption for one field: `field value`; a preset by its name alone (`preset gold`),
/// the object it is on being in the title.
pub(super) fn caption(field: &str, value: &str) -> String {
    if field.ends_with(".material.preset") {
        format!("preset {value}")
    } else {
        format!("{field} {value}")
    }
}

/// The scene `json` with each (field, typed value) set, through the scene file's parser and
/// checks; an error says the value as it was typed.
fn scene_with(json: &SceneJson, typed: &[(&str, &str)]) -> Result<Scene, SweepError> {
    let mut edits = Vec::with_capacity(typed.len());
    for (field, text) in typed {
        let error = |message: String| EditError::Value {
            field: field.to_string(),
            value: text.to_string(),
            message,
        };
        let current = json
            .current(field)
            .ok_or_else(|| error("no such field".into()))?;
        // A field with no value now (a preset: its name; a roughness from n: a number) takes
        // the text as its kind says.
        let value = value_like(current, text).map_err(|e| error(e.to_string()))?;
        edits.push(Edit {
            field: field.to_string(),
            value,
        });
    }
    json.scene_with(&edits).map_err(|e| match e {
        // Said with the value as it was typed (`0.50`, not 0.5).
        EditError::Value { field, message, .. } => {
            let text = typed
                .iter()
                .find(|(f, _)| *f == field)
                .map_or("", |(_, t)| *t);
            EditError::Value {
                field,
                value: text.to_string(),
                message,
            }
            .into()
        }
        other => other.into(),
    })
}

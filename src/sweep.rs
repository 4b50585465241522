//! Sweeps: a grid of renders that vary one field of the scene along a row, or two (across ×
//! down), laid out as one labelled contact sheet that carries its spec and its scene.
//!
//! Each cell is the scene with one or two [`Edit`]s (the fields they name are
//! [`crate::scene::edit`]'s; one of `light` or `camera` may drop its prefix: `exponent`).
//! Values are typed as text and parsed against the field's current value, then the scene is
//! read back through its own parser and validation, so a value is accepted exactly when a
//! scene file with it would be.

use std::path::Path;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::mpsc;

use image::{Rgba, RgbaImage};
use serde::{Deserialize, Serialize};
use serde_json::Value;

use crate::capture::{self, CaptureError, CaptureSettings, Control};
use crate::limits::{MAX_IN_MEMORY_PIXELS, MAX_PICTURE_SIDE};
use crate::render::{GpuCache, Renderer};
use crate::scene::Scene;
use crate::scene::edit::{Edit, EditError, SceneJson, value_like};
use crate::text;

/// The most values one field may take in a sweep.
pub const MAX_VALUES: usize = 64;
/// Cell sides, in pixels.
pub const MIN_CELL: u32 = 16;
pub const MAX_CELL: u32 = 4096;

const PAPER: [u8; 4] = [24, 24, 27, 255];
const INK: [u8; 3] = [230, 230, 230];
const FAINT_INK: [u8; 3] = [160, 160, 168];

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
    /// How the title's first line (what varies, the cells, MSAA) is laid out; sheets made
    /// before it was stored kept it on one line, cut at a narrow sheet's edge.
    #[serde(default = "TitleLayout::before_it_was_stored")]
    pub title: TitleLayout,
}

/// How a sheet's title lays out what varies.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum TitleLayout {
    /// Wrapped between its parts to the sheet's width.
    #[default]
    Wrapped,
    /// One line, however narrow the sheet.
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
    fn describe(&self) -> String {
        match &self.down {
            Some(d) => format!("{} across × {} down", self.across.field, d.field),
            None => format!("{} across", self.across.field),
        }
    }
}

/// The sheet's geometry, in pixels: a title, then rows of cells, each with its caption below.
#[derive(Clone, Debug, PartialEq)]
pub struct Layout {
    pub columns: u32,
    pub rows: u32,
    pub cell: [u32; 2],
    /// Text size of the title and of the captions.
    pub title_px: f32,
    pub caption_px: f32,
    pub margin: u32,
    pub gap: u32,
    pub title_lines: Vec<String>,
    pub title_height: u32,
    pub caption_height: u32,
    pub width: u32,
    pub height: u32,
}

impl Layout {
    pub fn new(font: &text::Font, spec: &SweepSpec, scene: &Scene, captions: &[Cell]) -> Layout {
        let [cw, ch] = spec.cell;
        let (columns, rows) = (spec.columns(), spec.rows());
        // Text scales with the cells; captions shrink further if their longest line is wider
        // than a cell.
        let title_px = (ch as f32 / 12.0).clamp(12.0, 48.0).round();
        let margin = title_px as u32;
        let gap = (title_px / 2.0) as u32;
        let widest = captions
            .iter()
            .flat_map(|c| c.label.iter())
            .map(|l| font.width(l, title_px))
            .fold(0.0, f32::max);
        let caption_px = if widest > (cw - 4) as f32 {
            (title_px * (cw - 4) as f32 / widest).floor().max(6.0)
        } else {
            title_px
        };
        let lines = if spec.down.is_some() { 2 } else { 1 };
        let caption_height = (lines as f32 * font.line_height(caption_px)).ceil() as u32 + gap / 2;
        let width = 2 * margin + columns * cw + (columns - 1) * gap;
        let title_lines = title(font, spec, scene, title_px, (width - 2 * margin) as f32);
        let title_height =
            (title_lines.len() as f32 * font.line_height(title_px)).ceil() as u32 + gap;
        let height = 2 * margin + title_height + rows * (ch + caption_height) + (rows - 1) * gap;
        Layout {
            columns,
            rows,
            cell: spec.cell,
            title_px,
            caption_px,
            margin,
            gap,
            title_lines,
            title_height,
            caption_height,
            width,
            height,
        }
    }

    /// The top-left pixel of a cell's image.
    pub fn cell_origin(&self, column: u32, row: u32) -> (u32, u32) {
        (
            self.margin + column * (self.cell[0] + self.gap),
            self.margin + self.title_height + row * (self.cell[1] + self.caption_height + self.gap),
        )
    }

    fn check(&self) -> Result<(), SweepError> {
        let pixels = self.width as u64 * self.height as u64;
        if self.width > MAX_PICTURE_SIDE
            || self.height > MAX_PICTURE_SIDE
            || pixels > MAX_IN_MEMORY_PIXELS
        {
            return Err(SweepError::Spec(format!(
                "a {}x{} sheet is too large (at most {} pixels a side and {} megapixels): use fewer values or smaller cells",
                self.width,
                self.height,
                MAX_PICTURE_SIDE,
                MAX_IN_MEMORY_PIXELS >> 20
            )));
        }
        Ok(())
    }
}

/// The title: what varies, then every lighting setting that stays fixed, wrapped to `width`.
fn title(font: &text::Font, spec: &SweepSpec, scene: &Scene, px: f32, width: f32) -> Vec<String> {
    let json = SceneJson::of(scene);
    let varied: Vec<&str> = std::iter::once(spec.across.field.as_str())
        .chain(spec.down.as_ref().map(|d| d.field.as_str()))
        .collect();
    // What varies and how: one line where it fits, else wrapped between its parts (a sheet of
    // two narrow cells is narrower than the line).
    let head = [
        format!("lightbench sweep: {}", spec.describe()),
        format!("cells {}x{}", spec.cell[0], spec.cell[1]),
        format!("MSAA {}", spec.msaa),
    ];
    let mut items: Vec<String> = Vec::new();
    let mut line = String::new();
    for part in head {
        let candidate = if line.is_empty() {
            part.clone()
        } else {
            format!("{line}, {part}")
        };
        let wraps = spec.title == TitleLayout::Wrapped;
        if wraps && font.width(&candidate, px) > width && !line.is_empty() {
            items.push(format!("{line},"));
            line = format!("       {part}");
        } else {
            line = candidate;
        }
    }
    items.push(line);
    let fixed = [
        "shading",
        "color_space",
        "normals",
        "light.ambient",
        "light.diffuse",
        "light.specular",
        "light.exponent",
        "light.position",
        "light.attenuation",
    ];
    // What the old single light's names cannot say: several lights, several shininesses.
    let shininesses: Vec<&Value> = json.each_object("material.shininess");
    // A varied material (a preset) varies the shininess too.
    let varies_material = varied.iter().any(|f| f.contains(".material."));
    let one_shininess = !varies_material && shininesses.windows(2).all(|w| w[0] == w[1]);
    let mut fixed_items: Vec<String> = Vec::new();
    for field in fixed.iter().filter(|f| !varied.contains(f)) {
        if *field == "light.exponent" && !one_shininess {
            continue;
        }
        let Some(value) = json.current(field) else {
            continue;
        };
        fixed_items.push(format!("{field} {}", show(value)));
    }
    if scene.lights.len() != 1 {
        let on = scene.lights.iter().filter(|l| l.on).count();
        fixed_items.push(format!("lights {} ({on} on)", scene.lights.len()));
    }
    let mut line = String::from("fixed:");
    for item in fixed_items {
        let candidate = format!("{line}  {item}");
        if font.width(&candidate, px) > width && line != "fixed:" {
            items.push(line);
            line = format!("       {item}");
        } else {
            line = candidate;
        }
    }
    items.push(line);
    items
}

/// A cell's caption for one field: `field value`; a preset by its name alone (`preset gold`),
/// the object it is on being in the title.
fn caption(field: &str, value: &str) -> String {
    if field.ends_with(".material.preset") {
        format!("preset {value}")
    } else {
        format!("{field} {value}")
    }
}

/// A JSON value as a label shows it: `#646464`, `20`, `10, 0, 10`.
fn show(value: &Value) -> String {
    match value {
        Value::String(s) => s.clone(),
        Value::Array(items) => items.iter().map(show).collect::<Vec<_>>().join(", "),
        // 10.0 reads as 10, 0.25 as itself.
        Value::Number(n) => match n.as_f64() {
            Some(x) if x.fract() == 0.0 && x.abs() < 1e15 => format!("{}", x as i64),
            _ => n.to_string(),
        },
        other => other.to_string(),
    }
}

/// Cells rendered at once unless asked otherwise: the CPU count, at most 4 (each worker is a
/// view of its own on the shared cache).
pub fn default_jobs() -> usize {
    std::thread::available_parallelism().map_or(1, |n| n.get().min(4))
}

/// What rendering a sweep measured.
#[derive(Clone, Copy, Debug, Default)]
pub struct SweepTimes {
    /// Seconds spent in cells, summed over the workers.
    pub cells: f64,
    pub workers: usize,
}

/// Renders every cell (on `jobs` worker threads, each a view on the shared `cache`) and
/// composes the sheet. `control` sees the share of cells done and may cancel.
pub fn render_sheet(
    cache: &std::sync::Arc<GpuCache>,
    scene: &Scene,
    base_dir: &Path,
    spec: &SweepSpec,
    jobs: usize,
    control: &mut Control<'_>,
) -> Result<(RgbaImage, SweepTimes), SweepError> {
    let cells = spec.cells(scene)?;
    let font = text::Font::default();
    let layout = Layout::new(&font, spec, scene, &cells);
    layout.check()?;
    let settings = spec.cell_settings();
    settings.check()?;
    let mut sheet = blank_sheet(&font, &layout, &cells);

    let workers = jobs.clamp(1, cells.len());
    let next = AtomicUsize::new(0);
    let stop = AtomicBool::new(false);
    let (sender, receiver) = mpsc::channel();
    let mut times = SweepTimes {
        cells: 0.0,
        workers,
    };
    let outcome = std::thread::scope(|scope| {
        for _ in 0..workers {
            let sender = sender.clone();
            let (cells, next, stop, settings) = (&cells, &next, &stop, &settings);
            scope.spawn(move || {
                let mut renderer = Renderer::on(cache);
                loop {
                    let index = next.fetch_add(1, Ordering::Relaxed);
                    if index >= cells.len() || stop.load(Ordering::Relaxed) {
                        return;
                    }
                    let started = std::time::Instant::now();
                    let image = capture::capture_image(
                        &mut renderer,
                        &cells[index].scene,
                        base_dir,
                        settings,
                    );
                    let seconds = started.elapsed().as_secs_f64();
                    if sender.send((index, image, seconds)).is_err() {
                        return;
                    }
                }
            });
        }
        drop(sender);
        let mut done = 0;
        for (index, image, seconds) in receiver.iter() {
            let image = match image {
                Ok(image) => image,
                Err(e) => {
                    stop.store(true, Ordering::Relaxed);
                    return Err(SweepError::from(e));
                }
            };
            let cell = &cells[index];
            let (x, y) = layout.cell_origin(cell.column, cell.row);
            image::imageops::replace(&mut sheet, &image, x as i64, y as i64);
            times.cells += seconds;
            done += 1;
            (control.progress)(done as f32 / cells.len() as f32);
            if control.cancel.load(Ordering::Relaxed) {
                stop.store(true, Ordering::Relaxed);
                return Err(SweepError::Capture(CaptureError::Cancelled));
            }
        }
        Ok(())
    });
    outcome?;
    Ok((sheet, times))
}

/// The sheet before its cells: paper, the title, the captions.
fn blank_sheet(font: &text::Font, layout: &Layout, cells: &[Cell]) -> RgbaImage {
    let mut sheet = RgbaImage::from_pixel(layout.width, layout.height, Rgba(PAPER));
    let line = font.line_height(layout.title_px);
    for (i, text) in layout.title_lines.iter().enumerate() {
        let ink = if i == 0 { INK } else { FAINT_INK };
        let y = layout.margin as f32 + i as f32 * line;
        font.draw(
            &mut sheet,
            layout.margin as f32,
            y,
            layout.title_px,
            text,
            ink,
        );
    }
    let caption_line = font.line_height(layout.caption_px);
    for cell in cells {
        let (x, y) = layout.cell_origin(cell.column, cell.row);
        let top = (y + layout.cell[1]) as f32 + layout.gap as f32 / 4.0;
        for (i, text) in cell.label.iter().enumerate() {
            let y = top + i as f32 * caption_line;
            font.draw(&mut sheet, x as f32, y, layout.caption_px, text, INK);
        }
    }
    sheet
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
        // A preset's value is its name, whatever the material holds now.
        let value = match current {
            Value::Null => Value::String(text.to_string()),
            current => value_like(current, text).map_err(error)?,
        };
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

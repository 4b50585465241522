//! The contact sheet: its layout (a title, then rows of cells with their captions), the text
//! on it, and the paper before the cells are drawn on.

use image::{Rgba, RgbaImage};
use serde_json::Value;

use super::spec::{Cell, SweepError, SweepSpec, TitleLayout};
use crate::limits::{MAX_IN_MEMORY_PIXELS, MAX_PICTURE_SIDE};
use crate::scene::Scene;
use crate::scene::edit::SceneJson;
use crate::text;

const PAPER: [u8; 4] = [24, 24, 27, 255];
const INK: [u8; 3] = [230, 230, 230];
const FAINT_INK: [u8; 3] = [160, 160, 168];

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

    pub(super) fn check(&self) -> Result<(), SweepError> {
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
        let wraps = spec.title != TitleLayout::OneLine;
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
    let rounded = spec.title == TitleLayout::Rounded;
    // A first light that is off lights nothing: its values say nothing of the cells.
    let light_off = rounded && scene.lights.first().is_some_and(|l| !l.on);
    let mut fixed_items: Vec<String> = Vec::new();
    for field in fixed.iter().filter(|f| !varied.contains(f)) {
        if *field == "light.exponent" && !one_shininess {
            continue;
        }
        let of_the_light = field.starts_with("light.") && *field != "light.exponent";
        if light_off && of_the_light {
            if !fixed_items.iter().any(|i| i == "light 1 off") {
                fixed_items.push("light 1 off".into());
            }
            continue;
        }
        let Some(value) = json.current(field) else {
            continue;
        };
        let shown = match (rounded, *field) {
            (false, _) => show(value),
            (true, "light.attenuation") => rounded_show(value, 3),
            (true, _) => rounded_show(value, 2),
        };
        fixed_items.push(format!("{field} {shown}"));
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

/// A JSON value as the panels show it: numbers to `decimals` places, trailing zeros dropped
/// (`-0.62, 2.15, 4`), text as it is.
fn rounded_show(value: &Value, decimals: usize) -> String {
    match value {
        Value::Array(items) => items
            .iter()
            .map(|v| rounded_show(v, decimals))
            .collect::<Vec<_>>()
            .join(", "),
        Value::Number(n) => match n.as_f64() {
            Some(x) => {
                let text = format!("{x:.decimals$}");
                let text = if text.contains('.') {
                    text.trim_end_matches('0').trim_end_matches('.')
                } else {
                    &text
                };
                // -0 reads as 0.
                if text == "-0" {
                    "0".into()
                } else {
                    text.to_string()
                }
            }
            None => n.to_string(),
        },
        other => show(other),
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

/// The sheet before its cells: paper, the title, the captions.
pub(super) fn blank_sheet(font: &text::Font, layout: &Layout, cells: &[Cell]) -> RgbaImage {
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

//! Sweeps: a grid of renders that vary one field of the scene along a row, or two (across ×
//! down), laid out as one labelled contact sheet that carries its spec and its scene.
//!
//! Each cell is the scene with one or two [`Edit`](crate::scene::edit::Edit)s (the fields they name are
//! [`crate::scene::edit`]'s; one of `light` or `camera` may drop its prefix: `exponent`).
//! Values are typed as text and parsed against the field's current value, then the scene is
//! read back through its own parser and validation, so a value is accepted exactly when a
//! scene file with it would be.
//!
//! `spec.rs` says what varies and makes each cell's scene; `sheet.rs` lays the sheet out;
//! here the cells are rendered, on several views of one GPU cache, and put on it.

mod sheet;
mod spec;

use std::path::Path;
use std::sync::atomic::Ordering;

use image::RgbaImage;

use crate::capture::{self, CaptureError, Control};
use crate::render::{GpuCache, Renderer};
use crate::scene::Scene;
use crate::text;

pub use sheet::Layout;
use sheet::blank_sheet;
pub use spec::{
    Cell, MAX_CELL, MAX_CELLS, MAX_VALUES, MIN_CELL, SweepError, SweepSpec, TitleLayout, Vary,
};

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
/// composes the sheet. `control` sees the share of cells done and may cancel. The web page,
/// with one thread, renders the cells itself, a step each.
pub async fn render_sheet(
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
    // Made whole in memory: checked against what the process may take here, when it is made
    // (not in the spec's check, which the sweep dialog runs every frame).
    crate::limits::check_in_memory(
        layout.width,
        layout.height,
        crate::limits::COMPOSED_BYTES_PER_PIXEL,
        "sheet",
        "use fewer values or smaller cells",
    )
    .map_err(|e| SweepError::Spec(e.to_string()))?;
    let settings = spec.cell_settings();
    settings.check()?;
    let mut sheet = blank_sheet(&font, &layout, &cells);

    let mut times = SweepTimes {
        cells: 0.0,
        workers: 1,
    };
    let mut done = 0;
    // Each cell rendered placed in the sheet; an error or a cancel stops the sheet.
    let mut place = |index: usize,
                     image: Result<RgbaImage, CaptureError>,
                     seconds: f64,
                     control: &mut Control<'_>| {
        let image = image?;
        let cell = &cells[index];
        let (x, y) = layout.cell_origin(cell.column, cell.row);
        image::imageops::replace(&mut sheet, &image, x as i64, y as i64);
        times.cells += seconds;
        done += 1;
        (control.progress)(done as f32 / cells.len() as f32);
        if control.cancel.load(Ordering::Relaxed) {
            return Err(SweepError::Capture(CaptureError::Cancelled));
        }
        Ok::<(), SweepError>(())
    };
    #[cfg(not(target_arch = "wasm32"))]
    {
        use std::sync::atomic::{AtomicBool, AtomicUsize};
        use std::sync::mpsc;
        let workers = jobs.clamp(1, cells.len());
        let next = AtomicUsize::new(0);
        let stop = AtomicBool::new(false);
        let (sender, receiver) = mpsc::channel();
        let work = |sender: mpsc::Sender<_>| {
            let mut renderer = Renderer::on(cache);
            loop {
                let index = next.fetch_add(1, Ordering::Relaxed);
                if index >= cells.len() || stop.load(Ordering::Relaxed) {
                    return;
                }
                let started = web_time::Instant::now();
                let image =
                    capture::capture_image(&mut renderer, &cells[index].scene, base_dir, &settings);
                let seconds = started.elapsed().as_secs_f64();
                if sender.send((index, image, seconds)).is_err() {
                    return;
                }
            }
        };
        std::thread::scope(|scope| {
            for _ in 0..workers {
                let (sender, work) = (sender.clone(), &work);
                scope.spawn(move || work(sender));
            }
            drop(sender);
            for (index, image, seconds) in receiver.iter() {
                if let Err(e) = place(index, image, seconds, control) {
                    stop.store(true, Ordering::Relaxed);
                    return Err(e);
                }
            }
            Ok(())
        })?;
        times.workers = workers;
    }
    #[cfg(target_arch = "wasm32")]
    {
        let _ = jobs;
        let mut renderer = Renderer::on(cache);
        for (index, cell) in cells.iter().enumerate() {
            let started = web_time::Instant::now();
            let image =
                capture::capture_quietly(&mut renderer, &cell.scene, base_dir, &settings).await;
            place(index, image, started.elapsed().as_secs_f64(), control)?;
            control.breathe().await;
        }
    }
    Ok((sheet, times))
}

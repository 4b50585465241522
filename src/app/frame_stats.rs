//! `lightbench --stats`: once a second while frames are drawn, the frame rate and the median of
//! each frame's stages. Frames per second come first on the line, as scripts read them.

use std::sync::{Arc, Mutex};
use web_time::Instant;

/// What the viewport's callbacks measure, shared with the window.
#[derive(Clone, Default)]
pub struct ViewportTimes {
    /// GPU seconds of the last viewport render timed (timestamp queries), if the device can.
    pub render: Arc<Mutex<Option<f64>>>,
    /// Wall seconds of the callbacks' prepare since the window last read it.
    pub prepare: Arc<Mutex<f64>>,
}

impl ViewportTimes {
    /// The last render's GPU time, once (None when none was measured since).
    pub fn take_render(&self) -> Option<f64> {
        self.render.lock().unwrap_or_else(|p| p.into_inner()).take()
    }

    fn take_prepare(&self) -> f64 {
        std::mem::take(&mut *self.prepare.lock().unwrap_or_else(|p| p.into_inner()))
    }
}

/// One second's frames.
pub struct FrameStats {
    /// When the window was asked for, until the first frame is said.
    launched: Option<Instant>,
    /// Whether the first frame drawn after the first change (a slider, a drag) is yet to say.
    first_change: bool,
    /// That frame was the last: the next says its time.
    first_change_next: bool,
    since: Instant,
    /// When the last frame started.
    last_start: Option<Instant>,
    /// Per frame, in seconds: building the UI, the viewport's prepare, its render on the GPU
    /// (when timed), and the whole frame (start to start).
    ui: Vec<f64>,
    prepare: Vec<f64>,
    render: Vec<f64>,
    frame: Vec<f64>,
    /// The rest of each frame: egui's painting, the GPU's work, presenting.
    present: Vec<f64>,
    last_ui: f64,
}

impl Default for FrameStats {
    fn default() -> FrameStats {
        FrameStats {
            launched: None,
            first_change: true,
            first_change_next: false,
            since: Instant::now(),
            last_start: None,
            ui: Vec::new(),
            prepare: Vec::new(),
            render: Vec::new(),
            frame: Vec::new(),
            present: Vec::new(),
            last_ui: 0.0,
        }
    }
}

fn median_ms(values: &mut [f64]) -> Option<f64> {
    values.sort_by(f64::total_cmp);
    (!values.is_empty()).then(|| values[values.len() / 2] * 1000.0)
}

impl FrameStats {
    /// Counting from `launched`, when the window was asked for.
    pub fn new(launched: Instant) -> FrameStats {
        FrameStats {
            launched: Some(launched),
            ..FrameStats::default()
        }
    }

    /// Lines said once: the time from launch to the first frame, and how long the first frame
    /// drawing a change (a slider, a drag) took (eframe's time for it, without the wait for
    /// the display: `last_frame_seconds`, told the frame after). `changed`: this frame draws
    /// a change.
    pub fn firsts(&mut self, changed: bool, last_frame_seconds: Option<f32>) -> Option<String> {
        if let Some(launched) = self.launched.take() {
            return Some(format!(
                "first frame {:.0} ms after start",
                launched.elapsed().as_secs_f64() * 1000.0
            ));
        }
        if self.first_change_next {
            self.first_change_next = false;
            return last_frame_seconds.map(|s| {
                format!(
                    "first frame drawing a change took {:.0} ms",
                    s as f64 * 1000.0
                )
            });
        }
        if changed && self.first_change {
            self.first_change = false;
            self.first_change_next = true;
        }
        None
    }

    /// A frame starts: the previous frame's prepare is measured now.
    pub fn start(&mut self, times: &ViewportTimes) -> Instant {
        let now = Instant::now();
        let prepare = times.take_prepare();
        if let Some(last) = self.last_start {
            let frame = (now - last).as_secs_f64();
            self.frame.push(frame);
            self.present.push((frame - self.last_ui - prepare).max(0.0));
        }
        self.last_start = Some(now);
        self.prepare.push(prepare);
        now
    }

    /// The frame's UI was built, from `started`; `render` is a GPU time measured this frame.
    /// Once a second, the line for the second gone by (the quality in use last).
    pub fn end(&mut self, started: Instant, render: Option<f64>, quality: &str) -> Option<String> {
        self.last_ui = started.elapsed().as_secs_f64();
        self.ui.push(self.last_ui);
        self.render.extend(render);
        let elapsed = self.since.elapsed().as_secs_f64();
        if elapsed < 1.0 {
            return None;
        }
        let rate = self.ui.len() as f64 / elapsed;
        let ms = |v: Option<f64>| v.map_or("-".to_string(), |v| format!("{v:.1} ms"));
        let line = format!(
            "{rate:.1} frames/s  frame {}  ui {}  prepare {}  render {}  paint and present {}  quality {quality}",
            ms(median_ms(&mut self.frame)),
            ms(median_ms(&mut self.ui)),
            ms(median_ms(&mut self.prepare)),
            match median_ms(&mut self.render) {
                Some(v) => format!("{v:.1} ms (GPU)"),
                None => "- (no GPU timestamps)".into(),
            },
            ms(median_ms(&mut self.present)),
        );
        *self = FrameStats {
            last_start: self.last_start,
            last_ui: self.last_ui,
            first_change: self.first_change,
            first_change_next: self.first_change_next,
            ..FrameStats::default()
        };
        Some(line)
    }
}

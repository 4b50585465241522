//! Adaptive viewport quality: while the scene or the camera keeps changing (a drag, a slider, a
//! typed value), the viewport is drawn at a cheaper setting, chosen from how long the last
//! frames took; once nothing has changed for [`SETTLE`], it is drawn at full quality, exactly
//! the image `lightbench render` makes. Captures never use this: they are always full quality.

use std::collections::VecDeque;
use std::time::Duration;

use serde::{Deserialize, Serialize};

/// The viewport's quality setting, as the Shading panel names it.
#[derive(
    Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize, strum::VariantArray,
)]
#[serde(rename_all = "snake_case")]
pub enum ViewportQuality {
    /// Cheaper while something moves, full once it is still.
    #[default]
    Adaptive,
    /// Full quality every frame.
    AlwaysFull,
}

impl ViewportQuality {
    pub fn label(self) -> &'static str {
        match self {
            ViewportQuality::Adaptive => "adaptive",
            ViewportQuality::AlwaysFull => "always full",
        }
    }
}

/// How a frame draws the viewport: the share of its pixels along each side, and whether the
/// viewport's MSAA is used or 1 sample.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Level {
    pub scale: f32,
    pub reduce_msaa: bool,
}

/// From full quality to the cheapest: MSAA 1 first, then fewer pixels, down to a third of a
/// side (on a CPU rasteriser half a side still takes 12 ms a frame of the course's scene).
pub const LEVELS: [Level; 5] = [
    Level {
        scale: 1.0,
        reduce_msaa: false,
    },
    Level {
        scale: 1.0,
        reduce_msaa: true,
    },
    Level {
        scale: 0.75,
        reduce_msaa: true,
    },
    Level {
        scale: 0.5,
        reduce_msaa: true,
    },
    Level {
        scale: 0.35,
        reduce_msaa: true,
    },
];

impl Level {
    pub const FULL: Level = LEVELS[0];

    /// "full", "MSAA 1", "MSAA 1, 3/4 size", for the frame-time overlay and `--stats`.
    pub fn label(self) -> String {
        match (self.reduce_msaa, self.scale) {
            (false, s) if s >= 1.0 => "full".into(),
            (true, s) if s >= 1.0 => "MSAA 1".into(),
            (_, s) => format!("MSAA 1, {}% size", (s * 100.0).round()),
        }
    }

    /// A pane of `size` physical pixels at this level.
    pub fn size(self, size: [u32; 2]) -> [u32; 2] {
        size.map(|s| ((s as f32 * self.scale).round() as u32).max(1))
    }
}

/// How long the scene must stay unchanged before the full-quality frame.
pub const SETTLE: Duration = Duration::from_millis(150);

/// While moving, a viewport render (GPU time) longer than this makes the next ones cheaper;
/// shorter than [`FAST_RENDER`], dearer.
const SLOW_RENDER: f64 = 0.008;
const FAST_RENDER: f64 = 0.003;
/// Without GPU timestamps, the time between frames decides: slower than this, cheaper;
/// faster than [`FAST_FRAME`], dearer.
const SLOW_FRAME: f64 = 1.0 / 24.0;
const FAST_FRAME: f64 = 1.0 / 50.0;

/// Chooses each frame's level from the setting, when the scene last changed, and how long the
/// last frames took.
#[derive(Debug)]
pub struct Governor {
    pub setting: ViewportQuality,
    /// The level used while moving, at least MSAA 1: kept from one movement to the next (the
    /// machine does not get faster between two drags).
    moving_level: usize,
    /// When (egui's clock, seconds) the drawn scenes last changed.
    last_change: Option<f64>,
    /// What was drawn last frame, to see a change.
    last_scenes: Vec<crate::scene::Scene>,
    /// The last frames' costs while moving: GPU seconds of the render, or seconds between
    /// frames without GPU timestamps.
    costs: VecDeque<f64>,
    /// When the last frame was drawn while moving: the time from it to this frame is a cost.
    last_frame: Option<f64>,
    /// The level of the last frame.
    pub in_use: Level,
    /// Whether the last frame drew scenes that differ from the frame before.
    pub changed: bool,
}

impl Default for Governor {
    fn default() -> Governor {
        Governor {
            setting: ViewportQuality::default(),
            moving_level: 1,
            last_change: None,
            last_scenes: Vec::new(),
            costs: VecDeque::new(),
            last_frame: None,
            in_use: Level::FULL,
            changed: false,
        }
    }
}

impl Governor {
    /// The level for a frame at `now` (egui's clock, seconds) drawing `scenes`, given the GPU
    /// time of the last viewport render measured (if the device has timestamps), and how long
    /// until the full-quality frame is due (None when this frame is full quality).
    pub fn frame(
        &mut self,
        now: f64,
        scenes: &[crate::scene::Scene],
        render_seconds: Option<f64>,
    ) -> (Level, Option<Duration>) {
        self.changed = scenes != self.last_scenes.as_slice();
        if self.changed {
            // The first frame is not a movement: it draws in full at once.
            if !self.last_scenes.is_empty() {
                self.last_change = Some(now);
            } else {
                self.changed = false;
            }
            self.last_scenes = scenes.to_vec();
        }
        let since_change = self.last_change.map_or(f64::INFINITY, |t| now - t);
        let moving = since_change < SETTLE.as_secs_f64();
        let adaptive = self.setting == ViewportQuality::Adaptive;
        if moving && adaptive {
            let (cost, slow, fast) = match (render_seconds, self.last_frame) {
                (Some(gpu), _) => (Some(gpu), SLOW_RENDER, FAST_RENDER),
                (None, Some(last)) => (Some(now - last), SLOW_FRAME, FAST_FRAME),
                (None, None) => (None, 0.0, 0.0),
            };
            if let Some(cost) = cost {
                self.costs.push_back(cost);
                if self.costs.len() > 3 {
                    self.costs.pop_front();
                }
            }
            if self.costs.len() == 3 {
                let mut sorted: Vec<f64> = self.costs.iter().copied().collect();
                sorted.sort_by(f64::total_cmp);
                let median = sorted[1];
                if median > slow && self.moving_level + 1 < LEVELS.len() {
                    self.moving_level += 1;
                    self.costs.clear();
                } else if median < fast && self.moving_level > 1 {
                    self.moving_level -= 1;
                    self.costs.clear();
                }
            }
        } else {
            self.costs.clear();
        }
        // An idle pause before a movement is not a frame's cost.
        self.last_frame = (moving && adaptive).then_some(now);
        self.in_use = if moving && adaptive {
            LEVELS[self.moving_level]
        } else {
            Level::FULL
        };
        let settle = SETTLE.saturating_sub(Duration::from_secs_f64(since_change.min(1.0)));
        (self.in_use, (self.in_use != Level::FULL).then_some(settle))
    }
}

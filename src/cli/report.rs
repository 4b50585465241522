//! What a command prints while it works: the time of each stage (`--stats`) and a progress
//! bar on a terminal.

use std::time::Duration;
use web_time::Instant;

/// Times each stage of a render for `--stats`.
pub(super) struct Stages(pub(super) Vec<(&'static str, Duration)>, Instant);

impl Stages {
    pub(super) fn new() -> Stages {
        Stages(Vec::new(), Instant::now())
    }
    pub(super) fn done(&mut self, stage: &'static str) {
        let now = Instant::now();
        self.0.push((stage, now - self.1));
        self.1 = now;
    }
    /// Printed to stdout; a closed pipe (`| head`) is not an error worth a word.
    pub(super) fn print(&self, heading: &str) {
        use std::io::Write;
        let mut out = std::io::stdout().lock();
        let _ = writeln!(out, "{heading}");
        for (stage, time) in &self.0 {
            let _ = writeln!(out, "{stage:<9}{:>10.1} ms", time.as_secs_f64() * 1e3);
        }
        let total: Duration = self.0.iter().map(|(_, t)| *t).sum();
        let _ = writeln!(out, "{:<9}{:>10.1} ms", "total", total.as_secs_f64() * 1e3);
    }
}

/// A progress bar on a terminal for work that has taken longer than [`PROGRESS_AFTER`];
/// silent when stderr is not a terminal.
pub(super) struct Progress {
    started: web_time::Instant,
    shown: bool,
    enabled: bool,
}

/// How long work runs before its progress is shown.
const PROGRESS_AFTER: Duration = Duration::from_secs(1);

impl Progress {
    /// From now, on stderr where it is a terminal.
    pub(super) fn on_terminal() -> Progress {
        use std::io::IsTerminal;
        Progress {
            started: web_time::Instant::now(),
            shown: false,
            enabled: std::io::stderr().is_terminal(),
        }
    }

    pub(super) fn show(&mut self, share: f32) {
        if self.enabled && (self.shown || self.started.elapsed() >= PROGRESS_AFTER) {
            let filled = (share * 30.0).round() as usize;
            eprint!(
                "\rrendering [{}{}] {:3.0}%",
                "#".repeat(filled),
                " ".repeat(30 - filled),
                share * 100.0
            );
            self.shown = true;
        }
    }

    pub(super) fn clear(&mut self) {
        if self.shown {
            eprint!("\r{}\r", " ".repeat(50));
        }
    }
}

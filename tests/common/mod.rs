//! What several test binaries share: the binary as a user runs it, and the GPU adapter (a test
//! that finds none fails and says what it saw).
// Each test binary compiles its own copy and uses part of it.
#![allow(dead_code)]

use std::path::Path;
use std::process::{Command, Output};

use lightbench::render::Gpu;

/// `lightbench ARGS` run in `dir`.
pub fn lightbench(args: &[&str], dir: &Path) -> Output {
    Command::new(env!("CARGO_BIN_EXE_lightbench"))
        .args(args)
        .current_dir(dir)
        .output()
        .expect("the binary runs")
}

pub fn gpu() -> Gpu {
    Gpu::new().unwrap_or_else(|e| panic!("a GPU test needs an adapter: {e}"))
}

/// Asserts a failure: exit code 1, one line on stderr starting `error: ` and containing `words`.
pub fn assert_error(output: &Output, words: &[&str]) {
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert_eq!(output.status.code(), Some(1), "stderr: {stderr}");
    let lines: Vec<&str> = stderr.lines().collect();
    assert_eq!(lines.len(), 1, "one line of error, got: {stderr}");
    assert!(lines[0].starts_with("error: "), "{stderr}");
    for w in words {
        assert!(
            lines[0].contains(w),
            "the error should mention {w}: {stderr}"
        );
    }
    assert!(!stderr.contains("panicked"), "{stderr}");
}

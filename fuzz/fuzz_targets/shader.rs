//! Scene shaders: any text, checked as the shader lab and `--shaders` check a scene.wgsl (its
//! bounds, naga's parse and validation, then what lightbench binds, calls and sets, for every
//! constant value), gives what it can be drawn with or an error, never a panic or a stack
//! overflow; and what passes has the entry points lightbench calls.
#![no_main]

use libfuzzer_sys::fuzz_target;
use lightbench::render::interface::{FRAGMENT_ENTRY, VERTEX_ENTRY, check_scene};

fuzz_target!(|data: &[u8]| {
    let Ok(source) = std::str::from_utf8(data) else {
        return;
    };
    if let Ok(fitted) = check_scene("scene.wgsl", source) {
        assert!(source.contains(VERTEX_ENTRY) && source.contains(FRAGMENT_ENTRY));
        assert!(source.contains(fitted.per_vertex_entry));
    }
});

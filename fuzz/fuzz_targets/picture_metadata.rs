//! The picture reader: any bytes as a PNG or an EXR give metadata or an error, never a panic, and never
//! more memory than the metadata limit allows.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let _ = lightbench::picture::metadata_from(std::io::Cursor::new(data), "fuzz.png");
});

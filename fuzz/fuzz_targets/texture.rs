//! Texture decoding: any bytes give an RGBA image within the texture limits or an error, never
//! a panic.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    if let Ok(image) = lightbench::assets::decode(data) {
        let max = lightbench::limits::MAX_TEXTURE_SIDE;
        assert!(image.width() <= max && image.height() <= max);
    }
});

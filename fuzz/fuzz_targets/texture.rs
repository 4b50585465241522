//! Texture decoding: any bytes give an image within the texture limits or an error, never a
//! panic; read as a normal map and as a bump map, every texel is a finite vector.
#![no_main]

use libfuzzer_sys::fuzz_target;
use lightbench::relief::ReliefMap;
use lightbench::scene::{NormalY, ReliefKind};

fuzz_target!(|data: &[u8]| {
    if let Ok(image) = lightbench::assets::decode_image(data) {
        let max = lightbench::limits::MAX_TEXTURE_SIDE;
        assert!(image.width() <= max && image.height() <= max);
        // Relief maps above their own limit are refused before they are made.
        if image.width() <= 128 && image.height() <= 128 {
            for kind in [ReliefKind::Normal(NormalY::Up), ReliefKind::Bump] {
                let map = ReliefMap::new(&image, kind);
                assert_eq!(map.texels.len() as u64, image.width() as u64 * image.height() as u64);
                assert!(map.texels.iter().flatten().all(|c| c.to_f32().is_finite()));
            }
        }
    }
});

//! The scene parser and its validation: any bytes give a scene or an error, never a panic;
//! a scene that parses serialises and parses back equal.
#![no_main]

use libfuzzer_sys::fuzz_target;
use lightbench::scene::Scene;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    if let Ok(scene) = Scene::from_json(text) {
        let again = Scene::from_json(&scene.to_json()).expect("what lightbench writes, it reads");
        assert_eq!(again, scene);
    }
});

//! The sweep spec: `--vary FIELD=VALUES` as typed, and a spec as a sheet stores it, against the
//! course scene: a spec or an error, never a panic; a typed one that parses makes its cells.
#![no_main]

use libfuzzer_sys::fuzz_target;
use lightbench::scene::Scene;
use lightbench::sweep::{SweepSpec, Vary};

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let scene = Scene::default();
    if let Ok(vary) = Vary::parse(text, &scene) {
        let spec = SweepSpec {
            across: vary,
            down: None,
            cell: [16, 16],
            msaa: 1,
            wrap: None,
            title: Default::default(),
        };
        spec.check_against(&scene).expect("a parsed vary passes the stored checks");
        let cells = spec.cells(&scene).expect("a checked spec makes its cells");
        assert_eq!(cells.len(), spec.across.values.len());
    }
    if let Ok(spec) = serde_json::from_str::<SweepSpec>(text)
        && spec.check_against(&scene).is_ok()
    {
        let cells = spec.cells(&scene).expect("a checked spec makes its cells");
        assert_eq!(cells.len() as u32, spec.columns() * spec.rows());
    }
});

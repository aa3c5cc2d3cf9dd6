//! The quick variants of the study's scenes (tests/xiao2019.rs runs them end to end,
//! benches/barrier_impact.rs times the flexible one): the committed scenario files with 800
//! debris spheres thrown at 6 m/s from just upstream of the barrier, 0.4 s simulated, the
//! energy ledger added, no recording or plots.

use flexdem::scenario::Scene;
use std::path::Path;

/// Debris spheres in the quick variants.
pub const DEBRIS_COUNT: f64 = 800.0;
/// Their initial speed towards the barrier, m/s.
pub const DEBRIS_SPEED: f64 = 6.0;

/// The scenario file with the quick debris source, duration and no recording or plots.
pub fn quick_variant(file: &str) -> Scene {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios").join(file);
    let text = std::fs::read_to_string(&path).unwrap();
    let replace = |text: String, from: &str, to: &str| {
        assert!(text.contains(from), "{file} no longer contains {from:?}: update the quick variant");
        text.replace(from, to)
    };
    let text = replace(text, "duration: 5.0,", "duration: 0.4,");
    let text = replace(
        text,
        "material: \"debris\",\n            layout: RandomBox(radius_min: 0.1, radius_max: 0.1, count: 9740,\n                              min: (-7.3, -4.9, 6.25), max: (-2.3, 4.9, 9.75), seed: 2019),",
        &format!("material: \"debris\", velocity: ({DEBRIS_SPEED}, 0, 0),
            layout: RandomBox(radius_min: 0.1, radius_max: 0.1, count: {DEBRIS_COUNT},
                              min: (0.2, -4.5, 0.0), max: (1.6, 4.5, 2.0), seed: 1),"),
    );
    let text = replace(text, "        Plots(dir: \"plots\"),\n", "");
    let text = replace(text, "series: [\n", "series: [\n            Energy,\n");
    let text = text.lines().filter(|l| !l.trim_start().starts_with("Rrd(")).collect::<Vec<_>>().join("\n");
    let mut scene = Scene::from_str(file, &text, path.parent().unwrap()).unwrap_or_else(|e| panic!("{e}"));
    scene.out_dir = std::env::temp_dir().join(format!("flexdem-quick-{file}"));
    scene
}


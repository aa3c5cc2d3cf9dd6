//! The quick variants of the study's scenes (tests/xiao2019.rs runs them end to end,
//! benches/barrier_impact.rs times the flexible one, sweeps/ vary them): the committed
//! scenario files with 800 debris spheres sliding at 6 m/s down the slope's foot just
//! upstream of the barrier, 0.4 s simulated, the energy ledger added, no recording or plots.
//! They are shipped as scenarios/*_quick.ron, made from the full scenes here.

use flexdem::scenario::Scene;
use std::path::Path;

/// Debris spheres in the quick variants.
pub const DEBRIS_COUNT: f64 = 800.0;
/// Their initial speed down the slope, m/s.
pub const DEBRIS_SPEED: f64 = 6.0;

/// The quick variant of `scenarios/<file>`, as shipped in `scenarios/<stem>_quick.ron` (tests/
/// shipped.rs checks that the shipped file is [`quick_text`] of the full scene).
pub fn quick_variant(file: &str) -> Scene {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios").join(quick_file(file));
    let mut scene = Scene::load(&path).unwrap_or_else(|e| panic!("{e}"));
    scene.out_dir = std::env::temp_dir().join(format!("flexdem-quick-{file}"));
    scene
}

/// `xiao2019_rigid.ron` → `xiao2019_rigid_quick.ron`.
pub fn quick_file(file: &str) -> String {
    file.replace(".ron", "_quick.ron")
}

/// The scenario file with the quick debris source, duration and no recording, plots or
/// dumps, named `<name>_quick`.
pub fn quick_text(file: &str) -> String {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios").join(file);
    let text = std::fs::read_to_string(&path).unwrap();
    let replace = |text: String, from: &str, to: &str| {
        assert!(text.contains(from), "{file} no longer contains {from:?}: update the quick variant");
        text.replace(from, to)
    };
    let stem = file.trim_end_matches(".ron");
    let text = replace(text, &format!("    name: \"{stem}\","), &format!("    name: \"{stem}_quick\","));
    let text = replace(text, "duration: 5.0,", "duration: 0.4,");
    let text = replace(
        text,
        "layout: Lattice(radius: 0.1, origin: (-10.974063, -4.7, 9.340179), spacing: (0.2, 0.2, 0.2),\n                            count: (29, 48, 7), axes: ((0.766044, 0, -0.642788), (0, 1, 0))),",
        // A layer two spheres deep sliding down the slope's foot at DEBRIS_SPEED, its front
        // 0.4 m from the barrier.
        &format!("velocity: ({:.6}, 0, {:.6}),
            layout: Lattice(radius: 0.1, origin: (-1.390563, -3.9, 1.298667), spacing: (0.2, 0.2, 0.2),
                            count: (10, 40, 2), axes: ((0.766044, 0, -0.642788), (0, 1, 0))),",
            DEBRIS_SPEED * 0.766044, -DEBRIS_SPEED * 0.642788),
    );
    let text = replace(text, "        Plots(dir: \"plots\"),\n", "");
    let text = replace(text, "series: [\n", "series: [\n            Energy,\n");
    let dropped = ["Rrd(", "Particles(", "Bonds("];
    let body = text.lines().filter(|l| !dropped.iter().any(|d| l.trim_start().starts_with(d))).collect::<Vec<_>>().join("\n");
    format!(
        "// {stem}_quick: {file} with a quick debris source, for the test suite (tests/xiao2019.rs,
// tests/golden.rs), the barrier bench and the sweeps over it: 800 spheres (R = 0.1 m) in a
// layer two deep sliding at {DEBRIS_SPEED} m/s down the slope's foot, its front 0.4 m from the
// barrier; 0.4 s simulated; the energy ledger added; no recording, plots or dumps.
// Made from {file} by tests/common/xiao2019_quick.rs (quick_text); tests/shipped.rs fails
// when the two drift apart, and FLEXDEM_BLESS=1 cargo test --release --test shipped rewrites
// this file. Below, {file}'s own header, which describes the full scene.
//
{body}\n"
    )
}

//! The study's cable tension test (Fig. 4–5): with the bonds of its Table 3, and with the
//! bonds `calibrate` derives from its targets (docs/cable_tension.md has the arithmetic).

mod common;
use common::*;
use flexdem::bond::{BondState, BrokenBonds};
use flexdem::study::calibrate::{calibrate, run_tension_test, tension_test_scenario, CableTargets};
use flexdem::{Scene, Simulation};
use std::f64::consts::PI;
use std::path::Path;

#[test]
fn table3_cable_follows_its_series_stiffness_and_cannot_break_at_the_papers_force() {
    let mut scene = Scene::load(Path::new("scenarios/cable_tension.ron")).unwrap_or_else(|e| panic!("{e}"));
    scene.drop_outputs();
    let mut sim = Simulation::new(&scene).unwrap();
    let steps = (0.186 / scene.dt).round() as u64; // 0.186 m of elongation at 1 m/s
    sim.run_steps(steps, |_| {}).unwrap();
    let tension = sim.world.query::<&BondState>().iter(&sim.world).map(|s| -s.loads.f_n).fold(0.0, f64::max);
    // 23 cable bonds (S_n A) and 2 clamp bonds (5 S_n A) in series.
    let k = 8e10 * PI * 0.02f64.powi(2);
    let series = 1.0 / (23.0 / k + 2.0 / (5.0 * k));
    let expected = series * 0.186;
    println!("force at 0.186 m: {tension:.4e} N (series stiffness: {expected:.4e} N; the study: 9.106e5 N)");
    assert!(rel(tension, expected) < 0.01, "{tension} vs {expected}");
    assert!(sim.world.resource::<BrokenBonds>().0.is_empty(), "σ_c A = 377 MN: nothing breaks at 0.8 MN");
    assert!(rel(tension, 9.106e5) > 0.1, "the printed Table 3 does not give the study's force");
}

#[test]
fn calibrated_cable_breaks_at_the_target_force_and_strain() {
    let t = CableTargets { diameter: 0.02, youngs_modulus: 1.55e10, break_force: 910.6e3, poisson: 0.3, sphere_radius: 0.02, shear_ratio: 1.0 };
    let b = calibrate(&t);
    // Hand arithmetic: S_n = E (π d²/4) / (π r² 2r) = 1.55e10 × 6.25; σ_c = F_b / (π r²).
    assert!(rel(b.s_n, 9.6875e10) < 1e-12);
    assert!(rel(b.s_t, 9.6875e10 / 2.6) < 1e-12);
    assert!(rel(b.sigma_c, 910.6e3 / (PI * 4e-4)) < 1e-12);
    let r = run_tension_test(&tension_test_scenario(&t, &b, "calibrated")).unwrap();
    let strain = 910.6e3 / (1.55e10 * PI * 1e-4);
    println!("calibrated: breaks at {:.4e} N, cable strain {:.4} (F_b/EA = {strain:.4}, the study 0.186)", r.force_at_break, r.strain);
    assert!(r.time.is_some(), "the calibrated cable must break");
    assert!(rel(r.force_at_break, 910.6e3) < 0.01);
    assert!(rel(r.strain, strain) < 0.02);
}

#[test]
fn shipped_calibrated_scenario_is_what_calibrate_writes() {
    let t = CableTargets { diameter: 0.02, youngs_modulus: 1.55e10, break_force: 910.6e3, poisson: 0.3, sphere_radius: 0.02, shear_ratio: 1.0 };
    let text = tension_test_scenario(&t, &calibrate(&t), "cable_tension_calibrated");
    assert_eq!(std::fs::read_to_string("scenarios/cable_tension_calibrated.ron").unwrap(), text, "regenerate it with flexdem calibrate --write");
}

/// `calibrate` prints its bond type as a `bond_types` entry: pasted into a scenario it
/// resolves, and the bonds it makes carry the calibrated strength (σ_c = F_b / π r²).
#[test]
fn calibrate_prints_a_bond_type_to_paste() {
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_flexdem"))
        .args(["calibrate", "--diameter", "0.02", "--youngs-modulus", "1.55e10", "--break-force", "910.6e3", "--sphere-radius", "0.02"])
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let entry = stdout.lines().find(|l| l.trim_start().starts_with("(name: \"cable\"")).unwrap_or_else(|| panic!("no bond_types entry in\n{stdout}"));
    let scenario = format!(
        "(name: \"paste\", solver: (dt: Fixed(1e-6), duration: 1e-5),
          materials: [(name: \"steel\", density: 5500, shear_modulus: 3e10, poisson: 0.15)],
          interactions: [(between: (\"steel\", \"steel\"), friction: 0.5, restitution: 0.1)],
          bond_types: [{entry}],
          generators: [(material: \"steel\", layout: Cable(points: [(0, 0, 0), (0.2, 0, 0)], radius: 0.02, bond: \"cable\"))])"
    );
    let scene = Scene::from_str("paste.ron", &scenario, Path::new(".")).unwrap_or_else(|e| panic!("{e}\n{entry}"));
    let sim = Simulation::new(&scene).unwrap();
    let types = sim.world.resource::<flexdem::bond::BondTypes>();
    assert!(rel(types.params[0].sigma_c, 910.6e3 / (PI * 4e-4)) < 1e-6, "{:?}", types.params[0]);
    assert!(rel(types.params[0].s_n, 9.6875e10) < 1e-6);
}

//! Quick variants of the study's two scenes, run end to end: the committed scenarios with
//! the same channel, barrier, materials and diagnostics, but 800 debris spheres thrown at
//! 6 m/s from just upstream of the barrier and 0.4 s simulated (the full runs are in
//! docs/xiao2019.md). Sanity, not the study's numbers: the flow reaches the structure, the
//! structure takes a positive normal force no larger than the flow's momentum allows, the
//! net catches the flow without breaking and its lower cables deflect downstream.

mod common;
use common::xiao2019_quick::{quick_variant, DEBRIS_COUNT, DEBRIS_SPEED};
use flexdem::diagnostics::SeriesTable;
use flexdem::scenario::Scene;
use flexdem::Simulation;

fn run(scene: &Scene) -> Simulation {
    let mut sim = Simulation::new(scene).unwrap();
    let steps = sim.total_steps;
    sim.run_steps(steps, |_| {}).unwrap();
    sim
}

fn series(sim: &Simulation, header: &str) -> Vec<(f64, f64)> {
    let table = sim.world.resource::<SeriesTable>();
    table.series(table.column(header).unwrap_or_else(|| panic!("no column {header}")))
}

fn peak(s: &[(f64, f64)]) -> f64 {
    s.iter().map(|p| p.1).fold(f64::NEG_INFINITY, f64::max)
}

/// ∫ F dt over the samples (trapezoid rule), N·s.
fn impulse(s: &[(f64, f64)]) -> f64 {
    s.windows(2).map(|w| 0.5 * (w[0].1 + w[1].1) * (w[1].0 - w[0].0)).sum()
}

/// Checks shared by both structures; returns (peak normal force, impulse / momentum).
fn common_checks(sim: &Simulation) -> (f64, f64) {
    let impact = series(sim, "debris_impact_time_s").last().unwrap().1;
    assert!(impact > 0.0 && impact < 0.1, "the flow reaches the structure early: impact at {impact} s");
    let force = series(sim, "barrier_normal_force_N");
    let momentum = DEBRIS_COUNT * 2500.0 * 4.0 / 3.0 * std::f64::consts::PI * 1e-3 * DEBRIS_SPEED;
    let ratio = impulse(&force) / momentum;
    assert!(peak(&force) > 0.0, "the structure is pushed downstream");
    // Gravity and the floor's friction act too, but cannot double the push.
    assert!(ratio > 0.05 && ratio < 1.5, "normal impulse / initial momentum = {ratio}");
    let closure = series(sim, "energy_closure_relative").iter().map(|p| p.1.abs()).fold(0.0, f64::max);
    println!("largest relative closure error of the energy ledger: {closure:.3e}");
    // Oblique frictional impacts do not close exactly yet (tests/energy_ledger.rs): measured
    // 2.3 % (flexible) and 5.7 % (rigid) of the energy in play. The bound catches a broken
    // ledger or an unstable run, not that gap.
    assert!(closure < 0.1, "the energy ledger does not close: {closure:.3e}");
    let w_k = series(sim, "debris_W_k");
    let last = w_k.last().unwrap().1;
    assert!(last < 0.5, "the structure takes most of the kinetic energy: W_k = {last}");
    (peak(&force), ratio)
}

#[test]
fn quick_rigid_wall_stops_the_flow() {
    let sim = run(&quick_variant("xiao2019_rigid.ron"));
    let (force, ratio) = common_checks(&sim);
    let f_m = series(&sim, "debris_F_m").last().unwrap().1;
    println!("rigid: peak normal force {force:.4e} N, impulse/momentum {ratio:.3}, F_m {f_m:.3}");
    assert!(f_m > 0.1, "debris comes to rest behind the wall: F_m = {f_m}");
}

#[test]
fn quick_flexible_net_catches_the_flow_without_breaking() {
    let sim = run(&quick_variant("xiao2019_flexible.ron"));
    let (force, ratio) = common_checks(&sim);
    let broken = series(&sim, "broken_bonds").last().unwrap().1;
    assert_eq!(broken, 0.0, "the study's net holds");
    let mesh = peak(&series(&sim, "mesh_max_tension_N"));
    let mut line = format!("flexible: peak normal force {force:.4e} N, impulse/momentum {ratio:.3}, mesh {mesh:.4e} N");
    for cable in ["Cab6", "Cab5", "Cab4"] {
        let tension = peak(&series(&sim, &format!("{cable}_max_tension_N")));
        let deflection = peak(&series(&sim, &format!("{cable}_midpoint_deflection_m")));
        line += &format!(", {cable} {tension:.4e} N / {deflection:.3} m");
        // The 2 m high block hits Cab5 and Cab6 head on (Cab4 at 2 m mostly through the mesh).
        if cable != "Cab4" {
            assert!(tension > 0.0 && deflection > 0.0, "{cable} is loaded and pushed downstream");
        }
    }
    println!("{line}");
    assert!(mesh > 0.0);
}

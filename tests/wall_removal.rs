//! `remove_at`: a wall taken away during the run (a gate that holds a packing until then).
//! A sphere resting on a gate 0.5 m above the floor falls freely once the gate goes:
//! z(t) = z₀ − g (t − t_r)² / 2 until it meets the floor, and the ledger, which books the
//! gate contact's elastic energy as lost when the gate goes, closes.

mod common;
use common::*;
use flexdem::diagnostics::SeriesTable;

fn scene(remove_at: &str) -> String {
    format!(
        "(name: \"gate\", solver: (dt: RayleighFraction(0.1), duration: 0.4, gravity: (0, 0, -9.81)),
          materials: [(name: \"m\", density: 2500, shear_modulus: 1e8, poisson: 0.25)],
          interactions: [(between: (\"m\", \"m\"), friction: 0.5, restitution: 0.5)],
          generators: [(material: \"m\", layout: List([(position: (0, 0, 0.55), radius: 0.05)]))],
          walls: [(name: \"floor\", material: \"m\", shape: Plane(point: (0, 0, 0), normal: (0, 0, 1))),
                  (name: \"gate\", material: \"m\", remove_at: {remove_at}, shape: Plane(point: (0, 0, 0.5), normal: (0, 0, 1)))],
          outputs: [Csv(file: \"s.csv\", interval: 0.001, series: [Energy])])"
    )
}

#[test]
fn a_sphere_on_a_removed_gate_falls_freely_and_the_ledger_closes() {
    let mut scene = common::scene(&scene("0.1"));
    scene.out_dir = fresh_dir("wall-removal");
    let mut sim = flexdem::Simulation::new(&scene).unwrap();
    let dt = sim.world.resource::<flexdem::world::time::StepParams>().dt;
    // Resting on the gate until 0.1 s.
    sim.run_steps((0.1 / dt) as u64 - 1, |_| {}).unwrap();
    let rest = sim.particles()[0];
    assert!(rest.velocity.length() < 1e-3 && (rest.position.z - 0.55).abs() < 1e-3, "it rests on the gate: {rest:?}");
    // The first step that ends at or after 0.1 s has no gate; from its start the sphere falls.
    let steps_to_gate = (0.1 / dt).ceil() as u64 - sim.clock().step;
    sim.run_steps(steps_to_gate, |_| {}).unwrap();
    let t0 = sim.clock().time - dt;
    let before = rest.position.z;
    sim.run_steps((0.15 / dt) as u64, |_| {}).unwrap();
    let p = sim.particles()[0];
    let tau = sim.clock().time - t0;
    // The removal is resolved to one step: the fall starts within dt of t0, which moves z
    // by at most g τ dt (and the gate's static overlap, m g / S_n ≈ 1e-6 m, is released).
    let expected = before - 0.5 * 9.81 * tau * tau;
    let tolerance = 9.81 * tau * dt + 1e-5;
    println!("after {tau:.4} s: z = {:.7} m, free fall from {before:.7} m gives {expected:.7} m (tolerance {tolerance:.1e} m)", p.position.z);
    assert!((p.position.z - expected).abs() < tolerance, "z = {}, free fall {expected}", p.position.z);
    sim.run_steps(sim.total_steps - sim.clock().step, |_| {}).unwrap();
    // The closure error must not jump when the gate goes (without the booking it jumps by
    // the whole energy its contact held).
    let table = sim.world.resource::<SeriesTable>();
    let column = |name: &str| table.column(name).unwrap_or_else(|| panic!("{name}"));
    let (time, error, lost) = (column("time_s"), column("energy_closure_error_J"), column("energy_wall_removed_J"));
    let at = |t: f64| table.rows.iter().rev().find(|r| r[time] <= t).unwrap();
    let (before, after) = (at(0.099), at(0.102));
    let (jump, released) = (after[error] - before[error], after[lost]);
    println!("closure error {:.3e} J before the gate goes, {:.3e} J after; the gate took {released:.3e} J", before[error], after[error]);
    assert!(released > 0.0 && before[lost] == 0.0, "the gate's contact held energy when it went");
    assert!(jump.abs() < 1e-2 * released, "the closure jumps by {jump:.3e} J when the gate goes");
    let end = table.rows.last().unwrap();
    assert!((end[error] - before[error]).abs() < 1e-2 * released, "and stays closed to the end: {:.3e} J", end[error]);
}

#[test]
fn a_removal_time_that_is_not_positive_is_refused_at_its_field() {
    let Err(err) = flexdem::Scene::from_str("gate.ron", &scene("-1"), std::path::Path::new(".")) else { panic!("a negative removal time was accepted") };
    let text = err.to_string();
    println!("{text}");
    // Line 6 is the gate's, column 60 its `remove_at` value.
    assert!(text.contains("gate.ron:6:60:") && text.contains("expected a positive number, found -1"), "{text}");
}

//! The study's end fixing: the cable end passes through a ring of fixed particles (one sphere
//! wide) bonded to it; pulled, the ring bonds break in shear when the cable force reaches
//! 6 τ_c A (six bonds, equal by symmetry), and the cable then slides through the ring.

mod common;
use common::*;
use flexdem::bond::BrokenBonds;

#[test]
fn cable_held_by_a_ring_slides_through_once_the_ring_bonds_break() {
    let mut sim = sim(
        "(name: \"end\", solver: (dt: Fixed(2e-6), duration: 0.25),
          materials: [(name: \"cable\", density: 5500, shear_modulus: 3e10, poisson: 0.15),
                      (name: \"fixed\", density: 5000, shear_modulus: 3e10, poisson: 0.15),
                      (name: \"clamp\", density: 5000, shear_modulus: 3e10, poisson: 0.15)],
          interactions: [(between: (\"cable\", \"cable\"), friction: 0.5, restitution: 0.1),
                         (between: (\"cable\", \"fixed\"), friction: 0.6, restitution: 0.2),
                         (between: (\"cable\", \"clamp\"), friction: 0.6, restitution: 0.2)],
          bond_types: [(name: \"cable\", s_n: 8e10, s_t: 5e10),
                       (name: \"ring\", s_n: 1e11, s_t: 8e10, sigma_c: 5e7, tau_c: 5e7)],
          auto_bonds: [(between: (\"fixed\", \"cable\"), contact_radius: 0.025, bond: \"ring\"),
                       (between: (\"clamp\", \"cable\"), contact_radius: 0.025, bond: \"cable\")],
          generators: [
            (name: \"cable\", material: \"cable\", layout: Cable(points: [(0, 0, 0), (1.0, 0, 0)], radius: 0.02, bond: \"cable\")),
            (name: \"ring\", material: \"fixed\", motion: Fixed,
             layout: Ring(center: (0.08, 0, 0), axis: (1, 0, 0), ring_radius: 0.04, radius: 0.02, count: 6)),
            (name: \"clamp\", material: \"clamp\", motion: Driven, velocity: (1, 0, 0), layout: List([(position: (1.04, 0, 0), radius: 0.02)])),
          ])",
    );
    let (mut held_until, mut peak) = (None, 0.0f64);
    let mut max_drift_while_held = 0.0f64;
    while sim.clock().time < 0.25 {
        sim.step().unwrap();
        let end = sim.particles()[0].position.x;
        if let Some((_, _, t)) = flexdem::diagnostics::bond_sample(&mut sim.world) {
            peak = peak.max(t);
        }
        let broken = sim.world.resource::<BrokenBonds>().0.len();
        if held_until.is_none() {
            max_drift_while_held = max_drift_while_held.max(end.abs());
            if broken > 0 {
                held_until = Some(sim.clock().time);
            }
        }
    }
    let log = sim.world.resource::<BrokenBonds>().0.clone();
    let end = sim.particles()[0].position.x;
    let estimate = 6.0 * 5e7 * std::f64::consts::PI * 0.02f64.powi(2);
    println!(
        "held until {:?} s (drift {max_drift_while_held:.2e} m), peak tension {peak:.3e} N (6 τ_c A = {estimate:.3e} N), {} bonds broken ({:?}), cable end at x = {end:.3} m",
        held_until,
        log.len(),
        log.iter().map(|b| (b.kind.as_str(), b.criterion)).collect::<Vec<_>>()
    );
    assert!(held_until.is_some(), "the ring bonds must break");
    // By symmetry the six ring bonds share the pull in pure shear: F = 6 τ_c A at the break.
    assert!(rel(peak, estimate) < 0.02, "break force {peak} vs 6 τ_c A = {estimate}");
    assert!(max_drift_while_held < 0.01, "the ring holds the end until it breaks");
    assert_eq!(log.len(), 6, "exactly the six ring bonds break");
    assert!(log.iter().all(|b| b.kind == "ring"));
    assert!(end > 0.08 + 0.1, "the cable end slides through the ring (x = {end})");
}

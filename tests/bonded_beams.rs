//! Bonded chains against beam theory (docs/physics.md §8): the fixed-free axial chain's
//! natural frequencies, and a cantilever's tip deflection and first bending frequency.
//!
//! Spheres R = 0.01 m are spaced 2.02 R, so neighbours never touch and only the bonds act
//! (bond radius R_B = R, S_n = S_t = 1e10 N/m³). The first sphere is fixed and bonded to the
//! chain by an auto-bonding rule; the time step is ~1/100 of the fastest bond period.

mod common;
use common::*;
use flexdem::external::{Damping, ExternalLoads};
use flexdem::Simulation;
use std::f64::consts::PI;

const R: f64 = 0.01;
const S_N: f64 = 1e10;
const RHO: f64 = 5000.0;
const L_B: f64 = 2.02 * R;

fn mass(rho: f64) -> f64 {
    rho * 4.0 / 3.0 * PI * R.powi(3)
}

/// A chain along x: a fixed anchor at x = 0, `n_free − 1` cable spheres, and a tip sphere
/// of density `tip_rho` carrying `tip_load` (N, along z). Returns the simulation and dt.
fn chain(n_free: usize, tip_rho: f64, tip_load: f64, damping: f64) -> (Simulation, f64) {
    let k = S_N * PI * R * R;
    let dt = 0.05 / (k / mass(RHO)).sqrt();
    let last = n_free as f64 * L_B;
    let ron = format!(
        "(name: \"chain\", solver: (dt: Fixed({dt}), duration: 10.0, damping: {damping}),
          materials: [(name: \"anchor\", density: {RHO}, youngs_modulus: 1e9, poisson: 0.2),
                      (name: \"cable\", density: {RHO}, youngs_modulus: 1e9, poisson: 0.2),
                      (name: \"tip\", density: {tip_rho}, youngs_modulus: 1e9, poisson: 0.2)],
          interactions: [(between: (\"cable\", \"cable\"), friction: 0.5, restitution: 0.5),
                         (between: (\"cable\", \"anchor\"), friction: 0.5, restitution: 0.5),
                         (between: (\"cable\", \"tip\"), friction: 0.5, restitution: 0.5),
                         (between: (\"tip\", \"anchor\"), friction: 0.5, restitution: 0.5)],
          bond_types: [(name: \"b\", s_n: {S_N}, s_t: {S_N})],
          auto_bonds: [(between: (\"anchor\", \"cable\"), contact_radius: {rc}, bond: \"b\"),
                       (between: (\"cable\", \"tip\"), contact_radius: {rc}, bond: \"b\")],
          generators: [
            (material: \"anchor\", motion: Fixed, layout: List([(position: (0, 0, 0), radius: {R})])),
            (material: \"cable\", layout: Cable(points: [({L_B}, 0, 0), ({pen}, 0, 0)], radius: {R}, spacing: {L_B}, bond: \"b\")),
            (material: \"tip\", load: (0, 0, {tip_load}), layout: List([(position: ({last}, 0, 0), radius: {R})])),
          ])",
        rc = 0.6 * L_B,
        pen = last - L_B,
    );
    (sim(&ron), dt)
}

/// Angular frequency of a sampled signal: the sweeps' measure (crossings of the time mean
/// over whole periods, a cubic between samples).
fn frequency(samples: &[(f64, f64)]) -> f64 {
    flexdem::sweep::observe::measure(samples, flexdem::sweep::observe::Measure::Frequency).expect("at least one whole period")
}

#[test]
fn axial_chain_fixed_free_frequencies() {
    // N free masses, fixed at one end: ω_k = 2 √(k/m) sin((2k − 1) π / (2 (2N + 1))),
    // mode shape u_n = sin(n θ_k), θ_k = (2k − 1) π / (2N + 1).
    let n = 10;
    let k_axial = S_N * PI * R * R;
    for mode in [1usize, 2] {
        let (mut sim, dt) = chain(n, RHO, 0.0, 0.0);
        let theta = (2 * mode - 1) as f64 * PI / (2 * n + 1) as f64;
        let omega = 2.0 * (k_axial / mass(RHO)).sqrt() * (theta / 2.0).sin();
        // Start in the mode: velocity amplitude small against the 0.02 R gap.
        let amplitude = 0.002 * R * omega;
        let mut q = sim.world.query::<(&flexdem::world::components::ParticleId, &mut flexdem::world::components::Velocity)>();
        for (id, mut v) in q.iter_mut(&mut sim.world) {
            v.0.x = amplitude * (id.0 as f64 * theta).sin();
        }
        let mut samples = Vec::new();
        let steps = (6.0 * 2.0 * PI / omega / dt) as u64;
        for _ in 0..steps {
            sim.step().unwrap();
            samples.push((sim.clock().time, sim.particles()[n].velocity.x));
        }
        let measured = frequency(&samples);
        println!("mode {mode}: ω = {measured:.3} rad/s, theory {omega:.3}");
        // Measured 2.2e-6 (mode 1) and 2.1e-5 (mode 2): Verlet's phase error (ω Δt)²/24 at
        // ω Δt = 0.0075 and 0.022, i.e. 2.3e-6 and 2.1e-5; 1e-4 fails any other error.
        assert!(measured > omega && rel(measured, omega) < 1e-4, "mode {mode}: {measured} vs {omega}");
        assert_eq!(pair_touching(&sim), 0, "only the bonds act");
    }
}

#[test]
fn cantilever_tip_deflection_and_first_frequency() {
    let n = 20; // bonds; L = n L_B from the fixed centre to the tip centre
    let length = n as f64 * L_B;
    let ei = S_N * (PI * R.powi(4) / 4.0) * L_B; // bending stiffness per bond S_n I, times L_B
    let f = -3.0 * ei * 1e-3 / (length * length); // tip deflection about 1e-3 L
    let m = mass(RHO);
    // First mode of a uniform cantilever: ω₁ = 1.8751² √(EI / (μ L⁴)), μ = m / L_B.
    let omega = 1.8751f64.powi(2) * (ei / (m / L_B * length.powi(4))).sqrt();
    // Lumped masses: the tip carries half an element, so its sphere has half the density.
    let (mut sim, dt) = chain(n, RHO / 2.0, f, 1.5 * omega);
    let settle = (12.0 / omega / dt) as u64;
    sim.run_steps(settle, |_| {}).unwrap();
    let tip = sim.particles()[n].position;
    let expected = f * length.powi(3) / (3.0 * ei);
    println!("tip deflection {:.6e} m, Euler-Bernoulli {expected:.6e} m", tip.z);
    assert!(rel(tip.z, expected) < 0.03, "deflection {} vs {expected}", tip.z);

    // Release: no load, no damping; the tip swings at the first natural frequency.
    sim.world.resource_mut::<ExternalLoads>().0.clear();
    sim.world.resource_mut::<Damping>().0 = 0.0;
    let mut samples = Vec::new();
    let steps = (4.0 * 2.0 * PI / omega / dt) as u64;
    for _ in 0..steps {
        sim.step().unwrap();
        samples.push((sim.clock().time, sim.particles()[n].position.z));
    }
    let measured = frequency(&samples);
    println!("first bending frequency {measured:.4} rad/s, beam theory {omega:.4}");
    // Measured −0.28 % (released from a static deflection, the tip carries higher modes too;
    // started in the first mode the same chain is −0.16 %: docs/error_vs_runtime.md §1d).
    assert!(rel(measured, omega) < 0.01, "ω₁ {measured} vs {omega}");
}

//! Rolling friction (EDEM constant directional torque, τ = −μ_r F_n R ω̂): a sphere rolling
//! without slip on a plane decelerates at a = (5/7) μ_r g, from m a = F_f and
//! I α = −F_f R − μ_r m g R with I = 2/5 m R² and a = α R.

mod common;
use common::*;

#[test]
fn rolling_sphere_decelerates_at_five_sevenths_mu_r_g() {
    let (mu_r, g, r, v0) = (0.1, 9.81, 0.01, 1.0);
    // Start rolling: ω = v/R about +y for motion along +x. Let the contact settle first.
    let mut sim = sim(&format!(
        "(name: \"roll\", solver: (dt: RayleighFraction(0.2), duration: 1.0, gravity: (0, 0, -{g})),
          materials: [(name: \"m\", density: 2500, youngs_modulus: 1e8, poisson: 0.25)],
          interactions: [(between: (\"m\", \"m\"), friction: 0.5, rolling_friction: {mu_r}, restitution: 0.2)],
          generators: [(material: \"m\", layout: List([(position: (0, 0, {z}), radius: {r}, velocity: ({v0}, 0, 0), angular_velocity: (0, {w}, 0))]))],
          walls: [(material: \"m\", shape: Plane(point: (0, 0, 0), normal: (0, 0, 1)))])",
        z = r * 0.9999,
        w = v0 / r,
    ));
    let dt = sim.world.resource::<flexdem::world::time::StepParams>().dt;
    let settle = (0.05 / dt) as u64;
    sim.run_steps(settle, |_| {}).unwrap();
    let (t0, v_a) = (sim.clock().time, sim.particles()[0].velocity.x);
    let span = (0.5 / dt) as u64;
    sim.run_steps(span, |_| {}).unwrap();
    let (t1, v_b) = (sim.clock().time, sim.particles()[0].velocity.x);
    let a = (v_a - v_b) / (t1 - t0);
    let expected = 5.0 / 7.0 * mu_r * g;
    println!("deceleration {a:.5} m/s², expected {expected:.5}");
    assert!(rel(a, expected) < 0.02, "a = {a}, expected {expected}");
}

/// A sphere resting on a plane, spinning about the vertical (a spin that no contact force
/// opposes, only rolling friction): the torque μ_r m g R decelerates it at
/// α = μ_r g / (0.4 R) and must stop it at t = ω₀/α, then hold it at rest. The constant
/// directional torque overshoots: below one step's α Δt the spin flips sign every step and
/// never stops (|ω| chatters at up to α Δt). Bounding the torque by I|ω|/Δt passes this test
/// but was not kept: it also takes the static resistance out of a pile and moved the rigid
/// study's impulse by 31 % between 5 and 20 % of the Rayleigh step (docs/error_vs_runtime.md §4).
#[test]
#[ignore = "the constant directional rolling torque reverses a slow spin every step; a rolling model with a spring and a plastic limit is needed (issue 12)"]
fn a_spin_is_stopped_by_rolling_friction_and_stays_stopped() {
    let (mu_r, g, r) = (0.1, 9.81, 0.01);
    let mut sim = sim(&format!(
        "(name: \"spin\", solver: (dt: RayleighFraction(0.2), duration: 1.0, gravity: (0, 0, -{g})),
          materials: [(name: \"m\", density: 2500, youngs_modulus: 1e8, poisson: 0.25)],
          interactions: [(between: (\"m\", \"m\"), friction: 0.5, rolling_friction: {mu_r}, restitution: 0.2)],
          generators: [(material: \"m\", layout: List([(position: (0, 0, {z}), radius: {r})]))],
          walls: [(material: \"m\", shape: Plane(point: (0, 0, 0), normal: (0, 0, 1)))])",
        z = r * 0.9999,
    ));
    let dt = sim.world.resource::<flexdem::world::time::StepParams>().dt;
    // Let the contact settle (the normal force reaches m g), then spin it.
    sim.run_steps((0.05 / dt) as u64, |_| {}).unwrap();
    let alpha = mu_r * g / (0.4 * r);
    let w0 = 3.5 * alpha * dt * 40.0; // stops after 140 steps
    let mut q = sim.world.query::<&mut flexdem::world::components::AngularVelocity>();
    q.single_mut(&mut sim.world).unwrap().0 = glam::DVec3::new(0.0, 0.0, w0);
    let mut spins = Vec::new();
    for _ in 0..400 {
        sim.run_steps(1, |_| {}).unwrap();
        spins.push(sim.particles()[0].angular_velocity.z);
    }
    let stop = spins.iter().position(|w| *w == 0.0).expect("the spin stops");
    let t_stop = w0 / alpha;
    println!("stopped after {stop} steps ({:.4e} s), expected {t_stop:.4e} s; largest |ω| after {:.3e}", (stop + 1) as f64 * dt, spins[stop..].iter().fold(0.0f64, |a, w| a.max(w.abs())));
    // Within two steps: the spin, set between two steps, meets its first torque only in the
    // second half-kick of the next one.
    assert!(((stop + 1) as f64 * dt - t_stop).abs() <= 2.5 * dt, "stops at the continuous law's time within two steps");
    assert!(spins[..stop].iter().all(|w| *w > 0.0), "it slows down without reversing");
    assert!(spins[stop..].iter().all(|w| *w == 0.0), "and stays at rest");
}

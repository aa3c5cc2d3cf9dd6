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

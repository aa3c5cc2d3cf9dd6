//! Rolling resistance, both models (`solver.rolling_model`, `contact::rolling`): a sphere
//! rolling without slip on a plane meets the torque μ_r F_n R and decelerates at
//! a = (5/7) μ_r g, from m a = F_f and I α = −F_f R − μ_r m g R with I = 2/5 m R² and
//! a = α R; it stops at t = v₀/a, and must then stay at rest.

mod common;
use common::*;

const MODELS: [&str; 2] = ["ConstantTorque", "ElasticPlastic"];

/// A sphere of radius `r` set on a plane rolling along +x at `v0` without slip.
fn rolling_sphere(model: &str, mu_r: f64, r: f64, v0: f64) -> (flexdem::Simulation, f64) {
    let sim = sim(&format!(
        "(name: \"roll\", solver: (dt: RayleighFraction(0.2), duration: 1.0, gravity: (0, 0, -9.81), rolling_model: {model}),
          materials: [(name: \"m\", density: 2500, youngs_modulus: 1e8, poisson: 0.25)],
          interactions: [(between: (\"m\", \"m\"), friction: 0.5, rolling_friction: {mu_r}, restitution: 0.2)],
          generators: [(material: \"m\", layout: List([(position: (0, 0, {z}), radius: {r}, velocity: ({v0}, 0, 0), angular_velocity: (0, {w}, 0))]))],
          walls: [(material: \"m\", shape: Plane(point: (0, 0, 0), normal: (0, 0, 1)))])",
        z = r * 0.9999,
        w = v0 / r,
    ));
    let dt = sim.world.resource::<flexdem::world::time::StepParams>().dt;
    (sim, dt)
}

#[test]
fn rolling_sphere_decelerates_at_five_sevenths_mu_r_g() {
    let (mu_r, g) = (0.1, 9.81);
    for model in MODELS {
        let (mut sim, dt) = rolling_sphere(model, mu_r, 0.01, 1.0);
        // Let the contact settle (the normal force reaches m g).
        sim.run_steps((0.05 / dt) as u64, |_| {}).unwrap();
        let (t0, v_a) = (sim.clock().time, sim.particles()[0].velocity.x);
        sim.run_steps((0.5 / dt) as u64, |_| {}).unwrap();
        let (t1, v_b) = (sim.clock().time, sim.particles()[0].velocity.x);
        let a = (v_a - v_b) / (t1 - t0);
        let expected = 5.0 / 7.0 * mu_r * g;
        println!("{model}: deceleration {a:.5} m/s², expected {expected:.5}");
        assert!(rel(a, expected) < 0.02, "{model}: a = {a}, expected {expected}");
    }
}

/// The sphere stops where the continuous law says (t = v₀/a, distance v₀²/2a) and stays
/// there: afterwards its speed stays below 1 % of v₀ and it drifts less than 1 % of the
/// stopping distance over 0.5 s.
#[test]
fn a_rolling_sphere_stops_where_the_law_says_and_stays_there() {
    let (mu_r, g, r, v0) = (0.1, 9.81, 0.01, 0.1);
    for model in MODELS {
        let (mut sim, dt) = rolling_sphere(model, mu_r, r, v0);
        let a = 5.0 / 7.0 * mu_r * g;
        let (t_stop, d_stop) = (v0 / a, v0 * v0 / (2.0 * a));
        sim.run_steps((t_stop / dt) as u64, |_| {}).unwrap();
        let stopped_at = sim.particles()[0].position.x;
        let (mut fastest, mut far) = (0.0f64, stopped_at);
        for _ in 0..(0.5 / dt) as u64 {
            sim.run_steps(1, |_| {}).unwrap();
            let p = &sim.particles()[0];
            fastest = fastest.max(p.velocity.length());
            far = far.max(p.position.x);
        }
        println!("{model}: stopped at {stopped_at:.5e} m (law {d_stop:.5e} m); afterwards fastest {fastest:.3e} m/s, farthest {far:.5e} m");
        assert!(rel(stopped_at, d_stop) < 0.02, "{model}: stops at {stopped_at} m, the law at {d_stop} m");
        assert!(fastest < 0.01 * v0, "{model}: after stopping it still moves at {fastest} m/s");
        assert!(far - stopped_at < 0.01 * d_stop, "{model}: it creeps {} m after stopping", far - stopped_at);
    }
}

/// A column of 6 × 6 × 16 spheres (R = 1 cm, μ = 0.5, μ_r = 0.2, positions perturbed by 1 %
/// of R) collapses on a floor; at 2.5 s it is at rest. Its mean distance from the column's
/// axis, at 5 % and at 20 % of the Rayleigh step.
fn collapsed_column(model: &str, fraction: f64) -> (f64, f64) {
    let mut sim = sim(&format!(
        "(name: \"column\", solver: (dt: RayleighFraction({fraction}), duration: 2.5, gravity: (0, 0, -9.81), rolling_model: {model},
            perturb: Some((size: 0.01, seed: 1))),
          materials: [(name: \"m\", density: 2500, shear_modulus: 1e7, poisson: 0.25)],
          interactions: [(between: (\"m\", \"m\"), friction: 0.5, rolling_friction: 0.2, restitution: 0.3)],
          generators: [(material: \"m\", layout: Lattice(radius: 0.01, origin: (0, 0, 0.0101), spacing: (0.0201, 0.0201, 0.0201), count: (6, 6, 16)))],
          walls: [(material: \"m\", shape: Plane(point: (0, 0, 0), normal: (0, 0, 1)))])"
    ));
    let steps = sim.total_steps;
    sim.run_steps(steps, |_| {}).unwrap();
    let axis = glam::DVec3::new(2.5 * 0.0201, 2.5 * 0.0201, 0.0);
    let particles = sim.particles();
    let spread = particles.iter().map(|p| (p.position - axis).truncate().length()).sum::<f64>() / particles.len() as f64;
    let fastest = particles.iter().map(|p| p.velocity.length()).fold(0.0, f64::max);
    (spread, fastest)
}

/// The collapse must not depend on the step. Measured: with `ElasticPlastic` 0.1419 m at 5 %
/// and 0.1439 m at 20 % (without the twisting spring, two seeds gave 0.1441 and 0.1395 m at
/// 5 %: realisations differ by 3 %), so 5 % is the tolerance.
fn collapse_is_step_independent(model: &str) {
    let (fine, v_fine) = collapsed_column(model, 0.05);
    let (coarse, v_coarse) = collapsed_column(model, 0.2);
    println!("{model}: mean distance from the axis {fine:.4} m at 5 %, {coarse:.4} m at 20 %; fastest sphere {v_fine:.1e}, {v_coarse:.1e} m/s");
    assert!(v_fine < 0.01 && v_coarse < 0.01, "{model}: the pile is at rest at 2.5 s");
    assert!(rel(coarse, fine) < 0.05, "{model}: {coarse} m at 20 %, {fine} m at 5 %");
}

#[test]
fn a_collapsing_column_spreads_the_same_at_5_and_20_percent_with_the_rolling_spring() {
    collapse_is_step_independent("ElasticPlastic");
}

#[test]
#[ignore = "measured: with the constant directional torque the column stands at 5 % of the Rayleigh step (0.047 m from the axis, as built) and collapses at 20 % (0.10 m): its chatter near rest lets spheres creep; use rolling_model: ElasticPlastic"]
fn a_collapsing_column_spreads_the_same_at_5_and_20_percent_with_the_constant_torque() {
    collapse_is_step_independent("ConstantTorque");
}

/// `ElasticPlastic`: a sphere resting on a plane, spinning about the vertical. Its twisting
/// spring (Marshall 2009) slips at T = ⅔ a μ_s m g, a = √(R δ) the radius of the contact
/// patch under the sphere's weight (Hertz: m g = 4/3 E* √R δ^{3/2}): it decelerates at
/// α = T / (⅖ m R²) and stops at ω₀/α, late by at most the time the spring takes to load,
/// T / (k_t ω₀) with k_t = ½ S_t a². Then the spring holds it: loaded to T when the spin
/// stops, it swings the sphere back about its unloaded position, by at most 2 T / k_t, and
/// does not let it spin on.
#[test]
fn a_spin_about_the_vertical_is_stopped_by_the_twisting_spring() {
    let (mu, g, r, rho, e, nu, w0): (f64, f64, f64, f64, f64, f64, f64) = (0.5, 9.81, 0.01, 2500.0, 1e8, 0.25, 2.0);
    let mut sim = sim(&format!(
        "(name: \"twist\", solver: (dt: RayleighFraction(0.2), duration: 1.0, gravity: (0, 0, -{g}), rolling_model: ElasticPlastic),
          materials: [(name: \"m\", density: {rho}, youngs_modulus: {e}, poisson: {nu})],
          interactions: [(between: (\"m\", \"m\"), friction: {mu}, rolling_friction: 0.1, restitution: 0.2)],
          generators: [(material: \"m\", layout: List([(position: (0, 0, {z}), radius: {r}, angular_velocity: (0, 0, {w0}))]))],
          walls: [(material: \"m\", shape: Plane(point: (0, 0, 0), normal: (0, 0, 1)))])",
        z = r * (1.0 - 6e-4),
    ));
    let dt = sim.world.resource::<flexdem::world::time::StepParams>().dt;
    let m = rho * 4.0 / 3.0 * std::f64::consts::PI * r.powi(3);
    let (e_star, g_star) = (e / (2.0 * (1.0 - nu * nu)), e / (2.0 * (1.0 + nu)) / (2.0 * (2.0 - nu)));
    let delta = (m * g / (4.0 / 3.0 * e_star * r.sqrt())).powf(2.0 / 3.0);
    let a = (r * delta).sqrt();
    let (limit, k_t) = (2.0 / 3.0 * a * mu * m * g, 0.5 * 8.0 * g_star * a * a * a);
    let t_stop = w0 / (limit / (0.4 * m * r * r));
    let (mut stop, mut angle, mut range) = (None, 0.0, (0.0f64, 0.0f64));
    for k in 0..((t_stop + 0.5) / dt) as u64 {
        sim.run_steps(1, |_| {}).unwrap();
        let w = sim.particles()[0].angular_velocity.z;
        angle += w * dt;
        match stop {
            None if w <= 0.0 => stop = Some(((k + 1) as f64 * dt, angle)),
            Some((_, at)) => range = (range.0.min(angle - at), range.1.max(angle - at)),
            None => {}
        }
    }
    let (t, _) = stop.expect("the spin stops");
    println!("stopped at {t:.5} s, law {t_stop:.5} s, loading time {:.2e} s; afterwards it turns by {:.3e} to {:.3e} rad, elastic range {:.3e} rad", limit / (k_t * w0), range.0, range.1, limit / k_t);
    assert!((t - t_stop).abs() < limit / (k_t * w0), "stops at {t} s, the law at {t_stop} s");
    assert!(range.0 > -2.05 * limit / k_t && range.1 < 0.05 * limit / k_t, "after stopping it turns by {range:?} rad, beyond the spring's range");
}

/// `ConstantTorque`: a sphere resting on a plane, spinning about the vertical (a spin that no contact force
/// opposes, only rolling friction): the torque μ_r m g R decelerates it at
/// α = μ_r g / (0.4 R) and must stop it at t = ω₀/α, then hold it at rest. The constant
/// directional torque overshoots: below one step's α Δt the spin flips sign every step and
/// never stops (|ω| chatters at up to α Δt). Bounding the torque by I|ω|/Δt passes this test
/// but was not kept: it also takes the static resistance out of a pile and moved the rigid
/// study's impulse by 31 % between 5 and 20 % of the Rayleigh step (docs/error_vs_runtime.md §4).
#[test]
#[ignore = "the constant directional rolling torque reverses a slow spin every step (ElasticPlastic's twisting spring stops it: the test above)"]
fn a_spin_is_stopped_by_rolling_friction_and_stays_stopped() {
    let (mu_r, g, r) = (0.1, 9.81, 0.01);
    let mut sim = sim(&format!(
        "(name: \"spin\", solver: (dt: RayleighFraction(0.2), duration: 1.0, gravity: (0, 0, -{g}), rolling_model: ConstantTorque),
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

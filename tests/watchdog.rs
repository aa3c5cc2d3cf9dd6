//! The stability watchdog (issue 10, §3): positions are watched as well as velocities; an
//! energy watch catches a scene that creates energy while no particle moves fast enough for
//! the displacement check (a step above the limit with `allow_unstable_dt`); the message
//! names the likely cause.

mod common;
use common::flexdem;
use flexdem::world::components::{Particle, ParticleId, Position};
use flexdem::world::stability::BlowupReason;
use flexdem::RunError;

/// A 1 cm sphere dropped from 0.2 m onto a plane, at `fraction` of the Rayleigh step.
fn bouncing(fraction: f64, restitution: f64, duration: f64) -> String {
    format!(
        "(name: \"bounce\", solver: (dt: RayleighFraction({fraction}), duration: {duration}, gravity: (0, 0, -9.81), allow_unstable_dt: true),
          materials: [(name: \"m\", density: 2500, shear_modulus: 1e7, poisson: 0.25)],
          interactions: [(between: (\"m\", \"m\"), friction: 0.0, restitution: {restitution})],
          generators: [(material: \"m\", layout: List([(position: (0, 0, 0.2), radius: 0.01)]))],
          walls: [(name: \"floor\", material: \"m\", shape: Plane(point: (0, 0, 0), normal: (0, 0, 1)))])"
    )
}

fn run(text: &str) -> Result<(), RunError> {
    let mut sim = common::sim(text);
    let steps = sim.total_steps;
    sim.run_steps(steps, |_| {})
}

#[test]
fn energy_created_at_four_times_the_rayleigh_step_stops_the_run() {
    // At 4 × the Rayleigh step the contact lasts under a step: the sphere leaves the floor
    // with 2.8 × the energy it fell with (e = 0.9), never moving a radius in one step.
    match run(&bouncing(4.0, 0.9, 0.3)) {
        Err(RunError::NonFinite(r)) => {
            let BlowupReason::EnergyCreated { excess } = r.reason else { panic!("{:?}", r.reason) };
            assert!(excess > 0.05, "{excess}");
            assert!(r.cause.contains("4.00 × the Rayleigh limit (allow_unstable_dt is set)"), "{}", r.cause);
        }
        other => panic!("the run must stop: {other:?}"),
    }
}

#[test]
fn a_sound_elastic_bounce_never_trips_the_energy_watch() {
    // e = 1 (no loss to hide an error behind) for 1.5 s of bounces, at 40 % of the Rayleigh
    // step (the top of EDEM's 10–40 %): velocity Verlet's error stays within the tolerance.
    run(&bouncing(0.4, 1.0, 1.5)).expect("no false alarm");
}

#[test]
fn a_non_finite_position_stops_the_run() {
    let mut sim = common::sim(&bouncing(0.2, 0.5, 0.01));
    let mut q = sim.world.query_filtered::<(&ParticleId, &mut Position), bevy_ecs::prelude::With<Particle>>();
    for (id, mut x) in q.iter_mut(&mut sim.world) {
        if id.0 == 0 {
            x.0.x = f64::NAN;
        }
    }
    match sim.step() {
        Err(RunError::NonFinite(r)) => assert_eq!((r.reason, r.particle, r.step), (BlowupReason::NonFinite, 0, 1)),
        other => panic!("a NaN position must stop the run: {other:?}"),
    }
}

#[test]
fn a_blow_up_from_global_damping_names_the_damping() {
    let text = bouncing(0.2, 0.5, 0.01).replace("allow_unstable_dt: true", "allow_unstable_dt: true, damping: 1e6");
    let path = std::env::temp_dir().join("flexdem-watchdog-damping.ron");
    std::fs::write(&path, text).unwrap();
    let out = std::env::temp_dir().join("flexdem-watchdog-damping");
    let (code, stderr) = flexdem(&["run", path.to_str().unwrap(), "--out", out.to_str().unwrap()]);
    assert_eq!(code, 3, "{stderr}");
    assert!(stderr.contains("Likely cause: global damping c Δt = 108.294") && stderr.contains("≥ 1 reverses the velocities every step"), "{stderr}");
}

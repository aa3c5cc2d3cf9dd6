//! Helpers shared by the integration tests.
#![allow(dead_code)]

use flexdem::contact::PairContacts;
use flexdem::wall::WallContacts;
use flexdem::{Scene, Simulation};
use std::path::Path;
use std::process::Command;

pub mod xiao2019_quick;

/// A fresh, empty folder `flexdem-<name>` in the temporary directory.
pub fn fresh_dir(name: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("flexdem-{name}"));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// Resolves scenario text; panics with the located error if it is invalid.
pub fn scene(ron: &str) -> Scene {
    Scene::from_str("test.ron", ron, Path::new(".")).unwrap_or_else(|e| panic!("{e}"))
}

/// Builds a simulation from scenario text.
pub fn sim(ron: &str) -> Simulation {
    Simulation::new(&scene(ron)).expect("simulation builds")
}

/// Largest particle–particle normal force of the current step, N.
pub fn pair_normal_force(sim: &Simulation) -> f64 {
    sim.world.get_resource::<PairContacts>().map_or(0.0, |c| c.normal.iter().copied().fold(0.0, f64::max))
}

/// Number of touching particle pairs.
pub fn pair_touching(sim: &Simulation) -> usize {
    sim.world.get_resource::<PairContacts>().map_or(0, |c| c.touching())
}

/// Largest particle–wall normal force of the current step, N.
pub fn wall_normal_force(sim: &Simulation) -> f64 {
    sim.world.get_resource::<WallContacts>().map_or(0.0, |c| c.normal.iter().copied().fold(0.0, f64::max))
}

/// Number of touching particle–wall contacts.
pub fn wall_touching(sim: &Simulation) -> usize {
    sim.world.get_resource::<WallContacts>().map_or(0, |c| c.touching())
}

/// Relative difference |a − b| / |b|.
pub fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

/// Hertz closed form (docs/physics.md §8): (δ_max, F_max, t_c) for an impact at relative speed v.
pub fn hertz_impact(e_star: f64, r_star: f64, m_star: f64, v: f64) -> (f64, f64, f64) {
    let delta = (15.0 * m_star * v * v / (16.0 * e_star * r_star.sqrt())).powf(0.4);
    let force = 4.0 / 3.0 * e_star * r_star.sqrt() * delta.powf(1.5);
    let t_c = 2.868 * (m_star * m_star / (r_star * e_star * e_star * v)).powf(0.2);
    (delta, force, t_c)
}

/// What one impact did.
pub struct Impact {
    /// Largest normal force, N.
    pub peak_force: f64,
    /// Largest overlap, m.
    pub max_overlap: f64,
    /// Contact duration, s.
    pub duration: f64,
    /// Velocities of particle 0 before and after the impact.
    pub v_after: glam::DVec3,
    /// Angular velocity of particle 0 after.
    pub w_after: glam::DVec3,
}

/// Runs until the contact ended (or `t_max`), tracking the peak normal force, the largest
/// overlap with the plane z = 0 (wall test) or between the two spheres, and the duration.
pub fn impact(mut sim: Simulation, wall: bool, t_max: f64) -> Impact {
    let dt = sim.world.resource::<flexdem::world::time::StepParams>().dt;
    let (mut peak, mut overlap, mut steps_in_contact, mut started) = (0.0f64, 0.0f64, 0u64, false);
    while sim.clock().time < t_max {
        sim.step().unwrap();
        let (f, touching) = if wall { (wall_normal_force(&sim), wall_touching(&sim)) } else { (pair_normal_force(&sim), pair_touching(&sim)) };
        let p = sim.particles();
        let d = if wall { p[0].radius - p[0].position.z } else { p[0].radius + p[1].radius - p[0].position.distance(p[1].position) };
        overlap = overlap.max(d);
        peak = peak.max(f);
        if touching > 0 {
            started = true;
            steps_in_contact += 1;
        } else if started {
            break;
        }
    }
    assert!(started, "the bodies never touched");
    let p = sim.particles();
    Impact { peak_force: peak, max_overlap: overlap, duration: steps_in_contact as f64 * dt, v_after: p[0].velocity, w_after: p[0].angular_velocity }
}


/// Runs the flexdem binary; returns the exit code and stderr, and fails on a panic.
pub fn flexdem(args: &[&str]) -> (i32, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_flexdem")).args(args).output().expect("runs the binary");
    let stderr = String::from_utf8_lossy(&out.stderr).to_string();
    assert!(!stderr.contains("panicked"), "{args:?} panicked:\n{stderr}");
    (out.status.code().unwrap_or(-1), stderr)
}

/// A bond pulled apart at 0.01 m/s (one end fixed, the other driven): it breaks in tension
/// when S_n v t reaches σ_c, at t = σ_c / (S_n v) = 0.01 s.
pub fn pull_scene(duration: f64, outputs: &str) -> String {
    format!(
        "(name: \"pull\", solver: (dt: Fixed(1e-5), duration: {duration}),
        materials: [(name: \"a\", density: 2500, shear_modulus: 1e8, poisson: 0.25),
                    (name: \"b\", density: 2500, shear_modulus: 1e8, poisson: 0.25)],
        interactions: [(between: (\"a\", \"b\"), friction: 0.3, restitution: 0.5)],
        bond_types: [(name: \"weak\", s_n: 1e10, s_t: 1e10, sigma_c: 1e6, tau_c: 1e9, radius: Scale(0.5))],
        auto_bonds: [(between: (\"a\", \"b\"), contact_radius: 0.012, bond: \"weak\")],
        generators: [(material: \"a\", motion: Fixed, layout: List([(position: (0, 0, 0), radius: 0.01)])),
                     (material: \"b\", motion: Driven, velocity: (0.01, 0, 0), layout: List([(position: (0.02, 0, 0), radius: 0.01)]))],
        outputs: [{outputs}])"
    )
}

//! Golden states: the shipped scenes, run for a few thousand steps with their outputs off,
//! end in exactly these particle states (a hash of the bit patterns of every position,
//! velocity and angular velocity, in id order).
//!
//! Refactors (issue 11) must reproduce them bit for bit. A change that alters the physics
//! on purpose regenerates them in its own commit, saying why: run
//! `cargo test --release --test golden -- --nocapture` and copy the printed hashes.

mod common;
use flexdem::sim::ParticleState;
use flexdem::{Scene, Simulation};
use std::path::Path;

/// FNV-1a over the bit patterns of the particle states, in id order.
fn state_hash(particles: &[ParticleState]) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for p in particles {
        for v in [p.position, p.velocity, p.angular_velocity] {
            for c in v.to_array() {
                for byte in c.to_bits().to_le_bytes() {
                    h ^= byte as u64;
                    h = h.wrapping_mul(0x0000_0100_0000_01b3);
                }
            }
        }
    }
    h
}

fn run(mut scene: Scene, steps: u64) -> u64 {
    scene.drop_outputs();
    let pool = rayon::ThreadPoolBuilder::new().num_threads(2).build().unwrap();
    pool.install(|| {
        let mut sim = Simulation::new(&scene).unwrap();
        sim.run_steps(steps, |_| {}).unwrap();
        state_hash(&sim.particles())
    })
}

fn shipped(file: &str) -> Scene {
    Scene::load(&Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios").join(file)).unwrap_or_else(|e| panic!("{e}"))
}

fn check(what: &str, actual: u64, expected: u64) {
    println!("{what}: {actual:#018x}");
    assert_eq!(actual, expected, "{what}: the state hash changed ({actual:#018x}, golden {expected:#018x})");
}

#[test]
fn net_catch() {
    // 0.2 s: the debris has landed on the net.
    check("net_catch 70000 steps", run(shipped("net_catch.ron"), 70_000), 0x196098f20e600eae);
}

#[test]
fn slope10k() {
    check("slope10k 2000 steps", run(shipped("slope10k.ron"), 2000), 0xfa417b22775a5b95);
}

#[test]
fn net100() {
    check("net100 2000 steps", run(shipped("net100.ron"), 2000), 0xfa8e8e168c12c4f9);
}

#[test]
fn cable_tension() {
    check("cable_tension 3000 steps", run(shipped("cable_tension.ron"), 3000), 0x3cf70f5907bf3de2);
}

// The quick variants of tests/xiao2019.rs, through their first impact on the barrier.
#[test]
fn xiao2019_rigid_quick() {
    check("xiao2019_rigid quick 6000 steps", run(common::xiao2019_quick::quick_variant("xiao2019_rigid.ron"), 6000), 0xf0563605139d1a60);
}

#[test]
fn xiao2019_flexible_quick() {
    check("xiao2019_flexible quick 20000 steps", run(common::xiao2019_quick::quick_variant("xiao2019_flexible.ron"), 20_000), 0x1fdc30e61ccf9848);
}

//! Energy conservation: spheres bouncing in a closed box with e = 1 and μ = 0 under
//! gravity keep kinetic + potential + elastic (Hertz) energy constant. Velocity Verlet is
//! symplectic; at 10 % of the Rayleigh step its energy error stays bounded and small, so a
//! 0.1 % band (the bound) over thousands of collisions fails on any missing or
//! extra force term, a wrong Hertz exponent or a wrong kick.

mod common;
use common::*;
use flexdem::world::energy::kinetic_energy;
use flexdem::sim::ParticleState;

const E_STAR_RIGID_WALL: f64 = 1e8 / (1.0 - 0.25 * 0.25); // wall infinitely stiff: E* = E/(1−ν²)
const L: f64 = 0.5;
const G: f64 = 9.81;

fn total_energy(p: &[ParticleState], e_star_pair: f64) -> f64 {
    let (ke, rot) = kinetic_energy(p.iter().map(|s| (s.velocity, s.angular_velocity, s.mass, 0.4 * s.mass * s.radius * s.radius)));
    let pe: f64 = p.iter().map(|s| s.mass * G * s.position.z).sum();
    let hertz = |e_star: f64, r_star: f64, d: f64| if d > 0.0 { 8.0 / 15.0 * e_star * r_star.sqrt() * d.powf(2.5) } else { 0.0 };
    let mut elastic = 0.0;
    for (i, a) in p.iter().enumerate() {
        for b in &p[i + 1..] {
            elastic += hertz(e_star_pair, a.radius * b.radius / (a.radius + b.radius), a.radius + b.radius - a.position.distance(b.position));
        }
        for k in 0..3 {
            elastic += hertz(E_STAR_RIGID_WALL, a.radius, a.radius - a.position[k]);
            elastic += hertz(E_STAR_RIGID_WALL, a.radius, a.radius - (L - a.position[k]));
        }
    }
    ke + rot + pe + elastic
}

#[test]
fn bouncing_spheres_in_a_box_conserve_energy() {
    // The shipped box (scenarios/verification/elastic_box.ron, the base of its sweep): 64
    // spheres on a 4 × 4 × 4 lattice with pseudo-random velocities up to 2 m/s, run for
    // 4 s; its energy is summed here from the particles, not read from the ledger.
    let file = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/verification/elastic_box.ron");
    let mut scene = flexdem::Scene::load_edited(&file, |s| {
        s.solver.duration = 4.0;
        s.outputs.clear();
    })
    .unwrap_or_else(|e| panic!("{e}"));
    scene.out_dir = std::env::temp_dir().join("flexdem-energy-box");
    let mut sim = flexdem::Simulation::new(&scene).unwrap();
    assert_eq!(sim.particles().len(), 64);
    let e_star_pair = 1e8 / (2.0 * (1.0 - 0.25 * 0.25));
    let e0 = total_energy(&sim.particles(), e_star_pair);
    println!("E0 = {e0:.6e} J, {} particles", sim.particles().len());
    let (mut worst, mut collisions, mut touching_before) = (0.0f64, 0usize, 0usize);
    let steps = sim.total_steps;
    for step in 0..steps {
        sim.step().unwrap();
        let touching = pair_touching(&sim) + wall_touching(&sim);
        collisions += touching.saturating_sub(touching_before);
        touching_before = touching;
        if step % 50 == 0 {
            worst = worst.max(rel(total_energy(&sim.particles(), e_star_pair), e0));
        }
    }
    println!("{steps} steps, {collisions} contact starts, worst relative energy error {worst:.2e}");
    assert!(collisions > 1000, "only {collisions} collisions: the test needs many");
    assert!(worst < 1e-3, "energy drifted by {worst:.3e}");
}

//! The neighbour list finds every contact for a 10:1 radius ratio: a sphere of R = 0.1 m
//! thrown into a bed of r = 0.01 m spheres touches exactly the ones a brute-force check
//! finds, at every step of its impact and rebound.

mod common;
use common::*;

#[test]
fn large_sphere_among_small_ones_finds_every_contact() {
    let mut sim = sim(
        // The large sphere starts 1 cm deep in the bed, on purpose: contacts from step 1.
        "(name: \"mixed\", solver: (dt: RayleighFraction(0.2), duration: 0.01, gravity: (0, 0, -9.81), overlap_tolerance: 1.1),
          materials: [(name: \"m\", density: 2500, youngs_modulus: 1e8, poisson: 0.25)],
          interactions: [(between: (\"m\", \"m\"), friction: 0.5, restitution: 0.3)],
          generators: [
              (material: \"m\", motion: Fixed, layout: Lattice(radius: 0.01, origin: (-0.15, -0.15, 0), spacing: (0.0199, 0.0199, 0.0199), count: (16, 16, 3))),
              (material: \"m\", layout: List([(position: (0.003, -0.002, 0.139), radius: 0.1, velocity: (0.3, 0.1, -0.5))])),
          ])",
    );
    let mut most = 0;
    for step in 0..200 {
        sim.step().unwrap();
        let p = sim.particles();
        let mut expected = 0;
        for i in 0..p.len() {
            for j in i + 1..p.len() {
                let both_fixed = p[i].radius < 0.05 && p[j].radius < 0.05; // fixed–fixed pairs exert nothing
                if !both_fixed && p[i].position.distance(p[j].position) < p[i].radius + p[j].radius {
                    expected += 1;
                }
            }
        }
        let found = pair_touching(&sim);
        if step % 50 == 0 {
            println!("step {step}: {found} contacts of the large sphere, brute force {expected}");
        }
        most = most.max(found);
        assert_eq!(found, expected, "step {step}");
    }
    assert!(most >= 15, "the large sphere must press into many small ones (max {most})");
}

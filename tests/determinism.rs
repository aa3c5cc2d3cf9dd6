//! The same scene on 1 and on 2 threads ends in bitwise-identical states: forces are
//! summed in a fixed order whatever the number of threads.

mod common;
use common::*;
use flexdem::sim::ParticleState;

fn run(threads: usize, rolling_model: &str) -> Vec<ParticleState> {
    let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
    pool.install(|| {
        let mut sim = sim(
            &format!("(name: \"det\", solver: (dt: RayleighFraction(0.2), duration: 1.0, gravity: (2, 0, -9.81), rolling_model: {rolling_model}),
              materials: [(name: \"m\", density: 2500, shear_modulus: 1e7, poisson: 0.25)],
              interactions: [(between: (\"m\", \"m\"), friction: 0.5, rolling_friction: 0.1, restitution: 0.3)],
              generators: [(material: \"m\", velocity: (0.5, 0, 0), layout: RandomBox(radius_min: 0.008, radius_max: 0.016, count: 3000, min: (0, 0, 0), max: (0.5, 0.5, 0.5), seed: 3))],
              walls: [(material: \"m\", shape: Plane(point: (0, 0, 0), normal: (0, 0, 1))),
                      (material: \"m\", shape: Plane(point: (0.5, 0, 0), normal: (-1, 0, 0))),
                      (material: \"m\", velocity: (0.2, 0, 0), shape: Rectangle(origin: (0, 0, 0), u: (0, 0.5, 0), v: (0, 0, 0.5)))])"),
        );
        sim.run_steps(4000, |_| {}).unwrap();
        println!("{threads} threads: {} touching pairs, {} wall contacts", pair_touching(&sim), wall_touching(&sim));
        assert!(pair_touching(&sim) > 1000, "the pile must be in contact");
        sim.particles()
    })
}

#[test]
fn one_and_two_threads_give_bitwise_identical_states() {
    // Both rolling models: the elastic-plastic one keeps a moment per pair and wall contact.
    for model in ["ConstantTorque", "ElasticPlastic"] {
        let (a, b) = (run(1, model), run(2, model));
        assert_eq!(a.len(), b.len());
        for (p, q) in a.iter().zip(&b) {
            let bits = |s: &ParticleState| [s.position, s.velocity, s.angular_velocity].map(|v| v.to_array().map(f64::to_bits));
            assert_eq!(bits(p), bits(q), "{model}: particle {} differs", p.id);
        }
    }
}

#[test]
fn bonded_net_is_bitwise_identical_on_one_and_two_threads() {
    let run = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
        pool.install(|| {
            let mut scene = flexdem::Scene::load(std::path::Path::new("scenarios/net100.ron")).unwrap();
            scene.drop_outputs();
            let mut sim = flexdem::Simulation::new(&scene).unwrap();
            sim.run_steps(300, |_| {}).unwrap();
            sim.particles()
        })
    };
    let (a, b) = (run(1), run(2));
    for (p, q) in a.iter().zip(&b) {
        let bits = |s: &ParticleState| [s.position, s.velocity, s.angular_velocity].map(|v| v.to_array().map(f64::to_bits));
        assert_eq!(bits(p), bits(q), "particle {} differs", p.id);
    }
    assert!(a.iter().any(|p| p.velocity.z < 0.0), "the net must be moving");
}

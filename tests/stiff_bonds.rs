//! Stiff and extreme cases of bonded structures: a bond 1000× stiffer than the study's
//! cable bond, run at the binding time-step limit `check` computes, keeps its energy over
//! 10^5 steps; a step 3× that limit is refused; forced, the run stops at once with the
//! particle, step and time.
//!
//! The stiff chain has a 1 % gap between spheres, so only bonds act (no contact damping)
//! and its kinetic + bond energy is conserved up to velocity Verlet's bounded error, which
//! near the stability limit is large: the band is ±25 %. An unstable step grows it by
//! orders of magnitude within a few hundred steps.

mod common;
use common::*;
use flexdem::bond::{elastic_energy, Bond, BondState, BondTypes};
use flexdem::world::components::{Motion, ParticleId, Velocity};
use flexdem::world::energy::kinetic_energy;

fn stiff_chain(dt: &str) -> String {
    format!(
        "(name: \"stiff\", solver: (dt: {dt}, duration: 1.0),
          materials: [(name: \"cable\", density: 5500, shear_modulus: 3e10, poisson: 0.15),
                      (name: \"fixed\", density: 5000, shear_modulus: 3e10, poisson: 0.15)],
          interactions: [(between: (\"cable\", \"cable\"), friction: 0.5, restitution: 0.1),
                         (between: (\"cable\", \"fixed\"), friction: 0.6, restitution: 0.2)],
          bond_types: [(name: \"stiff\", s_n: 8e13, s_t: 5e13)],
          auto_bonds: [(between: (\"fixed\", \"cable\"), contact_radius: 0.029, bond: \"stiff\")],
          generators: [
            (material: \"fixed\", motion: Fixed, layout: List([(position: (0, 0, 0), radius: 0.02), (position: (1.01, 0, 0), radius: 0.02)])),
            (material: \"cable\", layout: Cable(points: [(0.0404, 0, 0), (0.9696, 0, 0)], radius: 0.02, spacing: 0.0404, bond: \"stiff\")),
          ])"
    )
}

#[test]
fn bond_1000x_stiffer_is_stable_at_the_binding_limit() {
    let limit = scene(&stiff_chain("Fixed(1e-9)")).binding;
    assert_eq!(limit.what, "bond stiffness");
    let mut sim = sim(&stiff_chain(&format!("Fixed({:e})", limit.dt)));
    // Shake every cable sphere in all directions (rotation follows through the bonds).
    let mut q = sim.world.query::<(&ParticleId, &Motion, &mut Velocity)>();
    for (id, _, mut v) in q.iter_mut(&mut sim.world).filter(|p| *p.1 == Motion::Free) {
        let k = id.0 as f64;
        v.0 = glam::DVec3::new((k * 1.3).sin(), (k * 2.1).cos(), (k * 0.7).sin()) * 0.01;
    }
    let energy = |sim: &mut flexdem::Simulation| {
        let p = sim.particles();
        let (t, r) = kinetic_energy(p.iter().map(|s| (s.velocity, s.angular_velocity, s.mass, 0.4 * s.mass * s.radius * s.radius)));
        let types = sim.world.resource::<BondTypes>().clone();
        let bonds: f64 = sim.world.query::<(&Bond, &BondState)>().iter(&sim.world).map(|(b, s)| elastic_energy(&types.params[b.kind as usize], &b.section, &s.loads)).sum();
        t + r + bonds
    };
    let e0 = energy(&mut sim);
    let (mut lo, mut hi) = (f64::INFINITY, 0.0f64);
    for block in 0..100 {
        sim.run_steps(1000, |_| {}).unwrap();
        let e = energy(&mut sim);
        lo = lo.min(e);
        hi = hi.max(e);
        if block == 99 {
            println!("dt {:.3e} s; energy after 1e5 steps {e:.4e} J, start {e0:.4e} J, range [{lo:.4e}, {hi:.4e}]", limit.dt);
        }
    }
    // Velocity Verlet's energy error at the limit oscillates but must not grow.
    assert!(hi < 1.25 * e0 && lo > 0.75 * e0, "energy left [{lo}, {hi}] around {e0}");
}


#[test]
fn step_three_times_the_limit_is_refused() {
    let (code, stderr) = flexdem(&["check", "tests/bad_scenarios/bond_dt_3x.ron"]);
    assert_eq!(code, 2);
    assert!(stderr.contains("bond_dt_3x.ron:4:13: error: the time step 5.0000e-5 s is above the bond stiffness limit 1.6714e-5 s (set by particle 1)"), "{stderr}");
}

#[test]
fn forced_unstable_step_stops_the_run_with_where_and_when() {
    let dir = std::env::temp_dir().join("flexdem-unstable-bond");
    let (code, stderr) = flexdem(&["run", "tests/unstable_bond_forced.ron", "--out", dir.to_str().unwrap()]);
    assert_eq!(code, 3, "{stderr}");
    assert!(stderr.contains("error: the state of particle 1 moved") && stderr.contains("more than the smallest radius 2.000e-2 m, at step 4 (t = 2.000000e-4 s)"), "{stderr}");
}

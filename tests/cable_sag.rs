//! A cable held at both ends with no pretension, loaded at mid-span, follows the cubic
//! load–sag law P ≈ 8 E A w³ / L³ (docs/physics.md §8).
//!
//! A bonded chain also resists bending: near the clamped ends and the load, over a length
//! l = √(EI/T) = (R_B/2)/√ε, the cable is stiffened, roughly by (1 − 2 l/L)^−3. A cable-like
//! chain therefore has a thin bond (R_B = 0.05 R, S_n raised to keep E A): l/L stays below
//! 0.5 %. With the law's own small-sag error (2 % high at w/L = 0.08), a 5 % band holds over
//! the range and fails on a wrong axial stiffness or a wrong carried normal.

mod common;
use common::*;
use std::f64::consts::PI;

const R: f64 = 0.01;
const L_B: f64 = 0.0202;
const S_N: f64 = 1e12;
const R_B: f64 = 0.05 * R;
const N: usize = 50; // bonds, L = N L_B

fn sag_under(p: f64) -> f64 {
    let mid = (N / 2) as f64 * L_B;
    let end = N as f64 * L_B;
    let m = 5000.0 * 4.0 / 3.0 * PI * R.powi(3);
    let k = S_N * PI * R_B * R_B;
    let dt = 0.05 / (k / m).sqrt();
    let mut sim = sim(&format!(
        "(name: \"sag\", solver: (dt: Fixed({dt}), duration: 3.0, damping: 40.0),
          materials: [(name: \"anchor\", density: 5000, youngs_modulus: 1e9, poisson: 0.2),
                      (name: \"cable\", density: 5000, youngs_modulus: 1e9, poisson: 0.2),
                      (name: \"mid\", density: 5000, youngs_modulus: 1e9, poisson: 0.2)],
          interactions: [(between: (\"cable\", \"cable\"), friction: 0.5, restitution: 0.5),
                         (between: (\"cable\", \"anchor\"), friction: 0.5, restitution: 0.5),
                         (between: (\"cable\", \"mid\"), friction: 0.5, restitution: 0.5),
                         (between: (\"anchor\", \"mid\"), friction: 0.5, restitution: 0.5)],
          bond_types: [(name: \"b\", s_n: {S_N}, s_t: {S_N}, radius: Scale(0.05))],
          auto_bonds: [(between: (\"anchor\", \"cable\"), contact_radius: {rc}, bond: \"b\"),
                       (between: (\"cable\", \"mid\"), contact_radius: {rc}, bond: \"b\")],
          generators: [
            (material: \"anchor\", motion: Fixed, layout: List([(position: (0, 0, 0), radius: {R}), (position: ({end}, 0, 0), radius: {R})])),
            (material: \"cable\", layout: Cable(points: [({L_B}, 0, 0), ({a}, 0, 0)], radius: {R}, spacing: {L_B}, bond: \"b\")),
            (material: \"cable\", layout: Cable(points: [({b}, 0, 0), ({c}, 0, 0)], radius: {R}, spacing: {L_B}, bond: \"b\")),
            (material: \"mid\", load: (0, 0, {load}), layout: List([(position: ({mid}, 0, 0), radius: {R})])),
          ])",
        rc = 0.6 * L_B,
        a = mid - L_B,
        b = mid + L_B,
        c = end - L_B,
        load = -p,
    ));
    let steps = sim.total_steps;
    sim.run_steps(steps, |_| {}).unwrap();
    let p = sim.particles();
    let mid_sphere = p.iter().find(|s| (s.position.x - mid).abs() < 0.5 * L_B).unwrap();
    assert!(mid_sphere.velocity.length() < 1e-3, "not settled: {:?}", mid_sphere.velocity);
    -mid_sphere.position.z
}

#[test]
fn mid_span_load_follows_the_cubic_sag_law() {
    let length = N as f64 * L_B;
    let ea = S_N * PI * R_B * R_B * L_B;
    for w_over_l in [0.04, 0.06, 0.08] {
        let w_target = w_over_l * length;
        let p = 8.0 * ea * w_target.powi(3) / length.powi(3);
        let w = sag_under(p);
        let p_cubic = 8.0 * ea * w.powi(3) / length.powi(3);
        let s = ((0.5 * length).powi(2) + w * w).sqrt();
        let p_exact = 2.0 * ea * (s - 0.5 * length) / (0.5 * length) * w / s;
        println!("P {p:.3} N: sag {w:.5} m (w/L {:.4}); cubic law gives {p_cubic:.3} N, two straight halves {p_exact:.3} N", w / length);
        assert!(rel(p_cubic, p) < 0.05, "w/L {w_over_l}: P {p} vs cubic {p_cubic}");
    }
}

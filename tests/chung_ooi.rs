//! Chung & Ooi (2011), Granular Matter 13:643–656, benchmark tests 1–4 (docs/physics.md §8).
//!
//! Every impact is resolved with at least ~300 steps per contact (dt = 1 % of the Rayleigh
//! step), so the integration error of peak force, overlap and duration is below 0.3 %;
//! the published values are given to 3–4 significant figures. Tolerances: 0.5 % against the
//! Hertz closed form, 1 % against the paper's numbers (which round the same closed form).

mod common;
use common::*;
use flexdem::Simulation;

fn two_spheres(e_mod: f64, nu: f64, rho: f64) -> Simulation {
    sim(&format!(
        "(name: \"co1\", solver: (dt: RayleighFraction(0.01), duration: 1e-3),
          materials: [(name: \"m\", density: {rho}, youngs_modulus: {e_mod}, poisson: {nu})],
          interactions: [(between: (\"m\", \"m\"), friction: 0.35, restitution: 1.0)],
          generators: [(material: \"m\", layout: List([
              (position: (-0.0101, 0, 0), radius: 0.01, velocity: (10, 0, 0)),
              (position: ( 0.0101, 0, 0), radius: 0.01, velocity: (-10, 0, 0))]))])"
    ))
}

/// `law`: `solver` fields of the contact law, e.g. `normal_force: Clipped`.
fn sphere_on_plane(r: f64, v: f64, e_mod: f64, nu: f64, rho: f64, e: f64, law: &str, angle_deg: f64, mu: f64) -> Simulation {
    let (s, c) = angle_deg.to_radians().sin_cos();
    sim(&format!(
        "(name: \"co\", solver: (dt: RayleighFraction(0.01), duration: 1.0, {law}),
          materials: [(name: \"m\", density: {rho}, youngs_modulus: {e_mod}, poisson: {nu}),
                      (name: \"rigid\", density: 1, youngs_modulus: 1e30, poisson: 0.3)],
          interactions: [(between: (\"m\", \"rigid\"), friction: {mu}, restitution: {e})],
          generators: [(material: \"m\", layout: List([(position: (0, 0, {z}), radius: {r}, velocity: ({vx}, 0, {vz}))]))],
          walls: [(material: \"rigid\", shape: Plane(point: (0, 0, 0), normal: (0, 0, 1)))])",
        z = r * 1.0001,
        vx = v * s,
        vz = -v * c,
    ))
}

#[test]
fn test1_head_on_impact_of_two_spheres() {
    // (E, ν, ρ, paper F_max N, t_c s, δ_max m)
    for (name, e_mod, nu, rho, f_paper, t_paper, d_paper) in [
        ("glass", 4.8e10, 0.20, 2800.0, 10.70e3, 40.3e-6, 274.1e-6),
        ("limestone", 2.0e10, 0.25, 2500.0, 7.11e3, 54.2e-6, 368.3e-6),
    ] {
        let r = impact(two_spheres(e_mod, nu, rho), false, 1e-3);
        let m = rho * 4.0 / 3.0 * std::f64::consts::PI * 1e-6;
        let e_star = e_mod / (2.0 * (1.0 - nu * nu));
        let (d, f, t) = hertz_impact(e_star, 0.005, m / 2.0, 20.0);
        println!("{name}: F {:.4e} (Hertz {f:.4e}, paper {f_paper:.4e}); t_c {:.4e} ({t:.4e}, {t_paper:.4e}); δ {:.4e} ({d:.4e}, {d_paper:.4e})", r.peak_force, r.duration, r.max_overlap);
        assert!(rel(r.peak_force, f) < 5e-3 && rel(r.peak_force, f_paper) < 1e-2, "{name} peak force");
        assert!(rel(r.duration, t) < 5e-3 && rel(r.duration, t_paper) < 1e-2, "{name} duration");
        assert!(rel(r.max_overlap, d) < 5e-3 && rel(r.max_overlap, d_paper) < 1e-2, "{name} overlap");
        assert!(rel(r.v_after.x.abs(), 10.0) < 1e-3, "{name}: e = 1 rebounds at the impact speed");
    }
}

#[test]
fn test2_sphere_on_a_rigid_plane() {
    for (name, e_mod, nu, rho, f_paper, t_paper, d_paper) in [
        ("Al alloy", 7.0e10, 0.30, 2699.0, 11.37e3, 731.6e-6, 49.7e-6),
        ("Mg alloy", 4.0e10, 0.35, 1800.0, 7.23e3, 767.0e-6, 52.1e-6),
    ] {
        let r = impact(sphere_on_plane(0.1, 0.2, e_mod, nu, rho, 1.0, "normal_force: Unclipped", 0.0, 0.0), true, 0.1);
        let m = rho * 4.0 / 3.0 * std::f64::consts::PI * 1e-3;
        let (d, f, t) = hertz_impact(e_mod / (1.0 - nu * nu), 0.1, m, 0.2);
        println!("{name}: F {:.4e} (Hertz {f:.4e}, paper {f_paper:.4e}); t_c {:.4e} ({t:.4e}, {t_paper:.4e}); δ {:.4e} ({d:.4e}, {d_paper:.4e})", r.peak_force, r.duration, r.max_overlap);
        assert!(rel(r.peak_force, f) < 5e-3 && rel(r.peak_force, f_paper) < 1e-2, "{name} peak force");
        assert!(rel(r.duration, t) < 5e-3 && rel(r.duration, t_paper) < 1e-2, "{name} duration");
        assert!(rel(r.max_overlap, d) < 5e-3 && rel(r.max_overlap, d_paper) < 1e-2, "{name} overlap");
    }
}

/// Rebound restitution of a normal impact at 3.9 m/s.
fn restitution(e_mod: f64, nu: f64, rho: f64, e: f64, clip: &str) -> f64 {
    let r = impact(sphere_on_plane(0.0025, 3.9, e_mod, nu, rho, e, &format!("normal_force: {clip}"), 0.0, 0.0), true, 0.01);
    r.v_after.z / 3.9
}

#[test]
fn test3_restitution_unclipped_equals_input() {
    // EDEM form (normal force not clipped): e_out = e_in exactly, up to the time step.
    for (name, e_mod, nu, rho) in [("Al oxide", 3.8e11, 0.23, 4000.0), ("cast iron", 1.0e11, 0.25, 7000.0)] {
        for e_in in [0.0, 0.2, 0.4, 0.6, 0.8, 1.0] {
            let e_out = restitution(e_mod, nu, rho, e_in, "Unclipped");
            println!("{name}: e_in {e_in} → e_out {e_out:.4}");
            assert!((e_out - e_in).abs() < 5e-3, "{name} e_in {e_in}: e_out {e_out}");
        }
    }
}

#[test]
fn test3_restitution_clipped_matches_the_integrated_law() {
    // With the total normal force clipped at zero, the rebound is livelier (docs/physics.md §1).
    for (e_in, expected) in [(0.1, 0.2527), (0.3, 0.3971), (0.5, 0.5503), (0.7, 0.7182), (0.9, 0.9020)] {
        let e_out = restitution(3.8e11, 0.23, 4000.0, e_in, "Clipped");
        println!("clipped: e_in {e_in} → e_out {e_out:.4} (expected {expected})");
        assert!((e_out - expected).abs() < 3e-3, "e_in {e_in}: e_out {e_out}, expected {expected}");
    }
}

#[test]
fn test4_oblique_impact_tangential_restitution() {
    let (mu, e, v, r) = (0.092, 0.98, 3.9, 0.0025);
    let paper = [(5.0, 0.948), (10.0, 0.687), (20.0, 0.616), (30.0, 0.684), (40.0, 0.781), (50.0, 0.845), (60.0, 0.893), (70.0, 0.932), (80.0, 0.966)];
    let (mut err, mut sum) = (0.0, 0.0);
    for (theta, e_t_paper) in paper {
        let res = impact(sphere_on_plane(r, v, 3.8e11, 0.23, 4000.0, e, "normal_force: Unclipped", theta, mu), true, 0.01);
        let (v_t, v_n) = (v * theta.to_radians().sin(), v * theta.to_radians().cos());
        let e_t = res.v_after.x / v_t;
        err += (e_t - e_t_paper).abs();
        sum += e_t_paper;
        println!("θ {theta:>4}°: e_t {e_t:.4} (paper {e_t_paper}), ω' {:.2} rad/s", res.w_after.y);
        if theta > 32.5 {
            // Gross sliding: closed forms (docs/physics.md §8). ω' is about +y for motion along +x.
            let e_t_slide = 1.0 - mu * (1.0 + e) / theta.to_radians().tan();
            let w_slide = 2.5 * mu * (1.0 + e) * v_n / r;
            assert!((e_t - e_t_slide).abs() < 5e-3, "θ {theta}: e_t {e_t} vs sliding {e_t_slide}");
            assert!(rel(res.w_after.y, w_slide) < 1e-2, "θ {theta}: ω' {} vs {w_slide}", res.w_after.y);
        }
    }
    println!("Σ|DEM − paper| / Σ|paper| = {:.3}", err / sum);
    assert!(err / sum < 0.10, "metric {}", err / sum);
}

/// Gross sliding at low restitution: the rebound tangential velocity of a sphere sliding
/// throughout the impact, against the rigid-body Coulomb result e_t = 1 − μ(1+e)/tan θ
/// (tangential impulse = μ × normal impulse; Stronge, Impact Mechanics, 2000, §5.2).
fn sliding_rebound(e: f64, theta: f64, law: &str) -> (f64, f64) {
    let (mu, v, r) = (0.092, 3.9, 0.0025);
    let res = impact(sphere_on_plane(r, v, 3.8e11, 0.23, 4000.0, e, law, theta, mu), true, 0.01);
    let e_t = res.v_after.x / (v * theta.to_radians().sin());
    (e_t, 1.0 - mu * (1.0 + e) / theta.to_radians().tan())
}

#[test]
fn gross_sliding_at_low_restitution_takes_mu_times_the_normal_impulse() {
    // The dashpot's impulse over a whole unclipped contact is zero, so bounding friction by
    // the elastic force gives μ × the normal impulse exactly; the integration error of the
    // rebound velocities at 1 % of the Rayleigh step is below 1e-3 (test 4 above).
    for e in [0.15, 0.5, 0.98] {
        for theta in [45.0, 60.0, 75.0] {
            let (e_t, closed) = sliding_rebound(e, theta, "friction_limit: Elastic");
            println!("e {e} θ {theta}°: e_t {e_t:.5}, closed form {closed:.5}");
            assert!((e_t - closed).abs() < 1e-3, "e {e} θ {theta}: e_t {e_t} vs {closed}");
        }
    }
}

#[test]
fn the_total_force_limits_add_the_attractive_impulse_to_friction() {
    // `PositiveTotal` (the default before 2026-12-17) bounds friction by max(F_n, 0) of the total unclipped force: the
    // tangential impulse exceeds μ × the normal impulse by μ × the attractive part's
    // impulse, invisible at e = 0.98, 3.4 % at e = 0.5 and about 12 % at e = 0.15.
    // LAMMPS' and LIGGGHTS' μ|F_n| counts the attractive part twice over: twice the excess.
    for (e, excess) in [(0.98, 0.0), (0.5, 0.034), (0.15, 0.12)] {
        for (limit, times) in [("PositiveTotal", 1.0), ("AbsoluteTotal", 2.0)] {
            let (e_t, closed) = sliding_rebound(e, 60.0, &format!("friction_limit: {limit}"));
            let measured = (1.0 - e_t) / (1.0 - closed) - 1.0;
            println!("e {e}, {limit}: tangential impulse {:.2} % above μ × the normal impulse", 100.0 * measured);
            assert!((measured - times * excess).abs() < 0.01 * times, "e {e}, {limit}: excess {measured}, expected {}", times * excess);
        }
    }
}

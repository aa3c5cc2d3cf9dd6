//! Kernel: the brake ring, an elasto-plastic slip element (energy dissipator of a flexible
//! barrier cable) between two particles i and j; 1-D along the line i→j, return mapping with
//! linear hardening (like Kratos' BrakingElement3D1N). Plain data, plain functions.
//!
//! Units SI (N, m, J). Elongation u = |x_j − x_i| − L0 (> 0 stretched); the slip u_p ≥ 0 is
//! the permanent elongation and never decreases; the tension f > 0 pulls i and j together.
//! - Trial f = k_e (u − u_p). A cable does not push: f ≤ 0 gives no force and no change.
//! - Yield surface f = f_y + k_h u_p. Beyond it the ring slips by
//!   Δu_p = (f − f_y − k_h u_p)/(k_e + k_h), which puts f back on the surface.
//! - The slip is capped at `stroke`: the ring then locks and stays elastic (k_e) about
//!   u_p = stroke, until f ≥ f_break (if given): it ruptures and carries nothing from then on.
//!
//! Energies: each slip increment dissipates (f_y + k_h (u_p,old + u_p,new)/2) Δu_p, the exact
//! ∫F du_p for linear hardening, so Σ = f_y u_p + k_h u_p²/2 whatever the step size. The
//! elastic energy held is ½ k_e (u − u_p)² for u > u_p, else 0. At rupture that elastic
//! energy vanishes (neither kinetic nor dissipated): an energy balance must book the last
//! intact call's `elastic_energy` as released.

use glam::DVec3;

/// Material of one brake ring.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct BrakeRingParams {
    /// Elastic stiffness k_e, N/m (> 0).
    pub k_e: f64,
    /// Activation force f_y: the tension at which slip starts, N.
    pub f_y: f64,
    /// Hardening k_h: yield-force increase per metre of slip, N/m.
    pub k_h: f64,
    /// Maximum slip (stroke), m; reaching it locks the ring.
    pub stroke: f64,
    /// Breaking force after lock-up, N; `None`: stays elastic for ever after lock-up.
    pub f_break: Option<f64>,
}

/// History of one brake ring, updated by [`brake_ring`].
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct BrakeRingState {
    /// Unstressed length L0 of the element, m (≥ 0).
    pub rest_length: f64,
    /// Slip u_p: permanent elongation, m (0 ≤ u_p ≤ stroke).
    pub slip: f64,
    /// Cumulative dissipated energy, J.
    pub dissipated: f64,
    /// Whether the slip has reached the stroke (elastic from then on).
    pub locked: bool,
    /// Whether the ring has ruptured (no force from then on).
    pub broken: bool,
}

impl BrakeRingState {
    /// A fresh ring of unstressed length `rest_length` (m, ≥ 0): no slip, intact, not locked.
    pub fn new(rest_length: f64) -> Self {
        Self { rest_length, slip: 0.0, dissipated: 0.0, locked: false, broken: false }
    }
}

/// Result of one brake-ring evaluation.
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct BrakeRingForce {
    /// Force on particle i, N: pulls i toward j (particle j receives the opposite).
    pub force_on_i: DVec3,
    /// Tension f ≥ 0, N.
    pub tension: f64,
    /// Energy dissipated by slip during this call, J.
    pub dissipated: f64,
    /// Elastic energy held after this call, ½ k_e (u − u_p)² (0 when slack or broken), J.
    pub elastic_energy: f64,
}

/// Evaluates the brake ring between particles at `x_i` and `x_j` (m) and updates `s`.
///
/// Coincident particles give zero force (no NaN): with L0 ≥ 0 they are never in tension.
pub fn brake_ring(
    p: &BrakeRingParams,
    s: &mut BrakeRingState,
    x_i: DVec3,
    x_j: DVec3,
) -> BrakeRingForce {
    if s.broken {
        return BrakeRingForce::default();
    }
    let d = x_j - x_i;
    let u = d.length() - s.rest_length;
    let mut f = p.k_e * (u - s.slip);
    if f <= 0.0 {
        return BrakeRingForce::default(); // slack: the cable does not push
    }

    let mut dissipated = 0.0;
    let yield_force = p.f_y + p.k_h * s.slip;
    if !s.locked && f > yield_force {
        let old = s.slip;
        let mut new = old + (f - yield_force) / (p.k_e + p.k_h);
        if new >= p.stroke {
            new = p.stroke;
            s.locked = true;
        }
        // Trapezoid of the (linear) yield force over the increment: exact ∫F du_p.
        dissipated = (p.f_y + 0.5 * p.k_h * (old + new)) * (new - old);
        s.slip = new;
        s.dissipated += dissipated;
        f = p.k_e * (u - new);
    }

    // Only a locked ring can break: before lock-up the tension is capped by f_y + k_h·stroke.
    if s.locked && p.f_break.is_some_and(|f_b| f >= f_b) {
        s.broken = true;
        return BrakeRingForce { dissipated, ..Default::default() };
    }
    BrakeRingForce {
        force_on_i: f * d.normalize_or_zero(),
        tension: f,
        dissipated,
        elastic_energy: 0.5 * f * f / p.k_e, // = ½ k_e (u − u_p)²
    }
}

/// Critical time step of the ring's spring between masses `m_i` and `m_j` (kg), s:
/// the two-mass oscillator has ω = √(k_e (1/m_i + 1/m_j)) and central differences are
/// stable for dt < 2/ω. Returns 2/ω itself; the caller applies its safety fraction.
///
/// A fixed anchor is passed as `f64::INFINITY`: ω reduces to √(k_e/m) of the free mass.
/// Two infinite masses (or k_e = 0) give an infinite bound. The plastic tangent
/// k_e k_h/(k_e + k_h) is softer than k_e, so k_e bounds every branch.
pub fn time_step_bound(k_e: f64, m_i: f64, m_j: f64) -> f64 {
    2.0 / (k_e * (1.0 / m_i + 1.0 / m_j)).sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;

    const P: BrakeRingParams =
        BrakeRingParams { k_e: 5.0e6, f_y: 50.0e3, k_h: 2.0e5, stroke: 0.5, f_break: None };
    const L0: f64 = 1.5;
    const X_I: DVec3 = DVec3::new(0.3, 4.0, -1.0);
    /// Exact arithmetic up to rounding: 1e-12 of the quantity's scale.
    const TOL: f64 = 1e-12;

    fn dir() -> DVec3 {
        DVec3::new(2.0, -1.0, 2.0) / 3.0
    }

    /// Places j so that the elongation is `u`, and evaluates the ring.
    fn pull(p: &BrakeRingParams, s: &mut BrakeRingState, u: f64) -> BrakeRingForce {
        brake_ring(p, s, X_I, X_I + (L0 + u) * dir())
    }

    fn assert_close(a: f64, b: f64, scale: f64) {
        assert!((a - b).abs() <= TOL * scale, "{a} vs {b} (scale {scale})");
    }

    /// Monotonic loading from the current state to `u_end` in `n` equal increments;
    /// returns the sum of the per-call dissipation.
    fn ramp(p: &BrakeRingParams, s: &mut BrakeRingState, u_end: f64, n: usize) -> f64 {
        (1..=n).map(|k| pull(p, s, u_end * k as f64 / n as f64).dissipated).sum()
    }

    /// u_p for monotonic loading to u (before the stroke).
    fn slip_closed_form(u: f64) -> f64 {
        ((P.k_e * u - P.f_y) / (P.k_e + P.k_h)).max(0.0)
    }

    #[test]
    fn elastic_below_activation() {
        let mut s = BrakeRingState::new(L0);
        let u = 0.8 * P.f_y / P.k_e;
        let r = pull(&P, &mut s, u);
        assert_close(r.tension, P.k_e * u, P.f_y);
        assert!((r.force_on_i - P.k_e * u * dir()).length() <= TOL * P.f_y);
        assert_close(r.elastic_energy, 0.5 * P.k_e * u * u, P.f_y * u);
        assert_eq!((s.slip, s.dissipated, r.dissipated), (0.0, 0.0, 0.0));
        assert!(!s.locked && !s.broken);
    }

    #[test]
    fn hardening_plateau_follows_closed_form() {
        let mut s = BrakeRingState::new(L0);
        let n = 3000;
        for k in 1..=n {
            let u = 0.3 * k as f64 / n as f64;
            let r = pull(&P, &mut s, u);
            assert_close(s.slip, slip_closed_form(u), L0);
            if s.slip > 0.0 {
                assert_close(r.tension, P.f_y + P.k_h * s.slip, P.f_y);
            } else {
                assert_close(r.tension, P.k_e * u, P.f_y);
            }
        }
        assert!(s.slip > 0.25 && !s.locked);
    }

    #[test]
    fn unloading_along_elastic_slope_keeps_slip() {
        let mut s = BrakeRingState::new(L0);
        let u1 = 0.2;
        let f1 = pull(&P, &mut s, u1).tension;
        let slip = s.slip;
        for du in [1e-3, 5e-3, 1e-2] {
            let r = pull(&P, &mut s, u1 - du);
            assert_close(r.tension, f1 - P.k_e * du, P.f_y);
            assert_eq!(r.dissipated, 0.0);
            assert_eq!(s.slip, slip);
        }
        assert_close(pull(&P, &mut s, slip).tension, 0.0, P.f_y);
        // Reloading to u1 is elastic up to the old tension, without new slip.
        assert_close(pull(&P, &mut s, u1).tension, f1, P.f_y);
        assert_close(s.slip, slip, L0);
    }

    #[test]
    fn dissipation_is_integral_of_yield_force() {
        let u = 0.3;
        let up = slip_closed_form(u);
        let closed = P.f_y * up + 0.5 * P.k_h * up * up;

        let mut small = BrakeRingState::new(L0);
        let sum = ramp(&P, &mut small, u, 3000);
        assert_close(sum, closed, closed);
        assert_close(small.dissipated, closed, closed);

        let mut big = BrakeRingState::new(L0);
        let one = pull(&P, &mut big, u).dissipated;
        assert_close(one, closed, closed);
        assert_close(big.slip, small.slip, L0);
        assert_close(big.dissipated, small.dissipated, closed);
    }

    #[test]
    fn locks_at_stroke_then_elastic_then_breaks() {
        let stroke = 0.1;
        let p = BrakeRingParams { stroke, ..P };
        let mut s = BrakeRingState::new(L0);
        ramp(&p, &mut s, 0.2, 2000); // the stroke is reached at u = 0.114
        assert!(s.locked && !s.broken);
        assert_eq!(s.slip, stroke);
        assert_close(s.dissipated, p.f_y * stroke + 0.5 * p.k_h * stroke * stroke, p.f_y * L0);
        let (fa, fb) = (pull(&p, &mut s, 0.15).tension, pull(&p, &mut s, 0.5).tension);
        assert_close(fa, p.k_e * (0.15 - stroke), p.f_y);
        assert_close((fb - fa) / 0.35, p.k_e, p.k_e);
        assert_eq!(s.slip, stroke); // no f_break: elastic at any tension

        let f_break = 200.0e3; // reached at u = stroke + f_break/k_e = 0.14
        let p = BrakeRingParams { f_break: Some(f_break), ..p };
        let mut s = BrakeRingState::new(L0);
        ramp(&p, &mut s, 0.139, 1390);
        let r = pull(&p, &mut s, 0.139);
        assert!(!s.broken);
        assert_close(r.tension, p.k_e * (0.139 - stroke), p.f_y);
        assert!(r.tension < f_break);
        let r = pull(&p, &mut s, 0.141);
        assert!(s.broken);
        assert_eq!(r, BrakeRingForce::default());
        for u in [0.12, 0.3, 1.0] {
            assert_eq!(pull(&p, &mut s, u), BrakeRingForce::default());
        }

        // f_break applies only after lock-up: a lower value does not stop the slip.
        let p = BrakeRingParams { f_break: Some(0.5 * p.f_y), ..p };
        let mut s = BrakeRingState::new(L0);
        let r = pull(&p, &mut s, 0.05);
        assert!(!s.broken && !s.locked);
        assert_close(r.tension, p.f_y + p.k_h * s.slip, p.f_y);
    }

    #[test]
    fn no_force_in_compression() {
        let mut s = BrakeRingState::new(L0);
        assert_eq!(pull(&P, &mut s, -0.1), BrakeRingForce::default());
        assert_eq!(s, BrakeRingState::new(L0));

        pull(&P, &mut s, 0.2);
        let before = s;
        for u in [before.slip - 0.01, 0.0, -0.1] {
            assert_eq!(pull(&P, &mut s, u), BrakeRingForce::default());
            assert_eq!(s, before);
        }
    }

    #[test]
    fn coincident_particles_give_zero_force() {
        for l0 in [L0, 0.0] {
            let mut s = BrakeRingState::new(l0);
            let r = brake_ring(&P, &mut s, X_I, X_I);
            assert_eq!(r, BrakeRingForce::default());
            assert!(r.force_on_i.is_finite());
            assert_eq!(s, BrakeRingState::new(l0));
        }
    }

    #[test]
    fn time_step_bound_matches_two_mass_oscillator() {
        let (k, m1, m2): (f64, f64, f64) = (5.0e6, 2.0, 3.0);
        let expected = 2.0 / (k * (1.0 / m1 + 1.0 / m2)).sqrt();
        assert_close(time_step_bound(k, m1, m2), expected, expected);
        assert_close(time_step_bound(k, m1, m1), 2.0 * (m1 / (2.0 * k)).sqrt(), expected);
        let anchored = 2.0 * (m1 / k).sqrt();
        assert_close(time_step_bound(k, m1, f64::INFINITY), anchored, anchored);
        assert_close(time_step_bound(k, f64::INFINITY, m1), anchored, anchored);
        assert_eq!(time_step_bound(k, f64::INFINITY, f64::INFINITY), f64::INFINITY);
    }
}

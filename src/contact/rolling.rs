//! Rolling resistance: two models, one per scene (`solver.rolling_model`).
//!
//! - `ConstantTorque` (EDEM's "type A"): each contact adds the constant directional torque
//!   τ_i = −μ_r F_n R_i ω̂_i to each of its spheres. It has no state, and it reverses a slow
//!   spin every step: below one step's α Δt the torque overshoots, so a pile at rest chatters
//!   and its results depend on Δt (docs/error_vs_runtime.md §4).
//! - `ElasticPlastic` (Ai et al. 2011 "type C", LIGGGHTS' `epsd2`): a rolling spring per
//!   contact, M += k_r (ω_i − ω_j)_t Δt with k_r = S_t R_r², limited to μ_r F_n R_r, torque −M
//!   on i and +M on j. R_r = R* between particles, the particle's R against a wall. At rest the
//!   spring holds a pile without chatter; a sphere rolling on a wall meets μ_r F_n R, as with
//!   `ConstantTorque` (tests/rolling_friction.rs). Between two equal spheres its limit is half
//!   of `ConstantTorque`'s per sphere (R* = R/2), as in LIGGGHTS.

use super::hertz_mindlin::ContactPoint;
use super::ContactLaw;
use crate::world::material::PairCoefficients;
use glam::DVec3;

/// Which rolling resistance acts where an interaction has μ_r > 0.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Deserialize, serde::Serialize)]
pub enum RollingModel {
    /// EDEM's constant directional torque (the default, as in the reference study).
    #[default]
    ConstantTorque,
    /// A rolling spring with a plastic limit (Ai et al. 2011, LIGGGHTS `epsd2`).
    ElasticPlastic,
}

/// The constant directional torque on a sphere of radius `r` spinning at `w` from a summed
/// load Σ μ_r F_n, N·m.
#[inline]
pub fn rolling_torque(load: f64, r: f64, w: DVec3) -> DVec3 {
    let speed = w.length();
    if load > 0.0 && speed > 0.0 { -(load * r / speed) * w } else { DVec3::ZERO }
}

/// Power dissipated by the constant directional torque on one sphere of radius `r`
/// (direction from the mid-step spin `w_half`, working at the end-of-step spin `w_now`), W.
#[inline]
pub fn rolling_dissipation(mu_r: f64, normal: f64, r: f64, w_half: DVec3, w_now: DVec3) -> f64 {
    if w_half == DVec3::ZERO { 0.0 } else { mu_r * normal.max(0.0) * r * w_half.normalize().dot(w_now) }
}

/// A contact's rolling spring: stiffness k_r = S_t R_r², N·m/rad, and limit μ_r F_n R_r, N·m
/// (its F_n is the one that bounds friction, `law.friction_limit`).
#[derive(Clone, Copy, Debug)]
pub struct RollingSpring {
    /// k_r, N·m/rad.
    pub stiffness: f64,
    /// Largest moment, N·m.
    pub limit: f64,
}

impl RollingSpring {
    /// The spring of a contact with effective radius `r_star`, overlap `delta_n`, total
    /// normal force `normal` (compression positive) and rolling radius `r_roll`.
    #[inline]
    pub fn of(c: &PairCoefficients, law: &ContactLaw, r_star: f64, delta_n: f64, normal: f64, r_roll: f64) -> Self {
        let sqrt_rd = (r_star * delta_n).sqrt();
        let elastic = (4.0 / 3.0) * c.e_star * sqrt_rd * delta_n;
        RollingSpring {
            stiffness: 8.0 * c.g_star * sqrt_rd * r_roll * r_roll,
            limit: (law.friction_cap(c.rolling_friction, elastic, normal) * r_roll).max(0.0),
        }
    }

    /// The spring of contact `p` (as [`super::hertz_mindlin`] saw it) with normal force
    /// `normal`.
    #[inline]
    pub fn at(c: &PairCoefficients, law: &ContactLaw, p: &ContactPoint, normal: f64, r_roll: f64) -> Self {
        Self::of(c, law, p.r_star, p.delta_n, normal, r_roll)
    }

    /// Updates the moment `moment` (N·m; the torque on j, i receives −M) with the relative
    /// spin `w_rel` = ω_i − ω_j over one step about the contact normal `n`, and returns it.
    /// The moment is first turned into the current tangent plane (its length kept), as the
    /// tangential history is; a spin about `n` is not rolling and leaves it alone.
    #[inline]
    pub fn update(&self, n: DVec3, w_rel: DVec3, moment: &mut DVec3, dt: f64) -> DVec3 {
        let old_len2 = moment.length_squared();
        if old_len2 > 0.0 {
            let projected = *moment - moment.dot(n) * n;
            let new_len2 = projected.length_squared();
            *moment = if new_len2 > 0.0 { projected * (old_len2 / new_len2).sqrt() } else { DVec3::ZERO };
        }
        *moment += (self.stiffness * dt) * (w_rel - w_rel.dot(n) * n);
        *moment = moment.clamp_length_max(self.limit);
        *moment
    }

    /// Energy held by the spring at `moment`, |M|² / (2 k_r), J.
    #[inline]
    pub fn energy(&self, moment: DVec3) -> f64 {
        if self.stiffness > 0.0 { 0.5 * moment.length_squared() / self.stiffness } else { 0.0 }
    }

    /// Power it dissipates, W: at its limit it slips and M · ω_rel (at the end-of-step
    /// relative spin `w_rel_now`) is lost; below it the work goes into the spring.
    #[inline]
    pub fn dissipation(&self, moment: DVec3, w_rel_now: DVec3) -> f64 {
        if moment != DVec3::ZERO && moment.length() >= self.limit * (1.0 - 1e-9) { moment.dot(w_rel_now).max(0.0) } else { 0.0 }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::world::material::{InteractionProps, Material};

    fn coeffs(mu_r: f64) -> PairCoefficients {
        let m = Material::new("m", 2500.0, Some(1e9), None, 0.25);
        PairCoefficients::new(&m, &m, InteractionProps { friction: 0.5, rolling_friction: mu_r, restitution: 0.5 })
    }

    fn point(delta_n: f64) -> ContactPoint {
        ContactPoint { n: DVec3::Z, delta_n, r_star: 0.05, m_star: 1.0, v_rel: DVec3::ZERO, v_damp: DVec3::ZERO }
    }

    #[test]
    fn the_spring_grows_by_k_r_times_the_rolling_angle_and_stops_at_its_limit() {
        let (c, law) = (coeffs(0.1), ContactLaw::default());
        let normal = (4.0 / 3.0) * c.e_star * (0.05f64 * 1e-5).sqrt() * 1e-5;
        let k_r = 8.0 * c.g_star * (0.05f64 * 1e-5).sqrt() * 0.05 * 0.05;
        let limit = 0.1 * normal * 0.05;
        let spring = RollingSpring::at(&c, &law, &point(1e-5), normal, 0.05);
        let mut m = DVec3::ZERO;
        // A twist about n is not rolling: it leaves the spring alone.
        let got = spring.update(DVec3::Z, DVec3::new(1e-3, 0.0, 5.0), &mut m, 1e-6);
        assert!((got.x - k_r * 1e-9).abs() < 1e-12 * k_r * 1e-9 && got.z == 0.0, "{got}");
        let mut m = DVec3::ZERO;
        let got = spring.update(DVec3::Z, DVec3::X, &mut m, 1.0);
        assert!((got.length() - limit).abs() < 1e-12 * limit, "{} vs {limit}", got.length());
        assert_eq!(spring.dissipation(got, DVec3::X), limit, "at its limit it slips");
        let half = got * 0.5;
        assert_eq!(spring.dissipation(half, DVec3::X), 0.0, "below it, it holds");
        let e = spring.energy(half);
        assert!((e - 0.5 * half.length_squared() / k_r).abs() < 1e-12 * e);
    }

    #[test]
    fn the_moment_is_turned_into_the_tangent_plane() {
        let (c, law) = (coeffs(1e9), ContactLaw::default());
        let p = point(1e-5);
        let n = DVec3::new(0.0, 0.6, 0.8);
        let mut m = DVec3::new(0.0, 1e-6, 0.0);
        RollingSpring::at(&c, &law, &p, 1.0, 0.05).update(n, DVec3::ZERO, &mut m, 1e-6);
        assert!(m.dot(n).abs() < 1e-20 && (m.length() - 1e-6).abs() < 1e-18, "{m}");
    }
}

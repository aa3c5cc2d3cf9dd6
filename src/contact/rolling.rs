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
//!   of `ConstantTorque`'s per sphere (R* = R/2), as in LIGGGHTS. A twisting spring
//!   (Marshall 2009, as LAMMPS' `twisting marshall`) opposes the spin about the normal, which
//!   `epsd2` leaves free: without it a sphere at rest on a floor spins on for ever.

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
    /// Rolling and twisting springs with plastic limits (Ai et al. 2011, LIGGGHTS `epsd2`;
    /// Marshall 2009, LAMMPS `twisting marshall`).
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

/// The moments an elastic-plastic contact holds: rolling (in the tangent plane) and twisting
/// (about the normal), the torques on its second sphere (the first receives the opposite).
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct ContactMoments {
    /// Rolling moment M_r, N·m.
    pub rolling: DVec3,
    /// Twisting moment m_t along the contact normal, N·m.
    pub twist: f64,
}

/// A contact's rolling and twisting springs (`ElasticPlastic`).
///
/// Rolling (Ai et al. 2011, LIGGGHTS' `epsd2`): k_r = S_t R_r², limit μ_r F_n R_r.
/// Twisting (Marshall 2009, LAMMPS' `twisting marshall`): the friction over the contact
/// patch of radius a = √(R* δ), k_t = ½ S_t a², damping η_t = ½ c_t a² (c_t the tangential
/// dashpot's), limit ⅔ a μ_s F_n; without the damping a stopped spin would ring on in the
/// spring for ever. F_n is the force that bounds friction (`law.friction_limit`).
#[derive(Clone, Copy, Debug)]
pub struct SpinSprings {
    /// k_r, N·m/rad.
    pub rolling_stiffness: f64,
    /// Largest rolling moment, N·m.
    pub rolling_limit: f64,
    /// k_t, N·m/rad.
    pub twist_stiffness: f64,
    /// Largest twisting moment, N·m.
    pub twist_limit: f64,
    /// η_t, N·m·s/rad.
    pub twist_damping: f64,
}

impl SpinSprings {
    /// The springs of contact `p` (as [`super::hertz_mindlin`] saw it: its overlap,
    /// effective radius and mass) with total normal force `normal` (compression positive)
    /// and rolling radius `r_roll`.
    #[inline]
    pub fn at(c: &PairCoefficients, law: &ContactLaw, p: &ContactPoint, normal: f64, r_roll: f64) -> Self {
        let a = (p.r_star * p.delta_n).sqrt();
        let elastic = (4.0 / 3.0) * c.e_star * a * p.delta_n;
        let s_t = 8.0 * c.g_star * a;
        SpinSprings {
            rolling_stiffness: s_t * r_roll * r_roll,
            rolling_limit: (law.friction_cap(c.rolling_friction, elastic, normal) * r_roll).max(0.0),
            twist_stiffness: 0.5 * s_t * a * a,
            twist_limit: (law.friction_cap(c.friction, elastic, normal) * (2.0 / 3.0) * a).max(0.0),
            twist_damping: 0.5 * c.damping_factor * (s_t * p.m_star).sqrt() * a * a,
        }
    }

    /// Updates the moments with the relative spin `w_rel` = ω_i − ω_j over one step about the
    /// contact normal `n`, and returns the torque on j (i receives its opposite). The rolling
    /// moment is first turned into the current tangent plane (its length kept), as the
    /// tangential history is; each moment is held at its limit while it slips (the twist's
    /// spring and damper together, the spring then holding the limit alone).
    #[inline]
    pub fn update(&self, n: DVec3, w_rel: DVec3, m: &mut ContactMoments, dt: f64) -> DVec3 {
        let old_len2 = m.rolling.length_squared();
        if old_len2 > 0.0 {
            let projected = m.rolling - m.rolling.dot(n) * n;
            let new_len2 = projected.length_squared();
            m.rolling = if new_len2 > 0.0 { projected * (old_len2 / new_len2).sqrt() } else { DVec3::ZERO };
        }
        let w_n = w_rel.dot(n);
        m.rolling = (m.rolling + (self.rolling_stiffness * dt) * (w_rel - w_n * n)).clamp_length_max(self.rolling_limit);
        m.twist += self.twist_stiffness * dt * w_n;
        let mut twist = m.twist + self.twist_damping * w_n;
        if twist.abs() > self.twist_limit {
            twist = self.twist_limit.copysign(twist);
            m.twist = twist;
        }
        m.rolling + twist * n
    }

    /// Energy the springs hold, |M_r|² / (2 k_r) + m_t² / (2 k_t), J.
    #[inline]
    pub fn energy(&self, m: &ContactMoments) -> f64 {
        let held = |moment2: f64, k: f64| if k > 0.0 { 0.5 * moment2 / k } else { 0.0 };
        held(m.rolling.length_squared(), self.rolling_stiffness) + held(m.twist * m.twist, self.twist_stiffness)
    }

    /// Power they dissipate, W, from the relative spin the step's torque saw (`w_rel`, mid
    /// step) and the one it works at (`w_rel_now`, end of step): a spring at its limit slips
    /// and its moment times the spin is lost; below it the work goes into the spring, and
    /// the twist's damper takes η_t w_n w_n'.
    #[inline]
    pub fn dissipation(&self, m: &ContactMoments, n: DVec3, w_rel: DVec3, w_rel_now: DVec3) -> f64 {
        let slipping = |moment: f64, limit: f64| moment != 0.0 && moment >= limit * (1.0 - 1e-9);
        let mut power = 0.0;
        if slipping(m.rolling.length(), self.rolling_limit) {
            power += m.rolling.dot(w_rel_now).max(0.0);
        }
        let w_n_now = w_rel_now.dot(n);
        if slipping(m.twist.abs(), self.twist_limit) {
            power += (m.twist * w_n_now).max(0.0);
        } else {
            power += self.twist_damping * w_rel.dot(n) * w_n_now;
        }
        power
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

    fn undamped(c: &PairCoefficients, law: &ContactLaw, normal: f64) -> SpinSprings {
        SpinSprings { twist_damping: 0.0, ..SpinSprings::at(c, law, &point(1e-5), normal, 0.05) }
    }

    #[test]
    fn the_springs_grow_by_their_stiffness_times_the_angle_and_stop_at_their_limits() {
        let (c, law) = (coeffs(0.1), ContactLaw::default());
        let a = (0.05f64 * 1e-5).sqrt();
        let normal = (4.0 / 3.0) * c.e_star * a * 1e-5;
        let s_t = 8.0 * c.g_star * a;
        let (k_r, k_t) = (s_t * 0.05 * 0.05, 0.5 * s_t * a * a);
        let (rolling_limit, twist_limit) = (0.1 * normal * 0.05, 0.5 * normal * 2.0 / 3.0 * a);
        let springs = undamped(&c, &law, normal);
        let mut m = ContactMoments::default();
        let got = springs.update(DVec3::Z, DVec3::new(1e-3, 0.0, 2e-3), &mut m, 1e-6);
        assert!((m.rolling.x - k_r * 1e-9).abs() < 1e-12 * k_r * 1e-9 && m.rolling.z == 0.0, "{m:?}");
        assert!((m.twist - k_t * 2e-9).abs() < 1e-12 * k_t * 2e-9, "{m:?}");
        assert_eq!(got, m.rolling + m.twist * DVec3::Z);
        let mut m = ContactMoments::default();
        springs.update(DVec3::Z, DVec3::new(1.0, 0.0, -1.0), &mut m, 1.0);
        assert!((m.rolling.length() - rolling_limit).abs() < 1e-12 * rolling_limit, "{} vs {rolling_limit}", m.rolling.length());
        assert!((m.twist + twist_limit).abs() < 1e-12 * twist_limit, "{} vs {twist_limit}", m.twist);
        let power = springs.dissipation(&m, DVec3::Z, DVec3::new(1.0, 0.0, -1.0), DVec3::new(1.0, 0.0, -1.0));
        assert!((power - rolling_limit - twist_limit).abs() < 1e-12 * power, "at their limits they slip");
        let half = ContactMoments { rolling: m.rolling * 0.5, twist: m.twist * 0.5 };
        assert_eq!(springs.dissipation(&half, DVec3::Z, DVec3::X, DVec3::X), 0.0, "below them, they hold");
        let e = springs.energy(&half);
        let expected = 0.5 * half.rolling.length_squared() / k_r + 0.5 * half.twist * half.twist / k_t;
        assert!((e - expected).abs() < 1e-12 * e);
    }

    #[test]
    fn the_rolling_moment_is_turned_into_the_tangent_plane() {
        let (c, law) = (coeffs(1e9), ContactLaw::default());
        let n = DVec3::new(0.0, 0.6, 0.8);
        let mut m = ContactMoments { rolling: DVec3::new(0.0, 1e-6, 0.0), twist: 0.0 };
        undamped(&c, &law, 1.0).update(n, DVec3::ZERO, &mut m, 1e-6);
        assert!(m.rolling.dot(n).abs() < 1e-20 && (m.rolling.length() - 1e-6).abs() < 1e-18, "{m:?}");
    }
}

//! The Hertz-Mindlin no-slip contact law, EDEM form (docs/physics.md §1). Plain functions on
//! plain data: the particle–particle and particle–wall systems both call [`hertz_mindlin`].

use crate::world::material::PairCoefficients;
use glam::DVec3;

/// Geometry and kinematics of one contact, as seen from body i.
#[derive(Clone, Copy, Debug)]
pub struct ContactPoint {
    /// Unit normal from i towards j (or towards the wall).
    pub n: DVec3,
    /// Overlap δ_n > 0, m.
    pub delta_n: f64,
    /// Effective radius R*, m.
    pub r_star: f64,
    /// Effective mass m*, kg.
    pub m_star: f64,
    /// Velocity of j's surface at the contact point relative to i's surface, m/s: the
    /// half-step velocity, whose Δt-multiple is the step's tangential displacement.
    pub v_rel: DVec3,
    /// The same relative velocity as the dashpots see it: `v_rel`, or the velocity
    /// predicted at the step's end (`world::kicks`), m/s.
    pub v_damp: DVec3,
}

/// Result of one contact evaluation.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ContactForce {
    /// Total force on body i, N (body j receives the opposite).
    pub force_on_i: DVec3,
    /// Total normal force, compression positive, N (it also bounds the rolling resistance).
    pub normal: f64,
}

/// Whether the total normal force may become attractive at the end of a damped contact.
///
/// EDEM does not clip: then the rebound restitution equals the input e exactly. With
/// clipping at zero, e_out is larger (0.1 → 0.2527, …, docs/physics.md §1).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Deserialize)]
pub enum NormalForceClip {
    /// Spring plus dashpot, unclipped (EDEM; e_out = e_in).
    #[default]
    Unclipped,
    /// Total normal force clipped at zero (no attraction).
    Clipped,
}

/// What the tangential spring holds while the contact slides.
///
/// `Cap` (the default, as flexdem always did): the spring alone is reset to the Coulomb cap
/// μ F_n, in the direction of the capped total force (spring + dashpot). `CapLessDashpot`
/// (LAMMPS' `gran/hertz/history` and `granular`): the spring is reset so that spring +
/// dashpot equal the cap, and, unlike LAMMPS, never to more than the cap (where the dashpot
/// opposes the spring, or alone exceeds the cap early in a contact, LAMMPS' reset is longer
/// than the cap and creates energy: in Chung & Ooi test 6 flexdem's energy watch stopped it,
/// tests/chung_ooi_5_8.rs). With dashpots the two converge to different limits, `Cap`
/// slowly: sweeps of Chung & Ooi test 4 in the micro-slip range (docs/error_vs_runtime.md §2)
/// give the rebound spin 1.4 % off at 1 % of the Rayleigh step with `Cap`, 0.056 % with
/// `CapLessDashpot`, and second order with `CapLessDashpot` and predicted dashpot velocities;
/// but `Cap` is closer to the paper's micro-slip curves of tests 6 and 8, so it stays the default.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Deserialize, serde::Serialize)]
pub enum SlidingSpring {
    /// The spring alone equals the cap.
    #[default]
    Cap,
    /// Spring plus tangential dashpot equal the cap.
    CapLessDashpot,
}

/// Which normal force bounds the tangential force: |F_t| ≤ μ_s × it.
///
/// A damped contact that is not clipped ends with an attractive total normal force, and
/// its dashpot's impulse over the whole contact is zero (c_n depends on δ only, so
/// ∫ c_n(δ) dδ vanishes from δ = 0 back to 0): the elastic force alone carries the normal
/// impulse m*(1+e)v. `Elastic` therefore gives a sliding impact the rigid-body Coulomb
/// result, tangential impulse = μ × normal impulse, at any e; `PositiveTotal` adds μ × the
/// attractive part's impulse (3.4 % more at e = 0.5, 12 % at e = 0.15). With a clipped
/// normal force both act on the clipped force (its impulse is the normal impulse).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Deserialize, serde::Serialize)]
pub enum FrictionLimit {
    /// μ × max(total normal force, 0): the cap flexdem used before.
    PositiveTotal,
    /// μ × the Hertz elastic force (or the clipped total force when clipping): the default.
    #[default]
    Elastic,
    /// μ × |total normal force|, attraction included (LAMMPS' `granular` and LIGGGHTS'
    /// `tangential history`): for comparisons with those codes.
    AbsoluteTotal,
}

/// The options of the contact law, one value per scene (`solver` section).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct ContactLaw {
    /// Whether the total normal force may become attractive.
    pub normal_force: NormalForceClip,
    /// What the tangential spring holds while the contact slides.
    pub sliding_spring: SlidingSpring,
    /// Which normal force bounds the tangential force.
    pub friction_limit: FrictionLimit,
}

impl ContactLaw {
    /// The Coulomb cap μ_s × the bounding normal force, from the spring force `elastic`
    /// and the total force `total` (both compression positive), N.
    #[inline]
    pub fn friction_cap(&self, friction: f64, elastic: f64, total: f64) -> f64 {
        match (self.friction_limit, self.normal_force) {
            (FrictionLimit::Elastic, NormalForceClip::Unclipped) => friction * elastic,
            (FrictionLimit::AbsoluteTotal, _) => friction * total.abs(),
            _ => friction * total.max(0.0),
        }
    }
}

/// Evaluates Hertz-Mindlin for one contact and updates the tangential history `shear`
/// (the accumulated tangential displacement δ_t of j relative to i, m).
///
/// Normal: F_n = 4/3 E* √R* δ^{3/2} with damping −2√(5/6) β √(S_n m*) v_n, S_n = 2E*√(R*δ).
/// Tangential: F_t = −S_t δ_t, S_t = 8G*√(R*δ), damping −2√(5/6) β √(S_t m*) v_t,
/// capped at μ_s F_n (which F_n: `law.friction_limit`); while sliding δ_t is reset as
/// `law.sliding_spring` says.
/// `shear` is first rotated into the current tangent plane (magnitude kept).
#[inline(always)]
pub fn hertz_mindlin(
    c: &PairCoefficients,
    p: &ContactPoint,
    law: &ContactLaw,
    shear: &mut DVec3,
    dt: f64,
) -> ContactForce {
    let n = p.n;
    let sqrt_rd = (p.r_star * p.delta_n).sqrt();
    let s_n = 2.0 * c.e_star * sqrt_rd;
    let s_t = 8.0 * c.g_star * sqrt_rd;

    // Normal part, compression positive: force on j along +n.
    let v_n = p.v_damp.dot(n); // > 0 when separating
    let f_spring = (2.0 / 3.0) * s_n * p.delta_n; // = 4/3 E* √R* δ^{3/2}
    let mut f_n = f_spring - c.damping_factor * (s_n * p.m_star).sqrt() * v_n;
    if law.normal_force == NormalForceClip::Clipped && f_n < 0.0 {
        f_n = 0.0;
    }

    // Tangential part: rotate the history into the current tangent plane, keep its length.
    let v_t = p.v_rel - p.v_rel.dot(n) * n;
    let old_len2 = shear.length_squared();
    if old_len2 > 0.0 {
        let projected = *shear - shear.dot(n) * n;
        let new_len2 = projected.length_squared();
        *shear = if new_len2 > 0.0 { projected * (old_len2 / new_len2).sqrt() } else { DVec3::ZERO };
    }
    *shear += v_t * dt;
    // Force on i from the tangential spring and dashpot (j drags i along).
    let damping_t = c.damping_factor * (s_t * p.m_star).sqrt() * (p.v_damp - v_n * n);
    let mut f_t = s_t * *shear + damping_t;
    let cap = law.friction_cap(c.friction, f_spring, f_n);
    let f_t_len2 = f_t.length_squared();
    if f_t_len2 > cap * cap {
        if f_t_len2 > 0.0 {
            f_t *= cap / f_t_len2.sqrt();
        }
        let spring = match law.sliding_spring {
            SlidingSpring::Cap => f_t,
            // Never more than the cap: where the dashpot opposes the spring (or alone
            // exceeds the cap, early in a contact) cap − dashpot is longer than the cap,
            // and a spring holding it would create energy.
            SlidingSpring::CapLessDashpot => (f_t - damping_t).clamp_length_max(cap),
        };
        *shear = if s_t > 0.0 { spring / s_t } else { DVec3::ZERO };
    }

    ContactForce { force_on_i: f_t - f_n * n, normal: f_n }
}

/// Power a contact dissipates, W: (dashpots, friction). `p` is the contact as
/// [`hertz_mindlin`] saw it (its `v_damp`, the velocity its dashpots used) and
/// `force_on_i` what it returned; `v_rel_now` is the relative velocity at the end of the
/// step, the rate at which velocity Verlet lets that force do work. The dashpots dissipate
/// c_n v_n v_n' and, while the contact sticks, c_t v_t · v_t'; while it slides (the
/// tangential force at its Coulomb cap) friction dissipates F_t · v_t' instead. While it
/// slides, changes of the capped spring's ½ S_t |δ_t|² are in both F_t · v_t' and the stored
/// energy: that and S_t changing with δ are why frictional impacts do not close the ledger
/// exactly (tests/energy_ledger.rs).
pub fn contact_dissipation(c: &PairCoefficients, law: &ContactLaw, p: &ContactPoint, v_rel_now: DVec3, force_on_i: DVec3, normal: f64) -> (f64, f64) {
    let n = p.n;
    let sqrt_rd = (p.r_star * p.delta_n).sqrt();
    let (s_n, s_t) = (2.0 * c.e_star * sqrt_rd, 8.0 * c.g_star * sqrt_rd);
    let (v_n, v_n_now) = (p.v_damp.dot(n), v_rel_now.dot(n));
    let (v_t, v_t_now) = (p.v_damp - v_n * n, v_rel_now - v_n_now * n);
    // The normal dashpot force is what the total normal force lacks of the spring (this is
    // c_n v_n unclipped, and less when the clip acted).
    let elastic = (2.0 / 3.0) * s_n * p.delta_n;
    let damping_n = (elastic - normal) * v_n_now;
    let f_t = force_on_i - force_on_i.dot(n) * n;
    let cap = law.friction_cap(c.friction, elastic, normal);
    // At the cap (also a zero cap, when the unclipped dashpot pulls at the end of a
    // contact) the tangential dashpot is not acting: the capped force is all friction.
    if f_t.length() >= cap * (1.0 - 1e-9) {
        (damping_n, f_t.dot(v_t_now).max(0.0))
    } else {
        (damping_n + c.damping_factor * (s_t * p.m_star).sqrt() * v_t.dot(v_t_now), 0.0)
    }
}

/// Elastic energy stored in a contact: its Hertz normal spring and its tangential spring, J.
#[inline]
pub fn contact_elastic_energy(c: &PairCoefficients, r_star: f64, delta_n: f64, shear: DVec3) -> f64 {
    hertz_normal_energy(c.e_star, r_star, delta_n) + tangential_energy(c.g_star, r_star, delta_n, shear)
}

/// Elastic energy stored in a contact's tangential spring, ½ S_t |δ_t|², J.
#[inline]
pub fn tangential_energy(g_star: f64, r_star: f64, delta_n: f64, shear: DVec3) -> f64 {
    0.5 * 8.0 * g_star * (r_star * delta_n).sqrt() * shear.length_squared()
}

/// Elastic energy stored in the normal spring of a Hertz contact: 8/15 E* √R* δ^{5/2}, J.
#[inline]
pub fn hertz_normal_energy(e_star: f64, r_star: f64, delta_n: f64) -> f64 {
    8.0 / 15.0 * e_star * r_star.sqrt() * delta_n.powf(2.5)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::world::material::{InteractionProps, Material};

    fn coeffs(mu: f64, e: f64) -> PairCoefficients {
        let m = Material::new("m", 2500.0, Some(1e9), None, 0.25);
        PairCoefficients::new(&m, &m, InteractionProps { friction: mu, rolling_friction: 0.0, restitution: e })
    }

    #[test]
    fn static_normal_force_is_hertz() {
        let c = coeffs(0.5, 1.0);
        let p = ContactPoint { n: DVec3::Z, delta_n: 1e-4, r_star: 0.05, m_star: 1.0, v_rel: DVec3::ZERO, v_damp: DVec3::ZERO };
        let mut shear = DVec3::ZERO;
        let f = hertz_mindlin(&c, &p, &ContactLaw::default(), &mut shear, 1e-6);
        let expected = 4.0 / 3.0 * c.e_star * 0.05f64.sqrt() * 1e-4f64.powf(1.5);
        assert!((f.normal - expected).abs() < 1e-9 * expected);
        assert!((f.force_on_i + expected * DVec3::Z).length() < 1e-9 * expected, "pushes i away from j");
    }

    #[test]
    fn sliding_caps_at_coulomb_and_rescales_history() {
        let c = coeffs(0.3, 1.0);
        let p = ContactPoint { n: DVec3::Z, delta_n: 1e-4, r_star: 0.05, m_star: 1.0, v_rel: DVec3::new(1.0, 0.0, 0.0), v_damp: DVec3::new(1.0, 0.0, 0.0) };
        let mut shear = DVec3::new(1.0, 0.0, 0.0); // far beyond the slip limit
        let f = hertz_mindlin(&c, &p, &ContactLaw::default(), &mut shear, 1e-6);
        let ft = f.force_on_i - f.force_on_i.dot(DVec3::Z) * DVec3::Z;
        assert!((ft.length() - 0.3 * f.normal).abs() < 1e-9 * f.normal);
        assert!(ft.x > 0.0, "j sliding +x drags i along +x");
        let s_t = 8.0 * c.g_star * (0.05f64 * 1e-4).sqrt();
        assert!((shear.length() * s_t - 0.3 * f.normal).abs() < 1e-9 * f.normal);
    }

    #[test]
    fn history_is_rotated_into_the_tangent_plane() {
        let c = coeffs(1e9, 1.0);
        let n = DVec3::new(0.0, 0.6, 0.8);
        let p = ContactPoint { n, delta_n: 1e-4, r_star: 0.05, m_star: 1.0, v_rel: DVec3::ZERO, v_damp: DVec3::ZERO };
        let mut shear = DVec3::new(0.0, 1e-6, 0.0);
        hertz_mindlin(&c, &p, &ContactLaw::default(), &mut shear, 1e-6);
        assert!(shear.dot(n).abs() < 1e-18);
        assert!((shear.length() - 1e-6).abs() < 1e-18);
    }

    #[test]
    fn the_cap_less_dashpot_reset_never_leaves_the_spring_above_the_cap() {
        // Early in a contact (δ small) the tangential dashpot alone exceeds the cap: cap −
        // dashpot is then longer than the cap, and the spring must not hold it.
        let c = coeffs(0.3, 0.5);
        let p = ContactPoint { n: DVec3::Z, delta_n: 1e-9, r_star: 0.05, m_star: 1.0, v_rel: DVec3::X, v_damp: DVec3::X };
        let law = ContactLaw { sliding_spring: SlidingSpring::CapLessDashpot, ..ContactLaw::default() };
        let mut shear = DVec3::ZERO;
        let f = hertz_mindlin(&c, &p, &law, &mut shear, 1e-6);
        let s_t = 8.0 * c.g_star * (0.05f64 * 1e-9).sqrt();
        let cap = 0.3 * (2.0 / 3.0) * 2.0 * c.e_star * (0.05f64 * 1e-9).sqrt() * 1e-9;
        assert!(f.normal < 0.0 || (s_t * shear).length() <= cap * (1.0 + 1e-12), "spring {} > cap {cap}", (s_t * shear).length());
    }
}

//! The parallel bond of Potyondy & Cundall (2004) in EDEM's incremental form
//! (docs/physics.md §3). Plain functions on plain data.
//!
//! Conventions: n is the unit vector from particle i to particle j; `f_n` is the normal
//! force, compression positive; `f_t`, `m_n` (twist, about n) and `m_t` (bending) act on j,
//! and i receives the opposite. Stored vectors are carried with the bond: each step they are
//! rotated by θ = n_old × n_new + (mean spin of the pair about n) Δt, to second order in θ,
//! so a rigid rotation of the pair changes no force (the test turns a loaded bond by 90° in
//! 20,000 steps and finds the shear force turned with it to 1e-6). A first-order rotation
//! would let the stored force grow by θ² per step; the exact Rodrigues form cost 40 % more.

use crate::world::lanes::{Lane, F4, V3};
use glam::DVec3;

/// Stiffness and strength of a bond type.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BondParams {
    /// Normal stiffness per unit area S_n, N/m³.
    pub s_n: f64,
    /// Shear stiffness per unit area S_t, N/m³.
    pub s_t: f64,
    /// Critical normal (tensile) stress σ_c, Pa.
    pub sigma_c: f64,
    /// Critical shear stress τ_c, Pa.
    pub tau_c: f64,
}

/// Section properties of a bond of radius R_B: A = π R_B², J = π R_B⁴ / 2, I = J / 2.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Section {
    /// Bond radius R_B, m.
    pub radius: f64,
    /// Area A, m².
    pub area: f64,
    /// Bending second moment I, m⁴.
    pub i: f64,
    /// Polar moment J, m⁴.
    pub j: f64,
}

impl Section {
    /// The section of a bond of radius `radius`.
    pub fn of_radius(radius: f64) -> Self {
        let j = 0.5 * std::f64::consts::PI * radius.powi(4);
        Self { radius, area: std::f64::consts::PI * radius * radius, i: 0.5 * j, j }
    }
}

/// Forces and moments stored in a bond.
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct BondLoads {
    /// Normal force, compression positive, N.
    pub f_n: f64,
    /// Shear force on j, N.
    pub f_t: DVec3,
    /// Twisting moment on j about n, N·m.
    pub m_n: f64,
    /// Bending moment on j, N·m.
    pub m_t: DVec3,
    /// Bond normal at the last update.
    pub normal: DVec3,
    /// Half the centre distance at the last update, m (the lever of the shear force).
    pub half_length: f64,
}

/// Kinematics of the two bonded particles.
#[derive(Clone, Copy, Debug)]
pub struct BondKinematics {
    /// Centre of i, m.
    pub x_i: DVec3,
    /// Centre of j, m.
    pub x_j: DVec3,
    /// Velocity of i, m/s.
    pub v_i: DVec3,
    /// Velocity of j, m/s.
    pub v_j: DVec3,
    /// Angular velocity of i, rad/s.
    pub w_i: DVec3,
    /// Angular velocity of j, rad/s.
    pub w_j: DVec3,
}

/// Force and torques a bond exerts this step.
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct BondAction {
    /// Force on j, N (i receives −force).
    pub force_on_j: DVec3,
    /// Torque on i, N·m.
    pub torque_on_i: DVec3,
    /// Torque on j, N·m.
    pub torque_on_j: DVec3,
}

/// One incremental update of the stored loads (docs/physics.md §3):
/// δF_n = −v_n S_n A δt, δF_t = −v_t S_t A δt, δM_n = −ω_n S_t J δt, δM_t = −ω_t S_n I δt,
/// with the relative velocity taken at the bond centre. [`bond_action`] gives what the
/// bond then exerts. [`update_four`] does four bonds at once, with the same results.
#[inline]
pub fn update_parallel_bond(p: &BondParams, s: &Section, loads: &mut BondLoads, k: &BondKinematics, dt: f64) {
    let mut l = Stored::<f64>::from(*loads);
    update(&Springs::of(p, s), &mut l, &Motion::<f64>::from(k), dt);
    *loads = l.into();
}

/// Force and torques the stored loads exert.
#[inline]
pub fn bond_action(loads: &BondLoads) -> BondAction {
    let (force_on_j, torque_on_i, torque_on_j) = action(&Stored::<f64>::from(*loads));
    BondAction { force_on_j: force_on_j.into(), torque_on_i: torque_on_i.into(), torque_on_j: torque_on_j.into() }
}

/// [`update_parallel_bond`] then [`bond_action`] for four bonds at once (lane `l` is bond
/// `l`), bit for bit as one at a time: the same operations in the same order on each lane.
#[inline(always)]
pub fn update_four(p: [&BondParams; 4], s: [&Section; 4], loads: &mut [BondLoads; 4], k: &[BondKinematics; 4], dt: f64) -> [BondAction; 4] {
    macro_rules! four {
        ($l:ident => $e:expr) => {
            [{ let $l = 0; $e }, { let $l = 1; $e }, { let $l = 2; $e }, { let $l = 3; $e }]
        };
    }
    let springs = Springs {
        s_n: F4::new(four!(l => p[l].s_n)),
        s_t: F4::new(four!(l => p[l].s_t)),
        area: F4::new(four!(l => s[l].area)),
        i: F4::new(four!(l => s[l].i)),
        j: F4::new(four!(l => s[l].j)),
    };
    let motion = Motion {
        x_i: V3::gather(four!(l => k[l].x_i)),
        x_j: V3::gather(four!(l => k[l].x_j)),
        v_i: V3::gather(four!(l => k[l].v_i)),
        v_j: V3::gather(four!(l => k[l].v_j)),
        w_i: V3::gather(four!(l => k[l].w_i)),
        w_j: V3::gather(four!(l => k[l].w_j)),
    };
    let mut stored = Stored {
        f_n: F4::new(four!(l => loads[l].f_n)),
        f_t: V3::gather(four!(l => loads[l].f_t)),
        m_n: F4::new(four!(l => loads[l].m_n)),
        m_t: V3::gather(four!(l => loads[l].m_t)),
        normal: V3::gather(four!(l => loads[l].normal)),
        half_length: F4::new(four!(l => loads[l].half_length)),
    };
    update(&springs, &mut stored, &motion, F4::splat(dt));
    let (force_on_j, torque_on_i, torque_on_j) = action(&stored);
    let (f_n, f_t, m_n, m_t, normal, half) =
        (stored.f_n.lanes(), stored.f_t.lanes(), stored.m_n.lanes(), stored.m_t.lanes(), stored.normal.lanes(), stored.half_length.lanes());
    *loads = four!(l => BondLoads { f_n: f_n[l], f_t: f_t[l], m_n: m_n[l], m_t: m_t[l], normal: normal[l], half_length: half[l] });
    let (force_on_j, torque_on_i, torque_on_j) = (force_on_j.lanes(), torque_on_i.lanes(), torque_on_j.lanes());
    four!(l => BondAction { force_on_j: force_on_j[l], torque_on_i: torque_on_i[l], torque_on_j: torque_on_j[l] })
}

/// The stiffnesses and section of a bond, on lanes.
struct Springs<T> {
    s_n: T,
    s_t: T,
    area: T,
    i: T,
    j: T,
}

impl Springs<f64> {
    #[inline(always)]
    fn of(p: &BondParams, s: &Section) -> Self {
        Springs { s_n: p.s_n, s_t: p.s_t, area: s.area, i: s.i, j: s.j }
    }
}

/// [`BondLoads`] on lanes.
#[derive(Clone, Copy)]
struct Stored<T> {
    f_n: T,
    f_t: V3<T>,
    m_n: T,
    m_t: V3<T>,
    normal: V3<T>,
    half_length: T,
}

impl From<BondLoads> for Stored<f64> {
    #[inline(always)]
    fn from(l: BondLoads) -> Self {
        Stored { f_n: l.f_n, f_t: l.f_t.into(), m_n: l.m_n, m_t: l.m_t.into(), normal: l.normal.into(), half_length: l.half_length }
    }
}

impl From<Stored<f64>> for BondLoads {
    #[inline(always)]
    fn from(l: Stored<f64>) -> Self {
        BondLoads { f_n: l.f_n, f_t: l.f_t.into(), m_n: l.m_n, m_t: l.m_t.into(), normal: l.normal.into(), half_length: l.half_length }
    }
}

/// [`BondKinematics`] on lanes.
struct Motion<T> {
    x_i: V3<T>,
    x_j: V3<T>,
    v_i: V3<T>,
    v_j: V3<T>,
    w_i: V3<T>,
    w_j: V3<T>,
}

impl From<&BondKinematics> for Motion<f64> {
    #[inline(always)]
    fn from(k: &BondKinematics) -> Self {
        Motion { x_i: k.x_i.into(), x_j: k.x_j.into(), v_i: k.v_i.into(), v_j: k.v_j.into(), w_i: k.w_i.into(), w_j: k.w_j.into() }
    }
}

/// The update, written once for one bond and for four.
#[inline(always)]
fn update<T: Lane>(p: &Springs<T>, loads: &mut Stored<T>, k: &Motion<T>, dt: T) {
    let d = k.x_j - k.x_i;
    let length = d.dot(d).sqrt();
    let n = d.scale(T::splat(1.0) / length);
    let old = loads.normal.unless_zero(n);

    // Carry the stored vectors with the bond: rotate them by the small rotation vector
    // θ = n_old × n + (mean spin about n) Δt, to second order (v + θ×v + ½ θ×(θ×v)).
    let half_of = T::splat(0.5);
    let theta = old.cross(n) + n.scale(half_of * (k.w_i + k.w_j).dot(n) * dt);
    loads.f_t = carry(theta, n, loads.f_t);
    loads.m_t = carry(theta, n, loads.m_t);
    loads.normal = n;

    // Relative motion of j with respect to i at the bond centre.
    let half = half_of * length;
    let v_rel = k.v_j - k.v_i - (k.w_j + k.w_i).cross(n).scale(half);
    let v_n = v_rel.dot(n);
    let v_t = v_rel - n.scale(v_n);
    let w_rel = k.w_j - k.w_i;
    let w_n = w_rel.dot(n);
    let w_t = w_rel - n.scale(w_n);

    loads.f_n = loads.f_n - v_n * p.s_n * p.area * dt;
    loads.f_t = loads.f_t - v_t.scale(p.s_t).scale(p.area).scale(dt);
    loads.m_n = loads.m_n - w_n * p.s_t * p.j * dt;
    loads.m_t = loads.m_t - w_t.scale(p.s_n).scale(p.i).scale(dt);
    loads.half_length = half;
}

/// `v` turned by the small rotation θ to second order, then made normal to n.
#[inline(always)]
fn carry<T: Lane>(theta: V3<T>, n: V3<T>, v: V3<T>) -> V3<T> {
    let tv = theta.cross(v);
    let v = v + tv + theta.cross(tv).scale(T::splat(0.5));
    v - n.scale(v.dot(n))
}

/// Force on j and torques on i and j from the stored loads, written once for one bond and
/// for four.
#[inline(always)]
fn action<T: Lane>(loads: &Stored<T>) -> (V3<T>, V3<T>, V3<T>) {
    let n = loads.normal;
    let force_on_j = n.scale(loads.f_n) + loads.f_t;
    let moment_on_j = n.scale(loads.m_n) + loads.m_t;
    // The shear force acts at the bond centre: arms −half n (from j) and +half n (from i).
    let lever = n.cross(loads.f_t).scale(loads.half_length);
    (force_on_j, -moment_on_j - lever, moment_on_j - lever)
}

/// Elastic energy stored in a bond, J: F_n²/(2 S_n A) + |F_t|²/(2 S_t A) + M_n²/(2 S_t J)
/// + |M_t|²/(2 S_n I) (each load over its spring).
pub fn elastic_energy(p: &BondParams, s: &Section, loads: &BondLoads) -> f64 {
    0.5 * (loads.f_n * loads.f_n / (p.s_n * s.area)
        + loads.f_t.length_squared() / (p.s_t * s.area)
        + loads.m_n * loads.m_n / (p.s_t * s.j)
        + loads.m_t.length_squared() / (p.s_n * s.i))
}

/// Which criterion broke a bond.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum BreakCriterion {
    /// σ_max ≥ σ_c.
    Tension,
    /// τ_max ≥ τ_c.
    Shear,
}

/// σ_max = −F_n/A + |M_t| R_B / I (tension positive) and τ_max = |F_t|/A + |M_n| R_B / J, Pa.
/// Compression (F_n > 0) lowers σ_max, so a compressed bond never breaks in tension.
pub fn bond_stresses(s: &Section, loads: &BondLoads) -> (f64, f64) {
    let sigma = -loads.f_n / s.area + loads.m_t.length() * s.radius / s.i;
    let tau = loads.f_t.length() / s.area + loads.m_n.abs() * s.radius / s.j;
    (sigma, tau)
}

/// A bond's strength as the reciprocal of each load that breaks it alone, so that the
/// test each step needs neither a square root nor a division (it runs for every bond):
/// σ_max ≥ σ_c ⇔ |M_t| R_B/(σ_c I) ≥ 1 + F_n/(σ_c A), τ_max ≥ τ_c ⇔ |F_t|/(τ_c A) ≥ 1 − |M_n| R_B/(τ_c J).
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Strength {
    /// 1/(σ_c A), 1/N.
    per_tension: f64,
    /// (R_B/(σ_c I))², 1/(N·m)².
    per_bending_sq: f64,
    /// (1/(τ_c A))², 1/N².
    per_shear_sq: f64,
    /// R_B/(τ_c J), 1/(N·m).
    per_twist: f64,
}

impl Strength {
    /// The strength of a bond of type `p` and section `s` (infinite strengths give zeros).
    pub fn new(p: &BondParams, s: &Section) -> Self {
        let square = |x: f64| x * x;
        Self {
            per_tension: 1.0 / (p.sigma_c * s.area),
            per_bending_sq: square(s.radius / (p.sigma_c * s.i)),
            per_shear_sq: square(1.0 / (p.tau_c * s.area)),
            per_twist: s.radius / (p.tau_c * s.j),
        }
    }
}

/// The criterion a bond fails by, if any (tension first). Equivalent to comparing
/// [`bond_stresses`] with σ_c and τ_c, in the form of [`Strength`].
#[inline]
pub fn fails(st: &Strength, loads: &BondLoads) -> Option<BreakCriterion> {
    let tension_left = 1.0 + loads.f_n * st.per_tension;
    if tension_left <= 0.0 || loads.m_t.length_squared() * st.per_bending_sq >= tension_left * tension_left {
        return Some(BreakCriterion::Tension);
    }
    let shear_left = 1.0 - loads.m_n.abs() * st.per_twist;
    if shear_left <= 0.0 || loads.f_t.length_squared() * st.per_shear_sq >= shear_left * shear_left {
        return Some(BreakCriterion::Shear);
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    const P: BondParams = BondParams { s_n: 8e10, s_t: 5e10, sigma_c: 3e11, tau_c: 1e11 };
    const R: f64 = 0.02;
    const DT: f64 = 1e-6;

    fn at_rest(x_j: DVec3) -> BondKinematics {
        BondKinematics { x_i: DVec3::ZERO, x_j, v_i: DVec3::ZERO, v_j: DVec3::ZERO, w_i: DVec3::ZERO, w_j: DVec3::ZERO }
    }

    /// Applies a small relative motion of j (velocity v, spin w) for one step from rest.
    fn one_step(v: DVec3, w: DVec3) -> (BondLoads, BondAction) {
        let s = Section::of_radius(R);
        let mut loads = BondLoads::default();
        let mut k = at_rest(DVec3::new(2.0 * R, 0.0, 0.0));
        k.v_j = v;
        k.w_j = w;
        update_parallel_bond(&P, &s, &mut loads, &k, DT);
        (loads, bond_action(&loads))
    }

    #[test]
    fn axial_shear_bending_and_twist_stiffness() {
        let s = Section::of_radius(R);
        let u = 1e-9; // displacement or rotation in one step
        // Axial: pulling j along +x by u gives a tension S_n A u pulling j back.
        let (_, a) = one_step(DVec3::new(u / DT, 0.0, 0.0), DVec3::ZERO);
        assert!((a.force_on_j.x + P.s_n * s.area * u).abs() < 1e-12 * P.s_n * s.area * u);
        // Shear: moving j along +y by u gives −S_t A u on j.
        let (_, a) = one_step(DVec3::new(0.0, u / DT, 0.0), DVec3::ZERO);
        assert!((a.force_on_j.y + P.s_t * s.area * u).abs() < 1e-9 * P.s_t * s.area * u);
        // Bending: turning j about z by u (with its centre held) gives −S_n I u; twist −S_t J u.
        let (loads, _) = one_step(DVec3::ZERO, DVec3::new(0.0, 0.0, u / DT));
        assert!((loads.m_t.z + P.s_n * s.i * u).abs() < 1e-9 * P.s_n * s.i * u);
        let (loads, _) = one_step(DVec3::ZERO, DVec3::new(u / DT, 0.0, 0.0));
        assert!((loads.m_n + P.s_t * s.j * u).abs() < 1e-9 * P.s_t * s.j * u);
        assert_eq!(s.i, 0.5 * s.j);
    }

    #[test]
    fn rigid_rotation_carries_a_stored_shear_force() {
        // Load the bond in shear, then turn the pair rigidly by 90° about each axis in many
        // small steps: the shear force must turn with it and keep its magnitude.
        let s = Section::of_radius(R);
        for axis in [DVec3::X, DVec3::Y, DVec3::Z, DVec3::new(1.0, 2.0, -0.5).normalize()] {
            let mut loads = BondLoads::default();
            let x_j0 = DVec3::new(2.0 * R, 0.0, 0.0);
            let mut k = at_rest(x_j0);
            k.v_j = DVec3::new(0.0, 1e-3, 0.0) / DT;
            update_parallel_bond(&P, &s, &mut loads, &k, DT);
            let f0 = loads;
            let steps = 20_000;
            let omega = std::f64::consts::FRAC_PI_2 / (steps as f64 * DT);
            for step in 1..=steps {
                let rot = glam::DQuat::from_axis_angle(axis, omega * DT * step as f64);
                let x_j = rot * x_j0;
                k = BondKinematics { x_i: DVec3::ZERO, x_j, v_i: DVec3::ZERO, v_j: (omega * axis).cross(x_j), w_i: omega * axis, w_j: omega * axis };
                update_parallel_bond(&P, &s, &mut loads, &k, DT);
            }
            let rot = glam::DQuat::from_axis_angle(axis, std::f64::consts::FRAC_PI_2);
            let expected_ft = rot * f0.f_t;
            assert!((loads.f_t - expected_ft).length() < 1e-6 * f0.f_t.length(), "axis {axis}: {:?} vs {:?}", loads.f_t, expected_ft);
            assert!(loads.f_n.abs() < 1e-6 * f0.f_t.length(), "axis {axis}: rigid rotation made a normal force {}", loads.f_n);
            assert!(loads.m_t.length() < 1e-9 && loads.m_n.abs() < 1e-9);
        }
    }

    /// Four bonds at once give each bond's one-at-a-time loads and action bit for bit, for
    /// fresh and loaded bonds, stretched, sheared, bent and spun, over many steps.
    #[test]
    fn four_at_a_time_is_one_at_a_time_bit_for_bit() {
        let params = [P, BondParams { s_n: 5e9, s_t: 4e9, ..P }, P, BondParams { s_n: 1e12, s_t: 3e8, ..P }];
        let sections = [Section::of_radius(R), Section::of_radius(0.5 * R), Section::of_radius(0.013), Section::of_radius(R)];
        let mut one = [BondLoads::default(); 4];
        let mut four = one;
        let mut seed = 0x9e3779b97f4a7c15u64;
        let mut noise = || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            (seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        };
        for step in 0..2000 {
            let mut k = [at_rest(DVec3::ZERO); 4];
            for (l, k) in k.iter_mut().enumerate() {
                let mut v = || DVec3::new(noise(), noise(), noise());
                let x_i = v() * 0.01;
                *k = BondKinematics { x_i, x_j: x_i + DVec3::new(2.0 * R, 0.0, 0.0) + v() * 1e-3, v_i: v(), v_j: v(), w_i: v() * 10.0, w_j: v() * 10.0 };
                if step == 0 && l == 2 {
                    k.x_j = k.x_i + DVec3::new(0.0, -0.02, 0.001);
                }
            }
            let acts = update_four([&params[0], &params[1], &params[2], &params[3]], [&sections[0], &sections[1], &sections[2], &sections[3]], &mut four, &k, DT);
            for l in 0..4 {
                update_parallel_bond(&params[l], &sections[l], &mut one[l], &k[l], DT);
                let a = bond_action(&one[l]);
                let bits = |v: DVec3| v.to_array().map(f64::to_bits);
                assert_eq!([bits(a.force_on_j), bits(a.torque_on_i), bits(a.torque_on_j)], [bits(acts[l].force_on_j), bits(acts[l].torque_on_i), bits(acts[l].torque_on_j)], "step {step}, bond {l}");
                let (p, q) = (one[l], four[l]);
                assert_eq!([p.f_n, p.m_n, p.half_length].map(f64::to_bits), [q.f_n, q.m_n, q.half_length].map(f64::to_bits), "step {step}, bond {l}");
                assert_eq!([bits(p.f_t), bits(p.m_t), bits(p.normal)], [bits(q.f_t), bits(q.m_t), bits(q.normal)], "step {step}, bond {l}");
            }
        }
        assert!(one.iter().all(|l| l.f_n != 0.0 && l.f_t != DVec3::ZERO && l.m_t != DVec3::ZERO), "loaded: {one:?}");
    }

    #[test]
    fn compression_never_breaks_in_tension() {
        let s = Section::of_radius(R);
        let st = Strength::new(&P, &s);
        // Heavy compression plus the largest bending the criterion allows with no axial load.
        let m_limit = P.sigma_c * s.i / s.radius;
        for scale in [0.0, 0.5, 0.999] {
            let loads = BondLoads { f_n: 1e12, m_t: DVec3::new(0.0, scale * m_limit, 0.0), ..Default::default() };
            assert_eq!(fails(&st, &loads), None);
        }
        let tension = BondLoads { f_n: -P.sigma_c * s.area, ..Default::default() };
        assert_eq!(fails(&st, &tension), Some(BreakCriterion::Tension));
        let shear = BondLoads { f_t: DVec3::new(0.0, 0.0, P.tau_c * s.area), ..Default::default() };
        assert_eq!(fails(&st, &shear), Some(BreakCriterion::Shear));
    }

    #[test]
    fn strength_test_agrees_with_the_stresses() {
        // Mixed loads scaled to 0.999 and 1.001 of the critical stress, for each criterion.
        let s = Section::of_radius(R);
        let st = Strength::new(&P, &s);
        let unbreakable = Strength::new(&BondParams { sigma_c: f64::INFINITY, tau_c: f64::INFINITY, ..P }, &s);
        for (f_n, m_t, f_t, m_n) in [(-1e7, 2e4, 3e6, 1e3), (5e7, 4e5, 1e7, -2e4), (-2e8, 0.0, 0.0, 3e4)] {
            let loads = BondLoads { f_n, m_t: DVec3::new(0.0, m_t, 0.0), f_t: DVec3::new(f_t, 0.0, 0.0), m_n, ..Default::default() };
            assert_eq!(fails(&unbreakable, &loads), None);
            let (sigma, tau) = bond_stresses(&s, &loads);
            // Scale the loads so that σ_max (or τ_max) is `x` of its strength.
            for x in [0.999, 1.001] {
                let scaled = BondLoads { f_n: f_n * x * P.sigma_c / sigma, m_t: loads.m_t * x * P.sigma_c / sigma, f_t: DVec3::ZERO, m_n: 0.0, ..loads };
                if sigma > 0.0 {
                    assert_eq!(fails(&st, &scaled), (x > 1.0).then_some(BreakCriterion::Tension), "σ at {x} of σ_c");
                }
                let scaled = BondLoads { f_n: 0.0, m_t: DVec3::ZERO, f_t: loads.f_t * x * P.tau_c / tau, m_n: m_n * x * P.tau_c / tau, ..loads };
                assert_eq!(fails(&st, &scaled), (x > 1.0).then_some(BreakCriterion::Shear), "τ at {x} of τ_c");
            }
        }
    }
}

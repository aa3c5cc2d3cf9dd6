//! Kernel: the bonds' stiffness bound on the time step.

use super::{BondParams, Section};

/// Stiffness bound on the time step (docs/physics.md §3): for each particle the bonds acting on
/// it give ω² = 2 Σk / m for the normal (S_n A) and tangential (3.5 S_t A, the rotation of a
/// sphere doubling as its lever) modes and 2 Σk / I for bending (S_n I) and twist (S_t J);
/// the factor 2 bounds the highest mode of a chain. Returns min 2/ω and the particle.
pub fn bond_time_step(bonds: &[(u32, u32, Section, BondParams)], mass: &[f64], inertia: &[f64]) -> Option<(f64, u32)> {
    let n = mass.len();
    let mut sums = vec![[0.0f64; 4]; n];
    for (i, j, s, p) in bonds {
        for e in [*i, *j] {
            let k = &mut sums[e as usize];
            k[0] += p.s_n * s.area;
            k[1] += 3.5 * p.s_t * s.area;
            k[2] += p.s_n * s.i;
            k[3] += p.s_t * s.j;
        }
    }
    (0..n)
        .filter(|&p| sums[p][0] > 0.0)
        .map(|p| {
            let k = sums[p];
            let w2 = (2.0 * k[0] / mass[p]).max(2.0 * k[1] / mass[p]).max(2.0 * k[2] / inertia[p]).max(2.0 * k[3] / inertia[p]);
            (2.0 / w2.sqrt(), p as u32)
        })
        .min_by(|a, b| a.0.total_cmp(&b.0))
}

//! Kernel: auto-bonding rules as plain data, and which pairs a rule bonds (one particle of
//! each of its two materials, contact spheres overlapping).

use crate::broad_phase::grid::find_pairs;
use glam::DVec3;

/// A resolved auto-bonding rule.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct AutoBond {
    /// The two material indices.
    pub materials: (u16, u16),
    /// Pairs closer than twice this form a bond, m.
    pub contact_radius: f64,
    /// Bond type index.
    pub kind: u16,
    /// Formation time, s.
    pub at: f64,
}

/// Pairs `(a, b)` (indices into the slices) that `rule` bonds: one particle of each of the
/// rule's materials, centres closer than twice the contact radius.
pub fn auto_bond_pairs(rule: &AutoBond, positions: &[DVec3], materials: &[u16]) -> Vec<(u32, u32)> {
    let (ma, mb) = rule.materials;
    let members: Vec<u32> = (0..positions.len() as u32).filter(|&k| materials[k as usize] == ma || materials[k as usize] == mb).collect();
    let x: Vec<DVec3> = members.iter().map(|&k| positions[k as usize]).collect();
    let r = vec![rule.contact_radius; x.len()];
    find_pairs(&x, &r, 0.0, rule.contact_radius)
        .into_iter()
        .map(|[a, b]| (members[a as usize], members[b as usize]))
        .filter(|&(a, b)| {
            let (ka, kb) = (materials[a as usize], materials[b as usize]);
            (ka == ma && kb == mb) || (ka == mb && kb == ma)
        })
        .map(|(a, b)| (a.min(b), a.max(b)))
        .collect()
}

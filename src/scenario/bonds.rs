//! Resolving bond types and auto-bonding rules, and the stiffness bound on the time step.

use super::load::{At, Source};
use super::{AutoBondSpec, BondRadius, BondTypeSpec, ScenarioError};
use crate::bond::{Bond, BondParams, BondTypes, Section, Strength};
use crate::material::MaterialTable;
use glam::DVec3;

/// A resolved auto-bonding rule.
#[derive(Clone, Debug, PartialEq)]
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

/// Bond types by name, with their radius rule.
#[derive(Clone, Debug, Default)]
pub struct ResolvedBondTypes {
    /// Parameters and names.
    pub types: BondTypes,
    /// Radius rule per type.
    pub radius: Vec<BondRadius>,
}

impl ResolvedBondTypes {
    /// Index of a bond type, or a located error.
    pub fn index(&self, name: &str, src: &Source, at: &[At]) -> Result<u16, ScenarioError> {
        self.types.names.iter().position(|n| n == name).map(|i| i as u16).ok_or_else(|| {
            src.error_in(at, format!("the bond type \"{name}\" is not defined"))
                .with_hint(format!("defined bond types: {:?}", self.types.names))
        })
    }

    /// Cross-section of a bond of type `kind` between spheres of radii `r_i`, `r_j`.
    pub fn section(&self, kind: u16, r_i: f64, r_j: f64) -> Section {
        Section::of_radius(match self.radius[kind as usize] {
            BondRadius::Absolute(r) => r,
            BondRadius::Scale(f) => f * r_i.min(r_j),
        })
    }

    /// A bond of type `kind` between particles `i` and `j` of radii `r_i`, `r_j`, formed at
    /// `formed_at`.
    pub fn bond(&self, kind: u16, (i, r_i): (u32, f64), (j, r_j): (u32, f64), formed_at: f64) -> Bond {
        let section = self.section(kind, r_i, r_j);
        let strength = Strength::new(&self.types.params[kind as usize], &section);
        Bond { i, j, kind, section, strength, formed_at }
    }
}

/// Checks names and builds the bond type table.
pub fn resolve_bond_types(specs: &[BondTypeSpec], src: &Source) -> Result<ResolvedBondTypes, ScenarioError> {
    let mut out = ResolvedBondTypes::default();
    for (k, spec) in specs.iter().enumerate() {
        if specs[..k].iter().any(|o| o.name == spec.name) {
            return Err(src.error_in(&[At::Field("bond_types"), At::Item(k), At::Field("name")], format!("the bond type \"{}\" is defined twice", spec.name)));
        }
        out.types.names.push(spec.name.clone());
        out.types.params.push(BondParams {
            s_n: spec.s_n,
            s_t: spec.s_t,
            sigma_c: spec.sigma_c.unwrap_or(f64::INFINITY),
            tau_c: spec.tau_c.unwrap_or(f64::INFINITY),
        });
        out.radius.push(spec.radius);
    }
    Ok(out)
}

/// Resolves auto-bonding rules against materials and bond types.
pub fn resolve_auto_bonds(
    specs: &[AutoBondSpec],
    materials: &MaterialTable,
    types: &ResolvedBondTypes,
    src: &Source,
) -> Result<Vec<AutoBond>, ScenarioError> {
    let material = |name: &str, k: usize| {
        materials.materials.iter().position(|m| m.name == name).map(|i| i as u16).ok_or_else(|| {
            src.error_in(&[At::Field("auto_bonds"), At::Item(k), At::Field("between")], format!("an auto-bonding rule uses the material \"{name}\", which is not defined"))
        })
    };
    specs
        .iter()
        .enumerate()
        .map(|(k, s)| {
            Ok(AutoBond {
                materials: (material(&s.between.0, k)?, material(&s.between.1, k)?),
                contact_radius: s.contact_radius,
                kind: types.index(&s.bond, src, &[At::Field("auto_bonds"), At::Item(k), At::Field("bond")])?,
                at: s.at,
            })
        })
        .collect()
}

/// Pairs `(a, b)` (indices into the slices) that `rule` bonds: one particle of each of the
/// rule's materials, centres closer than twice the contact radius.
pub fn auto_bond_pairs(rule: &AutoBond, positions: &[DVec3], materials: &[u16]) -> Vec<(u32, u32)> {
    let (ma, mb) = rule.materials;
    let members: Vec<u32> = (0..positions.len() as u32).filter(|&k| materials[k as usize] == ma || materials[k as usize] == mb).collect();
    let x: Vec<DVec3> = members.iter().map(|&k| positions[k as usize]).collect();
    let r = vec![rule.contact_radius; x.len()];
    crate::broad_phase::grid::find_pairs(&x, &r, 0.0, rule.contact_radius)
        .into_iter()
        .map(|[a, b]| (members[a as usize], members[b as usize]))
        .filter(|&(a, b)| {
            let (ka, kb) = (materials[a as usize], materials[b as usize]);
            (ka == ma && kb == mb) || (ka == mb && kb == ma)
        })
        .map(|(a, b)| (a.min(b), a.max(b)))
        .collect()
}

/// Stiffness bound on the time step (PHYSICS.md §2): for each particle the bonds acting on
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

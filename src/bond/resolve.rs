//! Resolving the `bond_types` and `auto_bonds` sections: names to indices, radius rules to
//! sections, located errors for unknown types and materials.

use super::auto_bond::AutoBond;
use super::config::{AutoBondSpec, BondRadius, BondTypeSpec};
use super::{Bond, BondParams, BondTypes, Section, Strength};
use crate::world::error::ScenarioError;
use crate::world::locate::{At, Source};
use crate::world::material::MaterialTable;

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

//! The `bond_types` and `auto_bonds` sections: parallel-bond types and EDEM-style bond formation.

use crate::world::checked::{non_negative, positive, positive_opt};
use serde::Deserialize;

/// A parallel-bond type (docs/physics.md §3).
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BondTypeSpec {
    /// Name referred to by cables and auto-bonding rules.
    pub name: String,
    /// Normal stiffness per unit area S_n, N/m³.
    #[serde(deserialize_with = "positive")]
    pub s_n: f64,
    /// Shear stiffness per unit area S_t, N/m³.
    #[serde(deserialize_with = "positive")]
    pub s_t: f64,
    /// Critical normal stress σ_c, Pa (absent: never breaks in tension).
    #[serde(default, deserialize_with = "positive_opt")]
    pub sigma_c: Option<f64>,
    /// Critical shear stress τ_c, Pa (absent: never breaks in shear).
    #[serde(default, deserialize_with = "positive_opt")]
    pub tau_c: Option<f64>,
    /// Bond radius: `Absolute(m)` or `Scale(f)` × the smaller sphere radius (default Scale(1)).
    #[serde(default)]
    pub radius: BondRadius,
}

/// How the bond radius R_B is given.
#[derive(Clone, Copy, Debug, Deserialize, PartialEq)]
pub enum BondRadius {
    /// R_B in metres.
    Absolute(#[serde(deserialize_with = "positive")] f64),
    /// R_B = f × min(R_i, R_j).
    Scale(#[serde(deserialize_with = "positive")] f64),
}

impl Default for BondRadius {
    fn default() -> Self {
        BondRadius::Scale(1.0)
    }
}

/// Bonds every pair of particles of two materials whose contact radii overlap
/// (|x_i − x_j| < 2 contact_radius) at time `at`, as EDEM's bond formation does.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AutoBondSpec {
    /// The two material names.
    pub between: (String, String),
    /// Contact radius of the pair, m (the study's Table 2).
    #[serde(deserialize_with = "positive")]
    pub contact_radius: f64,
    /// Bond type name.
    pub bond: String,
    /// Formation time, s.
    #[serde(default, deserialize_with = "non_negative")]
    pub at: f64,
}

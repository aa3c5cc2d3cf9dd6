//! The `interactions` section: friction and restitution of every material pair that can touch.

use crate::world::checked::{non_negative, unit_interval};
use serde::Deserialize;

/// Contact properties of a material pair.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct InteractionSpec {
    /// The two material names (order does not matter).
    pub between: (String, String),
    /// Static friction coefficient μ_s.
    #[serde(deserialize_with = "non_negative")]
    pub friction: f64,
    /// Rolling friction coefficient μ_r (0 = off).
    #[serde(default, deserialize_with = "non_negative")]
    pub rolling_friction: f64,
    /// Coefficient of restitution, 0 ≤ e ≤ 1.
    #[serde(deserialize_with = "unit_interval")]
    pub restitution: f64,
}

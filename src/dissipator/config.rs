//! The `dissipators` section: brake rings between a cable's end sphere and its anchor.

use crate::world::checked::{finite, non_negative, positive, positive_opt};
use glam::DVec3;
use serde::Deserialize;

/// Which end of a cable (in the order of its polyline points).
#[derive(Clone, Copy, Debug, Deserialize, PartialEq, Eq)]
pub enum CableEnd {
    /// The sphere at the first point.
    First,
    /// The sphere at the last point.
    Last,
}

/// A brake ring: an elasto-plastic slip element between the end sphere of a cable and a
/// fixed anchor point. It pulls the sphere toward the anchor with k_e (u − u_p) once the
/// distance exceeds its initial value; slips at the activation force (plus hardening);
/// locks after its stroke; never pushes.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DissipatorSpec {
    /// Name of its series (`<name>_force_N`, `<name>_slip_m`, `<name>_dissipated_J`).
    pub name: String,
    /// The cable (a generator name) it holds.
    pub cable: String,
    /// Which end.
    pub end: CableEnd,
    /// The fixed anchor point, m; the ring's rest length is its initial distance to the sphere.
    #[serde(deserialize_with = "finite")]
    pub anchor: DVec3,
    /// Elastic stiffness k_e, N/m.
    #[serde(deserialize_with = "positive")]
    pub stiffness: f64,
    /// Activation force f_y: the tension at which the ring starts to slip, N.
    #[serde(deserialize_with = "positive")]
    pub activation_force: f64,
    /// Hardening k_h: increase of the slip force per metre of slip, N/m.
    #[serde(default, deserialize_with = "non_negative")]
    pub hardening: f64,
    /// Maximum slip, m; then the ring locks (elastic again).
    #[serde(deserialize_with = "positive")]
    pub stroke: f64,
    /// Tension at which a locked ring ruptures, N (never, if left out).
    #[serde(default, deserialize_with = "positive_opt")]
    pub break_force: Option<f64>,
}

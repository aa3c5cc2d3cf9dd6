//! The velocity the dashpots act with. Velocity Verlet evaluates forces at the end of a
//! step, x(n+1), but knows only the half-kicked velocity v(n+½) there; a dashpot fed that
//! velocity lags half a step, which makes damped contacts first order in the step
//! (docs/error_vs_runtime.md §1b, §2). Predicted, the dashpots get v(n+½) + the first
//! half-kick once more, = v(n) + a(n) Δt: the velocity at the step's end up to O(Δt²).
//!
//! `HalfStep` is the default: with rolling friction, `Predicted` loses stability between
//! 15 and 20 % of the Rayleigh step (docs/error_vs_runtime.md §1c). The rolling torque has a
//! constant size and the direction of the spin, so where a sphere barely spins it flips
//! from step to step; extrapolated into the tangential dashpots, those flips made a layer
//! sliding into the study's barrier dissipate 2.4× what it does at any smaller step, and its
//! energy ledger missed 33 %.

use bevy_ecs::prelude::*;
use glam::DVec3;
use serde::{Deserialize, Serialize};

/// Which velocity the contact dashpots act with (`solver.dashpot_velocity`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Deserialize, Serialize)]
pub enum DashpotVelocity {
    /// The half-kicked velocity v(n+½), as velocity-Verlet DEM codes usually do: the default.
    #[default]
    HalfStep,
    /// The velocity predicted at the step's end, v(n+½) + a(n) Δt/2: more accurate for
    /// isolated contacts, unstable with rolling friction above about 15 % of the Rayleigh
    /// step.
    Predicted,
}

/// The velocity increments of this step's first half-kick, (a Δt/2, α Δt/2), by row;
/// a resource only when the dashpots act with [`DashpotVelocity::Predicted`].
#[derive(Resource, Debug, Default)]
pub struct HalfKicks {
    /// Linear, m/s.
    pub dv: Vec<DVec3>,
    /// Angular, rad/s.
    pub dw: Vec<DVec3>,
}

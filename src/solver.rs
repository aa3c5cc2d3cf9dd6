//! Global solver resources: the time step, gravity and the clock.

use crate::contact::NormalForceClip;
use bevy_ecs::prelude::*;
use glam::DVec3;

/// Settings fixed for the whole run.
#[derive(Resource, Clone, Copy, Debug)]
pub struct SolverParams {
    /// Time step, s.
    pub dt: f64,
    /// Gravity, m/s².
    pub gravity: DVec3,
    /// Normal force clipping.
    pub clip: NormalForceClip,
}

/// Simulated time.
#[derive(Resource, Clone, Copy, Debug, Default)]
pub struct Clock {
    /// Completed steps.
    pub step: u64,
    /// Simulated time, s.
    pub time: f64,
}

/// Set when a particle state became non-finite; the run stops at once.
#[derive(Resource, Clone, Debug, Default)]
pub struct Blowup(pub Option<BlowupReport>);

/// Where and when the state became non-finite.
#[derive(Clone, Debug, PartialEq)]
pub struct BlowupReport {
    /// Stable id of the first offending particle.
    pub particle: u32,
    /// Step at which it was detected.
    pub step: u64,
    /// Simulated time, s.
    pub time: f64,
    /// Its position and velocity at that moment.
    pub position: DVec3,
    /// Velocity.
    pub velocity: DVec3,
}

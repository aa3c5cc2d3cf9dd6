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

/// Set when a particle's state shows the run is unstable; the run stops at once.
#[derive(Resource, Clone, Debug, Default)]
pub struct Blowup(pub Option<BlowupReport>);

/// Where and when the run became unstable.
#[derive(Clone, Debug, PartialEq)]
pub struct BlowupReport {
    /// What was seen.
    pub reason: BlowupReason,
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

/// What the stability watchdog saw.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum BlowupReason {
    /// A position, velocity or angular velocity is NaN or infinite.
    NonFinite,
    /// The particle moved more than the smallest radius of the scene in one step: contacts
    /// and bonds are no longer resolved, energy is being created.
    TooFast {
        /// Distance moved in the step, m.
        distance: f64,
        /// The smallest radius, m.
        radius: f64,
    },
}

//! The step's fixed parameters (time step, gravity) and the clock.

use bevy_ecs::prelude::*;
use glam::DVec3;

/// Settings fixed for the whole run.
#[derive(Resource, Clone, Copy, Debug)]
pub struct StepParams {
    /// Time step, s.
    pub dt: f64,
    /// Gravity, m/s².
    pub gravity: DVec3,
}

/// Simulated time.
#[derive(Resource, Clone, Copy, Debug, Default, serde::Serialize, serde::Deserialize)]
pub struct Clock {
    /// Completed steps.
    pub step: u64,
    /// Simulated time, s.
    pub time: f64,
}


//! Instability: what the stability watchdog saw, where and when, and the likely cause.

use bevy_ecs::prelude::*;
use glam::DVec3;

/// A limit on the time step from one part of the physics, and what sets it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StepBound {
    /// The largest stable step, s.
    pub dt: f64,
    /// What sets it ("Rayleigh", "bond stiffness", "brake ring stiffness").
    pub what: &'static str,
    /// The particle that sets it, where one does.
    pub particle: Option<u32>,
}

impl StepBound {
    /// No bound at all (∞).
    pub const NONE: StepBound = StepBound { dt: f64::INFINITY, what: "none", particle: None };

    /// The smaller of two bounds (the first on a tie).
    pub fn min(self, other: StepBound) -> StepBound {
        if other.dt < self.dt { other } else { self }
    }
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
    /// The likely cause, as far as the scene tells (filled in when the run stops).
    pub cause: String,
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
    /// The scene holds more energy than it started with plus its input (see
    /// [`crate::integrate::energy_watch`]).
    EnergyCreated {
        /// The excess as a fraction of the largest energy in play.
        excess: f64,
    },
}

/// What the watchdog needs to name the likely cause of a blow-up.
#[derive(Resource, Clone, Copy, Debug)]
pub struct StabilityContext {
    /// The binding stability limit of the step, s.
    pub limit: f64,
    /// Which limit binds ("Rayleigh" or "bond stiffness").
    pub which: &'static str,
    /// Global damping c, 1/s.
    pub damping: f64,
}

impl BlowupReport {
    /// The likely cause of a blow-up, from the step, the damping and the particle's story.
    pub fn likely_cause(&self, dt: f64, context: &StabilityContext, spawned_at: Option<f64>) -> String {
        let c_dt = context.damping * dt;
        if c_dt >= 1.0 {
            return format!("global damping c Δt = {c_dt:.3} ≥ 1 reverses the velocities every step: lower solver.damping");
        }
        if dt > context.limit {
            return format!(
                "the time step is {:.2} × the {} limit (allow_unstable_dt is set): lower dt",
                dt / context.limit,
                context.which
            );
        }
        if let Some(t) = spawned_at.filter(|t| self.time - t <= 20.0 * dt) {
            return format!(
                "particle {} entered the scene {:.0} steps earlier (t = {t:.6e} s): it was probably created overlapping another particle or a wall",
                self.particle,
                (self.time - t) / dt
            );
        }
        format!(
            "the time step is {:.0} % of the {} limit, which bounds contacts at rest: impacts this fast need a smaller fraction (or stiffer walls are being crossed)",
            100.0 * dt / context.limit,
            context.which
        )
    }
}

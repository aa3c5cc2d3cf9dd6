//! The step, declared once. Every system of every plugin belongs to exactly one of these
//! sets, and the sets run in this order each step (velocity Verlet: kicks on both sides of
//! the force stages):
//!
//! 1. [`StepSet::Spawn`]: particles whose start time has come enter the world.
//! 2. [`StepSet::IntegrateFirst`]: half-kick v += (F/m + g) Δt/2, ω += T/I Δt/2; drift
//!    x += v Δt; walls move; forces are cleared.
//! 3. [`StepSet::BroadPhase`]: the Verlet neighbour list is rebuilt if some particle moved
//!    more than half the skin.
//! 4. [`StepSet::Contact`]: Hertz-Mindlin particle–particle, then particle–wall, then
//!    rolling friction; forces and torques are summed per particle in a fixed order.
//! 5. [`StepSet::Bond`]: every parallel bond updates its stored force and moments, what it
//!    exerts, and whether its stresses reach its strength (one pass over the bonds).
//! 6. [`StepSet::Breakage`]: the bonds that failed are removed and logged (runs only then).
//! 7. [`StepSet::PostForce`]: the surviving bonds' forces are added to their particles, then
//!    constant loads and global damping (and, later, dissipators).
//! 8. [`StepSet::IntegrateFinal`]: second half-kick, stability watchdog, clock advance.
//! 9. [`StepSet::Diagnostics`]: series sampled at their interval.
//! 10. [`StepSet::Record`]: a Rerun frame every recording interval (when asked for).
//!
//! The schedule runs single-threaded with ambiguity detection as an error: systems are
//! ordered, parallelism lives inside them (rayon), so results do not depend on threads.
//!
//! Before the first step the schedule runs once as a sampling pass ([`SamplingOnly`]): the
//! stages 1–8 are skipped, so the series and the recording start with the state at t = 0.

use bevy_ecs::schedule::{LogLevel, ScheduleBuildSettings, ScheduleLabel, SingleThreadedExecutor};
use bevy_ecs::prelude::*;

/// Label of the one-step schedule.
#[derive(ScheduleLabel, Clone, Debug, PartialEq, Eq, Hash)]
pub struct Step;

/// The stages of one step, in order.
#[derive(SystemSet, Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum StepSet {
    /// Timed insertion of particles.
    Spawn,
    /// First half-kick and drift.
    IntegrateFirst,
    /// Neighbour list upkeep.
    BroadPhase,
    /// Contact forces.
    Contact,
    /// Bond forces.
    Bond,
    /// Bond breakage.
    Breakage,
    /// Forces that need all others first (dissipators, drives).
    PostForce,
    /// Second half-kick and the clock.
    IntegrateFinal,
    /// Diagnostics sampling.
    Diagnostics,
    /// Recording.
    Record,
}

/// Present while the schedule runs as the sampling pass: nothing moves, only the
/// Diagnostics and Record stages run (the series' and the recording's t = 0).
#[derive(Resource, Debug, Default)]
pub struct SamplingOnly;

/// Run condition of everything that belongs to a step proper (not to the sampling pass).
pub fn stepping(sampling: Option<Res<SamplingOnly>>) -> bool {
    sampling.is_none()
}

/// An empty step schedule with the sets chained in order.
pub fn new_step_schedule() -> Schedule {
    let mut schedule = Schedule::new(Step);
    schedule.set_executor(SingleThreadedExecutor::new());
    schedule.set_build_settings(ScheduleBuildSettings {
        ambiguity_detection: LogLevel::Error,
        ..Default::default()
    });
    schedule.configure_sets(
        (
            StepSet::Spawn,
            StepSet::IntegrateFirst,
            StepSet::BroadPhase,
            StepSet::Contact,
            StepSet::Bond,
            StepSet::Breakage,
            StepSet::PostForce,
            StepSet::IntegrateFinal,
            StepSet::Diagnostics,
            StepSet::Record,
        )
            .chain(),
    );
    schedule.configure_sets(
        (
            StepSet::Spawn,
            StepSet::IntegrateFirst,
            StepSet::BroadPhase,
            StepSet::Contact,
            StepSet::Bond,
            StepSet::Breakage,
            StepSet::PostForce,
            StepSet::IntegrateFinal,
        )
            .distributive_run_if(stepping),
    );
    schedule
}

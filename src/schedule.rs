//! The step, declared once. Every system of every plugin belongs to exactly one of these
//! sets, and the sets run in this order each step (velocity Verlet: kicks on both sides of
//! the force stages):
//!
//! 1. [`Stage::Spawn`]: particles whose start time has come enter the world.
//! 2. [`Stage::IntegrateFirst`]: half-kick v += (F/m + g) Δt/2, ω += T/I Δt/2; drift
//!    x += v Δt; walls move; forces are cleared.
//! 3. [`Stage::BroadPhase`]: the Verlet neighbour list is rebuilt if some particle moved
//!    more than half the skin.
//! 4. [`Stage::Contact`]: Hertz-Mindlin particle–particle, then particle–wall, then
//!    rolling friction; forces and torques are summed per particle in a fixed order.
//! 5. [`Stage::Bond`]: every parallel bond updates its stored force and moments, what it
//!    exerts, and whether its stresses reach its strength (one parallel pass over the bonds).
//! 6. [`Stage::Breakage`]: the bonds that failed are removed and logged (runs only then).
//! 7. [`Stage::PostForce`]: the surviving bonds' forces are added to their particles, then
//!    constant loads and global damping (and, later, dissipators).
//! 8. [`Stage::IntegrateFinal`]: second half-kick, stability watchdog, clock advance.
//! 9. [`Stage::Diagnostics`]: the energy terms that accrue over a step (losses, input work;
//!    while the ledger is written), the energy watch, the events (an impact, the first
//!    break: detected at the step they happen), then the series sampled at their interval.
//! 10. [`Stage::Record`]: a Rerun frame every recording interval, the broken-bond log and
//!     the particle and bond dumps (each when asked for, at times or on events).
//!
//! Inside a stage, plugins that add to the same sum take their place through the sub-sets
//! declared below ([`SpawnSystems`], [`ContactSystems`], [`PostForceSystems`],
//! [`DiagnosticsSystems`], [`OutputSystems`]): the order
//! forces are added in is said here once, and no plugin names another's system.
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
pub enum Stage {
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

/// The old name of [`Stage`].
#[deprecated(note = "renamed to Stage")]
pub type StepSet = Stage;

/// Places within [`Stage::Spawn`], in order.
#[derive(SystemSet, Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum SpawnSystems {
    /// Particles whose start time has come.
    Particles,
    /// The bonds the generators made among them.
    Bonds,
    /// Bonds of auto-bonding rules that fire now (among the particles present).
    AutoBonds,
}

/// Places within [`Stage::Contact`], in order: the fixed order of the force sum.
#[derive(SystemSet, Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum ContactSystems {
    /// Particle–particle contacts.
    Pairs,
    /// Particle–wall contacts.
    Walls,
}

/// Places within [`Stage::PostForce`], in order: the order these forces are added in.
#[derive(SystemSet, Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum PostForceSystems {
    /// Forces and moments of the surviving bonds.
    Bonds,
    /// Constant external loads.
    Loads,
    /// Global viscous damping (it damps the sum of everything before it).
    Damping,
    /// Energy dissipators on cables.
    Dissipators,
}

/// Places within [`Stage::Diagnostics`], in order.
#[derive(SystemSet, Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum DiagnosticsSystems {
    /// The state by id with mid-step velocities ([`crate::world::energy::Bodies`]) is published.
    MidStep,
    /// Energy terms that accrue over the step add this step's share (each to its own resource).
    Terms,
    /// The energy watch reads the terms.
    Watch,
    /// Events (an impact, the first break) are detected at the step they happen.
    Events,
    /// The series are sampled and their row committed.
    Series,
}

/// Places within [`Stage::Record`], in order (each writes its own files).
#[derive(SystemSet, Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum OutputSystems {
    /// The Rerun recording.
    Recording,
    /// Event logs (broken bonds).
    Logs,
    /// Particle and bond dumps.
    Dumps,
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
            Stage::Spawn,
            Stage::IntegrateFirst,
            Stage::BroadPhase,
            Stage::Contact,
            Stage::Bond,
            Stage::Breakage,
            Stage::PostForce,
            Stage::IntegrateFinal,
            Stage::Diagnostics,
            Stage::Record,
        )
            .chain(),
    );
    schedule.configure_sets(
        (
            Stage::Spawn,
            Stage::IntegrateFirst,
            Stage::BroadPhase,
            Stage::Contact,
            Stage::Bond,
            Stage::Breakage,
            Stage::PostForce,
            Stage::IntegrateFinal,
        )
            .distributive_run_if(stepping),
    );
    schedule.configure_sets((SpawnSystems::Particles, SpawnSystems::Bonds, SpawnSystems::AutoBonds).chain().in_set(Stage::Spawn));
    schedule.configure_sets((ContactSystems::Pairs, ContactSystems::Walls).chain().in_set(Stage::Contact));
    schedule.configure_sets(
        (PostForceSystems::Bonds, PostForceSystems::Loads, PostForceSystems::Damping, PostForceSystems::Dissipators)
            .chain()
            .in_set(Stage::PostForce),
    );
    schedule.configure_sets(
        (DiagnosticsSystems::MidStep, DiagnosticsSystems::Terms, DiagnosticsSystems::Watch, DiagnosticsSystems::Events, DiagnosticsSystems::Series)
            .chain()
            .in_set(Stage::Diagnostics),
    );
    schedule.configure_sets((OutputSystems::Recording, OutputSystems::Logs, OutputSystems::Dumps).chain().in_set(Stage::Record));
    schedule
}

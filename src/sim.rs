//! A runnable simulation: the ECS world and the step schedule the plugins built for a scene.

use crate::components::*;
use crate::plugin::all_plugins;
use crate::scenario::Scene;
use crate::schedule::new_step_schedule;
use crate::solver::{Blowup, BlowupReason, BlowupReport, Clock, SolverParams, StabilityContext};
use bevy_ecs::prelude::*;
use glam::DVec3;
use std::fmt;

/// Why a run stopped early.
#[derive(Clone, Debug, PartialEq)]
pub enum RunError {
    /// A particle's state became NaN or infinite.
    NonFinite(BlowupReport),
    /// A particle went deeper into a wall than `solver.max_wall_penetration`.
    WallPenetration(crate::wall::penetration::PenetrationReport),
}

impl fmt::Display for RunError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            RunError::NonFinite(r) => {
                let what = match r.reason {
                    BlowupReason::NonFinite => "became non-finite".to_owned(),
                    BlowupReason::TooFast { distance, radius } => {
                        format!("moved {distance:.3e} m in one step, more than the smallest radius {radius:.3e} m,")
                    }
                    BlowupReason::EnergyCreated { excess } => format!(
                        "(the fastest) shows that the scene holds {:.1} % of its energy in play more than it started with plus its input,",
                        100.0 * excess
                    ),
                };
                write!(
                    f,
                    "the state of particle {} {what} at step {} (t = {:.6e} s): position {:?}, velocity {:?}. The run is unstable. Likely cause: {}",
                    r.particle, r.step, r.time, r.position.to_array(), r.velocity.to_array(), r.cause
                )
            }
            RunError::WallPenetration(r) => write!(f, "{r}"),
        }
    }
}

impl std::error::Error for RunError {}

/// Snapshot of one particle, for tests and comparisons.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ParticleState {
    /// Stable id.
    pub id: u32,
    /// Position, m.
    pub position: DVec3,
    /// Velocity, m/s.
    pub velocity: DVec3,
    /// Angular velocity, rad/s.
    pub angular_velocity: DVec3,
    /// Radius, m.
    pub radius: f64,
    /// Mass, kg.
    pub mass: f64,
}

/// The world, its step schedule and what the plugins enabled.
pub struct Simulation {
    /// The ECS world (particles, walls, resources).
    pub world: World,
    schedule: Schedule,
    /// Enabled plugins with the reason each is on.
    pub enabled: Vec<(&'static str, String)>,
    /// Steps the scenario's duration covers.
    pub total_steps: u64,
    /// (first particle id, start time) of every spawn batch, in id order.
    spawn_times: Vec<(u32, f64)>,
}

impl Simulation {
    /// Builds the world and the schedule for a scene.
    pub fn new(scene: &Scene) -> Result<Self, String> {
        let mut world = World::new();
        let solver = &scene.scenario.solver;
        world.insert_resource(SolverParams { dt: scene.dt, gravity: solver.gravity, clip: solver.normal_force });
        world.insert_resource(Clock::default());
        world.insert_resource(scene.materials.clone());
        world.insert_resource(scene.interactions.clone());
        let mut schedule = new_step_schedule();
        let mut enabled = Vec::new();
        for plugin in all_plugins() {
            if let Some(reason) = plugin.wanted(scene) {
                plugin.build(scene, &mut world, &mut schedule)?;
                enabled.push((plugin.name(), reason));
            }
        }
        schedule.initialize(&mut world).map_err(|e| format!("the step schedule is inconsistent: {e}"))?;
        // Particles due at t = 0 exist from the start (the Spawn stage's own function).
        if world.contains_resource::<crate::spawn::PendingSpawns>() {
            crate::spawn::spawn_due(&mut world);
        }
        let spawn_times = scene.spawns.iter().filter_map(|b| Some((b.particles.first()?.id.0, b.start_time))).collect();
        Ok(Self { world, schedule, enabled, total_steps: scene.step_count(), spawn_times })
    }

    /// Runs one step.
    pub fn step(&mut self) -> Result<(), RunError> {
        self.schedule.run(&mut self.world);
        // The wall pass runs before the watchdog: a penetration is the earlier, causal event.
        if let Some(report) = self.world.get_resource::<crate::wall::WallPenetration>().and_then(|p| p.stopped.clone()) {
            return Err(RunError::WallPenetration(report));
        }
        let Some(mut report) = self.world.resource::<Blowup>().0.clone() else { return Ok(()) };
        let dt = self.world.resource::<SolverParams>().dt;
        let context = *self.world.resource::<StabilityContext>();
        let spawned_at = self.spawn_times.iter().rev().find(|(first, _)| *first <= report.particle).map(|s| s.1);
        report.cause = report.likely_cause(dt, &context, spawned_at);
        Err(RunError::NonFinite(report))
    }

    /// Runs `n` steps, calling `progress` after each.
    pub fn run_steps(&mut self, n: u64, mut progress: impl FnMut(&Clock)) -> Result<(), RunError> {
        for _ in 0..n {
            self.step()?;
            progress(self.world.resource::<Clock>());
        }
        Ok(())
    }

    /// Ends the run's outputs: flushes the series, writes their summary and plots. Returns
    /// the files written.
    pub fn finish(&mut self, scenario: &str) -> Result<Vec<std::path::PathBuf>, String> {
        match self.world.get_resource_mut::<crate::diagnostics::SeriesTable>() {
            Some(mut table) => table.finish(scenario),
            None => Ok(Vec::new()),
        }
    }

    /// The clock.
    pub fn clock(&self) -> Clock {
        *self.world.resource::<Clock>()
    }

    /// System names in the order one step runs them.
    pub fn system_names(&self) -> Vec<String> {
        self.schedule
            .systems()
            .map(|it| it.map(|(_, s)| short_name(&s.name().to_string())).collect())
            .unwrap_or_default()
    }

    /// All particles, sorted by id.
    pub fn particles(&mut self) -> Vec<ParticleState> {
        let mut q = self.world.query_filtered::<(&ParticleId, &Position, &Velocity, &AngularVelocity, &Radius, &Mass), With<Particle>>();
        let mut out: Vec<ParticleState> = q
            .iter(&self.world)
            .map(|(id, x, v, w, r, m)| ParticleState { id: id.0, position: x.0, velocity: v.0, angular_velocity: w.0, radius: r.0, mass: m.0 })
            .collect();
        out.sort_by_key(|p| p.id);
        out
    }
}

/// `flexdem::contact::compute_pair_contacts` → `contact::compute_pair_contacts`.
fn short_name(full: &str) -> String {
    full.strip_prefix("flexdem::").unwrap_or(full).to_owned()
}

//! A runnable simulation: the ECS world and the step schedule the plugins built for a scene.

use crate::world::run_state::RunState;
use crate::checkpoint::{Checkpoint, CheckpointPlan};
use crate::world::components::*;
use crate::interrupt::{signal_name, StopRequest};
use crate::output::WriteFailure;
use crate::plugin::{BuildCtx, Plugin};
use std::sync::Arc;
use crate::scenario::Scene;
use crate::schedule::{new_step_schedule, SamplingOnly};
use crate::world::stability::{Blowup, BlowupReason, BlowupReport, StabilityContext};
use crate::world::time::{Clock, StepParams};
use bevy_ecs::prelude::*;
use glam::DVec3;
use std::fmt;

/// Why a run stopped early.
#[derive(Clone, Debug, PartialEq)]
pub enum RunError {
    /// A particle's state became NaN or infinite.
    NonFinite(BlowupReport),
    /// A batch due during the run would have been created overlapping a particle.
    SpawnOverlap(String),
    /// An output could not be written (disk full, a folder removed): the run stopped after
    /// `step`, its outputs hold it up to the last complete row.
    Output {
        /// The file and the error.
        message: String,
        /// The step that failed to write.
        step: u64,
        /// Its simulated time, s.
        time: f64,
    },
    /// A signal (SIGINT, SIGTERM) asked the run to stop; it stopped after `step`.
    Interrupted {
        /// The signal number.
        signal: i32,
        /// The last step run.
        step: u64,
        /// Its simulated time, s.
        time: f64,
    },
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
            RunError::SpawnOverlap(message) => write!(f, "{message}"),
            RunError::Output { message, step, time } => {
                write!(f, "{message}, at step {step} (t = {time:.6e} s): the run stops there; its outputs hold it up to the last complete row")
            }
            RunError::Interrupted { signal, step, time } => {
                write!(f, "stopped by {} after step {step} (t = {time:.6e} s)", signal_name(*signal))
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
    /// The enabled plugins (they open and finish their outputs).
    plugins: Vec<Arc<dyn Plugin>>,
    /// Asks [`Simulation::run_steps`] to stop between two steps.
    stop: StopRequest,
    /// The run state every plugin declared (what a checkpoint holds).
    state: RunState,
    /// When [`Simulation::run_steps`] writes checkpoints (in the run folder).
    plan: Option<CheckpointPlan>,
    /// The plan once writing is on, with the scenario text the checkpoints hold.
    checkpoints: Option<(CheckpointPlan, String)>,
}

/// Where the run that wrote `checkpoint` put its dumps: its scenario names them and its
/// checkpoint folder (`Checkpoint(dir)`, `checkpoints` by default), whose run folder holds
/// them all. `None` for a checkpoint not read from a file, or whose scenario does not read
/// (it was checked when the run was accepted).
fn continued_from(checkpoint: &Checkpoint) -> Option<crate::world::run_state::ContinuedFrom> {
    use crate::diagnostics::config::OutputSpec;
    let file = checkpoint.file.as_ref()?;
    let file = file.canonicalize().unwrap_or_else(|_| file.clone());
    let saved = crate::scenario::parse_str("the checkpoint's scenario", &checkpoint.scenario).ok()?;
    let folder = saved.outputs.iter().find_map(|o| match o {
        OutputSpec::Checkpoint { dir, .. } => Some(std::path::PathBuf::from(dir)),
        _ => None,
    });
    let run = file.ancestors().nth(folder.unwrap_or_else(|| "checkpoints".into()).components().count() + 1)?;
    let dumps = saved
        .outputs
        .iter()
        .filter_map(|o| match o {
            OutputSpec::Particles { dir, .. } | OutputSpec::Bonds { dir, .. } => Some(run.join(dir)),
            _ => None,
        })
        .collect();
    Some(crate::world::run_state::ContinuedFrom { dumps })
}

impl Simulation {
    /// Builds the world and the schedule for a scene, opens every output (a file that cannot
    /// be created is an error naming it) and samples the state at t = 0: ready to run.
    pub fn new(scene: &Scene) -> Result<Self, String> {
        let mut sim = Self::build(scene)?;
        if let Some(checkpoint) = &scene.start_from {
            sim.state.load_initial(&mut sim.world, &checkpoint.sections)?;
            if let Some(why) = crate::spawn::start_overlap(&mut sim.world) {
                return Err(why);
            }
        }
        for plugin in &sim.plugins {
            plugin.open_outputs(&mut sim.world)?;
        }
        sim.sample().map_err(|e| e.to_string())?;
        Ok(sim)
    }

    /// Builds the world and the schedule without touching any file (what `flexdem check`
    /// inspects). Running it writes no output and has no t = 0 sample: use [`Simulation::new`].
    pub fn build(scene: &Scene) -> Result<Self, String> {
        let mut world = World::new();
        world.insert_resource(StepParams { dt: scene.dt, gravity: scene.gravity });
        world.insert_resource(Clock::default());
        world.insert_resource(scene.index.materials.clone());
        world.insert_resource(scene.index.interactions.clone());
        world.init_resource::<WriteFailure>();
        world.init_resource::<crate::world::energy::EnergyTerms>();
        let mut schedule = new_step_schedule();
        let ctx = BuildCtx {
            index: &scene.index,
            dt: scene.dt,
            steps: scene.step_count(),
            binding: scene.binding,
            energy_input: scene.energy_input,
            ledger: scene.ledger,
            out_dir: &scene.out_dir,
            plugins: &scene.plugins,
        };
        let mut enabled = Vec::new();
        let mut state = RunState::default();
        crate::checkpoint::particles::declare(&mut state);
        for plugin in &scene.plugins {
            plugin.build(&ctx, &mut world, &mut schedule)?;
            plugin.run_state(&mut state);
            enabled.push((plugin.name(), plugin.reason()));
        }
        schedule.initialize(&mut world).map_err(|e| format!("the step schedule is inconsistent: {e}"))?;
        Ok(Self {
            world,
            schedule,
            enabled,
            total_steps: scene.step_count(),
            spawn_times: scene.spawn_times.clone(),
            plugins: scene.plugins.clone(),
            stop: StopRequest::default(),
            state,
            plan: scene.checkpoints.as_ref().map(|p| p.inside(&scene.out_dir)),
            checkpoints: None,
        })
    }

    /// Builds the scene, puts the checkpoint's run state into it and opens the outputs (the
    /// series CSV and the broken-bond log start with the run so far): ready to continue
    /// where the checkpoint was written. The caller has checked that the checkpoint's
    /// scenario fits this scene ([`crate::checkpoint::compat`]).
    pub fn restart(scene: &Scene, checkpoint: &Checkpoint) -> Result<Self, String> {
        if checkpoint.dt.to_bits() != scene.dt.to_bits() {
            return Err(format!(
                "the checkpoint was written with a time step of {:e} s, this scene steps {:e} s: a restart keeps the step (set solver.dt: Fixed({:e}))",
                checkpoint.dt, scene.dt, checkpoint.dt
            ));
        }
        let mut sim = Self::build(scene)?;
        if let Some(from) = continued_from(checkpoint) {
            sim.world.insert_resource(from);
        }
        let this = crate::checkpoint::this_flexdem();
        sim.state.restore(&mut sim.world, &checkpoint.sections).map_err(|e| {
            if checkpoint.written_by == this { e } else { format!("{e} (the checkpoint was written by {}, this is {this})", checkpoint.written_by) }
        })?;
        for plugin in &sim.plugins {
            plugin.open_outputs(&mut sim.world)?;
        }
        Ok(sim)
    }

    /// The run state now, as a checkpoint holding `scenario` (the scenario file's text).
    pub fn checkpoint(&mut self, scenario: &str) -> Result<Checkpoint, String> {
        let sections = self.state.save(&mut self.world)?;
        let clock = self.clock();
        Ok(Checkpoint::new(scenario, clock.step, clock.time, self.world.resource::<StepParams>().dt, sections))
    }

    /// From now on, [`Simulation::run_steps`] writes the scene's checkpoints (holding
    /// `scenario`, the scenario file's text), if it has any.
    pub fn write_checkpoints(&mut self, scenario: &str) {
        self.checkpoints = self.plan.clone().map(|plan| (plan, scenario.to_owned()));
    }

    /// The folder checkpoints go to, if the scene writes any.
    pub fn checkpoint_dir(&self) -> Option<&std::path::Path> {
        self.plan.as_ref().map(|p| p.dir.as_path())
    }

    /// The checkpoint of the run's last step (its end, `--until`, a stop by a signal), unless
    /// the run stopped on a refused state (a penetration, an overlapping batch) or one was
    /// written at this step already.
    fn checkpoint_at_end(&mut self) -> Result<(), String> {
        let Some((plan, text)) = &self.checkpoints else { return Ok(()) };
        let refused = self.world.get_resource::<crate::wall::WallPenetration>().is_some_and(|p| p.stopped.is_some())
            || self.world.get_resource::<crate::spawn::SpawnCheck>().is_some_and(|c| c.refused.is_some());
        let step = self.clock().step;
        if refused || step == 0 || plan.steps.due(step) {
            return Ok(());
        }
        let (plan, text) = (plan.clone(), text.clone());
        plan.write(&self.checkpoint(&text)?)
    }

    /// Writes the checkpoint due at this step, if one is.
    fn checkpoint_if_due(&mut self) -> Result<(), RunError> {
        let Some((plan, _)) = &self.checkpoints else { return Ok(()) };
        let clock = self.clock();
        if clock.step == 0 || !plan.steps.due(clock.step) {
            return Ok(());
        }
        let (plan, text) = self.checkpoints.take().expect("present");
        let written = self.checkpoint(&text).and_then(|c| plan.write(&c));
        self.checkpoints = Some((plan, text));
        written.map_err(|message| RunError::Output { message, step: clock.step, time: clock.time })
    }

    /// Runs one step.
    pub fn step(&mut self) -> Result<(), RunError> {
        self.schedule.run(&mut self.world);
        // The wall pass runs before the watchdog: a penetration is the earlier, causal event.
        if let Some(report) = self.world.get_resource::<crate::wall::WallPenetration>().and_then(|p| p.stopped.clone()) {
            return Err(RunError::WallPenetration(report));
        }
        if let Some(message) = self.world.get_resource::<crate::spawn::SpawnCheck>().and_then(|c| c.refused.clone()) {
            return Err(RunError::SpawnOverlap(message));
        }
        if let Some(mut report) = self.world.resource::<Blowup>().0.clone() {
            let dt = self.world.resource::<StepParams>().dt;
            let context = *self.world.resource::<StabilityContext>();
            let spawned_at = self.spawn_times.iter().rev().find(|(first, _)| *first <= report.particle).map(|s| s.1);
            report.cause = report.likely_cause(dt, &context, spawned_at);
            return Err(RunError::NonFinite(report));
        }
        self.outputs_written()
    }

    /// The sampling pass: the series row and the recording frame of the state as it is,
    /// without a step (the t = 0 of every output).
    fn sample(&mut self) -> Result<(), RunError> {
        self.world.insert_resource(SamplingOnly);
        self.schedule.run(&mut self.world);
        self.world.remove_resource::<SamplingOnly>();
        self.outputs_written()
    }

    /// An error if an output failed to write in the last pass.
    fn outputs_written(&self) -> Result<(), RunError> {
        match &self.world.resource::<WriteFailure>().0 {
            Some(message) => {
                let clock = self.clock();
                Err(RunError::Output { message: message.clone(), step: clock.step, time: clock.time })
            }
            None => Ok(()),
        }
    }

    /// From now on, [`Simulation::run_steps`] stops between two steps once `stop` is set.
    pub fn stop_on(&mut self, stop: StopRequest) {
        self.stop = stop;
    }

    /// Runs `n` steps, calling `progress` after each; stops early with
    /// [`RunError::Interrupted`] when the stop request is set.
    pub fn run_steps(&mut self, n: u64, mut progress: impl FnMut(&Clock)) -> Result<(), RunError> {
        for _ in 0..n {
            if let Some(signal) = self.stop.signal() {
                let clock = self.clock();
                return Err(RunError::Interrupted { signal, step: clock.step, time: clock.time });
            }
            self.step()?;
            self.checkpoint_if_due()?;
            progress(self.world.resource::<Clock>());
        }
        Ok(())
    }

    /// Completes the run's outputs: the last row and frame (the state the run ended in, if
    /// it is sound and the outputs still write), the series' summary and plots, the
    /// recording closed. Every output is completed even when one fails. Returns the files
    /// written.
    pub fn finish(&mut self, scenario: &str) -> Result<Vec<std::path::PathBuf>, String> {
        let (mut written, mut errors) = (Vec::new(), Vec::new());
        let sound = self.world.get_resource::<Blowup>().is_none_or(|b| b.0.is_none());
        if sound && self.outputs_written().is_ok() {
            // Before the last row, which a run that went on would not have at this step.
            if let Err(e) = self.checkpoint_at_end() {
                errors.push(e);
            }
            if let Err(e) = self.sample() {
                errors.push(e.to_string());
            }
        }
        for plugin in &self.plugins {
            match plugin.finish_outputs(&mut self.world, scenario) {
                Ok(files) => written.extend(files),
                Err(e) => errors.push(e),
            }
        }
        if let Some((plan, _)) = &self.checkpoints {
            written.extend(crate::checkpoint::written(&plan.dir));
        }
        if errors.is_empty() { Ok(written) } else { Err(errors.join("; ")) }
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

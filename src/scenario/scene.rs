//! The resolved scene: what [`super::resolve`] made of a scenario file — the enabled plugins
//! with their data, the time step and its binding bound, the names every plugin may read.

use super::{Scenario, ScenarioError, Source};
use crate::plugin::Plugin;
use crate::wall::Wall;
use crate::world::index::Index;
use crate::world::stability::StepBound;
use glam::DVec3;
use std::fmt;
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// A validated, resolved scenario: everything needed to build the step.
#[derive(Clone)]
pub struct Scene {
    /// The scenario's name (the output folder and the recording).
    pub name: String,
    /// Folder the run writes its outputs to (default `runs/<name>`).
    pub out_dir: PathBuf,
    /// The time step the run uses, s.
    pub dt: f64,
    /// Simulated duration, s.
    pub duration: f64,
    /// Gravity, m/s².
    pub gravity: DVec3,
    /// Worker threads asked for (0 = all cores).
    pub threads: usize,
    /// Smallest Rayleigh step over the particles, s (∞ without particles).
    pub rayleigh_dt: f64,
    /// The binding bound on the time step: the Rayleigh step or a plugin's.
    pub binding: StepBound,
    /// Some plugin puts energy in (loads, driven particles, moving walls).
    pub energy_input: bool,
    /// The energy ledger is written.
    pub ledger: bool,
    /// Materials, pair coefficients, group and wall names, the particle summary.
    pub index: Index,
    /// The walls (for `flexdem check`; the wall plugin holds its own).
    pub walls: Vec<Wall>,
    /// (first particle id, start time) of every spawn batch, in id order.
    pub spawn_times: Vec<(u32, f64)>,
    /// The enabled plugins, in build order.
    pub plugins: Vec<Arc<dyn Plugin>>,
    /// When the run writes checkpoints (`None`: never), the folder relative to `out_dir`.
    pub checkpoints: Option<crate::checkpoint::CheckpointPlan>,
    /// The checkpoint whose bodies are the state at t = 0 (`start_from`).
    pub start_from: Option<Arc<crate::checkpoint::Checkpoint>>,
    /// Located warnings: the scene runs, but a setting is unwise (printed by `check` and `run`).
    pub warnings: Vec<ScenarioError>,
}

impl fmt::Debug for Scene {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let plugins: Vec<_> = self.plugins.iter().map(|p| p.name()).collect();
        f.debug_struct("Scene").field("name", &self.name).field("dt", &self.dt).field("plugins", &plugins).finish_non_exhaustive()
    }
}

/// Above this fraction of the binding stability limit, `check` and `run` warn.
pub const MAX_ADVISED_FRACTION: f64 = 0.4;

impl Scene {
    /// Reads, parses and resolves a scenario file.
    pub fn load(path: &Path) -> Result<Scene, ScenarioError> {
        Scene::load_edited(path, |_| {})
    }

    /// Reads and parses a scenario file, lets `edit` change it (benches and tests drop the
    /// outputs, say), then resolves it.
    pub fn load_edited(path: &Path, edit: impl FnOnce(&mut Scenario)) -> Result<Scene, ScenarioError> {
        let (mut scenario, source) = super::load_file(path)?;
        edit(&mut scenario);
        let base = path.parent().unwrap_or(Path::new("."));
        super::resolve::resolve(&scenario, &source, base)
    }

    /// Parses and resolves scenario text (`file` names it in errors; relative asset paths
    /// are taken from `base`).
    pub fn from_str(file: &str, text: &str, base: &Path) -> Result<Scene, ScenarioError> {
        let text = text.strip_prefix('\u{feff}').unwrap_or(text);
        let scenario = super::parse_str(file, text)?;
        Scene::resolve(&scenario, &Source { file: file.to_owned(), text: text.to_owned() }, base)
    }

    /// Resolves a parsed scenario (see [`super::resolve`]).
    pub fn resolve(scenario: &Scenario, src: &Source, base: &Path) -> Result<Scene, ScenarioError> {
        super::resolve::resolve(scenario, src, base)
    }

    /// Total number of particles over all spawn batches.
    pub fn particle_count(&self) -> usize {
        self.index.particles.count
    }

    /// Number of steps that cover the duration.
    pub fn step_count(&self) -> u64 {
        (self.duration / self.dt).round().max(1.0) as u64
    }

    /// Drops every output (series, plots, recording): for benches and tests that only step.
    pub fn drop_outputs(&mut self) {
        self.plugins.retain(|p| !p.writes_outputs());
        self.ledger = false;
        self.checkpoints = None;
    }

    /// The plugin of that name, if enabled.
    pub fn plugin(&self, name: &str) -> Option<&dyn Plugin> {
        self.plugins.iter().find(|p| p.name() == name).map(|p| p.as_ref())
    }
}

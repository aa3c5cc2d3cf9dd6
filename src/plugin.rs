//! The plugin trait. A plugin is resolved from its own scenario section (its `resolve`
//! returns `None` when the scene does not need it), then builds its resources and systems
//! from what it resolved and the shared [`BuildCtx`]. The list of plugins is the resolution
//! pipeline, `src/scenario/resolve.rs`; `flexdem check` prints every enabled plugin with
//! its reason and its bound on the time step.

use crate::world::run_state::RunState;
use crate::world::index::Index;
use crate::world::series::Diagnostic;
use crate::world::stability::StepBound;
use bevy_ecs::prelude::*;
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// What every plugin's build may read besides its own resolved data.
#[derive(Clone, Copy)]
pub struct BuildCtx<'a> {
    /// Names, materials and the particle summary of the scene.
    pub index: &'a Index,
    /// The time step, s.
    pub dt: f64,
    /// Steps the run's duration covers.
    pub steps: u64,
    /// The binding bound on the time step (the smallest of all plugins').
    pub binding: StepBound,
    /// Some plugin puts energy in (loads, driven particles, moving walls).
    pub energy_input: bool,
    /// The energy ledger is written (a Csv with the Energy series).
    pub ledger: bool,
    /// The folder outputs are written to.
    pub out_dir: &'a Path,
    /// Every enabled plugin (the diagnostics plugin asks them for their series and terms).
    pub plugins: &'a [Arc<dyn Plugin>],
}

/// A capability of the engine, resolved for one scene.
pub trait Plugin: Send + Sync {
    /// Short name shown by `flexdem check`.
    fn name(&self) -> &'static str;
    /// Why the scene needs this plugin (shown by `flexdem check`).
    fn reason(&self) -> String;
    /// Its bound on the time step, if it has one (the smallest over all plugins binds).
    fn step_bound(&self) -> Option<StepBound> {
        None
    }
    /// It puts energy into the scene (work of loads, driven particles or moving walls).
    fn energy_input(&self) -> bool {
        false
    }
    /// Series it adds by itself to a `Csv` output (and so to the plots and the recording).
    fn series(&self) -> Vec<Box<dyn Diagnostic>> {
        Vec::new()
    }
    /// It only writes files (series, plots, a recording): the physics runs without it.
    fn writes_outputs(&self) -> bool {
        false
    }
    /// Inserts resources and adds systems (each inside one [`crate::schedule::Stage`] or
    /// one of its sub-sets).
    fn build(&self, ctx: &BuildCtx, world: &mut World, schedule: &mut Schedule) -> Result<(), String>;
    /// Declares the run state it owns: what a checkpoint saves of its resources and
    /// entities, and how a restart puts it back (configuration is built again instead).
    fn run_state(&self, _state: &mut RunState) {}
    /// Creates the plugin's output files, before the first step (never by `flexdem check`).
    /// An error names the file and why it cannot be written.
    fn open_outputs(&self, _world: &mut World) -> Result<(), String> {
        Ok(())
    }
    /// Completes the outputs after the last step (or a stop); returns the files written.
    fn finish_outputs(&self, _world: &mut World, _scenario: &str) -> Result<Vec<PathBuf>, String> {
        Ok(Vec::new())
    }
}

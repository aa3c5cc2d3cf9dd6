//! Checkpoint and restart: the whole run state in one file, and a run that continues from it
//! bit for bit.
//!
//! A checkpoint holds the scenario text that wrote it, the clock, and every piece of run
//! state the plugins declared ([`crate::world::run_state::RunState`]: particles, contact
//! histories, bonds, dissipators, spawn progress, energy accumulators, the series so far).
//! A restart builds the scene from its own scenario, which must match the checkpoint's
//! except where [`crate::scenario::restart`] allows (duration, outputs, generators that have
//! not started), then puts the state back. The series CSV and the broken-bond log of a
//! restarted run hold the whole run from t = 0; its recording (a file of its own, under the
//! first part's recording id) holds the frames after the restart. A scene's `start_from` takes only the bodies' state, at t = 0.

pub mod particles;

use crate::world::frames::FrameSteps;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// First field of every checkpoint file.
const MAGIC: &str = "flexdem checkpoint";
/// Layout version of the file (bump it when a state type changes).
/// 2: the impact of a `Kinetic` series is an event of the log (`events`), not its own
/// state; optional sections (an output's, named with a trailing `?`: the recording's id).
const FORMAT: u32 = 2;

/// A checkpoint file's content.
#[derive(Serialize, Deserialize, Debug)]
pub struct Checkpoint {
    magic: String,
    format: u32,
    /// flexdem's version and commit that wrote it.
    pub written_by: String,
    /// The scenario file's text.
    pub scenario: String,
    /// Completed steps.
    pub step: u64,
    /// Simulated time, s.
    pub time: f64,
    /// The time step, s (a continued run keeps it; a scene started from it may change it).
    pub dt: f64,
    /// The encoded run state, by name.
    pub sections: Vec<(String, Vec<u8>)>,
    /// The file it was read from (not in the file): a continued run's outputs find the
    /// first part's files by it.
    #[serde(skip)]
    pub file: Option<PathBuf>,
}

impl Checkpoint {
    /// A checkpoint of the given state.
    pub fn new(scenario: &str, step: u64, time: f64, dt: f64, sections: Vec<(String, Vec<u8>)>) -> Self {
        let written_by = this_flexdem();
        Checkpoint { magic: MAGIC.to_owned(), format: FORMAT, written_by, scenario: scenario.to_owned(), step, time, dt, sections, file: None }
    }

    /// Writes the file whole or not at all (a temporary file renamed into place), so a crash
    /// while writing never leaves a half checkpoint under the name.
    pub fn write(&self, path: &Path) -> Result<(), String> {
        let bytes = postcard::to_stdvec(self).map_err(|e| format!("cannot encode the checkpoint {}: {e}", path.display()))?;
        let partial = path.with_extension("partial");
        std::fs::write(&partial, bytes).map_err(|e| format!("cannot write the checkpoint {}: {e}", partial.display()))?;
        std::fs::rename(&partial, path).map_err(|e| format!("cannot write the checkpoint {}: {e}", path.display()))
    }

    /// Reads a checkpoint; an error says what the file is if it is not one of ours.
    pub fn read(path: &Path) -> Result<Self, String> {
        let bytes = std::fs::read(path).map_err(|e| format!("cannot read the checkpoint {}: {e}", path.display()))?;
        let not_ours = || format!("{} is not a flexdem checkpoint (written by `Checkpoint(...)` in a scenario's outputs)", path.display());
        let head: (String, u32) = postcard::take_from_bytes::<(String, u32)>(&bytes).map(|(h, _)| h).map_err(|_| not_ours())?;
        if head.0 != MAGIC {
            return Err(not_ours());
        }
        if head.1 != FORMAT {
            return Err(format!("{} is a checkpoint of format {}, this flexdem reads format {FORMAT}: run the scene that wrote it again, or continue it with the flexdem that wrote it", path.display(), head.1));
        }
        let checkpoint: Checkpoint = postcard::from_bytes(&bytes).map_err(|e| format!("the checkpoint {} is damaged ({e}): it was cut short or changed", path.display()))?;
        Ok(Checkpoint { file: Some(path.to_owned()), ..checkpoint })
    }
}

/// `flexdem 0.1.0 (<commit>)`: the version and commit a checkpoint records.
pub fn this_flexdem() -> String {
    format!("flexdem {} ({})", env!("CARGO_PKG_VERSION"), env!("FLEXDEM_COMMIT"))
}

/// When a run writes checkpoints, and where.
#[derive(Clone, Debug)]
pub struct CheckpointPlan {
    /// Folder, relative to the run folder.
    pub dir: PathBuf,
    /// The steps that write one.
    pub steps: FrameSteps,
    /// Keep only the newest (the default checkpoints of a long run).
    pub only_last: bool,
}

impl CheckpointPlan {
    /// The plan with its folder inside `out_dir`, the run folder.
    pub fn inside(&self, out_dir: &Path) -> Self {
        CheckpointPlan { dir: out_dir.join(&self.dir), ..self.clone() }
    }

    /// The file of the checkpoint at `step`: `step_<step>.checkpoint`.
    pub fn path(&self, step: u64) -> PathBuf {
        self.dir.join(format!("step_{step:09}.checkpoint"))
    }

    /// `every 0.5 s and at the last step into checkpoints/, the newest kept` (for `check`).
    pub fn describe(&self, dt: f64) -> String {
        let when = self.steps.describe(dt);
        let kept = if self.only_last { ", the newest kept" } else { "" };
        format!("{when}{}at the last step into {}/{kept}", if when.is_empty() { "" } else { " and " }, self.dir.display())
    }

    /// Writes `checkpoint` into the folder (and, keeping only the newest, removes the
    /// older ones once it is complete).
    pub fn write(&self, checkpoint: &Checkpoint) -> Result<(), String> {
        std::fs::create_dir_all(&self.dir).map_err(|e| format!("cannot create the checkpoint folder {}: {e}", self.dir.display()))?;
        let path = self.path(checkpoint.step);
        checkpoint.write(&path)?;
        if self.only_last {
            for old in written(&self.dir).into_iter().filter(|p| *p != path) {
                std::fs::remove_file(&old).map_err(|e| format!("cannot remove the older checkpoint {}: {e}", old.display()))?;
            }
        }
        Ok(())
    }
}

/// Particle-steps above which a run without a `Checkpoint` output writes its own: about a
/// minute of wall time at this machine's 1.6e7 particle-steps/s on one core.
const LONG_RUN: f64 = 1e9;

/// The checkpoints of a run: those of its `Checkpoint` output, else, for a long run that
/// writes outputs, one every 10 % of the duration of which the newest is kept. Either way,
/// one more at the run's last step ([`crate::Simulation::finish`]).
/// `asked` is the `Checkpoint` output's (dir, interval, times); `outputs` whether the run
/// writes any.
pub fn plan(asked: Option<(&str, Option<f64>, &[f64])>, outputs: bool, dt: f64, steps: u64, particles: usize) -> Option<CheckpointPlan> {
    match asked {
        Some((dir, interval, times)) => Some(CheckpointPlan { dir: PathBuf::from(dir), steps: FrameSteps::new(interval, times, dt), only_last: false }),
        None if outputs && steps as f64 * particles as f64 > LONG_RUN => {
            let every = (steps / 10).max(1);
            Some(CheckpointPlan { dir: PathBuf::from("checkpoints"), steps: FrameSteps::new(Some(every as f64 * dt), &[], dt), only_last: true })
        }
        None => None,
    }
}

/// The checkpoints in a folder, oldest first (their names sort by step).
pub fn written(dir: &Path) -> Vec<PathBuf> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(dir)
        .into_iter()
        .flatten()
        .flatten()
        .map(|e| e.path())
        .filter(|p| p.extension().is_some_and(|e| e == "checkpoint"))
        .collect();
    files.sort();
    files
}

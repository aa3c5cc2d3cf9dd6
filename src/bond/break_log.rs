//! The broken-bond log, `broken_bonds.csv` in the run folder: one row per bond as it breaks
//! (time, ends, type, place, the stresses at failure, the criterion, the energy lost),
//! flushed in the step it broke, so that a run that stops keeps every break before it.

use super::{BreakCriterion, BrokenBonds};
use crate::output::WriteFailure;
use bevy_ecs::prelude::*;
use serde::Serialize;
use std::fs::File;
use std::path::PathBuf;

/// File name of the log inside the run folder.
pub const FILE: &str = "broken_bonds.csv";

/// The log while the run writes it.
#[derive(Resource)]
pub struct BreakLog {
    /// The file.
    pub path: PathBuf,
    writer: Option<csv::Writer<File>>,
    /// Entries of [`BrokenBonds`] already written.
    written: usize,
}

impl BreakLog {
    /// A log to be written at `path` (created by [`BreakLog::open`]).
    pub fn new(path: PathBuf) -> Self {
        BreakLog { path, writer: None, written: 0 }
    }

    /// Creates the file with its header.
    pub fn open(&mut self) -> Result<(), String> {
        let cannot = |e: &dyn std::fmt::Display| format!("cannot create the broken-bond log {}: {e}", self.path.display());
        if let Some(dir) = self.path.parent() {
            std::fs::create_dir_all(dir).map_err(|e| cannot(&e))?;
        }
        let mut w = csv::Writer::from_path(&self.path).map_err(|e| cannot(&e))?;
        w.write_record(HEADER).and_then(|()| w.flush().map_err(csv::Error::from)).map_err(|e| cannot(&e))?;
        self.writer = Some(w);
        Ok(())
    }
}

const HEADER: [&str; 11] = ["time_s", "i", "j", "bond_type", "x_m", "y_m", "z_m", "sigma_max_Pa", "tau_max_Pa", "criterion", "energy_J"];

#[derive(Serialize)]
struct Row<'a>(f64, u32, u32, &'a str, f64, f64, f64, f64, f64, &'static str, f64);

/// Appends the bonds broken since the last call, then flushes.
pub fn write_break_log(broken: Res<BrokenBonds>, mut log: ResMut<BreakLog>, mut failure: ResMut<WriteFailure>) {
    let new = &broken.0[log.written.min(broken.0.len())..];
    let Some(w) = log.writer.as_mut() else { return };
    if new.is_empty() {
        return;
    }
    let mut result = Ok(());
    for b in new {
        let criterion = match b.criterion {
            BreakCriterion::Tension => "tension",
            BreakCriterion::Shear => "shear",
        };
        let [x, y, z] = b.position.to_array();
        result = result.and_then(|()| w.serialize(Row(b.time, b.particles.0, b.particles.1, &b.kind, x, y, z, b.sigma_max, b.tau_max, criterion, b.energy)));
    }
    let result = result.and_then(|()| w.flush().map_err(csv::Error::from));
    log.written = broken.0.len();
    if let Err(e) = result {
        failure.report(format!("cannot write the broken-bond log {}: {e}", log.path.display()));
    }
}

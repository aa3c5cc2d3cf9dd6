//! Output files and their failures. Every output is opened (created) before the first step,
//! by [`crate::plugin::Plugin::open_outputs`], so that a folder that cannot be written stops
//! the run before it starts, not after hours; `flexdem check` never opens them, so it never
//! touches an earlier run's files. A write that fails during the run (disk full) is put in
//! [`WriteFailure`]: the step that saw it ends the run ([`crate::RunError::Output`]) instead
//! of running on without its output.

use bevy_ecs::prelude::*;

/// The first output write that failed in this run, with the file it concerns.
#[derive(Resource, Debug, Default)]
pub struct WriteFailure(pub Option<String>);

impl WriteFailure {
    /// Records a failure (the first one is kept: it is the cause, later ones follow from it).
    pub fn report(&mut self, message: String) {
        self.0.get_or_insert(message);
    }
}

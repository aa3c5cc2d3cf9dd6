//! Plugins: each capability looks at the scene and adds its systems only when needed.
//!
//! To add a capability, write one file with a type implementing [`Plugin`] and list it in
//! [`all_plugins`]. `flexdem check` prints every enabled plugin with its reason.

use crate::scenario::Scene;
use bevy_ecs::prelude::*;
use std::path::PathBuf;

/// A capability of the engine.
pub trait Plugin {
    /// Short name shown by `flexdem check`.
    fn name(&self) -> &'static str;
    /// Why the scene needs this plugin, or `None` if it does not.
    fn wanted(&self, scene: &Scene) -> Option<String>;
    /// Inserts resources and adds systems (each inside one [`crate::schedule::StepSet`]).
    fn build(&self, scene: &Scene, world: &mut World, schedule: &mut Schedule) -> Result<(), String>;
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

/// Every plugin, in build order.
pub fn all_plugins() -> Vec<Box<dyn Plugin>> {
    vec![
        Box::new(crate::spawn::SpawnPlugin),
        Box::new(crate::integrate::IntegratePlugin),
        Box::new(crate::broad_phase::BroadPhasePlugin),
        Box::new(crate::contact::ParticleContactPlugin),
        Box::new(crate::wall::WallContactPlugin),
        Box::new(crate::contact::RollingFrictionPlugin),
        Box::new(crate::bond::BondPlugin),
        Box::new(crate::bond::BreakagePlugin),
        Box::new(crate::drive::LoadPlugin),
        Box::new(crate::drive::DampingPlugin),
        Box::new(crate::diagnostics::DiagnosticsPlugin),
        #[cfg(feature = "record")]
        Box::new(crate::record::RecordPlugin),
    ]
}

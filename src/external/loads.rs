//! Constant loads on particles (the generators' `load` field). Plugin: [`LoadPlugin`].

use crate::plugin::{BuildCtx, Plugin};
use crate::schedule::{stepping, DiagnosticsSystems, PostForceSystems};
use crate::world::energy::{Account, Bodies, EnergyTerms};
use crate::world::time::StepParams;
use crate::world::components::*;
use crate::world::table::single_table;
use crate::world::run_state::RunState;
use bevy_ecs::prelude::*;
use glam::DVec3;

/// Constant external forces: particle rows and their force, N.
#[derive(Resource, Clone, Debug, Default)]
pub struct ExternalLoads(pub Vec<(u32, DVec3)>);

/// Adds the constant loads to their particles.
pub fn apply_loads(loads: Res<ExternalLoads>, mut q: Query<&mut Force, With<Particle>>) {
    let Some(mut force) = single_table(q.contiguous_iter_mut().expect("dense particle table")) else { return };
    let force = force.bypass_change_detection();
    for &(row, f) in &loads.0 {
        if let Some(slot) = force.get_mut(row as usize) {
            slot.0 += f;
        }
    }
}

/// Work the constant loads have done since the start, J.
#[derive(Resource, Clone, Copy, Debug, Default, serde::Serialize, serde::Deserialize)]
pub struct LoadWork(pub f64);

/// Adds this step's work of the loads, F · v at the end of the step.
fn accrue_load_work(loads: Res<ExternalLoads>, b: Res<Bodies>, solver: Res<StepParams>, mut work: ResMut<LoadWork>) {
    // Loads of batches not spawned yet have no particle yet.
    let power: f64 = loads.0.iter().filter_map(|&(row, f)| b.v.get(row as usize).map(|v| f.dot(*v))).sum();
    work.0 += power * solver.dt;
}

/// Constant loads from the generators' `load` field.
pub struct LoadPlugin {
    loads: Vec<(u32, DVec3)>,
}

impl LoadPlugin {
    /// On when some particle carries a load: (particle id, force in N).
    pub fn resolve(loads: Vec<(u32, DVec3)>) -> Option<Self> {
        (!loads.is_empty()).then_some(LoadPlugin { loads })
    }
}

impl Plugin for LoadPlugin {
    fn run_state(&self, state: &mut RunState) {
        state.resource::<LoadWork>("loads.work");
    }
    fn name(&self) -> &'static str {
        "load"
    }
    fn reason(&self) -> String {
        format!("constant loads on {} particles", self.loads.len())
    }
    fn energy_input(&self) -> bool {
        true
    }
    fn build(&self, ctx: &BuildCtx, world: &mut World, schedule: &mut Schedule) -> Result<(), String> {
        world.insert_resource(ExternalLoads(self.loads.clone()));
        schedule.add_systems(apply_loads.in_set(PostForceSystems::Loads));
        if ctx.ledger {
            world.resource_mut::<EnergyTerms>().register("input", Account::Input, |w| w.resource::<LoadWork>().0);
            world.init_resource::<LoadWork>();
            schedule.add_systems(accrue_load_work.run_if(stepping).in_set(DiagnosticsSystems::Terms));
        }
        Ok(())
    }
}

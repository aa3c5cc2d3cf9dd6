//! Spawning: generator batches enter the world when their start time has come, in the
//! Spawn stage, so timed insertion and the initial spawn are one mechanism.
//! Plugin: [`SpawnPlugin`]; layouts in [`generators`].

pub mod generators;

use crate::plugin::Plugin;
use crate::scenario::{Scene, SpawnBatch};
use crate::schedule::StepSet;
use crate::solver::Clock;
use bevy_ecs::prelude::*;

/// Batches not spawned yet, in order of start time.
#[derive(Resource, Debug, Default)]
pub struct PendingSpawns(pub Vec<SpawnBatch>);

/// Names of particle groups, indexed by [`crate::components::GroupIndex`].
#[derive(Resource, Debug, Default, Clone)]
pub struct GroupNames(pub Vec<String>);

/// Spawns every batch whose start time is not after the current time.
pub fn spawn_due(world: &mut World) {
    let time = world.resource::<Clock>().time;
    let due: Vec<SpawnBatch> = {
        let mut pending = world.resource_mut::<PendingSpawns>();
        let split = pending.0.iter().take_while(|b| b.start_time <= time + 1e-12).count();
        pending.0.drain(..split).collect()
    };
    for batch in due {
        world.spawn_batch(batch.particles);
        if !batch.bonds.is_empty() {
            world.spawn_batch(batch.bonds);
            if let Some(mut topology) = world.get_resource_mut::<crate::bond::BondTopology>() {
                topology.stale = true;
            }
        }
    }
}

/// Puts the generators' particles into the world.
pub struct SpawnPlugin;

impl Plugin for SpawnPlugin {
    fn name(&self) -> &'static str {
        "spawn"
    }
    fn wanted(&self, scene: &Scene) -> Option<String> {
        (!scene.spawns.is_empty()).then(|| format!("{} particles in {} batches", scene.particle_count(), scene.spawns.len()))
    }
    fn build(&self, scene: &Scene, world: &mut World, schedule: &mut Schedule) -> Result<(), String> {
        world.insert_resource(PendingSpawns(scene.spawns.clone()));
        world.insert_resource(GroupNames(scene.groups.clone()));
        let pending = |p: Res<PendingSpawns>| !p.0.is_empty();
        schedule.add_systems(spawn_due.run_if(pending).in_set(StepSet::Spawn));
        Ok(())
    }
}

//! Spawning: generator batches enter the world when their start time has come, in the
//! Spawn stage, so timed insertion and the initial spawn are one mechanism.
//! Plugin: [`SpawnPlugin`]; layouts in [`generators`].

pub mod generators;
pub mod overlap;

use crate::components::{MaterialIndex, Motion, Particle, ParticleId, Position, Radius};
use crate::plugin::Plugin;
use crate::scenario::bonds::AutoBond;
use crate::scenario::{Scene, SpawnBatch};
use crate::schedule::StepSet;
use crate::solver::Clock;
use bevy_ecs::prelude::*;

/// Batches not spawned yet, in order of start time.
#[derive(Resource, Debug, Default)]
pub struct PendingSpawns(pub Vec<SpawnBatch>);

/// What a batch spawned during the run is checked with against the particles already there.
#[derive(Resource, Debug, Clone)]
pub struct SpawnCheck {
    /// Overlap tolerance, fraction of the smaller radius.
    pub tolerance: f64,
    /// Auto-bonding rules: pairs they bond may overlap.
    pub rules: Vec<AutoBond>,
    /// Set when a batch was refused: the run stops with this message.
    pub refused: Option<String>,
}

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
        if batch.start_time > 0.0
            && let Some(message) = refusal(world, &batch)
        {
            world.resource_mut::<SpawnCheck>().refused = Some(message);
            return;
        }
        world.spawn_batch(batch.particles);
        if !batch.bonds.is_empty() {
            world.spawn_batch(batch.bonds);
            if let Some(mut topology) = world.get_resource_mut::<crate::bond::BondTopology>() {
                topology.stale = true;
            }
        }
    }
}

/// Why a batch due during the run cannot enter: it overlaps a particle already there.
fn refusal(world: &mut World, batch: &SpawnBatch) -> Option<String> {
    let check = world.get_resource::<SpawnCheck>()?.clone();
    let mut q = world.query_filtered::<(&ParticleId, &Position, &Radius, &Motion, &MaterialIndex), With<Particle>>();
    let mut present: Vec<_> = q.iter(world).map(|(id, x, r, m, mat)| (id.0, x.0, r.0, *m, mat.0)).collect();
    present.sort_unstable_by_key(|p| p.0);
    let first_new = present.len();
    present.extend(batch.particles.iter().map(|p| (p.id.0, p.position.0, p.radius.0, p.motion, p.material.0)));
    let spheres: Vec<overlap::Sphere> = present.iter().map(|p| overlap::Sphere { x: p.1, r: p.2, free: p.3 == Motion::Free }).collect();
    // Ids are rows here: the batch's ids follow those present.
    let x: Vec<_> = spheres.iter().map(|s| s.x).collect();
    let materials: Vec<u16> = present.iter().map(|p| p.4).collect();
    let bonded = overlap::bonded_pairs(batch.bonds.iter().map(|b| (b.i, b.j)), &check.rules, batch.start_time, &x, &materials);
    let overlap::Overlap::Pair { a, b, depth } = overlap::pair_overlap(&spheres, first_new, &bonded, check.tolerance)? else { return None };
    let (pa, pb) = (present[a], present[b]);
    Some(format!(
        "{}: the batch due at t = {} s would create particle {} at {:?} overlapping particle {} at {:?} by {depth:.3e} m ({:.0} % of the smaller radius): \
         the first step would catapult them apart. Spawn it where the space is free, later, or raise solver.overlap_tolerance",
        batch.generator.1,
        batch.start_time,
        pb.0,
        pb.1.to_array(),
        pa.0,
        pa.1.to_array(),
        100.0 * depth / pa.2.min(pb.2)
    ))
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
        world.insert_resource(SpawnCheck { tolerance: scene.scenario.solver.overlap_tolerance, rules: scene.auto_bonds.clone(), refused: None });
        world.insert_resource(GroupNames(scene.groups.clone()));
        let pending = |p: Res<PendingSpawns>| !p.0.is_empty();
        schedule.add_systems(spawn_due.run_if(pending).in_set(StepSet::Spawn));
        Ok(())
    }
}

//! Spawning: generator batches enter the world when their start time has come, in the
//! Spawn stage, so timed insertion and the initial spawn are one mechanism.
//! Plugin: [`SpawnPlugin`]; layouts in [`generators`].

pub mod budget;
pub mod config;
pub mod generators;
pub mod overlap;
pub mod resolve;

use crate::world::components::{AngularVelocity, Mass, MaterialIndex, MomentOfInertia, Motion, Particle, ParticleId, Position, Radius, Velocity};
use crate::plugin::{BuildCtx, Plugin};
use crate::bond::auto_bond::AutoBond;
use crate::bond::Bond;
use crate::wall::{Wall, WallOffset};
use crate::wall::WallIndex;
use crate::world::components::ParticleBundle;
use glam::DVec3;
use crate::schedule::{DiagnosticsSystems, SpawnSystems};
use crate::world::energy::{mechanical_energy, Account, EnergyTerms};
use crate::world::time::StepParams;
use crate::world::time::Clock;
use crate::world::run_state::RunState;
use bevy_ecs::prelude::*;

/// Particles that appear together at one simulated time, with the bonds among them.
#[derive(Clone, Debug)]
pub struct SpawnBatch {
    /// Simulated time of appearance, s.
    pub start_time: f64,
    /// The particles; their ids (= table rows) follow the order of start times.
    pub particles: Vec<ParticleBundle>,
    /// Bonds between particles of this batch.
    pub bonds: Vec<Bond>,
    /// Constant external force on each particle of the batch, N.
    pub load: DVec3,
    /// The generator it comes from (index in the scenario), and where that is written
    /// (`file:line:col`, for errors found when the batch spawns).
    pub generator: (usize, String),
}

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

/// Names of particle groups, indexed by [`crate::world::components::GroupIndex`].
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
        // The bond plugin spawns the batch's bonds in the next sub-set.
        world.spawn_batch(batch.particles);
    }
}

/// Why a batch due during the run cannot enter: it overlaps a particle already there.
/// (id, position, radius, motion, material) of a particle.
type Placed = (u32, DVec3, f64, Motion, u16);

/// The deepest overlap of a particle at `first_new` or after with one before it, among
/// `placed` (in id order), beyond the tolerance; bonded pairs (`bonds` and those of the
/// rules at `time`) may overlap.
fn first_overlap(check: &SpawnCheck, placed: &[Placed], first_new: usize, bonds: impl Iterator<Item = (u32, u32)>, time: f64) -> Option<(Placed, Placed, f64)> {
    let spheres: Vec<overlap::Sphere> = placed.iter().map(|p| overlap::Sphere { x: p.1, r: p.2, free: p.3 == Motion::Free }).collect();
    // Ids are rows here.
    let x: Vec<_> = spheres.iter().map(|s| s.x).collect();
    let materials: Vec<u16> = placed.iter().map(|p| p.4).collect();
    let bonded = overlap::bonded_pairs(bonds, &check.rules, time, &x, &materials);
    let overlap::Overlap::Pair { a, b, depth } = overlap::pair_overlap(&spheres, first_new, &bonded, check.tolerance)? else { return None };
    Some((placed[a], placed[b], depth))
}

/// Every particle present, in id order.
fn placed(world: &mut World) -> Vec<Placed> {
    let mut q = world.query_filtered::<(&ParticleId, &Position, &Radius, &Motion, &MaterialIndex), With<Particle>>();
    let mut present: Vec<Placed> = q.iter(world).map(|(id, x, r, m, mat)| (id.0, x.0, r.0, *m, mat.0)).collect();
    present.sort_unstable_by_key(|p| p.0);
    present
}

/// A scene started from a checkpoint's bodies (`start_from`): why its own particles at
/// t = 0 cannot join them (the first overlap), if they cannot.
pub fn start_overlap(world: &mut World) -> Option<String> {
    let check = world.get_resource::<SpawnCheck>()?.clone();
    let loaded = world.get_resource::<crate::world::run_state::LoadedParticles>()?.0 as usize;
    let present = placed(world);
    let bonds: Vec<(u32, u32)> = world.query::<&Bond>().iter(world).map(|b| (b.i, b.j)).collect();
    if let Some((pa, pb, depth)) = first_overlap(&check, &present, loaded, bonds.into_iter(), 0.0) {
        return Some(format!(
            "start_from: particle {} of this scene at {:?} overlaps particle {} of the loaded state at {:?} by {depth:.3e} m ({:.0} % of the smaller radius): place the new particles where the settled ones leave space",
            pb.0,
            pb.1.to_array(),
            pa.0,
            pa.1.to_array(),
            100.0 * depth / pa.2.min(pb.2)
        ));
    }
    // A wall shared with the checkpoint stands where it had moved to, which the check made
    // while resolving (walls at their t = 0 place) could not know.
    let mut q = world.query::<(&WallIndex, &Wall, &WallOffset)>();
    let mut walls: Vec<(u16, Wall, DVec3)> = q.iter(world).filter(|(_, w, _)| w.stands_at(0.0)).map(|(i, w, o)| (i.0, w.clone(), o.0)).collect();
    walls.sort_by_key(|w| w.0);
    let shapes: Vec<(&crate::wall::WallShape, DVec3)> = walls.iter().map(|(_, w, o)| (&w.shape, *o)).collect();
    let spheres: Vec<overlap::Sphere> = present.iter().map(|p| overlap::Sphere { x: p.1, r: p.2, free: p.3 == Motion::Free }).collect();
    let overlap::Overlap::Wall { p, wall, depth } = overlap::wall_overlap(&spheres, loaded, &shapes, check.tolerance)? else { return None };
    let (id, x, r) = (present[p].0, present[p].1, present[p].2);
    Some(format!(
        "start_from: particle {id} of this scene at {:?} overlaps the wall \"{}\" by {depth:.3e} m ({:.0} % of its radius), the wall standing where the loaded state had moved it ({:.4} m from its place at t = 0): place the new particles clear of it",
        x.to_array(),
        walls[wall].1.name,
        100.0 * depth / r,
        walls[wall].2
    ))
}

fn refusal(world: &mut World, batch: &SpawnBatch) -> Option<String> {
    let check = world.get_resource::<SpawnCheck>()?.clone();
    let mut present = placed(world);
    let first_new = present.len();
    // The batch's ids follow those present.
    present.extend(batch.particles.iter().map(|p| (p.id.0, p.position.0, p.radius.0, p.motion, p.material.0)));
    let (pa, pb, depth) = first_overlap(&check, &present, first_new, batch.bonds.iter().map(|b| (b.i, b.j)), batch.start_time)?;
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

/// Kinetic and potential energy the particles spawned after the start brought in, J.
#[derive(Resource, Clone, Copy, Debug, Default, serde::Serialize, serde::Deserialize)]
pub struct EnteredEnergy {
    /// Their energy as they entered, J.
    pub energy: f64,
    /// Particles accounted for (ids below this): those of the start are the reference.
    counted: u32,
}

/// Adds the energy of the particles spawned this step to [`EnteredEnergy`], measured at the
/// end of their first step (in free flight velocity Verlet keeps kinetic plus potential
/// energy exactly). Walks the particles only on a step that spawned some.
type EnteringQuery<'w, 's> = Query<'w, 's, (&'static ParticleId, &'static Position, &'static Velocity, &'static AngularVelocity, &'static Mass, &'static MomentOfInertia, &'static Motion), With<Particle>>;

fn count_entered_energy(mut entered: ResMut<EnteredEnergy>, solver: Res<StepParams>, q: EnteringQuery) {
    let count = q.iter().len() as u32;
    if count == entered.counted {
        return;
    }
    let seen = entered.counted;
    let new = q.iter().filter(|p| p.0.0 >= seen && *p.6 == Motion::Free);
    entered.energy += new.fold(0.0, |e, (_, x, v, w, m, i, _)| e + mechanical_energy(m.0, i.0, x.0, v.0, w.0, solver.gravity));
    entered.counted = count;
}

/// Puts the generators' particles into the world.
pub struct SpawnPlugin {
    batches: Vec<SpawnBatch>,
    groups: Vec<String>,
    tolerance: f64,
    rules: Vec<AutoBond>,
}

impl SpawnPlugin {
    /// On when some generator makes particles. `tolerance` is the overlap allowed to later
    /// batches (fraction of the smaller radius), `rules` the auto-bonding rules whose pairs
    /// may overlap.
    pub fn resolve(batches: &[SpawnBatch], groups: &[String], tolerance: f64, rules: &[AutoBond]) -> Option<Self> {
        (!batches.is_empty()).then(|| SpawnPlugin {
            batches: batches.to_vec(),
            groups: groups.to_vec(),
            tolerance,
            rules: rules.to_vec(),
        })
    }
}

impl Plugin for SpawnPlugin {
    fn run_state(&self, state: &mut RunState) {
        // The batches are the new build's: those whose particles the checkpoint holds are gone.
        state.custom("spawn.pending", |_| (), |world, ()| {
            let present = world.query_filtered::<(), With<Particle>>().iter(world).count() as u32;
            let time = world.resource::<Clock>().time;
            let mut pending = world.resource_mut::<PendingSpawns>();
            pending.0.retain(|b| b.particles.first().map_or(b.start_time > time, |p| p.id.0 >= present));
            // The particles there are the reference of the energy entering later (a
            // continued run then puts its own account back).
            world.resource_mut::<EnteredEnergy>().counted = present;
            Ok(())
        })
        .initial_state();
        state.resource::<EnteredEnergy>("spawn.entered_energy");
    }
    fn name(&self) -> &'static str {
        "spawn"
    }
    fn reason(&self) -> String {
        let count: usize = self.batches.iter().map(|b| b.particles.len()).sum();
        format!("{count} particles in {} batches", self.batches.len())
    }
    fn energy_input(&self) -> bool {
        self.batches.iter().flat_map(|b| &b.particles).any(|p| p.motion == Motion::Driven)
    }
    fn build(&self, _ctx: &BuildCtx, world: &mut World, schedule: &mut Schedule) -> Result<(), String> {
        world.insert_resource(PendingSpawns(self.batches.clone()));
        world.insert_resource(SpawnCheck { tolerance: self.tolerance, rules: self.rules.clone(), refused: None });
        world.insert_resource(GroupNames(self.groups.clone()));
        let pending = |p: Res<PendingSpawns>| !p.0.is_empty();
        schedule.add_systems(spawn_due.run_if(pending).in_set(SpawnSystems::Particles));
        // Particles due at t = 0 exist from the start (the Spawn stage's own function).
        spawn_due(world);
        let counted = world.query_filtered::<(), With<Particle>>().iter(world).len() as u32;
        world.insert_resource(EnteredEnergy { energy: 0.0, counted });
        world.resource_mut::<EnergyTerms>().register_datum_dependent("entered", Account::Input, |world| world.resource::<EnteredEnergy>().energy);
        schedule.add_systems(count_entered_energy.in_set(DiagnosticsSystems::Terms));
        Ok(())
    }
}

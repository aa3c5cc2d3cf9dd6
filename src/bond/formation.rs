//! EDEM-style bond formation: at its time, an auto-bonding rule bonds every pair of its two
//! materials whose contact radii overlap.

use super::Bond;
use crate::world::components::*;
use super::auto_bond::{auto_bond_pairs, AutoBond};
use super::resolve::ResolvedBondTypes;
use crate::world::time::Clock;
use bevy_ecs::prelude::*;
use rustc_hash::FxHashSet;

/// Rules that have not fired yet, with what they need to size new bonds.
#[derive(Resource, Clone, Debug, Default)]
pub struct PendingAutoBonds {
    /// Rules in scenario order.
    pub rules: Vec<AutoBond>,
    /// Bond types with their radius rules.
    pub types: ResolvedBondTypes,
    /// Rules that had fired in the checkpoint this scene starts from (`start_from`), and how
    /// many particles it holds: these rules skip pairs among those particles. Part of the
    /// scene, not of the run state (every build sets it).
    pub fired_before: (Vec<AutoBond>, u32),
}

/// Forms the bonds of every rule whose time has come (pairs already bonded are skipped, and
/// those a rule bonded before the checkpoint the scene starts from).
pub fn form_auto_bonds(world: &mut World) {
    let time = world.resource::<Clock>().time;
    let due: Vec<AutoBond> = {
        let mut pending = world.resource_mut::<PendingAutoBonds>();
        let (due, later) = pending.rules.drain(..).partition(|r| r.at <= time + 1e-12);
        pending.rules = later;
        due
    };
    if due.is_empty() {
        return;
    }
    let types = world.resource::<PendingAutoBonds>().types.clone();
    let mut q = world.query_filtered::<(&ParticleId, &Position, &Radius, &MaterialIndex), With<Particle>>();
    let mut rows: Vec<(u32, glam::DVec3, f64, u16)> = q.iter(world).map(|(id, x, r, m)| (id.0, x.0, r.0, m.0)).collect();
    rows.sort_by_key(|r| r.0);
    let x: Vec<glam::DVec3> = rows.iter().map(|r| r.1).collect();
    let mat: Vec<u16> = rows.iter().map(|r| r.3).collect();
    let mut existing: FxHashSet<(u32, u32)> = world.query::<&Bond>().iter(world).map(|b| (b.i.min(b.j), b.i.max(b.j))).collect();
    let mut new_bonds = Vec::new();
    let (fired_before, loaded) = world.resource::<PendingAutoBonds>().fired_before.clone();
    for rule in due {
        // Pairs come smaller id first: both loaded when the larger one is.
        let done = |b: u32| fired_before.contains(&rule) && b < loaded;
        for (a, b) in auto_bond_pairs(&rule, &x, &mat) {
            if !done(b) && existing.insert((a, b)) {
                new_bonds.push(types.bond(rule.kind, (a, rows[a as usize].2), (b, rows[b as usize].2), time));
            }
        }
    }
    world.spawn_batch(new_bonds);
    world.resource_mut::<super::BondTopology>().stale = true;
}

//! The bond plugins: [`BondPlugin`] (forces, the generators' bonds as their batches
//! appear, auto-bonding rules, the stiffness bound on the step) and [`BreakagePlugin`].

use super::break_log::{self, write_break_log, BreakLog};
use super::auto_bond::{auto_bond_pairs, AutoBond};
use super::resolve::ResolvedBondTypes;
use super::stability::bond_time_step;
use super::{apply_bond_forces, break_bonds, elastic_energy, formation, update_bonds, Bond, BondForce, BondState, BondTopology, BondTypes, BrokenBonds, FailingBonds};
use crate::world::energy::{Account, EnergyTerms};
use crate::plugin::{BuildCtx, Plugin};
use crate::schedule::{OutputSystems, PostForceSystems, SpawnSystems, Stage};
use crate::world::components::{Particle, ParticleBundle};
use crate::world::stability::StepBound;
use crate::world::time::Clock;
use crate::world::run_state::RunState;
use bevy_ecs::prelude::*;
use glam::DVec3;

/// Bonds of the generators' batches not spawned yet: (start time, bonds), in time order.
#[derive(Resource, Clone, Debug, Default)]
pub struct PendingBonds(pub Vec<(f64, Vec<Bond>)>);

/// Spawns the bonds of every batch that has appeared (its particles are in the table).
pub fn spawn_due_bonds(world: &mut World) {
    let time = world.resource::<Clock>().time;
    let present = world.query_filtered::<(), With<Particle>>().iter(world).count() as u32;
    let due: Vec<Vec<Bond>> = {
        let mut pending = world.resource_mut::<PendingBonds>();
        // A batch the spawn check refused never appears: its bonds stay pending.
        let ready = |b: &(f64, Vec<Bond>)| b.0 <= time + 1e-12 && b.1.iter().all(|bond| bond.i.max(bond.j) < present);
        let split = pending.0.iter().take_while(|b| ready(b)).count();
        pending.0.drain(..split).map(|b| b.1).collect()
    };
    for bonds in due {
        world.spawn_batch(bonds);
        world.resource_mut::<BondTopology>().stale = true;
    }
}

/// Parallel-bond forces; on when the scene has bonds.
pub struct BondPlugin {
    types: ResolvedBondTypes,
    auto_bonds: Vec<AutoBond>,
    pending: Vec<(f64, Vec<Bond>)>,
    explicit: usize,
    bound: StepBound,
    fired_before: (Vec<AutoBond>, u32),
}

impl BondPlugin {
    /// On when the generators make bonds or some auto-bonding rule exists. `batches` are the
    /// generators' bonds by start time (ids already numbered), `particles` all particles in
    /// id order (for the stiffness bound).
    pub fn resolve(
        types: &ResolvedBondTypes,
        auto_bonds: &[AutoBond],
        batches: Vec<(f64, Vec<Bond>)>,
        particles: &[&ParticleBundle],
    ) -> Option<Self> {
        let explicit = batches.iter().map(|b| b.1.len()).sum();
        if explicit == 0 && auto_bonds.is_empty() {
            return None;
        }
        let bound = bond_limit(batches.iter().flat_map(|b| &b.1), particles, auto_bonds, types);
        let pending = batches.into_iter().filter(|b| !b.1.is_empty()).collect();
        Some(BondPlugin { types: types.clone(), auto_bonds: auto_bonds.to_vec(), pending, explicit, bound, fired_before: (Vec::new(), 0) })
    }

    /// The rules (places in the list) that had fired in the checkpoint a scene starts from,
    /// which holds `loaded` particles: they bond only pairs with a particle of this scene.
    pub fn fired_before(mut self, rules: &[usize], loaded: u32) -> Self {
        self.fired_before = (rules.iter().map(|&k| self.auto_bonds[k].clone()).collect(), loaded);
        self
    }

    /// Some bond type has a finite strength.
    pub fn breakable(&self) -> bool {
        self.types.types.params.iter().any(|p| p.sigma_c.is_finite() || p.tau_c.is_finite())
    }
}

impl Plugin for BondPlugin {
    fn run_state(&self, state: &mut RunState) {
        state.custom("bond.bonds", save_bonds, restore_bonds).initial_state();
        // The new build's pending bonds: those among particles the checkpoint holds are gone.
        state.custom("bond.pending", |_| (), |world, ()| {
            let present = world.query_filtered::<(), With<Particle>>().iter(world).count() as u32;
            world.resource_mut::<PendingBonds>().0.retain(|(_, bonds)| bonds.iter().any(|b| b.i.max(b.j) >= present));
            Ok(())
        })
        .initial_state();
        state.part::<formation::PendingAutoBonds, _>("bond.auto_bonds_pending", |p| p.rules.clone(), |p, rules| {
            p.rules = rules;
            Ok(())
        });
    }
    fn name(&self) -> &'static str {
        "bond"
    }
    fn reason(&self) -> String {
        format!("{} generated bonds, {} auto-bonding rules", self.explicit, self.auto_bonds.len())
    }
    fn step_bound(&self) -> Option<StepBound> {
        self.bound.dt.is_finite().then_some(self.bound)
    }
    fn build(&self, _ctx: &BuildCtx, world: &mut World, schedule: &mut Schedule) -> Result<(), String> {
        world.insert_resource(self.types.types.clone());
        world.init_resource::<BondTopology>();
        world.insert_resource(PendingBonds(self.pending.clone()));
        let pending = |p: Res<PendingBonds>| !p.0.is_empty();
        schedule.add_systems(spawn_due_bonds.run_if(pending).in_set(SpawnSystems::Bonds));
        // Those of the batches present from the start (the spawn plugin, built first, has
        // placed their particles).
        spawn_due_bonds(world);
        if !self.auto_bonds.is_empty() {
            world.insert_resource(formation::PendingAutoBonds { rules: self.auto_bonds.clone(), types: self.types.clone(), fired_before: self.fired_before.clone() });
            let pending = |p: Res<formation::PendingAutoBonds>| !p.rules.is_empty();
            schedule.add_systems(formation::form_auto_bonds.run_if(pending).in_set(SpawnSystems::AutoBonds));
        }
        schedule.add_systems(update_bonds.in_set(Stage::Bond));
        schedule.add_systems(apply_bond_forces.in_set(PostForceSystems::Bonds));
        world.resource_mut::<EnergyTerms>().register("bond_elastic", Account::Held, bond_elastic_energy);
        Ok(())
    }
}

/// Every bond in table order (the order of the force sums).
fn save_bonds(world: &mut World) -> Vec<(Bond, BondState, BondForce)> {
    // One table (every bond spawns with the same components): iteration is row order.
    world.query::<(&Bond, &BondState, &BondForce)>().iter(world).map(|(b, s, f)| (*b, *s, *f)).collect()
}

/// The saved bonds instead of those the build made among the saved particles, in the saved
/// table order; the build's bonds of particles the checkpoint does not have follow them.
fn restore_bonds(world: &mut World, bonds: Vec<(Bond, BondState, BondForce)>) -> Result<(), String> {
    // The particles are back already, the checkpoint's first.
    let loaded = world.resource::<crate::world::run_state::LoadedParticles>().0;
    let others: Vec<(Bond, BondState, BondForce)> = save_bonds(world).into_iter().filter(|b| b.0.i.max(b.0.j) >= loaded).collect();
    let built: Vec<Entity> = world.query_filtered::<Entity, With<Bond>>().iter(world).collect();
    for e in built {
        world.despawn(e);
    }
    world.spawn_batch(bonds.into_iter().chain(others));
    world.resource_mut::<BondTopology>().stale = true;
    Ok(())
}

/// Elastic energy in the bonds, J.
fn bond_elastic_energy(world: &mut World) -> f64 {
    let types = world.resource::<BondTypes>().clone();
    let mut q = world.query::<(&Bond, &BondState)>();
    q.iter(world).map(|(b, s)| elastic_energy(&types.params[b.kind as usize], &b.section, &s.loads)).sum()
}

/// The bond stiffness bound over generated bonds and auto-bonds (at their initial positions).
fn bond_limit<'a>(
    bonds: impl Iterator<Item = &'a Bond>,
    particles: &[&ParticleBundle],
    auto_bonds: &[AutoBond],
    types: &ResolvedBondTypes,
) -> StepBound {
    let (x, mat): (Vec<DVec3>, Vec<u16>) = particles.iter().map(|p| (p.position.0, p.material.0)).unzip();
    let radius: Vec<f64> = particles.iter().map(|p| p.radius.0).collect();
    let mut all: Vec<_> = bonds.map(|b| (b.i, b.j, b.section, types.types.params[b.kind as usize])).collect();
    // Rules that fire later are estimated from the initial positions as well.
    for rule in auto_bonds {
        for (a, b) in auto_bond_pairs(rule, &x, &mat) {
            let section = types.section(rule.kind, radius[a as usize], radius[b as usize]);
            all.push((a, b, section, types.types.params[rule.kind as usize]));
        }
    }
    let mass: Vec<f64> = particles.iter().map(|p| p.mass.0).collect();
    let inertia: Vec<f64> = particles.iter().map(|p| p.inertia.0).collect();
    match bond_time_step(&all, &mass, &inertia) {
        Some((dt, particle)) => StepBound { dt, what: "bond stiffness", particle: Some(particle) },
        None => StepBound { what: "bond stiffness", ..StepBound::NONE },
    }
}

/// Bond failure; on when some bond type has a finite strength.
pub struct BreakagePlugin {
    /// A run that writes outputs also writes the broken-bond log ([`super::break_log`]).
    log: bool,
}

impl BreakagePlugin {
    /// On with the bonds, when some type can break; `log` when the run writes outputs.
    pub fn resolve(bonds: Option<&BondPlugin>, log: bool) -> Option<Self> {
        bonds.filter(|b| b.breakable()).map(|_| BreakagePlugin { log })
    }
}

impl Plugin for BreakagePlugin {
    fn run_state(&self, state: &mut RunState) {
        state.resource::<BrokenBonds>("bond.broken");
    }
    fn name(&self) -> &'static str {
        "breakage"
    }
    fn reason(&self) -> String {
        "σ_max ≥ σ_c or τ_max ≥ τ_c removes a bond".to_owned()
    }
    fn build(&self, ctx: &BuildCtx, world: &mut World, schedule: &mut Schedule) -> Result<(), String> {
        world.init_resource::<BrokenBonds>();
        world.init_resource::<FailingBonds>();
        let any_failing = |f: Res<FailingBonds>| !f.0.is_empty();
        schedule.add_systems(break_bonds.run_if(any_failing).in_set(Stage::Breakage));
        // A bond breaks with the elastic energy it held: lost.
        world.resource_mut::<EnergyTerms>().register("broken_bonds", Account::Lost, |w| w.resource::<BrokenBonds>().0.iter().map(|b| b.energy).sum());
        if self.log {
            world.insert_resource(BreakLog::new(ctx.out_dir.join(break_log::FILE)));
            schedule.add_systems(write_break_log.in_set(OutputSystems::Logs));
        }
        Ok(())
    }
    fn open_outputs(&self, world: &mut World) -> Result<(), String> {
        match world.get_resource_mut::<BreakLog>() {
            Some(mut log) => log.open(),
            None => Ok(()),
        }
    }
    fn finish_outputs(&self, world: &mut World, _scenario: &str) -> Result<Vec<std::path::PathBuf>, String> {
        Ok(world.get_resource::<BreakLog>().map(|l| l.path.clone()).into_iter().collect())
    }
}

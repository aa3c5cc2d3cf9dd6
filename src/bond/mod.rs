//! Bonded particles: the parallel bond ([`parallel_bond`]) between pairs of particles.
//! Plugins: [`BondPlugin`] (forces), [`BreakagePlugin`] (failure).
//!
//! Bonds are entities ([`Bond`], [`BondState`], [`BondForce`]) in one table, so the hot loop
//! reads them as dense slices. Each step: the Bond stage updates every bond's stored loads
//! from the particles' motion, writes what the bond exerts and, when breakage is on, tests
//! its strength (in the same parallel task, right after its chunk's update while the loads
//! are in cache; [`FailingBonds`] carries the result);
//! the Breakage stage removes the bonds that failed (and logs them); the PostForce stage
//! adds the surviving bonds' forces to their particles, each particle summing its bonds in
//! a fixed order. Hertz-Mindlin keeps acting where bonded spheres overlap.

pub mod auto_bond;
pub mod break_log;
pub mod config;
pub mod formation;
pub mod parallel_bond;
mod plugin;
pub mod resolve;
pub mod stability;

pub use plugin::{BondPlugin, BreakagePlugin, PendingBonds};
pub use parallel_bond::{BondAction, BondLoads, BondParams, BreakCriterion, Section, Strength};

use crate::broad_phase::group_starts;
use crate::world::components::*;
use crate::world::table::{single_table, CHUNK};
use crate::world::time::{Clock, StepParams};
use bevy_ecs::prelude::*;
use glam::DVec3;
pub use parallel_bond::elastic_energy;
use parallel_bond::{bond_action, bond_stresses, fails, update_parallel_bond, BondKinematics};
use rayon::prelude::*;

/// A bond between the particles in table rows `i` and `j` (= their [`ParticleId`]s).
#[derive(Component, Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[require(BondState, BondForce)]
pub struct Bond {
    /// First particle.
    pub i: u32,
    /// Second particle.
    pub j: u32,
    /// Index into [`BondTypes`].
    pub kind: u16,
    /// Cross-section.
    pub section: Section,
    /// Strength of this type with this section.
    pub strength: Strength,
    /// Simulated time the bond formed, s.
    pub formed_at: f64,
}

/// Loads stored in a bond (what it exerts follows from them: [`parallel_bond::bond_action`]).
#[derive(Component, Clone, Copy, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct BondState {
    /// Stored force and moments.
    pub loads: BondLoads,
}

/// What a bond exerts this step, from its stored loads ([`parallel_bond::bond_action`]);
/// written by the update, summed per particle by [`apply_bond_forces`].
#[derive(Component, Clone, Copy, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct BondForce(pub BondAction);

/// Bond table rows whose stresses reached their strength in this step's update, ascending;
/// present when breakage is on.
#[derive(Resource, Debug, Default)]
pub struct FailingBonds(pub Vec<u32>);

/// Parameters of every bond type, with their names.
#[derive(Resource, Clone, Debug, Default)]
pub struct BondTypes {
    /// Names from the scenario.
    pub names: Vec<String>,
    /// Parameters, indexed by [`Bond::kind`].
    pub params: Vec<BondParams>,
}

/// A bond that broke.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct BrokenBond {
    /// Simulated time, s.
    pub time: f64,
    /// Particle ids.
    pub particles: (u32, u32),
    /// Bond type name.
    pub kind: String,
    /// Bond centre, m.
    pub position: DVec3,
    /// σ_max at failure, Pa.
    pub sigma_max: f64,
    /// τ_max at failure, Pa.
    pub tau_max: f64,
    /// The criterion that failed.
    pub criterion: BreakCriterion,
    /// Elastic energy the bond held when it broke, J (lost with it).
    pub energy: f64,
}

/// Every broken bond, in order of failure.
#[derive(Resource, Clone, Debug, Default, serde::Serialize, serde::Deserialize)]
pub struct BrokenBonds(pub Vec<BrokenBond>);

/// Bonds of each particle (bond table rows), for the deterministic force sum.
#[derive(Resource, Debug, Default)]
pub struct BondTopology {
    /// Set by every system that adds or removes bonds (rows move when a bond is removed, so
    /// an unchanged count does not mean unchanged rows).
    pub stale: bool,
    bonds: usize,
    as_i_start: Vec<u32>,
    as_i: Vec<u32>,
    as_j_start: Vec<u32>,
    as_j: Vec<u32>,
}

impl BondTopology {
    fn rebuild(&mut self, bonds: &[Bond], particles: usize) {
        let by = |end: fn(&Bond) -> u32| {
            let mut rows: Vec<u32> = (0..bonds.len() as u32).collect();
            rows.sort_by_key(|&b| (end(&bonds[b as usize]), b));
            let start = group_starts(particles, rows.iter().map(|&b| end(&bonds[b as usize])));
            (start, rows)
        };
        (self.as_i_start, self.as_i) = by(|b| b.i);
        (self.as_j_start, self.as_j) = by(|b| b.j);
        self.bonds = bonds.len();
        self.stale = false;
    }
}

type BondKinematicsQuery<'w, 's> =
    Query<'w, 's, (&'static Position, &'static Velocity, &'static AngularVelocity), With<Particle>>;

/// Updates every bond's stored loads and this step's action; with breakage on, also
/// lists the bonds that now fail (each chunk right after its update, while its loads are in
/// cache: the four-lane update leaves no room for the branchy test inside its loop).
pub fn update_bonds(
    types: Res<BondTypes>,
    solver: Res<StepParams>,
    mut failing: Option<ResMut<FailingBonds>>,
    particles: BondKinematicsQuery,
    mut bonds: Query<(&Bond, &mut BondState, &mut BondForce)>,
) {
    if let Some(failing) = failing.as_mut() {
        failing.0.clear();
    }
    let Some((x, v, w)) = single_table(particles.contiguous_iter().expect("dense particle table")) else { return };
    let Some((bond, mut state, mut action)) = single_table(bonds.contiguous_iter_mut().expect("dense bond table")) else { return };
    let dt = solver.dt;
    let test_strength = failing.is_some();
    let chunks: Vec<Vec<u32>> = (state.bypass_change_detection().par_chunks_mut(CHUNK), action.bypass_change_detection().par_chunks_mut(CHUNK))
        .into_par_iter()
        .zip(bond.par_chunks(CHUNK))
        .enumerate()
        .map(|(c, ((states, actions), bonds))| {
            let chunk = BondChunk { states, actions, bonds, particles: ParticleMotion { x, v, w }, types: &types.params, dt };
            update_chunk(chunk);
            let mut failed = Vec::new();
            if test_strength {
                for (q, (s, b)) in states.iter().zip(bonds).enumerate() {
                    if fails(&b.strength, &s.loads).is_some() {
                        failed.push((c * CHUNK + q) as u32);
                    }
                }
            }
            failed
        })
        .collect();
    if let Some(mut failing) = failing {
        failing.0.extend(chunks.into_iter().flatten());
    }
}

/// A chunk of the bond table with what its update reads.
struct BondChunk<'a> {
    states: &'a mut [BondState],
    actions: &'a mut [BondForce],
    bonds: &'a [Bond],
    particles: ParticleMotion<'a>,
    types: &'a [BondParams],
    dt: f64,
}

/// The particles' positions, velocities and spins.
#[derive(Clone, Copy)]
struct ParticleMotion<'a> {
    x: &'a [Position],
    v: &'a [Velocity],
    w: &'a [AngularVelocity],
}

/// The motion of a bond's two particles.
#[inline(always)]
fn kinematics(c: ParticleMotion, b: &Bond) -> BondKinematics {
    let (i, j) = (b.i as usize, b.j as usize);
    BondKinematics { x_i: c.x[i].0, x_j: c.x[j].0, v_i: c.v[i].0, v_j: c.v[j].0, w_i: c.w[i].0, w_j: c.w[j].0 }
}

/// Updates the chunk's bonds four at a time ([`parallel_bond::update_four`]), the last few
/// one by one; both give the same bits.
fn update_chunk(c: BondChunk) {
    let blocks = c.bonds.len() / 4 * 4;
    for ((s, a), b) in c.states[..blocks].chunks_exact_mut(4).zip(c.actions[..blocks].chunks_exact_mut(4)).zip(c.bonds[..blocks].chunks_exact(4)) {
        let mut loads = [s[0].loads, s[1].loads, s[2].loads, s[3].loads];
        let k = [kinematics(c.particles, &b[0]), kinematics(c.particles, &b[1]), kinematics(c.particles, &b[2]), kinematics(c.particles, &b[3])];
        let params = [&c.types[b[0].kind as usize], &c.types[b[1].kind as usize], &c.types[b[2].kind as usize], &c.types[b[3].kind as usize]];
        let sections = [&b[0].section, &b[1].section, &b[2].section, &b[3].section];
        let acts = parallel_bond::update_four(params, sections, &mut loads, &k, c.dt);
        for l in 0..4 {
            s[l].loads = loads[l];
            a[l].0 = acts[l];
        }
    }
    for ((s, a), b) in c.states[blocks..].iter_mut().zip(&mut c.actions[blocks..]).zip(&c.bonds[blocks..]) {
        update_parallel_bond(&c.types[b.kind as usize], &b.section, &mut s.loads, &kinematics(c.particles, b), c.dt);
        a.0 = bond_action(&s.loads);
    }
}

/// Adds the bonds' forces and torques to their particles, in bond order per particle.
pub fn apply_bond_forces(
    mut topology: ResMut<BondTopology>,
    bonds: Query<(&Bond, &BondForce)>,
    mut particles: Query<(&mut Force, &mut Torque), With<Particle>>,
) {
    let Some((mut force, mut torque)) = single_table(particles.contiguous_iter_mut().expect("dense particle table")) else { return };
    let (bond, action): (&[Bond], &[BondForce]) =
        single_table(bonds.contiguous_iter().expect("dense bond table")).unwrap_or((&[], &[]));
    if topology.stale || topology.bonds != bond.len() || topology.as_i_start.len() != force.len() + 1 {
        topology.rebuild(bond, force.len());
    }
    let t = &*topology;
    (force.bypass_change_detection().par_chunks_mut(CHUNK), torque.bypass_change_detection().par_chunks_mut(CHUNK))
        .into_par_iter()
        .enumerate()
        .for_each(|(c, (fs, ts))| {
            for (q, (f, tq)) in fs.iter_mut().zip(ts).enumerate() {
                let p = c * CHUNK + q;
                for &b in &t.as_i[t.as_i_start[p] as usize..t.as_i_start[p + 1] as usize] {
                    let a = &action[b as usize].0;
                    f.0 -= a.force_on_j;
                    tq.0 += a.torque_on_i;
                }
                for &b in &t.as_j[t.as_j_start[p] as usize..t.as_j_start[p + 1] as usize] {
                    let a = &action[b as usize].0;
                    f.0 += a.force_on_j;
                    tq.0 += a.torque_on_j;
                }
            }
        });
}

/// Removes the bonds the update found failing and records them.
pub fn break_bonds(
    mut commands: Commands,
    failing: Res<FailingBonds>,
    mut topology: ResMut<BondTopology>,
    types: Res<BondTypes>,
    clock: Res<Clock>,
    solver: Res<StepParams>,
    mut log: ResMut<BrokenBonds>,
    bonds: Query<(Entity, &Bond, &BondState)>,
    positions: Query<&Position, With<Particle>>,
) {
    let Some((entity, bond, state)) = single_table(bonds.contiguous_iter().expect("dense bond table")) else { return };
    let x = single_table(positions.contiguous_iter().expect("dense particle table")).unwrap_or(&[]);
    for &b in &failing.0 {
        let b = b as usize;
        let (bd, loads) = (&bond[b], &state[b].loads);
        let params = &types.params[bd.kind as usize];
        let criterion = fails(&bd.strength, loads).expect("listed as failing by this step's update");
        let (sigma_max, tau_max) = bond_stresses(&bd.section, loads);
        log.0.push(BrokenBond {
            time: clock.time + solver.dt,
            particles: (bd.i, bd.j),
            kind: types.names[bd.kind as usize].clone(),
            position: 0.5 * (x[bd.i as usize].0 + x[bd.j as usize].0),
            sigma_max,
            tau_max,
            criterion,
            energy: elastic_energy(params, &bd.section, loads),
        });
        commands.entity(entity[b]).despawn();
        topology.stale = true;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The chunk update as the step runs it gives each bond's
    /// one-at-a-time loads bit for bit, the last bonds of a chunk (not a multiple of 4) too.
    #[test]
    fn the_chunk_update_is_one_at_a_time_bit_for_bit() {
        let n = 40;
        let x: Vec<Position> = (0..n).map(|p| Position(DVec3::new(0.02 * p as f64, 0.001 * (p * p % 7) as f64, 0.0))).collect();
        let v: Vec<Velocity> = (0..n).map(|p| Velocity(DVec3::new(0.1, -0.3 * p as f64, 0.02 * (p % 3) as f64))).collect();
        let w: Vec<AngularVelocity> = (0..n).map(|p| AngularVelocity(DVec3::new(1.0 - p as f64, 3.0, 0.5 * p as f64))).collect();
        let types = [BondParams { s_n: 5e9, s_t: 4e9, sigma_c: f64::INFINITY, tau_c: f64::INFINITY }, BondParams { s_n: 8e10, s_t: 5e10, sigma_c: 1e9, tau_c: 1e9 }];
        let bonds: Vec<Bond> = (0..n as u32 - 1)
            .map(|i| {
                let section = Section::of_radius(0.005 + 0.0001 * i as f64);
                let kind = (i % 2) as u16;
                Bond { i, j: i + 1, kind, section, strength: Strength::new(&types[kind as usize], &section), formed_at: 0.0 }
            })
            .collect();
        let mut states = vec![BondState::default(); bonds.len()];
        let mut actions = vec![BondForce::default(); bonds.len()];
        let mut reference = states.clone();
        for _ in 0..3 {
            let chunk = BondChunk { states: &mut states, actions: &mut actions, bonds: &bonds, particles: ParticleMotion { x: &x, v: &v, w: &w }, types: &types, dt: 1e-6 };
            update_chunk(chunk);
            for (s, b) in reference.iter_mut().zip(&bonds) {
                let k = BondKinematics { x_i: x[b.i as usize].0, x_j: x[b.j as usize].0, v_i: v[b.i as usize].0, v_j: v[b.j as usize].0, w_i: w[b.i as usize].0, w_j: w[b.j as usize].0 };
                parallel_bond::update_parallel_bond(&types[b.kind as usize], &b.section, &mut s.loads, &k, 1e-6);
            }
        }
        let bits = |l: &BondLoads| (l.f_n.to_bits(), l.f_t.to_array().map(f64::to_bits), l.m_t.to_array().map(f64::to_bits), l.m_n.to_bits(), l.normal.to_array().map(f64::to_bits));
        for (k, (a, b)) in states.iter().zip(&reference).enumerate() {
            assert_eq!(bits(&a.loads), bits(&b.loads), "bond {k}");
            assert_eq!(actions[k].0, bond_action(&b.loads), "bond {k}");
        }
        assert!(reference.iter().filter(|s| s.loads.f_n != 0.0 && s.loads.f_t != DVec3::ZERO && s.loads.m_t != DVec3::ZERO).count() > bonds.len() / 2, "loaded");
    }
}

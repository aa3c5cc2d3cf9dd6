//! Particle–particle contacts and rolling friction. Plugins: [`ParticleContactPlugin`],
//! [`RollingFrictionPlugin`]. The law itself is in [`hertz_mindlin`].
//!
//! Forces are deterministic for any thread count: pairs are grouped by their first
//! particle, so one pass over particles evaluates each pair once, adds its share to the
//! first particle at once and stores the second particle's share; a second pass adds those
//! shares, for each particle in list order. No two tasks write the same memory.

pub mod hertz_mindlin;

pub use hertz_mindlin::{hertz_mindlin, ContactForce, ContactPoint, NormalForceClip};

use crate::broad_phase::{NeighborList, NEW_PAIR};
use crate::components::*;
use crate::material::InteractionTable;
use crate::particles::{single_table, split_by_chunks, ForceQuery, CHUNK};
use crate::plugin::Plugin;
use crate::scenario::Scene;
use crate::schedule::StepSet;
use crate::solver::SolverParams;
use bevy_ecs::prelude::*;
use glam::DVec3;
use rayon::prelude::*;

/// What one touching pair exerts on its second particle, kept for the second pass.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PairOutput {
    /// Force on the first particle, N (the second receives the opposite).
    pub force: DVec3,
    /// Torque on the second particle, N·m.
    pub torque_second: DVec3,
}

/// Per-pair state, aligned with [`NeighborList::pairs`].
#[derive(Resource, Debug, Default)]
pub struct PairContacts {
    generation: u64,
    /// Accumulated tangential displacement δ_t of the second particle relative to the first, m.
    pub shear: Vec<DVec3>,
    /// Force and torques of each pair (valid where `normal != 0`).
    pub output: Vec<PairOutput>,
    /// Normal force, compression positive, N; exactly 0 when the pair does not touch.
    pub normal: Vec<f64>,
}

impl PairContacts {
    /// Number of touching pairs.
    pub fn touching(&self) -> usize {
        self.normal.iter().filter(|f| **f != 0.0).count()
    }

    fn follow(&mut self, list: &NeighborList) {
        if self.generation == list.generation {
            return;
        }
        // Both the history and the touching flag follow the pair to its new index: a pair
        // that separates in the rebuild step must still find its old `normal` to clear.
        let carry = |k: u32| k != NEW_PAIR;
        self.shear = list.carried_from.iter().map(|&k| if carry(k) { self.shear[k as usize] } else { DVec3::ZERO }).collect();
        self.normal = list.carried_from.iter().map(|&k| if carry(k) { self.normal[k as usize] } else { 0.0 }).collect();
        let n = list.pairs.len();
        self.output.resize(n, PairOutput::default());
        self.generation = list.generation;
    }
}


/// Evaluates Hertz-Mindlin on every pair of the neighbour list; adds the first particle's
/// share of force and torque and stores the second's.
pub fn compute_pair_contacts(
    list: Res<NeighborList>,
    mut contacts: ResMut<PairContacts>,
    table: Res<InteractionTable>,
    solver: Res<SolverParams>,
    mut particles: ForceQuery,
) {
    let Some((x, v, w, r, m, mat, motion, mut force, mut torque)) =
        single_table(particles.contiguous_iter_mut().expect("dense particle table"))
    else {
        return;
    };
    let contacts = &mut *contacts;
    contacts.follow(&list);
    let (dt, clip) = (solver.dt, solver.clip);
    let starts = &list.first_start;
    (
        force.bypass_change_detection().par_chunks_mut(CHUNK),
        torque.bypass_change_detection().par_chunks_mut(CHUNK),
        split_by_chunks(&mut contacts.shear, starts),
        split_by_chunks(&mut contacts.output, starts),
        split_by_chunks(&mut contacts.normal, starts),
    )
        .into_par_iter()
        .enumerate()
        .for_each(|(c, (fs, ts, shears, outputs, normals))| {
            let base = starts[c * CHUNK] as usize;
            for (q, (f, t)) in fs.iter_mut().zip(ts.iter_mut()).enumerate() {
                let i = c * CHUNK + q;
                let (xi, vi, wi, ri) = (x[i].0, v[i].0, w[i].0, r[i].0);
                let inv_mi = motion[i].inverse_mass(m[i].0);
                let (mut fi, mut ti) = (DVec3::ZERO, DVec3::ZERO);
                for k in starts[i] as usize..starts[i + 1] as usize {
                    let (j, slot) = (list.pairs[k][1] as usize, k - base);
                    let normal = &mut normals[slot];
                    let d = x[j].0 - xi;
                    let rj = r[j].0;
                    let dist2 = d.length_squared();
                    // Most listed pairs are within the skin but not touching: decide cheaply.
                    let apart = dist2 >= (ri + rj) * (ri + rj);
                    if apart || (inv_mi == 0.0 && motion[j] != Motion::Free) {
                        if *normal != 0.0 {
                            *normal = 0.0;
                            shears[slot] = DVec3::ZERO;
                        }
                        continue;
                    }
                    let inv_mj = motion[j].inverse_mass(m[j].0);
                    let dist = dist2.sqrt();
                    let n = d / dist;
                    let delta_n = ri + rj - dist;
                    let (arm_i, arm_j) = (ri - 0.5 * delta_n, rj - 0.5 * delta_n);
                    let v_rel = v[j].0 - vi - (arm_j * w[j].0 + arm_i * wi).cross(n);
                    let point = ContactPoint { n, delta_n, r_star: ri * rj / (ri + rj), m_star: 1.0 / (inv_mi + inv_mj), v_rel };
                    let res = hertz_mindlin(table.get(mat[i].0, mat[j].0), &point, clip, &mut shears[slot], dt);
                    let n_cross_f = n.cross(res.force_on_i);
                    fi += res.force_on_i;
                    ti += arm_i * n_cross_f;
                    outputs[slot] = PairOutput { force: res.force_on_i, torque_second: arm_j * n_cross_f };
                    *normal = if res.normal == 0.0 { f64::MIN_POSITIVE } else { res.normal };
                }
                f.0 += fi;
                t.0 += ti;
            }
        });
}

/// Adds to every particle the shares of the pairs it is second in, in list order.
pub fn gather_pair_forces(
    list: Res<NeighborList>,
    contacts: Res<PairContacts>,
    mut particles: Query<(&mut Force, &mut Torque), With<Particle>>,
) {
    let Some((mut force, mut torque)) = single_table(particles.contiguous_iter_mut().expect("dense particle table")) else {
        return;
    };
    (force.bypass_change_detection().par_chunks_mut(CHUNK), torque.bypass_change_detection().par_chunks_mut(CHUNK))
        .into_par_iter()
        .enumerate()
        .for_each(|(c, (fs, ts))| {
            for (q, (f, t)) in fs.iter_mut().zip(ts).enumerate() {
                let p = c * CHUNK + q;
                for &k in &list.second[list.second_start[p] as usize..list.second_start[p + 1] as usize] {
                    let k = k as usize;
                    if contacts.normal[k] != 0.0 {
                        let o = &contacts.output[k];
                        f.0 -= o.force;
                        t.0 += o.torque_second;
                    }
                }
            }
        });
}

/// Hertz-Mindlin between particles.
pub struct ParticleContactPlugin;

impl Plugin for ParticleContactPlugin {
    fn name(&self) -> &'static str {
        "particle_contact"
    }
    fn wanted(&self, scene: &Scene) -> Option<String> {
        (scene.particle_count() > 1).then(|| "Hertz-Mindlin no-slip between particles".to_owned())
    }
    fn build(&self, _scene: &Scene, world: &mut World, schedule: &mut Schedule) -> Result<(), String> {
        world.init_resource::<PairContacts>();
        schedule.add_systems((compute_pair_contacts, gather_pair_forces).chain().in_set(StepSet::Contact));
        Ok(())
    }
}

/// EDEM's constant directional torque: τ_i = −μ_r F_n R_i ω̂_i per contact (PHYSICS.md §1).
pub fn apply_rolling_friction(
    list: Option<Res<NeighborList>>,
    contacts: Option<Res<PairContacts>>,
    walls: Option<Res<crate::wall::WallContacts>>,
    table: Res<InteractionTable>,
    mut particles: Query<(&AngularVelocity, &Radius, &MaterialIndex, &mut Torque), With<Particle>>,
) {
    let Some((w, r, mat, mut torque)) = single_table(particles.contiguous_iter_mut().expect("dense particle table")) else {
        return;
    };
    let walls = walls.as_deref();
    // Without a second particle there is no neighbour list, only walls.
    let pairs = match (list.as_deref(), contacts.as_deref()) {
        (Some(list), Some(contacts)) if list.first_start.len() == w.len() + 1 => Some((list, contacts)),
        _ => None,
    };
    torque.bypass_change_detection().par_chunks_mut(CHUNK).enumerate().for_each(|(c, ts)| {
        for (q, t) in ts.iter_mut().enumerate() {
            let p = c * CHUNK + q;
            let speed = w[p].0.length();
            if speed == 0.0 {
                continue;
            }
            let mut sum = 0.0;
            if let Some((list, contacts)) = pairs {
                let mu_fn = |k: usize, other: usize| table.get(mat[p].0, mat[other].0).rolling_friction * contacts.normal[k].max(0.0);
                for k in list.first_start[p] as usize..list.first_start[p + 1] as usize {
                    sum += mu_fn(k, list.pairs[k][1] as usize);
                }
                for &k in &list.second[list.second_start[p] as usize..list.second_start[p + 1] as usize] {
                    sum += mu_fn(k as usize, list.pairs[k as usize][0] as usize);
                }
            }
            if let Some(walls) = walls {
                sum += walls.rolling_load(p, mat[p].0, &table);
            }
            t.0 -= sum * r[p].0 / speed * w[p].0;
        }
    });
}

/// Rolling friction, only when some interaction has μ_r > 0.
pub struct RollingFrictionPlugin;

impl Plugin for RollingFrictionPlugin {
    fn name(&self) -> &'static str {
        "rolling_friction"
    }
    fn wanted(&self, scene: &Scene) -> Option<String> {
        (scene.particle_count() > 0 && scene.interactions.any_rolling_friction())
            .then(|| "some interaction has rolling_friction > 0".to_owned())
    }
    fn build(&self, _scene: &Scene, _world: &mut World, schedule: &mut Schedule) -> Result<(), String> {
        let system = apply_rolling_friction.in_set(StepSet::Contact).after(gather_pair_forces);
        schedule.add_systems(system.after(crate::wall::compute_wall_contacts));
        Ok(())
    }
}

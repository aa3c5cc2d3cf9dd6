//! Particle–particle contacts and rolling friction. Plugin: [`ParticleContactPlugin`]; the
//! options both contact passes read are [`ContactConfig`]. The law itself is in [`hertz_mindlin`].
//!
//! Forces are deterministic for any thread count: pairs are grouped by their first
//! particle, so one pass over particles evaluates each pair once, adds its share to the
//! first particle at once and stores the second particle's share; a second pass adds those
//! shares, for each particle in list order. No two tasks write the same memory.

pub mod config;
pub mod energy;
pub mod hertz_mindlin;
pub mod rayleigh;
pub mod resolve;
pub mod rolling;

pub use hertz_mindlin::{contact_dissipation, hertz_mindlin, ContactForce, ContactLaw, ContactPoint, FrictionLimit, NormalForceClip, SlidingSpring};

use crate::broad_phase::{carried, NeighborList};
use crate::world::components::*;
use crate::world::material::InteractionTable;
use crate::world::table::{single_table, split_by_chunks, split_by_chunks_or_empty, ForceQuery, CHUNK};
use crate::plugin::{BuildCtx, Plugin};
use crate::world::index::ParticleSummary;
use crate::schedule::{stepping, ContactSystems, DiagnosticsSystems};
use crate::world::energy::{Account, EnergyTerms};
use crate::world::kicks::HalfKicks;
use energy::{accrue_pair_losses, pair_elastic_energy, ContactLosses, PairLosses};
use crate::world::time::StepParams;
use crate::world::run_state::RunState;
use bevy_ecs::prelude::*;
use glam::DVec3;
use rayon::prelude::*;
use rolling::{rolling_torque, ContactMoments, RollingModel, SpinSprings};

/// What one touching pair exerts on its second particle, kept for the second pass.
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct PairOutput {
    /// Force on the first particle, N (the second receives the opposite).
    pub force: DVec3,
    /// Torque on the second particle, N·m.
    pub torque_second: DVec3,
    /// μ_r F_n of the pair, N (the second particle's load of the constant rolling torque).
    pub rolling: f64,
}

/// Per-pair state, aligned with [`NeighborList::pairs`].
#[derive(Resource, Debug, Default, serde::Serialize, serde::Deserialize)]
pub struct PairContacts {
    generation: u64,
    /// Accumulated tangential displacement δ_t of the second particle relative to the first, m.
    pub shear: Vec<DVec3>,
    /// Force and torques of each pair (valid where `normal != 0`).
    pub output: Vec<PairOutput>,
    /// Normal force, compression positive, N; exactly 0 when the pair does not touch.
    pub normal: Vec<f64>,
    /// Rolling and twisting moments of each pair (torques on the second particle; the first
    /// receives the opposite); empty unless the rolling model has springs.
    pub rolling: Vec<ContactMoments>,
    /// Whether `rolling` is kept.
    keeps_rolling: bool,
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
        self.shear = carried(&list.carried_from, &self.shear);
        self.normal = carried(&list.carried_from, &self.normal);
        if self.keeps_rolling {
            self.rolling = carried(&list.carried_from, &self.rolling);
        }
        let n = list.pairs.len();
        self.output.resize(n, PairOutput::default());
        self.generation = list.generation;
    }
}


/// One sphere of a pair, as the contact geometry needs it.
pub struct PairBody {
    /// Centre, m.
    pub x: DVec3,
    /// Velocity, m/s.
    pub v: DVec3,
    /// Angular velocity, rad/s.
    pub w: DVec3,
    /// Radius, m.
    pub r: f64,
    /// Inverse mass (0 for a fixed or driven particle), 1/kg.
    pub inv_m: f64,
}

/// The contact point of two touching spheres `dist` apart, seen from i, and the lever arms
/// R − δ/2 of i and j. Its dashpots see `v_rel`, or with `kicks` (rows i, j) the velocity
/// predicted at the step's end.
#[inline(always)]
pub fn pair_point(i: &PairBody, j: &PairBody, dist: f64, kicks: Option<(&HalfKicks, usize, usize)>) -> (ContactPoint, f64, f64) {
    let n = (j.x - i.x) / dist;
    let delta_n = i.r + j.r - dist;
    let (arm_i, arm_j) = (i.r - 0.5 * delta_n, j.r - 0.5 * delta_n);
    let surface = |vi: DVec3, wi: DVec3, vj: DVec3, wj: DVec3| vj - vi - (arm_j * wj + arm_i * wi).cross(n);
    let v_rel = surface(i.v, i.w, j.v, j.w);
    let v_damp = match kicks {
        Some((k, a, b)) => v_rel + surface(k.dv[a], k.dw[a], k.dv[b], k.dw[b]),
        None => v_rel,
    };
    let point = ContactPoint { n, delta_n, r_star: i.r * j.r / (i.r + j.r), m_star: 1.0 / (i.inv_m + j.inv_m), v_rel, v_damp };
    (point, arm_i, arm_j)
}

/// Evaluates Hertz-Mindlin on every pair of the neighbour list; adds the first particle's
/// share of force and torque and stores the second's.
pub fn compute_pair_contacts(
    list: Res<NeighborList>,
    mut contacts: ResMut<PairContacts>,
    table: Res<InteractionTable>,
    solver: Res<StepParams>,
    config: Res<ContactConfig>,
    kicks: Option<Res<HalfKicks>>,
    mut particles: ForceQuery,
) {
    let Some((x, v, w, r, m, mat, motion, mut force, mut torque)) =
        single_table(particles.contiguous_iter_mut().expect("dense particle table"))
    else {
        return;
    };
    let contacts = &mut *contacts;
    contacts.follow(&list);
    let bodies = Bodies { x, v, w, r, m, mat, motion };
    let pass = PairPass { list: &list, table: &table, law: config.law, dt: solver.dt, kicks: kicks.as_deref(), bodies };
    let (force, torque) = (force.bypass_change_detection(), torque.bypass_change_detection());
    // One loop per rolling model, each compiled on its own: the loop without rolling
    // friction carries none of the others' code.
    match config.rolling {
        None => pass.run::<NO_ROLLING>(contacts, force, torque),
        Some(RollingModel::ConstantTorque) => pass.run::<CONSTANT_TORQUE>(contacts, force, torque),
        Some(RollingModel::ElasticPlastic) => pass.run::<ELASTIC_PLASTIC>(contacts, force, torque),
    }
}

const NO_ROLLING: u8 = 0;
const CONSTANT_TORQUE: u8 = 1;
const ELASTIC_PLASTIC: u8 = 2;

/// The particles' columns the pair pass reads.
struct Bodies<'a> {
    x: &'a [Position],
    v: &'a [Velocity],
    w: &'a [AngularVelocity],
    r: &'a [Radius],
    m: &'a [Mass],
    mat: &'a [MaterialIndex],
    motion: &'a [Motion],
}

/// What the pair pass reads besides the contacts it updates.
struct PairPass<'a> {
    list: &'a NeighborList,
    table: &'a InteractionTable,
    law: ContactLaw,
    dt: f64,
    kicks: Option<&'a HalfKicks>,
    bodies: Bodies<'a>,
}

impl PairPass<'_> {
    fn run<const ROLLING: u8>(&self, contacts: &mut PairContacts, force: &mut [Force], torque: &mut [Torque]) {
        let PairPass { list, table, law, dt, kicks, bodies: Bodies { x, v, w, r, m, mat, motion } } = self;
        let (law, dt, kicks) = (*law, *dt, *kicks);
        let starts = &list.first_start;
        (
            force.par_chunks_mut(CHUNK),
            torque.par_chunks_mut(CHUNK),
            split_by_chunks(&mut contacts.shear, starts),
            split_by_chunks(&mut contacts.output, starts),
            split_by_chunks(&mut contacts.normal, starts),
            split_by_chunks_or_empty(&mut contacts.rolling, starts),
        )
            .into_par_iter()
            .enumerate()
            .for_each(|(c, (fs, ts, shears, outputs, normals, moments))| {
                let base = starts[c * CHUNK] as usize;
                for (q, (f, t)) in fs.iter_mut().zip(ts.iter_mut()).enumerate() {
                    let i = c * CHUNK + q;
                    let (xi, vi, wi, ri) = (x[i].0, v[i].0, w[i].0, r[i].0);
                    let inv_mi = motion[i].inverse_mass(m[i].0);
                    let (mut fi, mut ti, mut rolling_load) = (DVec3::ZERO, DVec3::ZERO, 0.0);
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
                                if ROLLING == ELASTIC_PLASTIC {
                                    moments[slot] = ContactMoments::default();
                                }
                            }
                            continue;
                        }
                        let inv_mj = motion[j].inverse_mass(m[j].0);
                        let body_i = PairBody { x: xi, v: vi, w: wi, r: ri, inv_m: inv_mi };
                        let body_j = PairBody { x: x[j].0, v: v[j].0, w: w[j].0, r: rj, inv_m: inv_mj };
                        let (point, arm_i, arm_j) = pair_point(&body_i, &body_j, dist2.sqrt(), kicks.map(|k| (k, i, j)));
                        let n = point.n;
                        let coefficients = table.get(mat[i].0, mat[j].0);
                        let res = hertz_mindlin(coefficients, &point, &law, &mut shears[slot], dt);
                        let n_cross_f = n.cross(res.force_on_i);
                        let mut output = PairOutput { force: res.force_on_i, torque_second: arm_j * n_cross_f, rolling: 0.0 };
                        fi += res.force_on_i;
                        ti += arm_i * n_cross_f;
                        if ROLLING == CONSTANT_TORQUE {
                            output.rolling = coefficients.rolling_friction * res.normal.max(0.0);
                            rolling_load += output.rolling;
                        } else if ROLLING == ELASTIC_PLASTIC {
                            let springs = SpinSprings::at(coefficients, &law, &point, res.normal, point.r_star);
                            let m = springs.update(n, wi - w[j].0, &mut moments[slot], dt);
                            ti -= m;
                            output.torque_second += m;
                        }
                        outputs[slot] = output;
                        *normal = if res.normal == 0.0 { f64::MIN_POSITIVE } else { res.normal };
                    }
                    if ROLLING == CONSTANT_TORQUE {
                        ti += rolling_torque(rolling_load, ri, wi);
                    }
                    f.0 += fi;
                    t.0 += ti;
                }
            });
    }
}

/// Adds to every particle the shares of the pairs it is second in, in list order (and
/// their rolling friction).
pub fn gather_pair_forces(
    list: Res<NeighborList>,
    contacts: Res<PairContacts>,
    config: Res<ContactConfig>,
    mut particles: Query<(&AngularVelocity, &Radius, &mut Force, &mut Torque), With<Particle>>,
) {
    let Some((w, r, mut force, mut torque)) = single_table(particles.contiguous_iter_mut().expect("dense particle table")) else {
        return;
    };
    let rolling = config.rolling;
    (force.bypass_change_detection().par_chunks_mut(CHUNK), torque.bypass_change_detection().par_chunks_mut(CHUNK))
        .into_par_iter()
        .enumerate()
        .for_each(|(c, (fs, ts))| {
            for (q, (f, t)) in fs.iter_mut().zip(ts).enumerate() {
                let p = c * CHUNK + q;
                let mut rolling_load = 0.0;
                for &k in &list.second[list.second_start[p] as usize..list.second_start[p + 1] as usize] {
                    let k = k as usize;
                    if contacts.normal[k] != 0.0 {
                        let o = &contacts.output[k];
                        f.0 -= o.force;
                        t.0 += o.torque_second;
                        rolling_load += o.rolling;
                    }
                }
                if rolling == Some(RollingModel::ConstantTorque) {
                    t.0 += rolling_torque(rolling_load, r[p].0, w[p].0);
                }
            }
        });
}

/// Hertz-Mindlin between particles.
pub struct ParticleContactPlugin {
    config: ContactConfig,
}

impl ParticleContactPlugin {
    /// On when the scene has two particles or more.
    pub fn resolve(config: ContactConfig, particles: &ParticleSummary) -> Option<Self> {
        (particles.count > 1).then_some(ParticleContactPlugin { config })
    }
}

impl Plugin for ParticleContactPlugin {
    fn run_state(&self, state: &mut RunState) {
        state
            .resource_with_config::<PairContacts>("contact.pairs", |new, saved| {
                // A scene started from the state may use the other rolling model.
                if new.keeps_rolling != saved.keeps_rolling {
                    saved.rolling = if new.keeps_rolling { vec![ContactMoments::default(); saved.shear.len()] } else { Vec::new() };
                    saved.keeps_rolling = new.keeps_rolling;
                }
            })
            .initial_state();
        state.resource::<PairLosses>("contact.losses");
    }
    fn name(&self) -> &'static str {
        "particle_contact"
    }
    fn reason(&self) -> String {
        let rolling = match self.config.rolling {
            Some(RollingModel::ConstantTorque) => ", with the constant rolling torque",
            Some(RollingModel::ElasticPlastic) => ", with elastic-plastic rolling and twisting springs",
            None => "",
        };
        format!("Hertz-Mindlin no-slip between particles{rolling}")
    }
    fn build(&self, ctx: &BuildCtx, world: &mut World, schedule: &mut Schedule) -> Result<(), String> {
        world.insert_resource(self.config);
        world.insert_resource(PairContacts { keeps_rolling: self.config.rolling == Some(RollingModel::ElasticPlastic), ..Default::default() });
        schedule.add_systems((compute_pair_contacts, gather_pair_forces).chain().in_set(ContactSystems::Pairs));
        let mut terms = world.resource_mut::<EnergyTerms>();
        terms.register("contact_elastic", Account::Held, pair_elastic_energy);
        if ctx.ledger {
            ContactLosses::register::<PairLosses>(&mut terms, self.config.rolling.is_some());
            world.init_resource::<PairLosses>();
            schedule.add_systems(accrue_pair_losses.run_if(stepping).in_set(DiagnosticsSystems::Terms));
        }
        Ok(())
    }
}

/// The options both contact passes (particle–particle and particle–wall) read.
#[derive(Resource, Clone, Copy, Debug)]
pub struct ContactConfig {
    /// The contact law's options (normal clip, sliding spring, friction limit).
    pub law: ContactLaw,
    /// The rolling resistance ([`rolling`]); `None` when no interaction has μ_r > 0.
    pub rolling: Option<RollingModel>,
}

impl ContactConfig {
    /// The options: the law the scenario asks for; its rolling model where the table has
    /// rolling friction.
    pub fn new(law: ContactLaw, rolling: RollingModel, table: &InteractionTable) -> Self {
        ContactConfig { law, rolling: table.any_rolling_friction().then_some(rolling) }
    }
}

//! The energy terms of the particle–particle contacts: the elastic energy they hold, and
//! what their dashpots, friction and rolling friction have dissipated (integrated every
//! step while the ledger is written, from the contacts as the force stage left them).

use crate::world::kicks::HalfKicks;
use super::{contact_dissipation, pair_point, ContactConfig, PairBody, PairContacts};
use super::hertz_mindlin::contact_elastic_energy;
use super::rolling::{rolling_dissipation, RollingModel, SpinSprings};
use crate::broad_phase::NeighborList;
use crate::world::energy::{Account, Bodies, EnergyTerms};
use crate::world::material::InteractionTable;
use crate::world::time::StepParams;
use bevy_ecs::prelude::*;

/// Energy the contacts have dissipated since the start, J.
#[derive(Resource, Clone, Copy, Debug, Default, serde::Serialize, serde::Deserialize)]
pub struct ContactLosses {
    /// By the normal and tangential dashpots.
    pub damping: f64,
    /// By sliding friction.
    pub friction: f64,
    /// By rolling friction.
    pub rolling: f64,
}

impl ContactLosses {
    /// Registers the loss terms kept in the resource `R` (the pair or the wall contacts').
    pub fn register<R: Resource + AsRef<ContactLosses>>(terms: &mut EnergyTerms, rolling: bool) {
        terms.register("damping", Account::Lost, |w| w.resource::<R>().as_ref().damping);
        terms.register("friction", Account::Lost, |w| w.resource::<R>().as_ref().friction);
        if rolling {
            terms.register("rolling", Account::Lost, |w| w.resource::<R>().as_ref().rolling);
        }
    }
}

/// The particle–particle contacts' losses.
#[derive(Resource, Clone, Copy, Debug, Default, serde::Serialize, serde::Deserialize)]
pub struct PairLosses(pub ContactLosses);

impl AsRef<ContactLosses> for PairLosses {
    fn as_ref(&self) -> &ContactLosses {
        &self.0
    }
}

/// One sphere of a pair from the published state, with its mid-step or end-of-step velocity.
pub fn pair_body(b: &Bodies, k: usize, mid_step: bool) -> PairBody {
    let (v, w) = if mid_step { (b.v_half[k], b.w_half[k]) } else { (b.v[k], b.w[k]) };
    PairBody { x: b.x[k], v, w, r: b.r[k], inv_m: b.motion[k].inverse_mass(b.m[k]) }
}

/// Elastic energy in the touching pairs, J.
pub fn pair_elastic_energy(world: &mut World) -> f64 {
    let (Some(list), Some(contacts)) = (world.get_resource::<NeighborList>(), world.get_resource::<PairContacts>()) else { return 0.0 };
    let (list, contacts) = (list.pairs.clone(), (contacts.normal.clone(), contacts.shear.clone(), contacts.rolling.clone()));
    let b = Bodies::gather(world);
    let (table, law) = (world.resource::<InteractionTable>(), world.resource::<ContactConfig>().law);
    let mut energy = 0.0;
    for (k, &[i, j]) in list.iter().enumerate() {
        if contacts.0[k] == 0.0 {
            continue;
        }
        let (i, j) = (i as usize, j as usize);
        let (point, ..) = pair_point(&pair_body(&b, i, true), &pair_body(&b, j, true), b.x[i].distance(b.x[j]), None);
        let c = table.get(b.material[i], b.material[j]);
        energy += contact_elastic_energy(c, point.r_star, point.delta_n, contacts.1[k]);
        if let Some(m) = contacts.2.get(k) {
            energy += SpinSprings::at(c, &law, &point, contacts.0[k], point.r_star).energy(m);
        }
    }
    energy
}

/// Adds this step's dashpot, friction and rolling losses of the touching pairs.
pub fn accrue_pair_losses(
    b: Res<Bodies>,
    list: Res<NeighborList>,
    contacts: Res<PairContacts>,
    table: Res<InteractionTable>,
    config: Res<ContactConfig>,
    solver: Res<StepParams>,
    kicks: Option<Res<HalfKicks>>,
    mut losses: ResMut<PairLosses>,
) {
    let kicks = kicks.as_deref();
    let mut step = ContactLosses::default();
    for (k, &[i, j]) in list.pairs.iter().enumerate() {
        if contacts.normal[k] == 0.0 {
            continue;
        }
        let (i, j) = (i as usize, j as usize);
        let dist = b.x[i].distance(b.x[j]);
        let (point, ..) = pair_point(&pair_body(&b, i, true), &pair_body(&b, j, true), dist, kicks.map(|k| (k, i, j)));
        let v_rel_now = pair_point(&pair_body(&b, i, false), &pair_body(&b, j, false), dist, None).0.v_rel;
        let c = table.get(b.material[i], b.material[j]);
        let normal = contacts.normal[k];
        let (damping, friction) = contact_dissipation(c, &config.law, &point, v_rel_now, contacts.output[k].force, normal);
        step.damping += damping;
        step.friction += friction;
        match config.rolling {
            Some(RollingModel::ConstantTorque) => {
                for p in [i, j] {
                    step.rolling += rolling_dissipation(c.rolling_friction, normal, b.r[p], b.w_half[p], b.w[p]);
                }
            }
            Some(RollingModel::ElasticPlastic) => {
                step.rolling += SpinSprings::at(c, &config.law, &point, normal, point.r_star).dissipation(&contacts.rolling[k], point.n, b.w_half[i] - b.w_half[j], b.w[i] - b.w[j]);
            }
            None => {}
        }
    }
    let dt = solver.dt;
    losses.0.damping += step.damping * dt;
    losses.0.friction += step.friction * dt;
    losses.0.rolling += step.rolling * dt;
}

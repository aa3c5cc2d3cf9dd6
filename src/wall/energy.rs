//! The energy terms of the particle–wall contacts: the elastic energy they hold, what their
//! dashpots, friction and rolling friction have dissipated, and the work the drives of
//! moving walls have done (integrated every step while the ledger is written).

use super::{Wall, WallContacts, WallIndex};
use crate::contact::energy::ContactLosses;
use crate::contact::hertz_mindlin::contact_elastic_energy;
use crate::contact::rolling::{rolling_dissipation, RollingModel, SpinSprings};
use crate::contact::{contact_dissipation, ContactConfig, ContactLaw, ContactPoint};
use crate::world::kicks::HalfKicks;
use super::predicted;
use crate::world::components::{MaterialIndex, Particle, ParticleId, Radius};
use crate::world::energy::Bodies;
use crate::world::material::{InteractionTable, PairCoefficients};
use crate::world::time::StepParams;
use bevy_ecs::prelude::*;
use glam::DVec3;

/// The particle–wall contacts' losses, and the work of the moving walls, J.
#[derive(Resource, Clone, Copy, Debug, Default, serde::Serialize, serde::Deserialize)]
pub struct WallEnergy {
    /// Dissipated by the contacts.
    pub losses: ContactLosses,
    /// Work of the walls' drives.
    pub input: f64,
}

impl AsRef<ContactLosses> for WallEnergy {
    fn as_ref(&self) -> &ContactLosses {
        &self.losses
    }
}

/// Elastic energy held by wall candidate `k` of a particle of radius `r` (0 when it does not
/// touch): its Hertz and tangential springs, and its rolling and twisting springs if kept, J.
pub fn candidate_elastic_energy(walls: &WallContacts, k: usize, r: f64, c: &PairCoefficients, law: &ContactLaw) -> f64 {
    if walls.normal[k] == 0.0 {
        return 0.0;
    }
    let (n, delta_n) = walls.geometry[k];
    let mut energy = contact_elastic_energy(c, r, delta_n, walls.shear[k]);
    if let Some(m) = walls.rolling.get(k) {
        let point = ContactPoint { n, delta_n, r_star: r, m_star: 0.0, v_rel: DVec3::ZERO, v_damp: DVec3::ZERO };
        energy += SpinSprings::at(c, law, &point, walls.normal[k], r).energy(m);
    }
    energy
}

/// Elastic energy in the touching particle–wall contacts, J.
pub fn wall_elastic_energy(world: &mut World) -> f64 {
    if !world.contains_resource::<WallContacts>() {
        return 0.0;
    }
    let mut q = world.query_filtered::<(&ParticleId, &Radius, &MaterialIndex), With<Particle>>();
    let mut by_id = vec![(0.0, 0u16); q.iter(world).len()];
    for (id, r, m) in q.iter(world) {
        by_id[id.0 as usize] = (r.0, m.0);
    }
    let (walls, table, law) = (world.resource::<WallContacts>(), world.resource::<InteractionTable>(), world.resource::<ContactConfig>().law);
    let mut energy = 0.0;
    for (p, &(r, material)) in by_id.iter().enumerate().take(walls.start.len().saturating_sub(1)) {
        for k in walls.start[p] as usize..walls.start[p + 1] as usize {
            let c = table.get(material, walls.wall_material[walls.keys[k].0 as usize]);
            energy += candidate_elastic_energy(walls, k, r, c, &law);
        }
    }
    energy
}

/// Velocity of every wall, by index.
fn wall_velocities(walls: &Query<(&WallIndex, &Wall)>) -> Vec<DVec3> {
    let mut v = vec![DVec3::ZERO; walls.iter().len()];
    for (i, w) in walls {
        v[i.0 as usize] = w.velocity;
    }
    v
}

/// Adds this step's losses of the touching particle–wall contacts and the walls' work.
pub fn accrue_wall_energy(
    b: Res<Bodies>,
    contacts: Res<WallContacts>,
    table: Res<InteractionTable>,
    config: Res<ContactConfig>,
    solver: Res<StepParams>,
    walls: Query<(&WallIndex, &Wall)>,
    kicks: Option<Res<HalfKicks>>,
    mut energy: ResMut<WallEnergy>,
) {
    let wall_velocity = wall_velocities(&walls);
    let (mut step, mut input) = (ContactLosses::default(), 0.0);
    for p in 0..contacts.start.len().saturating_sub(1) {
        for k in contacts.start[p] as usize..contacts.start[p + 1] as usize {
            if contacts.normal[k] == 0.0 {
                continue;
            }
            let (n, delta_n) = contacts.geometry[k];
            let wall = contacts.keys[k].0 as usize;
            let c = table.get(b.material[p], contacts.wall_material[wall]);
            let arm = b.r[p] - 0.5 * delta_n;
            let v_rel = wall_velocity[wall] - b.v_half[p] - (arm * b.w_half[p]).cross(n);
            let v_rel_now = wall_velocity[wall] - b.v[p] - (arm * b.w[p]).cross(n);
            let v_damp = predicted(v_rel, kicks.as_deref(), p, arm, n);
            let point = ContactPoint { n, delta_n, r_star: b.r[p], m_star: b.m[p], v_rel, v_damp };
            let (damping, friction) = contact_dissipation(c, &config.law, &point, v_rel_now, contacts.force[k], contacts.normal[k]);
            step.damping += damping;
            step.friction += friction;
            match config.rolling {
                Some(RollingModel::ConstantTorque) => step.rolling += rolling_dissipation(c.rolling_friction, contacts.normal[k], b.r[p], b.w_half[p], b.w[p]),
                Some(RollingModel::ElasticPlastic) => {
                    step.rolling += SpinSprings::at(c, &config.law, &point, contacts.normal[k], b.r[p]).dissipation(&contacts.rolling[k], n, b.w_half[p], b.w[p]);
                }
                None => {}
            }
            // The wall's drive does the work the contact does on the particle.
            input += contacts.force[k].dot(wall_velocity[wall]);
        }
    }
    let dt = solver.dt;
    energy.losses.damping += step.damping * dt;
    energy.losses.friction += step.friction * dt;
    energy.losses.rolling += step.rolling * dt;
    energy.input += input * dt;
}

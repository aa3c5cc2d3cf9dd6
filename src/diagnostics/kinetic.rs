//! Kinetic energy of a particle group and the study's W_k = E_t / E_tol, with E_tol the
//! group's kinetic energy at the start of impact (paper §4.3).

use crate::world::energy::kinetic_energy;
use super::{for_each_target_contact, Column, Diagnostic, Targets};
use crate::world::series::{decode_state, encode_state};
use crate::world::components::*;
use crate::world::time::Clock;
use bevy_ecs::prelude::*;

/// E_t (translational), E_r (rotational), W_k and the impact time of one group.
///
/// Impact starts at the first sample that sees a contact between the group and a target;
/// E_tol is the energy (translational + rotational) at the sample before it, the last state
/// untouched by the structure, so the sampling interval bounds the error. Without targets,
/// E_tol is the energy at the first sample. W_k and the impact time are NaN before impact.
pub struct GroupKinetic {
    name: String,
    group: u16,
    targets: Targets,
    previous: Option<f64>,
    impact: Option<(f64, f64)>,
}

impl GroupKinetic {
    /// The diagnostic of group `group` (named `name`) against the given targets.
    pub fn new(name: &str, group: u16, targets: Targets) -> Self {
        Self { name: name.to_owned(), group, targets, previous: None, impact: None }
    }
}

/// Translational and rotational kinetic energy of the free particles of a group, J.
pub fn group_kinetic_energy(world: &mut World, group: u16) -> (f64, f64) {
    let mut q = world.query_filtered::<(&GroupIndex, &Velocity, &AngularVelocity, &Mass, &MomentOfInertia, &Motion), With<Particle>>();
    kinetic_energy(q.iter(world).filter(|p| p.0.0 == group && *p.5 != Motion::Fixed).map(|(_, v, w, m, i, _)| (v.0, w.0, m.0, i.0)))
}

impl Diagnostic for GroupKinetic {
    fn columns(&self) -> Vec<Column> {
        let n = &self.name;
        vec![
            Column::new(format!("{n}_kinetic_translational"), "J"),
            Column::new(format!("{n}_kinetic_rotational"), "J"),
            Column::new(format!("{n}_W_k"), ""),
            Column::new(format!("{n}_impact_time"), "s"),
        ]
    }

    fn sample(&mut self, world: &mut World) -> Vec<f64> {
        let (trans, rot) = group_kinetic_energy(world, self.group);
        let total = trans + rot;
        if self.impact.is_none() {
            let started = if self.targets.groups.iter().chain(&self.targets.walls).any(|t| *t) {
                let mut touching = false;
                for_each_target_contact(world, self.group, &self.targets, |_, _| touching = true);
                touching
            } else {
                true
            };
            if started {
                self.impact = Some((world.resource::<Clock>().time, self.previous.unwrap_or(total)));
            }
        }
        self.previous = Some(total);
        let (w_k, time) = match self.impact {
            Some((time, e_tol)) if e_tol > 0.0 => (total / e_tol, time),
            Some((time, _)) => (f64::NAN, time),
            None => (f64::NAN, f64::NAN),
        };
        vec![trans, rot, w_k, time]
    }

    fn save_state(&self) -> Vec<u8> {
        encode_state(&(self.previous, self.impact))
    }

    fn restore_state(&mut self, state: &[u8]) -> Result<(), String> {
        (self.previous, self.impact) = decode_state(&self.name, state)?;
        Ok(())
    }
}

//! Kinetic energy of a particle group and the study's W_k = E_t / E_tol, with E_tol the
//! group's kinetic energy at the start of impact (paper §4.3).

use crate::world::energy::kinetic_energy;
use super::config::EventSpec;
use super::events::EventLog;
use super::{Column, Diagnostic};
use crate::world::series::{decode_state, encode_state};
use crate::world::components::*;
use crate::world::time::Clock;
use bevy_ecs::prelude::*;

/// E_t (translational), E_r (rotational), W_k and the impact time of one group.
///
/// Impact starts at the step of the group's first contact with a target (the `Impact`
/// event, detected every step); E_tol is the energy (translational + rotational) at the
/// end of the step before, the last state untouched by the structure. Without targets,
/// E_tol is the energy at the first sample. W_k and the impact time are NaN before impact.
pub struct GroupKinetic {
    name: String,
    group: u16,
    /// The impact event, if there are targets.
    impact_event: Option<EventSpec>,
    /// Time and E_tol once impact has started.
    impact: Option<(f64, f64)>,
}

impl GroupKinetic {
    /// The diagnostic of group `group` (named `name`) against the structure `impact`
    /// (group or wall names; none: from the first sample).
    pub fn new(name: &str, group: u16, impact: &[String]) -> Self {
        let impact_event = (!impact.is_empty()).then(|| EventSpec::Impact { group: name.to_owned(), on: impact.to_vec() });
        Self { name: name.to_owned(), group, impact_event, impact: None }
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
            self.impact = match &self.impact_event {
                Some(event) => world.get_resource::<EventLog>().and_then(|log| log.happened(event)).map(|h| (h.time, h.energy_before)),
                None => Some((world.resource::<Clock>().time, total)),
            };
        }
        let (w_k, time) = match self.impact {
            Some((time, e_tol)) if e_tol > 0.0 => (total / e_tol, time),
            Some((time, _)) => (f64::NAN, time),
            None => (f64::NAN, f64::NAN),
        };
        vec![trans, rot, w_k, time]
    }

    fn save_state(&self) -> Vec<u8> {
        encode_state(&self.impact)
    }

    fn restore_state(&mut self, state: &[u8]) -> Result<(), String> {
        self.impact = decode_state(&self.name, state)?;
        Ok(())
    }
}

//! The study's dead-zone mass fraction F_m = m_t / m_tol: the mass of a group at rest
//! inside a region (upstream of the structure) over the group's whole mass.

use super::{Column, Diagnostic};
use crate::world::components::*;
use bevy_ecs::prelude::*;
use glam::DVec3;

/// Default speed below which a particle counts as at rest, m/s (scenario `rest_speed`).
pub const DEFAULT_REST_SPEED: f64 = 0.1;

/// Mass at rest inside an axis-aligned box, and its fraction of the group's mass.
pub struct DeadZone {
    /// Group name (column prefix).
    pub name: String,
    /// Group index.
    pub group: u16,
    /// Box corners, m.
    pub min: DVec3,
    /// Box corners, m.
    pub max: DVec3,
    /// Speed threshold, m/s.
    pub rest_speed: f64,
}

impl Diagnostic for DeadZone {
    fn columns(&self) -> Vec<Column> {
        vec![Column::new(format!("{}_dead_zone_mass", self.name), "kg"), Column::new(format!("{}_F_m", self.name), "")]
    }

    fn sample(&mut self, world: &mut World) -> Vec<f64> {
        let mut q = world.query_filtered::<(&GroupIndex, &Position, &Velocity, &Mass), With<Particle>>();
        let (mut resting, mut total) = (0.0, 0.0);
        for (g, x, v, m) in q.iter(world) {
            if g.0 != self.group {
                continue;
            }
            total += m.0;
            let inside = x.0.cmpge(self.min).all() && x.0.cmple(self.max).all();
            if inside && v.0.length_squared() < self.rest_speed * self.rest_speed {
                resting += m.0;
            }
        }
        vec![resting, if total > 0.0 { resting / total } else { f64::NAN }]
    }
}

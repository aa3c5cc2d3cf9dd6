//! The flow front and speeds of a particle group: how far the group has run along a
//! direction (its foremost particle), its largest speed and its mean speed (the study's
//! front velocity ≈ 11 m/s and mean velocity 4.2 m/s).

use super::{Column, Diagnostic};
use crate::world::components::*;
use bevy_ecs::prelude::*;
use glam::DVec3;

/// Front position along `direction`, largest and mass-weighted mean speed of a group.
pub struct Front {
    /// Group name (column prefix).
    pub name: String,
    /// Group index.
    pub group: u16,
    /// Unit direction of travel.
    pub direction: DVec3,
}

impl Diagnostic for Front {
    fn columns(&self) -> Vec<Column> {
        let n = &self.name;
        vec![Column::new(format!("{n}_front"), "m"), Column::new(format!("{n}_max_speed"), "m/s"), Column::new(format!("{n}_mean_speed"), "m/s")]
    }

    fn sample(&mut self, world: &mut World) -> Vec<f64> {
        let mut q = world.query_filtered::<(&GroupIndex, &Position, &Velocity, &Mass), With<Particle>>();
        let (mut front, mut max_speed, mut momentum, mut mass) = (f64::NEG_INFINITY, 0.0f64, 0.0, 0.0);
        for (g, x, v, m) in q.iter(world) {
            if g.0 == self.group {
                let speed = v.0.length();
                front = front.max(x.0.dot(self.direction));
                max_speed = max_speed.max(speed);
                momentum += m.0 * speed;
                mass += m.0;
            }
        }
        vec![front, max_speed, if mass > 0.0 { momentum / mass } else { f64::NAN }]
    }
}

//! The flow arriving at a structure, measured in a window just upstream of it: the mean
//! speed of the debris there and the depth of the layer (the v and h of the empirical
//! impact formula, paper eqs 4–10; at the end of a run, the deposit height at the barrier).

use super::{Column, Diagnostic};
use crate::world::components::*;
use bevy_ecs::prelude::*;
use glam::DVec3;
use rustc_hash::FxHashMap;

/// Mean speed and layer depth of a group inside an axis-aligned box.
///
/// The depth is the surface height averaged over the box's plan area: the plan is cut into
/// columns about one mean diameter wide (as many as tile the box exactly), each column's surface is its highest particle
/// top above the box's floor (`min.z`), and empty columns count as zero depth. It is the
/// flow depth a gauge would see, robust to one particle saltating above the flow.
pub struct Approach {
    /// Group name (column prefix).
    pub name: String,
    /// Group index.
    pub group: u16,
    /// Box corners, m.
    pub min: DVec3,
    /// Box corners, m.
    pub max: DVec3,
}

impl Diagnostic for Approach {
    fn columns(&self) -> Vec<Column> {
        let n = &self.name;
        vec![Column::new(format!("{n}_approach_speed"), "m/s"), Column::new(format!("{n}_approach_depth"), "m")]
    }

    fn sample(&mut self, world: &mut World) -> Vec<f64> {
        let mut q = world.query_filtered::<(&GroupIndex, &Position, &Velocity, &Radius), With<Particle>>();
        let inside: Vec<(DVec3, f64, f64)> = q
            .iter(world)
            .filter(|(g, x, ..)| g.0 == self.group && x.0.cmpge(self.min).all() && x.0.cmple(self.max).all())
            .map(|(_, x, v, r)| (x.0, v.0.length(), r.0))
            .collect();
        if inside.is_empty() {
            return vec![f64::NAN, 0.0];
        }
        let speed = inside.iter().map(|p| p.1).sum::<f64>() / inside.len() as f64;
        let diameter = 2.0 * inside.iter().map(|p| p.2).sum::<f64>() / inside.len() as f64;
        let (nx, ny) = (columns_along(self.max.x - self.min.x, diameter), columns_along(self.max.y - self.min.y, diameter));
        let (wx, wy) = ((self.max.x - self.min.x) / nx as f64, (self.max.y - self.min.y) / ny as f64);
        let mut tops: FxHashMap<(usize, usize), f64> = FxHashMap::default();
        for (x, _, r) in &inside {
            let key = ((((x.x - self.min.x) / wx) as usize).min(nx - 1), (((x.y - self.min.y) / wy) as usize).min(ny - 1));
            let top = tops.entry(key).or_insert(0.0);
            *top = top.max(x.z + r - self.min.z);
        }
        let columns = (nx * ny) as f64;
        vec![speed, tops.values().sum::<f64>() / columns]
    }
}

/// Columns across a side of the window: the whole number nearest to side / diameter, so that
/// the columns tile the window exactly (a mean diameter a rounding error below the true one
/// must not add a row of empty columns).
fn columns_along(side: f64, diameter: f64) -> usize {
    ((side / diameter).round() as usize).max(1)
}

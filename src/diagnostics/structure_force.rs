//! The contact force a particle group exerts on a structure (walls and/or particle groups,
//! e.g. the cables and the mesh of a barrier): total, its component along the structure's
//! normal (the study's total normal impact force) and the loaded area.

use super::{for_each_target_contact, Column, Diagnostic, Targets};
use bevy_ecs::prelude::*;
use glam::DVec3;
use rustc_hash::FxHashSet;

/// Force of `group` on `targets`.
///
/// The loaded area, if `area_cell` is given, is the number of square cells of that size
/// (in the plane normal to `normal`) that hold a contact point, times the cell area: the
/// area of the structure the group is pressing on, resolved to about a particle diameter.
pub struct StructureForce {
    /// Column prefix.
    pub name: String,
    /// Group exerting the force.
    pub group: u16,
    /// Structure receiving it.
    pub targets: Targets,
    /// Unit normal of the structure (the flow direction into it).
    pub normal: DVec3,
    /// Cell size of the loaded-area count, m.
    pub area_cell: Option<f64>,
}

/// The columns of a `Force` diagnostic named `n` (with the loaded area when `area`).
pub fn force_columns(n: &str, area: bool) -> Vec<Column> {
    let mut c = vec![Column::new(format!("{n}_force"), "N"), Column::new(format!("{n}_normal_force"), "N"), Column::new(format!("{n}_contacts"), "")];
    if area {
        c.push(Column::new(format!("{n}_loaded_area"), "m²"));
    }
    c
}

impl Diagnostic for StructureForce {
    fn columns(&self) -> Vec<Column> {
        force_columns(&self.name, self.area_cell.is_some())
    }

    fn sample(&mut self, world: &mut World) -> Vec<f64> {
        let (e1, e2) = self.normal.any_orthonormal_pair();
        let cell = self.area_cell.unwrap_or(1.0);
        let (mut total, mut count, mut cells) = (DVec3::ZERO, 0usize, FxHashSet::default());
        for_each_target_contact(world, self.group, &self.targets, |c| {
            total += c.force;
            count += 1;
            cells.insert(((c.point.dot(e1) / cell).floor() as i64, (c.point.dot(e2) / cell).floor() as i64));
        });
        let mut v = vec![total.length(), total.dot(self.normal), count as f64];
        if self.area_cell.is_some() {
            v.push(cells.len() as f64 * cell * cell);
        }
        v
    }
}

//! Tension in named bonded structures: per cable the largest bond tension, the force at
//! each anchor and the deflection of its mid-point; per mesh the largest bond tension and
//! where it is.

use super::{by_id, Column, Diagnostic};
use crate::bond::parallel_bond::bond_action;
use crate::bond::{Bond, BondState};
use crate::world::components::*;
use bevy_ecs::prelude::*;
use glam::DVec3;

/// Group, position and whether fixed, of every particle by id.
fn particles_by_id(world: &mut World) -> (Vec<u16>, Vec<DVec3>, Vec<bool>) {
    let groups = by_id::<GroupIndex>(world).into_iter().map(|g| g.0).collect();
    let x = by_id::<Position>(world).into_iter().map(|p| p.0).collect();
    let fixed = by_id::<Motion>(world).into_iter().map(|m| m == Motion::Fixed).collect();
    (groups, x, fixed)
}

/// The ends and the mid-point of a cable, fixed at its first sample.
#[derive(serde::Serialize, serde::Deserialize)]
struct CableShape {
    start: DVec3,
    end: DVec3,
    mid_id: usize,
    mid_initial: DVec3,
}

/// One cable: the largest tension −F_n over its bonds (including those to its anchors, not
/// those to a mesh), the magnitude of the force its anchor bonds exert on the fixed
/// particles at each end (a bond with one fixed particle belongs to the nearer end), and
/// the mid-point's displacement since the first sample (along `direction`, or its length).
pub struct CableTension {
    name: String,
    group: u16,
    direction: Option<DVec3>,
    shape: Option<CableShape>,
}

impl CableTension {
    /// The diagnostic of group `group` (named `name`).
    pub fn new(name: &str, group: u16, direction: Option<DVec3>) -> Self {
        Self { name: name.to_owned(), group, direction: direction.map(|d| d.normalize()), shape: None }
    }
}

impl Diagnostic for CableTension {
    fn columns(&self) -> Vec<Column> {
        let n = &self.name;
        vec![
            Column::new(format!("{n}_max_tension"), "N"),
            Column::new(format!("{n}_anchor_start_force"), "N"),
            Column::new(format!("{n}_anchor_end_force"), "N"),
            Column::new(format!("{n}_midpoint_deflection"), "m"),
        ]
    }

    fn sample(&mut self, world: &mut World) -> Vec<f64> {
        let (groups, x, fixed) = particles_by_id(world);
        if self.shape.is_none() {
            // Fixed at the first sample that sees the cable (it may spawn later).
            let ids: Vec<usize> = (0..groups.len()).filter(|&p| groups[p] == self.group).collect();
            let (Some(&first), Some(&last)) = (ids.first(), ids.last()) else { return vec![f64::NAN; 4] };
            let mid = ids[ids.len() / 2];
            self.shape = Some(CableShape { start: x[first], end: x[last], mid_id: mid, mid_initial: x[mid] });
        }
        let shape = self.shape.as_ref().expect("set above");
        let (mut tension, mut anchors) = (0.0f64, [DVec3::ZERO; 2]);
        let mut q = world.query::<(&Bond, &BondState)>();
        for (b, s) in q.iter(world) {
            let (i, j) = (b.i as usize, b.j as usize);
            let (in_i, in_j) = (groups[i] == self.group, groups[j] == self.group);
            if !(in_i && (in_j || fixed[j]) || in_j && fixed[i]) {
                continue;
            }
            tension = tension.max(-s.loads.f_n);
            if fixed[i] != fixed[j] {
                let on_j = bond_action(&s.loads).force_on_j;
                let (anchor, force) = if fixed[j] { (j, on_j) } else { (i, -on_j) };
                let end = (x[anchor].distance_squared(shape.end) < x[anchor].distance_squared(shape.start)) as usize;
                anchors[end] += force;
            }
        }
        let moved = x[shape.mid_id] - shape.mid_initial;
        let deflection = self.direction.map_or(moved.length(), |d| moved.dot(d));
        vec![tension, anchors[0].length(), anchors[1].length(), deflection]
    }

    fn save_state(&self) -> Vec<u8> {
        crate::world::series::encode_state(&self.shape)
    }

    fn restore_state(&mut self, state: &[u8]) -> Result<(), String> {
        self.shape = crate::world::series::decode_state(&self.name, state)?;
        Ok(())
    }
}

/// One mesh: the largest tension −F_n over the bonds inside the group, and the centre of
/// that bond.
pub struct MeshTension {
    /// Group name (column prefix).
    pub name: String,
    /// Group index.
    pub group: u16,
}

impl Diagnostic for MeshTension {
    fn columns(&self) -> Vec<Column> {
        let n = &self.name;
        ["x", "y", "z"].iter().fold(vec![Column::new(format!("{n}_max_tension"), "N")], |mut c, axis| {
            c.push(Column::new(format!("{n}_max_tension_{axis}"), "m"));
            c
        })
    }

    fn sample(&mut self, world: &mut World) -> Vec<f64> {
        let (groups, x, _) = particles_by_id(world);
        let mut best = (f64::NEG_INFINITY, DVec3::splat(f64::NAN));
        let mut q = world.query::<(&Bond, &BondState)>();
        for (b, s) in q.iter(world) {
            let (i, j) = (b.i as usize, b.j as usize);
            if groups[i] == self.group && groups[j] == self.group && -s.loads.f_n > best.0 {
                best = (-s.loads.f_n, 0.5 * (x[i] + x[j]));
            }
        }
        let tension = if best.0.is_finite() { best.0.max(0.0) } else { f64::NAN };
        vec![tension, best.1.x, best.1.y, best.1.z]
    }
}

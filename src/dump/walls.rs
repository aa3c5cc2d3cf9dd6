//! The walls of a frame as VTK triangles, each carrying its wall's number.

use super::vtk::{point_cloud, scalars, Cells};
use crate::wall::{Wall, WallOffset};
use bevy_ecs::prelude::*;
use glam::DVec3;

/// Whether some wall moves or is removed (then every frame has its own wall file).
pub fn any_moving(world: &mut World) -> bool {
    world.query::<&Wall>().iter(world).any(|w| w.velocity != DVec3::ZERO || w.remove_at.is_some())
}

/// Every wall that stands at time `t`, where it is now, numbered in the scenario's order
/// (`names`); planes as squares around `(centre, half_size)`.
pub fn to_vtk(world: &mut World, names: &[String], plane_square: (DVec3, f64), t: f64) -> vtkio::model::Vtk {
    let (mut points, mut triangles, mut wall) = (Vec::new(), Vec::new(), Vec::new());
    let mut q = world.query::<(&Wall, &WallOffset)>();
    let mut walls: Vec<_> =
        q.iter(world).filter(|(w, _)| w.stands_at(t)).map(|(w, o)| (names.iter().position(|n| *n == w.name).unwrap_or(names.len()), w, o)).collect();
    walls.sort_by_key(|(k, ..)| *k);
    for (k, w, offset) in walls {
        let (vertices, tris) = w.shape.triangles(offset.0, plane_square.0, plane_square.1);
        let base = points.len() as u64;
        points.extend(vertices);
        triangles.extend(tris.iter().map(|t| t.map(|v| base + u64::from(v))));
        wall.extend(std::iter::repeat_n(k as i32, tris.len()));
    }
    point_cloud("flexdem walls", &points, Some(Cells::Triangles(triangles)), Vec::new(), vec![scalars("wall", wall)])
}

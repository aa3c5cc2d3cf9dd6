//! Resolving the `walls` section: shapes checked and oriented, STL files read, materials
//! and names looked up.

use super::config::{WallShapeSpec, WallSide, WallSpec};
use super::{TriMesh, Wall, WallShape};
use crate::world::error::ScenarioError;
use crate::world::locate::{At, Source};
use crate::world::material::MaterialTable;
use glam::DVec3;
use std::path::Path;
use std::sync::Arc;

/// The walls of the scene, in scenario order (unnamed walls are called `wall<N>`).
pub fn resolve_walls(specs: &[WallSpec], materials: &MaterialTable, base: &Path, src: &Source) -> Result<Vec<Wall>, ScenarioError> {
    let mut walls = Vec::new();
    for (w, spec) in specs.iter().enumerate() {
        let material = materials.index_of(&spec.material, "a wall", src, &[At::Field("walls"), At::Item(w), At::Field("material")])?;
        let shape = resolve_shape(&spec.shape, src, base, w)?;
        walls.push(Wall { name: spec.name.clone().unwrap_or_else(|| format!("wall{w}")), material, shape, velocity: spec.velocity, remove_at: spec.remove_at });
    }
    Ok(walls)
}

const WINDING_HINT: &str =
    "wind every triangle the same way round (a mesh tool's \"re-orient faces coherently\"); `side: Flip` then turns the whole mesh";

/// The mesh facing the chosen side; refused if its triangles face both ways.
fn sided_mesh(mesh: TriMesh, side: WallSide) -> Result<TriMesh, String> {
    if let Some((a, b)) = mesh.winding_conflict() {
        return Err(format!(
            "triangles {} and {} share an edge but run along it the same way: their faces point to opposite sides, \
             and a mesh wall holds particles on one side only",
            a + 1,
            b + 1
        ));
    }
    Ok(if side == WallSide::Flip { mesh.flipped() } else { mesh })
}

/// Resolves one wall's shape (STL paths relative to `base`).
pub fn resolve_shape(spec: &WallShapeSpec, src: &Source, base: &Path, w: usize) -> Result<WallShape, ScenarioError> {
    let at = |field: &'static str| [At::Field("walls"), At::Item(w), At::Field("shape"), At::Field(field)];
    Ok(match spec {
        WallShapeSpec::Plane { point, normal } => {
            if normal.length() == 0.0 {
                return Err(src.error_in(&at("normal"), "a plane normal must not be zero"));
            }
            WallShape::Plane { point: *point, normal: normal.normalize() }
        }
        WallShapeSpec::Rectangle { origin, u, v, side } => {
            if u.cross(*v).length() == 0.0 {
                return Err(src.error_in(&at("u"), "the rectangle edges u and v must not be parallel or zero"));
            }
            if u.dot(*v).abs() > 1e-9 * u.length() * v.length() {
                return Err(src
                    .error_in(&at("v"), "the rectangle edges u and v must be perpendicular")
                    .with_hint("for a parallelogram use a Mesh of two triangles"));
            }
            // The same rectangle with its edges swapped faces the other way (v × u = −u × v).
            let (u, v) = if *side == WallSide::Flip { (*v, *u) } else { (*u, *v) };
            WallShape::Rectangle { origin: *origin, u, v }
        }
        WallShapeSpec::Mesh { vertices, triangles, side } => {
            let soup: Option<Vec<[DVec3; 3]>> = triangles
                .iter()
                .map(|&(a, b, c)| Some([*vertices.get(a as usize)?, *vertices.get(b as usize)?, *vertices.get(c as usize)?]))
                .collect();
            let soup = soup.ok_or_else(|| src.error_in(&at("triangles"), format!("a triangle refers to a vertex beyond the {} given", vertices.len())))?;
            WallShape::Mesh(Arc::new(sided_mesh(TriMesh::weld(&soup), *side).map_err(|e| src.error_in(&at("triangles"), e).with_hint(WINDING_HINT))?))
        }
        WallShapeSpec::Stl { file, scale, offset, side } => {
            let path = base.join(file);
            let bytes = std::fs::read(&path)
                .map_err(|e| src.error_in(&at("file"), format!("cannot read the STL file {}: {e}", path.display())))?;
            let mesh = super::parse_stl(&bytes).map_err(|e| src.error_in(&at("file"), format!("{}: {e}", path.display())))?;
            let mesh = sided_mesh(mesh.transformed(*scale, *offset), *side)
                .map_err(|e| src.error_in(&at("file"), format!("{}: {e} (facets counted from 1)", path.display())).with_hint(WINDING_HINT))?;
            WallShape::Mesh(Arc::new(mesh))
        }
    })
}

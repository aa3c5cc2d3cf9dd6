//! Wall geometry as the engine stores it: planes, rectangles and welded triangle meshes.

use bevy_ecs::prelude::*;
use glam::DVec3;
use rustc_hash::FxHashMap;
use std::sync::Arc;

/// A triangle mesh with shared (welded) vertices, so that edges and vertices have identities.
#[derive(Clone, Debug, PartialEq)]
pub struct TriMesh {
    /// Vertex positions, m.
    pub vertices: Vec<DVec3>,
    /// Vertex index triples.
    pub triangles: Vec<[u32; 3]>,
}

impl TriMesh {
    /// Welds a triangle soup: vertices closer than 1e-9 of the mesh size become one. A
    /// non-finite vertex (which the readers refuse) is never merged with another: its
    /// quantised key would be meaningless.
    pub fn weld(soup: &[[DVec3; 3]]) -> Self {
        let finite = soup.iter().flatten().filter(|v| v.is_finite());
        let size = finite.fold(0.0f64, |m, v| m.max(v.abs().max_element())).max(1e-12);
        let quantum = size * 1e-9;
        let mut index: FxHashMap<(i64, i64, i64), u32> = FxHashMap::default();
        let mut vertices = Vec::new();
        let triangles = soup
            .iter()
            .map(|tri| {
                tri.map(|v| {
                    if !v.is_finite() {
                        vertices.push(v);
                        return (vertices.len() - 1) as u32;
                    }
                    let key = ((v.x / quantum).round() as i64, (v.y / quantum).round() as i64, (v.z / quantum).round() as i64);
                    *index.entry(key).or_insert_with(|| {
                        vertices.push(v);
                        (vertices.len() - 1) as u32
                    })
                })
            })
            .collect();
        Self { vertices, triangles }
    }

    /// Unit normal of triangle t (right-hand rule over its vertex order).
    pub fn face_normal(&self, t: u32) -> DVec3 {
        let [a, b, c] = self.triangles[t as usize].map(|i| self.vertices[i as usize]);
        (b - a).cross(c - a).normalize_or_zero()
    }
}

/// Geometry of a wall at its initial position.
#[derive(Clone, Debug)]
pub enum WallShape {
    /// Half-space boundary: a point and the unit normal pointing to the particle side.
    Plane {
        /// A point on the plane.
        point: DVec3,
        /// Unit normal.
        normal: DVec3,
    },
    /// Two-sided rectangle origin + s u + t v.
    Rectangle {
        /// A corner.
        origin: DVec3,
        /// First edge.
        u: DVec3,
        /// Second edge.
        v: DVec3,
    },
    /// Two-sided triangle mesh.
    Mesh(Arc<TriMesh>),
}

impl WallShape {
    /// Number of contact elements (triangles for a mesh, 1 otherwise).
    pub fn element_count(&self) -> usize {
        match self {
            WallShape::Mesh(m) => m.triangles.len(),
            _ => 1,
        }
    }
}

/// A wall entity's geometry, material and motion.
#[derive(Component, Clone, Debug)]
pub struct Wall {
    /// Name from the scenario (or `wall<N>`).
    pub name: String,
    /// Index into the material table.
    pub material: u16,
    /// Geometry at t = 0.
    pub shape: WallShape,
    /// Prescribed velocity, m/s.
    pub velocity: DVec3,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn welding_never_merges_a_non_finite_vertex() {
        // NaN and ±∞ would quantise to the key of the origin (or of each other).
        let (o, x, y) = (DVec3::ZERO, DVec3::X, DVec3::Y);
        let m = TriMesh::weld(&[[o, x, y], [DVec3::NAN, x, y], [DVec3::INFINITY, x, y], [DVec3::NEG_INFINITY, x, y]]);
        assert_eq!(m.vertices.len(), 6, "{:?}", m.vertices);
        assert_eq!(m.triangles[0], [0, 1, 2]);
        assert!(m.triangles[1..].iter().all(|t| t[0] > 2 && t[1..] == [1, 2]));
        // An infinite coordinate does not blow up the welding quantum either.
        assert!(m.vertices[m.triangles[1][0] as usize].is_nan());
    }
}

/// Displacement of a wall since t = 0 (updated by the drift), m.
#[derive(Component, Clone, Copy, Debug, Default)]
pub struct WallOffset(pub DVec3);

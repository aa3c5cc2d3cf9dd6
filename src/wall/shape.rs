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
    /// Welds a triangle soup: vertices closer than 1e-9 of the mesh size become one.
    pub fn weld(soup: &[[DVec3; 3]]) -> Self {
        let size = soup.iter().flatten().fold(0.0f64, |m, v| m.max(v.abs().max_element())).max(1e-12);
        let quantum = size * 1e-9;
        let mut index: FxHashMap<(i64, i64, i64), u32> = FxHashMap::default();
        let mut vertices = Vec::new();
        let triangles = soup
            .iter()
            .map(|tri| {
                tri.map(|v| {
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

/// Displacement of a wall since t = 0 (updated by the drift), m.
#[derive(Component, Clone, Copy, Debug, Default)]
pub struct WallOffset(pub DVec3);

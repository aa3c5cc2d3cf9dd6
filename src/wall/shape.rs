//! Wall geometry as the engine stores it: planes, rectangles and welded triangle meshes.

use bevy_ecs::prelude::*;
use glam::DVec3;
use rustc_hash::FxHashMap;
use std::sync::Arc;

/// A triangle mesh with shared (welded) vertices, so that edges and vertices have identities,
/// and the outward normals of its faces, interior edges and interior vertices (the side the
/// particles live on, see [`super::sided`]).
#[derive(Clone, Debug, PartialEq)]
pub struct TriMesh {
    /// Vertex positions, m.
    pub vertices: Vec<DVec3>,
    /// Vertex index triples.
    pub triangles: Vec<[u32; 3]>,
    /// Unit outward normal per triangle (zero for a zero-area one).
    face_normals: Vec<DVec3>,
    /// Unit pseudo-normal (the mean of its two faces' normals) of each edge shared by exactly
    /// two triangles; edges on the open rim of the surface (or non-manifold) have none.
    edge_normals: FxHashMap<(u32, u32), DVec3>,
    /// Angle-weighted pseudo-normal of each vertex all of whose edges are interior, zero on
    /// the rim (Bærentzen & Aanæs 2005: its sign tells inside from outside at a vertex).
    vertex_normals: Vec<DVec3>,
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
        Self::new(vertices, triangles)
    }

    /// A mesh of these vertices and triangles, its outward normals by the right-hand rule
    /// over each triangle's vertex order.
    pub fn new(vertices: Vec<DVec3>, triangles: Vec<[u32; 3]>) -> Self {
        let corners = |t: &[u32; 3]| t.map(|i| vertices[i as usize]);
        let face_normals: Vec<DVec3> = triangles
            .iter()
            .map(|t| {
                let [a, b, c] = corners(t);
                (b - a).cross(c - a).normalize_or_zero()
            })
            .collect();
        let mut edges: FxHashMap<(u32, u32), (u32, DVec3)> = FxHashMap::default();
        for (t, tri) in triangles.iter().enumerate() {
            for k in 0..3 {
                let (a, b) = (tri[k], tri[(k + 1) % 3]);
                let e = edges.entry((a.min(b), a.max(b))).or_insert((0, DVec3::ZERO));
                *e = (e.0 + 1, e.1 + face_normals[t]);
            }
        }
        let mut on_rim = vec![false; vertices.len()];
        for (&(a, b), &(count, _)) in &edges {
            if count != 2 {
                on_rim[a as usize] = true;
                on_rim[b as usize] = true;
            }
        }
        let mut vertex_normals = vec![DVec3::ZERO; vertices.len()];
        for (t, tri) in triangles.iter().enumerate() {
            let p = corners(tri);
            for k in 0..3 {
                let (e1, e2) = ((p[(k + 1) % 3] - p[k]).normalize_or_zero(), (p[(k + 2) % 3] - p[k]).normalize_or_zero());
                vertex_normals[tri[k] as usize] += e1.dot(e2).clamp(-1.0, 1.0).acos() * face_normals[t];
            }
        }
        for (n, rim) in vertex_normals.iter_mut().zip(&on_rim) {
            *n = if *rim { DVec3::ZERO } else { n.normalize_or_zero() };
        }
        let edge_normals = edges.into_iter().filter(|e| e.1.0 == 2).map(|(k, (_, n))| (k, n.normalize_or_zero())).collect();
        Self { vertices, triangles, face_normals, edge_normals, vertex_normals }
    }

    /// The same mesh with every vertex scaled by `scale` then shifted by `offset`.
    pub fn transformed(self, scale: f64, offset: DVec3) -> Self {
        let vertices = self.vertices.iter().map(|v| *v * scale + offset).collect();
        Self::new(vertices, self.triangles)
    }

    /// The mesh facing the other way. The vertex order is kept (only the normals turn), so a
    /// flipped mesh computes its closest points exactly as the original does.
    pub fn flipped(mut self) -> Self {
        for n in self.face_normals.iter_mut().chain(self.edge_normals.values_mut()).chain(self.vertex_normals.iter_mut()) {
            *n = -*n;
        }
        self
    }

    /// Two triangles that share an edge and run along it the same way, if any: their faces
    /// point to opposite sides of the surface, so the mesh has no one side.
    pub fn winding_conflict(&self) -> Option<(u32, u32)> {
        let mut directed: FxHashMap<(u32, u32), u32> = FxHashMap::default();
        for (t, tri) in self.triangles.iter().enumerate() {
            for k in 0..3 {
                if let Some(&other) = directed.get(&(tri[k], tri[(k + 1) % 3])) {
                    return Some((other, t as u32));
                }
                directed.insert((tri[k], tri[(k + 1) % 3]), t as u32);
            }
        }
        None
    }

    /// Area-weighted mean of the outward normals (its length is 1 for a flat mesh, less
    /// for a curved one) and the total area, m².
    pub fn mean_normal(&self) -> (DVec3, f64) {
        let (mut sum, mut area) = (DVec3::ZERO, 0.0);
        for (t, n) in self.triangles.iter().zip(&self.face_normals) {
            let [a, b, c] = t.map(|i| self.vertices[i as usize]);
            let twice = (b - a).cross(c - a).length();
            sum += twice * *n;
            area += 0.5 * twice;
        }
        (if area > 0.0 { sum / (2.0 * area) } else { DVec3::ZERO }, area)
    }

    /// Unit outward normal of triangle t (zero for zero area).
    pub fn face_normal(&self, t: u32) -> DVec3 {
        self.face_normals[t as usize]
    }

    /// Unit outward pseudo-normal of an interior edge (welded vertices a, b, ascending), or
    /// `None` on the rim of the surface.
    pub fn edge_normal(&self, a: u32, b: u32) -> Option<DVec3> {
        self.edge_normals.get(&(a, b)).copied().filter(|n| *n != DVec3::ZERO)
    }

    /// Unit outward pseudo-normal of an interior vertex, or `None` on the rim.
    pub fn vertex_normal(&self, v: u32) -> Option<DVec3> {
        Some(self.vertex_normals[v as usize]).filter(|n| *n != DVec3::ZERO)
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
    /// One-sided rectangle origin + s u + t v (0 ≤ s, t ≤ 1); particles live on the side of
    /// u × v.
    Rectangle {
        /// A corner.
        origin: DVec3,
        /// First edge.
        u: DVec3,
        /// Second edge.
        v: DVec3,
    },
    /// One-sided triangle mesh; particles live on the side of its outward normals.
    Mesh(Arc<TriMesh>),
}

impl WallShape {
    /// Triangles to draw the wall at `offset` from its initial place (recordings, dumps).
    /// A plane has no edges: it is drawn as a square of half side `half_size` centred on the
    /// projection of `centre` (the middle of the particles), so it lies under the action.
    pub fn triangles(&self, offset: DVec3, centre: DVec3, half_size: f64) -> (Vec<DVec3>, Vec<[u32; 3]>) {
        let square = vec![[0, 1, 2], [0, 2, 3]];
        match self {
            WallShape::Plane { point, normal } => {
                let e1 = normal.any_orthonormal_vector() * half_size;
                let e2 = normal.cross(e1.normalize()) * half_size;
                let c = centre - (centre - *point).dot(*normal) * *normal + offset;
                (vec![c - e1 - e2, c + e1 - e2, c + e1 + e2, c - e1 + e2], square)
            }
            WallShape::Rectangle { origin, u, v } => {
                let o = *origin + offset;
                (vec![o, o + *u, o + *u + *v, o + *v], square)
            }
            WallShape::Mesh(mesh) => (mesh.vertices.iter().map(|v| *v + offset).collect(), mesh.triangles.clone()),
        }
    }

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
    /// Time from which the wall is gone, s.
    pub remove_at: Option<f64>,
}

impl Wall {
    /// The wall still stands at time `t`.
    #[inline]
    pub fn stands_at(&self, t: f64) -> bool {
        self.remove_at.is_none_or(|r| t < r)
    }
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

    /// A roof: two faces rising to the ridge x = 0 (a convex edge), wound facing up.
    fn roof() -> TriMesh {
        let (a, b) = (DVec3::new(0.0, 0.0, 1.0), DVec3::new(0.0, 1.0, 1.0));
        TriMesh::weld(&[[DVec3::new(-1.0, 0.0, 0.0), a, b], [a, DVec3::new(1.0, 0.0, 0.0), b]])
    }

    #[test]
    fn the_ridge_pseudo_normal_is_the_mean_of_its_faces_and_the_rim_has_none() {
        let m = roof();
        assert_eq!(m.winding_conflict(), None);
        let s = 0.5f64.sqrt();
        assert!((m.face_normal(0) - DVec3::new(-s, 0.0, s)).length() < 1e-15);
        assert!((m.face_normal(1) - DVec3::new(s, 0.0, s)).length() < 1e-15);
        // Ridge = welded vertices 1 and 2 (a, b); every other edge is on the rim.
        assert!((m.edge_normal(1, 2).unwrap() - DVec3::Z).length() < 1e-15);
        assert_eq!(m.edge_normal(0, 1), None);
        assert!((0..4).all(|v| m.vertex_normal(v).is_none()), "all four vertices are on the rim");
        let (mean, area) = m.mean_normal();
        assert!((mean - DVec3::new(0.0, 0.0, s)).length() < 1e-15 && (area - 2f64.sqrt()).abs() < 1e-15);
        let f = m.clone().flipped();
        assert_eq!((&f.vertices, &f.triangles), (&m.vertices, &m.triangles), "a flip keeps the vertex order");
        assert_eq!(f.face_normal(1), -m.face_normal(1));
        assert_eq!(f.edge_normal(1, 2), m.edge_normal(1, 2).map(|n| -n));
    }

    #[test]
    fn a_triangle_wound_against_its_neighbour_is_found() {
        let (a, b) = (DVec3::new(0.0, 0.0, 1.0), DVec3::new(0.0, 1.0, 1.0));
        let m = TriMesh::weld(&[[DVec3::new(-1.0, 0.0, 0.0), a, b], [DVec3::new(1.0, 0.0, 0.0), a, b]]);
        assert_eq!(m.winding_conflict(), Some((0, 1)));
    }
}

/// Displacement of a wall since t = 0 (updated by the drift), m.
#[derive(Component, Clone, Copy, Debug, Default, serde::Serialize, serde::Deserialize)]
pub struct WallOffset(pub DVec3);

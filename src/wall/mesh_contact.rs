//! One sphere against one triangle mesh: every touching triangle reports its closest point,
//! then contacts on a shared edge or vertex are counted once (plain functions, no ECS).
//!
//! Rule: face contacts always count; an edge or vertex contact is dropped when a counted
//! face contact's triangle contains that edge or vertex (the sphere rests on the face and
//! merely grazes its rim), and among edge/vertex contacts on the same welded edge or vertex
//! only the first (lowest triangle index) counts. A sphere on a flat seam or on a convex
//! ridge therefore feels one contact; in a concave valley it feels one per face.

use super::geometry::{closest_point_on_triangle, Feature};
use super::shape::TriMesh;
use glam::DVec3;

/// A welded mesh feature: the identity shared by all triangles that touch it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum MeshFeature {
    /// Interior of triangle t.
    Face(u32),
    /// Edge between two welded vertices (ascending).
    Edge(u32, u32),
    /// A welded vertex.
    Vertex(u32),
}

/// A candidate contact of a sphere with one triangle.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TriangleHit {
    /// Slot of the candidate (index into the caller's candidate list).
    pub slot: usize,
    /// Triangle index.
    pub triangle: u32,
    /// Closest point on the triangle.
    pub point: DVec3,
    /// Feature of the closest point.
    pub feature: MeshFeature,
    /// Whether this contact counts (set by [`dedup_mesh_hits`]).
    pub counts: bool,
}

/// Closest point of `mesh` triangle `t` (shifted by `offset`) to `p`, with its welded feature.
pub fn triangle_hit(mesh: &TriMesh, t: u32, offset: DVec3, p: DVec3) -> (DVec3, MeshFeature) {
    let tri = mesh.triangles[t as usize];
    let v = |k: usize| mesh.vertices[tri[k] as usize] + offset;
    let (q, f) = closest_point_on_triangle(p, v(0), v(1), v(2));
    let feature = match f {
        Feature::Face => MeshFeature::Face(t),
        Feature::Edge(a, b) => {
            let (a, b) = (tri[a as usize], tri[b as usize]);
            MeshFeature::Edge(a.min(b), a.max(b))
        }
        Feature::Vertex(a) => MeshFeature::Vertex(tri[a as usize]),
    };
    (q, feature)
}

/// Marks which hits count (see the module rule). `hits` are in ascending triangle order.
pub fn dedup_mesh_hits(mesh: &TriMesh, hits: &mut [TriangleHit]) {
    for k in 0..hits.len() {
        let counts = match hits[k].feature {
            MeshFeature::Face(_) => true,
            feature => {
                let on_face = hits.iter().any(|h| {
                    matches!(h.feature, MeshFeature::Face(t) if triangle_has(mesh, t, feature))
                });
                let earlier = hits[..k].iter().any(|h| h.feature == feature);
                !on_face && !earlier
            }
        };
        hits[k].counts = counts;
    }
}

fn triangle_has(mesh: &TriMesh, t: u32, feature: MeshFeature) -> bool {
    let tri = mesh.triangles[t as usize];
    match feature {
        MeshFeature::Edge(a, b) => tri.contains(&a) && tri.contains(&b),
        MeshFeature::Vertex(a) => tri.contains(&a),
        MeshFeature::Face(_) => false,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Flat unit square of two triangles sharing the diagonal (0,0)-(1,1), plus a fan.
    fn square() -> TriMesh {
        TriMesh::weld(&[
            [DVec3::new(0.0, 0.0, 0.0), DVec3::new(1.0, 0.0, 0.0), DVec3::new(1.0, 1.0, 0.0)],
            [DVec3::new(0.0, 0.0, 0.0), DVec3::new(1.0, 1.0, 0.0), DVec3::new(0.0, 1.0, 0.0)],
        ])
    }

    fn hits(mesh: &TriMesh, p: DVec3, r: f64) -> Vec<TriangleHit> {
        let mut out: Vec<TriangleHit> = (0..mesh.triangles.len() as u32)
            .filter_map(|t| {
                let (point, feature) = triangle_hit(mesh, t, DVec3::ZERO, p);
                (point.distance(p) < r).then_some(TriangleHit { slot: t as usize, triangle: t, point, feature, counts: false })
            })
            .collect();
        dedup_mesh_hits(mesh, &mut out);
        out
    }

    #[test]
    fn sphere_on_a_seam_counts_once() {
        let m = square();
        let h = hits(&m, DVec3::new(0.5, 0.5, 0.05), 0.1);
        assert_eq!(h.len(), 2);
        assert_eq!(h.iter().filter(|h| h.counts).count(), 1);
    }

    #[test]
    fn sphere_near_a_seam_counts_only_its_face() {
        let m = square();
        let h = hits(&m, DVec3::new(0.55, 0.5, 0.05), 0.1);
        assert_eq!(h.len(), 2, "both triangles are within reach");
        let counted: Vec<_> = h.iter().filter(|h| h.counts).collect();
        assert_eq!(counted.len(), 1);
        assert!(matches!(counted[0].feature, MeshFeature::Face(0)));
    }

    #[test]
    fn shared_vertex_counts_once() {
        // Six triangles around the origin, sphere just above the shared vertex's outside.
        let mut soup = Vec::new();
        for k in 0..6 {
            let a = k as f64 * std::f64::consts::PI / 3.0;
            let b = (k + 1) as f64 * std::f64::consts::PI / 3.0;
            soup.push([DVec3::ZERO, DVec3::new(a.cos(), a.sin(), -0.3), DVec3::new(b.cos(), b.sin(), -0.3)]);
        }
        let m = TriMesh::weld(&soup);
        let h = hits(&m, DVec3::new(0.0, 0.0, 0.05), 0.1);
        assert_eq!(h.len(), 6);
        assert_eq!(h.iter().filter(|h| h.counts).count(), 1);
    }

    #[test]
    fn concave_valley_counts_both_faces() {
        let m = TriMesh::weld(&[
            [DVec3::new(0.0, 0.0, 0.0), DVec3::new(0.0, 1.0, 0.0), DVec3::new(-1.0, 0.0, 1.0)],
            [DVec3::new(0.0, 0.0, 0.0), DVec3::new(1.0, 0.0, 1.0), DVec3::new(0.0, 1.0, 0.0)],
        ]);
        let h = hits(&m, DVec3::new(0.0, 0.5, 0.12), 0.1);
        assert_eq!(h.iter().filter(|h| h.counts && matches!(h.feature, MeshFeature::Face(_))).count(), 2);
    }
}

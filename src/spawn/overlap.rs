//! Checked initial states: spheres created overlapping each other or a wall would be
//! catapulted apart by the Hertz force of that overlap at the first step (hundreds of m/s
//! from a 50 % overlap). Plain functions, no ECS: the scene uses them on the batches due at
//! t = 0, the Spawn stage on every later batch against the particles already there.
//!
//! An overlap counts when it is deeper than `tolerance` × the smaller radius (the particle's
//! for a wall). Pairs that are bonded (by their generator or by an auto-bonding rule) are
//! exempt: nets and cables overlap their neighbours by design. So are pairs that cannot
//! push each other (two immovable particles; an immovable particle and a wall).

use crate::bond::auto_bond::{auto_bond_pairs, AutoBond};
use crate::wall::geometry::{closest_point_on_triangle, rectangle_hit, Feature};
use crate::wall::WallShape;
use glam::DVec3;
use rustc_hash::FxHashSet;

/// Default overlap tolerance: 1 % of the smaller radius.
pub const DEFAULT_TOLERANCE: f64 = 0.01;

/// A sphere as the check sees it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sphere {
    /// Centre, m.
    pub x: DVec3,
    /// Radius, m.
    pub r: f64,
    /// Whether forces move it (free particles).
    pub free: bool,
}

/// The first overlap found.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Overlap {
    /// Spheres `a` < `b` overlap by `depth` metres.
    Pair {
        /// Index of the first sphere.
        a: usize,
        /// Index of the second sphere.
        b: usize,
        /// Overlap r_a + r_b − |x_a − x_b|, m.
        depth: f64,
    },
    /// Sphere `p` overlaps wall `wall` by `depth` metres.
    Wall {
        /// Index of the sphere.
        p: usize,
        /// Index of the wall.
        wall: usize,
        /// Overlap, m (r − distance to the surface; for a plane, past it counts in full).
        depth: f64,
    },
}

/// Pairs that may overlap when spheres appear at time `t`: bonded by their generator
/// (`bonds`, as sphere indices) or by an auto-bonding rule that fires at that very time (a
/// rule that fired earlier never bonds them; one that fires later comes after the overlap
/// has pushed them apart).
pub fn bonded_pairs(bonds: impl Iterator<Item = (u32, u32)>, rules: &[AutoBond], t: f64, x: &[DVec3], materials: &[u16]) -> FxHashSet<(u32, u32)> {
    let mut pairs: FxHashSet<(u32, u32)> = bonds.map(|(i, j)| (i.min(j), i.max(j))).collect();
    for rule in rules.iter().filter(|r| (r.at - t).abs() <= 1e-12 * t.max(1.0)) {
        pairs.extend(auto_bond_pairs(rule, x, materials));
    }
    pairs
}

/// The deepest pair overlap among spheres `first_new..` and between them and the spheres
/// before (which are already in the world), or `None`.
pub fn pair_overlap(spheres: &[Sphere], first_new: usize, bonded: &FxHashSet<(u32, u32)>, tolerance: f64) -> Option<Overlap> {
    let x: Vec<DVec3> = spheres.iter().map(|s| s.x).collect();
    let r: Vec<f64> = spheres.iter().map(|s| s.r).collect();
    let r_min = r.iter().copied().fold(f64::INFINITY, f64::min);
    let mut worst: Option<Overlap> = None;
    for [i, j] in crate::broad_phase::grid::find_pairs(&x, &r, 0.0, r_min) {
        let (a, b) = (i.min(j) as usize, i.max(j) as usize);
        let (sa, sb) = (spheres[a], spheres[b]);
        if b < first_new || !(sa.free || sb.free) || bonded.contains(&(a as u32, b as u32)) {
            continue;
        }
        let depth = sa.r + sb.r - sa.x.distance(sb.x);
        if depth > tolerance * sa.r.min(sb.r) && worst.is_none_or(|w| matches!(w, Overlap::Pair { depth: d, .. } if depth > d)) {
            worst = Some(Overlap::Pair { a, b, depth });
        }
    }
    worst
}

/// Overlap of a sphere (centre `x`, radius `r`) with a wall shifted by `offset`, as the
/// contact will see it: r − distance in front of the surface; behind a plane, or behind a
/// rectangle's or triangle's face within the contact band, r + distance (walls are
/// one-sided: such a centre is pushed out through the face).
pub fn wall_depth(shape: &WallShape, offset: DVec3, x: DVec3, r: f64) -> f64 {
    let depth = |q: DVec3, on_face: bool, normal: DVec3| {
        let d = q.distance(x);
        if d >= r {
            r - d
        } else if on_face && (x - q).dot(normal) < 0.0 {
            r + d
        } else {
            r - d
        }
    };
    match shape {
        WallShape::Plane { point, normal } => r - (x - (*point + offset)).dot(*normal),
        WallShape::Rectangle { origin, u, v } => {
            let (q, on_face) = rectangle_hit(x, *origin + offset, *u, *v);
            depth(q, on_face, u.cross(*v))
        }
        WallShape::Mesh(mesh) => (0..mesh.triangles.len() as u32)
            .map(|t| {
                let [a, b, c] = mesh.triangles[t as usize].map(|k| mesh.vertices[k as usize] + offset);
                let (q, feature) = closest_point_on_triangle(x, a, b, c);
                depth(q, feature == Feature::Face, mesh.face_normal(t))
            })
            .fold(f64::NEG_INFINITY, f64::max),
    }
}

/// The deepest overlap of a free sphere `first_new..` with a wall, or `None`.
pub fn wall_overlap(spheres: &[Sphere], first_new: usize, walls: &[(&WallShape, DVec3)], tolerance: f64) -> Option<Overlap> {
    let mut worst: Option<Overlap> = None;
    for (p, s) in spheres.iter().enumerate().skip(first_new).filter(|(_, s)| s.free) {
        for (w, (shape, offset)) in walls.iter().enumerate() {
            let depth = wall_depth(shape, *offset, s.x, s.r);
            if depth > tolerance * s.r && worst.is_none_or(|o| matches!(o, Overlap::Wall { depth: d, .. } if depth > d)) {
                worst = Some(Overlap::Wall { p, wall: w, depth });
            }
        }
    }
    worst
}

#[cfg(test)]
mod tests {
    use super::*;

    fn free(x: f64, r: f64) -> Sphere {
        Sphere { x: DVec3::new(x, 0.0, 0.0), r, free: true }
    }

    #[test]
    fn the_deepest_new_pair_is_found_and_bonded_pairs_are_exempt() {
        let s = [free(0.0, 0.1), free(0.19, 0.1), free(0.5, 0.1), free(0.55, 0.1)];
        let none = FxHashSet::default();
        assert_eq!(pair_overlap(&s, 0, &none, 0.01), Some(Overlap::Pair { a: 2, b: 3, depth: 0.2 - 0.05000000000000004 }));
        // Only pairs with a new sphere (index ≥ 3) count.
        assert!(matches!(pair_overlap(&s, 3, &none, 0.01), Some(Overlap::Pair { a: 2, b: 3, .. })));
        let bonded: FxHashSet<(u32, u32)> = [(2, 3)].into_iter().collect();
        assert!(matches!(pair_overlap(&s, 0, &bonded, 0.01), Some(Overlap::Pair { a: 0, b: 1, .. })));
        // 0.01 m of overlap is 10 % of the radius: within a 20 % tolerance.
        assert_eq!(pair_overlap(&s, 0, &bonded, 0.2), None);
    }

    #[test]
    fn spheres_straddling_or_behind_walls_overlap_them() {
        let plane = WallShape::Plane { point: DVec3::ZERO, normal: DVec3::X };
        let rect = WallShape::Rectangle { origin: DVec3::new(1.0, -1.0, -1.0), u: DVec3::Y * 2.0, v: DVec3::Z * 2.0 };
        let walls = [(&plane, DVec3::ZERO), (&rect, DVec3::ZERO)];
        // Behind the plane: the overlap is the radius plus the distance behind.
        assert_eq!(wall_overlap(&[free(-0.05, 0.1)], 0, &walls, 0.01), Some(Overlap::Wall { p: 0, wall: 0, depth: 0.15000000000000002 }));
        // Centred on the rectangle: overlap = radius; 0.05 behind its face (u × v = +x):
        // the radius plus that depth, as the one-sided contact will push it.
        assert_eq!(wall_overlap(&[free(1.0, 0.1)], 0, &walls, 0.01), Some(Overlap::Wall { p: 0, wall: 1, depth: 0.1 }));
        assert!(matches!(wall_overlap(&[free(0.95, 0.1)], 0, &walls, 0.01), Some(Overlap::Wall { wall: 1, depth, .. }) if (depth - 0.15).abs() < 1e-12));
        assert!(matches!(wall_overlap(&[free(1.05, 0.1)], 0, &walls, 0.01), Some(Overlap::Wall { wall: 1, depth, .. }) if (depth - 0.05).abs() < 1e-12));
        assert_eq!(wall_overlap(&[free(0.5, 0.1)], 0, &walls, 0.01), None);
        // An immovable sphere in a wall feels no force: not an overlap.
        assert_eq!(wall_overlap(&[Sphere { free: false, ..free(1.0, 0.1) }], 0, &walls, 0.01), None);
    }
}

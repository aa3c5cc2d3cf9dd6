//! Closest points between a sphere centre and wall primitives (plain geometry, no ECS).

use glam::DVec3;

/// Which feature of a triangle holds the closest point.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Feature {
    /// The interior of the face.
    Face,
    /// An edge, by its two vertex numbers (0, 1, 2) in the triangle, ascending.
    Edge(u8, u8),
    /// A vertex (0, 1, 2).
    Vertex(u8),
}

/// Closest point of triangle (a, b, c) to `p`, and the feature it lies on
/// (Ericson, Real-Time Collision Detection, §5.1.5).
pub fn closest_point_on_triangle(p: DVec3, a: DVec3, b: DVec3, c: DVec3) -> (DVec3, Feature) {
    let ab = b - a;
    let ac = c - a;
    let ap = p - a;
    let d1 = ab.dot(ap);
    let d2 = ac.dot(ap);
    if d1 <= 0.0 && d2 <= 0.0 {
        return (a, Feature::Vertex(0));
    }
    let bp = p - b;
    let d3 = ab.dot(bp);
    let d4 = ac.dot(bp);
    if d3 >= 0.0 && d4 <= d3 {
        return (b, Feature::Vertex(1));
    }
    let vc = d1 * d4 - d3 * d2;
    if vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0 {
        let v = d1 / (d1 - d3);
        return (a + v * ab, Feature::Edge(0, 1));
    }
    let cp = p - c;
    let d5 = ab.dot(cp);
    let d6 = ac.dot(cp);
    if d6 >= 0.0 && d5 <= d6 {
        return (c, Feature::Vertex(2));
    }
    let vb = d5 * d2 - d1 * d6;
    if vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0 {
        let w = d2 / (d2 - d6);
        return (a + w * ac, Feature::Edge(0, 2));
    }
    let va = d3 * d6 - d5 * d4;
    if va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0 {
        let w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
        return (b + w * (c - b), Feature::Edge(1, 2));
    }
    let denom = 1.0 / (va + vb + vc);
    let v = vb * denom;
    let w = vc * denom;
    (a + ab * v + ac * w, Feature::Face)
}

/// Closest point of the rectangle origin + s u + t v (0 ≤ s, t ≤ 1) to `p`.
pub fn closest_point_on_rectangle(p: DVec3, origin: DVec3, u: DVec3, v: DVec3) -> DVec3 {
    rectangle_hit(p, origin, u, v).0
}

/// Closest point of the rectangle to `p`, and whether it is p's projection (inside the
/// face, not clamped to its rim).
pub fn rectangle_hit(p: DVec3, origin: DVec3, u: DVec3, v: DVec3) -> (DVec3, bool) {
    let d = p - origin;
    let (s, t) = (d.dot(u) / u.length_squared(), d.dot(v) / v.length_squared());
    let inside = (0.0..=1.0).contains(&s) && (0.0..=1.0).contains(&t);
    (origin + s.clamp(0.0, 1.0) * u + t.clamp(0.0, 1.0) * v, inside)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn triangle_regions() {
        let (a, b, c) = (DVec3::ZERO, DVec3::X, DVec3::Y);
        let (q, f) = closest_point_on_triangle(DVec3::new(0.2, 0.2, 1.0), a, b, c);
        assert!((q - DVec3::new(0.2, 0.2, 0.0)).length() < 1e-15 && f == Feature::Face);
        assert_eq!(closest_point_on_triangle(DVec3::new(-1.0, -1.0, 0.5), a, b, c).1, Feature::Vertex(0));
        assert_eq!(closest_point_on_triangle(DVec3::new(2.0, -0.1, 0.0), a, b, c).1, Feature::Vertex(1));
        let (q, f) = closest_point_on_triangle(DVec3::new(0.5, -1.0, 0.3), a, b, c);
        assert_eq!((q, f), (DVec3::new(0.5, 0.0, 0.0), Feature::Edge(0, 1)));
        let (q, f) = closest_point_on_triangle(DVec3::new(1.0, 1.0, 0.0), a, b, c);
        assert_eq!(f, Feature::Edge(1, 2));
        assert!((q - DVec3::new(0.5, 0.5, 0.0)).length() < 1e-15);
        assert_eq!(closest_point_on_triangle(DVec3::new(-0.5, 0.5, 0.0), a, b, c).1, Feature::Edge(0, 2));
    }

    #[test]
    fn rectangle_clamps() {
        let q = closest_point_on_rectangle(DVec3::new(3.0, 0.5, 2.0), DVec3::ZERO, DVec3::X, DVec3::Y);
        assert_eq!(q, DVec3::new(1.0, 0.5, 0.0));
        assert_eq!(rectangle_hit(DVec3::new(0.3, 0.5, -2.0), DVec3::ZERO, DVec3::X, DVec3::Y), (DVec3::new(0.3, 0.5, 0.0), true));
        assert!(!rectangle_hit(DVec3::new(3.0, 0.5, 2.0), DVec3::ZERO, DVec3::X, DVec3::Y).1);
    }
}

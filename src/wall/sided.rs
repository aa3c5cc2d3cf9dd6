//! One-sided wall contacts: a wall is the face of a solid, so a sphere whose centre is
//! behind the face is pushed back out along the face normal, never through (plain
//! functions, no ECS; used by [`super::WallContactPlugin`]).
//!
//! The contact normal n points from the particle towards the wall; the force on the
//! particle is along −n. For a closest point q on the wall and the centre x:
//!
//! - in front of the surface at q (or on it): n = (q − x)/|q − x|, δ = r − |q − x|, the
//!   usual sphere–point contact (bit for bit what a two-sided wall computes);
//! - behind it: n = −N, δ = r + |q − x|, with N the outward normal of the surface at q.
//!   The normal never flips, and the overlap keeps growing with the depth, so a sphere
//!   pushed past the face is pushed back harder instead of being expelled out of the back.
//!
//! N is the face normal when q lies inside a face; on an edge or vertex shared all round
//! by faces it is the edge's or vertex's pseudo-normal (the mean of the two faces' normals;
//! the angle-weighted mean at a vertex, Bærentzen & Aanæs 2005), whose sign tells in front
//! from behind on convex ridges and concave valleys alike. A sphere in front of a convex
//! ridge touches the ridge line with the usual normal; one sunk into a concave valley feels
//! each face push it out along that face's normal (`mesh_contact` counts both faces).
//!
//! On the open rim of a surface (a rectangle's boundary, a mesh edge with one triangle)
//! there is no behind: the contact is two-sided, as around any edge, so a sphere may round
//! the top edge of a barrier. Once its centre is behind a face (its projection inside the
//! face) it is inside the wall's solid, whichever way it came, and is pushed out through
//! the front with δ > r. A contact that grew from the front passes the stop depth of the
//! penetration monitor (a fraction of r, see [`super::penetration`]) long before, so such a
//! sphere arrived from behind (or was created there): the run stops and says so. A thin
//! sheet that particles reach from both sides is two walls at least one radius apart, or a
//! closed mesh around its thickness.

use glam::DVec3;

/// Contact normal (particle → wall) and overlap of a sphere (centre `x`, radius `r`) with
/// the closest point `q` of a wall element, if touching. `outward` is the unit outward
/// normal of the surface at q (`None` on an open rim: two-sided there); `fallback` is the
/// element's face normal, for a centre exactly on the surface.
pub fn sided_contact(q: DVec3, x: DVec3, r: f64, outward: Option<DVec3>, fallback: DVec3) -> Option<(DVec3, f64)> {
    let d = q - x;
    let dist = d.length();
    if dist >= r {
        return None;
    }
    match outward {
        // d · N > 0: q lies beyond x along the outward normal, the centre is behind.
        Some(n) if d.dot(n) > 0.0 => Some((-n, r + dist)),
        _ => {
            let n = if dist > 0.0 { d / dist } else { -fallback };
            Some((n, r - dist))
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const UP: DVec3 = DVec3::Z;

    #[test]
    fn in_front_is_the_usual_contact() {
        let (n, delta) = sided_contact(DVec3::ZERO, DVec3::new(0.0, 0.0, 0.008), 0.01, Some(UP), UP).unwrap();
        assert_eq!(n, -UP);
        assert!((delta - 0.002).abs() < 1e-15);
        assert_eq!(sided_contact(DVec3::ZERO, DVec3::new(0.0, 0.0, 0.01), 0.01, Some(UP), UP), None);
    }

    #[test]
    fn behind_the_face_pushes_out_along_its_normal_harder_with_depth() {
        let (n, delta) = sided_contact(DVec3::ZERO, DVec3::new(0.0, 0.0, -0.003), 0.01, Some(UP), UP).unwrap();
        assert_eq!(n, -UP, "the force on the particle (along −n) points out of the front");
        assert!((delta - 0.013).abs() < 1e-15);
        // Continuous through the face: at the face itself δ = r from both sides.
        let at = |z: f64| sided_contact(DVec3::ZERO, DVec3::new(0.0, 0.0, z), 0.01, Some(UP), UP).unwrap();
        assert!((at(1e-12).1 - 0.01).abs() < 1e-11 && (at(-1e-12).1 - 0.01).abs() < 1e-11);
        assert_eq!(at(0.0), (-UP, 0.01));
    }

    #[test]
    fn an_open_rim_is_two_sided() {
        // The top edge of a sheet in the plane x = 0 facing +x, the sphere behind and above.
        let x = DVec3::new(-0.004, 0.0, 0.005);
        let (n, delta) = sided_contact(DVec3::ZERO, x, 0.01, None, DVec3::X).unwrap();
        assert!((n - (-x / x.length())).length() < 1e-15);
        assert!((delta - (0.01 - x.length())).abs() < 1e-15);
    }
}

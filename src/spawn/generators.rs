//! Particle layouts: where a generator puts its spheres (plain functions, no ECS).

use glam::DVec3;
use rustc_hash::FxHashMap;

/// One sphere to be spawned.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Placed {
    /// Centre, m.
    pub position: DVec3,
    /// Radius, m.
    pub radius: f64,
    /// Initial velocity, m/s.
    pub velocity: DVec3,
    /// Initial angular velocity, rad/s.
    pub angular_velocity: DVec3,
}

impl Placed {
    /// A sphere at rest.
    pub fn at(position: DVec3, radius: f64) -> Self {
        Self { position, radius, velocity: DVec3::ZERO, angular_velocity: DVec3::ZERO }
    }
}

/// Simple cubic lattice, x fastest.
pub fn lattice(radius: f64, origin: DVec3, spacing: DVec3, count: (u32, u32, u32), axes: Option<(DVec3, DVec3)>) -> Vec<Placed> {
    let (a, b) = axes.unwrap_or((DVec3::X, DVec3::Y));
    let a = a.normalize();
    let b = (b - b.dot(a) * a).normalize();
    let c = a.cross(b);
    let mut out = Vec::with_capacity(count.0 as usize * count.1 as usize * count.2 as usize);
    for k in 0..count.2 {
        for j in 0..count.1 {
            for i in 0..count.0 {
                let offset = i as f64 * spacing.x * a + j as f64 * spacing.y * b + k as f64 * spacing.z * c;
                out.push(Placed::at(origin + offset, radius));
            }
        }
    }
    out
}

/// Spheres along a polyline at (about) the given centre spacing, the first on the first
/// point and the last on the last; each segment is divided evenly. Returns the spheres and
/// the consecutive pairs to bond.
pub fn cable(points: &[DVec3], radius: f64, spacing: f64) -> (Vec<Placed>, Vec<(u32, u32)>) {
    let mut out = vec![Placed::at(points[0], radius)];
    for seg in points.windows(2) {
        let n = ((seg[1] - seg[0]).length() / spacing).round().max(1.0) as usize;
        for k in 1..=n {
            out.push(Placed::at(seg[0].lerp(seg[1], k as f64 / n as f64), radius));
        }
    }
    let bonds = (1..out.len() as u32).map(|k| (k - 1, k)).collect();
    (out, bonds)
}

/// A net of wires: spheres along wires parallel to `u` and `v`, `opening` apart, bonded
/// to their neighbours along each wire, sharing the sphere where two wires cross. The net
/// is the trapezoid with the edge `origin` + [0, extent.0] u at v = 0 and, at v = extent.1,
/// an edge `top_width` long centred above it (a parallelogram when `top_width` is
/// extent.0). `opening` must be a whole multiple of `spacing` (checked by the caller).
/// Returns the spheres, the bonds along the wires, and for each sphere whether it lies on
/// a side edge (the ends of the wires along u, and the ends of wires along v on a slanted
/// side) and whether on the bottom or top edge.
pub fn net(origin: DVec3, u: DVec3, v: DVec3, extent: (f64, f64), top_width: f64, opening: f64, spacing: f64, radius: f64) -> (Vec<Placed>, Vec<(u32, u32)>, Vec<(bool, bool)>) {
    let per_opening = (opening / spacing).round() as i64;
    let n_u = (extent.0 / spacing).round() as i64; // sphere steps along u at v = 0
    let n_v = (extent.1 / spacing).round() as i64;
    // Each side leans out by `lean` steps along u per step along v.
    let lean = 0.5 * (top_width - extent.0) / spacing / n_v as f64;
    let eps = 1e-9;
    let lo = |b: i64| (-lean * b as f64 - eps).ceil() as i64;
    let hi = |b: i64| (n_u as f64 + lean * b as f64 + eps).floor() as i64;
    let mut index: FxHashMap<(i64, i64), u32> = FxHashMap::default();
    let mut spheres = Vec::new();
    let mut edges = Vec::new();
    let mut node = |a: i64, b: i64, spheres: &mut Vec<Placed>, edges: &mut Vec<(bool, bool)>| -> u32 {
        *index.entry((a, b)).or_insert_with(|| {
            spheres.push(Placed::at(origin + u * (a as f64 * spacing) + v * (b as f64 * spacing), radius));
            edges.push((a == lo(b) || a == hi(b), b == 0 || b == n_v));
            (spheres.len() - 1) as u32
        })
    };
    let mut bonds = Vec::new();
    // Wires along u at b = 0, per_opening, ...; wires along v at a = 0, ±per_opening, ...
    for b in (0..=n_v).step_by(per_opening as usize) {
        for a in lo(b)..hi(b) {
            let (p, q) = (node(a, b, &mut spheres, &mut edges), node(a + 1, b, &mut spheres, &mut edges));
            bonds.push((p, q));
        }
    }
    let reach = lo(n_v).min(0).abs().max(hi(n_v) - n_u);
    let first_wire = -(reach / per_opening) * per_opening;
    for a in (first_wire..=n_u + reach).step_by(per_opening as usize) {
        let inside = |b: i64| lo(b) <= a && a <= hi(b);
        for b in 0..n_v {
            if inside(b) && inside(b + 1) {
                let (p, q) = (node(a, b, &mut spheres, &mut edges), node(a, b + 1, &mut spheres, &mut edges));
                bonds.push((p, q));
            }
        }
    }
    (spheres, bonds, edges)
}

/// `count` spheres evenly on a circle of radius `ring_radius` about `center`, in the plane
/// perpendicular to `axis` (the study's end fixing: a ring of fixed particles around a
/// cable end).
pub fn ring(center: DVec3, axis: DVec3, ring_radius: f64, radius: f64, count: u32) -> Vec<Placed> {
    let a = axis.normalize();
    let e1 = a.any_orthonormal_vector();
    let e2 = a.cross(e1);
    (0..count)
        .map(|k| {
            let phi = std::f64::consts::TAU * k as f64 / count as f64;
            Placed::at(center + ring_radius * (phi.cos() * e1 + phi.sin() * e2), radius)
        })
        .collect()
}

/// A displacement of up to `size` along each axis, the same for the same (seed, id): the
/// perturbation of one particle of an ensemble member.
pub fn jitter(seed: u64, id: u32, size: f64) -> DVec3 {
    let mut rng = SplitMix64(seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) ^ u64::from(id));
    let mut u = || 2.0 * rng.next_f64() - 1.0;
    DVec3::new(u(), u(), u()) * size
}

/// SplitMix64: a tiny, well-mixed generator; the seed fully determines the packing.
struct SplitMix64(u64);

impl SplitMix64 {
    fn next_f64(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^= z >> 31;
        (z >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// Random sequential addition of non-overlapping spheres fully inside the box [min, max].
/// Gives up after 1000 × count attempts with a message saying how many fitted.
pub fn random_box(radius_min: f64, radius_max: f64, count: u32, min: DVec3, max: DVec3, seed: u64) -> Result<Vec<Placed>, String> {
    let mut rng = SplitMix64(seed);
    let cell = 2.0 * radius_max;
    let key = |x: DVec3| ((x.x / cell).floor() as i64, (x.y / cell).floor() as i64, (x.z / cell).floor() as i64);
    let mut grid: FxHashMap<(i64, i64, i64), Vec<u32>> = FxHashMap::default();
    let mut out: Vec<Placed> = Vec::with_capacity(count as usize);
    let max_attempts = 1000 * count as u64;
    let mut attempts = 0u64;
    while out.len() < count as usize {
        attempts += 1;
        if attempts > max_attempts {
            return Err(format!(
                "only {} of {count} spheres fit without overlap after {max_attempts} attempts; enlarge the box or lower the count",
                out.len()
            ));
        }
        let r = radius_min + (radius_max - radius_min) * rng.next_f64();
        let lo = min + DVec3::splat(r);
        let hi = max - DVec3::splat(r);
        let x = lo + (hi - lo) * DVec3::new(rng.next_f64(), rng.next_f64(), rng.next_f64());
        let c = key(x);
        let overlaps = (-1..=1).any(|dz| {
            (-1..=1).any(|dy| {
                (-1..=1).any(|dx| {
                    grid.get(&(c.0 + dx, c.1 + dy, c.2 + dz)).is_some_and(|list| {
                        list.iter().any(|&k| {
                            let o = &out[k as usize];
                            o.position.distance_squared(x) < (o.radius + r).powi(2)
                        })
                    })
                })
            })
        });
        if !overlaps {
            grid.entry(c).or_default().push(out.len() as u32);
            out.push(Placed::at(x, r));
        }
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lattice_positions() {
        let p = lattice(0.1, DVec3::new(0.6, 0.155, 0.11), DVec3::splat(0.21), (25, 20, 20), None);
        assert_eq!(p.len(), 10_000);
        assert_eq!(p[1].position, DVec3::new(0.6 + 0.21, 0.155, 0.11));
        assert!((p[9999].position - DVec3::new(0.6 + 24.0 * 0.21, 0.155 + 19.0 * 0.21, 0.11 + 19.0 * 0.21)).length() < 1e-12);
    }

    /// Rows down a 40° slope: every layer k lies in a plane parallel to the slope, k
    /// spacings above it along the slope's normal, and the (not quite perpendicular) second
    /// axis is straightened.
    #[test]
    fn lattice_rows_follow_given_axes() {
        let (s, c) = (40f64.to_radians().sin(), 40f64.to_radians().cos());
        let down = DVec3::new(c, 0.0, -s);
        let p = lattice(0.1, DVec3::ZERO, DVec3::splat(0.2), (3, 4, 5), Some((down, DVec3::Y + 0.3 * down)));
        let normal = DVec3::new(s, 0.0, c);
        for (n, q) in p.iter().enumerate() {
            let (i, j, k) = (n % 3, n / 3 % 4, n / 12);
            assert!((q.position.dot(normal) - 0.2 * k as f64).abs() < 1e-12, "sphere {n}: height above the slope");
            assert!((q.position.dot(down) - 0.2 * i as f64).abs() < 1e-12 && (q.position.y - 0.2 * j as f64).abs() < 1e-12);
        }
    }

    #[test]
    fn cable_spacing_and_bonds() {
        let (p, b) = cable(&[DVec3::ZERO, DVec3::new(1.0, 0.0, 0.0), DVec3::new(1.0, 0.4, 0.0)], 0.02, 0.04);
        assert_eq!(p.len(), 1 + 25 + 10);
        assert_eq!(b.len(), p.len() - 1);
        assert!((p[25].position - DVec3::new(1.0, 0.0, 0.0)).length() < 1e-12);
        assert!((p[1].position.x - 0.04).abs() < 1e-12);
    }

    #[test]
    fn net_of_touching_spheres_is_a_grid() {
        let (p, b, edges) = net(DVec3::ZERO, DVec3::X, DVec3::Y, (1.98, 1.98), 1.98, 0.02, 0.02, 0.01);
        assert_eq!(p.len(), 10_000);
        assert_eq!(b.len(), 19_800);
        assert_eq!(edges.iter().filter(|(side, end)| *side || *end).count(), 396);
        assert_eq!(edges.iter().filter(|(side, _)| *side).count(), 200);
        // A 0.3 m opening of 0.02 m spheres: 2 × 2 cells of 15 steps share their crossings.
        let (p, b, _) = net(DVec3::ZERO, DVec3::X, DVec3::Z, (0.6, 0.6), 0.6, 0.3, 0.02, 0.01);
        assert_eq!(b.len(), 2 * 3 * 30);
        assert_eq!(p.len(), 3 * 31 + 3 * 31 - 9);
    }

    #[test]
    fn trapezoidal_net_widens_to_its_top_width() {
        // 0.6 m at the bottom, 1.2 m at the top 0.6 m higher: each side leans 0.3 m.
        let (p, b, edges) = net(DVec3::ZERO, DVec3::X, DVec3::Z, (0.6, 0.6), 1.2, 0.3, 0.02, 0.01);
        let (lo, hi) = p.iter().fold((f64::MAX, f64::MIN), |(lo, hi), s| (lo.min(s.position.x), hi.max(s.position.x)));
        assert!((lo + 0.3).abs() < 1e-12 && (hi - 0.9).abs() < 1e-12, "top edge from −0.3 to 0.9: {lo} {hi}");
        for s in &p {
            let half = 0.3 + 0.5 * s.position.z + 1e-9; // half-width at height z about x = 0.3
            assert!((s.position.x - 0.3).abs() <= half, "{:?} outside the trapezoid", s.position);
        }
        // Wires along x at z = 0, 0.3, 0.6 (the middle one on whole steps: −0.14 … 0.74) and
        // along z at x = 0, 0.3, 0.6 (those at −0.3 and 0.9 only touch the top corners).
        let along_x = 30 + 44 + 60;
        assert_eq!(b.len() - along_x, 3 * 30);
        for (k, s) in p.iter().enumerate() {
            let half = 0.3 + 0.5 * s.position.z;
            let at_side = ((s.position.x - 0.3).abs() - half).abs() < 0.02;
            assert!(!edges[k].0 || at_side, "side flag only at the slanted sides: {:?}", s.position);
        }
    }

    #[test]
    fn ring_is_perpendicular_to_its_axis() {
        let c = DVec3::new(1.0, 2.0, 3.0);
        let p = ring(c, DVec3::new(0.0, 0.0, 2.0), 0.04, 0.02, 6);
        assert_eq!(p.len(), 6);
        for s in &p {
            assert!(((s.position - c).length() - 0.04).abs() < 1e-15 && (s.position.z - 3.0).abs() < 1e-15);
        }
    }

    #[test]
    fn random_box_has_no_overlap_and_is_reproducible() {
        let a = random_box(0.01, 0.02, 300, DVec3::ZERO, DVec3::splat(0.4), 7).unwrap();
        let b = random_box(0.01, 0.02, 300, DVec3::ZERO, DVec3::splat(0.4), 7).unwrap();
        assert_eq!(a, b);
        for i in 0..a.len() {
            assert!(a[i].position.min_element() >= a[i].radius && a[i].position.max_element() <= 0.4 - a[i].radius);
            for j in i + 1..a.len() {
                assert!(a[i].position.distance(a[j].position) >= a[i].radius + a[j].radius);
            }
        }
        assert!(random_box(0.1, 0.1, 1000, DVec3::ZERO, DVec3::splat(0.4), 1).is_err());
    }
}

//! The particle budget: how many spheres a layout will make, counted from its numbers
//! before anything is allocated, against `solver.max_particles`.

use super::config::Layout;
use crate::world::error::ScenarioError;
use crate::world::locate::{At, Source};

/// Default of `solver.max_particles`: what a 24 GiB machine holds with room to spare
/// (15 GiB at [`BYTES_PER_PARTICLE`]), 300 × the study's 31,729 particles.
pub const DEFAULT_MAX_PARTICLES: u64 = 10_000_000;

/// Memory per particle of a running scene, bytes: the peak RSS of `flexdem run` grew by
/// 1.05 kB per particle from scenarios/slope10k.ron to the same slope with 100,000 spheres
/// (a lattice, 300 steps), and was 1.5 kB per particle on scenarios/xiao2019_flexible.ron
/// (bonds, 100 steps); the larger figure is used.
pub const BYTES_PER_PARTICLE: u64 = 1_500;

/// How many spheres a layout will make, computed from its numbers before anything is
/// allocated (an upper bound for nets and cables), saturating instead of wrapping.
pub fn planned_particles(layout: &Layout) -> u64 {
    let steps = |length: f64, spacing: f64| -> u64 {
        let n = (length / spacing).round();
        if n.is_finite() && n >= 0.0 { (n as u64).max(1) } else { u64::MAX }
    };
    match layout {
        Layout::Lattice { count, .. } => (count.0 as u64).saturating_mul(count.1 as u64).saturating_mul(count.2 as u64),
        Layout::RandomBox { count, .. } | Layout::Ring { count, .. } => *count as u64,
        Layout::List(list) => list.len() as u64,
        Layout::Cable { points, radius, spacing, .. } => {
            let spacing = spacing.unwrap_or(2.0 * radius);
            points.windows(2).fold(1u64, |n, w| n.saturating_add(steps(w[0].distance(w[1]), spacing)))
        }
        Layout::Net { extent, opening, radius, spacing, top_width, .. } => {
            let spacing = spacing.unwrap_or(2.0 * radius);
            let along_u = steps(extent.0.max(top_width.unwrap_or(extent.0)), spacing).saturating_add(1);
            let along_v = steps(extent.1, spacing).saturating_add(1);
            let wires = |n: u64| (n / steps(*opening, spacing).max(1)).saturating_add(2);
            wires(along_v).saturating_mul(along_u).saturating_add(wires(along_u).saturating_mul(along_v))
        }
    }
}

/// The particle budget: a located error before a generator that would pass it.
pub fn check_particle_budget(so_far: u64, planned: u64, limit: u64, src: &Source, at: &[At]) -> Result<(), ScenarioError> {
    let total = so_far.saturating_add(planned);
    if total <= limit {
        return Ok(());
    }
    let message = if planned == u64::MAX {
        format!("this generator would create more particles than a 64-bit count holds, above the limit of {limit}")
    } else {
        let gib = total as f64 * BYTES_PER_PARTICLE as f64 / (1u64 << 30) as f64;
        format!(
            "this generator would create {planned} particles ({total} in the scene with those before it), above the limit of {limit}: about {gib:.1} GiB at ~{:.1} kB per particle",
            BYTES_PER_PARTICLE as f64 / 1000.0
        )
    };
    Err(src
        .error_in(at, message)
        .with_hint("check the counts, spacing and extent; raise solver.max_particles if the machine has the memory"))
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::DVec3;

    #[test]
    fn planned_counts_match_the_generators_and_never_wrap() {
        let lattice = Layout::Lattice { radius: 1.0, origin: DVec3::ZERO, spacing: DVec3::ONE, count: (4_000_000, 4_000_000, 4_000_000), axes: None };
        assert_eq!(planned_particles(&lattice), u64::MAX, "4e6³ does not fit in 64 bits: saturates");
        let points = vec![DVec3::ZERO, DVec3::new(1.0, 0.0, 0.0), DVec3::new(1.0, 0.5, 0.0)];
        let (placed, _) = super::super::generators::cable(&points, 0.01, 0.02);
        let cable = Layout::Cable { points, radius: 0.01, spacing: None, bond: String::new() };
        assert_eq!(planned_particles(&cable), placed.len() as u64);
        // The study's net: the bound is above the real count and within a factor 2 of it.
        let (placed, ..) = super::super::generators::net(DVec3::ZERO, DVec3::X, DVec3::Y, (9.9, 4.96), 14.86, 0.3, 0.02, 0.01);
        let net = Layout::Net {
            origin: DVec3::ZERO,
            u: DVec3::X,
            v: DVec3::Y,
            extent: (9.9, 4.96),
            opening: 0.3,
            radius: 0.01,
            spacing: None,
            bond: String::new(),
            top_width: Some(14.86),
            rim: None,
            rim_edges: Default::default(),
        };
        let bound = planned_particles(&net);
        assert!(bound >= placed.len() as u64 && bound < 2 * placed.len() as u64, "bound {bound}, net {}", placed.len());
    }
}

//! What the resolution pipeline learns once and every plugin may read: materials and their
//! pair coefficients, the names of groups and walls, and a summary of the particles the
//! generators place. Each field has one writer in `scenario/resolve.rs`.

use super::material::{InteractionTable, MaterialTable};
use glam::DVec3;

/// Names and sizes of the scene, handed to every plugin's build.
#[derive(Clone, Debug, Default)]
pub struct Index {
    /// Materials of particles and walls.
    pub materials: MaterialTable,
    /// Pair coefficients of every material pair.
    pub interactions: InteractionTable,
    /// Group (generator) names, indexed by `GroupIndex`; 0 is "default".
    pub groups: Vec<String>,
    /// Wall names, in wall order.
    pub walls: Vec<String>,
    /// The particles the generators place.
    pub particles: ParticleSummary,
}

/// Count, size range and extent of the placed particles.
#[derive(Clone, Copy, Debug)]
pub struct ParticleSummary {
    /// How many particles the scene creates (over all batches).
    pub count: usize,
    /// Smallest radius, m (∞ without particles).
    pub r_min: f64,
    /// Largest radius, m (0 without particles).
    pub r_max: f64,
    /// Corners of the box around the initial centres, m (±∞ without particles).
    pub lo: DVec3,
    /// See `lo`.
    pub hi: DVec3,
}

impl ParticleSummary {
    /// Where an infinite plane is drawn: a square centred under the middle of the initial
    /// centres, its half side their largest extent (at least 1 m).
    pub fn plane_square(&self) -> (DVec3, f64) {
        if !self.lo.x.is_finite() {
            return (DVec3::ZERO, 1.0);
        }
        (0.5 * (self.lo + self.hi), (self.hi - self.lo).max_element().max(1.0))
    }
}

impl Default for ParticleSummary {
    fn default() -> Self {
        ParticleSummary { count: 0, r_min: f64::INFINITY, r_max: 0.0, lo: DVec3::INFINITY, hi: DVec3::NEG_INFINITY }
    }
}

impl ParticleSummary {
    /// Adds a particle of radius `r` at `x`.
    pub fn add(&mut self, x: DVec3, r: f64) {
        self.count += 1;
        self.r_min = self.r_min.min(r);
        self.r_max = self.r_max.max(r);
        self.lo = self.lo.min(x);
        self.hi = self.hi.max(x);
    }
}

impl Index {
    /// The group index of a name.
    pub fn group(&self, name: &str) -> Option<u16> {
        self.groups.iter().position(|g| g == name).map(|g| g as u16)
    }
}

//! Broad phase: the Verlet neighbour list over a multi-level cell grid ([`grid`]).
//! Plugin: [`BroadPhasePlugin`].
//!
//! The list holds every pair closer than r_i + r_j + skin and is rebuilt only when some
//! particle has moved more than half the skin since the last build (or particles were
//! added), so between rebuilds no pair can come into contact unseen.

pub mod grid;

use crate::world::components::{Particle, Position, Radius};
use crate::world::table::single_table;
use crate::plugin::{BuildCtx, Plugin};
use crate::world::index::ParticleSummary;
use crate::schedule::Stage;
use crate::world::run_state::RunState;
use bevy_ecs::prelude::*;
use glam::DVec3;

/// Marks a pair that did not exist before the last rebuild.
pub const NEW_PAIR: u32 = u32::MAX;

/// The Verlet list, as table-row pairs `[searcher, other]` grouped by searcher.
#[derive(Resource, Debug, Default, serde::Serialize, serde::Deserialize)]
pub struct NeighborList {
    /// Skin distance, m.
    pub skin: f64,
    /// Smallest radius of the whole scene (all spawn batches), m: fixes the size levels.
    pub r_min: f64,
    /// Candidate pairs.
    pub pairs: Vec<[u32; 2]>,
    /// For each pair, its index in the previous list, or [`NEW_PAIR`]: owners of per-pair
    /// state (contact history) carry it over with this.
    pub carried_from: Vec<u32>,
    /// `pairs[first_start[p]..first_start[p + 1]]` are the pairs searched by particle p.
    pub first_start: Vec<u32>,
    /// `second[second_start[p]..second_start[p + 1]]` are the indices of pairs whose second
    /// particle is p, ascending.
    pub second_start: Vec<u32>,
    /// See `second_start`.
    pub second: Vec<u32>,
    /// Positions at the last rebuild.
    pub reference: Vec<DVec3>,
    /// Number of rebuilds so far; changes whenever `pairs` does.
    pub generation: u64,
    /// Largest displacement of any particle since the last rebuild, m (updated every step;
    /// other candidate lists, such as the wall contacts, bound their own staleness with it).
    pub max_displacement: f64,
}

impl NeighborList {
    /// Rebuilds the list from the current positions.
    pub fn rebuild(&mut self, positions: &[DVec3], radii: &[f64]) {
        let n = positions.len();
        let pairs = grid::find_pairs(positions, radii, self.skin, self.r_min);
        let first_start = group_starts(n, pairs.iter().map(|p| p[0]));
        let old_keys: Vec<u32> = self.pairs.iter().map(|p| p[1]).collect();
        let new_keys: Vec<u32> = pairs.iter().map(|p| p[1]).collect();
        self.carried_from = carry_over(&old_keys, &self.first_start, &new_keys, &first_start);
        // Pairs by their second particle: a stable counting sort keeps pair order ascending.
        let mut second_start = vec![0u32; n + 1];
        for p in &pairs {
            second_start[p[1] as usize + 1] += 1;
        }
        for i in 0..n {
            second_start[i + 1] += second_start[i];
        }
        let mut fill = second_start.clone();
        let mut second = vec![0u32; pairs.len()];
        for (k, p) in pairs.iter().enumerate() {
            let slot = &mut fill[p[1] as usize];
            second[*slot as usize] = k as u32;
            *slot += 1;
        }
        self.pairs = pairs;
        self.first_start = first_start;
        self.second_start = second_start;
        self.second = second;
        self.reference.clear();
        self.reference.extend_from_slice(positions);
        self.generation += 1;
        self.max_displacement = 0.0;
    }

    /// Updates `max_displacement`; true when the list must be rebuilt for these positions.
    pub fn is_stale<P: Copy + Sync + Into<DVec3>>(&mut self, positions: &[P]) -> bool {
        if positions.len() != self.reference.len() {
            return true;
        }
        self.max_displacement = grid::max_displacement_sq(positions, &self.reference).sqrt();
        self.max_displacement > 0.5 * self.skin
    }
}

/// CSR starts of a sequence of group keys that is sorted ascending.
pub fn group_starts(n: usize, keys: impl Iterator<Item = u32>) -> Vec<u32> {
    let mut starts = vec![0u32; n + 1];
    for k in keys {
        starts[k as usize + 1] += 1;
    }
    for i in 0..n {
        starts[i + 1] += starts[i];
    }
    starts
}

/// For each entry of a new grouped list, the index of the same entry in the old one, or
/// [`NEW_PAIR`]. Both lists are grouped by particle (CSR `*_start`) and sorted by key within
/// a group, so a merge per group finds the matches without hashing.
pub fn carry_over<K: Ord>(old: &[K], old_start: &[u32], new: &[K], new_start: &[u32]) -> Vec<u32> {
    let mut out = vec![NEW_PAIR; new.len()];
    let groups = old_start.len().min(new_start.len()).saturating_sub(1);
    for p in 0..groups {
        let (mut a, a_end) = (old_start[p] as usize, old_start[p + 1] as usize);
        for k in new_start[p] as usize..new_start[p + 1] as usize {
            while a < a_end && old[a] < new[k] {
                a += 1;
            }
            if a < a_end && old[a] == new[k] {
                out[k] = a as u32;
            }
        }
    }
    out
}

/// Per-entry state (a contact history) moved to the entries of a rebuilt list: `carried[k]`
/// is the entry's old index ([`carry_over`]), or [`NEW_PAIR`] for a new entry, which starts
/// from the default.
pub fn carried<T: Copy + Default>(carried: &[u32], history: &[T]) -> Vec<T> {
    carried.iter().map(|&k| if k == NEW_PAIR { T::default() } else { history[k as usize] }).collect()
}

/// Rebuilds the neighbour list when it is stale.
pub fn update_neighbor_list(mut list: ResMut<NeighborList>, particles: Query<(&Position, &Radius), With<Particle>>) {
    let Some((positions, radii)) = single_table(particles.contiguous_iter().expect("dense particle table")) else {
        return;
    };
    if list.is_stale(positions) {
        // Rebuilds are rare: copying into plain arrays here costs nothing per step.
        let x: Vec<DVec3> = positions.iter().map(|p| p.0).collect();
        let r: Vec<f64> = radii.iter().map(|r| r.0).collect();
        list.rebuild(&x, &r);
    }
}

/// The Verlet skin, m: as given, else 0.4 × the smallest radius (0.01 m without particles).
pub fn skin(given: Option<f64>, particles: &ParticleSummary) -> f64 {
    given.unwrap_or(if particles.r_min.is_finite() { 0.4 * particles.r_min } else { 0.01 })
}

/// Neighbour search for particle–particle contacts.
pub struct BroadPhasePlugin {
    skin: f64,
    r_min: f64,
    count: usize,
}

impl BroadPhasePlugin {
    /// On when the scene has two particles or more.
    pub fn resolve(skin: f64, particles: &ParticleSummary) -> Option<Self> {
        (particles.count > 1).then_some(BroadPhasePlugin { skin, r_min: particles.r_min, count: particles.count })
    }
}

impl Plugin for BroadPhasePlugin {
    fn run_state(&self, state: &mut RunState) {
        state.resource_with_config::<NeighborList>("broad_phase.neighbours", |new, saved| {
            if (new.skin, new.r_min) != (saved.skin, saved.r_min) {
                // Built for another skin (unstarted generators changed the smallest radius):
                // rebuilt at the next step.
                saved.reference.clear();
            }
            (saved.skin, saved.r_min) = (new.skin, new.r_min);
        })
        .initial_state();
    }
    fn name(&self) -> &'static str {
        "broad_phase"
    }
    fn reason(&self) -> String {
        format!("{} particles; Verlet skin {:.3e} m", self.count, self.skin)
    }
    fn build(&self, _ctx: &BuildCtx, world: &mut World, schedule: &mut Schedule) -> Result<(), String> {
        world.insert_resource(NeighborList { skin: self.skin, r_min: self.r_min, ..Default::default() });
        schedule.add_systems(update_neighbor_list.in_set(Stage::BroadPhase));
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn carry_over_finds_surviving_pairs() {
        // old pairs (0,1) (0,3) (2,3); new pairs (0,3) (1,2) (2,3)
        let old = [1u32, 3, 3];
        let old_start = [0, 2, 2, 3, 3];
        let new = [3u32, 2, 3];
        let new_start = [0, 1, 2, 3, 3];
        assert_eq!(carry_over(&old, &old_start, &new, &new_start), vec![1, NEW_PAIR, 2]);
    }
}

//! Dense access to the particle table: the one place that turns ECS queries into slices.
//!
//! Every particle shares one archetype (see [`crate::world::components`]), so a contiguous query
//! yields exactly one table. Table rows are the particle indices used by the neighbour
//! list, the contact history and every hot loop.

use crate::world::components::*;
use bevy_ecs::prelude::*;

/// What a force system reads of each particle, and the force and torque it adds to.
pub type ForceQuery<'w, 's> = Query<
    'w,
    's,
    (
        &'static Position,
        &'static Velocity,
        &'static AngularVelocity,
        &'static Radius,
        &'static Mass,
        &'static MaterialIndex,
        &'static Motion,
        &'static mut Force,
        &'static mut Torque,
    ),
    With<Particle>,
>;

/// Returns the single table of a contiguous particle query, or `None` when there are no
/// particles yet.
///
/// # Panics
/// If particles span several tables: some code inserted a component on a subset of
/// particles, which breaks the dense-row indexing every kernel relies on.
pub fn single_table<T>(mut tables: impl Iterator<Item = T>) -> Option<T> {
    let first = tables.next()?;
    assert!(
        tables.next().is_none(),
        "particles span several archetype tables: per-particle data must be component values \
         of ParticleBundle, not markers inserted on a subset"
    );
    Some(first)
}

/// Rows per parallel task. Fixed, so how work is split never depends on the thread count,
/// and large enough that rayon's per-task cost vanishes next to the loop inside.
pub const CHUNK: usize = 1024;

/// Splits per-particle grouped data (CSR: particle p owns `data[start[p]..start[p + 1]]`)
/// into one mutable piece per [`CHUNK`] of particles, so parallel tasks own disjoint parts.
pub fn split_by_chunks<'a, T>(mut data: &'a mut [T], start: &[u32]) -> Vec<&'a mut [T]> {
    let n = start.len().saturating_sub(1);
    let mut pieces = Vec::with_capacity(n.div_ceil(CHUNK));
    for c in 0..n.div_ceil(CHUNK) {
        let len = (start[((c + 1) * CHUNK).min(n)] - start[c * CHUNK]) as usize;
        let (piece, rest) = std::mem::take(&mut data).split_at_mut(len);
        pieces.push(piece);
        data = rest;
    }
    pieces
}

/// As [`split_by_chunks`], but an empty `data` (per-contact state a scene does not keep)
/// gives one empty piece per chunk.
pub fn split_by_chunks_or_empty<'a, T>(data: &'a mut [T], start: &[u32]) -> Vec<&'a mut [T]> {
    if data.is_empty() {
        return (0..start.len().saturating_sub(1).div_ceil(CHUNK)).map(|_| Default::default()).collect();
    }
    split_by_chunks(data, start)
}

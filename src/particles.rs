//! Dense access to the particle table: the one place that turns ECS queries into slices.
//!
//! Every particle shares one archetype (see [`crate::components`]), so a contiguous query
//! yields exactly one table. Table rows are the particle indices used by the neighbour
//! list, the contact history and every hot loop.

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

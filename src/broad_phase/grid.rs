//! Multi-level cell grid: finds every pair of spheres closer than the sum of their radii
//! plus a skin, for any mix of radii.
//!
//! Particles are sorted into size levels (radii within a factor 2 share a level); each
//! level has its own hashed grid with cells of `2 r_max(level) + skin`. A particle searches
//! its own level and every larger one, 3 × 3 × 3 cells each, so a 0.01 m sphere in a flow of
//! 0.1 m spheres neither blows up the cell count nor misses a contact (LIGGGHTS' "multi"
//! binning follows the same idea). Each unordered pair is reported exactly once, by its
//! *searcher*: the particle of the smaller level, or the lower index within one level.

use glam::DVec3;
use rayon::prelude::*;
use rustc_hash::FxHashMap;

type CellKey = (i32, i32, i32);

struct Level {
    cell: f64,
    r_max: f64,
    /// Particle indices sorted by cell.
    members: Vec<u32>,
    /// Cell → range in `members`.
    cells: FxHashMap<CellKey, (u32, u32)>,
}

fn cell_of(x: DVec3, cell: f64) -> CellKey {
    ((x.x / cell).floor() as i32, (x.y / cell).floor() as i32, (x.z / cell).floor() as i32)
}

/// Size level of radius `r` given the smallest radius `r_min`.
fn level_of(r: f64, r_min: f64) -> usize {
    ((r / r_min).log2().floor().max(0.0) as usize).min(31)
}

/// Pairs `[searcher, other]` with |x_i − x_j| < r_i + r_j + skin, grouped by searcher in
/// ascending order and sorted by `other` within a group. Deterministic for any thread count.
/// Levels are counted from `r_min`, which must not exceed any radius; pass the scene-wide
/// smallest radius so that a pair keeps its searcher when smaller particles appear later.
pub fn find_pairs(positions: &[DVec3], radii: &[f64], skin: f64, r_min: f64) -> Vec<[u32; 2]> {
    let n = positions.len();
    if n == 0 {
        return Vec::new();
    }
    let r_min = r_min.min(radii.iter().copied().fold(f64::INFINITY, f64::min));
    let level_index: Vec<usize> = radii.iter().map(|&r| level_of(r, r_min)).collect();
    let n_levels = level_index.iter().copied().max().unwrap_or(0) + 1;

    let mut levels: Vec<Level> = (0..n_levels)
        .map(|_| Level { cell: 0.0, r_max: 0.0, members: Vec::new(), cells: FxHashMap::default() })
        .collect();
    for (i, &l) in level_index.iter().enumerate() {
        levels[l].r_max = levels[l].r_max.max(radii[i]);
        levels[l].members.push(i as u32);
    }
    for level in &mut levels {
        if level.members.is_empty() {
            continue;
        }
        level.cell = 2.0 * level.r_max + skin;
        let cell = level.cell;
        level.members.sort_unstable_by_key(|&i| (cell_of(positions[i as usize], cell), i));
        let mut start = 0;
        while start < level.members.len() {
            let key = cell_of(positions[level.members[start] as usize], cell);
            let mut end = start + 1;
            while end < level.members.len() && cell_of(positions[level.members[end] as usize], cell) == key {
                end += 1;
            }
            level.cells.insert(key, (start as u32, end as u32));
            start = end;
        }
    }

    const CHUNK: usize = 512;
    let chunks: Vec<Vec<[u32; 2]>> = (0..n.div_ceil(CHUNK))
        .into_par_iter()
        .map(|c| {
            let mut out = Vec::new();
            let mut found: Vec<u32> = Vec::new();
            for i in c * CHUNK..((c + 1) * CHUNK).min(n) {
                found.clear();
                let (xi, ri, li) = (positions[i], radii[i], level_index[i]);
                for (lb, level) in levels.iter().enumerate().skip(li) {
                    if level.members.is_empty() {
                        continue;
                    }
                    let reach = ri + level.r_max + skin;
                    let lo = cell_of(xi - DVec3::splat(reach), level.cell);
                    let hi = cell_of(xi + DVec3::splat(reach), level.cell);
                    for cz in lo.2..=hi.2 {
                        for cy in lo.1..=hi.1 {
                            for cx in lo.0..=hi.0 {
                                let Some(&(s, e)) = level.cells.get(&(cx, cy, cz)) else { continue };
                                for &j in &level.members[s as usize..e as usize] {
                                    let ju = j as usize;
                                    if lb == li && ju <= i {
                                        continue;
                                    }
                                    let cut = ri + radii[ju] + skin;
                                    if xi.distance_squared(positions[ju]) < cut * cut {
                                        found.push(j);
                                    }
                                }
                            }
                        }
                    }
                }
                found.sort_unstable();
                out.extend(found.iter().map(|&j| [i as u32, j]));
            }
            out
        })
        .collect();
    chunks.concat()
}

/// Largest squared displacement of any particle from its reference position.
pub fn max_displacement_sq<P: Copy + Sync + Into<DVec3>>(positions: &[P], reference: &[DVec3]) -> f64 {
    const CHUNK: usize = 2048;
    positions
        .par_chunks(CHUNK)
        .zip(reference.par_chunks(CHUNK))
        .map(|(xs, x0s)| xs.iter().zip(x0s).fold(0.0f64, |m, (x, x0)| m.max((*x).into().distance_squared(*x0))))
        .reduce(|| 0.0, f64::max)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn brute_force(positions: &[DVec3], radii: &[f64], skin: f64) -> Vec<(u32, u32)> {
        let mut out = Vec::new();
        for i in 0..positions.len() {
            for j in i + 1..positions.len() {
                let cut = radii[i] + radii[j] + skin;
                if positions[i].distance_squared(positions[j]) < cut * cut {
                    out.push((i as u32, j as u32));
                }
            }
        }
        out
    }

    #[test]
    fn matches_brute_force_for_mixed_radii() {
        // Pseudo-random cloud with radii from 0.01 to 0.15 (15:1).
        let mut state = 12345u64;
        let mut rnd = || {
            state = state.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            (state >> 11) as f64 / (1u64 << 53) as f64
        };
        let n = 600;
        let positions: Vec<DVec3> = (0..n).map(|_| DVec3::new(rnd(), rnd(), rnd()) * 1.5 - 0.3).collect();
        let radii: Vec<f64> = (0..n).map(|i| if i % 7 == 0 { 0.15 * rnd().max(0.3) } else { 0.01 + 0.02 * rnd() }).collect();
        let skin = 0.005;
        let mut found: Vec<(u32, u32)> =
            find_pairs(&positions, &radii, skin, 0.01).iter().map(|p| (p[0].min(p[1]), p[0].max(p[1]))).collect();
        found.sort_unstable();
        let expected = brute_force(&positions, &radii, skin);
        assert_eq!(found, expected);
    }
}

//! Resolving the `generators` section: layouts to particles, groups, ids in spawn order,
//! the bonds a cable or net makes, and the Rayleigh step of the particles placed.

use super::config::{GeneratorSpec, Layout, Perturbation, RimEdges};
use super::generators::{self, Placed};
use super::SpawnBatch;
use crate::bond::resolve::ResolvedBondTypes;
use crate::contact::rayleigh::rayleigh_time_step;
use crate::contact::resolve::MaterialUse;
use crate::world::components::{AngularVelocity, GroupIndex, Motion, ParticleBundle, ParticleId, Velocity};
use crate::world::error::ScenarioError;
use crate::world::index::ParticleSummary;
use crate::world::locate::{At, Source};
use crate::world::material::MaterialTable;

/// What the generators make.
#[derive(Clone, Debug)]
pub struct Spawned {
    /// Batches in order of start time; particle ids are table rows, numbered in that order.
    pub batches: Vec<SpawnBatch>,
    /// Group names, indexed by `GroupIndex` (0 is "default").
    pub groups: Vec<String>,
    /// Particles per material, and how many of them move under forces.
    pub materials_used: Vec<MaterialUse>,
    /// Smallest Rayleigh step over the particles, s (∞ without particles).
    pub rayleigh_dt: f64,
    /// Count, radii and extent of the particles.
    pub summary: ParticleSummary,
}

/// Resolves every generator (located errors for bad layouts, unknown materials and bond
/// types, repeated names and a scene over `max_particles`).
pub fn resolve_generators(
    generators: &[GeneratorSpec],
    materials: &MaterialTable,
    bond_types: &ResolvedBondTypes,
    max_particles: u64,
    perturb: Option<Perturbation>,
    src: &Source,
) -> Result<Spawned, ScenarioError> {
    let mut groups = vec!["default".to_owned()];
    let mut batches: Vec<SpawnBatch> = Vec::new();
    let mut materials_used: Vec<MaterialUse> = Vec::new();
    let mut rayleigh_dt = f64::INFINITY;
    let mut summary = ParticleSummary::default();
    let mut planned = 0u64;
    for (g, generator) in generators.iter().enumerate() {
        let here = |field: &'static str| [At::Field("generators"), At::Item(g), At::Field(field)];
        let in_layout = |field: &'static str| [At::Field("generators"), At::Item(g), At::Field("layout"), At::Field(field)];
        let material = materials.index_of(&generator.material, "a generator", src, &here("material"))?;
        let count = super::budget::planned_particles(&generator.layout);
        super::budget::check_particle_budget(planned, count, max_particles, src, &here("layout"))?;
        planned = planned.saturating_add(count);
        let m = &materials.materials[material as usize];
        let mut pairs: Vec<(u32, u32)> = Vec::new();
        let mut bond_kind = 0;
        let mut rim: Option<(Vec<bool>, Motion)> = None;
        let placed: Vec<Placed> = match &generator.layout {
            Layout::Lattice { radius, origin, spacing, count, axes } => generators::lattice(*radius, *origin, *spacing, *count, *axes),
            Layout::RandomBox { radius_min, radius_max, count, min, max, seed } => {
                if radius_min > radius_max || (*max - *min).min_element() < 2.0 * radius_max {
                    return Err(src.error_in(&here("layout"), "RandomBox needs radius_min ≤ radius_max and a box wider than 2 radius_max"));
                }
                generators::random_box(*radius_min, *radius_max, *count, *min, *max, *seed)
                    .map_err(|e| src.error_in(&here("layout"), e))?
            }
            Layout::List(list) => list
                .iter()
                .map(|p| Placed { position: p.position, radius: p.radius, velocity: p.velocity, angular_velocity: p.angular_velocity })
                .collect(),
            Layout::Cable { points, radius, spacing, bond } => {
                if points.len() < 2 {
                    return Err(src.error_in(&in_layout("points"), "a cable needs at least two points"));
                }
                if let Some(k) = points.windows(2).position(|w| w[0].distance(w[1]) < *radius) {
                    return Err(src
                        .error_in(&in_layout("points"), format!("cable segment {} is shorter than the sphere radius: its spheres would overlap", k + 1))
                        .with_hint("remove repeated points from the polyline"));
                }
                bond_kind = bond_types.index(bond, src, &in_layout("bond"))?;
                let placed;
                (placed, pairs) = generators::cable(points, *radius, spacing.unwrap_or(2.0 * radius));
                placed
            }
            Layout::Ring { center, axis, ring_radius, radius, count } => {
                if axis.length() == 0.0 {
                    return Err(src.error_in(&in_layout("axis"), "the ring axis must not be zero"));
                }
                generators::ring(*center, *axis, *ring_radius, *radius, *count)
            }
            Layout::Net { origin, u, v, extent, opening, radius, spacing, bond, top_width, rim: rim_motion, rim_edges } => {
                let spacing = spacing.unwrap_or(2.0 * radius);
                let ratio = opening / spacing;
                if (ratio - ratio.round()).abs() > 1e-6 || ratio.round() < 1.0 {
                    return Err(src
                        .error_in(&in_layout("opening"), format!("the net opening {opening} m is not a whole multiple of the sphere spacing {spacing} m"))
                        .with_hint("choose the opening as n × spacing (spacing defaults to 2 radius)"));
                }
                if !(extent.0 >= spacing && extent.1 >= spacing) {
                    return Err(src.error_in(&in_layout("extent"), format!("the net extent {extent:?} must be at least one sphere spacing ({spacing} m) along u and v")));
                }
                if u.length() == 0.0 || v.length() == 0.0 || u.cross(*v).length() == 0.0 {
                    return Err(src.error_in(&in_layout("u"), "the net directions u and v must be non-zero and not parallel"));
                }
                bond_kind = bond_types.index(bond, src, &in_layout("bond"))?;
                let top = top_width.unwrap_or(extent.0);
                let (placed, bonds, edges) = generators::net(*origin, u.normalize(), v.normalize(), *extent, top, *opening, spacing, *radius);
                pairs = bonds;
                let on_rim = edges.iter().map(|&(side, end)| side || (end && *rim_edges == RimEdges::All)).collect();
                rim = rim_motion.map(|m| (on_rim, m));
                placed
            }
        };
        let group = match &generator.name {
            Some(name) => {
                if groups.contains(name) {
                    return Err(src
                        .error_in(&here("name"), format!("the generator name \"{name}\" is used twice: diagnostics could not tell the two apart"))
                        .with_hint("give each generator its own name, or leave the name out"));
                }
                groups.push(name.clone());
                (groups.len() - 1) as u16
            }
            None => 0,
        };
        // Per material: how many particles, and how many of them move under forces.
        let motion_of = |k: usize| match &rim {
            Some((on_rim, m)) if on_rim[k] => *m,
            _ => generator.motion,
        };
        let free = (0..placed.len()).filter(|&k| motion_of(k) == Motion::Free).count();
        match materials_used.iter_mut().find(|u: &&mut MaterialUse| u.material == material) {
            Some(used) => {
                used.count += placed.len();
                used.free += free;
            }
            None => materials_used.push(MaterialUse { material, count: placed.len(), free }),
        }
        let particles: Vec<ParticleBundle> = placed
            .iter()
            .enumerate()
            .map(|(k, p)| {
                rayleigh_dt = rayleigh_dt.min(rayleigh_time_step(p.radius, m.density, m.shear_modulus, m.poisson));
                summary.add(p.position, p.radius);
                let mut b = ParticleBundle::sphere(0, p.position, p.radius, m.density, material);
                b.group = GroupIndex(group);
                b.motion = motion_of(k);
                if b.motion != Motion::Fixed {
                    b.velocity = Velocity(generator.velocity + p.velocity);
                    b.angular_velocity = AngularVelocity(p.angular_velocity);
                }
                b
            })
            .collect();
        if particles.is_empty() {
            continue;
        }
        // Bonds hold batch-local indices until the ids are known. Sorted by their first
        // particle, so the bond passes walk particles and bonds in the same order.
        pairs.sort_unstable();
        let bonds = pairs
            .iter()
            .map(|&(a, b)| {
                bond_types.bond(bond_kind, (a, placed[a as usize].radius), (b, placed[b as usize].radius), generator.start_time)
            })
            .collect();
        let origin = src.place(&here("layout"));
        batches.push(SpawnBatch { start_time: generator.start_time, particles, bonds, load: generator.load, generator: (g, origin) });
    }
    // Ids are table rows: number the particles in the order they will be spawned.
    batches.sort_by(|a, b| a.start_time.total_cmp(&b.start_time));
    let mut next_id = 0u32;
    for batch in &mut batches {
        for bond in &mut batch.bonds {
            bond.i += next_id;
            bond.j += next_id;
        }
        for p in &mut batch.particles {
            p.id = ParticleId(next_id);
            next_id += 1;
        }
    }
    if let Some(p) = perturb {
        for b in batches.iter_mut().flat_map(|b| &mut b.particles).filter(|b| b.motion == Motion::Free) {
            b.position.0 += generators::jitter(p.seed, b.id.0, p.size * b.radius.0);
        }
    }
    Ok(Spawned { batches, groups, materials_used, rayleigh_dt, summary })
}

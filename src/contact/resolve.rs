//! Resolving the `interactions` section into the pair-coefficient table: every material
//! pair that can touch must be given.

use super::config::InteractionSpec;
use crate::world::error::ScenarioError;
use crate::world::locate::{At, Source};
use crate::world::material::{InteractionProps, InteractionTable, MaterialTable};

/// How many particles of one material the scene makes, and how many of them move under
/// forces (neither fixed nor driven).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MaterialUse {
    /// The material index.
    pub material: u16,
    /// Particles of it.
    pub count: usize,
    /// Of which free.
    pub free: usize,
}

/// The table of pair coefficients; a located error names a pair that can touch and has no
/// interaction.
pub fn resolve_interactions(
    specs: &[InteractionSpec],
    materials: &MaterialTable,
    particles: &[MaterialUse],
    wall_materials: &[u16],
    src: &Source,
) -> Result<InteractionTable, ScenarioError> {
    let n = materials.materials.len();
    let mut props: Vec<Option<InteractionProps>> = vec![None; n * n];
    for (k, spec) in specs.iter().enumerate() {
        let at = [At::Field("interactions"), At::Item(k), At::Field("between")];
        let a = materials.index_of(&spec.between.0, "an interaction", src, &at)? as usize;
        let b = materials.index_of(&spec.between.1, "an interaction", src, &at)? as usize;
        let p = InteractionProps { friction: spec.friction, rolling_friction: spec.rolling_friction, restitution: spec.restitution };
        props[a * n + b] = Some(p);
        props[b * n + a] = Some(p);
    }
    // A pair can touch unless both sides are immovable (fixed or driven: no force acts).
    let particle_pairs = particles.iter().flat_map(|a| {
        particles.iter().filter(move |b| (b.material != a.material || a.count > 1) && (a.free > 0 || b.free > 0)).map(move |b| (a.material, b.material))
    });
    let wall_pairs = particles.iter().filter(|m| m.free > 0).flat_map(|a| wall_materials.iter().map(move |&b| (a.material, b)));
    for (a, b) in particle_pairs.chain(wall_pairs) {
        if props[a as usize * n + b as usize].is_none() {
            let (na, nb) = (&materials.materials[a as usize].name, &materials.materials[b as usize].name);
            return Err(src
                .error_in(&[At::Field("interactions")], format!("no interaction is given between \"{na}\" and \"{nb}\", which can touch"))
                .with_hint(format!("add (between: (\"{na}\", \"{nb}\"), friction: 0.5, restitution: 0.5) to interactions")));
        }
    }
    let fallback = InteractionProps { friction: 0.0, rolling_friction: 0.0, restitution: 1.0 };
    Ok(InteractionTable::new(&materials.materials, |a, b| props[a * n + b].unwrap_or(fallback)))
}

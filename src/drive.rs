//! External drives in the PostForce stage: constant loads on particles
//! ([`LoadPlugin`]) and global viscous damping ([`DampingPlugin`]).

use crate::components::*;
use crate::particles::{single_table, CHUNK};
use crate::plugin::Plugin;
use crate::scenario::Scene;
use crate::schedule::StepSet;
use bevy_ecs::prelude::*;
use glam::DVec3;
use rayon::prelude::*;

/// Constant external forces: particle rows and their force, N.
#[derive(Resource, Clone, Debug, Default)]
pub struct ExternalLoads(pub Vec<(u32, DVec3)>);

/// Adds the constant loads to their particles.
pub fn apply_loads(loads: Res<ExternalLoads>, mut q: Query<&mut Force, With<Particle>>) {
    let Some(mut force) = single_table(q.contiguous_iter_mut().expect("dense particle table")) else { return };
    let force = force.bypass_change_detection();
    for &(row, f) in &loads.0 {
        if let Some(slot) = force.get_mut(row as usize) {
            slot.0 += f;
        }
    }
}

/// Constant loads from the generators' `load` field.
pub struct LoadPlugin;

impl Plugin for LoadPlugin {
    fn name(&self) -> &'static str {
        "load"
    }
    fn wanted(&self, scene: &Scene) -> Option<String> {
        let n: usize = scene.spawns.iter().filter(|b| b.load != DVec3::ZERO).map(|b| b.particles.len()).sum();
        (n > 0).then(|| format!("constant loads on {n} particles"))
    }
    fn build(&self, scene: &Scene, world: &mut World, schedule: &mut Schedule) -> Result<(), String> {
        let loads = scene
            .spawns
            .iter()
            .filter(|b| b.load != DVec3::ZERO)
            .flat_map(|b| b.particles.iter().map(move |p| (p.id.0, b.load)))
            .collect();
        world.insert_resource(ExternalLoads(loads));
        schedule.add_systems(apply_loads.in_set(StepSet::PostForce).after(crate::bond::apply_bond_forces));
        Ok(())
    }
}

/// Global viscous damping coefficient c, 1/s.
#[derive(Resource, Clone, Copy, Debug)]
pub struct Damping(pub f64);

/// Adds −c m v to every free particle.
pub fn apply_damping(c: Res<Damping>, mut q: Query<(&Velocity, &Mass, &Motion, &mut Force), With<Particle>>) {
    let Some((v, m, motion, mut f)) = single_table(q.contiguous_iter_mut().expect("dense particle table")) else { return };
    f.bypass_change_detection().par_chunks_mut(CHUNK).enumerate().for_each(|(ch, fs)| {
        for (k, f) in fs.iter_mut().enumerate() {
            let p = ch * CHUNK + k;
            if motion[p] == Motion::Free {
                f.0 -= c.0 * m[p].0 * v[p].0;
            }
        }
    });
}

/// Global viscous damping F −= c m v, for quasi-static settling.
pub struct DampingPlugin;

impl Plugin for DampingPlugin {
    fn name(&self) -> &'static str {
        "damping"
    }
    fn wanted(&self, scene: &Scene) -> Option<String> {
        let c = scene.scenario.solver.damping;
        (c > 0.0).then(|| format!("global viscous damping c = {c} 1/s"))
    }
    fn build(&self, scene: &Scene, world: &mut World, schedule: &mut Schedule) -> Result<(), String> {
        world.insert_resource(Damping(scene.scenario.solver.damping));
        schedule.add_systems(apply_damping.in_set(StepSet::PostForce).after(crate::bond::apply_bond_forces).after(apply_loads));
        Ok(())
    }
}

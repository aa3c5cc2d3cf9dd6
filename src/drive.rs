//! External drives in the PostForce stage: constant loads on particles
//! ([`LoadPlugin`]) and global viscous damping ([`DampingPlugin`]).

use crate::world::components::*;
use crate::world::table::{single_table, CHUNK};
use crate::plugin::{BuildCtx, Plugin};
use crate::schedule::PostForceSystems;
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
pub struct LoadPlugin {
    loads: Vec<(u32, DVec3)>,
}

impl LoadPlugin {
    /// On when some particle carries a load: (particle id, force in N).
    pub fn resolve(loads: Vec<(u32, DVec3)>) -> Option<Self> {
        (!loads.is_empty()).then_some(LoadPlugin { loads })
    }
}

impl Plugin for LoadPlugin {
    fn name(&self) -> &'static str {
        "load"
    }
    fn reason(&self) -> String {
        format!("constant loads on {} particles", self.loads.len())
    }
    fn energy_input(&self) -> bool {
        true
    }
    fn build(&self, _ctx: &BuildCtx, world: &mut World, schedule: &mut Schedule) -> Result<(), String> {
        world.insert_resource(ExternalLoads(self.loads.clone()));
        schedule.add_systems(apply_loads.in_set(PostForceSystems::Loads));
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
pub struct DampingPlugin {
    c: f64,
}

impl DampingPlugin {
    /// On when `solver.damping` c > 0 (1/s).
    pub fn resolve(c: f64) -> Option<Self> {
        (c > 0.0).then_some(DampingPlugin { c })
    }
}

impl Plugin for DampingPlugin {
    fn name(&self) -> &'static str {
        "damping"
    }
    fn reason(&self) -> String {
        format!("global viscous damping c = {} 1/s", self.c)
    }
    fn build(&self, _ctx: &BuildCtx, world: &mut World, schedule: &mut Schedule) -> Result<(), String> {
        world.insert_resource(Damping(self.c));
        schedule.add_systems(apply_damping.in_set(PostForceSystems::Damping));
        Ok(())
    }
}

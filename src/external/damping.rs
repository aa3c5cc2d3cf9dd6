//! Global viscous damping F −= c m v, for quasi-static settling. Plugin: [`DampingPlugin`].

use crate::plugin::{BuildCtx, Plugin};
use crate::schedule::PostForceSystems;
use crate::world::components::*;
use crate::world::table::{single_table, CHUNK};
use bevy_ecs::prelude::*;
use rayon::prelude::*;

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

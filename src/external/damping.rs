//! Global viscous damping F −= c m v, for quasi-static settling. Plugin: [`DampingPlugin`].

use crate::plugin::{BuildCtx, Plugin};
use crate::schedule::{stepping, DiagnosticsSystems, PostForceSystems};
use crate::world::energy::{Account, Bodies, EnergyTerms};
use crate::world::time::StepParams;
use crate::world::components::*;
use crate::world::table::{single_table, CHUNK};
use crate::world::run_state::RunState;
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

/// Energy global damping has taken out since the start, J.
#[derive(Resource, Clone, Copy, Debug, Default, serde::Serialize, serde::Deserialize)]
pub struct DampingLoss(pub f64);

/// Adds this step's loss: damping acted with the mid-step velocity and works at the end-of-step one.
fn accrue_damping_loss(c: Res<Damping>, b: Res<Bodies>, solver: Res<StepParams>, mut loss: ResMut<DampingLoss>) {
    let power: f64 = (0..b.v.len()).filter(|&p| b.motion[p] == Motion::Free).map(|p| c.0 * b.m[p] * b.v_half[p].dot(b.v[p])).sum();
    loss.0 += power * solver.dt;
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
    fn run_state(&self, state: &mut RunState) {
        state.resource::<DampingLoss>("damping.loss");
    }
    fn name(&self) -> &'static str {
        "damping"
    }
    fn reason(&self) -> String {
        format!("global viscous damping c = {} 1/s", self.c)
    }
    fn build(&self, ctx: &BuildCtx, world: &mut World, schedule: &mut Schedule) -> Result<(), String> {
        world.insert_resource(Damping(self.c));
        schedule.add_systems(apply_damping.in_set(PostForceSystems::Damping));
        if ctx.ledger {
            world.resource_mut::<EnergyTerms>().register("global_damping", Account::Lost, |w| w.resource::<DampingLoss>().0);
            world.init_resource::<DampingLoss>();
            schedule.add_systems(accrue_damping_loss.run_if(stepping).in_set(DiagnosticsSystems::Terms));
        }
        Ok(())
    }
}

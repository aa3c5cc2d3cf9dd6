//! Velocity Verlet for translation and rotation of spheres. Plugin: [`IntegratePlugin`].
//!
//! First half: v += (F/m + g) Δt/2, ω += (T/I) Δt/2, x += v Δt, then F and T are cleared for
//! the force stages. Second half: the same kicks with the new forces, then the non-finite
//! guard. Gravity is an acceleration applied in the kicks, not a force. Fixed particles are
//! not integrated; driven ones drift at their own velocity and are never kicked.

pub mod energy_watch;

use crate::world::components::*;
use crate::world::table::{single_table, CHUNK};
use crate::plugin::{BuildCtx, Plugin};
use crate::schedule::{stepping, DiagnosticsSystems, Stage};
use crate::world::energy::{Account, Bodies, EnergyTerms};
use crate::world::kicks::{DashpotVelocity, HalfKicks};
use crate::world::stability::{Blowup, BlowupReason, BlowupReport, StabilityContext};
use crate::world::time::{Clock, StepParams};
use energy_watch::{watch_energy, EnergyWatch};
use crate::world::run_state::RunState;
use bevy_ecs::prelude::*;
use glam::DVec3;
use rayon::prelude::*;

/// One half-kick: v + (F/m + g) h, ω + (T/I) h.
#[inline]
pub fn half_kick(v: DVec3, w: DVec3, f: DVec3, t: DVec3, m: f64, i: f64, g: DVec3, h: f64) -> (DVec3, DVec3) {
    (v + (f * (1.0 / m) + g) * h, w + t * (h / i))
}

type KickQuery<'w, 's> = Query<
    'w,
    's,
    (
        &'static mut Position,
        &'static mut Velocity,
        &'static mut AngularVelocity,
        &'static mut Force,
        &'static mut Torque,
        &'static Mass,
        &'static MomentOfInertia,
        &'static Motion,
    ),
    With<Particle>,
>;

/// First half-kick, drift, and clearing of forces; with `kicks` (dashpots at the predicted
/// velocity) it keeps each row's half-kick increments.
pub fn kick_and_drift(solver: Res<StepParams>, mut kicks: Option<ResMut<HalfKicks>>, mut particles: KickQuery) {
    let Some((mut x, mut v, mut w, mut f, mut t, m, inertia, motion)) =
        single_table(particles.contiguous_iter_mut().expect("dense particle table"))
    else {
        return;
    };
    let (dt, g) = (solver.dt, solver.gravity);
    // One optional pair of increment slices per chunk of rows.
    let kick_chunks: Vec<Option<(&mut [DVec3], &mut [DVec3])>> = match kicks.as_deref_mut() {
        Some(k) => {
            k.dv.resize(x.len(), DVec3::ZERO);
            k.dw.resize(x.len(), DVec3::ZERO);
            k.dv.chunks_mut(CHUNK).zip(k.dw.chunks_mut(CHUNK)).map(Some).collect()
        }
        None => (0..x.len().div_ceil(CHUNK)).map(|_| None).collect(),
    };
    (
        x.bypass_change_detection().par_chunks_mut(CHUNK),
        v.bypass_change_detection().par_chunks_mut(CHUNK),
        w.bypass_change_detection().par_chunks_mut(CHUNK),
        f.bypass_change_detection().par_chunks_mut(CHUNK),
        t.bypass_change_detection().par_chunks_mut(CHUNK),
        kick_chunks,
    )
        .into_par_iter()
        .enumerate()
        .for_each(|(c, (xs, vs, ws, fs, ts, mut kick))| {
            let rows = c * CHUNK..c * CHUNK + xs.len();
            let bodies = m[rows.clone()].iter().zip(&inertia[rows.clone()]).zip(&motion[rows]);
            for (q, ((((x, v), w), (f, t)), ((m, i), motion))) in xs.iter_mut().zip(vs).zip(ws).zip(fs.iter_mut().zip(ts)).zip(bodies).enumerate() {
                // The common case first, as a plain test: a `match` here measured ~8 % slower.
                let (mut dv, mut dw) = (DVec3::ZERO, DVec3::ZERO);
                if *motion == Motion::Free {
                    // v + (F/m + g) h, as `half_kick` (0 + a h = a h exactly: the same bits).
                    (dv, dw) = half_kick(DVec3::ZERO, DVec3::ZERO, f.0, t.0, m.0, i.0, g, 0.5 * dt);
                    (v.0, w.0) = (v.0 + dv, w.0 + dw);
                    x.0 += v.0 * dt;
                } else if *motion == Motion::Driven {
                    x.0 += v.0 * dt;
                } else {
                    // A fixed particle has no velocity, whatever was written into it.
                    (v.0, w.0) = (DVec3::ZERO, DVec3::ZERO);
                }
                if let Some((dvs, dws)) = kick.as_mut() {
                    (dvs[q], dws[q]) = (dv, dw);
                }
                f.0 = DVec3::ZERO;
                t.0 = DVec3::ZERO;
            }
        });
}

type FinalKickQuery<'w, 's> = Query<
    'w,
    's,
    (
        &'static Position,
        &'static mut Velocity,
        &'static mut AngularVelocity,
        &'static Force,
        &'static Torque,
        &'static Mass,
        &'static MomentOfInertia,
        &'static Motion,
        &'static ParticleId,
    ),
    With<Particle>,
>;

/// The stability watchdog's threshold: no particle may move more than this in one step, m
/// (the smallest radius of the scene: an explicit DEM step is only meaningful while |v| Δt
/// is a small fraction of a radius; beyond, contacts and bonds are skipped over and energy
/// is created).
#[derive(Resource, Clone, Copy, Debug)]
pub struct StepDistanceLimit(pub f64);

/// Second half-kick and the stability watchdog: records the first particle whose state is
/// non-finite or which moved more than [`StepDistanceLimit`] in one step.
pub fn final_kick(
    solver: Res<StepParams>,
    clock: Res<Clock>,
    limit: Res<StepDistanceLimit>,
    mut blowup: ResMut<Blowup>,
    mut particles: FinalKickQuery,
) {
    let Some((x, mut v, mut w, f, t, m, inertia, motion, id)) =
        single_table(particles.contiguous_iter_mut().expect("dense particle table"))
    else {
        return;
    };
    let (dt, g) = (solver.dt, solver.gravity);
    let max_v2 = (limit.0 / dt).powi(2);
    let unstable = |x: DVec3, v: DVec3, w: DVec3| !((v.length_squared() <= max_v2) & (w.length_squared() <= f64::MAX) & x.is_finite());
    let bad = (v.bypass_change_detection().par_chunks_mut(CHUNK), w.bypass_change_detection().par_chunks_mut(CHUNK))
        .into_par_iter()
        .enumerate()
        .filter_map(|(c, (vs, ws))| {
            let rows = c * CHUNK..c * CHUNK + vs.len();
            let loads = f[rows.clone()].iter().zip(&t[rows.clone()]);
            let xs = &x[rows.clone()];
            let bodies = m[rows.clone()].iter().zip(&inertia[rows.clone()]).zip(&motion[rows]);
            // Reductions, not per-particle tests: NaN and ∞ propagate through the sum, the
            // largest speed is compared once. The suspect particle is searched only if needed.
            let (mut sum, mut peak) = (0.0f64, 0.0f64);
            for ((((v, w), (f, t)), ((m, i), motion)), x) in vs.iter_mut().zip(ws.iter_mut()).zip(loads).zip(bodies).zip(xs) {
                if *motion == Motion::Free {
                    (v.0, w.0) = half_kick(v.0, w.0, f.0, t.0, m.0, i.0, g, 0.5 * dt);
                }
                // A non-finite position (from a non-finite velocity a step ago, or a bad
                // start) propagates into the sum as well.
                let v2 = v.0.length_squared();
                sum += v2 + w.0.length_squared() + x.0.x + x.0.y + x.0.z;
                peak = peak.max(v2);
            }
            let any = !sum.is_finite() || peak > max_v2;
            let first = || (0..vs.len()).find(|&k| unstable(xs[k].0, vs[k].0, ws[k].0));
            if any { first().map(|k| c * CHUNK + k) } else { None }
        })
        .min();
    if let Some(k) = bad {
        let velocity = v.bypass_change_detection()[k].0;
        let reason = if velocity.is_finite() && w.bypass_change_detection()[k].0.is_finite() && x[k].0.is_finite() {
            BlowupReason::TooFast { distance: velocity.length() * dt, radius: limit.0 }
        } else {
            BlowupReason::NonFinite
        };
        blowup.0 = Some(BlowupReport { reason, particle: id[k].0, step: clock.step + 1, time: clock.time + dt, position: x[k].0, velocity, cause: String::new() });
    }
}

/// Most steps between two samples of the energy watch (a sample costs about one contact pass).
pub const ENERGY_WATCH_EVERY: u64 = 250;

/// Energy beyond the budget that stops the run, as a fraction of the energy in play: above
/// velocity Verlet's own error inside a contact (≈ 3 % at 20 % of the Rayleigh step).
pub const ENERGY_WATCH_TOLERANCE: f64 = 0.05;

/// Advances simulated time by one step.
pub fn advance_clock(solver: Res<StepParams>, mut clock: ResMut<Clock>) {
    clock.step += 1;
    clock.time = clock.step as f64 * solver.dt;
}

/// Kinetic energy of the free particles (translation and rotation), J.
fn kinetic_energy(world: &mut World) -> f64 {
    let mut q = world.query_filtered::<(&Velocity, &AngularVelocity, &Mass, &MomentOfInertia, &Motion), With<Particle>>();
    let free = q.iter(world).filter(|p| *p.4 == Motion::Free);
    free.fold(0.0, |e, (v, w, m, i, _)| e + 0.5 * m.0 * v.0.length_squared() + 0.5 * i.0 * w.0.length_squared())
}

/// Gravitational potential energy −m g·x of the free particles, J.
fn potential_energy(world: &mut World) -> f64 {
    let g = world.resource::<StepParams>().gravity;
    let mut q = world.query_filtered::<(&Position, &Mass, &Motion), With<Particle>>();
    q.iter(world).filter(|p| *p.2 == Motion::Free).fold(0.0, |e, (x, m, _)| e - m.0 * g.dot(x.0))
}

/// Work of the drives of driven particles since the start, J.
#[derive(Resource, Clone, Copy, Debug, Default, serde::Serialize, serde::Deserialize)]
pub struct DriveWork(pub f64);

/// A driven particle's drive cancels the force and torque on it: it does −F · v − T · ω.
fn accrue_drive_work(bodies: Res<Bodies>, solver: Res<StepParams>, mut work: ResMut<DriveWork>) {
    let b = &*bodies;
    let power: f64 = (0..b.x.len()).filter(|&p| b.motion[p] == Motion::Driven).map(|p| -(b.force[p].dot(b.v[p]) + b.torque[p].dot(b.w[p]))).sum();
    work.0 += power * solver.dt;
}

/// Time integration; always on.
pub struct IntegratePlugin {
    damping: f64,
    dashpot_velocity: DashpotVelocity,
}

impl IntegratePlugin {
    /// Velocity Verlet; `damping` (c, 1/s) is what the watchdog names among the causes;
    /// with `Predicted` dashpots it records each step's half-kicks.
    pub fn new(damping: f64, dashpot_velocity: DashpotVelocity) -> Self {
        IntegratePlugin { damping, dashpot_velocity }
    }
}

impl Plugin for IntegratePlugin {
    fn run_state(&self, state: &mut RunState) {
        state.resource_with_config::<EnergyWatch>("integrate.energy_watch", EnergyWatch::keep_config);
        state.resource::<DriveWork>("integrate.drive_work");
    }
    fn name(&self) -> &'static str {
        "integrate"
    }
    fn reason(&self) -> String {
        match self.dashpot_velocity {
            DashpotVelocity::HalfStep => "velocity Verlet".to_owned(),
            DashpotVelocity::Predicted => "velocity Verlet, dashpots at the predicted end-of-step velocity".to_owned(),
        }
    }
    fn build(&self, ctx: &BuildCtx, world: &mut World, schedule: &mut Schedule) -> Result<(), String> {
        world.init_resource::<Blowup>();
        world.insert_resource(StepDistanceLimit(ctx.index.particles.r_min));
        world.insert_resource(StabilityContext { limit: ctx.binding.dt, which: ctx.binding.what, damping: self.damping });
        if self.dashpot_velocity == DashpotVelocity::Predicted {
            world.init_resource::<HalfKicks>();
        }
        schedule.add_systems(kick_and_drift.in_set(Stage::IntegrateFirst));
        let mut terms = world.resource_mut::<EnergyTerms>();
        terms.register("kinetic", Account::Held, kinetic_energy);
        terms.register_datum_dependent("potential", Account::Held, potential_energy);
        schedule.add_systems((final_kick, advance_clock).chain().in_set(Stage::IntegrateFinal));
        if ctx.ledger {
            terms.register("input", Account::Input, |world| world.resource::<DriveWork>().0);
            world.init_resource::<DriveWork>();
            let publish = |world: &mut World| {
                let bodies = Bodies::gather(world);
                world.insert_resource(bodies);
            };
            schedule.add_systems(publish.run_if(stepping).in_set(DiagnosticsSystems::MidStep));
            schedule.add_systems(accrue_drive_work.run_if(stepping).in_set(DiagnosticsSystems::Terms));
        }
        // The energy watch needs the input work: without the energy ledger, only scenes
        // without loads, driven particles or moving walls can be watched.
        if ctx.ledger || !ctx.energy_input {
            // At least 100 samples over a short run, one every 250 steps over a long one.
            let every = (ctx.steps / 100).clamp(1, ENERGY_WATCH_EVERY);
            world.insert_resource(EnergyWatch::new(every, ENERGY_WATCH_TOLERANCE));
            schedule.add_systems(watch_energy.run_if(stepping).run_if(EnergyWatch::due).in_set(DiagnosticsSystems::Watch));
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn half_kicks_under_constant_force_are_exact() {
        // Constant acceleration: two half-kicks of h = dt/2 give v = a t exactly.
        let g = DVec3::new(0.0, 0.0, -9.81);
        let (v, _) = half_kick(DVec3::ZERO, DVec3::ZERO, DVec3::ZERO, DVec3::ZERO, 2.0, 1.0, g, 0.5e-3);
        let (v, _) = half_kick(v, DVec3::ZERO, DVec3::ZERO, DVec3::ZERO, 2.0, 1.0, g, 0.5e-3);
        assert_eq!(v, g * 1e-3);
    }
}

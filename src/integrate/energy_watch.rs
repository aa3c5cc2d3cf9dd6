//! The energy watch: the second half of the stability watchdog. Whatever the contacts and
//! bonds do, the energy a scene holds (kinetic, potential, elastic) can never exceed what it
//! started with plus what entered it (particles spawned later, the work of loads, driven
//! particles and moving walls): dashpots, friction and damping only take energy out. A
//! scene holding more than that is creating energy — a step too large for its stiffness, a
//! rebound livelier than its restitution — even while no particle moves fast enough for
//! the displacement check. The losses are the slack of the bound, so it never fires on a
//! sound run; it is sampled every [`EnergyWatch::every`] steps.

use crate::world::components::*;
use crate::world::stability::{Blowup, BlowupReason, BlowupReport};
use crate::world::time::{Clock, StepParams};
use bevy_ecs::prelude::*;
use glam::DVec3;

/// State of the energy watch.
#[derive(Resource, Clone, Debug)]
pub struct EnergyWatch {
    /// Steps between samples.
    pub every: u64,
    /// Allowed excess, as a fraction of the largest energy in play so far.
    pub tolerance: f64,
    /// Energy held at the first sample plus that of particles seen since, J.
    budget: Option<f64>,
    /// Particles counted into the budget (ids below this).
    seen: u32,
    /// Largest kinetic plus elastic energy seen, J.
    scale: f64,
}

impl EnergyWatch {
    /// A watch sampling every `every` steps, allowing `tolerance` of the energy in play.
    pub fn new(every: u64, tolerance: f64) -> Self {
        Self { every: every.max(1), tolerance, budget: None, seen: 0, scale: 0.0 }
    }

    /// The excess over the budget as a fraction of the energy in play, after one sample of
    /// the held energy `held`, the kinetic plus elastic part of it `in_play`, the energy of
    /// the particles new since the last sample `entered` and the input work so far `input`.
    pub fn excess(&mut self, held: f64, in_play: f64, entered: f64, input: f64) -> f64 {
        let budget = match self.budget {
            Some(b) => b + entered,
            None => held,
        };
        self.budget = Some(budget);
        self.scale = self.scale.max(in_play);
        if self.scale > 0.0 { (held - budget - input) / self.scale } else { 0.0 }
    }
}

/// Samples the held energy and stops the run when the scene holds more than it may.
pub fn watch_energy(world: &mut World) {
    let held = crate::diagnostics::ledger::held_energy(world);
    let g = world.resource::<StepParams>().gravity;
    let seen = world.resource::<EnergyWatch>().seen;
    let mut q = world.query_filtered::<(&ParticleId, &Position, &Velocity, &AngularVelocity, &Mass, &MomentOfInertia, &Motion), With<Particle>>();
    let (mut entered, mut count, mut fastest) = (0.0, 0u32, (0u32, DVec3::ZERO, DVec3::ZERO));
    for (id, x, v, w, m, i, motion) in q.iter(world) {
        count += 1;
        if *motion != Motion::Free {
            continue;
        }
        if id.0 >= seen {
            entered += crate::diagnostics::energy::mechanical_energy(m.0, i.0, x.0, v.0, w.0, g);
        }
        if v.0.length_squared() > fastest.2.length_squared() {
            fastest = (id.0, x.0, v.0);
        }
    }
    let input = world.get_resource::<crate::diagnostics::ledger::LedgerTotals>().map_or(0.0, |t| t.input);
    let (excess, tolerance) = {
        let mut watch = world.resource_mut::<EnergyWatch>();
        let first = watch.budget.is_none();
        watch.seen = count;
        let e = watch.excess(held.total(), held.kinetic + held.contact + held.bond, if first { 0.0 } else { entered }, input);
        (e, watch.tolerance)
    };
    if excess > tolerance && world.resource::<Blowup>().0.is_none() {
        let clock = *world.resource::<Clock>();
        let dt = world.resource::<StepParams>().dt;
        world.resource_mut::<Blowup>().0 = Some(BlowupReport {
            reason: BlowupReason::EnergyCreated { excess },
            particle: fastest.0,
            step: clock.step + 1,
            time: clock.time + dt,
            position: fastest.1,
            velocity: fastest.2,
            cause: String::new(),
        });
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_budget_grows_with_entering_particles_and_input_only() {
        let mut w = EnergyWatch::new(10, 0.05);
        assert_eq!(w.excess(100.0, 10.0, 0.0, 0.0), 0.0, "the first sample sets the budget");
        // Energy turned from potential into kinetic: no excess.
        assert_eq!(w.excess(100.0, 40.0, 0.0, 0.0), 0.0);
        // 20 J entered with new particles, 5 J of input work: 125 J are allowed.
        assert_eq!(w.excess(125.0, 40.0, 20.0, 5.0), 0.0);
        // 4 J more than allowed, against 40 J in play.
        assert!((w.excess(129.0, 40.0, 0.0, 5.0) - 0.1).abs() < 1e-12);
    }
}

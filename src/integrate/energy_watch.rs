//! The energy watch: the second half of the stability watchdog. Whatever the contacts and
//! bonds do, the energy a scene holds (kinetic, potential, elastic: the registered held
//! terms) can never exceed what it started with plus what was put in (the registered input
//! terms: particles entering, and the work of loads, driven particles and moving walls while
//! the ledger integrates it): dashpots, friction and damping only take energy out. A scene
//! holding more than that is creating energy — a step too large for its stiffness, a
//! rebound livelier than its restitution — even while no particle moves fast enough for
//! the displacement check. The losses are the slack of the bound, so it never fires on a
//! sound run; it is sampled every [`EnergyWatch::every`] steps.

use crate::world::components::*;
use crate::world::energy::{balance, evaluate_terms, EnergyTerms};
use crate::world::stability::{Blowup, BlowupReason, BlowupReport};
use crate::world::time::Clock;
use bevy_ecs::prelude::*;
use glam::DVec3;

/// State of the energy watch.
#[derive(Resource, Clone, Debug, serde::Serialize, serde::Deserialize)]
pub struct EnergyWatch {
    /// Steps between samples.
    pub every: u64,
    /// Allowed excess, as a fraction of the largest energy in play so far.
    pub tolerance: f64,
    /// Held minus input energy at the first sample, J.
    base: Option<f64>,
    /// Largest kinetic plus elastic energy seen, J.
    scale: f64,
}

impl EnergyWatch {
    /// A watch sampling every `every` steps, allowing `tolerance` of the energy in play.
    pub fn new(every: u64, tolerance: f64) -> Self {
        Self { every: every.max(1), tolerance, base: None, scale: 0.0 }
    }

    /// Restart: the sampling interval and tolerance of the new build into a saved watch.
    pub fn keep_config(new: &Self, saved: &mut Self) {
        (saved.every, saved.tolerance) = (new.every, new.tolerance);
    }

    /// The excess over the budget as a fraction of the energy in play, after one sample of
    /// the held energy `held`, the kinetic plus elastic part of it `in_play` and the energy
    /// put in so far `input`.
    pub fn excess(&mut self, held: f64, in_play: f64, input: f64) -> f64 {
        let base = *self.base.get_or_insert(held - input);
        self.scale = self.scale.max(in_play);
        if self.scale > 0.0 { (held - input - base) / self.scale } else { 0.0 }
    }

    /// Run condition: steps 1, 1 + every, 1 + 2 every, … (the clock has advanced).
    pub fn due(clock: Res<Clock>, watch: Res<EnergyWatch>) -> bool {
        clock.step.saturating_sub(1).is_multiple_of(watch.every)
    }
}

/// Samples the registered energy terms and stops the run when the scene holds more than it may.
pub fn watch_energy(world: &mut World) {
    let values = evaluate_terms(world);
    let b = balance(world.resource::<EnergyTerms>().terms(), &values);
    let mut q = world.query_filtered::<(&ParticleId, &Position, &Velocity, &Motion), With<Particle>>();
    let mut fastest = (0u32, DVec3::ZERO, DVec3::ZERO);
    for (id, x, v, motion) in q.iter(world) {
        if *motion == Motion::Free && v.0.length_squared() > fastest.2.length_squared() {
            fastest = (id.0, x.0, v.0);
        }
    }
    let (excess, tolerance) = {
        let mut watch = world.resource_mut::<EnergyWatch>();
        (watch.excess(b.held, b.held_in_play, b.input), watch.tolerance)
    };
    if excess > tolerance && world.resource::<Blowup>().0.is_none() {
        let clock = *world.resource::<Clock>();
        world.resource_mut::<Blowup>().0 = Some(BlowupReport {
            reason: BlowupReason::EnergyCreated { excess },
            particle: fastest.0,
            step: clock.step,
            time: clock.time,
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
    fn the_budget_grows_with_the_input_only() {
        let mut w = EnergyWatch::new(10, 0.05);
        assert_eq!(w.excess(100.0, 10.0, 0.0), 0.0, "the first sample sets the budget");
        // Energy turned from potential into kinetic: no excess.
        assert_eq!(w.excess(100.0, 40.0, 0.0), 0.0);
        // 20 J entered with new particles, 5 J of input work: 125 J are allowed.
        assert_eq!(w.excess(125.0, 40.0, 25.0), 0.0);
        // 4 J more than allowed, against 40 J in play.
        assert!((w.excess(129.0, 40.0, 25.0) - 0.1).abs() < 1e-12);
        // Losses only lower the held energy: never an excess.
        assert!(w.excess(90.0, 40.0, 25.0) < 0.0);
    }
}

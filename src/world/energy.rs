//! Energy terms: each plugin registers what it holds (kinetic, elastic energy of its
//! elements), what it has lost (dashpots, friction, a brake ring's slip) and what it has put
//! in (work of loads, drives, moving walls; particles entering), each with a function that
//! reads the current value from the plugin's own resources. The ledger and the energy
//! watch sum whatever is registered, so a new dissipator closes the ledger without an edit
//! to it. Terms of the same name from several plugins (the contact elastic energy of the
//! pair and the wall contacts) are one column, their sum.

use crate::world::components::*;
use crate::world::time::StepParams;
use bevy_ecs::prelude::*;
use glam::DVec3;

/// How a term enters the energy balance.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum Account {
    /// Energy the scene holds now.
    Held,
    /// Energy lost since the start (dissipated).
    Lost,
    /// Work put in since the start, and energy brought in.
    Input,
}

/// Reads a term's current value (J) from the plugin's resources.
pub type Evaluate = fn(&mut World) -> f64;

/// One term: its ledger column (`energy_<name>_J`) and how it counts.
#[derive(Clone, Debug, PartialEq)]
pub struct EnergyTerm {
    /// Column name without the `energy_` prefix and the unit.
    pub name: String,
    /// How it enters the balance.
    pub account: Account,
    /// Its value depends on the datum of gravity's potential (potential energy, the
    /// energy particles enter with): left out of the scale closure errors are measured by.
    pub datum_dependent: bool,
}

/// The registered terms, in registration (build) order. Always present.
#[derive(Resource, Clone, Debug, Default)]
pub struct EnergyTerms {
    terms: Vec<EnergyTerm>,
    /// (term, function) pairs; a term may have several functions (one per plugin).
    parts: Vec<(usize, Evaluate)>,
}

impl EnergyTerms {
    /// Registers a term with the function that reads its value. A name registered before
    /// (by another plugin) adds this part to it; it must count the same way.
    pub fn register(&mut self, name: &str, account: Account, value: Evaluate) {
        self.register_term(EnergyTerm { name: name.to_owned(), account, datum_dependent: false }, value);
    }

    /// [`Self::register`] for a term whose value depends on the datum of the potential.
    pub fn register_datum_dependent(&mut self, name: &str, account: Account, value: Evaluate) {
        self.register_term(EnergyTerm { name: name.to_owned(), account, datum_dependent: true }, value);
    }

    fn register_term(&mut self, term: EnergyTerm, value: Evaluate) {
        let k = match self.terms.iter().position(|t| t.name == term.name) {
            Some(k) => {
                assert_eq!(self.terms[k], term, "the energy term \"{}\" is registered twice with different accounts", term.name);
                k
            }
            None => {
                self.terms.push(term);
                self.terms.len() - 1
            }
        };
        self.parts.push((k, value));
    }

    /// The terms, in registration order.
    pub fn terms(&self) -> &[EnergyTerm] {
        &self.terms
    }
}

/// The current value of every registered term (J), in registration order: the sum of its
/// parts, each in the order the plugins registered them.
pub fn evaluate_terms(world: &mut World) -> Vec<f64> {
    let Some(terms) = world.get_resource::<EnergyTerms>().cloned() else { return Vec::new() };
    let mut values = vec![0.0; terms.terms.len()];
    for (k, value) in terms.parts {
        values[k] += value(world);
    }
    values
}

/// Sums of evaluated terms, J.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Balance {
    /// Energy held now (with the potential energy).
    pub held: f64,
    /// Energy lost since the start.
    pub lost: f64,
    /// Work put in and energy brought in since the start.
    pub input: f64,
    /// The held energy in play: without the datum-dependent terms (kinetic plus elastic).
    pub held_in_play: f64,
    /// The input without the datum-dependent terms: the work of loads, drives and walls.
    pub input_work: f64,
}

impl Balance {
    /// Held + lost − input: constant while the books close.
    pub fn total(&self) -> f64 {
        self.held + self.lost - self.input
    }

    /// The size of the energy in play, the scale of a closure error: held (kinetic and
    /// elastic), lost, and the input work.
    pub fn in_play(&self) -> f64 {
        self.held_in_play + self.lost + self.input_work.abs()
    }
}

/// The balance of `values` (from [`evaluate_terms`]) over `terms`.
pub fn balance(terms: &[EnergyTerm], values: &[f64]) -> Balance {
    let mut b = Balance::default();
    for (t, &v) in terms.iter().zip(values) {
        match (t.account, t.datum_dependent) {
            (Account::Held, false) => b.held_in_play += v,
            (Account::Input, false) => b.input_work += v,
            _ => {}
        }
        match t.account {
            Account::Held => b.held += v,
            Account::Lost => b.lost += v,
            Account::Input => b.input += v,
        }
    }
    b
}

/// Translational and rotational kinetic energy of (v, ω, m, I) tuples, J (summed in the
/// given order: deterministic).
pub fn kinetic_energy(particles: impl Iterator<Item = (DVec3, DVec3, f64, f64)>) -> (f64, f64) {
    particles.fold((0.0, 0.0), |(trans, rot), (v, w, m, i)| (trans + 0.5 * m * v.length_squared(), rot + 0.5 * i * w.length_squared()))
}

/// Kinetic (translation and rotation) plus gravitational potential energy −m g·x of one
/// particle of mass `m` and moment of inertia `inertia`, J.
pub fn mechanical_energy(m: f64, inertia: f64, x: DVec3, v: DVec3, w: DVec3, gravity: DVec3) -> f64 {
    0.5 * m * v.length_squared() + 0.5 * inertia * w.length_squared() - m * gravity.dot(x)
}

/// The particle state by id as the energy terms read it, with the velocities the force
/// stages saw (mid-step). Published after each step while the ledger is written.
#[derive(Resource, Clone, Debug, Default)]
pub struct Bodies {
    /// Centres, m.
    pub x: Vec<DVec3>,
    /// Velocities at the end of the step, m/s.
    pub v: Vec<DVec3>,
    /// Angular velocities at the end of the step, rad/s.
    pub w: Vec<DVec3>,
    /// Velocities at mid-step, as the force stages saw them, m/s.
    pub v_half: Vec<DVec3>,
    /// Angular velocities at mid-step, rad/s.
    pub w_half: Vec<DVec3>,
    /// Radii, m.
    pub r: Vec<f64>,
    /// Masses, kg.
    pub m: Vec<f64>,
    /// Material indices.
    pub material: Vec<u16>,
    /// Free, fixed or driven.
    pub motion: Vec<Motion>,
    /// Forces of the step, N.
    pub force: Vec<DVec3>,
    /// Torques of the step, N·m.
    pub torque: Vec<DVec3>,
}

impl Bodies {
    /// Gathers the state at the end of a step; the mid-step velocities undo the final half-kick.
    pub fn gather(world: &mut World) -> Bodies {
        let (dt, g) = {
            let s = world.resource::<StepParams>();
            (s.dt, s.gravity)
        };
        type Row<'a> = (&'a ParticleId, &'a Position, &'a Velocity, &'a AngularVelocity, &'a Radius, &'a Mass, &'a MomentOfInertia, &'a MaterialIndex, &'a Motion, &'a Force, &'a Torque);
        let mut q = world.query_filtered::<Row, With<Particle>>();
        let n = q.iter(world).len();
        let mut b = Bodies {
            x: vec![DVec3::ZERO; n],
            v: vec![DVec3::ZERO; n],
            w: vec![DVec3::ZERO; n],
            v_half: vec![DVec3::ZERO; n],
            w_half: vec![DVec3::ZERO; n],
            r: vec![0.0; n],
            m: vec![0.0; n],
            material: vec![0; n],
            motion: vec![Motion::Free; n],
            force: vec![DVec3::ZERO; n],
            torque: vec![DVec3::ZERO; n],
        };
        for (id, x, v, w, r, m, inertia, mat, motion, f, t) in q.iter(world) {
            let k = id.0 as usize;
            (b.x[k], b.v[k], b.w[k], b.r[k], b.m[k], b.material[k], b.motion[k], b.force[k], b.torque[k]) = (x.0, v.0, w.0, r.0, m.0, mat.0, *motion, f.0, t.0);
            (b.v_half[k], b.w_half[k]) = match motion {
                Motion::Free => (v.0 - (f.0 / m.0 + g) * (0.5 * dt), w.0 - t.0 / inertia.0 * (0.5 * dt)),
                _ => (v.0, w.0),
            };
        }
        b
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn same_names_sum_and_datum_dependent_terms_stay_out_of_the_scale() {
        let mut world = World::new();
        let mut terms = EnergyTerms::default();
        terms.register_datum_dependent("potential", Account::Held, |_| -5.0);
        terms.register("contact_elastic", Account::Held, |_| 1.0);
        terms.register("friction", Account::Lost, |_| 2.0);
        terms.register("contact_elastic", Account::Held, |_| 0.5);
        terms.register("input", Account::Input, |_| 3.0);
        terms.register_datum_dependent("entered", Account::Input, |_| 4.0);
        world.insert_resource(terms.clone());
        let values = evaluate_terms(&mut world);
        assert_eq!(terms.terms().len(), 5, "the two contact_elastic parts are one term");
        assert_eq!(values, vec![-5.0, 1.5, 2.0, 3.0, 4.0]);
        let b = balance(terms.terms(), &values);
        assert_eq!(b, Balance { held: -3.5, lost: 2.0, input: 7.0, held_in_play: 1.5, input_work: 3.0 });
        assert_eq!((b.total(), b.in_play()), (-3.5 + 2.0 - 7.0, 1.5 + 2.0 + 3.0));
    }

    #[test]
    #[should_panic(expected = "different accounts")]
    fn a_name_cannot_change_its_account() {
        let mut terms = EnergyTerms::default();
        terms.register("damping", Account::Lost, |_| 0.0);
        terms.register("damping", Account::Held, |_| 0.0);
    }
}

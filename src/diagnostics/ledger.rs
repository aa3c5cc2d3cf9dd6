//! The energy ledger of a whole scene: one column per registered energy term — what the
//! scene holds (kinetic, potential, elastic in contacts and bonds), what it has lost
//! (dashpots, friction, damping, broken bonds), what was put in (loads, drives, moving walls,
//! particles entering) — then the closure error held + lost − input − (the same at the first
//! sample). The plugins own their terms (`crate::world::energy`); the ledger only sums them.

use super::{Column, Diagnostic};
use crate::world::energy::{balance, evaluate_terms, EnergyTerm, EnergyTerms};
use bevy_ecs::prelude::*;

/// The ledger's series.
pub struct EnergyLedger {
    start: Option<f64>,
    scale: f64,
    /// The registered terms, in registration order.
    terms: Vec<EnergyTerm>,
    /// Column order: held, then lost, then input, each in registration order.
    order: Vec<usize>,
}

impl EnergyLedger {
    /// The ledger over the terms registered so far (every plugin but the outputs has built).
    pub fn new(terms: &EnergyTerms) -> Self {
        let terms = terms.terms().to_vec();
        let mut order: Vec<usize> = (0..terms.len()).collect();
        order.sort_by_key(|&k| terms[k].account);
        EnergyLedger { start: None, scale: 0.0, terms, order }
    }
}

impl Diagnostic for EnergyLedger {
    fn columns(&self) -> Vec<Column> {
        let names = self.order.iter().map(|&k| self.terms[k].name.clone()).chain(["closure_error".to_owned()]);
        let mut c: Vec<Column> = names.map(|n| Column::new(format!("energy_{n}"), "J")).collect();
        c.push(Column::new("energy_closure_relative", ""));
        c
    }

    fn sample(&mut self, world: &mut World) -> Vec<f64> {
        let values = evaluate_terms(world);
        let b = balance(&self.terms, &values);
        let total = b.total();
        let start = *self.start.get_or_insert(total);
        // The scale of the closure: the largest energy that has been in play so far.
        self.scale = self.scale.max(b.in_play());
        let error = total - start;
        let mut row: Vec<f64> = self.order.iter().map(|&k| values[k]).collect();
        row.extend([error, error / self.scale.max(f64::MIN_POSITIVE)]);
        row
    }

    fn save_state(&self) -> Vec<u8> {
        crate::world::series::encode_state(&(self.start, self.scale))
    }

    fn restore_state(&mut self, state: &[u8]) -> Result<(), String> {
        (self.start, self.scale) = crate::world::series::decode_state("energy ledger", state)?;
        Ok(())
    }
}

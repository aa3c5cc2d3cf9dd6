//! Energy terms a plugin registers with the ledger: what it holds (elastic energy of its
//! elements), what it has lost (dissipated), what it has put in (work of a drive). The
//! plugin keeps the running value up to date in [`EnergyTerms`]; the ledger adds one column
//! per term and sums them into its closure, so a new dissipator closes the ledger without
//! an edit to it.

use bevy_ecs::prelude::*;

/// How a term enters the energy balance.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Account {
    /// Energy the scene holds now (elastic energy of an element).
    Held,
    /// Energy lost since the start (dissipated).
    Lost,
    /// Work put in since the start.
    Input,
}

/// One registered term: its ledger column (`energy_<name>_J`), its account, its value, J.
#[derive(Clone, Debug, PartialEq)]
pub struct EnergyTerm {
    /// Column name without the `energy_` prefix and the unit.
    pub name: String,
    /// How it enters the balance.
    pub account: Account,
    /// Current value, J.
    pub value: f64,
}

impl EnergyTerm {
    /// A term starting at zero.
    pub fn new(name: impl Into<String>, account: Account) -> Self {
        EnergyTerm { name: name.into(), account, value: 0.0 }
    }
}

/// The registered terms of every plugin, in registration order. Present when the ledger is
/// written; a plugin finds its terms by name.
#[derive(Resource, Clone, Debug, Default)]
pub struct EnergyTerms(pub Vec<EnergyTerm>);

impl EnergyTerms {
    /// Sets the value of the term `name` (registered by the plugin at build).
    pub fn set(&mut self, name: &str, value: f64) {
        if let Some(t) = self.0.iter_mut().find(|t| t.name == name) {
            t.value = value;
        }
    }

    /// Held + lost − input over the registered terms, J.
    pub fn balance(&self) -> f64 {
        self.0
            .iter()
            .map(|t| match t.account {
                Account::Held | Account::Lost => t.value,
                Account::Input => -t.value,
            })
            .sum()
    }
}

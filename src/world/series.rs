//! Series: a column (name and unit) and the [`Diagnostic`] trait that measures columns from
//! the world. The diagnostics plugin writes them; any plugin may add its own (a dissipator's
//! force and slip) through [`crate::plugin::Plugin::series`].

use bevy_ecs::prelude::*;
use serde::de::DeserializeOwned;
use serde::Serialize;

/// One column: a name and its unit ("" for a ratio or a count).
#[derive(Clone, Debug, PartialEq)]
pub struct Column {
    /// Name, e.g. `Cab5_max_tension`.
    pub name: String,
    /// SI unit, e.g. `N`.
    pub unit: &'static str,
}

impl Column {
    /// A column of a quantity in `unit`.
    pub fn new(name: impl Into<String>, unit: &'static str) -> Self {
        Self { name: name.into(), unit }
    }

    /// Whether the column reads as a curve over time: not a coordinate (`mesh_max_tension_x`
    /// in m) and not an event time (`debris_impact_time` in s). Plots and the recording's
    /// layout leave the others out; the CSV and the recording keep them.
    pub fn is_curve(&self) -> bool {
        let coordinate = self.unit == "m" && ["_x", "_y", "_z"].iter().any(|axis| self.name.ends_with(axis));
        !coordinate && self.unit != "s"
    }

    /// CSV header cell and Rerun entity name: `name_unit` (`name` alone without a unit),
    /// the unit spelled in ASCII without a slash (`m2`, `m_per_s`).
    pub fn header(&self) -> String {
        if self.unit.is_empty() { self.name.clone() } else { format!("{}_{}", self.name, self.unit.replace('²', "2").replace('/', "_per_")) }
    }
}

/// A diagnostic: the columns it adds and how it measures them.
pub trait Diagnostic: Send + Sync + 'static {
    /// Its columns, in order.
    fn columns(&self) -> Vec<Column>;
    /// One value per column, measured now.
    fn sample(&mut self, world: &mut World) -> Vec<f64>;
    /// What it carries from one sample to the next, encoded (a checkpoint holds it; most
    /// diagnostics measure afresh each time and carry nothing).
    fn save_state(&self) -> Vec<u8> {
        Vec::new()
    }
    /// Puts back what [`Diagnostic::save_state`] gave.
    fn restore_state(&mut self, _state: &[u8]) -> Result<(), String> {
        Ok(())
    }
    /// Name of its system (`flexdem check` lists it): by default its first column's.
    fn name(&self) -> String {
        self.columns().first().map_or_else(|| "series".to_owned(), |c| c.name.clone())
    }
}

/// [`Diagnostic::save_state`] of a serde value.
pub fn encode_state<S: Serialize>(state: &S) -> Vec<u8> {
    postcard::to_stdvec(state).expect("a diagnostic's state encodes")
}

/// [`Diagnostic::restore_state`] of a serde value; the error names the diagnostic.
pub fn decode_state<S: DeserializeOwned>(name: &str, bytes: &[u8]) -> Result<S, String> {
    postcard::from_bytes(bytes).map_err(|e| format!("the checkpoint's state of the diagnostic {name} does not decode: {e}"))
}

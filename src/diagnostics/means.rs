//! Time means of series columns, from every step: the mean over the window that ends at each
//! row, not a sample. A contact force sampled every 10 ms reads whatever chatter that step
//! had (the study's wall: 392–582 kN for the same run, depending on the sampling phase); its
//! mean over 10 or 50 ms is what a load cell behind a barrier reads.

use super::SeriesTable;
use crate::world::checked::positive;
use crate::world::time::Clock;
use bevy_ecs::prelude::*;
use serde::Deserialize;
use std::collections::VecDeque;

/// One entry of a `Csv` output's `means`: a column and the windows to average it over.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct MeanSpec {
    /// Header of the column, as in the CSV, e.g. `barrier_normal_force_N`.
    pub column: String,
    /// Window lengths, s, each a whole number of sampling intervals (e.g. `[0.01, 0.05]`).
    pub windows: Vec<Window>,
}

/// A window length, s.
#[derive(Clone, Copy, Debug, Deserialize, PartialEq)]
#[serde(transparent)]
pub struct Window(#[serde(deserialize_with = "positive")] pub f64);

impl Window {
    /// Its name in a column: `10ms`, `2.5ms`.
    pub fn label(self) -> String {
        let ms = (self.0 * 1e3 * 1e6).round() / 1e6;
        format!("{ms}ms")
    }

    /// Sampling intervals it spans, if a whole number of them.
    pub fn intervals(self, interval: f64) -> Option<usize> {
        let n = self.0 / interval;
        (n.round() >= 1.0 && (n - n.round()).abs() < 1e-6 * n).then(|| n.round() as usize)
    }
}

/// The running sums of one column.
#[derive(serde::Serialize, serde::Deserialize)]
struct Mean {
    /// Column averaged.
    source: usize,
    /// Sum and step count since the last row.
    sum: f64,
    steps: u64,
    /// Sums and step counts of the last intervals, newest last.
    history: VecDeque<(f64, u64)>,
    /// (column written, intervals in its window).
    outputs: Vec<(usize, usize)>,
}

/// Every mean of the table, accumulated each step and written at each row.
#[derive(Resource, Default, serde::Serialize, serde::Deserialize)]
pub struct TimeMeans {
    means: Vec<Mean>,
    /// Step whose values were last added (the sampling pass at a run's end revisits it).
    accumulated_step: Option<u64>,
}

impl TimeMeans {
    /// Adds the mean columns of `specs` to the table (after every diagnostic's); an error
    /// names the column or window that cannot be averaged.
    pub fn new(specs: &[MeanSpec], table: &mut SeriesTable, interval: f64) -> Result<Self, String> {
        let mut means = Vec::new();
        for spec in specs {
            let source = table.column(&spec.column).filter(|&c| c > 0).ok_or_else(|| {
                let headers: Vec<String> = table.columns.iter().skip(1).map(|c| c.header()).collect();
                format!("outputs: Csv: means: no column \"{}\" to average (columns: {})", spec.column, headers.join(", "))
            })?;
            let column = table.columns[source].clone();
            let mut outputs = Vec::new();
            for w in &spec.windows {
                let n = w.intervals(interval).ok_or_else(|| {
                    format!("outputs: Csv: means: the window {} s of \"{}\" is not a whole number of sampling intervals ({interval} s)", w.0, spec.column)
                })?;
                let first = table.add_columns(vec![super::Column::new(format!("{}_mean_{}", column.name, w.label()), column.unit)]);
                outputs.push((first, n));
            }
            means.push(Mean { source, sum: 0.0, steps: 0, history: VecDeque::new(), outputs });
        }
        Ok(TimeMeans { means, accumulated_step: None })
    }

    /// The columns whose diagnostics must measure at every step.
    pub fn sources(&self) -> impl Iterator<Item = usize> + '_ {
        self.means.iter().map(|m| m.source)
    }

    /// Closes the interval that ends at this row: writes every window's mean into the row.
    /// A window longer than the run so far averages what there is.
    pub fn close_interval(&mut self, row: &mut [f64]) {
        for m in &mut self.means {
            m.history.push_back((m.sum, m.steps));
            let longest = m.outputs.iter().map(|o| o.1).max().unwrap_or(1);
            while m.history.len() > longest {
                m.history.pop_front();
            }
            for &(column, n) in &m.outputs {
                let (sum, steps) = m.history.iter().rev().take(n).fold((0.0, 0u64), |a, h| (a.0 + h.0, a.1 + h.1));
                row[column] = sum / steps.max(1) as f64;
            }
            (m.sum, m.steps) = (0.0, 0);
        }
    }
}

/// Adds this step's values of the averaged columns (once per step).
pub fn accumulate_means(clock: Res<Clock>, table: Res<SeriesTable>, mut means: ResMut<TimeMeans>) {
    if means.accumulated_step == Some(clock.step) {
        return;
    }
    means.accumulated_step = Some(clock.step);
    for m in &mut means.means {
        m.sum += table.current[m.source];
        m.steps += 1;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn windows_are_whole_numbers_of_intervals_and_name_their_columns() {
        assert_eq!(Window(0.05).intervals(0.01), Some(5));
        assert_eq!(Window(0.01).intervals(0.01), Some(1));
        assert_eq!(Window(0.015).intervals(0.01), None);
        assert_eq!(Window(0.005).intervals(0.01), None);
        assert_eq!((Window(0.01).label(), Window(0.05).label(), Window(0.0025).label()), ("10ms".into(), "50ms".into(), "2.5ms".into()));
    }
}

//! The sweep's report, from `sweep.csv` alone: per setting the mean wall time and its
//! speed-up against the reference setting, each observable as mean ± ensemble spread, its
//! relative error against the reference and a verdict against the tolerance; the observed
//! order of convergence in the time step; the cheapest setting within the tolerance;
//! `sweep.md` and one PNG of error against wall time.

use super::config::SweepSpec;
use super::observe::{mean_and_spread, order_of_convergence};
use super::record::RunRecord;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// One setting, over its ensemble.
#[derive(Clone, Debug)]
pub struct SettingSummary {
    /// Index of the setting.
    pub setting: usize,
    /// Its label.
    pub label: String,
    /// Its time step, s.
    pub dt: f64,
    /// Runs that finished ("ok") / runs recorded.
    pub ok_runs: usize,
    /// Runs recorded.
    pub runs: usize,
    /// Mean wall time, s.
    pub wall: f64,
    /// Mean and spread of each observable over the finished runs (`None`: undefined).
    pub values: Vec<Option<(f64, f64)>>,
    /// Relative error of each observable's mean against its reference.
    pub errors: Vec<Option<f64>>,
    /// Why runs of this setting stopped (first message).
    pub stopped: Option<String>,
}

impl SettingSummary {
    /// Every observable is defined, every run finished and every error is within `tol`.
    pub fn within(&self, tol: f64) -> bool {
        self.ok_runs == self.runs && self.errors.iter().all(|e| e.is_some_and(|e| e <= tol))
    }
}

/// The report of a sweep.
#[derive(Clone, Debug)]
pub struct Report {
    /// Per setting, in order (settings without a recorded run are left out).
    pub settings: Vec<SettingSummary>,
    /// The reference value of each observable (`None`: its reference setting has none).
    pub references: Vec<Option<f64>>,
    /// The observed order of convergence in dt of each observable (the least-squares slope
    /// of log error against log dt), when dt is the only knob with several values, and
    /// whether the error grows monotonically with dt (if not, the slope is a fit over a
    /// range that is not asymptotic, not an order).
    pub orders: Vec<Option<(f64, bool)>>,
    /// The cheapest setting within the tolerance.
    pub recommended: Option<usize>,
}

/// Summarises the recorded runs.
pub fn summarise(spec: &SweepSpec, settings: usize, runs: &[RunRecord]) -> Report {
    let n_obs = spec.observables.len();
    let mut summaries: Vec<SettingSummary> = Vec::new();
    for s in 0..settings {
        let mine: Vec<&RunRecord> = runs.iter().filter(|r| r.setting == s).collect();
        let Some(first) = mine.first() else { continue };
        let ok: Vec<&&RunRecord> = mine.iter().filter(|r| r.status == "ok").collect();
        // Wall time and step of the runs that stepped (a refused one has neither).
        let stepped: Vec<&&RunRecord> = mine.iter().filter(|r| r.steps > 0 && r.dt.is_finite()).collect();
        let values = (0..n_obs)
            .map(|k| {
                let v: Vec<f64> = ok.iter().filter_map(|r| r.observables[k]).collect();
                (!v.is_empty() && v.len() == ok.len()).then(|| mean_and_spread(&v))
            })
            .collect();
        summaries.push(SettingSummary {
            setting: s,
            label: first.label.clone(),
            dt: stepped.first().map_or(f64::NAN, |r| r.dt),
            ok_runs: ok.len(),
            runs: mine.len(),
            wall: if stepped.is_empty() { f64::NAN } else { stepped.iter().map(|r| r.wall).sum::<f64>() / stepped.len() as f64 },
            values,
            errors: vec![None; n_obs],
            stopped: mine.iter().find(|r| r.status != "ok").map(|r| r.status.clone()),
        });
    }
    let reference_row = summaries.iter().find(|s| s.setting == spec.reference_setting).cloned();
    let references: Vec<Option<f64>> = (0..n_obs)
        .map(|k| spec.observables[k].reference.or_else(|| reference_row.as_ref().and_then(|r| r.values[k].map(|v| v.0))))
        .collect();
    for s in &mut summaries {
        s.errors = (0..n_obs)
            .map(|k| match (s.values[k], references[k], spec.observables[k].scale) {
                (Some((mean, _)), Some(r), Some(scale)) => Some((mean - r).abs() / scale),
                (Some((mean, _)), Some(r), None) if r != 0.0 => Some((mean - r).abs() / r.abs()),
                // A zero reference has no relative error (given ones are not zero without a scale).
                _ => None,
            })
            .collect();
    }
    // Order in dt: only when dt alone varies, over the settings with an error (the
    // reference setting's own error against itself is zero and left out).
    let dt_only = spec.knobs.iter().all(|k| k.name() == "dt" || k.len() == 1);
    let orders = (0..n_obs)
        .map(|k| {
            if !dt_only {
                return None;
            }
            let own = spec.observables[k].reference.is_none();
            let mut pts: Vec<(f64, f64)> = summaries
                .iter()
                .filter(|s| !(own && s.setting == spec.reference_setting) && s.dt.is_finite())
                .filter_map(|s| Some((s.dt, s.errors[k]?)))
                .collect();
            pts.sort_by(|a, b| a.0.total_cmp(&b.0));
            let monotone = pts.windows(2).all(|w| w[1].1 >= w[0].1);
            order_of_convergence(&pts).map(|p| (p, monotone))
        })
        .collect();
    let recommended = summaries
        .iter()
        .filter(|s| s.within(spec.tolerance) && s.wall.is_finite())
        .min_by(|a, b| a.wall.total_cmp(&b.wall))
        .map(|s| s.setting);
    Report { settings: summaries, references, orders, recommended }
}

/// A relative error in percent: `0.045 %`, `2.8e-3 %`.
fn pct(e: f64) -> String {
    if e < 1e-4 { format!("{:.1e} %", 100.0 * e) } else { format!("{:.3} %", 100.0 * e) }
}

/// `sweep.md`: the table per setting, the orders of convergence and the recommendation.
pub fn markdown(spec: &SweepSpec, report: &Report, command: &str) -> String {
    let mut md = String::new();
    let _ = writeln!(md, "# Sweep {}\n", spec.name);
    let _ = writeln!(md, "Scenario `{}`; {} settings × {} runs; tolerance {}. Made by `{command}`; the runs are in `sweep.csv`.\n", spec.scenario, report.settings.len(), spec.ensemble.runs, pct(spec.tolerance));
    let _ = writeln!(md, "| observable | column | measure | reference |\n|---|---|---|---|");
    for (k, o) in spec.observables.iter().enumerate() {
        let mut r = match (o.reference, report.references[k]) {
            (Some(r), _) => format!("{r:.6e} (given)"),
            (None, Some(r)) => format!("{r:.6e} (setting {})", spec.reference_setting),
            (None, None) => "none".to_owned(),
        };
        if let Some(scale) = o.scale {
            r += &format!("; errors relative to {scale:e}");
        }
        let _ = writeln!(md, "| {} | `{}` | {} | {r} |", o.name, o.column, o.measure.describe());
    }
    let wall_ref = report.settings.iter().find(|s| s.setting == spec.reference_setting).map(|s| s.wall);
    let _ = write!(md, "\n| setting | dt (s) | wall (s) | speed-up |");
    for o in &spec.observables {
        let _ = write!(md, " {} | error |", o.name);
    }
    let _ = write!(md, " verdict |\n|---|---|---|---|");
    for _ in &spec.observables {
        let _ = write!(md, "---|---|");
    }
    let _ = writeln!(md, "---|");
    for s in &report.settings {
        let speedup = match wall_ref {
            Some(w) if w.is_finite() && s.wall.is_finite() && s.wall > 0.0 => format!("{:.2}×", w / s.wall),
            _ => "–".to_owned(),
        };
        let _ = write!(md, "| {}: {} | {:.3e} | {:.3e} | {speedup} |", s.setting, s.label, s.dt, s.wall);
        for k in 0..spec.observables.len() {
            let v = match s.values[k] {
                Some((m, sd)) if s.ok_runs > 1 => format!("{m:.5e} ± {sd:.1e}"),
                Some((m, _)) => format!("{m:.5e}"),
                None => "–".to_owned(),
            };
            let e = s.errors[k].map_or("–".to_owned(), pct);
            let _ = write!(md, " {v} | {e} |");
        }
        let verdict = match &s.stopped {
            Some(why) => format!("{} of {} runs stopped: {why}", s.runs - s.ok_runs, s.runs),
            None if s.within(spec.tolerance) => "within tolerance".to_owned(),
            None => "outside".to_owned(),
        };
        let _ = writeln!(md, " {verdict} |");
    }
    if report.orders.iter().any(Option::is_some) {
        let _ = writeln!(md, "\nObserved order of convergence in dt (least-squares slope of log error against log dt):\n");
        for (o, p) in spec.observables.iter().zip(&report.orders) {
            match p {
                Some((p, true)) => {
                    let _ = writeln!(md, "- {}: {p:.2}", o.name);
                }
                Some((p, false)) => {
                    let _ = writeln!(md, "- {}: {p:.2} (the error does not grow steadily with dt: a fitted slope, not an asymptotic order)", o.name);
                }
                None => {}
            }
        }
    }
    let _ = writeln!(md, "\n{}", recommendation(spec, report));
    md
}

/// One sentence: the cheapest setting within the tolerance, or that none is.
pub fn recommendation(spec: &SweepSpec, report: &Report) -> String {
    match report.recommended.and_then(|k| report.settings.iter().find(|s| s.setting == k)) {
        // The reference setting is within any tolerance of itself: say what that means.
        Some(s) if s.setting == spec.reference_setting && spec.observables.iter().any(|o| o.reference.is_none()) => format!(
            "No setting cheaper than the reference (setting {}, {}) is within {} of it on every observable: keep it, or widen the tolerance.",
            s.setting,
            s.label,
            pct(spec.tolerance)
        ),
        Some(s) => {
            let worst = s.errors.iter().flatten().fold(0.0f64, |a, &b| a.max(b));
            format!("Recommended: setting {} ({}), the cheapest within {}: {:.3e} s of wall time, largest error {}.", s.setting, s.label, pct(spec.tolerance), s.wall, pct(worst))
        }
        None => format!("No setting is within {} of the reference on every observable.", pct(spec.tolerance)),
    }
}

/// Error (log) against wall time (log), one colour per observable: every setting as a
/// dot, and a line along the least error reached for each wall time (with several knobs,
/// settings in wall-time order are not one knob's refinement); returns the file.
pub fn plot(spec: &SweepSpec, report: &Report, dir: &Path) -> Result<Option<PathBuf>, String> {
    let curves: Vec<(String, Vec<(f64, f64)>)> = spec
        .observables
        .iter()
        .enumerate()
        .map(|(k, o)| {
            let mut pts: Vec<(f64, f64)> = report.settings.iter().filter_map(|s| Some((s.wall, s.errors[k].filter(|e| *e > 0.0)?))).collect();
            pts.sort_by(|a, b| a.0.total_cmp(&b.0));
            (o.name.clone(), pts)
        })
        .filter(|c| !c.1.is_empty())
        .collect();
    if curves.is_empty() {
        return Ok(None);
    }
    let path = dir.join("error_vs_wall_time.png");
    let curves: Vec<crate::plot::Curve> = curves.iter().map(|(name, pts)| crate::plot::Curve { label: name, points: pts.clone() }).collect();
    crate::plot::log_log_front_plot(&path, &format!("{}: error against run time", spec.name), "wall time (s)", "relative error", &curves)?;
    Ok(Some(path))
}

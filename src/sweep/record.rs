//! `sweep.csv`: one row per finished run, appended as the run ends (the `csv` crate does
//! the quoting: a setting's label and a stop message contain spaces, commas and quotes).
//! Reading it back is how an interrupted sweep resumes and how the report is made.

use std::fs::OpenOptions;
use std::path::Path;

/// What one run gave.
#[derive(Clone, Debug, PartialEq)]
pub struct RunRecord {
    /// Index of its setting.
    pub setting: usize,
    /// Ensemble member (0: unperturbed).
    pub member: usize,
    /// The setting as text.
    pub label: String,
    /// Its time step, s.
    pub dt: f64,
    /// Steps run.
    pub steps: u64,
    /// Particles of the scene.
    pub particles: usize,
    /// Wall time of the stepping, s.
    pub wall: f64,
    /// `ok`, or why the run stopped (its observables are then those up to the stop).
    pub status: String,
    /// The observables, in the sweep file's order (`None`: not defined for this run).
    pub observables: Vec<Option<f64>>,
}

impl RunRecord {
    /// Particle-steps per second of wall time.
    pub fn speed(&self) -> f64 {
        self.particles as f64 * self.steps as f64 / self.wall.max(f64::MIN_POSITIVE)
    }
}

const FIXED: [&str; 9] = ["setting", "member", "label", "dt_s", "steps", "particles", "wall_s", "particle_steps_per_s", "status"];

/// The header of a sweep with these observables.
pub fn header(observables: &[String]) -> Vec<String> {
    FIXED.iter().map(|s| s.to_string()).chain(observables.iter().cloned()).collect()
}

/// The runs already in `path` (none if it does not exist). A file written by a sweep with
/// other observables is an error: resuming into it would mix two sweeps.
pub fn read(path: &Path, observables: &[String]) -> Result<Vec<RunRecord>, String> {
    // An empty file is what a sweep stopped before its first row leaves.
    if std::fs::metadata(path).map_or(true, |m| m.len() == 0) {
        return Ok(Vec::new());
    }
    let fail = |e: &dyn std::fmt::Display| format!("cannot read {}: {e}", path.display());
    let mut reader = csv::ReaderBuilder::new().flexible(true).from_path(path).map_err(|e| fail(&e))?;
    let found: Vec<String> = reader.headers().map_err(|e| fail(&e))?.iter().map(str::to_owned).collect();
    if found != header(observables) {
        return Err(format!(
            "{} was written by another sweep (its columns: {}): move it away to start this one afresh",
            path.display(),
            found.join(", ")
        ));
    }
    let mut runs = Vec::new();
    let rows: Vec<csv::StringRecord> = reader.records().collect::<Result<_, _>>().map_err(|e| fail(&e))?;
    let last = rows.len().saturating_sub(1);
    for (k, row) in rows.into_iter().enumerate() {
        if row.len() != found.len() {
            // A row cut by a stop in the middle of its append is dropped (its run is redone).
            if k == last {
                break;
            }
            return Err(format!("{}: row {} has {} fields, the header {}", path.display(), k + 2, row.len(), found.len()));
        }
        let bad = |what: &str| format!("{}: row {} has no valid {what}", path.display(), k + 2);
        let num = |i: usize| row.get(i).and_then(|v| v.parse::<f64>().ok());
        runs.push(RunRecord {
            setting: row[0].parse().map_err(|_| bad("setting"))?,
            member: row[1].parse().map_err(|_| bad("member"))?,
            label: row[2].to_owned(),
            dt: num(3).ok_or_else(|| bad("dt_s"))?,
            steps: row[4].parse().map_err(|_| bad("steps"))?,
            particles: row[5].parse().map_err(|_| bad("particles"))?,
            wall: num(6).ok_or_else(|| bad("wall_s"))?,
            status: row[8].to_owned(),
            observables: (FIXED.len()..FIXED.len() + observables.len()).map(|i| row.get(i).filter(|v| !v.is_empty()).and_then(|v| v.parse().ok())).collect(),
        });
    }
    Ok(runs)
}

/// Cuts an incomplete last row (a stop in the middle of an append: every complete row
/// ends with a newline) so that the next append starts on a line of its own. Returns
/// whether it cut one.
pub fn repair(path: &Path) -> Result<bool, String> {
    let Ok(text) = std::fs::read(path) else { return Ok(false) };
    if text.is_empty() || text.ends_with(b"\n") {
        return Ok(false);
    }
    let keep = text.iter().rposition(|&b| b == b'\n').map_or(0, |k| k + 1);
    std::fs::write(path, &text[..keep]).map_err(|e| format!("cannot write {}: {e}", path.display()))?;
    Ok(true)
}

/// Appends one run to `path` (with the header first if the file is new) and flushes it.
pub fn append(path: &Path, observables: &[String], run: &RunRecord) -> Result<(), String> {
    let fail = |e: &dyn std::fmt::Display| format!("cannot write {}: {e}", path.display());
    let new = !path.exists();
    let file = OpenOptions::new().create(true).append(true).open(path).map_err(|e| fail(&e))?;
    let mut writer = csv::Writer::from_writer(file);
    if new {
        writer.write_record(header(observables)).map_err(|e| fail(&e))?;
    }
    let mut row = vec![
        run.setting.to_string(),
        run.member.to_string(),
        run.label.clone(),
        format!("{:e}", run.dt),
        run.steps.to_string(),
        run.particles.to_string(),
        format!("{:e}", run.wall),
        format!("{:.4e}", run.speed()),
        run.status.clone(),
    ];
    row.extend(run.observables.iter().map(|v| v.map_or(String::new(), |v| format!("{v:e}"))));
    writer.write_record(&row).map_err(|e| fail(&e))?;
    writer.flush().map_err(|e| fail(&e))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_run_with_quotes_and_commas_reads_back_as_written() {
        let dir = std::env::temp_dir().join(format!("flexdem-sweep-record-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("sweep.csv");
        let _ = std::fs::remove_file(&path);
        let names = vec!["peak".to_owned(), "impulse".to_owned()];
        let run = RunRecord {
            setting: 2,
            member: 1,
            label: "dt=RayleighFraction(0.1) skin=0.002".to_owned(),
            dt: 1.234567890123e-6,
            steps: 1000,
            particles: 2,
            wall: 0.5,
            status: "stopped: particle 3 \"left\", at t = 0.1 s".to_owned(),
            observables: vec![Some(10.7e3), None],
        };
        append(&path, &names, &run).unwrap();
        append(&path, &names, &RunRecord { member: 2, ..run.clone() }).unwrap();
        let back = read(&path, &names).unwrap();
        assert_eq!(back.len(), 2);
        assert_eq!(back[0], RunRecord { wall: 0.5, ..run.clone() });
        assert_eq!(back[1].member, 2);
        let other = read(&path, &["peak".to_owned()]).unwrap_err();
        assert!(other.contains("another sweep"), "{other}");
        std::fs::remove_dir_all(&dir).unwrap();
    }
}

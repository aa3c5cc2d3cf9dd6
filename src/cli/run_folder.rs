//! The run folder of `flexdem run`: an earlier run's files are replaced (with a warning), a
//! folder flexdem did not write is never touched, and the folder keeps a copy of the
//! scenario and a `run.log` (version, commit, command, threads, step, wall time, exit
//! status, files written) so that a result can be traced to what made it.

use std::fs;
use std::io::Write;
use std::path::{Path, PathBuf};

/// The name of the log every run writes.
pub const RUN_LOG: &str = "run.log";

/// The commit flexdem was built from (`build.rs`), or "unknown" outside a git checkout.
pub const COMMIT: &str = env!("FLEXDEM_COMMIT");

/// Empties `dir` when it holds an earlier run and says so: the scenario's own folder
/// (`runs/<name>`, `chosen` false) always does; a folder given with `--out` must have a
/// `run.log` or a `*.summary.ron`, else it is refused untouched.
pub fn prepare(dir: &Path, chosen: bool) -> Result<Option<String>, String> {
    let Ok(entries) = fs::read_dir(dir) else { return Ok(None) };
    let names: Vec<PathBuf> = entries.filter_map(|e| e.ok().map(|e| e.path())).collect();
    if names.is_empty() {
        return Ok(None);
    }
    let ours = names.iter().any(|p| {
        let name = p.file_name().and_then(|n| n.to_str()).unwrap_or("");
        name == RUN_LOG || name.ends_with(".summary.ron")
    });
    if chosen && !ours {
        return Err(format!(
            "the output folder {} exists and holds files that are not a flexdem run's (no {RUN_LOG}, no *.summary.ron): nothing was written\n  = hint: give another folder with --out, or remove this one",
            dir.display()
        ));
    }
    fs::remove_dir_all(dir).map_err(|e| format!("cannot remove the earlier run in {}: {e}", dir.display()))?;
    Ok(Some(format!("warning: {} held an earlier run ({} entries): replaced", dir.display(), names.len())))
}

/// What the log records of a run.
pub struct RunRecord<'a> {
    /// The scenario file.
    pub scenario: &'a Path,
    /// Its text, read before the folder was emptied.
    pub text: &'a [u8],
    /// The scenario's name.
    pub name: &'a str,
    /// Worker threads.
    pub threads: usize,
    /// Time step, s.
    pub dt: f64,
    /// Steps asked for.
    pub steps: u64,
}

/// Writes the scenario's text into `dir` (as `scenario.ron`) and starts its `run.log`.
pub fn start(dir: &Path, run: &RunRecord) -> Result<(), String> {
    fs::create_dir_all(dir).map_err(|e| format!("cannot create {}: {e}", dir.display()))?;
    fs::write(dir.join("scenario.ron"), run.text).map_err(|e| format!("cannot write {}: {e}", dir.join("scenario.ron").display()))?;
    let command: Vec<String> = std::env::args().collect();
    let text = format!(
        "flexdem {} (commit {COMMIT})\ncommand: {}\nscenario: {} ({}, copied to scenario.ron)\nthreads: {}\ndt: {:e} s\nsteps: {}\n",
        env!("CARGO_PKG_VERSION"),
        command.join(" "),
        run.name,
        run.scenario.display(),
        run.threads,
        run.dt,
        run.steps
    );
    fs::write(dir.join(RUN_LOG), text).map_err(|e| format!("cannot write {}: {e}", dir.join(RUN_LOG).display()))
}

/// Ends the `run.log`: how the run ended, its wall time and the files it wrote.
pub fn finish(dir: &Path, exit: &str, steps_done: u64, wall: f64, files: &[PathBuf]) {
    let mut text = format!("steps run: {steps_done}\nwall time: {wall:.2} s\nexit: {exit}\nfiles written:\n");
    for f in files {
        text.push_str(&format!("  {}\n", f.display()));
    }
    let appended = fs::OpenOptions::new().append(true).open(dir.join(RUN_LOG)).and_then(|mut f| f.write_all(text.as_bytes()));
    if let Err(e) = appended {
        eprintln!("warning: cannot finish {}: {e}", dir.join(RUN_LOG).display());
    }
}

//! `flexdem sweep`: the runs of a sweep one after the other, with progress, recorded as
//! each ends (a second call resumes), then the report. Exit codes: 0 done, 2 a bad sweep
//! or base scenario, 3 some run stopped (its row and the report say why), 4 an output
//! could not be written, 128 + signal when interrupted.

use flexdem::sweep::record;
use flexdem::sweep::report::{markdown, plot, recommendation, summarise};
use flexdem::sweep::{run_one, Outcome, Sweep};
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;

pub fn sweep(path: &Path, out: Option<PathBuf>, threads: Option<usize>) -> ExitCode {
    let mut sweep = match Sweep::load(path) {
        Ok(s) => s,
        Err(e) => {
            eprintln!("{e}");
            return ExitCode::from(2);
        }
    };
    if let Some(out) = out {
        sweep.out_dir = out;
    }
    let runs = sweep.runs();
    // The first setting the scenario accepts stands for the base scenario: it must write
    // every observable's column, or nothing runs. If it accepts none, its first refusal says why.
    let first = runs.iter().map(|&r| sweep.scene(r)).find(Result::is_ok).unwrap_or_else(|| {
        // The scenario's caret shows its own value, not the one the sweep put there: say which.
        eprintln!("error: the scenario refuses every setting of the sweep; setting 0 ({}) gives:", sweep.label(0));
        sweep.scene(runs[0])
    });
    let first = match first.and_then(|scene| sweep.check_columns(&scene).map(|()| scene)) {
        Ok(scene) => scene,
        Err(e) => {
            eprintln!("{e}");
            return ExitCode::from(2);
        }
    };
    let threads = threads.unwrap_or(first.threads);
    let pool = match rayon::ThreadPoolBuilder::new().num_threads(threads).build() {
        Ok(pool) => pool,
        Err(e) => {
            eprintln!("error: cannot start {threads} worker threads: {e}");
            return ExitCode::from(2);
        }
    };
    let names: Vec<String> = sweep.spec.observables.iter().map(|o| o.name.clone()).collect();
    let csv = sweep.out_dir.join("sweep.csv");
    if let Err(e) = std::fs::create_dir_all(&sweep.out_dir) {
        eprintln!("error: cannot create {}: {e}", sweep.out_dir.display());
        return ExitCode::from(4);
    }
    match record::repair(&csv) {
        Ok(true) => eprintln!("warning: {} ended in an incomplete row (a stop during its append): dropped, that run is redone", csv.display()),
        Ok(false) => {}
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::from(4);
        }
    }
    let done = match record::read(&csv, &names).and_then(|d| sweep.check_recorded(&d, &csv).map(|_| d)) {
        Ok(done) => done,
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::from(2);
        }
    };
    let todo: Vec<_> = runs.iter().filter(|r| !done.iter().any(|d| d.setting == r.setting && d.member == r.member)).copied().collect();
    eprintln!(
        "sweep {}: {} settings × {} runs = {} runs, {} recorded already in {}, {} to go, {} threads",
        sweep.spec.name,
        sweep.settings.len(),
        sweep.spec.ensemble.runs,
        runs.len(),
        runs.len() - todo.len(),
        csv.display(),
        todo.len(),
        pool.current_num_threads()
    );
    let stop = flexdem::interrupt::StopRequest::on_signals().unwrap_or_else(|e| {
        eprintln!("warning: cannot catch SIGINT/SIGTERM ({e}): a Ctrl-C loses the run in progress");
        Default::default()
    });
    let started = Instant::now();
    for (k, &run) in todo.iter().enumerate() {
        let scene = match sweep.scene(run) {
            Ok(scene) => scene,
            // A setting the scenario refuses (a step above a stability bound) is a result.
            Err(e) => {
                let message = e.to_string().lines().next().unwrap_or_default().to_owned();
                eprintln!("run {} of {}: setting {} ({}) refused: {message}", k + 1, todo.len(), run.setting, sweep.label(run.setting));
                let refused = record::RunRecord {
                    setting: run.setting,
                    member: run.member,
                    label: sweep.label(run.setting),
                    dt: f64::NAN,
                    steps: 0,
                    particles: 0,
                    wall: 0.0,
                    status: format!("refused: {message}"),
                    observables: vec![None; names.len()],
                };
                if let Err(e) = record::append(&csv, &names, &refused) {
                    eprintln!("error: {e}");
                    return ExitCode::from(4);
                }
                continue;
            }
        };
        let total = scene.step_count();
        eprintln!("run {} of {}: setting {} ({}), member {}: {} steps of {:.3e} s", k + 1, todo.len(), run.setting, sweep.label(run.setting), run.member, total, scene.dt);
        // A line every 10 % of a run, once it has taken 10 s (short runs stay quiet).
        let log_every = (total / 10).max(1);
        let t0 = Instant::now();
        let outcome = pool.install(|| {
            run_one(&sweep, run, &scene, stop.clone(), |step| {
                let elapsed = t0.elapsed().as_secs_f64();
                if step % log_every == 0 && step < total && elapsed > 10.0 {
                    eprintln!("  {:>3.0} %  {:.0} s elapsed, about {:.0} s to go in this run", 100.0 * step as f64 / total as f64, elapsed, elapsed * (total - step) as f64 / step as f64);
                }
            })
        });
        match outcome {
            Err(e) => {
                eprintln!("error: {e}");
                return ExitCode::from(4);
            }
            Ok(Outcome::Interrupted { signal }) => {
                eprintln!("interrupted: the runs recorded so far are in {}; run the same command again to resume", csv.display());
                write_report(&sweep, &names, &csv);
                return ExitCode::from(128u8.saturating_add(signal as u8));
            }
            Ok(Outcome::Recorded(r)) => {
                let values: Vec<String> = names.iter().zip(&r.observables).map(|(n, v)| format!("{n} = {}", v.map_or("–".to_owned(), |v| format!("{v:.6e}")))).collect();
                let left = started.elapsed().as_secs_f64() / (k + 1) as f64 * (todo.len() - k - 1) as f64;
                eprintln!("  {}: {}, {}; about {} of the sweep to go", r.status, seconds(r.wall), values.join(", "), seconds(left));
                if let Err(e) = record::append(&csv, &names, &r) {
                    eprintln!("error: {e}");
                    return ExitCode::from(4);
                }
            }
        }
    }
    write_report(&sweep, &names, &csv)
}

/// A duration for people: 3.2 ms, 1.25 s, 840 s.
pub fn seconds(s: f64) -> String {
    if s < 0.1 { format!("{:.1} ms", 1e3 * s) } else if s < 100.0 { format!("{s:.2} s") } else { format!("{s:.0} s") }
}

/// Writes `sweep.md` and the plot from `sweep.csv`, prints the recommendation.
fn write_report(sweep: &Sweep, names: &[String], csv: &Path) -> ExitCode {
    let runs = match record::read(csv, names) {
        Ok(runs) => runs,
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::from(4);
        }
    };
    let report = summarise(&sweep.spec, sweep.settings.len(), &runs);
    let command = format!("flexdem sweep {}", sweep.source.file);
    let md = sweep.out_dir.join("sweep.md");
    if let Err(e) = std::fs::write(&md, markdown(&sweep.spec, &report, &command)) {
        eprintln!("error: cannot write {}: {e}", md.display());
        return ExitCode::from(4);
    }
    eprintln!("wrote {}", md.display());
    match plot(&sweep.spec, &report, &sweep.out_dir) {
        Ok(Some(png)) => eprintln!("wrote {}", png.display()),
        Ok(None) => {}
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::from(4);
        }
    }
    println!("{}", recommendation(&sweep.spec, &report));
    for (o, p) in sweep.spec.observables.iter().zip(&report.orders) {
        match p {
            Some((p, true)) => println!("observed order of convergence in dt of {}: {p:.2}", o.name),
            Some((p, false)) => println!("slope of log error against log dt of {}: {p:.2} (not monotone: not an asymptotic order)", o.name),
            None => {}
        }
    }
    if runs.iter().any(|r| r.status != "ok") {
        eprintln!("some runs stopped or were refused: see {}", md.display());
        return ExitCode::from(3);
    }
    ExitCode::SUCCESS
}

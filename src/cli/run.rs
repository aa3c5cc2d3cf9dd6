//! `flexdem run`: the run with its progress, its outputs and its exit code.

use super::run_folder::{self, RunRecord};
use flexdem::checkpoint::Checkpoint;
use flexdem::{Scene, Simulation};
use std::path::{Path, PathBuf};
use indicatif::{ProgressBar, ProgressStyle};
use std::process::ExitCode;
use std::time::Instant;

/// Where a run starts when not at t = 0.
pub enum From {
    /// `--restart FILE`: from that checkpoint, into a fresh run folder.
    Restart(PathBuf),
    /// `--resume`: from the newest checkpoint of the run folder, which is kept.
    Resume,
}

/// The checkpoint a run starts from, checked against its scenario (an error says what
/// differs).
fn starting_point(scene: &Scene, scenario: &Path, from: &From) -> Result<Checkpoint, String> {
    let file = match from {
        From::Restart(file) => {
            let inside = |dir: &Path| file.canonicalize().ok().zip(dir.canonicalize().ok()).is_some_and(|(f, d)| f.starts_with(d));
            if inside(&scene.out_dir) {
                return Err(format!(
                    "the checkpoint {} is inside the run folder {}, which this run would replace\n  = hint: give another folder with --out, or continue in place with --resume",
                    file.display(),
                    scene.out_dir.display()
                ));
            }
            file.clone()
        }
        From::Resume => {
            let dir = scene.out_dir.join(scene.checkpoints.as_ref().map_or_else(|| PathBuf::from("checkpoints"), |p| p.dir.clone()));
            flexdem::checkpoint::written(&dir).pop().ok_or_else(|| {
                format!("--resume: no checkpoint in {} to resume from (a run writes them with a Checkpoint output, or every 10 % when it is long)", dir.display())
            })?
        }
    };
    let checkpoint = Checkpoint::read(&file)?;
    flexdem::scenario::restart::check(&checkpoint, &file, scenario)?;
    eprintln!("continuing from {} (step {}, t = {:.6} s, {})", file.display(), checkpoint.step, checkpoint.time, checkpoint.written_by);
    Ok(checkpoint)
}

/// Runs `scene` (read from `scenario`) for `steps` (default: its duration) into its output
/// folder, `chosen` with `--out` or the scenario's own; from a checkpoint if `from` says so.
pub fn run(scene: &Scene, scenario: &Path, chosen: bool, steps: Option<u64>, from: Option<From>) -> ExitCode {
    // Installed first: a Ctrl-C while the outputs open still ends the run cleanly.
    let stop = flexdem::interrupt::StopRequest::on_signals().unwrap_or_else(|e| {
        eprintln!("warning: cannot catch SIGINT/SIGTERM ({e}): a Ctrl-C will lose the end of the outputs");
        Default::default()
    });
    // Read before the folder is emptied: the scenario may be an earlier run's copy in it.
    let text = match std::fs::read(scenario) {
        Ok(text) => text,
        Err(e) => {
            eprintln!("error: cannot read {}: {e}", scenario.display());
            return ExitCode::from(2);
        }
    };
    // Read before the folder is emptied too: it may be in it.
    let total = steps.unwrap_or(scene.step_count());
    let checkpoint = match from.as_ref().map(|f| starting_point(scene, scenario, f)) {
        // Nothing left to run would end "done" without running what was asked.
        Some(Ok(c)) if c.step >= total => {
            eprintln!(
                "error: the checkpoint is at t = {:.6} s (step {}), and this run ends at t = {:.6} s (step {total}): nothing is left to run\n  = hint: raise solver.duration, or give a later --until",
                c.time,
                c.step,
                total as f64 * scene.dt
            );
            return ExitCode::from(2);
        }
        Some(Ok(c)) => Some(c),
        Some(Err(e)) => {
            eprintln!("error: {e}");
            return ExitCode::from(2);
        }
        None => None,
    };
    let resuming = matches!(from, Some(From::Resume));
    match if resuming { Ok(None) } else { run_folder::prepare(&scene.out_dir, chosen) } {
        Ok(Some(warning)) => eprintln!("{warning}"),
        Ok(None) => {}
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::from(2);
        }
    }
    // Opens every output: one that cannot be created stops here, before the first step.
    let built = match &checkpoint {
        Some(c) => Simulation::restart(scene, c),
        None => Simulation::new(scene),
    };
    let mut sim = match built {
        Ok(sim) => sim,
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::from(2);
        }
    };
    sim.stop_on(stop);
    sim.write_checkpoints(&String::from_utf8_lossy(&text));
    let first = sim.clock().step;
    let record = RunRecord { scenario, text: &text, name: &scene.name, threads: rayon::current_num_threads(), dt: scene.dt, steps: total };
    if let Err(e) = run_folder::start(&scene.out_dir, &record) {
        eprintln!("error: {e}");
        return ExitCode::from(4);
    }
    let n = scene.particle_count() as f64;
    eprintln!(
        "{}: {} particles, dt {:.3e} s, {} steps, {} threads, output in {}",
        scene.name,
        scene.particle_count(),
        scene.dt,
        total,
        rayon::current_num_threads(),
        scene.out_dir.display()
    );
    let end_time = total as f64 * scene.dt;
    let bar = ProgressBar::new(total);
    bar.set_style(ProgressStyle::with_template("{bar:24} {percent:>3}%  t = {msg}  ETA {eta}").expect("valid template"));
    let every = (total / 500).max(1);
    // Without a terminal (a log file, CI) the bar is hidden: a line every 5 % instead, with
    // the kinetic energy and the contacts, so that a log shows how the run goes. Events are
    // told when the segment they happened in ends (1 % of the run with a bar).
    let segments: u64 = if bar.is_hidden() { 20 } else { 100 };
    let start = Instant::now();
    let mut result = Ok(());
    // A continued run has told the events before its checkpoint already.
    let mut events_told = 0;
    new_events(&sim, &mut events_told, scene.dt);
    for k in 1..=segments {
        let n = (k * total / segments).saturating_sub(sim.clock().step);
        if result.is_err() || n == 0 {
            continue;
        }
        result = sim.run_steps(n, |clock| {
            if clock.step % every == 0 {
                bar.set_position(clock.step);
                bar.set_message(format!("{} / {} s", seconds(clock.time, end_time), seconds(end_time, end_time)));
            }
        });
        for line in new_events(&sim, &mut events_told, scene.dt) {
            if bar.is_hidden() { eprintln!("{line}") } else { bar.println(line) }
        }
        if bar.is_hidden() && result.is_ok() {
            eprintln!("{}", progress_line(&mut sim, first, total, end_time, start.elapsed().as_secs_f64()));
        }
    }
    bar.finish_and_clear();
    let wall = start.elapsed().as_secs_f64();
    let clock = sim.clock();
    // The outputs are finished even after a failure or a stop: the series up to it are
    // what explains it.
    let finished = sim.finish(&scene.name);
    match &finished {
        Ok(files) => {
            let (plots, others): (Vec<_>, Vec<_>) = files.iter().partition(|f| f.extension().is_some_and(|e| e == "png"));
            for f in others {
                eprintln!("wrote {}", f.display());
            }
            if let Some(dir) = plots.first().and_then(|p| p.parent()) {
                eprintln!("wrote {} plots in {}", plots.len(), dir.display());
            }
        }
        Err(e) => eprintln!("error: {e}"),
    }
    let exit = match (&result, &finished) {
        (Ok(()), Ok(_)) => "done".to_string(),
        (Err(e), _) => format!("stopped: {e}"),
        (Ok(()), Err(e)) => format!("outputs failed: {e}"),
    };
    let files = finished.as_ref().map_or(&[][..], |f| f.as_slice());
    run_folder::finish(&scene.out_dir, &exit, clock.step, wall, files);
    eprintln!("wrote {}", scene.out_dir.join(run_folder::RUN_LOG).display());
    match result {
        // 128 + the signal, as a shell reports a process the signal ended.
        Err(e @ flexdem::RunError::Interrupted { signal, .. }) => {
            eprintln!("{e}: the outputs hold the run up to there");
            return ExitCode::from(128u8.saturating_add(signal as u8));
        }
        Err(e @ flexdem::RunError::Output { .. }) => {
            eprintln!("error: {e}");
            return ExitCode::from(4);
        }
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::from(3);
        }
        Ok(()) if finished.is_err() => return ExitCode::from(4),
        Ok(()) => {}
    }
    println!(
        "done: {} steps to t = {} s in {:.2} s wall time, {:.3e} particle-steps/s",
        clock.step,
        seconds(clock.time, clock.time),
        wall,
        n * (clock.step - first) as f64 / wall
    );
    if let Some(list) = sim.world.get_resource::<flexdem::broad_phase::NeighborList>() {
        println!("neighbour list rebuilt {} times (every {:.0} steps on average)", list.generation, clock.step as f64 / list.generation.max(1) as f64);
    }
    if let Some(line) = sim.world.get_resource::<flexdem::wall::WallPenetration>().and_then(|p| p.summary()) {
        println!("{line}");
    }
    if let Some(log) = sim.world.get_resource::<flexdem::diagnostics::events::EventLog>() {
        for (event, happened) in log.list() {
            match happened {
                Some(h) => println!("{}", event_line(event, h, scene.dt)),
                None => println!("{}: did not happen", flexdem::diagnostics::events::describe(event)),
            }
        }
    }
    ExitCode::SUCCESS
}

/// `  35 %  t = 0.2100 / 0.6000 s  10 s, 18 s to go  E_k 1.23e3 J  340 contacts` (< 80
/// columns), and with bonds a second line: `        9740 bonds, largest tension 1.336e3 N, 0 broken`.
fn progress_line(sim: &mut Simulation, first: u64, total: u64, end_time: f64, elapsed: f64) -> String {
    let clock = sim.clock();
    let g = flexdem::diagnostics::global_sample(&mut sim.world);
    let to_go = elapsed * total.saturating_sub(clock.step) as f64 / clock.step.saturating_sub(first).max(1) as f64;
    let mut line = format!(
        "{:>3.0} %  t = {} / {} s  {elapsed:.0} s, {to_go:.0} s to go  E_k {:.3e} J  {} contacts",
        100.0 * clock.step as f64 / total as f64,
        seconds(clock.time, end_time),
        seconds(end_time, end_time),
        g.kinetic_translational + g.kinetic_rotational,
        g.contacts + g.wall_contacts
    );
    if sim.world.contains_resource::<flexdem::bond::BondTypes>() {
        let mut bonds = sim.world.query::<&flexdem::bond::BondState>();
        let (count, tension) = bonds.iter(&sim.world).fold((0usize, 0.0f64), |(n, t), b| (n + 1, t.max(-b.loads.f_n)));
        let broken = sim.world.get_resource::<flexdem::bond::BrokenBonds>().map_or(0, |b| b.0.len());
        line.push_str(&format!("\n        {count} bonds, largest tension {tension:.3e} N, {broken} broken"));
    }
    line
}

/// `impact of "debris" on "wall": t = 1.693942 s (step 49025), particle 5136 touches the wall
/// "wall"`: an event is placed to the step, so its time has the decimals that tell one step
/// of `dt` from the next (six at least).
fn event_line(event: &flexdem::diagnostics::config::EventSpec, h: &flexdem::diagnostics::events::Happened, dt: f64) -> String {
    let decimals = ((-dt.log10()).ceil() as usize + 1).clamp(6, 15);
    format!("{}: t = {:.decimals$} s (step {}), {}", flexdem::diagnostics::events::describe(event), h.time, h.step, h.cause)
}

/// The lines of the events that happened since the `told` first ones (in the order they
/// happened), and `told` moved past them.
fn new_events(sim: &Simulation, told: &mut usize, dt: f64) -> Vec<String> {
    let Some(log) = sim.world.get_resource::<flexdem::diagnostics::events::EventLog>() else { return Vec::new() };
    let mut happened: Vec<_> = log.list().filter_map(|(e, h)| Some((e, h?))).collect();
    happened.sort_by_key(|(_, h)| h.step);
    let lines: Vec<String> = happened[(*told).min(happened.len())..].iter().map(|(e, h)| format!("event: {}", event_line(e, h, dt))).collect();
    *told = happened.len();
    lines
}

/// A time of a run that ends at `end`, s: four decimals, or four digits in exponent form
/// when the run is shorter than 0.01 s (a verification impact lasts microseconds: "0.0000"
/// would hide it).
fn seconds(t: f64, end: f64) -> String {
    if end < 0.01 { format!("{t:.4e}") } else { format!("{t:.4}") }
}

//! `flexdem run`: the run with its progress, its outputs and its exit code.

use flexdem::{Scene, Simulation};
use indicatif::{ProgressBar, ProgressStyle};
use std::process::ExitCode;
use std::time::Instant;

pub fn run(scene: &Scene, steps: Option<u64>) -> ExitCode {
    // Installed first: a Ctrl-C while the outputs open still ends the run cleanly.
    let stop = flexdem::interrupt::StopRequest::on_signals().unwrap_or_else(|e| {
        eprintln!("warning: cannot catch SIGINT/SIGTERM ({e}): a Ctrl-C will lose the end of the outputs");
        Default::default()
    });
    // Opens every output: one that cannot be created stops here, before the first step.
    let mut sim = match Simulation::new(scene) {
        Ok(sim) => sim,
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::from(2);
        }
    };
    sim.stop_on(stop);
    let total = steps.unwrap_or(sim.total_steps);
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
    let bar = ProgressBar::new(total);
    bar.set_style(
        ProgressStyle::with_template("{bar:30} {pos}/{len} steps  t = {msg}  {per_sec}  ETA {eta}")
            .expect("valid template"),
    );
    let every = (total / 500).max(1);
    // Without a terminal (a log file, CI) the bar is hidden: print a line every 5 % instead.
    let log_every = if bar.is_hidden() { (total / 20).max(1) } else { u64::MAX };
    let start = Instant::now();
    let result = sim.run_steps(total, |clock| {
        if clock.step % every == 0 {
            bar.set_position(clock.step);
            bar.set_message(format!("{:.4} s", clock.time));
        }
        if clock.step % log_every == 0 {
            let elapsed = start.elapsed().as_secs_f64();
            let eta = elapsed * (total - clock.step) as f64 / clock.step as f64;
            eprintln!("{:>3.0} %  t = {:.4} s  {:.0} s elapsed, about {:.0} s to go", 100.0 * clock.step as f64 / total as f64, clock.time, elapsed, eta);
        }
    });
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
        // A verification impact lasts microseconds: "0.0000 s" would hide it.
        if clock.time < 0.01 { format!("{:.4e}", clock.time) } else { format!("{:.4}", clock.time) },
        wall,
        n * clock.step as f64 / wall
    );
    if let Some(list) = sim.world.get_resource::<flexdem::broad_phase::NeighborList>() {
        println!("neighbour list rebuilt {} times (every {:.0} steps on average)", list.generation, clock.step as f64 / list.generation.max(1) as f64);
    }
    if let Some(line) = sim.world.get_resource::<flexdem::wall::WallPenetration>().and_then(|p| p.summary()) {
        println!("{line}");
    }
    ExitCode::SUCCESS
}

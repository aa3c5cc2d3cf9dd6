//! The `flexdem` command line: `run` a scenario, `check` what it would run.

use clap::{Parser, Subcommand};
use flexdem::{Scene, Simulation};
use indicatif::{ProgressBar, ProgressStyle};
use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Instant;

#[derive(Parser)]
#[command(name = "flexdem", version, about = "DEM for granular flows hitting flexible and rigid barriers")]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Run a scenario and write its outputs.
    Run {
        /// Scenario file (RON).
        scenario: PathBuf,
        /// Output folder (default: runs/<scenario name>).
        #[arg(long)]
        out: Option<PathBuf>,
        /// Worker threads (overrides the scenario; 0 = all cores).
        #[arg(long)]
        threads: Option<usize>,
        /// Run only this many steps instead of the whole duration.
        #[arg(long)]
        steps: Option<u64>,
    },
    /// Validate a scenario and print its time step and the systems it will run.
    Check {
        /// Scenario file (RON).
        scenario: PathBuf,
    },
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let path = match &cli.command {
        Command::Run { scenario, .. } | Command::Check { scenario } => scenario.clone(),
    };
    let mut scene = match Scene::load(&path) {
        Ok(scene) => scene,
        Err(e) => {
            eprintln!("{e}");
            return ExitCode::from(2);
        }
    };
    match cli.command {
        Command::Check { .. } => check(&scene),
        Command::Run { out, threads, steps, .. } => {
            if let Some(out) = out {
                scene.out_dir = out;
            }
            let threads = threads.unwrap_or(scene.scenario.solver.threads);
            let pool = match rayon::ThreadPoolBuilder::new().num_threads(threads).build() {
                Ok(pool) => pool,
                Err(e) => {
                    eprintln!("error: cannot start {threads} worker threads: {e}");
                    return ExitCode::from(2);
                }
            };
            pool.install(|| run(&scene, steps))
        }
    }
}

fn check(scene: &Scene) -> ExitCode {
    let sim = match Simulation::new(scene) {
        Ok(sim) => sim,
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::from(2);
        }
    };
    println!("scenario   {}", scene.scenario.name);
    println!("particles  {}   walls {}", scene.particle_count(), scene.walls.len());
    println!("Rayleigh   {:.4e} s (smallest over particle kinds)", scene.rayleigh_dt);
    if scene.bond_dt.0.is_finite() {
        println!("bonds      {:.4e} s (stiffness limit, set by particle {})", scene.bond_dt.0, scene.bond_dt.1);
    }
    let (limit, which) = scene.binding_limit();
    println!(
        "time step  {:.4e} s = {:.1} % of the binding {which} limit; {} steps for {} s",
        scene.dt,
        100.0 * scene.dt / limit,
        scene.step_count(),
        scene.scenario.solver.duration
    );
    println!("\nplugins");
    for (name, reason) in &sim.enabled {
        println!("  {name:<18} {reason}");
    }
    println!("\nsystems, in step order");
    for (k, name) in sim.system_names().iter().enumerate() {
        println!("  {:>2}. {name}", k + 1);
    }
    ExitCode::SUCCESS
}

fn run(scene: &Scene, steps: Option<u64>) -> ExitCode {
    let mut sim = match Simulation::new(scene) {
        Ok(sim) => sim,
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::from(2);
        }
    };
    let total = steps.unwrap_or(sim.total_steps);
    let n = scene.particle_count() as f64;
    eprintln!(
        "{}: {} particles, dt {:.3e} s, {} steps, {} threads, output in {}",
        scene.scenario.name,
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
    let start = Instant::now();
    let result = sim.run_steps(total, |clock| {
        if clock.step % every == 0 {
            bar.set_position(clock.step);
            bar.set_message(format!("{:.4} s", clock.time));
        }
    });
    bar.finish_and_clear();
    let wall = start.elapsed().as_secs_f64();
    let clock = sim.clock();
    if let Err(e) = result {
        eprintln!("error: {e}");
        return ExitCode::from(3);
    }
    println!(
        "done: {} steps to t = {:.4} s in {:.2} s wall time, {:.3e} particle-steps/s",
        clock.step,
        clock.time,
        wall,
        n * clock.step as f64 / wall
    );
    ExitCode::SUCCESS
}

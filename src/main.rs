//! The `flexdem` command line: the argument types and the dispatch; each subcommand is a
//! file in `src/cli/`.

mod cli;

use clap::{Parser, Subcommand};
use cli::estimate::EstimateArgs;
use flexdem::Scene;
use std::path::PathBuf;
use std::process::ExitCode;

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
        #[arg(long, conflicts_with = "until")]
        steps: Option<u64>,
        /// Stop at this simulated time, s, instead of the scenario's duration.
        #[arg(long)]
        until: Option<f64>,
        /// Continue from a checkpoint (written by a `Checkpoint` output, or every 10 % of a
        /// long run): the scenario must match the one that wrote it, except its duration,
        /// outputs and generators that had not started.
        #[arg(long, value_name = "FILE", conflicts_with = "resume")]
        restart: Option<PathBuf>,
        /// Continue an interrupted run from the newest checkpoint in its folder.
        #[arg(long)]
        resume: bool,
    },
    /// Error against run time: run a sweep file's settings (time step, stiffness, skin) and
    /// report each observable's error, the wall time and the cheapest setting within tolerance.
    Sweep {
        /// Sweep file (RON), see `sweeps/`.
        sweep: PathBuf,
        /// Output folder (default: runs/<sweep name>); sweep.csv there is resumed.
        #[arg(long)]
        out: Option<PathBuf>,
        /// Worker threads of each run (overrides the scenario; 0 = all cores).
        #[arg(long)]
        threads: Option<usize>,
    },
    /// Validate a scenario and print its time step and the systems it will run.
    Check {
        /// Scenario file (RON).
        scenario: PathBuf,
    },
    /// The empirical normal impact force of a debris flow (Xiao et al. 2019, eqs 4–10).
    Estimate(EstimateArgs),
    /// Plot one series of one or more runs on the same axes (PNG), e.g. flexible vs rigid.
    Plot {
        /// Column header, e.g. barrier_normal_force_N.
        #[arg(long, default_value = "")]
        column: String,
        /// Output file: PNG, or SVG for a `.svg` name.
        #[arg(long)]
        out: PathBuf,
        /// Divide the values by this (e.g. 1000 for kN).
        #[arg(long, default_value_t = 1.0)]
        scale: f64,
        /// Y axis label (default: the column header).
        #[arg(long)]
        label: Option<String>,
        /// Figure title.
        #[arg(long, default_value = "")]
        title: String,
        /// A reference point `TIME,VALUE,LABEL` (VALUE in the column's units, scaled as the
        /// curves), drawn as a cross, e.g. a published peak; may be repeated.
        #[arg(long = "marker")]
        markers: Vec<String>,
        /// Series CSV files, each as `FILE[@COLUMN][=LEGEND]` (`@COLUMN` overrides --column,
        /// to draw several columns of one run).
        #[arg(required = true)]
        runs: Vec<String>,
    },
    /// Parallel-bond parameters from a cable's properties, verified by the tension test.
    Calibrate {
        /// Cable diameter, m.
        #[arg(long)]
        diameter: f64,
        /// Young's modulus of the cable, Pa.
        #[arg(long)]
        youngs_modulus: f64,
        /// Break force, N.
        #[arg(long)]
        break_force: f64,
        /// Poisson ratio of the cable.
        #[arg(long, default_value_t = 0.3)]
        poisson: f64,
        /// Sphere radius of the model (= bond radius), m.
        #[arg(long)]
        sphere_radius: f64,
        /// Bond shear strength over tensile strength.
        #[arg(long, default_value_t = 1.0)]
        shear_ratio: f64,
        /// Also write the tension-test scenario with these bonds to this file.
        #[arg(long)]
        write: Option<PathBuf>,
    },
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    if !matches!(cli.command, Command::Run { .. } | Command::Sweep { .. }) {
        cli::quiet_on_closed_stdout();
    }
    let path = match &cli.command {
        Command::Run { scenario, .. } | Command::Check { scenario } => scenario.clone(),
        Command::Estimate(args) => return cli::estimate::estimate(args),
        Command::Sweep { sweep, out, threads } => return cli::sweep::sweep(sweep, out.clone(), *threads),
        Command::Plot { column, out, scale, label, title, markers, runs } => return cli::plot::plot(column, out, *scale, label.as_deref(), title, markers, runs),
        Command::Calibrate { diameter, youngs_modulus, break_force, poisson, sphere_radius, shear_ratio, write } => {
            let targets = flexdem::study::calibrate::CableTargets {
                diameter: *diameter,
                youngs_modulus: *youngs_modulus,
                break_force: *break_force,
                poisson: *poisson,
                sphere_radius: *sphere_radius,
                shear_ratio: *shear_ratio,
            };
            return cli::calibrate::calibrate(&targets, write.as_deref());
        }
    };
    let mut scene = match Scene::load(&path) {
        Ok(scene) => scene,
        Err(e) => {
            eprintln!("{e}");
            return ExitCode::from(2);
        }
    };
    for warning in &scene.warnings {
        eprintln!("{}", warning.as_warning());
    }
    match cli.command {
        Command::Check { .. } => cli::check::check(&scene),
        Command::Calibrate { .. } | Command::Estimate { .. } | Command::Plot { .. } | Command::Sweep { .. } => unreachable!("handled above"),
        Command::Run { out, threads, steps, until, restart, resume, .. } => {
            let chosen = out.is_some();
            if let Some(out) = out {
                scene.out_dir = out;
            }
            let steps = match until {
                None => steps,
                Some(t) if t > 0.0 && t <= scene.duration => Some((t / scene.dt).round() as u64),
                Some(t) => {
                    eprintln!("error: --until {t} s: give a time after 0 and up to the scenario's duration ({} s; raise solver.duration to run longer)", scene.duration);
                    return ExitCode::from(2);
                }
            };
            let threads = threads.unwrap_or(scene.threads);
            // More workers than a few per core only cost time (100,000 took minutes to start).
            let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
            if threads > 4 * cores {
                eprintln!("error: {threads} worker threads asked for on a machine with {cores} cores; use at most {} (0 = one per core)", 4 * cores);
                return ExitCode::from(2);
            }
            let pool = match rayon::ThreadPoolBuilder::new().num_threads(threads).build() {
                Ok(pool) => pool,
                Err(e) => {
                    eprintln!("error: cannot start {threads} worker threads: {e}");
                    return ExitCode::from(2);
                }
            };
            let from = match (restart, resume) {
                (Some(file), _) => Some(cli::run::From::Restart(file)),
                (None, true) => Some(cli::run::From::Resume),
                (None, false) => None,
            };
            pool.install(|| cli::run::run(&scene, &path, chosen, steps, from))
        }
    }
}


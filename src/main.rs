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
    /// The empirical normal impact force of a debris flow (Xiao et al. 2019, eqs 4–10).
    Estimate(EstimateArgs),
    /// Plot one series of one or more runs on the same axes (PNG), e.g. flexible vs rigid.
    Plot {
        /// Column header, e.g. barrier_normal_force_N.
        #[arg(long, default_value = "")]
        column: String,
        /// Output PNG file.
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

/// Inputs of `flexdem estimate`.
#[derive(clap::Args)]
struct EstimateArgs {
    /// A finished run's series CSV: v, h, W and G are read at its peak normal force
    /// (each can still be given, and then wins).
    #[arg(long)]
    from_run: Option<PathBuf>,
    /// With --from-run: the structure whose `<name>_normal_force_N` peaks.
    #[arg(long, default_value = "barrier")]
    structure: String,
    /// With --from-run: the flowing group.
    #[arg(long, default_value = "debris")]
    group: String,
    /// Flow velocity v, m/s.
    #[arg(long)]
    velocity: Option<f64>,
    /// Flow depth h, m.
    #[arg(long)]
    depth: Option<f64>,
    /// Barrier (deposit) width W, m.
    #[arg(long)]
    width: Option<f64>,
    /// Debris density ρ, kg/m³.
    #[arg(long, default_value_t = 2500.0)]
    density: f64,
    /// Slope θ, degrees.
    #[arg(long, default_value_t = 40.0)]
    slope: f64,
    /// Impact area A, m² (default h W).
    #[arg(long)]
    area: Option<f64>,
    /// Earth-pressure coefficient k (ignored with --rankine).
    #[arg(long, default_value_t = 1.0)]
    k: f64,
    /// Coulomb–Rankine coefficient instead of k: "active" or "passive".
    #[arg(long)]
    rankine: Option<String>,
    /// Rankine angles φ, α, δ, β in degrees, e.g. 35,0,20,0.
    #[arg(long, value_delimiter = ',', num_args = 4)]
    angles: Option<Vec<f64>>,
    /// C_D = a Fr^−n: a (Hübl & Holzinger: 5).
    #[arg(long, default_value_t = 9.0)]
    a: f64,
    /// C_D = a Fr^−n: n (Hübl & Holzinger: 0.8).
    #[arg(long, default_value_t = 1.2)]
    n: f64,
    /// Dead-zone weight G, N (default 0, or the run's).
    #[arg(long)]
    dead_zone_weight: Option<f64>,
    /// δ₁, debris–base friction angle, degrees (default atan 0.6).
    #[arg(long, default_value_t = 30.963_756_532_073_52)]
    delta1: f64,
    /// δ₂, debris–barrier friction angle, degrees (default atan 0.6).
    #[arg(long, default_value_t = 30.963_756_532_073_52)]
    delta2: f64,
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let path = match &cli.command {
        Command::Run { scenario, .. } | Command::Check { scenario } => scenario.clone(),
        Command::Estimate(args) => return estimate(args),
        Command::Plot { column, out, scale, label, title, runs } => return plot(column, out, *scale, label.as_deref(), title, runs),
        Command::Calibrate { diameter, youngs_modulus, break_force, poisson, sphere_radius, shear_ratio, write } => {
            let targets = flexdem::study::calibrate::CableTargets {
                diameter: *diameter,
                youngs_modulus: *youngs_modulus,
                break_force: *break_force,
                poisson: *poisson,
                sphere_radius: *sphere_radius,
                shear_ratio: *shear_ratio,
            };
            return calibrate(&targets, write.as_deref());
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
        Command::Check { .. } => check(&scene),
        Command::Calibrate { .. } | Command::Estimate { .. } | Command::Plot { .. } => unreachable!("handled above"),
        Command::Run { out, threads, steps, .. } => {
            if let Some(out) = out {
                scene.out_dir = out;
            }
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
            pool.install(|| run(&scene, steps))
        }
    }
}

fn check(scene: &Scene) -> ExitCode {
    // Built only: no output is opened, an earlier run's files stay as they are.
    let sim = match Simulation::build(scene) {
        Ok(sim) => sim,
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::from(2);
        }
    };
    println!("scenario   {}", scene.name);
    println!("particles  {}   walls {}", scene.particle_count(), scene.walls.len());
    println!("Rayleigh   {:.4e} s (smallest over particle kinds)", scene.rayleigh_dt);
    for plugin in &scene.plugins {
        if let Some(bound) = plugin.step_bound() {
            let set_by = bound.particle.map(|p| format!(", set by particle {p}")).unwrap_or_default();
            println!("{:<10} {:.4e} s ({} limit{set_by})", plugin.name(), bound.dt, bound.what);
        }
    }
    println!(
        "time step  {:.4e} s = {:.1} % of the binding {} limit; {} steps for {} s",
        scene.dt,
        100.0 * scene.dt / scene.binding.dt,
        scene.binding.what,
        scene.step_count(),
        scene.duration
    );
    if !scene.walls.is_empty() {
        println!("\nwalls (the side facing the particles)");
        for wall in &scene.walls {
            println!("  {:<18} {}", wall.name, flexdem::wall::describe_side(&wall.shape));
        }
    }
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
        "done: {} steps to t = {:.4} s in {:.2} s wall time, {:.3e} particle-steps/s",
        clock.step,
        clock.time,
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

fn plot(column: &str, out: &std::path::Path, scale: f64, label: Option<&str>, title: &str, runs: &[String]) -> ExitCode {
    let mut curves = Vec::new();
    for run in runs {
        let (source, legend) = run.split_once('=').unwrap_or((run, ""));
        let (file, column) = source.split_once('@').unwrap_or((source, column));
        let csv = match flexdem::diagnostics::SeriesCsv::read(std::path::Path::new(file)) {
            Ok(csv) => csv,
            Err(e) => {
                eprintln!("error: {e}");
                return ExitCode::from(2);
            }
        };
        let points: Vec<(f64, f64)> = match csv.column(column) {
            Ok(c) => csv.series(c).into_iter().filter(|p| p.1.is_finite()).map(|(t, v)| (t, v / scale)).collect(),
            Err(e) => {
                eprintln!("error: {file}: {e}");
                return ExitCode::from(2);
            }
        };
        curves.push((legend.to_owned(), points));
    }
    let curves: Vec<flexdem::plot::Curve> = curves.iter().map(|(l, p)| flexdem::plot::Curve { label: l, points: p.clone() }).collect();
    match flexdem::plot::line_plot(out, title, "time (s)", label.unwrap_or(column), &curves) {
        Ok(()) => {
            println!("wrote {}", out.display());
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(2)
        }
    }
}

fn estimate(args: &EstimateArgs) -> ExitCode {
    use flexdem::study::impact::*;
    let g = 9.81;
    let k = match (args.rankine.as_deref(), &args.angles) {
        (None, _) => EarthPressure::Coefficient(args.k),
        (Some(kind), Some(v)) if kind == "active" || kind == "passive" => {
            let r = RankineAngles { phi: v[0], alpha: v[1], delta: v[2], beta: v[3] };
            if kind == "active" { EarthPressure::Active(r) } else { EarthPressure::Passive(r) }
        }
        (Some(kind), _) => {
            eprintln!("error: --rankine {kind}: expected active or passive, with --angles φ,α,δ,β");
            return ExitCode::from(2);
        }
    };
    let run = match &args.from_run {
        None => None,
        Some(path) => match flexdem::diagnostics::SeriesCsv::read(path).and_then(|csv| run_inputs(&csv, &args.structure, &args.group, g)) {
            Ok(run) => Some(run),
            Err(e) => {
                eprintln!("error: {e}");
                eprintln!("hint: the run needs Approach, DeadZone and Force (with area_cell) series, as scenarios/xiao2019_*.ron have");
                return ExitCode::from(2);
            }
        },
    };
    let pick = |given: Option<f64>, from_run: Option<f64>, what: &str| {
        given.or(from_run).ok_or_else(|| format!("give --{what}, or --from-run with a finished run's series"))
    };
    let inputs = (|| -> Result<ImpactInputs, String> {
        Ok(ImpactInputs {
            density: args.density,
            velocity: pick(args.velocity, run.map(|r| r.velocity), "velocity")?,
            depth: pick(args.depth, run.map(|r| r.depth), "depth")?,
            width: pick(args.width, run.map(|r| r.width()), "width")?,
            area: args.area,
            slope: args.slope,
            k,
            a: args.a,
            n: args.n,
            dead_zone_weight: args.dead_zone_weight.or(run.map(|r| r.dead_zone_weight)).unwrap_or(0.0),
            delta1: args.delta1,
            delta2: args.delta2,
            g,
        })
    })();
    let inputs = match inputs {
        Ok(i) if [i.density, i.velocity, i.depth, i.width].iter().all(|v| *v > 0.0 && v.is_finite()) => i,
        Ok(_) => {
            eprintln!("error: density, velocity, depth and width must be positive");
            return ExitCode::from(2);
        }
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::from(2);
        }
    };
    if let Some(r) = &run {
        println!(
            "from the run at its peak (t = {:.3} s): v = {:.3} m/s, h = {:.3} m, loaded area {:.2} m² → W = {:.2} m, G = {:.1} kN",
            r.time, r.velocity, r.depth, r.area, r.width(), r.dead_zone_weight / 1e3
        );
    }
    let f = empirical_impact_force(&inputs);
    println!("Fr = {:.4}  C_D = {:.4}  k = {:.4}", f.froude, f.c_d, inputs.k.value());
    println!("F_p = {:.1} kN  F_d = {:.1} kN  F_g = {:.1} kN", f.f_p / 1e3, f.f_d / 1e3, f.f_g / 1e3);
    println!("F = F_p + F_d + F_g = {:.1} kN", f.total / 1e3);
    if let Some(r) = &run {
        println!("the run's peak normal force: {:.1} kN (formula / run = {:.3})", r.peak_force / 1e3, f.total / r.peak_force);
    }
    if !(0.8..6.0).contains(&f.froude) {
        eprintln!("note: Fr = {:.2} is outside 0.8–6, where a = 9, n = 1.2 were fitted", f.froude);
    }
    ExitCode::SUCCESS
}

fn calibrate(t: &flexdem::study::calibrate::CableTargets, write: Option<&std::path::Path>) -> ExitCode {
    use flexdem::study::calibrate::*;
    if [t.diameter, t.youngs_modulus, t.break_force, t.sphere_radius, t.shear_ratio].iter().any(|v| !(*v > 0.0 && v.is_finite()))
        || !(t.poisson > -1.0 && t.poisson < 0.5)
    {
        eprintln!("error: diameter, modulus, break force, sphere radius and shear ratio must be positive, −1 < ν < 0.5");
        return ExitCode::from(2);
    }
    let b = calibrate(t);
    println!("bond radius R_B  {:.4e} m", b.bond_radius);
    println!("S_n              {:.4e} N/m³   (S_n A_B 2r = E A)", b.s_n);
    println!("S_t              {:.4e} N/m³   (S_n G/E)", b.s_t);
    println!("sigma_c          {:.4e} Pa     (F_b / A_B)", b.sigma_c);
    println!("tau_c            {:.4e} Pa", b.tau_c);
    let text = tension_test_scenario(t, &b, "cable_tension_calibrated");
    if let Some(path) = write {
        if let Err(e) = std::fs::write(path, &text) {
            eprintln!("error: cannot write {}: {e}", path.display());
            return ExitCode::from(2);
        }
        println!("tension test written to {}", path.display());
    }
    println!("\nverifying with the tension test (1 m, clamps 5x stiffer, 1 m/s) ...");
    match run_tension_test(&text) {
        Ok(r) => {
            let strain_target = t.break_force / (t.youngs_modulus * std::f64::consts::PI * t.diameter.powi(2) / 4.0);
            match r.time {
                Some(time) => println!(
                    "broke at t = {time:.4} s: force {:.4e} N (target {:.4e}), cable strain {:.4} (target F_b/EA = {strain_target:.4}), clamp elongation {:.4} m",
                    r.force_at_break, t.break_force, r.strain, r.elongation
                ),
                None => println!("did not break within the test duration"),
            }
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(3)
        }
    }
}

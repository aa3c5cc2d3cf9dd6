//! `flexdem estimate`: the study's empirical impact-force formula, from numbers or a run.

use std::path::PathBuf;
use std::process::ExitCode;

/// Inputs of `flexdem estimate`.
#[derive(clap::Args)]
pub struct EstimateArgs {
    /// A finished run's series CSV: v, h and G are read at its peak normal force (each can
    /// still be given, and then wins); W stays the paper's 13.5 m unless given.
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
    /// Barrier (deposit) width W, m (with --from-run, default the paper's 13.5 m: the mean
    /// length of the cables over the deposit).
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
    #[arg(long, value_delimiter = ',')]
    angles: Option<Vec<f64>>,
    /// C_D = a Fr^−n: a (Hübl & Holzinger's p = 5 ρ v^0.8 (g h)^0.6 is a = 10, n = 1.2).
    #[arg(long, default_value_t = 9.0)]
    a: f64,
    /// C_D = a Fr^−n: n.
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

pub fn estimate(args: &EstimateArgs) -> ExitCode {
    use flexdem::study::impact::*;
    let g = 9.81;
    let k = match (args.rankine.as_deref(), &args.angles) {
        (None, _) => EarthPressure::Coefficient(args.k),
        (Some(_), Some(v)) if v.len() != 4 => {
            eprintln!("error: --angles takes four angles φ,α,δ,β in degrees (e.g. 35,0,20,0), found {}", v.len());
            return ExitCode::from(2);
        }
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
                eprintln!("hint: the run needs Approach, DeadZone and Force series, as scenarios/xiao2019_*.ron have");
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
            width: pick(args.width, run.map(|_| PAPER_WIDTH), "width")?,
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
        let area = r.area.map(|a| format!(" (its loaded area then: {a:.2} m²)")).unwrap_or_default();
        println!(
            "from the run at its peak (t = {:.3} s): v = {:.3} m/s, h = {:.3} m, G = {:.1} kN{area}; W = {:.2} m as the paper takes it (A = h W)",
            r.time, r.velocity, r.depth, r.dead_zone_weight / 1e3, inputs.width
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

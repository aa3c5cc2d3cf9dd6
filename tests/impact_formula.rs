//! The empirical impact force (Xiao et al. 2019, eqs 4–10) with the study's inputs. The
//! paper does not print its density, friction angles or dead-zone weight; with ρ = 2500
//! kg/m³ (Table 1), δ₁ = δ₂ = atan 0.6 (debris–channel friction, Table 2), θ = 40°, k = 1,
//! a = 9, n = 1.2 and G = the whole debris weight (40.78 m³ × 2500 kg/m³ × g = 1000.1 kN),
//! both of its results are reproduced within 0.35 %.

use flexdem::study::impact::{empirical_impact_force, EarthPressure, ImpactInputs};

fn study(velocity: f64, depth: f64) -> f64 {
    let friction_angle = 0.6f64.atan().to_degrees();
    empirical_impact_force(&ImpactInputs {
        density: 2500.0,
        velocity,
        depth,
        width: 13.5,
        area: None,
        slope: 40.0,
        k: EarthPressure::Coefficient(1.0),
        a: 9.0,
        n: 1.2,
        dead_zone_weight: 40.78 * 2500.0 * 9.81,
        delta1: friction_angle,
        delta2: friction_angle,
        g: 9.81,
    })
    .total
}

#[test]
fn study_wall_and_net_cases() {
    let (wall, net) = (study(4.2, 1.15), study(4.9, 0.98));
    println!("wall {:.1} kN (paper 2251.8), net {:.1} kN (paper 1981.9)", wall / 1e3, net / 1e3);
    assert!((wall / 2251.8e3 - 1.0).abs() < 0.005);
    assert!((net / 1981.9e3 - 1.0).abs() < 0.005);
}

#[test]
fn estimate_command_prints_the_parts() {
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_flexdem"))
        .args(["estimate", "--velocity", "4.2", "--depth", "1.15", "--width", "13.5", "--dead-zone-weight", "1000129.5"])
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    assert!(stdout.contains("F = F_p + F_d + F_g = 2258.9 kN"), "{stdout}");
}

/// `estimate --from-run` reads v, h and the dead-zone mass at the sample of the peak normal
/// force (here the second row) and reports the run's peak beside the formula; the width is
/// the paper's 13.5 m (its procedure), not the run's loaded area over h.
#[test]
fn estimate_reads_its_inputs_from_a_run() {
    let dir = std::env::temp_dir().join("flexdem-estimate-from-run");
    std::fs::create_dir_all(&dir).unwrap();
    let csv = dir.join("series.csv");
    std::fs::write(
        &csv,
        "time_s,barrier_normal_force_N,barrier_loaded_area_m2,debris_approach_speed_m_per_s,debris_approach_depth_m,debris_dead_zone_mass_kg\n\
         1.0,1.0e5,5.0,6.0,0.5,0.0\n\
         2.0,2.0e6,9.0,4.2,1.15,101946.99\n\
         3.0,1.0e6,20.0,1.0,2.0,2.0e5\n",
    )
    .unwrap();
    let table = flexdem::diagnostics::SeriesCsv::read(&csv).unwrap();
    let run = flexdem::study::impact::run_inputs(&table, "barrier", "debris", 9.81).unwrap();
    assert_eq!((run.time, run.velocity, run.depth, run.peak_force), (2.0, 4.2, 1.15, 2.0e6));
    assert_eq!(run.area, Some(9.0));
    assert!((run.dead_zone_weight - 1_000_100.0).abs() < 0.1);
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_flexdem"))
        .args(["estimate", "--from-run", csv.to_str().unwrap()])
        .output()
        .unwrap();
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success(), "{text}");
    // The study's wall inputs (v 4.2, h 1.15, W 13.5, G = 1000.1 kN): 2258.8 kN, as by hand.
    assert!(text.contains("F = F_p + F_d + F_g = 2258.8 kN"), "{text}");
    assert!(text.contains("the run's peak normal force: 2000.0 kN"), "{text}");
    // A run without the needed series is a clear error, not a panic.
    std::fs::write(&csv, "time_s,x\n1.0,2.0\n").unwrap();
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_flexdem")).args(["estimate", "--from-run", csv.to_str().unwrap()]).output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2));
    assert!(err.contains("no column barrier_normal_force_N") && !err.contains("panicked"), "{err}");
}

/// `--angles` takes the comma-separated form its help shows; a vertical smooth wall with a
/// horizontal backfill gives Rankine's k_ac = (1 − sin φ)/(1 + sin φ) = 1/3 at φ = 30°.
/// Before, clap wanted four separate words and refused `30,0,0,0`.
#[test]
fn estimate_takes_the_rankine_angles_as_its_help_writes_them() {
    let run = |angles: &str| {
        std::process::Command::new(env!("CARGO_BIN_EXE_flexdem"))
            .args(["estimate", "--velocity", "4.2", "--depth", "1.15", "--width", "13.5", "--rankine", "active", "--angles", angles])
            .output()
            .unwrap()
    };
    let out = run("30,0,0,0");
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    assert!(stdout.contains("k = 0.3333"), "{stdout}");
    let out = run("30,0,0");
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("four angles"));
}

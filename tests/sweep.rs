//! `flexdem sweep`: error against run time. The shipped sweep of Chung & Ooi test 1 shows
//! velocity Verlet's second order in the peak force against Hertz's closed form; an
//! interrupted sweep resumes without redoing a recorded run; an ensemble's members are
//! perturbed copies whose spread is reported; a setting the scenario refuses is recorded
//! as refused, not run.

mod common;
use common::flexdem;
use flexdem::sweep::observe::order_of_convergence;
use flexdem::sweep::record::{read, RunRecord};
use std::path::{Path, PathBuf};

fn out_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("flexdem-sweep-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

fn repo(path: &str) -> String {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(path).display().to_string()
}

/// Runs the shipped sweep file `sweep` on one thread into a fresh folder named after `name`;
/// the folder (the caller removes it).
fn run_shipped(name: &str, sweep: &str) -> PathBuf {
    let dir = out_dir(name);
    let (code, stderr) = flexdem(&["sweep", &repo(sweep), "--out", dir.to_str().unwrap(), "--threads", "1"]);
    assert_eq!(code, 0, "{stderr}");
    dir
}

fn runs(dir: &Path, names: &[&str]) -> Vec<RunRecord> {
    read(&dir.join("sweep.csv"), &names.iter().map(|s| s.to_string()).collect::<Vec<_>>()).unwrap()
}

#[test]
fn the_peak_force_of_chung_ooi_1_converges_at_second_order_in_dt() {
    let dir = run_shipped("co1", "sweeps/chung_ooi_1_dt.ron");
    let runs = runs(&dir, &["peak_force", "kinetic_after"]);
    assert_eq!(runs.len(), 5);
    let hertz = 10696.889;
    let err: Vec<(f64, f64)> = runs.iter().map(|r| (r.dt, (r.observables[0].unwrap() - hertz).abs() / hertz)).collect();
    for r in &runs {
        println!("dt {:.3e}: peak {:.4} N, kinetic after {:.8} J, {:.2} s", r.dt, r.observables[0].unwrap(), r.observables[1].unwrap(), r.wall);
    }
    // Halving dt divides the error by about 4 at every step of the sweep down to 16 % of
    // the Rayleigh step (20 steps per contact); at 32 % (10 steps) it is out of the
    // asymptotic range.
    for w in err[..4].windows(2) {
        let ratio = w[1].1 / w[0].1;
        assert!((3.0..5.5).contains(&ratio), "error ratio {ratio:.2} between dt {:.2e} and {:.2e}", w[0].0, w[1].0);
    }
    let order = order_of_convergence(&err).unwrap();
    assert!((1.8..2.2).contains(&order), "observed order {order:.3}");
    assert!(err[0].1 < 1e-3, "at 2 % of the Rayleigh step the peak is within 0.1 % of Hertz: {:.2e}", err[0].1);
    // The report states the order and recommends the cheapest setting within 0.1 %.
    let md = std::fs::read_to_string(dir.join("sweep.md")).unwrap();
    assert!(md.contains(&format!("- peak_force: {order:.2}")), "{md}");
    assert!(md.contains("Recommended: setting"), "{md}");
    assert!(dir.join("error_vs_wall_time.png").exists());
    std::fs::remove_dir_all(&dir).unwrap();
}

/// Chung & Ooi test 2 (scenarios/verification/chung_ooi_2.ron): the same Hertz contact
/// through the wall contact, an aluminium sphere on a rigid plane. The peak force converges
/// at second order too (measured 1.99): halving the step divides its error by 3.5–4.5 down
/// to 16 % of the Rayleigh step; at 16 % (43 steps per contact, the impact is slow) it is
/// within 0.05 % of Hertz (measured 0.043 %).
#[test]
fn the_peak_force_of_chung_ooi_2_on_a_wall_converges_at_second_order_in_dt() {
    let dir = run_shipped("co2", "sweeps/chung_ooi_2_dt.ron");
    let runs = runs(&dir, &["peak_force", "kinetic_after"]);
    assert_eq!(runs.len(), 5);
    let hertz = 11369.858;
    let err: Vec<(f64, f64)> = runs.iter().map(|r| (r.dt, (r.observables[0].unwrap() - hertz).abs() / hertz)).collect();
    let energy = 0.226110895;
    for (r, (dt, e)) in runs.iter().zip(&err) {
        let after = r.observables[1].unwrap();
        println!("dt {dt:.3e}: peak {:.3} N ({e:.2e}), kinetic after {after:.9} J", r.observables[0].unwrap());
        // Elastic: the energy comes back to 1.3e-4 at worst (16 %); a lost or made dashpot
        // term would show at 1e-2.
        assert!((after - energy).abs() / energy < 2e-4, "dt {dt:.3e}: {after} J back of {energy} J");
    }
    for w in err[..4].windows(2) {
        let ratio = w[1].1 / w[0].1;
        assert!((3.5..4.5).contains(&ratio), "error ratio {ratio:.2} between dt {:.2e} and {:.2e}", w[0].0, w[1].0);
    }
    let order = order_of_convergence(&err).unwrap();
    assert!((1.9..2.1).contains(&order), "observed order {order:.3}");
    assert!(err[3].1 < 5e-4, "at 16 % of the Rayleigh step the peak is within 0.05 % of Hertz: {:.2e}", err[3].1);
    std::fs::remove_dir_all(&dir).unwrap();
}

/// The closed elastic box (scenarios/verification/elastic_box.ron): nothing dissipates, so
/// the energy ledger's closure is the integrator's energy error, with a zero reference. Its
/// largest magnitude over 2 s is second order in dt (measured 2.14; velocity Verlet is
/// symplectic and second order) and below the 0.1 % of tests/energy.rs at 10 % of the
/// Rayleigh step (measured 0.047 %). The report gives each error relative to the scale.
#[test]
fn the_energy_error_of_a_closed_elastic_box_is_second_order_in_dt() {
    let dir = run_shipped("box", "sweeps/elastic_box_dt.ron");
    let runs = runs(&dir, &["energy_error", "energy_error_at_end"]);
    assert_eq!(runs.len(), 5);
    let err: Vec<(f64, f64)> = runs.iter().map(|r| (r.dt, r.observables[0].unwrap())).collect();
    for (r, (dt, e)) in runs.iter().zip(&err) {
        let end = r.observables[1].unwrap();
        println!("dt {dt:.3e}: largest |closure| {e:.3e}, at the end {end:.3e}");
        assert!(end.abs() <= *e, "the closure at the end is within the largest over the run");
    }
    let order = order_of_convergence(&err).unwrap();
    assert!((1.8..2.5).contains(&order), "observed order {order:.3}");
    assert!(err[2].1 < 1e-3, "at 10 % of the Rayleigh step the energy error is below 0.1 %: {:.2e}", err[2].1);
    let md = std::fs::read_to_string(dir.join("sweep.md")).unwrap();
    assert!(md.contains("errors relative to 1e0") && md.contains(&format!("- energy_error: {order:.2}")), "{md}");
    std::fs::remove_dir_all(&dir).unwrap();
}

/// The axial chain (scenarios/verification/axial_chain.ron) against its exact discrete
/// frequency, with steps from 5 % to 80 % of the bonds' bound: the error is velocity
/// Verlet's alone, (2/Δt) asin(ω Δt/2) − ω, whose leading term is the relative
/// (ω Δt)²/24 — second order. Each measured error, with its sign (Verlet's frequency is too
/// high), is that closed form's to 0.1 %.
#[test]
fn the_bonded_chain_s_frequency_error_is_verlet_s_second_order_phase_error() {
    let dir = run_shipped("chain", "sweeps/axial_chain_dt.ron");
    let runs = runs(&dir, &["omega_1"]);
    assert_eq!(runs.len(), 5);
    let omega = 1830.5059771717317;
    let err: Vec<(f64, f64)> = runs.iter().map(|r| (r.dt, (r.observables[0].unwrap() - omega) / omega)).collect();
    for (dt, e) in &err {
        let verlet = (2.0 / dt * (omega * dt / 2.0).asin() - omega) / omega;
        println!("dt {dt:.3e}: ω₁ error {e:+.6e}, Verlet's {verlet:+.6e} (ratio − 1: {:+.2e})", e / verlet - 1.0);
        assert!((e / verlet - 1.0).abs() < 1e-3, "dt {dt:.3e}: error {e:.3e} against Verlet's {verlet:.3e}");
    }
    let order = order_of_convergence(&err).unwrap();
    assert!((1.9..2.1).contains(&order), "observed order {order:.3}");
    std::fs::remove_dir_all(&dir).unwrap();
}

/// The cantilever (scenarios/verification/cantilever.ron): its first bending frequency is
/// Euler–Bernoulli's to 0.5 % at every stable step (measured −0.16 %: a chain of bonded
/// spheres is not quite a slender beam), and moves by less than 1e-5 between 5 % and 80 %
/// of the bonds' bound: Verlet's phase error at ω₁ Δt ≤ 1e-3 is below 1e-7, so what moves
/// is the measure's (1 ms samples of a signal with higher modes in it).
#[test]
fn a_cantilever_s_first_frequency_does_not_depend_on_the_step() {
    let dir = run_shipped("cantilever", "sweeps/cantilever_dt.ron");
    let runs = runs(&dir, &["omega_1"]);
    assert_eq!(runs.len(), 5);
    let beam = 26.647411310489748;
    let omega: Vec<f64> = runs.iter().map(|r| r.observables[0].unwrap()).collect();
    for (r, w) in runs.iter().zip(&omega) {
        println!("dt {:.3e}: ω₁ {w:.6} rad/s, beam theory {beam:.6} ({:+.3e})", r.dt, w / beam - 1.0);
        assert!((w / beam - 1.0).abs() < 0.005, "dt {:.3e}: ω₁ {w} against beam theory {beam}", r.dt);
    }
    let spread = (omega.iter().cloned().fold(f64::MIN, f64::max) - omega.iter().cloned().fold(f64::MAX, f64::min)) / beam;
    assert!(spread < 1e-5, "ω₁ moves by {spread:.2e} over the steps");
    std::fs::remove_dir_all(&dir).unwrap();
}

/// Writes a sweep file `<name>.ron` in `dir` on Chung & Ooi test 1 with these fields
/// (knobs, observables, …) after its name and scenario.
fn sweep_file(dir: &Path, name: &str, fields: &str) -> PathBuf {
    std::fs::create_dir_all(dir).unwrap();
    let file = dir.join(format!("{name}.ron"));
    let scenario = repo("scenarios/verification/chung_ooi_1.ron");
    std::fs::write(&file, format!("(name: \"{name}\", scenario: \"{scenario}\",\n{fields})")).unwrap();
    file
}

/// The shipped sweep with three settings (0.04, 0.08, 0.16 of the Rayleigh step).
fn small_sweep(dir: &Path, extra: &str) -> PathBuf {
    sweep_file(
        dir,
        "small",
        &format!(
            "knobs: [Dt([RayleighFraction(0.04), RayleighFraction(0.08), RayleighFraction(0.16)])],
             observables: [(name: \"peak_force\", column: \"contact_normal_force_N\", measure: Max)],
             {extra}"
        ),
    )
}

#[test]
fn an_interrupted_sweep_resumes_without_redoing_its_recorded_runs() {
    let dir = out_dir("resume");
    let file = small_sweep(&dir, "");
    let out = dir.join("out");
    let args = ["sweep", file.to_str().unwrap(), "--out", out.to_str().unwrap(), "--threads", "1"];
    let (code, stderr) = flexdem(&args);
    assert_eq!(code, 0, "{stderr}");
    let full = std::fs::read_to_string(out.join("sweep.csv")).unwrap();
    // As a sweep stopped during its third run leaves it: the first two rows (and, had the
    // stop come in the middle of an append, the start of a third: dropped, and redone).
    let two: String = full.lines().take(3).map(|l| format!("{l}\n")).collect();
    std::fs::write(out.join("sweep.csv"), format!("{two}2,0,dt=Rayle")).unwrap();
    let (code, stderr) = flexdem(&args);
    assert_eq!(code, 0, "{stderr}");
    assert!(stderr.contains("3 runs, 2 recorded already") && stderr.contains("1 to go"), "{stderr}");
    let resumed = std::fs::read_to_string(out.join("sweep.csv")).unwrap();
    assert!(resumed.starts_with(&two), "the recorded rows are kept as they were");
    // A sweep file whose settings differ does not resume into these rows either.
    let finer = file.with_file_name("finer.ron");
    std::fs::write(&finer, std::fs::read_to_string(&file).unwrap().replace("RayleighFraction(0.04)", "RayleighFraction(0.03)")).unwrap();
    let (code, stderr) = flexdem(&["sweep", finer.to_str().unwrap(), "--out", out.to_str().unwrap()]);
    assert_eq!(code, 2, "{stderr}");
    assert!(stderr.contains("which this sweep file does not make"), "{stderr}");
    let names = ["peak_force"];
    let (a, b) = (runs(&out, &names), read_text(&full, &names));
    assert_eq!(a.len(), 3);
    assert_eq!(a[2].observables, b[2].observables, "the redone run gives the same peak, bit for bit");
    // A sweep file with other observables does not resume into this one.
    let other = small_sweep(&dir, "").with_file_name("other.ron");
    std::fs::write(&other, std::fs::read_to_string(&file).unwrap().replace("name: \"peak_force\"", "name: \"peak\"")).unwrap();
    let (code, stderr) = flexdem(&["sweep", other.to_str().unwrap(), "--out", out.to_str().unwrap()]);
    assert_eq!(code, 2);
    assert!(stderr.contains("was written by another sweep"), "{stderr}");
    std::fs::remove_dir_all(&dir).unwrap();
}

fn read_text(csv: &str, names: &[&str]) -> Vec<RunRecord> {
    let path = std::env::temp_dir().join(format!("flexdem-sweep-text-{}.csv", std::process::id()));
    std::fs::write(&path, csv).unwrap();
    let r = read(&path, &names.iter().map(|s| s.to_string()).collect::<Vec<_>>()).unwrap();
    std::fs::remove_file(&path).unwrap();
    r
}

#[test]
fn ensemble_members_are_perturbed_copies_and_their_spread_is_reported() {
    let dir = out_dir("ensemble");
    let file = small_sweep(&dir, "ensemble: (runs: 3, jitter: 1e-6), reference_setting: 0");
    let out = dir.join("out");
    let (code, stderr) = flexdem(&["sweep", file.to_str().unwrap(), "--out", out.to_str().unwrap(), "--threads", "1"]);
    assert_eq!(code, 0, "{stderr}");
    let runs = runs(&out, &["peak_force"]);
    assert_eq!(runs.len(), 9, "3 settings × 3 members");
    for s in 0..3 {
        let peaks: Vec<f64> = runs.iter().filter(|r| r.setting == s).map(|r| r.observables[0].unwrap()).collect();
        // Offsets of 1e-6 R move the impact by a few nanoseconds: the peaks differ, by
        // far less than the step's own error.
        assert!(peaks[0] != peaks[1] && peaks[1] != peaks[2], "members differ: {peaks:?}");
        let spread = peaks.iter().fold(0.0f64, |a, &p| a.max((p - peaks[0]).abs())) / peaks[0];
        assert!(spread < 1e-4, "spread {spread:.2e}");
    }
    let md = std::fs::read_to_string(out.join("sweep.md")).unwrap();
    assert!(md.contains(" ± "), "mean ± spread in the table:\n{md}");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_setting_above_the_stability_bound_is_recorded_as_refused() {
    let dir = out_dir("refused");
    let file = sweep_file(
        &dir,
        "refused",
        "knobs: [Dt([RayleighFraction(0.05), Fixed(1e-3)])],
         observables: [(name: \"peak_force\", column: \"contact_normal_force_N\", measure: Max)]",
    );
    let out = dir.join("out");
    let (code, stderr) = flexdem(&["sweep", file.to_str().unwrap(), "--out", out.to_str().unwrap()]);
    assert_eq!(code, 3, "a refused setting is reported by the exit code: {stderr}");
    let runs = runs(&out, &["peak_force"]);
    assert_eq!(runs[0].status, "ok");
    assert!(runs[1].status.starts_with("refused:") && runs[1].status.contains("Rayleigh limit"), "{}", runs[1].status);
    let md = std::fs::read_to_string(out.join("sweep.md")).unwrap();
    assert!(md.contains("refused"), "{md}");
    // Refused first: the sweep goes on with the next setting, and has no speed-up to show.
    let first = dir.join("first.ron");
    std::fs::write(&first, std::fs::read_to_string(&file).unwrap().replace("Dt([RayleighFraction(0.05), Fixed(1e-3)])", "Dt([Fixed(1e-3), RayleighFraction(0.05)])")).unwrap();
    let out_first = dir.join("out_first");
    let (code, stderr) = flexdem(&["sweep", first.to_str().unwrap(), "--out", out_first.to_str().unwrap()]);
    assert_eq!(code, 3, "{stderr}");
    let runs_first = read(&out_first.join("sweep.csv"), &["peak_force".to_owned()]).unwrap();
    assert!(runs_first[0].status.starts_with("refused:") && runs_first[1].status == "ok");
    assert!(!std::fs::read_to_string(out_first.join("sweep.md")).unwrap().contains("inf"));
    // A given reference of zero has no relative error: refused where it is written.
    let zero = dir.join("zero.ron");
    std::fs::write(&zero, std::fs::read_to_string(&file).unwrap().replace("measure: Max)", "measure: Max, reference: Some(0.0))")).unwrap();
    let (code, stderr) = flexdem(&["sweep", zero.to_str().unwrap(), "--out", dir.join("out_zero").to_str().unwrap()]);
    assert_eq!(code, 2);
    assert!(stderr.contains("zero.ron:3:") && stderr.contains("has no relative error") && stderr.contains("scale"), "{stderr}");
    // Neither has a scale that is not positive.
    let scale = dir.join("scale.ron");
    std::fs::write(&scale, std::fs::read_to_string(&file).unwrap().replace("measure: Max)", "measure: Max, reference: Some(0.0), scale: Some(-1))")).unwrap();
    let (code, stderr) = flexdem(&["sweep", scale.to_str().unwrap(), "--out", dir.join("out_scale").to_str().unwrap()]);
    assert!(code == 2 && stderr.contains("scale.ron:3:") && stderr.contains("a scale of -1"), "{stderr}");
    // An unknown column is an error located in the sweep file, before any run.
    let bad = dir.join("bad.ron");
    std::fs::write(&bad, std::fs::read_to_string(&file).unwrap().replace("contact_normal_force_N", "contact_force_kN")).unwrap();
    let (code, stderr) = flexdem(&["sweep", bad.to_str().unwrap(), "--out", out.to_str().unwrap()]);
    assert_eq!(code, 2);
    assert!(stderr.contains("bad.ron:3:") && stderr.contains("no column \"contact_force_kN\"") && stderr.contains("contact_normal_force_N"), "{stderr}");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_softer_material_lowers_the_peak_force_as_hertz_says_and_the_skin_changes_nothing() {
    // F_max ∝ E*^(2/5) at a given impact speed (m* and R* fixed): a shear-modulus scale of
    // 0.1 (E scales with G at the same ν) gives 0.1^0.4 = 0.398 of the force.
    let dir = out_dir("knobs");
    let file = sweep_file(
        &dir,
        "knobs",
        "knobs: [ShearModulusScale(materials: [\"glass\"], values: [1.0, 0.1]), Skin([0.001, 0.004]), Dt([RayleighFraction(0.02)])],
         observables: [(name: \"peak_force\", column: \"contact_normal_force_N\", measure: Max)]",
    );
    let out = dir.join("out");
    let (code, stderr) = flexdem(&["sweep", file.to_str().unwrap(), "--out", out.to_str().unwrap(), "--threads", "1"]);
    assert_eq!(code, 0, "{stderr}");
    let runs = runs(&out, &["peak_force"]);
    let peak = |s: usize| runs.iter().find(|r| r.setting == s).unwrap().observables[0].unwrap();
    // Settings: (scale 1, skin 1 mm), (1, 4 mm), (0.1, 1 mm), (0.1, 4 mm).
    assert_eq!(peak(0), peak(1), "the skin is speed only: the same peak, bit for bit");
    assert_eq!(peak(2), peak(3));
    let ratio = peak(2) / peak(0);
    assert!((ratio / 0.1f64.powf(0.4) - 1.0).abs() < 1e-3, "F(0.1 G) / F(G) = {ratio:.5}, Hertz 0.39811");
    // The dt of a RayleighFraction follows the softer material: √10 times longer.
    let dt = |s: usize| runs.iter().find(|r| r.setting == s).unwrap().dt;
    assert!((dt(2) / dt(0) / 10f64.sqrt() - 1.0).abs() < 1e-9);
    // A material the scenario does not have is named, located in the sweep file.
    std::fs::write(&file, std::fs::read_to_string(&file).unwrap().replace("[\"glass\"]", "[\"steel\"]")).unwrap();
    let (code, stderr) = flexdem(&["sweep", file.to_str().unwrap(), "--out", dir.join("out2").to_str().unwrap()]);
    assert_eq!(code, 2);
    assert!(stderr.contains("knobs.ron:2:") && stderr.contains("no material \"steel\""), "{stderr}");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn with_the_lammps_sliding_spring_the_rebound_spin_converges_at_first_order() {
    // Chung & Ooi test 4 at 10° (micro-slip, e = 0.98): with solver.sliding_spring:
    // CapLessDashpot the spring + dashpot equal the cap while sliding, and the spin the
    // sphere leaves with converges steadily (the default law's is 1.4 % off at 1 % of the
    // Rayleigh step and not monotone: docs/error_vs_runtime.md §2).
    let err = spin_errors("sliding", "sweeps/chung_ooi_4_cap_less_dashpot_dt.ron");
    for w in err.windows(2) {
        assert!(w[1].1 > w[0].1, "the spin's error grows with dt: {:.2e} at {:.2e} s, {:.2e} at {:.2e} s", w[0].1, w[0].0, w[1].1, w[1].0);
    }
    let at_1_percent = err[2].1;
    assert!(at_1_percent < 1e-3, "at 1 % of the Rayleigh step the spin is within 0.1 %: {at_1_percent:.2e}");
    let order = order_of_convergence(&err).unwrap();
    assert!((1.0..2.2).contains(&order), "observed order {order:.2}");
}

/// Runs one of the shipped Chung & Ooi 4 sweeps; (dt, relative error of the rebound spin
/// against setting 0) of every other setting.
fn spin_errors(name: &str, sweep: &str) -> Vec<(f64, f64)> {
    let dir = run_shipped(name, sweep);
    let runs = runs(&dir, &["spin_energy_after", "kinetic_after", "peak_normal_force"]);
    let reference = runs[0].observables[0].unwrap();
    std::fs::remove_dir_all(&dir).unwrap();
    runs[1..].iter().map(|r| (r.dt, (r.observables[0].unwrap() - reference).abs() / reference)).collect()
}

#[test]
fn the_friction_limit_knob_compares_the_two_bounds_on_a_sliding_impact() {
    // Chung & Ooi test 4's sphere at 60° (gross sliding) with e = 0.15: the rebound energy
    // against the rigid-body Coulomb result (e_t = 1 − μ(1+e)/tan θ, v_n′ = e v_n). With the
    // elastic bound (the default) it agrees to the integration error (3.7e-4 measured: e_t
    // is 2e-4 high, tests/chung_ooi.rs); with the positive total force the extra friction
    // of the attractive phase (12 % more tangential impulse) takes 1.56 % of it.
    let dir = out_dir("friction_limit");
    std::fs::create_dir_all(&dir).unwrap();
    let scenario = std::fs::read_to_string(repo("scenarios/verification/chung_ooi_4.ron"))
        .unwrap()
        .replace("restitution: 0.98", "restitution: 0.15")
        .replace("velocity: (0.67722, 0, -3.84075)", "velocity: (3.37750, 0, -1.95)");
    std::fs::write(dir.join("sliding.ron"), scenario).unwrap();
    let (mu, e, theta) = (0.092f64, 0.15f64, 60f64.to_radians());
    let (v_t, v_n) = (3.9 * theta.sin(), 3.9 * theta.cos());
    let e_t = 1.0 - mu * (1.0 + e) / theta.tan();
    let mass = 4000.0 * 4.0 / 3.0 * std::f64::consts::PI * 0.0025f64.powi(3);
    let kinetic = 0.5 * mass * ((e_t * v_t).powi(2) + (e * v_n).powi(2));
    let file = dir.join("limits.ron");
    std::fs::write(
        &file,
        format!(
            "(name: \"limits\", scenario: \"sliding.ron\",
              knobs: [FrictionLimit([Elastic, PositiveTotal])],
              observables: [(name: \"kinetic_after\", column: \"kinetic_translational_J\", measure: Final, reference: Some({kinetic}))])"
        ),
    )
    .unwrap();
    let (code, stderr) = flexdem(&["sweep", file.to_str().unwrap(), "--out", dir.join("out").to_str().unwrap(), "--threads", "1"]);
    assert_eq!(code, 0, "{stderr}");
    let runs = runs(&dir.join("out"), &["kinetic_after"]);
    let err: Vec<f64> = runs.iter().map(|r| (r.observables[0].unwrap() - kinetic) / kinetic).collect();
    println!("rebound energy error: Elastic {:.2e}, PositiveTotal {:.2e}", err[0], err[1]);
    assert!(err[0].abs() < 1e-3, "Elastic: {:.2e}", err[0]);
    assert!((-0.02..-0.012).contains(&err[1]), "PositiveTotal takes more energy: {:.2e}", err[1]);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn with_predicted_dashpot_velocities_the_rebound_spin_converges_at_second_order() {
    // The same sweep with the dashpots at the velocity predicted at the step's end
    // (solver.dashpot_velocity: Predicted): the force and the velocity it damps are at one
    // time level, and the spin's error falls at second order between 1 % and 16 % of the
    // Rayleigh step (measured 0.0016 % … 0.32 %; HalfStep: order 1.36, 0.43 % at 16 %).
    let err = spin_errors("predicted", "sweeps/chung_ooi_4_predicted_dt.ron")[2..7].to_vec();
    let order = order_of_convergence(&err).unwrap();
    println!("spin errors {err:?}, order {order:.2}");
    assert!((1.6..2.5).contains(&order), "observed order {order:.2}");
    assert!(err[3].1 < 2e-3, "at 8 % of the Rayleigh step the spin is within 0.2 %: {:.2e}", err[3].1);
}

#[test]
fn predicted_dashpot_velocities_bring_a_damped_rebound_closer_at_practical_steps() {
    // Chung & Ooi test 3 at e = 0.5, both dashpot velocities (sweeps/chung_ooi_3_dt.ron):
    // at 8 % and 16 % of the Rayleigh step the predicted velocity leaves less than half the
    // rebound-energy error of the half-step one (measured 0.16 % vs 0.86 %, 0.72 % vs 1.75 %).
    let dir = run_shipped("co3", "sweeps/chung_ooi_3_dt.ron");
    let runs = runs(&dir, &["kinetic_after", "peak_force"]);
    let exact = 4.9774624e-4;
    let err = |k: usize| (runs[k].observables[0].unwrap() - exact).abs() / exact;
    // Settings: HalfStep × 9 steps (0.25 % … 64 %), then Predicted × the same; 8 % is the 6th.
    for k in [5, 6] {
        println!("dt {:.3e} s: HalfStep {:.3e}, Predicted {:.3e}", runs[k].dt, err(k), err(k + 9));
        assert!(err(k + 9) < 0.5 * err(k), "setting {k}: Predicted {:.2e} vs HalfStep {:.2e}", err(k + 9), err(k));
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

/// The rolling-friction knob scales every interaction's μ_r: a sphere rolling without slip
/// on a plane decelerates at (5/7) μ_r g, so over 0.5 s its speed falls by 0.350 m/s at
/// μ_r = 0.1, by 0.175 m/s at half of it, and not at all without (the plane's contact has
/// no other loss while rolling: its restitution acts only on the normal motion).
#[test]
fn the_rolling_friction_knob_scales_the_deceleration_of_a_rolling_sphere() {
    let dir = out_dir("rolling");
    std::fs::create_dir_all(&dir).unwrap();
    let (mu_r, g, r, v0) = (0.1, 9.81, 0.01, 1.0);
    let scenario = dir.join("roll.ron");
    std::fs::write(
        &scenario,
        format!(
            "(name: \"roll\", solver: (dt: RayleighFraction(0.2), duration: 0.55, gravity: (0, 0, -{g})),
              materials: [(name: \"m\", density: 2500, youngs_modulus: 1e8, poisson: 0.25)],
              interactions: [(between: (\"m\", \"m\"), friction: 0.5, rolling_friction: {mu_r}, restitution: 0.2)],
              generators: [(name: \"ball\", material: \"m\", layout: List([(position: (0, 0, {z}), radius: {r}, velocity: ({v0}, 0, 0), angular_velocity: (0, {w}, 0))]))],
              walls: [(material: \"m\", shape: Plane(point: (0, 0, 0), normal: (0, 0, 1)))],
              outputs: [Csv(file: \"s.csv\", interval: 0.01, series: [Front(group: \"ball\", direction: (1, 0, 0))])])",
            z = r * 0.9999,
            w = v0 / r
        ),
    )
    .unwrap();
    let file = dir.join("rolling.ron");
    std::fs::write(
        &file,
        format!(
            "(name: \"rolling\", scenario: \"{}\", knobs: [RollingFrictionScale([1.0, 0.5, 0.0])],
              observables: [(name: \"v_early\", column: \"ball_max_speed_m_per_s\", measure: At(0.05)),
                            (name: \"v_late\", column: \"ball_max_speed_m_per_s\", measure: At(0.55))])",
            scenario.display()
        ),
    )
    .unwrap();
    let out = dir.join("out");
    let (code, stderr) = flexdem(&["sweep", file.to_str().unwrap(), "--out", out.to_str().unwrap(), "--threads", "1"]);
    assert_eq!(code, 0, "{stderr}");
    let runs = runs(&out, &["v_early", "v_late"]);
    for (s, scale) in [1.0, 0.5, 0.0].into_iter().enumerate() {
        let run = runs.iter().find(|r| r.setting == s).unwrap();
        let drop = run.observables[0].unwrap() - run.observables[1].unwrap();
        let expected = 5.0 / 7.0 * scale * mu_r * g * 0.5;
        println!("scale {scale}: speed drop {drop:.5} m/s over 0.5 s, expected {expected:.5}");
        assert!((drop - expected).abs() < 0.02 * 0.35, "scale {scale}: drop {drop}, expected {expected}");
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

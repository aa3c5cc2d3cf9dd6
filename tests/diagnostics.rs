//! Diagnostics checked on scenes where their value is known in closed form: W_k of a
//! sphere sliding on a rough plane, the force under a resting column, the tension in a
//! hanging chain, F_m of a pile at rest; and the summary and plots a run writes.

mod common;
use flexdem::diagnostics::SeriesTable;
use flexdem::Simulation;

/// Runs a scenario to its end with its outputs in a fresh temporary folder.
fn run(name: &str, ron: &str) -> (Simulation, std::path::PathBuf) {
    let dir = std::env::temp_dir().join(format!("flexdem-diagnostics-{name}"));
    let _ = std::fs::remove_dir_all(&dir);
    let mut scene = common::scene(ron);
    scene.out_dir = dir.clone();
    let mut sim = Simulation::new(&scene).unwrap();
    let steps = sim.total_steps;
    sim.run_steps(steps, |_| {}).unwrap();
    (sim, dir)
}

/// (time, value) of a column.
fn series(sim: &Simulation, header: &str) -> Vec<(f64, f64)> {
    let table = sim.world.resource::<SeriesTable>();
    let c = table.column(header).unwrap_or_else(|| panic!("no column {header}"));
    table.series(c)
}

const ROCK: &str = "materials: [(name: \"rock\", density: 2500, shear_modulus: 1e9, poisson: 0.25)],
    interactions: [(between: (\"rock\", \"rock\"), friction: 0.3, restitution: 0.5)]";

/// A sphere launched at v0 along a plane with friction μ slides with deceleration μg while
/// friction spins it up (ω R = 5/2 μ g t), until it rolls at 5/7 v0 at t* = 2 v0 / (7 μ g):
/// E(t) = ½ m (v0 − μ g t)² + 5/4 m (μ g t)², then 5/14 m v0². W_k = E(t)/E(t1), t1 the first
/// sample (no impact target). Tolerance 0.5 %: the contact's elastic tangential spring makes
/// the stick-to-slip start and the final sticking a few tangential periods (~1e-4 s) late.
#[test]
fn w_k_of_a_sphere_sliding_on_a_rough_plane_follows_the_analytic_decay() {
    let (sim, _) = run(
        "sliding",
        &format!(
            "(name: \"sliding\", solver: (dt: RayleighFraction(0.2), duration: 0.3, gravity: (0, 0, -9.81)), {ROCK},
              generators: [(name: \"ball\", material: \"rock\", velocity: (2, 0, 0),
                            layout: List([(position: (0, 0, 0.05), radius: 0.05)]))],
              walls: [(name: \"plane\", material: \"rock\", shape: Plane(point: (0, 0, 0), normal: (0, 0, 1)))],
              outputs: [Csv(file: \"s.csv\", interval: 0.01, series: [Kinetic(group: \"ball\")])])"
        ),
    );
    let (v0, mu, g) = (2.0, 0.3, 9.81);
    let t_star = 2.0 * v0 / (7.0 * mu * g);
    let energy = |t: f64| {
        if t < t_star { 0.5 * (v0 - mu * g * t).powi(2) + 1.25 * (mu * g * t).powi(2) } else { 5.0 / 14.0 * v0 * v0 } // per unit mass
    };
    let w_k = series(&sim, "ball_W_k");
    let t1 = w_k[0].0;
    let mut worst: f64 = 0.0;
    for &(t, w) in &w_k {
        let expected = energy(t) / energy(t1);
        worst = worst.max((w / expected - 1.0).abs());
    }
    println!("worst relative error of W_k over {} samples: {worst:.2e}", w_k.len());
    assert!(worst < 5e-3, "W_k deviates by {worst:.3e} from the sliding-then-rolling law");
    let last = w_k.last().unwrap();
    assert!(last.0 > t_star + 0.05, "the run covers the rolling phase");
}

/// Five spheres stacked on a floor, settled by global damping: the floor carries their
/// weight exactly (damping acts on velocity, which is zero at rest). Tolerance 1e-4.
#[test]
fn a_resting_column_loads_the_floor_with_its_weight() {
    let (sim, _) = run(
        "column",
        &format!(
            "(name: \"column\", solver: (dt: RayleighFraction(0.2), duration: 1.0, gravity: (0, 0, -9.81), damping: 20), {ROCK},
              generators: [(name: \"column\", material: \"rock\",
                            layout: Lattice(radius: 0.05, origin: (0, 0, 0.05), spacing: (0.1, 0.1, 0.1), count: (1, 1, 5)))],
              walls: [(name: \"floor\", material: \"rock\", shape: Plane(point: (0, 0, 0), normal: (0, 0, 1)))],
              outputs: [Csv(file: \"c.csv\", interval: 0.05, series: [
                  Force(name: \"floor\", group: \"column\", on: [\"floor\"], normal: (0, 0, -1), area_cell: 0.1)])])"
        ),
    );
    let weight = 5.0 * 2500.0 * 4.0 / 3.0 * std::f64::consts::PI * 0.05f64.powi(3) * 9.81;
    let (_, normal) = *series(&sim, "floor_normal_force_N").last().unwrap();
    let (_, total) = *series(&sim, "floor_force_N").last().unwrap();
    let (_, area) = *series(&sim, "floor_loaded_area_m2").last().unwrap();
    println!("floor force {normal:.6} N (total {total:.6}) vs weight {weight:.6} N, area {area}");
    assert!((normal / weight - 1.0).abs() < 1e-4, "normal force {normal} vs weight {weight}");
    assert!((total / weight - 1.0).abs() < 1e-4);
    assert!((area - 0.01).abs() < 1e-12, "one contact: one 0.1 m cell");
}

/// A chain of bonded spheres hanging from a fixed sphere, settled by damping: the anchor
/// carries the weight of the whole chain, and the largest bond tension (the top bond, the
/// anchor's) equals it too. Tolerance 1e-4.
#[test]
fn a_hanging_chain_pulls_its_anchor_with_its_weight() {
    let (sim, _) = run(
        "chain",
        "(name: \"chain\", solver: (dt: Fixed(2e-6), duration: 0.4, gravity: (0, 0, -9.81), damping: 50),
          materials: [(name: \"cable\", density: 5500, shear_modulus: 3e10, poisson: 0.15)],
          interactions: [(between: (\"cable\", \"cable\"), friction: 0.5, restitution: 0.1)],
          bond_types: [(name: \"cable\", s_n: 8e10, s_t: 5e10), (name: \"clamp\", s_n: 4e11, s_t: 2.5e11)],
          auto_bonds: [(between: (\"cable\", \"cable\"), contact_radius: 0.021, bond: \"clamp\")],
          generators: [
            (name: \"anchor\", material: \"cable\", motion: Fixed, layout: List([(position: (0, 0, 1.0), radius: 0.02)])),
            (name: \"chain\", material: \"cable\", layout: Cable(points: [(0, 0, 0.96), (0, 0, 0.2)], radius: 0.02, bond: \"cable\")),
          ],
          outputs: [Csv(file: \"h.csv\", interval: 0.01, series: [Cable(group: \"chain\", direction: (0, 0, 1))])])",
    );
    let n = (0.76f64 / 0.04).round() + 1.0;
    let weight = n * 5500.0 * 4.0 / 3.0 * std::f64::consts::PI * 0.02f64.powi(3) * 9.81;
    let (_, anchor) = *series(&sim, "chain_anchor_start_force_N").last().unwrap();
    let (_, free_end) = *series(&sim, "chain_anchor_end_force_N").last().unwrap();
    let (_, tension) = *series(&sim, "chain_max_tension_N").last().unwrap();
    let (_, sag) = *series(&sim, "chain_midpoint_deflection_m").last().unwrap();
    println!("{n} spheres: anchor {anchor:.6} N, top tension {tension:.6} N, weight {weight:.6} N, mid-point moved {sag:.3e} m");
    assert!((anchor / weight - 1.0).abs() < 1e-4, "anchor force {anchor} vs weight {weight}");
    assert!((tension / weight - 1.0).abs() < 1e-4, "top tension {tension} vs weight {weight}");
    assert_eq!(free_end, 0.0, "the lower end hangs free");
    assert!(sag < 0.0, "the mid-point moved down as the chain stretched");
}

/// A pile settled in a box comes to rest: every particle is in the dead zone, F_m = 1
/// (exactly: a count). Also the summary and plots the run writes.
#[test]
fn a_pile_at_rest_is_all_dead_zone() {
    let (sim, dir) = run(
        "pile",
        &format!(
            "(name: \"pile\", solver: (dt: RayleighFraction(0.2), duration: 1.5, gravity: (0, 0, -9.81), damping: 5), {ROCK},
              generators: [(name: \"pile\", material: \"rock\",
                            layout: RandomBox(radius_min: 0.02, radius_max: 0.03, count: 60, min: (0, 0, 0), max: (0.2, 0.2, 0.6), seed: 3))],
              walls: [(name: \"floor\", material: \"rock\", shape: Plane(point: (0, 0, 0), normal: (0, 0, 1))),
                      (name: \"x0\", material: \"rock\", shape: Plane(point: (0, 0, 0), normal: (1, 0, 0))),
                      (name: \"x1\", material: \"rock\", shape: Plane(point: (0.2, 0, 0), normal: (-1, 0, 0))),
                      (name: \"y0\", material: \"rock\", shape: Plane(point: (0, 0, 0), normal: (0, 1, 0))),
                      (name: \"y1\", material: \"rock\", shape: Plane(point: (0, 0.2, 0), normal: (0, -1, 0)))],
              outputs: [Csv(file: \"p.csv\", interval: 0.05, series: [
                  DeadZone(group: \"pile\", min: (0, 0, 0), max: (0.2, 0.2, 1), rest_speed: 0.01),
              ]), Plots(dir: \"plots\")])"
        ),
    );
    let f_m = series(&sim, "pile_F_m");
    // At t = 0 the pile is released from rest, all of it below the rest speed.
    assert_eq!((f_m[0].0, f_m[0].1), (0.0, 1.0), "released at rest");
    assert!(f_m[1].1 < 0.5, "falling at first: F_m = {}", f_m[1].1);
    assert_eq!(f_m.last().unwrap().1, 1.0, "at rest in the zone: F_m = 1");
    let mut sim = sim;
    let files = sim.finish("pile").unwrap();
    assert!(files.iter().any(|f| f.ends_with("p.summary.ron")));
    let summary = std::fs::read_to_string(dir.join("p.summary.ron")).unwrap();
    assert!(summary.contains("series: \"pile_F_m\"") && summary.contains("max: 1.0"), "{summary}");
    let png = std::fs::read(dir.join("plots/pile_F_m.png")).unwrap();
    assert_eq!(&png[1..4], b"PNG");
}

/// Three layers of spheres (R = 0.05 m, 0.3 m deep) filling a 1 m × 1 m window, all moving
/// at 0.5 m/s: the approach window sees a 0.3 m deep layer at 0.5 m/s (exact up to
/// rounding: every 0.1 m column holds one stack, its top at 0.3 m).
#[test]
fn approach_window_measures_layer_depth_and_speed() {
    let (sim, _) = run(
        "approach",
        &format!(
            "(name: \"approach\", solver: (dt: RayleighFraction(0.2), duration: 0.001), {ROCK},
              generators: [(name: \"layer\", material: \"rock\", velocity: (0.5, 0, 0),
                            layout: Lattice(radius: 0.05, origin: (0.05, 0.05, 0.05), spacing: (0.1, 0.1, 0.1), count: (10, 10, 3)))],
              outputs: [Csv(file: \"a.csv\", interval: 0.001, series: [Approach(group: \"layer\", min: (0, 0, 0), max: (1, 1, 1))])])"
        ),
    );
    let (_, speed) = *series(&sim, "layer_approach_speed_m_per_s").last().unwrap();
    let (_, depth) = *series(&sim, "layer_approach_depth_m").last().unwrap();
    assert!((speed - 0.5).abs() < 1e-12, "speed {speed}");
    assert!((depth - 0.3).abs() < 1e-12, "depth {depth}");
}

/// The same at the study's radius (R = 0.1 m): a layer exactly 1.0 m deep filling a
/// 1 m × 10 m window reads 1.0 m. The columns must tile the window (5 × 50 of 0.2 m): a
/// mean diameter computed in floating point lands just below 0.2 m, and counting columns
/// with `ceil` of that made 6 × 51 of them, of which 56 were empty (depth 0.817 m).
#[test]
fn approach_depth_at_the_study_radius_counts_the_columns_that_tile_the_window() {
    let (sim, _) = run(
        "approach_r01",
        &format!(
            "(name: \"approach_r01\", solver: (dt: RayleighFraction(0.2), duration: 0.001), {ROCK},
              generators: [(name: \"layer\", material: \"rock\",
                            layout: Lattice(radius: 0.1, origin: (0.1, 0.1, 0.1), spacing: (0.2, 0.2, 0.2), count: (5, 50, 5)))],
              outputs: [Csv(file: \"a.csv\", interval: 0.001, series: [Approach(group: \"layer\", min: (0, 0, 0), max: (1, 10, 2))])])"
        ),
    );
    let (_, depth) = *series(&sim, "layer_approach_depth_m").last().unwrap();
    assert!((depth - 1.0).abs() < 1e-9, "depth {depth}");
}

/// Time means come from every step, not from the samples: a sphere falling from rest has
/// v = g n Δt after n steps (velocity Verlet is exact under constant gravity), so the mean
/// of E = ½ m v² over the steps of a window is a sum known in closed form; the sampled
/// value at the row's step is not it.
#[test]
fn time_means_average_every_step_of_their_window() {
    let (sim, _) = run(
        "means",
        &format!(
            "(name: \"means\", solver: (dt: Fixed(1e-4), duration: 0.01, gravity: (0, 0, -10)), {ROCK},
              generators: [(name: \"ball\", material: \"rock\", layout: List([(position: (0, 0, 0), radius: 0.05)]))],
              outputs: [Csv(file: \"m.csv\", interval: 0.001,
                            means: [(column: \"kinetic_translational_J\", windows: [0.001, 0.005])])])"
        ),
    );
    let mass = 2500.0 * 4.0 / 3.0 * std::f64::consts::PI * 0.05f64.powi(3);
    let energy = |n: u64| 0.5 * mass * (10.0 * 1e-4 * n as f64).powi(2);
    let mean = |steps: std::ops::RangeInclusive<u64>| steps.clone().map(energy).sum::<f64>() / steps.count() as f64;
    let sampled = series(&sim, "kinetic_translational_J");
    let m10 = series(&sim, "kinetic_translational_mean_1ms_J");
    let m50 = series(&sim, "kinetic_translational_mean_5ms_J");
    assert_eq!((m10.len(), m50.len()), (11, 11));
    assert_eq!(m10[0].1, 0.0, "at t = 0 the mean is the one value there is");
    for k in 1..=10u64 {
        let row = k as usize;
        let expected10 = mean(10 * k - 9..=10 * k);
        assert!((m10[row].1 / expected10 - 1.0).abs() < 1e-12, "row {k}: 1 ms mean {} against {expected10}", m10[row].1);
        assert!((sampled[row].1 / energy(10 * k) - 1.0).abs() < 1e-12);
        assert!(sampled[row].1 > 1.05 * m10[row].1, "the sample is the window's end, above its mean");
        if k >= 5 {
            let expected50 = mean(10 * k - 49..=10 * k);
            assert!((m50[row].1 / expected50 - 1.0).abs() < 1e-12, "row {k}: 5 ms mean {} against {expected50}", m50[row].1);
        }
    }
}

/// A window that is not a whole number of sampling intervals is refused at the field.
#[test]
fn a_mean_window_off_the_sampling_grid_is_refused_with_its_place() {
    let ron = format!(
        "(name: \"means\", solver: (dt: Fixed(1e-4), duration: 0.1), {ROCK},
  generators: [(name: \"ball\", material: \"rock\", layout: List([(position: (0, 0, 0), radius: 0.05)]))],
  outputs: [Csv(file: \"m.csv\", interval: 0.01,
    means: [(column: \"kinetic_translational_J\", windows: [0.01, 0.015])])])"
    );
    let err = flexdem::Scene::from_str("means.ron", &ron, std::path::Path::new(".")).unwrap_err().to_string();
    assert!(err.contains("means.ron:5:") && err.contains("0.015 s is not a whole number of sampling intervals"), "{err}");
}

/// `flexdem plot` draws one column of several runs on the same axes; a missing column is a
/// clear error (exit 2), not a panic.
#[test]
fn plot_command_compares_runs() {
    let dir = std::env::temp_dir().join("flexdem-plot-command");
    std::fs::create_dir_all(&dir).unwrap();
    let (a, b, png) = (dir.join("a.csv"), dir.join("b.csv"), dir.join("f.png"));
    std::fs::write(&a, "time_s,force_N\n0.0,1.0\n1.0,3.0\n2.0,NaN\n").unwrap();
    std::fs::write(&b, "time_s,force_N\n0.0,2.0\n1.0,1.0\n").unwrap();
    let _ = std::fs::remove_file(&png);
    let arg = |p: &std::path::Path, l: &str| format!("{}={l}", p.display());
    let (code, err) = common::flexdem(&["plot", "--column", "force_N", "--out", png.to_str().unwrap(), "--scale", "1000", &arg(&a, "net"), &arg(&b, "wall")]);
    assert_eq!(code, 0, "{err}");
    assert_eq!(&std::fs::read(&png).unwrap()[1..4], b"PNG");
    let (code, err) = common::flexdem(&["plot", "--column", "speed", "--out", png.to_str().unwrap(), a.to_str().unwrap()]);
    assert_eq!(code, 2);
    assert!(err.contains("no column speed"), "{err}");
    // A published value as a marker; a marker that is not two numbers is refused.
    let (code, err) = common::flexdem(&["plot", "--column", "force_N", "--out", png.to_str().unwrap(), "--marker", "1.5,2500,study", a.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    let (code, err) = common::flexdem(&["plot", "--column", "force_N", "--out", png.to_str().unwrap(), "--marker", "1.5;2500", a.to_str().unwrap()]);
    assert_eq!(code, 2);
    assert!(err.contains("expected TIME,VALUE[,LABEL]"), "{err}");
    // SVG for a .svg name; an output folder that does not exist is named.
    let svg = dir.join("f.svg");
    let (code, err) = common::flexdem(&["plot", "--column", "force_N", "--out", svg.to_str().unwrap(), "--title", "net force", a.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    let text = std::fs::read_to_string(&svg).unwrap();
    assert!(text.starts_with("<svg") && text.contains("net force"), "{}", &text[..200.min(text.len())]);
    let missing = dir.join("no-such-folder").join("f.png");
    let (code, err) = common::flexdem(&["plot", "--column", "force_N", "--out", missing.to_str().unwrap(), a.to_str().unwrap()]);
    assert_eq!(code, 2);
    assert!(err.contains("does not exist") && err.contains("no-such-folder"), "{err}");
}

/// `Plots` draws one figure per quantity that changes: a ball dropped on a floor gets its
/// energy (the translational kinetic energy; the rotational one stays 0 and is left out),
/// the wall contacts and the total translational energy, but no figure of its impact time (an
/// event time), nor of the particle contacts (0 throughout). Listed series are drawn
/// instead, and a series that is not a column is refused by name. Before, every column had
/// a PNG, the constants and the event times too.
#[test]
fn plots_draw_the_quantities_that_change_and_leave_out_event_times_and_constants() {
    let scene = |plots: &str| {
        format!(
            "(name: \"drop\", solver: (dt: Fixed(1e-5), duration: 0.05, gravity: (0, 0, -9.81)), {ROCK},
              generators: [(name: \"ball\", material: \"rock\", layout: List([(position: (0, 0, 0.105), radius: 0.1)]))],
              walls: [(name: \"floor\", material: \"rock\", shape: Plane(point: (0, 0, 0), normal: (0, 0, 1)))],
              outputs: [Csv(file: \"s.csv\", interval: 0.005, series: [Kinetic(group: \"ball\", impact: [\"floor\"])]), {plots}])"
        )
    };
    let pngs = |dir: &std::path::Path| {
        let mut names: Vec<String> = std::fs::read_dir(dir.join("plots")).unwrap().map(|f| f.unwrap().file_name().to_string_lossy().into_owned()).collect();
        names.sort();
        names
    };
    let (mut sim, dir) = run("plots-curves", &scene("Plots(dir: \"plots\")"));
    assert!(series(&sim, "ball_impact_time_s").iter().any(|p| p.1.is_finite()), "the ball hits the floor");
    assert!(series(&sim, "contacts").iter().all(|p| p.1 == 0.0) && series(&sim, "ball_kinetic_rotational_J").iter().all(|p| p.1 == 0.0));
    let written = sim.finish("drop").unwrap();
    let names = pngs(&dir);
    println!("{names:?}");
    assert_eq!(names, ["ball_W_k.png", "ball_kinetic_translational_J.png", "kinetic_translational_J.png", "wall_contacts.png"]);
    assert!(written.contains(&dir.join("plots/ball_kinetic_translational_J.png")));

    let (mut sim, dir) = run("plots-listed", &scene("Plots(dir: \"plots\", series: [\"ball_kinetic_translational_J\", \"ball_kinetic_rotational_J\"])"));
    sim.finish("drop").unwrap();
    assert_eq!(pngs(&dir), ["ball_energy_J.png"], "one figure, both listed columns on it");

    let mut refused = common::scene(&scene("Plots(dir: \"plots\", series: [\"ball_speed\"])"));
    refused.out_dir = std::env::temp_dir().join("flexdem-diagnostics-plots-refused");
    let error = Simulation::new(&refused).err().expect("refused");
    println!("{error}");
    assert!(error.contains("\"ball_speed\" is not a column") && error.contains("ball_kinetic_translational_J"), "{error}");
    // Located at the listed name (line 5 of the text above, where `"ball_speed"` stands).
    let line5 = scene("Plots(dir: \"plots\", series: [\"ball_speed\"])").lines().nth(4).unwrap().to_string();
    let col = line5.find("\"ball_speed\"").unwrap() + 1;
    assert!(error.contains(&format!(":5:{col}")), "{error}");
    let mut refused = common::scene(&scene("Plots(dir: \"plots\", series: [\"ball_impact_time_s\"])"));
    refused.out_dir = std::env::temp_dir().join("flexdem-diagnostics-plots-refused");
    let error = Simulation::new(&refused).err().expect("refused");
    assert!(error.contains("is an event time or a coordinate"), "{error}");
}

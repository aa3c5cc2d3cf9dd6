//! What flexdem refuses before a run starts (issue 10, §3): non-finite vectors, scenes
//! larger than the particle limit, names that would break the CSV or escape the run folder,
//! duplicated walls, interactions and outputs, unsound damping; each a located error from
//! `flexdem check` (exit 2, never a panic). And what it accepts: a byte-order mark, a step
//! above 40 % of the limit (with a located warning).

mod common;
use common::flexdem;

/// A small valid scene; each test breaks one thing in it.
const BASE: &str = r#"(name: "refusal", solver: (duration: 0.01, dt: RayleighFraction(0.2), gravity: (0, 0, -9.81)),
    materials: [(name: "rock", density: 2500, shear_modulus: 1e9, poisson: 0.2)],
    interactions: [(between: ("rock", "rock"), friction: 0.5, restitution: 0.5)],
    generators: [(name: "debris", material: "rock", layout: List([(position: (0, 0, 0.2), radius: 0.1)]))],
    walls: [(name: "floor", material: "rock", shape: Plane(point: (0, 0, 0), normal: (0, 0, 1)))],
    outputs: [Csv(file: "series.csv", interval: 0.001)],
)
"#;

/// Writes `text` as a scenario file and runs `flexdem check` on it.
fn check(name: &str, text: &str) -> (i32, String, String) {
    let dir = std::env::temp_dir().join("flexdem-refusals");
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(format!("{name}.ron"));
    std::fs::write(&path, text).unwrap();
    let path = path.display().to_string();
    let (code, stderr) = flexdem(&["check", &path]);
    (code, stderr, path)
}

/// The base scene with `from` replaced by `to`.
fn variant(from: &str, to: &str) -> String {
    assert!(BASE.contains(from), "the base scene has no {from:?}");
    BASE.replacen(from, to, 1)
}

/// `check` refuses the variant at `line:col` with `message`.
fn refuses(name: &str, text: &str, location: &str, message: &str) {
    let (code, stderr, path) = check(name, text);
    assert_eq!(code, 2, "{name}: exit code\n{stderr}");
    // A bare line number where the column is the RON parser's (the end of the value).
    let at = if location.contains(':') { format!("{path}:{location}: error: ") } else { format!("{path}:{location}:") };
    assert!(stderr.starts_with(&at) && stderr.contains(": error: "), "{name}: expected the error at {location}\n{stderr}");
    assert!(stderr.contains(message), "{name}: expected {message:?}\n{stderr}");
}

#[test]
fn the_base_scene_is_valid() {
    let (code, stderr, _) = check("base", BASE);
    assert_eq!(code, 0, "{stderr}");
}

#[test]
fn non_finite_vectors_are_refused_where_they_are_written() {
    refuses("nan_position", &variant("(0, 0, 0.2)", "(NaN, 0, 0.2)"), "4", "expected a vector of finite numbers, found (NaN, 0, 0.2)");
    refuses("inf_gravity", &variant("(0, 0, -9.81)", "(0, 0, -inf)"), "1", "expected a vector of finite numbers, found (0, 0, -inf)");
    refuses("nan_normal", &variant("normal: (0, 0, 1)", "normal: (0, NaN, 1)"), "5", "found (0, NaN, 1)");
    let mesh = variant(
        "Plane(point: (0, 0, 0), normal: (0, 0, 1))",
        "Mesh(vertices: [(0, 0, 0), (1, 0, 0), (0, inf, 0)], triangles: [(0, 1, 2)])",
    );
    refuses("inf_vertex", &mesh, "5", "entry 3 of the list is not finite: (0, inf, 0)");
    let cable = variant("List([(position: (0, 0, 0.2), radius: 0.1)])", "Lattice(radius: 0.1, origin: (0, 0, 0.2), spacing: (0.2, NaN, 0.2), count: (1, 1, 1))");
    refuses("nan_spacing", &cable, "4", "found (0.2, NaN, 0.2)");
}

#[test]
fn scenes_beyond_the_particle_limit_are_refused_before_allocating() {
    // 4e6³ spheres do not fit in 32 (nor 64) bits: today this wrapped, or aborted.
    let huge = variant(
        "List([(position: (0, 0, 0.2), radius: 0.1)])",
        "Lattice(radius: 0.1, origin: (0, 0, 0.2), spacing: (0.2, 0.2, 0.2), count: (4000000, 4000000, 4000000))",
    );
    refuses("huge_lattice", &huge, "4:61", "more particles than a 64-bit count holds, above the limit of 10000000");
    let net = variant(
        "List([(position: (0, 0, 0.2), radius: 0.1)])",
        "Net(origin: (0, 0, 1), u: (1, 0, 0), v: (0, 1, 0), extent: (1000, 1000), opening: 0.0002, radius: 0.0001, bond: \"b\")",
    )
    .replace("outputs:", "bond_types: [(name: \"b\", s_n: 1e9, s_t: 1e9)], outputs:");
    refuses("fine_net", &net, "4:61", "GiB");
    // The limit is settable: the same lattice, at 8 spheres, against a limit of 7.
    let small = variant("List([(position: (0, 0, 0.2), radius: 0.1)])", "Lattice(radius: 0.1, origin: (0, 0, 0.2), spacing: (0.2, 0.2, 0.2), count: (2, 2, 2))")
        .replace("gravity: (0, 0, -9.81))", "gravity: (0, 0, -9.81), max_particles: 7)");
    refuses("limit_settable", &small, "4:61", "this generator would create 8 particles (8 in the scene with those before it), above the limit of 7");
}

#[test]
fn names_that_would_break_the_csv_or_leave_the_run_folder() {
    refuses("comma_group", &variant("name: \"debris\"", "name: \"deb,ris\""), "4:25", "the generator name \"deb,ris\" cannot be used: it contains ','");
    refuses("quote_wall", &variant("name: \"floor\"", "name: \"fl\\\"oor\""), "5:20", "the wall name \"fl\\\"oor\" cannot be used");
    refuses("newline_force", &variant("interval: 0.001)", "interval: 0.001, series: [Force(name: \"a\\nb\", group: \"debris\", on: [\"floor\"], normal: (0, 0, -1))])"), "6", "cannot be used: it contains '\\n'");
    refuses("dotdot_run", &variant("name: \"refusal\"", "name: \"../elsewhere\""), "1:8", "the run name \"../elsewhere\" cannot be used: it contains '/'");
    refuses("dotdot_csv", &variant("file: \"series.csv\"", "file: \"../series.csv\""), "6:25", "must be a relative path inside the run folder");
    refuses("absolute_csv", &variant("file: \"series.csv\"", "file: \"/abs/series.csv\""), "6:25", "must be a relative path inside the run folder");
}

#[test]
fn duplicated_walls_interactions_and_outputs() {
    let two_floors = variant("walls: [(name: \"floor\"", "walls: [(name: \"floor\", material: \"rock\", shape: Plane(point: (0, 0, 0), normal: (0, 0, 1))), (name: \"floor\"");
    refuses("two_floors", &two_floors, "5:106", "two walls are named \"floor\"");
    // An unnamed second wall is "wall1": a first wall named so clashes with it.
    let default_name = variant("walls: [(name: \"floor\"", "walls: [(name: \"wall1\", material: \"rock\", shape: Plane(point: (0, 0, 0), normal: (0, 0, 1))), (name: None");
    refuses("default_wall_name", &default_name, "5:106", "two walls are named \"wall1\"");
    refuses("wall_like_group", &variant("name: \"floor\"", "name: \"debris\""), "5:20", "the wall \"debris\" has the name of a generator");
    let twice = variant("restitution: 0.5)]", "restitution: 0.5), (between: (\"rock\", \"rock\"), friction: 0.3, restitution: 0.2)]");
    refuses("interaction_twice", &twice, "3:92", "the interaction between \"rock\" and \"rock\" is given twice");
    let two_csv = variant("interval: 0.001)]", "interval: 0.001), Csv(file: \"b.csv\", interval: 0.01)]");
    refuses("two_csv", &two_csv, "6:57", "a second Csv output");
    let same_path = variant("interval: 0.001)]", "interval: 0.001), Rrd(file: \"series.csv\", interval: 0.01)]");
    refuses("csv_and_rrd", &same_path, "6:67", "the Rrd output would write to \"series.csv\", which the Csv output writes too");
    let two_kinetic = variant("interval: 0.001)", "interval: 0.001, series: [Kinetic(group: \"debris\"), Kinetic(group: \"debris\", impact: [\"floor\"])])");
    refuses("two_kinetic", &two_kinetic, "6:91", "a second Kinetic series for \"debris\"");
}

#[test]
fn damping_that_would_reverse_velocities() {
    let damped = variant("gravity: (0, 0, -9.81))", "gravity: (0, 0, -9.81), damping: 1e6)");
    refuses("damping", &damped, "1:104", "global damping c Δt = ");
}

#[test]
fn the_dt_error_points_at_the_dt_field() {
    // "dt" appears first in the run name: the caret must still be on the solver's field.
    let text = variant("name: \"refusal\", solver: (duration: 0.01, dt: RayleighFraction(0.2)", "name: \"dt_first\", solver: (duration: 0.01, dt: Fixed(1)");
    refuses("dt_caret", &text, "1:49", "is above the Rayleigh limit");
}

#[test]
fn a_byte_order_mark_is_accepted() {
    let (code, stderr, _) = check("bom", &format!("\u{feff}{BASE}"));
    assert_eq!(code, 0, "{stderr}");
}

#[test]
fn a_step_above_forty_percent_of_the_limit_is_a_located_warning() {
    let (code, stderr, path) = check("dt_warning", &variant("RayleighFraction(0.2)", "RayleighFraction(0.6)"));
    assert_eq!(code, 0, "{stderr}");
    assert!(stderr.starts_with(&format!("{path}:1:48: warning: the time step is 60 % of the Rayleigh limit")), "{stderr}");
}

/// Predicted dashpots with rolling friction at the study's 20 % of the Rayleigh step are
/// warned about at the field (docs/error_vs_runtime.md §1c); the default is not.
#[test]
fn predicted_dashpots_with_rolling_friction_at_a_large_step_are_a_located_warning() {
    let rolling = variant("friction: 0.5,", "friction: 0.5, rolling_friction: 0.2,");
    let predicted = rolling.replace("gravity: (0, 0, -9.81))", "gravity: (0, 0, -9.81), dashpot_velocity: Predicted)");
    let (code, stderr, _) = check("predicted_rolling", &predicted);
    assert_eq!(code, 0, "{stderr}");
    assert!(stderr.contains(":1:") && stderr.contains("warning: Predicted dashpots with rolling friction at 20 % of the Rayleigh step"), "{stderr}");
    let (code, stderr, _) = check("halfstep_rolling", &rolling);
    assert_eq!(code, 0, "{stderr}");
    assert!(!stderr.contains("Predicted"), "{stderr}");
}

#[test]
fn thousands_of_worker_threads_are_refused() {
    let (_, _, path) = check("threads", BASE);
    let (code, stderr) = flexdem(&["run", &path, "--threads", "100000", "--steps", "1"]);
    assert_eq!(code, 2, "{stderr}");
    assert!(stderr.contains("error: 100000 worker threads asked for on a machine with"), "{stderr}");
}

//! Malformed scenarios give a located message (file:line:col), a hint where one helps, a
//! non-zero exit code and never a panic.

mod common;
use common::flexdem;

fn rejects(file: &str, location: &str, message: &str) {
    let path = format!("tests/bad_scenarios/{file}");
    let (code, stderr) = flexdem(&["check", &path]);
    assert_eq!(code, 2, "{file}: exit code\n{stderr}");
    assert!(stderr.starts_with(&format!("{path}:{location}: error: ")), "{file}: location {location}\n{stderr}");
    assert!(stderr.contains(message), "{file}: expected {message:?}\n{stderr}");
}

#[test]
fn syntax_error() {
    rejects("syntax_error.ron", "3:62", "Expected comma");
}

#[test]
fn unknown_field() {
    rejects("unknown_field.ron", "2:32", "Unexpected field named `densty` in `MaterialSpec`, expected one of `name`, `density`");
}

#[test]
fn negative_radius() {
    rejects("negative_radius.ron", "4:61", "expected a positive number, found -0.1");
}

#[test]
fn missing_material() {
    rejects("missing_material.ron", "4:29", "uses the material \"granite\", which is not defined");
}

#[test]
fn dt_above_the_rayleigh_limit() {
    rejects("dt_above_limit.ron", "1:28", "is above the Rayleigh limit 5.4632e-4 s");
}

#[test]
fn vector_written_as_a_list() {
    rejects("vector_as_list.ron", "4:73", "Expected opening `(` for struct `DVec3`");
}

#[test]
fn missing_interaction() {
    rejects("missing_interaction.ron", "3:19", "no interaction is given between \"rock\" and \"rock\"");
}

#[test]
fn material_without_modulus() {
    rejects("no_modulus.ron", "2:24", "needs exactly one of youngs_modulus and shear_modulus");
}

#[test]
fn missing_file() {
    let (code, stderr) = flexdem(&["check", "tests/bad_scenarios/does_not_exist.ron"]);
    assert_eq!(code, 2);
    assert!(stderr.contains("does_not_exist.ron: error: cannot read the scenario"), "{stderr}");
}

#[test]
fn non_finite_state_stops_the_run_with_particle_step_and_time() {
    let dir = std::env::temp_dir().join("flexdem-blowup-test");
    let (code, stderr) = flexdem(&["run", "tests/blowup_coincident.ron", "--out", dir.to_str().unwrap()]);
    assert_eq!(code, 3, "{stderr}");
    assert!(stderr.contains("error: the state of particle 0 became non-finite at step 1 (t = 1.000000e-6 s)"), "{stderr}");
    assert!(stderr.contains("Likely cause: particle 0 entered the scene 1 steps earlier"), "{stderr}");
}

#[test]
fn coincident_spheres_are_refused_where_they_are_created() {
    let text = std::fs::read_to_string("tests/blowup_coincident.ron").unwrap().replace(", overlap_tolerance: 10", "");
    let path = std::env::temp_dir().join("flexdem-coincident.ron");
    std::fs::write(&path, text).unwrap();
    let (code, stderr) = flexdem(&["check", path.to_str().unwrap()]);
    assert_eq!(code, 2, "{stderr}");
    assert!(stderr.contains("flexdem-coincident.ron:6:45: error: generator 1 creates particles 0 at [0.0, 0.0, 0.0] and 1 at [0.0, 0.0, 0.0] overlapping by 2.000e-1 m, 200 % of the smaller radius"), "{stderr}");
}

#[test]
fn unknown_field_inside_a_layout() {
    rejects("unknown_layout_field.ron", "4:85", "Unexpected field named `spaceing` in `Lattice`");
}

#[test]
fn skewed_rectangle() {
    rejects("skewed_rectangle.ron", "5:85", "the rectangle edges u and v must be perpendicular");
}

#[test]
fn check_leaves_an_earlier_runs_output_alone() {
    let (code, stderr) = flexdem(&["run", "scenarios/cable_tension.ron", "--steps", "3000"]);
    assert_eq!(code, 0, "{stderr}");
    let csv = "runs/cable_tension/tension.csv";
    let rows = || std::fs::read_to_string(csv).unwrap().lines().count();
    let before = rows();
    assert!(before > 2, "the run wrote its series");
    let (code, _) = flexdem(&["check", "scenarios/cable_tension.ron"]);
    assert_eq!(code, 0);
    assert_eq!(rows(), before, "check must not truncate the series");
}

#[test]
fn diagnostic_of_an_unknown_group() {
    rejects("unknown_series_group.ron", "5:72", "a diagnostic names the group \"debri\", but no generator has that name");
}

#[test]
fn two_generators_with_one_name() {
    rejects("duplicate_group.ron", "5:22", "the generator name \"debris\" is used twice");
}

/// A print-only command whose stdout is closed (`flexdem estimate … | head -c0`) ends
/// without a panic message.
#[test]
fn a_closed_stdout_ends_a_print_only_command_quietly() {
    // The pipe's read end is closed before the command starts, so its first line meets it.
    let (reader, writer) = std::io::pipe().unwrap();
    drop(reader);
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_flexdem"))
        .args(["estimate", "--velocity", "4.2", "--depth", "1.15", "--width", "13.5"])
        .stdout(writer)
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!err.contains("panicked"), "{err}");
}

/// A `Force` named "wall" (the natural name for a wall's force) would write `wall_contacts`,
/// a scene-wide column: refused at its name. Before, `check` and `run` said only "two
/// diagnostics write the series" with no place in the file.
#[test]
fn force_named_like_a_scene_wide_column() {
    rejects("force_named_wall.ron", "6:69", "a Force named \"wall\" would write the column wall_contacts");
}

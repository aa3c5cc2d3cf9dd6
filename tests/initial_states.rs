//! Checked initial states (issue 10, §2): spheres created overlapping each other, straddling
//! a plane, inside a rectangle or centred on a mesh edge were catapulted at hundreds of m/s
//! with exit 0. Now each is a located error at the generator (or, for a batch that appears
//! during the run, a stop naming it); bonded overlaps stay allowed.

mod common;
use common::flexdem;

const HEAD: &str = r#"(name: "initial", solver: (duration: 0.2, dt: RayleighFraction(0.2), gravity: (0, 0, -9.81)TOLERANCE),
    materials: [(name: "rock", density: 2500, shear_modulus: 1e8, poisson: 0.2)],
    interactions: [(between: ("rock", "rock"), friction: 0.5, restitution: 0.5)],
    bond_types: [(name: "wire", s_n: 1e8, s_t: 1e8)],
"#;

/// A scene of `generators` and `walls` (RON lists' contents) written to a file; the exit
/// code and stderr of `flexdem <command>` on it.
fn scene(command: &str, name: &str, tolerance: Option<f64>, generators: &str, walls: &str) -> (i32, String) {
    let head = HEAD.replace("TOLERANCE", &tolerance.map(|t| format!(", overlap_tolerance: {t}")).unwrap_or_default());
    let text = format!("{head}    generators: [{generators}],\n    walls: [{walls}],\n)\n");
    let dir = std::env::temp_dir().join("flexdem-initial-states");
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(format!("{name}.ron"));
    std::fs::write(&path, text).unwrap();
    let out = dir.join(name);
    let path = path.to_str().unwrap();
    match command {
        "check" => flexdem(&["check", path]),
        _ => flexdem(&["run", path, "--out", out.to_str().unwrap()]),
    }
}

const FLOOR: &str = r#"(name: "floor", material: "rock", shape: Plane(point: (0, 0, 0), normal: (0, 0, 1)))"#;

fn listed(spheres: &[(f64, f64, f64, f64)]) -> String {
    let list: Vec<String> = spheres.iter().map(|(x, y, z, r)| format!("(position: ({x}, {y}, {z}), radius: {r})")).collect();
    format!("(name: \"rocks\", material: \"rock\", layout: List([{}]))", list.join(", "))
}

fn refused(code: i32, stderr: &str, needles: &[&str]) {
    assert_eq!(code, 2, "{stderr}");
    assert!(stderr.contains(":5:") && stderr.contains(": error: "), "located at the generators (line 5)\n{stderr}");
    for n in needles {
        assert!(stderr.contains(n), "expected {n:?}\n{stderr}");
    }
}

#[test]
fn spheres_overlapping_by_half_a_radius_are_refused() {
    let (code, stderr) = scene("check", "pair", None, &listed(&[(0.0, 0.0, 0.5, 0.1), (0.15, 0.0, 0.5, 0.1)]), FLOOR);
    refused(code, &stderr, &["generator \"rocks\" creates particles 0 at [0.0, 0.0, 0.5] and 1 at [0.15, 0.0, 0.5] overlapping by 5.000e-2 m, 50 % of the smaller radius"]);
}

#[test]
fn a_sphere_straddling_a_plane_is_refused() {
    let (code, stderr) = scene("check", "plane", None, &listed(&[(0.0, 0.0, 0.02, 0.1)]), FLOOR);
    refused(code, &stderr, &["creates particle 0 at [0.0, 0.0, 0.02] overlapping the wall \"floor\" by 8.000e-2 m, 80 % of its radius"]);
}

#[test]
fn a_sphere_inside_a_rectangle_or_on_a_mesh_edge_is_refused() {
    let rect = r#"(name: "plate", material: "rock", shape: Rectangle(origin: (-1, -1, 0.5), u: (2, 0, 0), v: (0, 2, 0)))"#;
    let (code, stderr) = scene("check", "rectangle", None, &listed(&[(0.3, 0.2, 0.5, 0.1)]), &format!("{FLOOR}, {rect}"));
    refused(code, &stderr, &["overlapping the wall \"plate\" by 1.000e-1 m, 100 % of its radius"]);
    // Two triangles sharing the edge x = y; the sphere's centre on that edge.
    let mesh = r#"(name: "ramp", material: "rock", shape: Mesh(vertices: [(0, 0, 1), (1, 0, 1), (1, 1, 1), (0, 1, 1)], triangles: [(0, 1, 2), (0, 2, 3)]))"#;
    let (code, stderr) = scene("check", "mesh_edge", None, &listed(&[(0.5, 0.5, 1.0, 0.1)]), &format!("{FLOOR}, {mesh}"));
    refused(code, &stderr, &["overlapping the wall \"ramp\" by 1.000e-1 m, 100 % of its radius"]);
}

#[test]
fn an_overlapping_lattice_is_refused_and_the_tolerance_is_settable() {
    let lattice = r#"(name: "block", material: "rock", layout: Lattice(radius: 0.1, origin: (0, 0, 0.5), spacing: (0.19, 0.2, 0.2), count: (3, 1, 1)))"#;
    let (code, stderr) = scene("check", "lattice", None, lattice, FLOOR);
    refused(code, &stderr, &["overlapping by 1.000e-2 m, 10 % of the smaller radius", "raise solver.overlap_tolerance (now 0.01"]);
    let (code, stderr) = scene("check", "lattice_tolerated", Some(0.15), lattice, FLOOR);
    assert_eq!(code, 0, "a 10 % overlap is within a tolerance of 15 %\n{stderr}");
}

#[test]
fn bonded_spheres_may_overlap() {
    // A free cable of spheres 1.5 radii apart: its neighbours overlap by
    // design and are bonded.
    let cable = r#"(name: "cable", material: "rock", layout: Cable(points: [(0, 0, 0.5), (1, 0, 0.5)], radius: 0.02, spacing: 0.03, bond: "wire"))"#;
    let (code, stderr) = scene("check", "cable", None, cable, FLOOR);
    assert_eq!(code, 0, "{stderr}");
    // The same spheres unbonded (a list) are refused.
    let spheres: Vec<(f64, f64, f64, f64)> = (0..3).map(|k| (0.03 * k as f64, 0.0, 0.5, 0.02)).collect();
    let (code, stderr) = scene("check", "unbonded", None, &listed(&spheres), FLOOR);
    refused(code, &stderr, &["overlapping by 1.000e-2 m, 50 % of the smaller radius"]);
}

#[test]
fn a_batch_appearing_on_a_particle_stops_the_run_naming_its_generator() {
    // A sphere rests on the floor; 0.05 s later a second generator puts one half into it.
    let first = listed(&[(0.0, 0.0, 0.1, 0.1)]);
    let second = r#"(name: "late", material: "rock", start_time: 0.05, layout: List([(position: (0.0, 0.0, 0.2), radius: 0.1)]))"#;
    let (code, stderr) = scene("run", "late", None, &format!("{first}, {second}"), FLOOR);
    assert_eq!(code, 3, "{stderr}");
    assert!(
        stderr.contains("initial-states/late.ron:5:") && stderr.contains("the batch due at t = 0.05 s would create particle 1 at [0.0, 0.0, 0.2] overlapping particle 0"),
        "{stderr}"
    );
    assert!(stderr.contains("% of the smaller radius)"), "{stderr}");
}

//! Walls that hold (issue 10, §1): a Rectangle or Mesh wall has a side. A soft sphere pushed
//! past the face is pushed back out along the face normal, never expelled through the back
//! (as a two-sided wall did once the centre crossed its mid-plane); a contact deeper than
//! `solver.max_wall_penetration` stops the run naming particle, wall, step, time and cause;
//! a sphere reaching a face from behind stops the run; bad STL files are located errors.

mod common;
use common::*;
use flexdem::sim::RunError;
use std::path::Path;

/// The floor z = 0 facing +z, as each wall shape.
const RECTANGLE: &str = "Rectangle(origin: (-0.5, -0.5, 0), u: (1, 0, 0), v: (0, 1, 0))";
const MESH: &str = "Mesh(vertices: [(-0.5, -0.5, 0), (0.5, -0.5, 0), (0.5, 0.5, 0), (-0.5, 0.5, 0)], triangles: [(0, 1, 2), (0, 2, 3)])";
const PLANE: &str = "Plane(point: (0, 0, 0), normal: (0, 0, 1))";

/// A soft sphere (R = 0.01 m, ρ = 2500, E = 1e5 Pa, e = 1, no gravity) dropped on `floor`
/// at `speed` from just above (0.1, 0.05), on a face of [`MESH`]; `solver_extra` is appended
/// to the solver section.
fn soft_drop(floor: &str, speed: f64, solver_extra: &str) -> flexdem::Simulation {
    soft_drop_at(floor, (0.1, 0.05), speed, solver_extra)
}

/// [`soft_drop`] above (x, y).
fn soft_drop_at(floor: &str, (x, y): (f64, f64), speed: f64, solver_extra: &str) -> flexdem::Simulation {
    sim(&format!(
        "(name: \"soft\", solver: (dt: Fixed(1e-5), duration: 0.2{solver_extra}),
          materials: [(name: \"soft\", density: 2500, youngs_modulus: 1e5, poisson: 0.25)],
          interactions: [(between: (\"soft\", \"soft\"), friction: 0.0, restitution: 1.0)],
          generators: [(material: \"soft\", layout: List([(position: ({x}, {y}, 0.0101), radius: 0.01, velocity: (0, 0, -{speed}))]))],
          walls: [(name: \"floor\", material: \"soft\", shape: {floor})])"
    ))
}

/// E* of two like materials, E / (2 (1 − ν²)), and the sphere's mass.
const E_STAR: f64 = 1e5 / (2.0 * (1.0 - 0.0625));
const MASS: f64 = 2500.0 * 4.0 / 3.0 * std::f64::consts::PI * 1e-6;

/// Steps until the sphere leaves the floor (or `max` steps); the lowest centre height and
/// the final velocity, or the error that stopped the run.
fn bounce(mut sim: flexdem::Simulation, max: u64) -> Result<(f64, glam::DVec3), RunError> {
    let mut lowest = f64::INFINITY;
    for _ in 0..max {
        sim.step()?;
        let p = sim.particles()[0];
        lowest = lowest.min(p.position.z);
        if p.position.z > 0.0102 && p.velocity.z > 0.0 {
            return Ok((lowest, p.velocity));
        }
    }
    panic!("the sphere did not leave the floor in {max} steps (lowest {lowest})");
}

#[test]
fn soft_spheres_hold_or_stop_the_run_naming_the_cause() {
    for (name, floor) in [("rectangle", RECTANGLE), ("mesh", MESH)] {
        // 0.1 m/s: Hertz's overlap is 0.08 R, the wall holds and the sphere bounces back.
        let (delta, _, _) = hertz_impact(E_STAR, 0.01, MASS, 0.1);
        let (lowest, v) = bounce(soft_drop(floor, 0.1, ""), 100_000).unwrap_or_else(|e| panic!("{name} at 0.1 m/s: {e}"));
        println!("{name} 0.1 m/s: lowest centre {lowest:.6e} m (Hertz {:.6e}), leaves at {:.6} m/s", 0.01 - delta, v.z);
        assert!(rel(0.01 - lowest, delta) < 1e-2, "{name}: overlap {} vs Hertz {delta}", 0.01 - lowest);
        assert!(v.z > 0.0 && v.z <= 0.1 * (1.0 + 1e-3), "{name}: rebound {v:?} beyond the impact speed");
        // 1, 5, 20 m/s: 0.51, 1.9 and 5.6 R of Hertz overlap: the run stops before any of it.
        for speed in [1.0, 5.0, 20.0] {
            let mut sim = soft_drop(floor, speed, "");
            let mut error = None;
            for _ in 0..100_000 {
                if let Err(e) = sim.step() {
                    error = Some(e);
                    break;
                }
                assert!(sim.particles()[0].position.z > 0.0, "{name} at {speed} m/s: the centre went below the face");
            }
            let e = error.unwrap_or_else(|| panic!("{name} at {speed} m/s: the run did not stop"));
            let message = e.to_string();
            println!("{name} {speed} m/s: {message}");
            assert!(matches!(e, RunError::WallPenetration(_)), "{message}");
            assert!(message.starts_with("particle 0 is 0.3") && message.contains("deep in wall \"floor\" at step "), "{message}");
            assert!(message.contains("Likely cause: too soft for the speed") && message.contains("it needs E* ≥ "), "{message}");
            assert!(sim.particles()[0].position.z > 0.0);
        }
    }
}

#[test]
fn past_the_face_a_sphere_is_pushed_back_as_by_a_plane() {
    // With the stop raised, 3 m/s sinks the centre 0.22 R behind the face (Hertz: 1.22 R of
    // overlap). A two-sided wall flipped its normal there and shot the sphere out below;
    // a one-sided one continues the same contact law, so the impact is the plane's.
    let (delta, _, _) = hertz_impact(E_STAR, 0.01, MASS, 3.0);
    assert!(delta > 0.01, "the test must take the centre past the face");
    let run = |floor: &str, at| bounce(soft_drop_at(floor, at, 3.0, ", max_wall_penetration: 10"), 100_000).unwrap_or_else(|e| panic!("{e}"));
    let (plane_lowest, plane_v) = run(PLANE, (0.1, 0.05));
    assert!(rel(0.01 - plane_lowest, delta) < 1e-2, "plane: overlap {} vs Hertz {delta}", 0.01 - plane_lowest);
    // On a mesh face, on the seam of two faces (an interior edge: its pseudo-normal says
    // which side is behind) and on the vertex shared by six (an angle-weighted one).
    let cases = [
        ("rectangle", RECTANGLE, (0.1, 0.05)),
        ("mesh face", MESH, (0.1, 0.05)),
        ("mesh seam", MESH, (0.1, 0.1)),
        ("STL vertex of 6 triangles", "Stl(file: \"assets/meshes/hexagon_fan.stl\")", (0.0, 0.0)),
    ];
    for (name, floor, at) in cases {
        let (lowest, v) = run(floor, at);
        println!("{name}: lowest centre {lowest:.6e} m (plane {plane_lowest:.6e}), leaves at {v:?} (plane {plane_v:?})");
        assert!(lowest < 0.0, "{name}: the centre went behind the face");
        assert!((lowest - plane_lowest).abs() < 1e-9 * 0.01, "{name}: lowest centre differs from the plane's");
        assert!(v.z > 0.0 && v.z <= 3.0 * (1.0 + 1e-3) && rel(v.z, plane_v.z) < 1e-6, "{name}: rebound {v:?}");
    }
}

#[test]
fn a_big_sphere_on_tiny_grains_over_a_mesh_stops_naming_the_radius_ratio() {
    // A 0.2 m sphere (82 kg) settles on 25 grains of 0.2 mm over a mesh floor: a grain would
    // need 200 of its radii of overlap to carry the sphere's weight. Before, the grains went
    // through the floor's mid-plane and were shot out below it.
    let g = 2e-4;
    let mut sim = sim(&format!(
        "(name: \"bed\", solver: (dt: RayleighFraction(0.2), duration: 0.1, gravity: (0, 0, -9.81)),
          materials: [(name: \"rock\", density: 2500, youngs_modulus: 1e7, poisson: 0.25)],
          interactions: [(between: (\"rock\", \"rock\"), friction: 0.5, restitution: 0.5)],
          generators: [
            (name: \"grains\", material: \"rock\", layout: Lattice(radius: {g}, origin: ({o}, {o}, {g}), spacing: ({s}, {s}, 1), count: (5, 5, 1))),
            (name: \"boulder\", material: \"rock\", layout: List([(position: (0, 0, {z}), radius: 0.2)])),
          ],
          walls: [(name: \"floor\", material: \"rock\", shape: {MESH})])",
        o = -4.04 * g,
        s = 2.02 * g,
        z = 2.0 * g + 0.2 + 1e-6,
    ));
    let mut error = None;
    for _ in 0..200_000 {
        if let Err(e) = sim.step() {
            error = Some(e);
            break;
        }
    }
    let message = error.expect("the run stops").to_string();
    println!("{message}");
    assert!(message.contains("deep in wall \"floor\"") && message.contains("Likely cause: it is pressed into the wall"), "{message}");
    assert!(message.contains("The largest particle of the scene is 1000 × its radius"), "{message}");
    // Nothing crossed: every grain is still above the floor.
    assert!(sim.particles().iter().all(|p| p.position.z > 0.0));
}

#[test]
fn from_behind_a_face_stops_the_run_while_the_rim_is_two_sided() {
    // A stiff sphere rising at 1 m/s under the floor rectangle (facing +z): its centre is
    // behind the face as soon as it touches. It arrived there, it did not sink in: the run
    // stops, saying so (a two-sided wall bounced it back down).
    let rising = |x: f64| {
        sim(&format!(
            "(name: \"behind\", solver: (dt: RayleighFraction(0.02), duration: 0.05),
              materials: [(name: \"m\", density: 2500, youngs_modulus: 1e9, poisson: 0.25)],
              interactions: [(between: (\"m\", \"m\"), friction: 0.0, restitution: 1.0)],
              generators: [(material: \"m\", layout: List([(position: ({x}, 0, -0.0101), radius: 0.01, velocity: (0, 0, 1))]))],
              walls: [(name: \"floor\", material: \"m\", shape: Rectangle(origin: (0, -0.5, 0), u: (1, 0, 0), v: (0, 1, 0)))])"
        ))
    };
    let mut sim = rising(0.5);
    let steps = sim.total_steps;
    let e = sim.run_steps(steps, |_| {}).expect_err("the run stops");
    let message = e.to_string();
    println!("{message}");
    assert!(message.contains("its centre behind the wall's face") && message.contains("it arrived deep. Either it came from behind the wall"), "{message}");
    // Beside the rectangle (0.8 R off its edge x = 0) the sphere rounds the rim from below:
    // a two-sided edge contact, 0.2 R deep at most, deflecting it without gaining speed.
    let mut sim = rising(-0.008);
    sim.run_steps(steps, |_| {}).unwrap_or_else(|e| panic!("{e}"));
    let p = sim.particles()[0];
    println!("past the rim: {:?} at {:?}", p.velocity, p.position);
    assert!(p.velocity.x < 0.0, "the edge pushed it away from the rectangle");
    assert!(p.velocity.length() <= 1.0 + 1e-3, "elastic: no speed gained");
}

/// Runs the binary, returning (exit code, stdout, stderr).
fn flexdem_out(args: &[&str]) -> (i32, String, String) {
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_flexdem")).args(args).output().expect("runs the binary");
    let (stdout, stderr) = (String::from_utf8_lossy(&out.stdout).to_string(), String::from_utf8_lossy(&out.stderr).to_string());
    assert!(!stderr.contains("panicked"), "{args:?} panicked:\n{stderr}");
    (out.status.code().unwrap_or(-1), stdout, stderr)
}

#[test]
fn check_tells_each_walls_side_and_the_summary_the_deepest_contact() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/xiao2019_rigid.ron");
    let (code, stdout, stderr) = flexdem_out(&["check", &path.display().to_string()]);
    assert_eq!(code, 0, "{stderr}");
    // The barrier is wound facing downstream; `side: Flip` turns it to the debris (−x).
    assert!(stdout.contains("wall               mesh of 2 triangles (62.5000 m²), particles on the side of its normals: area-weighted mean (-1.0000, 0.0000, 0.0000)"), "{stdout}");
    assert!(stdout.contains("channel            mesh of 10 triangles"), "{stdout}");

    let dir = std::env::temp_dir().join("flexdem-sided-walls");
    std::fs::create_dir_all(&dir).unwrap();
    let scene = dir.join("soft.ron");
    std::fs::write(
        &scene,
        format!(
            "(name: \"soft\", solver: (dt: Fixed(1e-5), duration: 0.05),
              materials: [(name: \"soft\", density: 2500, youngs_modulus: 1e5, poisson: 0.25)],
              interactions: [(between: (\"soft\", \"soft\"), friction: 0.0, restitution: 1.0)],
              generators: [(material: \"soft\", layout: List([(position: (0.1, 0.05, 0.0101), radius: 0.01, velocity: (0, 0, -0.1))]))],
              walls: [(name: \"floor\", material: \"soft\", shape: {MESH})])"
        ),
    )
    .unwrap();
    let out = dir.join("run");
    let (code, stdout, stderr) = flexdem_out(&["run", &scene.display().to_string(), "--out", &out.display().to_string()]);
    assert_eq!(code, 0, "{stderr}");
    // Hertz at 0.1 m/s: δ = 0.0812 R; over 0.1 R never, so no deep contact-steps.
    assert!(stdout.contains("wall penetration: deepest 0.08") && stdout.contains("wall \"floor\"") && stdout.contains("0 contact-steps deeper than 0.1 (stop at 0.3)"), "{stdout}");
    // The 1 m/s impact stops with exit 3.
    std::fs::write(&scene, std::fs::read_to_string(&scene).unwrap().replace("-0.1))", "-1))")).unwrap();
    let (code, _, stderr) = flexdem_out(&["run", &scene.display().to_string(), "--out", &out.display().to_string()]);
    assert_eq!(code, 3, "{stderr}");
    assert!(stderr.contains("error: particle 0 is 0.3") && stderr.contains("deep in wall \"floor\""), "{stderr}");
}

#[test]
fn bad_stl_files_are_located_errors_naming_the_facet() {
    let cases = [
        ("stl_four_vertex_facet", "facet 2: expected [\"endloop\"], got [\"vertex\", \"0.5\", \"0.5\", \"0\"]"),
        ("stl_nan_vertex", "facet 2: expected finite f32, got NaN"),
        ("stl_zero_area", "all 2 triangles of the STL file have zero area"),
        ("stl_normal_against_winding", "facet 3: its stored normal [0.0, 0.0, 1.0] points against the normal of its winding [0.0, 0.0, -1.0]"),
    ];
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/bad_scenarios");
    for (name, message) in cases {
        let path = dir.join(format!("{name}.ron")).display().to_string();
        let (code, stderr) = flexdem(&["check", &path]);
        assert_eq!(code, 2, "{name}: {stderr}");
        // At the `file` field's value, with the STL's path.
        let at = format!("{path}:6:64: error: {}: ", dir.join(format!("{name}.stl")).display());
        assert!(stderr.starts_with(&at) && stderr.contains(message), "{name}: expected {at}{message}\n{stderr}");
    }
    let path = dir.join("winding_conflict.ron").display().to_string();
    let (code, stderr) = flexdem(&["check", &path]);
    assert_eq!(code, 2, "{stderr}");
    assert!(stderr.starts_with(&format!("{path}:9:20: error: triangles 1 and 2 share an edge but run along it the same way")), "{stderr}");
}

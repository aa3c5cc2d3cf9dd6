//! Wall contacts: every wall shape gives the same Hertz impact as an infinite plane, a
//! sphere on a shared mesh edge or vertex is counted once, and a moving wall transfers
//! momentum as an infinitely heavy body (elastic: the sphere leaves at twice its speed).

mod common;
use common::*;

/// A sphere of R = 0.01 m falling at 1 m/s onto a wall (e = 1, no gravity), its centre above (x, y).
fn drop_on(shape: &str, x: f64, y: f64) -> Impact {
    let sim = sim(&format!(
        "(name: \"drop\", solver: (dt: RayleighFraction(0.02), duration: 0.1),
          materials: [(name: \"m\", density: 2500, youngs_modulus: 1e9, poisson: 0.25),
                      (name: \"w\", density: 2500, youngs_modulus: 1e9, poisson: 0.25)],
          interactions: [(between: (\"m\", \"w\"), friction: 0.3, restitution: 1.0)],
          generators: [(material: \"m\", layout: List([(position: ({x}, {y}, 0.0101), radius: 0.01, velocity: (0, 0, -1))]))],
          walls: [(material: \"w\", shape: {shape})])"
    ));
    impact(sim, true, 0.05)
}

#[test]
fn every_shape_matches_the_plane_and_shared_features_count_once() {
    let plane = drop_on("Plane(point: (0, 0, 0), normal: (0, 0, 1))", 0.0, 0.0);
    // Hertz closed form for the plane first: E* = E / (2 (1 − ν²)) for equal materials.
    let m = 2500.0 * 4.0 / 3.0 * std::f64::consts::PI * 1e-6;
    let (d, f, t) = hertz_impact(1e9 / (2.0 * (1.0 - 0.0625)), 0.01, m, 1.0);
    assert!(rel(plane.peak_force, f) < 5e-3 && rel(plane.max_overlap, d) < 5e-3 && rel(plane.duration, t) < 1e-2);

    let square = "Mesh(vertices: [(-0.05, -0.05, 0), (0.05, -0.05, 0), (0.05, 0.05, 0), (-0.05, 0.05, 0)], triangles: [(0, 1, 2), (0, 2, 3)])";
    let cases = [
        ("rectangle", drop_on("Rectangle(origin: (-0.05, -0.05, 0), u: (0.1, 0, 0), v: (0, 0.1, 0))", 0.0, 0.0)),
        ("mesh face", drop_on(square, 0.02, -0.01)),
        ("mesh shared edge", drop_on(square, 0.01, 0.01)),
        ("mesh near the shared edge", drop_on(square, 0.013, 0.01)),
        ("STL shared vertex of 6 triangles", drop_on("Stl(file: \"assets/meshes/hexagon_fan.stl\")", 0.0, 0.0)),
    ];
    for (name, c) in cases {
        println!("{name}: peak {:.6e} N (plane {:.6e}), overlap {:.6e}, duration {:.4e}", c.peak_force, plane.peak_force, c.max_overlap, c.duration);
        assert!(rel(c.peak_force, plane.peak_force) < 1e-9, "{name}: peak force differs from the plane's");
        assert!(rel(c.max_overlap, plane.max_overlap) < 1e-9, "{name}: overlap differs");
        assert_eq!(c.duration, plane.duration, "{name}: duration differs");
        assert!(rel(c.v_after.z, 1.0) < 1e-3, "{name}: elastic rebound");
    }
}

#[test]
fn moving_wall_bats_a_resting_sphere_at_twice_its_speed() {
    let mut sim = sim(
        "(name: \"bat\", solver: (dt: RayleighFraction(0.02), duration: 0.03),
          materials: [(name: \"m\", density: 2500, youngs_modulus: 1e9, poisson: 0.25)],
          interactions: [(between: (\"m\", \"m\"), friction: 0.0, restitution: 1.0)],
          generators: [(material: \"m\", layout: List([(position: (0, 0, 0.02), radius: 0.01)]))],
          walls: [(material: \"m\", velocity: (0, 0, 1.5), shape: Plane(point: (0, 0, 0), normal: (0, 0, 1)))])",
    );
    let steps = sim.total_steps;
    sim.run_steps(steps, |_| {}).unwrap();
    let v = sim.particles()[0].velocity;
    println!("sphere leaves at {v:?}");
    assert!(rel(v.z, 3.0) < 1e-3, "v = {v:?}");
}

#[test]
fn lone_sphere_with_rolling_friction_finds_a_wall_it_starts_far_from() {
    // One particle: no neighbour list. The wall candidates must still follow its fall.
    let mut sim = sim(
        "(name: \"drop\", solver: (dt: RayleighFraction(0.2), duration: 0.5, gravity: (0, 0, -9.81)),
          materials: [(name: \"m\", density: 2500, youngs_modulus: 1e8, poisson: 0.25)],
          interactions: [(between: (\"m\", \"m\"), friction: 0.5, rolling_friction: 0.1, restitution: 0.5)],
          generators: [(material: \"m\", layout: List([(position: (0, 0, 0.5), radius: 0.01)]))],
          walls: [(material: \"m\", shape: Plane(point: (0, 0, 0), normal: (0, 0, 1)))])",
    );
    let mut lowest = f64::INFINITY;
    for _ in 0..sim.total_steps {
        sim.step().unwrap();
        lowest = lowest.min(sim.particles()[0].position.z);
    }
    // It lands (the centre comes within its radius of the plane) and never goes through.
    assert!(lowest > 0.009 && lowest < 0.01, "lowest centre height {lowest}");
}

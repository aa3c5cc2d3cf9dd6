//! The energy ledger closes: kinetic + potential + elastic + losses − input stays at its
//! first value within 1 % of the energy in play, on a scene that bounces, collides, slides
//! and rolls (every loss mechanism active), on a swinging bonded net, and across a batch
//! of particles spawned mid-run (their energy at entry is an input). Oblique frictional
//! impacts do not close yet (an ignored test says why).

mod common;
use flexdem::diagnostics::SeriesTable;

fn run(ron: &str) -> flexdem::Simulation {
    let mut scene = common::scene(ron);
    scene.out_dir = std::env::temp_dir().join("flexdem-ledger");
    let mut sim = flexdem::Simulation::new(&scene).unwrap();
    let steps = sim.total_steps;
    sim.run_steps(steps, |_| {}).unwrap();
    sim
}

/// (largest |relative closure error|, final value of each named column).
fn closure(sim: &flexdem::Simulation, names: &[&str]) -> (f64, Vec<f64>) {
    let table = sim.world.resource::<SeriesTable>();
    let rel = table.column("energy_closure_relative").unwrap();
    let worst = table.rows.iter().map(|r| r[rel].abs()).fold(0.0, f64::max);
    let last = table.rows.last().unwrap();
    (worst, names.iter().map(|n| last[table.column(n).unwrap_or_else(|| panic!("{n}"))]).collect())
}

/// Bouncing (vertical drops, e = 0.5), a head-on collision, sliding and rolling on a rough
/// floor (μ = 0.3, μ_r = 0.05): dashpots, friction and rolling friction all act.
const BOUNCING: &str = "(position: (0, 0, 0.3), radius: 0.05),
         (position: (0.5, 0, 0.2), radius: 0.04),
         (position: (0, 0.4, 0.05), radius: 0.05, velocity: (2, 0, 0)),
         (position: (0, 0.8, 0.05), radius: 0.05, velocity: (1, 0, 0), angular_velocity: (0, 0, 30)),
         (position: (0.4, -0.4, 0.06), radius: 0.05, velocity: (2, 0, 0)),
         (position: (0.8, -0.4, 0.06), radius: 0.05, velocity: (-2, 0, 0))";

#[test]
fn ledger_closes_with_dashpots_at_the_half_step_velocity() {
    // solver.dashpot_velocity: HalfStep (the default is Predicted): the losses are
    // accounted with the velocity the dashpots used, so the ledger closes either way.
    let sim = run(&scene(BOUNCING).replace("gravity: (0, 0, -9.81)", "gravity: (0, 0, -9.81), dashpot_velocity: HalfStep"));
    let (worst, last) = closure(&sim, &["energy_damping_J"]);
    println!("worst closure {worst:.2e}; damping {:.4} J", last[0]);
    assert!(last[0] > 0.0 && worst < 0.01, "the ledger does not close: {worst:.3e}");
}

#[test]
fn ledger_closes_on_bouncing_colliding_sliding_spheres() {
    let sim = run(&scene(BOUNCING));
    let (worst, last) = closure(&sim, &["energy_damping_J", "energy_friction_J", "energy_rolling_J", "energy_kinetic_J"]);
    println!("worst closure {worst:.2e}; losses damping {:.4} J friction {:.4} J rolling {:.4} J, kinetic left {:.4} J", last[0], last[1], last[2], last[3]);
    assert!(last[0] > 0.0 && last[1] > 0.0 && last[2] > 0.0, "every loss mechanism is exercised");
    assert!(worst < 0.01, "the ledger does not close: {worst:.3e}");
}

/// The same scene with elastic-plastic rolling springs, and a pyramid of four spheres whose
/// base rolls apart under the top one (springs between particles, loaded and slipping): the
/// energy the springs hold is elastic, what they lose at their limit is `rolling`.
#[test]
fn ledger_closes_with_elastic_plastic_rolling_springs() {
    let pyramid = ",
         (position: (1.0, 1.0, 0.05), radius: 0.05),
         (position: (1.1, 1.0, 0.05), radius: 0.05),
         (position: (1.05, 1.0866, 0.05), radius: 0.05),
         (position: (1.05, 1.0289, 0.1317), radius: 0.05)";
    let ron = scene(&format!("{BOUNCING}{pyramid}")).replace("gravity: (0, 0, -9.81)", "gravity: (0, 0, -9.81), rolling_model: ElasticPlastic");
    let sim = run(&ron);
    let (worst, last) = closure(&sim, &["energy_rolling_J", "energy_contact_elastic_J"]);
    println!("worst closure {worst:.2e}; rolling loss {:.4e} J, contact elastic at the end {:.4e} J", last[0], last[1]);
    assert!(last[0] > 0.0, "the rolling springs slip");
    assert!(worst < 0.01, "the ledger does not close: {worst:.3e}");
}

/// A sphere thrown obliquely at the floor (2 m/s along, 2.2 m/s into it) bounces with
/// friction acting during the impacts, the normal force and with it the tangential
/// stiffness S_t = 8 G* √(R* δ) changing under a stored tangential spring.
#[test]
#[ignore = "known gap: friction during oblique impacts does not close (error ≈ +20 % of the friction loss, 3 % of the energy in play); the total-form Mindlin spring (F_t = S_t(δ) δ_t, as EDEM) gains and loses energy without work when S_t changes, and the ledger has no term for it yet"]
fn ledger_closes_on_oblique_frictional_bounces() {
    let sim = run(&scene("(position: (0, 0, 0.3), radius: 0.05, velocity: (2, 0, 0))"));
    let (worst, _) = closure(&sim, &[]);
    assert!(worst < 0.01, "the ledger does not close: {worst:.3e}");
}

/// A scene of rock spheres on a rough floor, with the ledger sampled every 5 ms.
fn scene(spheres: &str) -> String {
    format!(
        "(name: \"ledger\", solver: (dt: RayleighFraction(0.05), duration: 1.0, gravity: (0, 0, -9.81)),
          materials: [(name: \"rock\", density: 2500, shear_modulus: 1e8, poisson: 0.25)],
          interactions: [(between: (\"rock\", \"rock\"), friction: 0.3, rolling_friction: 0.05, restitution: 0.5)],
          generators: [(name: \"balls\", material: \"rock\", layout: List([{spheres}]))],
          walls: [(name: \"floor\", material: \"rock\", shape: Plane(point: (0, 0, 0), normal: (0, 0, 1)))],
          outputs: [Csv(file: \"l.csv\", interval: 0.005, series: [Energy])])"
    )
}

#[test]
fn ledger_closes_on_a_swinging_bonded_net() {
    let sim = run(
        "(name: \"net\", solver: (dt: Fixed(1e-6), duration: 0.05, gravity: (0, 0, -9.81)),
          materials: [(name: \"mesh\", density: 5000, shear_modulus: 3e10, poisson: 0.15)],
          interactions: [(between: (\"mesh\", \"mesh\"), friction: 0.5, rolling_friction: 0.1, restitution: 0.1)],
          bond_types: [(name: \"mesh\", s_n: 5e9, s_t: 4e9)],
          generators: [(name: \"net\", material: \"mesh\", layout: Net(origin: (0, 0, 0), u: (1, 0, 0), v: (0, 1, 0),
                        extent: (0.3, 0.3), opening: 0.06, radius: 0.01, bond: \"mesh\", rim: Fixed))],
          outputs: [Csv(file: \"n.csv\", interval: 0.0005, series: [Energy])])",
    );
    let (worst, last) = closure(&sim, &["energy_bond_elastic_J", "energy_kinetic_J", "energy_potential_J"]);
    println!("worst closure {worst:.2e}; bond elastic {:.4e} J, kinetic {:.4e} J, potential {:.4e} J", last[0], last[1], last[2]);
    assert!(last[0] > 0.0, "the net stretches");
    assert!(worst < 0.01, "the ledger does not close: {worst:.3e}");
}

/// Two spheres bounce from t = 0; at t = 0.05 s a second generator drops four more, thrown
/// down at 3 m/s from 0.3 m. Their entry brings ½ m v² + m g z each into the scene (exact
/// in free flight: velocity Verlet keeps kinetic plus potential energy there), which the
/// ledger counts as entered; it closes within 1 % across the entry and the impacts that
/// follow. Before, the closure jumped by the batch's energy (to 1.6 times the energy in play).
#[test]
fn ledger_closes_across_a_batch_spawned_mid_run() {
    let sim = run(
        "(name: \"batch\", solver: (dt: RayleighFraction(0.05), duration: 0.3, gravity: (0, 0, -9.81)),
          materials: [(name: \"rock\", density: 2500, shear_modulus: 1e8, poisson: 0.25)],
          interactions: [(between: (\"rock\", \"rock\"), friction: 0.3, restitution: 0.5)],
          generators: [
            (name: \"first\", material: \"rock\", layout: List([(position: (0, 0, 0.3), radius: 0.05), (position: (0.5, 0, 0.2), radius: 0.05)])),
            (name: \"batch\", material: \"rock\", start_time: 0.05, velocity: (0, 0, -3),
             layout: Lattice(radius: 0.05, origin: (1, 0, 0.3), spacing: (0.2, 0.2, 0.2), count: (2, 2, 1))),
          ],
          walls: [(name: \"floor\", material: \"rock\", shape: Plane(point: (0, 0, 0), normal: (0, 0, 1)))],
          outputs: [Csv(file: \"b.csv\", interval: 0.005, series: [Energy])])",
    );
    let (worst, _) = closure(&sim, &[]);
    println!("worst closure {worst:.2e}");
    assert!(worst < 0.01, "the ledger does not close: {worst:.3e}");
    let (_, last) = closure(&sim, &["energy_entered_J", "energy_damping_J"]);
    let m = 2500.0 * 4.0 / 3.0 * std::f64::consts::PI * 0.05f64.powi(3);
    let entered = 4.0 * (0.5 * m * 9.0 + m * 9.81 * 0.3);
    println!("entered {:.6} J (expected {entered:.6} J), damping {:.4} J", last[0], last[1]);
    assert!((last[0] / entered - 1.0).abs() < 1e-9, "entered {} J, expected {entered} J", last[0]);
    assert!(last[1] > 0.1 * entered, "the batch hits the floor and loses energy");
}

//! A cable pulled through a brake ring at constant speed (the ring's test rig): the cable's
//! end sphere hangs on a ring anchored at a fixed point, a driven sphere bonded to the
//! other end pulls at 0.01 m/s. Quasi-statically the cable carries the ring's force: on
//! the slip plateau it must follow the law F = f_y + k_h u_p; the energy the ring reports
//! as dissipated must be ∫F du_p of its own force–slip record; after the stroke the ring
//! locks; and the energy ledger, with the ring's two registered terms, still closes.
//!
//! The bonds do not damp: the start of the pull rings the cable at ±2 % of its tension
//! (m v ω of a sphere on its bond). Light global damping, c = 20 1/s, whose own force
//! c m v ≈ 0.04 N is 4e-5 of the plateau, lets that ringing die within 0.2 s.

mod common;
use flexdem::diagnostics::SeriesTable;

const F_Y: f64 = 1000.0; // activation force, N
const K_H: f64 = 1.0e4; // hardening, N/m
const STROKE: f64 = 0.03; // m

fn rig() -> String {
    rig_with("")
}

/// The rig; `extra` adds fields to the ring (e.g. a breaking force).
fn rig_with(extra: &str) -> String {
    format!(
        "Scenario(
          name: \"brake_ring_rig\",
          solver: (dt: RayleighFraction(0.2), duration: 4.5, gravity: (0, 0, 0), damping: 20),
          materials: [
            (name: \"cable\", density: 5500, shear_modulus: 1e9, poisson: 0.15),
            (name: \"puller\", density: 5500, shear_modulus: 1e9, poisson: 0.15),
          ],
          interactions: [
            (between: (\"cable\", \"cable\"), friction: 0.5, restitution: 0.5),
            (between: (\"cable\", \"puller\"), friction: 0.5, restitution: 0.5),
          ],
          bond_types: [(name: \"wire\", s_n: 1e10, s_t: 5e9)],
          auto_bonds: [(between: (\"cable\", \"puller\"), contact_radius: 0.0202, bond: \"wire\")],
          generators: [
            (name: \"cable\", material: \"cable\", layout: Cable(points: [(0, 0, 0), (0.08, 0, 0)], radius: 0.02, bond: \"wire\")),
            (name: \"puller\", material: \"puller\", motion: Driven, velocity: (0.01, 0, 0),
             layout: List([(position: (0.12, 0, 0), radius: 0.02)])),
          ],
          dissipators: [
            (name: \"ring\", cable: \"cable\", end: First, anchor: (-0.5, 0, 0),
             stiffness: 1e6, activation_force: {F_Y}, hardening: {K_H}, stroke: {STROKE}{extra}),
          ],
          outputs: [Csv(file: \"series.csv\", interval: 0.005, series: [Energy])],
        )"
    )
}

#[test]
fn cable_pulled_through_a_ring_follows_the_law_dissipates_its_integral_and_closes_the_ledger() {
    let mut scene = common::scene(&rig());
    scene.out_dir = std::env::temp_dir().join("flexdem-brake-ring");
    let mut sim = flexdem::Simulation::new(&scene).unwrap();
    let steps = sim.total_steps;
    sim.run_steps(steps, |_| {}).unwrap();
    let table = sim.world.resource::<SeriesTable>();
    let col = |name: &str| table.column(name).unwrap_or_else(|| panic!("no column {name}"));
    let (force, slip, dissipated, cable) = (col("ring_force_N"), col("ring_slip_m"), col("ring_dissipated_J"), col("max_bond_tension_N"));
    let rows = &table.rows;

    // The slip plateau: rows where the ring slipped since the previous sample, before lock.
    let mut plateau = 0;
    let mut worst: f64 = 0.0;
    for w in rows.windows(2) {
        let (before, now) = (&w[0], &w[1]);
        if now[slip] > before[slip] && now[slip] < STROKE {
            plateau += 1;
            let law = F_Y + K_H * now[slip];
            worst = worst.max((now[force] - law).abs() / law).max((now[cable] - law).abs() / law);
        }
    }
    println!("{plateau} plateau samples; worst deviation of ring and cable force from F_y + k_h u_p: {:.3} %", 100.0 * worst);
    assert!(plateau > 100, "the ring slipped over {plateau} samples only");
    assert!(worst < 0.01, "the force on the plateau leaves the law by {:.2} %", 100.0 * worst);

    // Dissipated energy against the trapezoid ∫F du_p of the recorded force and slip.
    let integral: f64 = rows.windows(2).map(|w| 0.5 * (w[0][force] + w[1][force]) * (w[1][slip] - w[0][slip])).sum();
    let last = rows.last().unwrap();
    let closed_form = F_Y * STROKE + 0.5 * K_H * STROKE * STROKE;
    println!(
        "slip {:.5} m (stroke {STROKE}); dissipated {:.4} J, ∫F du_p of the record {integral:.4} J, f_y u_p + k_h u_p²/2 = {closed_form:.4} J",
        last[slip], last[dissipated]
    );
    assert_eq!(last[slip], STROKE, "the ring locks at its stroke");
    assert!((last[dissipated] - integral).abs() < 0.005 * integral, "dissipated {} J against ∫F du_p {integral} J", last[dissipated]);
    assert!((last[dissipated] - closed_form).abs() < 1e-9 * closed_form);
    // Locked: elastic again, the tension rises with the pull (k_e 1e6 N/m, 0.01 m/s).
    assert!(last[force] > 2.0 * (F_Y + K_H * STROKE), "after lock-up the ring is elastic: {} N", last[force]);

    // The ledger closes with the ring's terms (elastic held, slip lost) against the drive's work.
    let rel = col("energy_closure_relative");
    let worst_closure = rows.iter().map(|r| r[rel].abs()).fold(0.0, f64::max);
    let (slip_energy, input) = (last[col("energy_brake_slip_J")], last[col("energy_input_J")]);
    println!("ledger: worst closure {:.3e}, brake slip {slip_energy:.3} J, input {input:.3} J", worst_closure);
    assert_eq!(slip_energy, last[dissipated]);
    assert!(worst_closure < 0.01, "the ledger does not close: {worst_closure:.3e}");
}

/// The ring, locked, ruptures at 3 kN: the ½ f²/k_e = 4.5 J its spring held leaves with it
/// (neither kinetic nor dissipated by slip), booked as `brake_rupture`, so the ledger still
/// closes. Before, that energy vanished from the held terms unbooked: the closure jumped.
#[test]
fn a_ring_that_ruptures_books_the_energy_it_held_and_the_ledger_still_closes() {
    let mut scene = common::scene(&rig_with(", break_force: 3000"));
    scene.out_dir = common::fresh_dir("brake-ring-rupture");
    let mut sim = flexdem::Simulation::new(&scene).unwrap();
    let steps = sim.total_steps;
    sim.run_steps(steps, |_| {}).unwrap();
    let table = sim.world.resource::<SeriesTable>();
    let col = |name: &str| table.column(name).unwrap_or_else(|| panic!("no column {name}"));
    let rows = &table.rows;
    let last = rows.last().unwrap();
    assert_eq!(last[col("ring_force_N")], 0.0, "the ring has ruptured");
    let released = last[col("energy_brake_rupture_J")];
    // The last intact step held ½ f²/k_e with f just under 3 kN (one step of 0.01 m/s pull).
    assert!((released / 4.5 - 1.0).abs() < 0.01, "released {released} J, expected ≈ 4.5 J");
    let rel = col("energy_closure_relative");
    let worst_closure = rows.iter().map(|r| r[rel].abs()).fold(0.0, f64::max);
    println!("rupture released {released:.4} J; worst closure {worst_closure:.3e}");
    assert!(worst_closure < 0.01, "the ledger does not close: {worst_closure:.3e}");
}

#[test]
fn a_ring_on_an_unknown_cable_is_a_located_error() {
    let text = rig().replace("cable: \"cable\", end: First", "cable: \"Cab9\", end: First");
    let err = flexdem::Scene::from_str("rig.ron", &text, std::path::Path::new(".")).unwrap_err();
    let line = text.lines().position(|l| l.contains("Cab9")).unwrap() + 1;
    let col = text.lines().nth(line - 1).unwrap().find("\"Cab9\"").unwrap() + 1;
    println!("{err}");
    assert!(err.message.contains("\"Cab9\", which no generator makes"), "{err}");
    assert_eq!((err.line, err.col), (line, col), "{err}");
    assert!(err.hint.as_deref().is_some_and(|h| h.contains("\"cable\"")), "the hint names the generators: {err}");
}

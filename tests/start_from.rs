//! `start_from`: a scene whose state at t = 0 is the bodies of a checkpoint (a net that
//! settled once), with its own walls and debris, and a clock, accounts and series of its
//! own. The loaded bodies are exactly the checkpoint's; what would break the state is
//! refused at the field, with a located error.

mod common;
use common::*;
use flexdem::{Scene, Simulation};

/// The net of the restart test, hanging under gravity from its fixed rim, alone.
const SETTLE: &str = "Scenario(
    name: \"settle\",
    solver: (dt: RayleighFraction(0.2), duration: 0.05, gravity: (0, 0, -9.81)),
    materials: [
        (name: \"debris\", density: 2500, shear_modulus: 1e9, poisson: 0.2),
        (name: \"mesh\",   density: 5000, shear_modulus: 3e9, poisson: 0.15),
    ],
    interactions: [
        (between: (\"debris\", \"mesh\"), friction: 0.5, restitution: 0.1),
        (between: (\"mesh\", \"mesh\"), friction: 0.5, restitution: 0.1),
        (between: (\"debris\", \"debris\"), friction: 0.5, restitution: 0.1),
    ],
    bond_types: [(name: \"mesh\", s_n: 5e8, s_t: 4e8)],
    generators: [
        (name: \"mesh\", material: \"mesh\",
         layout: Net(origin: (0, 0, 0.3), u: (1, 0, 0), v: (0, 1, 0), extent: (0.6, 0.6), opening: 0.12, radius: 0.01, bond: \"mesh\", rim: Fixed)),
    ],
    outputs: [Checkpoint(), Csv(file: \"series.csv\", interval: 0.01)],
)";

/// The impact scene: the settled net, debris above it, a floor.
fn impact(debris_z: f64, mesh_density: f64) -> String {
    SETTLE
        .replace("name: \"settle\"", "name: \"impact\"")
        .replace("density: 5000", &format!("density: {mesh_density}"))
        .replace(
            "    outputs: [Checkpoint(), Csv(file: \"series.csv\", interval: 0.01)],",
            &format!(
                "    walls: [(name: \"floor\", material: \"mesh\", shape: Plane(point: (0, 0, 0), normal: (0, 0, 1)))],
    outputs: [Csv(file: \"series.csv\", interval: 0.01, series: [Kinetic(group: \"debris\", impact: [\"mesh\"])])],
    start_from: \"settled/checkpoints/step_000005554.checkpoint\","
            ),
        )
        .replace(
            "rim: Fixed)),\n    ],",
            &format!("rim: Fixed)),\n        (name: \"debris\", material: \"debris\", velocity: (0, 0, -1), layout: Lattice(radius: 0.04, origin: (0.24, 0.24, {debris_z}), spacing: (0.12, 0.12, 0.1), count: (2, 2, 1))),\n    ],"),
        )
}

#[test]
fn a_scene_started_from_a_settled_net_holds_its_state_at_t0_and_runs_its_own_debris() {
    let dir = fresh_dir("start-from");
    let settle = dir.join("settle.ron");
    std::fs::write(&settle, SETTLE).unwrap();
    let (code, stderr) = flexdem(&["run", settle.to_str().unwrap(), "--out", dir.join("settled").to_str().unwrap()]);
    assert_eq!(code, 0, "{stderr}");
    let checkpoint = flexdem::checkpoint::Checkpoint::read(&dir.join("settled/checkpoints/step_000005554.checkpoint")).unwrap();
    // The settled net, as the checkpoint holds it.
    let mut settled = Simulation::restart(&Scene::load(&settle).unwrap(), &checkpoint).unwrap();
    let net = settled.particles();
    assert!(net.iter().any(|p| p.velocity.z < 0.0), "the net sags during the settling");

    let mut scene = Scene::from_str("impact.ron", &impact(0.36, 5000.0), &dir).unwrap_or_else(|e| panic!("{e}"));
    scene.out_dir = dir.join("impact");
    let mut sim = Simulation::new(&scene).unwrap();
    assert_eq!(sim.clock().step, 0);
    let start = sim.particles();
    assert_eq!(start.len(), net.len() + 4, "the net and the 4 debris spheres");
    let bits = |p: &flexdem::sim::ParticleState| [p.position, p.velocity, p.angular_velocity].map(|v| v.to_array().map(f64::to_bits));
    for (a, b) in net.iter().zip(&start) {
        assert_eq!(bits(a), bits(b), "net particle {} is not the settled one", a.id);
    }
    assert!(start[net.len()..].iter().all(|p| p.velocity.z == -1.0 && p.position.z > 0.35), "the debris are this scene's");
    // The bonds are the settled ones (stretched: the net hangs), not fresh unloaded ones.
    let tension = |sim: &mut Simulation| sim.world.query::<&flexdem::bond::BondState>().iter(&sim.world).map(|b| -b.loads.f_n).fold(0.0, f64::max);
    let (held, loaded) = (tension(&mut settled), tension(&mut sim));
    assert!(held > 0.0 && held.to_bits() == loaded.to_bits(), "{held} vs {loaded}");
    sim.run_steps(scene.step_count(), |_| {}).unwrap();
    let series = flexdem::diagnostics::SeriesCsv::read(&{
        sim.finish("impact").unwrap();
        dir.join("impact/series.csv")
    })
    .unwrap();
    assert_eq!(series.rows[0][0], 0.0, "its own clock");
    let impact_time = series.column("debris_impact_time_s").unwrap();
    assert!(series.rows.last().unwrap()[impact_time] > 0.0, "the debris reach the net: {:?}", series.rows.last());
}

#[test]
fn a_start_that_would_break_the_state_is_refused_at_the_field() {
    let dir = fresh_dir("start-from-refused");
    let settle = dir.join("settle.ron");
    std::fs::write(&settle, SETTLE).unwrap();
    assert_eq!(flexdem(&["run", settle.to_str().unwrap(), "--out", dir.join("settled").to_str().unwrap()]).0, 0);
    // Another density: the loaded particles' masses would not be this scene's.
    let error = Scene::from_str("impact.ron", &impact(0.36, 6000.0), &dir).unwrap_err().to_string();
    assert!(error.contains("start_from") && error.contains("materials[1] (\"mesh\")") && error.contains("density: 5000"), "{error}");
    // Debris where the settled net is.
    let mut scene = Scene::from_str("impact.ron", &impact(0.249, 5000.0), &dir).unwrap();
    scene.out_dir = dir.join("impact");
    let error = Simulation::new(&scene).err().expect("refused");
    assert!(error.contains("overlaps particle") && error.contains("of the loaded state"), "{error}");
    // No such checkpoint.
    let error = Scene::from_str("impact.ron", &impact(0.36, 5000.0).replace("step_000005554", "step_1"), &dir).unwrap_err().to_string();
    assert!(error.contains("impact.ron:") && error.contains("cannot read the checkpoint"), "{error}");
}

/// Spheres poured behind a gate in a box; the gate goes at 0.3 s (`remove_at` here, or by
/// starting a gateless scene from the state at 0.3 s).
fn gate_box(name: &str, duration: f64, gate: &str, extra: &str) -> String {
    format!(
        "Scenario(
    name: \"{name}\",
    solver: (dt: Fixed(1e-4), duration: {duration}, gravity: (0, 0, -9.81)),
    materials: [(name: \"rock\", density: 2500, shear_modulus: 1e7, poisson: 0.25)],
    interactions: [(between: (\"rock\", \"rock\"), friction: 0.5, rolling_friction: 0.1, restitution: 0.3)],
    generators: [(name: \"pile\", material: \"rock\",
                  layout: RandomBox(radius_min: 0.01, radius_max: 0.015, count: 300, min: (0, 0, 0.02), max: (0.15, 0.2, 0.3), seed: 5))],
    walls: [
        (name: \"floor\", material: \"rock\", shape: Plane(point: (0, 0, 0), normal: (0, 0, 1))),
        {gate}
        (name: \"back\", material: \"rock\", shape: Plane(point: (0, 0, 0), normal: (1, 0, 0))),
        (name: \"end\", material: \"rock\", shape: Plane(point: (0.6, 0, 0), normal: (-1, 0, 0))),
    ],
    {extra}
)"
    )
}

#[test]
fn starting_a_gateless_scene_from_the_settled_state_is_bit_for_bit_the_gate_removed_at_that_instant() {
    let dir = fresh_dir("start-from-gate");
    let gate = "(name: \"gate\", material: \"rock\", REMOVE shape: Plane(point: (0.15, 0, 0), normal: (-1, 0, 0))),";
    // Straight: the gate is removed during step 3001 (0.30005 s), after 3000 steps of settling.
    let mut straight = Simulation::new(&Scene::from_str("straight.ron", &gate_box("straight", 0.6, &gate.replace("REMOVE ", "remove_at: 0.30005, "), ""), &dir).unwrap()).unwrap();
    straight.run_steps(6000, |_| {}).unwrap();
    // Settled for 3000 steps, written at the end; then a scene without the gate from it.
    let settle = dir.join("settle.ron");
    std::fs::write(&settle, gate_box("settle", 0.3, &gate.replace("REMOVE ", ""), "outputs: [Checkpoint()],")).unwrap();
    let (code, stderr) = flexdem(&["run", settle.to_str().unwrap(), "--out", dir.join("settled").to_str().unwrap()]);
    assert_eq!(code, 0, "{stderr}");
    // With a series that reads the wall contacts at t = 0, before the first step.
    let release = gate_box(
        "release",
        0.3,
        "",
        "start_from: \"settled/checkpoints/step_000003000.checkpoint\",
    outputs: [Csv(file: \"series.csv\", interval: 0.01, series: [Force(name: \"floor\", group: \"pile\", on: [\"floor\"], normal: (0, 0, -1))])],",
    );
    let mut scene = Scene::from_str("release.ron", &release, &dir).unwrap_or_else(|e| panic!("{e}"));
    scene.out_dir = dir.join("released");
    let mut released = Simulation::new(&scene).unwrap();
    released.run_steps(3000, |_| {}).unwrap();
    let (a, b) = (straight.particles(), released.particles());
    assert!(a.iter().any(|p| p.position.x > 0.2), "the pile flows once the gate is gone");
    let bits = |p: &flexdem::sim::ParticleState| [p.position, p.velocity, p.angular_velocity].map(|v| v.to_array().map(f64::to_bits));
    for (p, q) in a.iter().zip(&b) {
        assert_eq!(bits(p), bits(q), "particle {} differs", p.id);
    }
}

/// The bonded pairs of a simulation, smaller id first.
fn bonded(sim: &mut Simulation) -> std::collections::BTreeSet<(u32, u32)> {
    sim.world.query::<&flexdem::bond::Bond>().iter(&sim.world).map(|b| (b.i.min(b.j), b.i.max(b.j))).collect()
}

#[test]
fn an_auto_bonding_rule_that_fired_in_the_checkpoint_bonds_only_the_new_particles_and_another_rule_bonds_the_loaded_ones() {
    let dir = fresh_dir("start-from-auto-bonds");
    let gate = "(name: \"gate\", material: \"rock\", shape: Plane(point: (0.15, 0, 0), normal: (-1, 0, 0))),";
    let rule = |radius: f64| format!("auto_bonds: [(between: (\"rock\", \"rock\"), contact_radius: {radius}, bond: \"glue\")],");
    let glue = "bond_types: [(name: \"glue\", s_n: 1e7, s_t: 1e7)],";
    // A pile glued where it touched at t = 0, settled for 0.3 s: it now touches in many more pairs.
    let settle = dir.join("settle.ron");
    std::fs::write(&settle, gate_box("settle", 0.3, gate, &format!("{glue}\n    {}\n    outputs: [Checkpoint()],", rule(0.0152)))).unwrap();
    let (code, stderr) = flexdem(&["run", settle.to_str().unwrap(), "--out", dir.join("settled").to_str().unwrap()]);
    assert_eq!(code, 0, "{stderr}");
    let start = |radius: f64| {
        let text = gate_box("release", 0.01, "", &format!("{glue}\n    {}\n    start_from: \"settled/checkpoints/step_000003000.checkpoint\",", rule(radius)))
            // Two spheres of this scene, 25 mm apart, far from the pile.
            .replace(
                "seed: 5))]",
                "seed: 5)),\n                 (name: \"pair\", material: \"rock\", layout: Lattice(radius: 0.01, origin: (0.45, 0.1, 0.05), spacing: (0.025, 0.025, 0.025), count: (2, 1, 1)))]",
            );
        let mut scene = Scene::from_str("release.ron", &text, &dir).unwrap_or_else(|e| panic!("{e}"));
        scene.out_dir = dir.join(format!("release_{radius}"));
        Simulation::new(&scene).unwrap()
    };
    let mut settled = Simulation::restart(&Scene::load(&settle).unwrap(), &flexdem::checkpoint::Checkpoint::read(&dir.join("settled/checkpoints/step_000003000.checkpoint")).unwrap()).unwrap();
    let held = bonded(&mut settled);
    let (pile, pair) = (300, (300, 301));

    // The same rule: it bonded the pile at the settle's t = 0 and does not again; it bonds the new pair.
    let mut same = start(0.0152);
    let x: Vec<glam::DVec3> = same.particles().iter().map(|p| p.position).collect();
    let rule_at = |radius: f64| flexdem::bond::auto_bond::AutoBond { materials: (0, 0), contact_radius: radius, kind: 0, at: 0.0 };
    let now_touching = flexdem::bond::auto_bond::auto_bond_pairs(&rule_at(0.0152), &x[..pile], &[0; 300]);
    let fresh = now_touching.iter().filter(|p| !held.contains(p)).count();
    assert!(fresh > 50, "the settled pile touches in more pairs than it was glued in: {fresh} new of {}, {} glued", now_touching.len(), held.len());
    same.run_steps(1, |_| {}).unwrap();
    let mut expected = held.clone();
    expected.insert(pair);
    assert_eq!(bonded(&mut same), expected, "the loaded bonds and the new pair's, nothing more");

    // Another rule (a larger contact radius): the loaded pile is bonded where it touches now.
    let mut other = start(0.0153);
    let x: Vec<glam::DVec3> = other.particles().iter().map(|p| p.position).collect();
    other.run_steps(1, |_| {}).unwrap();
    let mut expected = held.clone();
    expected.extend(flexdem::bond::auto_bond::auto_bond_pairs(&rule_at(0.0153), &x, &[0; 302]));
    assert!(expected.len() > held.len() + 50 && expected.contains(&pair));
    assert_eq!(bonded(&mut other), expected, "settle, then bond: the rule bonds the settled pile");
}

/// A cable hanging on a brake ring and rocks pushed along a floor by a moving wall.
fn ring_and_pusher(name: &str, duration: f64, extra: &str) -> String {
    format!(
        "Scenario(
    name: \"{name}\",
    solver: (dt: Fixed(1e-5), duration: {duration}, gravity: (0, 0, -9.81)),
    materials: [
        (name: \"rock\", density: 2500, shear_modulus: 1e8, poisson: 0.25),
        (name: \"wire\", density: 5000, shear_modulus: 3e9, poisson: 0.15),
    ],
    interactions: [
        (between: (\"rock\", \"rock\"), friction: 0.5, restitution: 0.3),
        (between: (\"rock\", \"wire\"), friction: 0.5, restitution: 0.3),
        (between: (\"wire\", \"wire\"), friction: 0.5, restitution: 0.3),
    ],
    bond_types: [(name: \"wire\", s_n: 5e8, s_t: 4e8)],
    generators: [
        (name: \"cable\", material: \"wire\", layout: Cable(points: [(0.05, 0.3, 0.15), (0.35, 0.3, 0.15)], radius: 0.01, bond: \"wire\")),
        (name: \"rocks\", material: \"rock\", layout: Lattice(radius: 0.02, origin: (0.1, 0.0, 0.02), spacing: (0.041, 0.041, 0.041), count: (3, 2, 1))),
    ],
    walls: [
        (name: \"floor\", material: \"rock\", shape: Plane(point: (0, 0, 0), normal: (0, 0, 1))),
        (name: \"pusher\", material: \"rock\", velocity: (0.5, 0, 0), shape: Rectangle(origin: (0.079, -0.05, 0), u: (0, 0.2, 0), v: (0, 0, 0.1))),
    ],
    dissipators: [
        (name: \"ring\", cable: \"cable\", end: First, anchor: (0.0, 0.3, 0.15), stiffness: 1e5, activation_force: 0.5, hardening: 10, stroke: 0.05),
    ],
    {extra}
)"
    )
}

/// A scene started from the state at 0.05 s, with the same ring and the same moving wall,
/// ends bit for bit as the straight 0.1 s run: the ring keeps its rest length and slip (the
/// cable has stretched it), the wall where it had moved to. Before, the ring took its rest
/// length from the cable's generated place and the wall jumped back to its start.
#[test]
fn a_start_keeps_the_shared_brake_rings_and_moving_walls_where_the_checkpoint_left_them() {
    let dir = fresh_dir("start-from-ring-wall");
    let mut straight = Simulation::new(&Scene::from_str("straight.ron", &ring_and_pusher("straight", 0.1, ""), &dir).unwrap()).unwrap();
    straight.run_steps(10_000, |_| {}).unwrap();
    let settle = dir.join("settle.ron");
    std::fs::write(&settle, ring_and_pusher("settle", 0.05, "outputs: [Checkpoint()],")).unwrap();
    let (code, stderr) = flexdem(&["run", settle.to_str().unwrap(), "--out", dir.join("settled").to_str().unwrap()]);
    assert_eq!(code, 0, "{stderr}");
    let text = ring_and_pusher("go_on", 0.05, "start_from: \"settled/checkpoints/step_000005000.checkpoint\",");
    let mut scene = Scene::from_str("go_on.ron", &text, &dir).unwrap_or_else(|e| panic!("{e}"));
    scene.out_dir = dir.join("go_on");
    let mut started = Simulation::new(&scene).unwrap();
    started.run_steps(5000, |_| {}).unwrap();
    let rings = |sim: &Simulation| sim.world.resource::<flexdem::dissipator::BrakeRings>().0[0].state;
    let checkpoint = flexdem::checkpoint::Checkpoint::read(&dir.join("settled/checkpoints/step_000005000.checkpoint")).unwrap();
    let at_start = rings(&Simulation::restart(&Scene::load(&settle).unwrap(), &checkpoint).unwrap());
    assert!(at_start.slip > 0.0, "the cable has slipped the ring by the checkpoint: {at_start:?}");
    let (a, b) = (rings(&straight), rings(&started));
    assert_eq!((a.rest_length.to_bits(), a.slip.to_bits()), (b.rest_length.to_bits(), b.slip.to_bits()));
    let (p, q) = (straight.particles(), started.particles());
    assert!(p.iter().any(|x| x.velocity.x > 0.1 && x.radius == 0.02), "the pusher moves the rocks");
    assert_eq!(p.len(), q.len());
    let bits = |p: &flexdem::sim::ParticleState| [p.position, p.velocity, p.angular_velocity].map(|v| v.to_array().map(f64::to_bits));
    for (x, y) in p.iter().zip(&q) {
        assert_eq!(bits(x), bits(y), "particle {} differs", x.id);
    }
}

/// A new rock placed clear of the pusher's place at t = 0 but where the checkpoint had moved
/// it (0.5 m/s for 0.05 s: from x = 0.079 to 0.104 m) is refused when the scene starts,
/// naming the wall. Before, the check made while resolving saw the wall at its t = 0 place
/// and the run started with the rock 14 mm inside the wall.
#[test]
fn a_new_particle_inside_a_wall_where_the_checkpoint_had_moved_it_is_refused() {
    let dir = fresh_dir("start-from-moved-wall");
    let settle = dir.join("settle.ron");
    std::fs::write(&settle, ring_and_pusher("settle", 0.05, "outputs: [Checkpoint()],")).unwrap();
    let (code, stderr) = flexdem(&["run", settle.to_str().unwrap(), "--out", dir.join("settled").to_str().unwrap()]);
    assert_eq!(code, 0, "{stderr}");
    let text = ring_and_pusher("go_on", 0.05, "start_from: \"settled/checkpoints/step_000005000.checkpoint\",").replace(
        "    ],\n    walls:",
        "        (name: \"late\", material: \"rock\", layout: List([(position: (0.11, 0.12, 0.06), radius: 0.02)])),\n    ],\n    walls:",
    );
    assert!(text.contains("\"late\""));
    let mut scene = Scene::from_str("go_on.ron", &text, &dir).unwrap_or_else(|e| panic!("clear of the wall's t = 0 place: {e}"));
    scene.out_dir = dir.join("go_on");
    let error = Simulation::new(&scene).err().expect("refused");
    println!("{error}");
    assert!(error.contains("overlaps the wall \"pusher\"") && error.contains("by 1.400e-2 m"), "{error}");
}

/// A ring the checkpoint's scene did not have starts unstressed where its sphere is now:
/// the cable settled (fell 12 mm) without a ring, and the new scene's ring takes the settled
/// distance to its anchor as its rest length, not the distance from the generated place.
#[test]
fn a_brake_ring_of_the_new_scene_starts_unstressed_on_a_cable_that_settled_without_one() {
    let dir = fresh_dir("start-from-new-ring");
    let ring = ring_and_pusher("x", 0.05, "");
    let (start, end) = (ring.find("    dissipators: [").unwrap(), ring.find("    ],\n    \n)").unwrap() + "    ],\n".len());
    let settle = dir.join("settle.ron");
    std::fs::write(&settle, format!("{}{}", &ring[..start], &ring[end..]).replace("name: \"x\"", "name: \"settle\"").replace("\n    \n)", "\n    outputs: [Checkpoint()],\n)")).unwrap();
    let (code, stderr) = flexdem(&["run", settle.to_str().unwrap(), "--out", dir.join("settled").to_str().unwrap()]);
    assert_eq!(code, 0, "{stderr}");
    let text = ring_and_pusher("go_on", 0.05, "start_from: \"settled/checkpoints/step_000005000.checkpoint\",");
    let mut scene = Scene::from_str("go_on.ron", &text, &dir).unwrap_or_else(|e| panic!("{e}"));
    scene.out_dir = dir.join("go_on");
    let mut sim = Simulation::new(&scene).unwrap();
    let end_sphere = sim.particles()[0].position;
    let anchor = glam::DVec3::new(0.0, 0.3, 0.15);
    assert!(end_sphere.z < 0.15 - 0.01, "the cable fell while it settled: z = {}", end_sphere.z);
    let state = sim.world.resource::<flexdem::dissipator::BrakeRings>().0[0].state;
    assert_eq!(state.rest_length.to_bits(), end_sphere.distance(anchor).to_bits(), "rest length {} m, the sphere is {} m from the anchor", state.rest_length, end_sphere.distance(anchor));
    assert_eq!(state.slip, 0.0);
}

/// A rule due 0.7 of a step before the checkpoint's time had not fired (the last step
/// began before it), so a scene started from that state with the same rule bonds the
/// loaded pile when its own clock reaches the rule's time. Before, a rule was counted as
/// fired from half a step before the checkpoint, and the pile stayed unbonded.
#[test]
fn a_rule_due_within_the_checkpoint_s_last_step_has_not_fired() {
    let dir = fresh_dir("start-from-rule-due");
    let gate = "(name: \"gate\", material: \"rock\", shape: Plane(point: (0.15, 0, 0), normal: (-1, 0, 0))),";
    let extra = "bond_types: [(name: \"glue\", s_n: 1e7, s_t: 1e7)],
    auto_bonds: [(between: (\"rock\", \"rock\"), contact_radius: 0.0152, bond: \"glue\", at: 0.29993)],";
    let settle = dir.join("settle.ron");
    std::fs::write(&settle, gate_box("settle", 0.3, gate, &format!("{extra}\n    outputs: [Checkpoint()],"))).unwrap();
    let (code, stderr) = flexdem(&["run", settle.to_str().unwrap(), "--out", dir.join("settled").to_str().unwrap()]);
    assert_eq!(code, 0, "{stderr}");
    let text = gate_box("release", 0.31, gate, &format!("{extra}\n    start_from: \"settled/checkpoints/step_000003000.checkpoint\","));
    let mut scene = Scene::from_str("release.ron", &text, &dir).unwrap_or_else(|e| panic!("{e}"));
    scene.out_dir = dir.join("release");
    let mut sim = Simulation::new(&scene).unwrap();
    assert!(bonded(&mut sim).is_empty(), "the settle run formed no bond");
    sim.run_steps(3001, |_| {}).unwrap();
    let formed = bonded(&mut sim).len();
    assert!(formed > 300, "the rule bonds the settled pile at the new clock's 0.3 s: {formed} bonds");
}

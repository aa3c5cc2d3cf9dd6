//! A produced `.rrd` recording is read back with the rerun crate's own decoder: the
//! expected entities are there, with one frame per interval, every particle in each frame,
//! every intact bond, the walls and the series on the simulated-time timeline.
#![cfg(feature = "record")]

mod common;
use rerun::external::re_log_encoding::DecoderApp;
use rerun::log::{Chunk, LogMsg};
use std::collections::BTreeMap;

/// What a recording holds.
struct Contents {
    /// Rows per entity path.
    rows: BTreeMap<String, usize>,
    /// Points of each `world/particles` row.
    points: Vec<usize>,
    /// The series of the total translational kinetic energy.
    ke: Vec<f64>,
    /// The blueprint's chunks and the particles' chunks, as printed tables.
    blueprint: String,
    particles: String,
}

fn contents(path: &std::path::Path) -> Contents {
    let reader = std::io::BufReader::new(std::fs::File::open(path).unwrap());
    let (mut rows, mut points, mut ke) = (BTreeMap::new(), Vec::new(), Vec::new());
    let (mut blueprint, mut particles) = (String::new(), String::new());
    let positions = rerun::Points3D::descriptor_positions().component;
    let scalars = rerun::Scalars::descriptor_scalars().component;
    for msg in DecoderApp::decode_eager(reader).unwrap() {
        let LogMsg::ArrowMsg(store, arrow) = msg.unwrap() else { continue };
        let chunk = Chunk::from_arrow_msg(&arrow).unwrap();
        let entity = chunk.entity_path().to_string();
        if store.kind() == rerun::StoreKind::Blueprint {
            blueprint.push_str(&format!("{entity}\n{chunk}\n"));
            continue;
        }
        *rows.entry(entity.clone()).or_insert(0) += chunk.num_rows();
        if entity == "/world/particles" {
            particles.push_str(&format!("{chunk}\n"));
            points.extend(chunk.iter_slices::<[f32; 3]>(positions).map(|s| s.len()));
        }
        if entity == "/series/kinetic_translational_J" {
            ke.extend(chunk.iter_slices::<f64>(scalars).flat_map(|s| s.to_vec()));
        }
    }
    Contents { rows, points, ke, blueprint, particles }
}

#[test]
fn recording_holds_particles_bonds_walls_and_series() {
    let dir = std::env::temp_dir().join("flexdem-record-test");
    let _ = std::fs::remove_dir_all(&dir);
    let mut scene = common::scene(
        "(name: \"rec\", solver: (dt: Fixed(2e-6), duration: 0.01, gravity: (0, 0, -9.81)),
          materials: [(name: \"cable\", density: 5500, shear_modulus: 3e10, poisson: 0.15),
                      (name: \"rock\", density: 2500, shear_modulus: 1e10, poisson: 0.2)],
          interactions: [(between: (\"cable\", \"cable\"), friction: 0.5, restitution: 0.1),
                         (between: (\"cable\", \"rock\"), friction: 0.5, restitution: 0.1),
                         (between: (\"rock\", \"rock\"), friction: 0.5, restitution: 0.1)],
          bond_types: [(name: \"b\", s_n: 8e10, s_t: 5e10)],
          generators: [
            (name: \"cable\", material: \"cable\", layout: Cable(points: [(0, 0, 0.1), (0.4, 0, 0.1)], radius: 0.02, bond: \"b\")),
            (name: \"rocks\", material: \"rock\", layout: Lattice(radius: 0.05, origin: (0.1, 0, 0.3), spacing: (0.11, 0.11, 0.11), count: (3, 1, 1))),
          ],
          walls: [(name: \"floor\", material: \"rock\", shape: Plane(point: (0, 0, 0), normal: (0, 0, 1)))],
          outputs: [Rrd(file: \"run.rrd\", interval: 1e-3)])",
    );
    scene.out_dir = dir.clone();
    {
        let mut sim = flexdem::Simulation::new(&scene).unwrap();
        let steps = sim.total_steps;
        sim.run_steps(steps, |_| {}).unwrap();
    } // dropping the simulation finalises the file
    let Contents { rows, points, ke, blueprint, particles } = contents(&dir.join("run.rrd"));
    println!("{rows:?}");
    let frames = 11; // t = 0, then 0.01 s at 1e-3 s
    assert_eq!(rows.get("/world/particles"), Some(&(frames + 1)), "a row per frame and the static annotation context");
    for component in ["speed_m_per_s", "force_N", "component: id", "class_ids", "AnnotationContext"] {
        assert!(particles.contains(component), "the particles carry {component} (hover, legend):\n{particles}");
    }
    // The layout opens on simulated time, playing the 0.01 s run in a minute, panels collapsed.
    assert!(blueprint.contains("/time_panel") && blueprint.contains("sim_time"), "{blueprint}");
    assert!(blueprint.contains("0.00016666"), "playback speed 0.01 s / 60 s:\n{blueprint}");
    assert!(blueprint.contains("/blueprint_panel") && blueprint.contains("/selection_panel"));
    assert_eq!(points, vec![11 + 3; frames], "every particle in every frame");
    assert_eq!(rows.get("/world/bonds"), Some(&frames));
    assert!(rows.contains_key("/world/walls/floor"), "the floor is recorded");
    assert_eq!(ke.len(), frames);
    assert!(ke.windows(2).all(|w| w[1] > w[0]), "the rocks fall: kinetic energy grows {ke:?}");
    assert_eq!(rows.get("/series/max_bond_tension_N"), Some(&frames));
}

/// The layout is sent again at the end of a run, without the series that never changed:
/// here the cable stays clear of the floor (`wall_contacts` stays 0), keeps its 10 bonds
/// and breaks none, while it sags (`max_bond_tension_N` changes) and its spheres touch
/// (`contacts`). The viewer takes the last layout sent.
#[test]
fn the_layout_at_the_end_leaves_out_the_series_that_did_not_change() {
    let dir = std::env::temp_dir().join("flexdem-record-constant");
    let _ = std::fs::remove_dir_all(&dir);
    let mut scene = common::scene(
        "(name: \"rec\", solver: (dt: Fixed(2e-6), duration: 0.005, gravity: (0, 0, -9.81)),
          materials: [(name: \"cable\", density: 5500, shear_modulus: 3e10, poisson: 0.15)],
          interactions: [(between: (\"cable\", \"cable\"), friction: 0.5, restitution: 0.1)],
          bond_types: [(name: \"b\", s_n: 8e10, s_t: 5e10, sigma_c: 1e12, tau_c: 1e12)],
          generators: [(name: \"cable\", material: \"cable\", layout: Cable(points: [(0, 0, 0.1), (0.4, 0, 0.1)], radius: 0.02, bond: \"b\"))],
          walls: [(name: \"floor\", material: \"cable\", shape: Plane(point: (0, 0, 0), normal: (0, 0, 1)))],
          outputs: [Csv(file: \"s.csv\", interval: 1e-3), Rrd(file: \"run.rrd\", interval: 1e-3)])",
    );
    scene.out_dir = dir.clone();
    let mut sim = flexdem::Simulation::new(&scene).unwrap();
    sim.run_steps(sim.total_steps, |_| {}).unwrap();
    sim.finish("rec").unwrap();
    // Each blueprint sent, in order, as printed tables.
    let reader = std::io::BufReader::new(std::fs::File::open(dir.join("run.rrd")).unwrap());
    let mut blueprints: Vec<(String, String)> = Vec::new();
    for msg in DecoderApp::decode_eager(reader).unwrap() {
        let LogMsg::ArrowMsg(store, arrow) = msg.unwrap() else { continue };
        if store.kind() != rerun::StoreKind::Blueprint {
            continue;
        }
        let chunk = Chunk::from_arrow_msg(&arrow).unwrap();
        let id = format!("{store:?}");
        match blueprints.iter_mut().find(|b| b.0 == id) {
            Some(b) => b.1.push_str(&format!("{chunk}\n")),
            None => blueprints.push((id, format!("{chunk}\n"))),
        }
    }
    assert_eq!(blueprints.len(), 2, "the layout at the start and at the end");
    let (first, last) = (&blueprints[0].1, &blueprints[1].1);
    for constant in ["/series/wall_contacts", "/series/bonds", "/series/broken_bonds"] {
        assert!(first.contains(constant), "{constant} in the first layout:\n{first}");
        assert!(!last.contains(constant), "{constant} left out at the end:\n{last}");
    }
    assert!(last.contains("/series/max_bond_tension_N") && last.contains("/series/contacts") && last.contains("sim_time"), "{last}");
}


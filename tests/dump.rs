//! Particle and bond dumps read back: the VTK files with vtkio's reader, the CSV files with
//! the csv crate and with Python's standard library, each against the state the run was in.

mod common;
use flexdem::Simulation;
use std::path::Path;
use vtkio::model::{Attribute, DataSet, IOBuffer, Vtk};

/// Balls falling on a floor beside a sagging bonded cable whose ends are fixed, and a wall
/// that moves; dumps every 0.01 s and at 0.0123 s.
fn scene_text(outputs: &str) -> String {
    format!(
        "(name: \"dump\", solver: (dt: Fixed(1e-5), duration: 0.03, gravity: (0, 0, -9.81)),
          materials: [(name: \"rock\", density: 2500, shear_modulus: 1e8, poisson: 0.25),
                      (name: \"steel\", density: 7800, shear_modulus: 1e9, poisson: 0.3)],
          interactions: [(between: (\"rock\", \"rock\"), friction: 0.3, restitution: 0.5),
                         (between: (\"rock\", \"steel\"), friction: 0.3, restitution: 0.5),
                         (between: (\"steel\", \"steel\"), friction: 0.3, restitution: 0.5)],
          bond_types: [(name: \"wire\", s_n: 1e11, s_t: 4e10, radius: Scale(0.5))],
          generators: [
            (name: \"balls\", material: \"rock\", velocity: (1, 0, 0),
             layout: Lattice(radius: 0.05, origin: (0, 0, 0.2), spacing: (0.11, 0.11, 0.11), count: (2, 2, 2))),
            (name: \"cable\", material: \"steel\",
             layout: Cable(points: [(0, 1, 0.5), (0.4, 1, 0.5)], radius: 0.02, bond: \"wire\")),
          ],
          walls: [(name: \"floor\", material: \"rock\", shape: Plane(point: (0, 0, 0), normal: (0, 0, 1))),
                  (name: \"pusher\", material: \"rock\", velocity: (0.5, 0, 0),
                   shape: Rectangle(origin: (-0.2, -0.5, 0), u: (0, 1, 0), v: (0, 0, 1)))],
          outputs: [{outputs}])"
    )
}

/// Runs the scene with its outputs in `dir` to step `stop`, returns the simulation there.
fn run_to(dir: &Path, outputs: &str, stop: u64) -> Simulation {
    let mut scene = common::scene(&scene_text(outputs));
    scene.out_dir = dir.to_path_buf();
    let mut sim = Simulation::new(&scene).expect("builds");
    sim.run_steps(stop, |_| {}).unwrap();
    sim
}

fn f64s(buf: &IOBuffer) -> Vec<f64> {
    match buf {
        IOBuffer::F64(v) => v.clone(),
        other => panic!("expected Float64 data, found {other:?}"),
    }
}

/// The poly data piece of a `.vtp` file, read with vtkio.
fn read_vtp(path: &Path) -> vtkio::model::PolyDataPiece {
    let vtk = Vtk::import(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let DataSet::PolyData { mut pieces, .. } = vtk.data else { panic!("{} is not poly data", path.display()) };
    let piece = pieces.remove(0);
    piece.into_loaded_piece_data(None).unwrap()
}

fn array<'a>(attributes: &'a [Attribute], name: &str) -> &'a IOBuffer {
    attributes
        .iter()
        .find_map(|a| match a {
            Attribute::DataArray(d) if d.name == name => Some(&d.data),
            _ => None,
        })
        .unwrap_or_else(|| panic!("no array {name}"))
}

/// The frame at step 1230 (t = 0.0123 s, a listed time) holds every particle's position,
/// velocity and angular velocity bit for bit, in the VTK and in the CSV file; the bond frame
/// holds every bond between the right particles with the tension the bond stores.
#[test]
fn a_frame_holds_the_state_at_its_step_bit_for_bit() {
    let dir = common::fresh_dir("dump-state");
    let outputs = "Particles(interval: 0.01, times: [0.0123]), Bonds(times: [0.0123])";
    let mut sim = run_to(&dir, outputs, 1230);
    let state = sim.particles();
    let bonds: Vec<(u32, u32, f64)> = {
        let mut q = sim.world.query::<(&flexdem::bond::Bond, &flexdem::bond::BondState)>();
        let mut b: Vec<_> = q.iter(&sim.world).map(|(b, s)| (b.i, b.j, -s.loads.f_n)).collect();
        b.sort_by_key(|b| (b.0, b.1));
        b
    };
    assert!(bonds.len() >= 10, "the cable has its bonds: {}", bonds.len());
    let dump = dir.join("dump");

    let piece = read_vtp(&dump.join("particles_000001230.vtp"));
    let points = f64s(&piece.points);
    assert_eq!(points.len(), 3 * state.len());
    let velocity = f64s(array(&piece.data.point, "velocity"));
    let spin = f64s(array(&piece.data.point, "angular_velocity"));
    for (k, p) in state.iter().enumerate() {
        assert_eq!(&points[3 * k..3 * k + 3], &p.position.to_array(), "position of particle {}", p.id);
        assert_eq!(&velocity[3 * k..3 * k + 3], &p.velocity.to_array(), "velocity of particle {}", p.id);
        assert_eq!(&spin[3 * k..3 * k + 3], &p.angular_velocity.to_array(), "spin of particle {}", p.id);
    }
    assert_eq!(f64s(array(&piece.data.point, "radius")), state.iter().map(|p| p.radius).collect::<Vec<_>>());
    // The balls fall: this is not the t = 0 state.
    assert!(state[0].velocity.z < -0.1, "{:?}", state[0].velocity);

    let mut csv = csv::Reader::from_path(dump.join("particles_000001230.csv")).unwrap();
    let headers = csv.headers().unwrap().clone();
    let col = |name: &str| headers.iter().position(|h| h == name).unwrap_or_else(|| panic!("no column {name}"));
    let rows: Vec<csv::StringRecord> = csv.records().map(|r| r.unwrap()).collect();
    assert_eq!(rows.len(), state.len());
    for (row, p) in rows.iter().zip(&state) {
        let v = |name: &str| row[col(name)].parse::<f64>().unwrap();
        assert_eq!(row[col("id")].parse::<u32>().unwrap(), p.id);
        assert_eq!([v("x_m"), v("y_m"), v("z_m")], p.position.to_array());
        assert_eq!([v("vx_m_s"), v("vy_m_s"), v("vz_m_s")], p.velocity.to_array());
        assert_eq!(v("mass_kg"), p.mass);
    }
    assert_eq!(&rows[0][col("group")], "balls");
    assert_eq!(&rows[state.len() - 1][col("material")], "steel");

    let piece = read_vtp(&dump.join("bonds_000001230.vtp"));
    let Some(vtkio::model::VertexNumbers::XML { connectivity, .. }) = piece.lines.clone() else { panic!("bonds are lines") };
    assert_eq!(connectivity.len(), 2 * bonds.len());
    let tension = f64s(array(&piece.data.cell, "tension"));
    for (k, (i, j, t)) in bonds.iter().enumerate() {
        // The points are the particles in id order (ids are rows here).
        assert_eq!((connectivity[2 * k], connectivity[2 * k + 1]), (u64::from(*i), u64::from(*j)));
        assert_eq!(tension[k], *t, "tension of bond {i}-{j}");
    }
    assert!(tension.iter().any(|t| *t > 0.0), "the sagging cable is in tension somewhere: {tension:?}");
}

/// The collection lists every frame at its time, with the walls as a second part; a moving
/// wall gets a file per frame, drawn where it is.
#[test]
fn the_collection_lists_every_frame_at_its_time_with_the_walls_where_they_are() {
    let dir = common::fresh_dir("dump-collection");
    let mut sim = run_to(&dir, "Particles(interval: 0.01, times: [0.0123])", 3000);
    sim.finish("dump").unwrap();
    let dump = dir.join("dump");
    let pvd = std::fs::read_to_string(dump.join("particles.pvd")).unwrap();
    let steps = [0, 1000, 1230, 2000, 3000];
    for step in steps {
        let time = step as f64 * 1e-5;
        for (part, stem) in [(0, "particles"), (1, "walls")] {
            let entry = format!("<DataSet timestep=\"{time}\" part=\"{part}\" file=\"{stem}_{step:09}.vtp\"/>");
            assert!(pvd.contains(&entry), "{entry} in\n{pvd}");
        }
    }
    assert_eq!(pvd.matches("<DataSet").count(), 2 * steps.len(), "each frame once (the end's sampling pass adds none):\n{pvd}");
    // The pusher (x = −0.2 + 0.5 t) is the second wall: its triangles follow it.
    let walls = read_vtp(&dump.join("walls_000002000.vtp"));
    let points = f64s(&walls.points);
    let wall = array(&walls.data.cell, "wall");
    let IOBuffer::I32(wall) = wall else { panic!("wall numbers are Int32") };
    assert_eq!(wall, &vec![0, 0, 1, 1]);
    let pusher_x: Vec<f64> = points.chunks(3).skip(4).map(|p| p[0]).collect();
    assert_eq!(pusher_x.len(), 4);
    for x in pusher_x {
        assert!((x - (-0.2 + 0.5 * 0.02)).abs() < 1e-12, "pusher at x = {x}");
    }
}

/// Python's standard library reads the CSV frame (no numpy needed): the sum of the heights
/// it computes equals the one of the state, to the bit.
#[test]
fn python_reads_the_csv_frame() {
    let dir = common::fresh_dir("dump-python");
    let mut sim = run_to(&dir, "Particles(times: [0.005])", 500);
    let state = sim.particles();
    let file = dir.join("dump").join("particles_000000500.csv");
    let script = "import csv, sys\nrows = list(csv.DictReader(open(sys.argv[1])))\nprint(len(rows), repr(sum(float(r['z_m']) for r in rows)), rows[0]['group'])";
    let out = std::process::Command::new("python3").args(["-c", script, file.to_str().unwrap()]).output().expect("python3 runs");
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let text = String::from_utf8(out.stdout).unwrap();
    let fields: Vec<&str> = text.split_whitespace().collect();
    // Python sums left to right, as this does.
    let sum = state.iter().fold(0.0, |s, p| s + p.position.z);
    assert_eq!(fields, vec![state.len().to_string(), format!("{sum:?}"), "balls".to_owned()]);
}

/// A dump that would write nothing, a time after the run and bonds in a scene without
/// them are refused at their place in the file.
#[test]
fn bad_dump_outputs_are_refused_where_they_are_written() {
    let cases = [
        ("Particles(dir: \"d\")", "without `interval`, `times` or `events`"),
        ("Particles(times: [0.01, 0.5])", "the time 0.5 s is after the end of the run"),
        ("Particles(times: [-1])", "expected a number ≥ 0"),
    ];
    for (output, expected) in cases {
        let text = scene_text(output);
        let err = flexdem::Scene::from_str("test.ron", &text, Path::new(".")).err().unwrap_or_else(|| panic!("{output} accepted"));
        let message = err.to_string();
        assert!(message.contains(expected), "{output}: {message}");
        let line = text.lines().position(|l| l.contains("outputs:")).unwrap() + 1;
        assert!(message.contains(&format!("test.ron:{line}:")), "{output}: located at the outputs line {line}: {message}");
    }
    let no_bonds = "(name: \"nb\", solver: (dt: Fixed(1e-5), duration: 0.01),
        materials: [(name: \"rock\", density: 2500, shear_modulus: 1e8, poisson: 0.25)],
        generators: [(material: \"rock\", layout: List([(position: (0, 0, 0), radius: 0.1)]))],
        outputs: [Bonds(interval: 0.001)])";
    let message = flexdem::Scene::from_str("test.ron", no_bonds, Path::new(".")).err().unwrap().to_string();
    assert!(message.contains("the scene has no bonds") && message.contains("test.ron:4:"), "{message}");
}

/// A bond pulled apart at a constant rate breaks in tension when S_n v t reaches σ_c
/// (t = σ_c / (S_n v) = 0.01 s): the broken-bond log holds it, flushed as it broke, with
/// its time within a step of that, its ends, type, stress and criterion.
#[test]
fn the_broken_bond_log_holds_each_break_as_it_happens() {
    let dir = common::fresh_dir("dump-broken");
    let text = common::pull_scene(0.02, "Csv(file: \"series.csv\", interval: 0.001)");
    let mut scene = common::scene(&text);
    scene.out_dir = dir.clone();
    let mut sim = Simulation::new(&scene).unwrap();
    sim.run_steps(1500, |_| {}).unwrap();
    // Before the run ends, the row is in the file.
    let log = dir.join("broken_bonds.csv");
    let mut csv = csv::Reader::from_path(&log).unwrap();
    assert_eq!(csv.headers().unwrap().iter().collect::<Vec<_>>(), ["time_s", "i", "j", "bond_type", "x_m", "y_m", "z_m", "sigma_max_Pa", "tau_max_Pa", "criterion", "energy_J"]);
    let rows: Vec<csv::StringRecord> = csv.records().map(|r| r.unwrap()).collect();
    assert_eq!(rows.len(), 1, "{rows:?}");
    let r = &rows[0];
    let t: f64 = r[0].parse().unwrap();
    assert!((t - 0.01).abs() <= 1.0001e-5, "broke at {t} s, expected 0.01 s within a step");
    assert_eq!((&r[1], &r[2], &r[3], &r[9]), ("0", "1", "weak", "tension"));
    let sigma: f64 = r[7].parse().unwrap();
    assert!((1e6..1e6 * 1.002).contains(&sigma), "σ_max {sigma}");
    let written = sim.finish("pull").unwrap();
    assert!(written.contains(&log), "the log is listed among the files written: {written:?}");
}

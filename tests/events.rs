//! Events are placed at the step they happen, not at a sample: an impact and the first bond
//! break, each against its closed form, and the dump frames they trigger.

mod common;
use flexdem::diagnostics::config::EventSpec;
use flexdem::diagnostics::events::EventLog;
use flexdem::diagnostics::SeriesTable;
use flexdem::Simulation;
use rerun::external::re_log_encoding::DecoderApp;
use rerun::log::{Chunk, LogMsg};

/// A ball of radius R released at rest with its bottom h above a floor: velocity Verlet is
/// exact under constant gravity, so at the end of step n its bottom is at h − ½ g (n dt)²
/// and its kinetic energy is ½ m (g n dt)² (to rounding). It first overlaps the floor at the
/// first step with n dt > t* = √(2h/g); the energy "before" the impact is that of step n − 1.
/// The series samples every 10 ms and the contact lasts a fraction of a millisecond: no
/// sample of this run sees it (`wall_contacts` is 0 in every row), so the impact that was
/// looked for at samples never started. The event is within one step (5.4e-5 s) of t*.
#[test]
fn an_impact_is_placed_at_the_step_the_ball_first_touches_the_floor() {
    let dir = common::fresh_dir("events-drop");
    let (r, h, g, density): (f64, f64, f64, f64) = (0.05, 0.2, 9.81, 2500.0);
    let text = format!(
        "(name: \"drop\", solver: (dt: RayleighFraction(0.2), duration: 0.25, gravity: (0, 0, -{g})),
          materials: [(name: \"rock\", density: {density}, shear_modulus: 1e9, poisson: 0.25)],
          interactions: [(between: (\"rock\", \"rock\"), friction: 0.3, restitution: 0.5)],
          generators: [(name: \"ball\", material: \"rock\", layout: List([(position: (0, 0, {z}), radius: {r})]))],
          walls: [(name: \"floor\", material: \"rock\", shape: Plane(point: (0, 0, 0), normal: (0, 0, 1)))],
          outputs: [Csv(file: \"s.csv\", interval: 0.01, series: [Kinetic(group: \"ball\", impact: [\"floor\"])]),
                    Particles(dir: \"dump\", events: [Impact(group: \"ball\", on: [\"floor\"])]),
                    Rrd(file: \"run.rrd\", interval: 0.05)])",
        z = r + h
    );
    let mut scene = common::scene(&text);
    scene.out_dir = dir.clone();
    let dt = scene.dt;
    let mut sim = Simulation::new(&scene).unwrap();
    sim.run_steps(scene.step_count(), |_| {}).unwrap();

    let spec = EventSpec::Impact { group: "ball".into(), on: vec!["floor".into()] };
    let happened = sim.world.resource::<EventLog>().happened(&spec).cloned().expect("the ball reaches the floor");
    let t_star = (2.0 * h / g).sqrt();
    let n = happened.step as f64;
    println!("impact at step {} (t = {:.6} s), t* = {t_star:.6} s, dt = {dt:.3e} s; {}", happened.step, happened.time, happened.cause);
    assert!((n - 1.0) * dt <= t_star && t_star < n * dt, "impact at step {n}, t* / dt = {}", t_star / dt);
    assert!(common::rel(happened.time, n * dt) < 1e-12);
    assert_eq!(happened.cause, "particle 0 touches the wall \"floor\"");
    let mass = density * 4.0 / 3.0 * std::f64::consts::PI * r.powi(3);
    let before = 0.5 * mass * (g * (n - 1.0) * dt).powi(2);
    assert!(common::rel(happened.energy_before, before) < 1e-9, "E before impact {} J, closed form {before} J", happened.energy_before);

    // The series carries the event's time and E_tol, not those of a sample.
    let table = sim.world.resource::<SeriesTable>();
    let impact_time = table.series(table.column("ball_impact_time_s").unwrap());
    assert_eq!(impact_time.last().unwrap().1, happened.time, "the series' impact time is the event's");
    let trans = table.series(table.column("ball_kinetic_translational_J").unwrap());
    let w_k = table.series(table.column("ball_W_k").unwrap());
    let k = w_k.iter().position(|p| p.1.is_finite()).unwrap();
    assert!(w_k[k].0 >= happened.time && w_k[k - 1].0 < happened.time, "W_k starts with the first sample after the impact");
    let rotational = table.series(table.column("ball_kinetic_rotational_J").unwrap())[k].1;
    assert!(common::rel(w_k[k].1, (trans[k].1 + rotational) / before) < 1e-9);

    // The dump has one frame, at the impact's step, with the ball overlapping the floor.
    let frame = dir.join("dump").join(format!("particles_{:09}.csv", happened.step));
    let mut csv = csv::Reader::from_path(&frame).unwrap_or_else(|e| panic!("{}: {e}", frame.display()));
    let z_col = csv.headers().unwrap().iter().position(|c| c == "z_m").unwrap();
    let z: f64 = csv.records().next().unwrap().unwrap()[z_col].parse().unwrap();
    let expected_z = r + h - 0.5 * g * (n * dt).powi(2);
    assert!(z < r && (z - expected_z).abs() < 1e-9, "the frame is the first state in contact: z = {z} m, closed form {expected_z} m");
    let frames = std::fs::read_dir(dir.join("dump")).unwrap().filter(|f| f.as_ref().unwrap().file_name().to_string_lossy().ends_with(".csv")).count();
    assert_eq!(frames, 1, "a dump on an event only writes that frame");

    let written = sim.finish("drop").unwrap();
    let list = dir.join("events.csv");
    assert!(written.contains(&list), "{written:?}");
    let mut csv = csv::Reader::from_path(&list).unwrap();
    let rows: Vec<csv::StringRecord> = csv.records().map(|r| r.unwrap()).collect();
    assert_eq!(rows.len(), 1);
    assert_eq!(&rows[0][0], "impact of \"ball\" on \"floor\"");
    assert_eq!(rows[0][1].parse::<u64>().unwrap(), happened.step);
    assert_eq!(rows[0][2].parse::<f64>().unwrap(), happened.time);

    // The recording logs it under `events` at its time (the viewer's events tab).
    assert_eq!(logged_events(&dir.join("run.rrd")), [(happened.time * 1e9).round() as i64], "one entry, at the impact's time");
}

/// The `sim_time` (ns) of every entry a recording holds under `events`.
fn logged_events(rrd: &std::path::Path) -> Vec<i64> {
    let bytes = std::fs::read(rrd).unwrap();
    let mut logged = Vec::new();
    for msg in DecoderApp::decode_eager(std::io::BufReader::new(&bytes[..])).unwrap() {
        let LogMsg::ArrowMsg(store, arrow) = msg.unwrap() else { continue };
        let chunk = Chunk::from_arrow_msg(&arrow).unwrap();
        if store.is_recording() && chunk.entity_path().to_string() == "/events" {
            let times = chunk.timelines().iter().find(|(name, _)| name.as_str() == "sim_time").map(|(_, c)| c.times_raw().to_vec()).unwrap();
            logged.extend(times);
        }
    }
    logged
}

/// The break at step 1001 (t = σ_c / (S_n v) = 0.01 s, within a step) on a run's last step:
/// the end of the run samples that step again, and the recording still logs it once.
#[test]
fn an_event_on_the_last_step_is_recorded_once() {
    let dir = common::fresh_dir("events-last-step");
    let mut scene = common::scene(&common::pull_scene(0.01001, "Rrd(file: \"run.rrd\", interval: 0.005), Particles(dir: \"dump\", events: [FirstBreak])"));
    scene.out_dir = dir.clone();
    let mut sim = Simulation::new(&scene).unwrap();
    sim.run_steps(scene.step_count(), |_| {}).unwrap();
    let happened = sim.world.resource::<EventLog>().happened(&EventSpec::FirstBreak).cloned().expect("the bond breaks");
    assert_eq!(happened.step, scene.step_count(), "the break is on the last step");
    sim.finish("pull").unwrap();
    assert_eq!(logged_events(&dir.join("run.rrd")), [(happened.time * 1e9).round() as i64]);
}

/// A bond pulled apart at v = 0.01 m/s breaks in tension when S_n v t reaches σ_c, at
/// t = σ_c / (S_n v) = 0.01 s: the FirstBreak event is at the step the broken-bond log
/// holds, and the dump it triggers shows the driven particle at 0.02 m + v t.
#[test]
fn the_first_break_is_placed_at_the_step_the_bond_breaks() {
    let dir = common::fresh_dir("events-break");
    let text = common::pull_scene(0.015, "Particles(dir: \"dump\", interval: 0.005, events: [FirstBreak])");
    let mut scene = common::scene(&text);
    scene.out_dir = dir.clone();
    let mut sim = Simulation::new(&scene).unwrap();
    sim.run_steps(scene.step_count(), |_| {}).unwrap();
    let happened = sim.world.resource::<EventLog>().happened(&EventSpec::FirstBreak).cloned().expect("the bond breaks");
    println!("first break at step {} (t = {} s): {}", happened.step, happened.time, happened.cause);
    assert!((happened.time - 0.01).abs() <= 1.0001e-5, "broke at {} s, expected 0.01 s within a step", happened.time);
    assert!(happened.cause.starts_with("bond 0–1 (\"weak\")") && happened.cause.ends_with("fails in Tension"), "{}", happened.cause);
    let broken = &sim.world.resource::<flexdem::bond::BrokenBonds>().0;
    assert_eq!(broken.len(), 1);
    assert!(common::rel(broken[0].time, happened.time) < 1e-12, "the log's time {} s, the event's {} s", broken[0].time, happened.time);

    let frame = dir.join("dump").join(format!("particles_{:09}.csv", happened.step));
    let mut csv = csv::Reader::from_path(&frame).unwrap_or_else(|e| panic!("{}: {e}", frame.display()));
    let x_col = csv.headers().unwrap().iter().position(|c| c == "x_m").unwrap();
    let x: Vec<f64> = csv.records().map(|r| r.unwrap()[x_col].parse().unwrap()).collect();
    assert!((x[1] - (0.02 + 0.01 * happened.time)).abs() < 1e-12, "the driven particle at {} m", x[1]);
    // The interval frames are there too (0, 5, 10, 15 ms), and the event's.
    let frames = std::fs::read_dir(dir.join("dump")).unwrap().filter(|f| f.as_ref().unwrap().file_name().to_string_lossy().ends_with(".csv")).count();
    assert_eq!(frames, 5);
}

/// `flexdem run` tells an event in its log when it happens (at the end of the 5 % of the run
/// it happened in, before the progress line), and lists every event at its end.
#[test]
fn the_run_tells_each_event_as_it_happens_and_at_its_end() {
    let dir = common::fresh_dir("events-cli");
    let file = dir.join("pull.ron");
    std::fs::write(&file, common::pull_scene(0.02, "Particles(dir: \"dump\", events: [FirstBreak]), Checkpoint()")).unwrap();
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_flexdem")).args(["run", file.to_str().unwrap(), "--out", dir.join("run").to_str().unwrap()]).output().unwrap();
    let (stderr, stdout) = (String::from_utf8_lossy(&out.stderr), String::from_utf8_lossy(&out.stdout));
    assert!(out.status.success(), "{stderr}");
    // The break at 0.01 s is told after the 50 % line's segment, before the 55 % line.
    let told = stderr.find("event: first bond break: t = ").unwrap_or_else(|| panic!("{stderr}"));
    let half = stderr.find(" 50 %  t = ").unwrap();
    let after = stderr.find(" 55 %  t = ").unwrap();
    assert!(half < told && told < after, "{stderr}");
    // At the step of σ_c / (S_n v) = 0.01 s (within one step), to the step.
    assert!(stdout.contains("first bond break: t = 0.010010 s (step 1001), bond 0–1"), "{stdout}");

    // Stopped after the break and resumed: the second part does not tell it again as new,
    // and its end still lists it.
    let (part, _) = common::flexdem(&["run", file.to_str().unwrap(), "--out", dir.join("parts").to_str().unwrap(), "--until", "0.015"]);
    assert_eq!(part, 0);
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_flexdem")).args(["run", file.to_str().unwrap(), "--out", dir.join("parts").to_str().unwrap(), "--resume"]).output().unwrap();
    let (stderr, stdout) = (String::from_utf8_lossy(&out.stderr), String::from_utf8_lossy(&out.stdout));
    assert!(out.status.success(), "{stderr}");
    assert!(!stderr.contains("event:"), "{stderr}");
    assert!(stdout.contains("first bond break: t = 0.010010 s (step 1001), bond 0–1"), "{stdout}");
}

/// An event naming a group that does not exist, an impact without a structure and a first
/// break in a scene without bonds are refused where they are written.
#[test]
fn bad_events_are_refused_where_they_are_written() {
    let scene = |events: &str| {
        format!(
            "(name: \"e\", solver: (dt: Fixed(1e-5), duration: 0.01),
              materials: [(name: \"rock\", density: 2500, shear_modulus: 1e9, poisson: 0.25)],
              interactions: [(between: (\"rock\", \"rock\"), friction: 0.3, restitution: 0.5)],
              generators: [(name: \"ball\", material: \"rock\", layout: List([(position: (0, 0, 1), radius: 0.05)]))],
              walls: [(name: \"floor\", material: \"rock\", shape: Plane(point: (0, 0, 0), normal: (0, 0, 1)))],
              outputs: [Particles(
                events: [{events}])])"
        )
    };
    let refused = |events: &str| flexdem::Scene::from_str("e.ron", &scene(events), std::path::Path::new(".")).err().expect("refused").to_string();
    let m = refused("Impact(group: \"rocks\", on: [\"floor\"])");
    assert!(m.contains("e.ron:7:") && m.contains("\"rocks\"") && m.contains("named generators: \"ball\""), "{m}");
    let m = refused("Impact(group: \"ball\", on: [\"flor\"])");
    assert!(m.contains("e.ron:7:") && m.contains("\"flor\"") && m.contains("walls: \"floor\""), "{m}");
    let m = refused("Impact(group: \"ball\", on: [])");
    assert!(m.contains("e.ron:7:") && m.contains("needs the structure"), "{m}");
    let m = refused("FirstBreak");
    assert!(m.contains("e.ron:7:") && m.contains("no bonds"), "{m}");
}

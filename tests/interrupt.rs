//! SIGINT (Ctrl-C) and SIGTERM stop a run at the end of its current step with complete
//! outputs: the CSV ends on a whole row at the step it stopped after, the summary and the
//! plots are written, the recording is closed (its stream footer is there, every message
//! decodes), and the exit code is 128 + the signal (130, 143).
#![cfg(feature = "record")]

mod common;
use flexdem::diagnostics::SeriesCsv;
use rerun::external::re_log_encoding::{Decodable, DecoderApp, StreamFooter};
use rerun::log::{Chunk, LogMsg};
use std::io::{BufRead, Read};
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

/// Spheres on a floor for far longer than the test waits, sampled and recorded every 1 ms.
const SCENE: &str = "(name: \"interrupt\", solver: (dt: Fixed(1e-5), duration: 1000, gravity: (0, 0, -9.81)),
  materials: [(name: \"rock\", density: 2500, shear_modulus: 1e8, poisson: 0.25)],
  interactions: [(between: (\"rock\", \"rock\"), friction: 0.3, restitution: 0.5)],
  generators: [(name: \"balls\", material: \"rock\", velocity: (1, 0, 0),
                layout: Lattice(radius: 0.05, origin: (0, 0, 0.2), spacing: (0.11, 0.11, 0.11), count: (3, 3, 3)))],
  walls: [(name: \"floor\", material: \"rock\", shape: Plane(point: (0, 0, 0), normal: (0, 0, 1)))],
  outputs: [Csv(file: \"series.csv\", interval: 0.001), Plots(dir: \"plots\"), Rrd(file: \"run.rrd\", interval: 0.001)])";

/// Starts a run, sends `signal` once it has printed its start line and run a little;
/// returns the exit code, the whole stderr and the run folder.
fn interrupted_run(name: &str, signal: i32) -> (Option<i32>, String, PathBuf) {
    let dir = common::fresh_dir(&format!("interrupt-{name}"));
    let scene = dir.join("scene.ron");
    std::fs::write(&scene, SCENE).unwrap();
    let out = dir.join("run");
    let mut child = Command::new(env!("CARGO_BIN_EXE_flexdem"))
        .args(["run", scene.to_str().unwrap(), "--out", out.to_str().unwrap()])
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let mut stderr = std::io::BufReader::new(child.stderr.take().unwrap());
    let mut text = String::new();
    while !text.contains("particles, dt") {
        assert!(stderr.read_line(&mut text).unwrap() > 0, "the run ended before starting:\n{text}");
    }
    std::thread::sleep(std::time::Duration::from_millis(300));
    // SAFETY: a plain kill(2) of our own child.
    assert_eq!(unsafe { libc::kill(child.id() as i32, signal) }, 0);
    stderr.read_to_string(&mut text).unwrap();
    let status = child.wait().unwrap();
    assert!(!text.contains("panicked"), "{text}");
    (status.code(), text, out)
}

/// The `t = …` of "stopped by SIGNAL after step N (t = …)".
fn stop_time(stderr: &str) -> f64 {
    let line = stderr.lines().find(|l| l.starts_with("stopped by")).unwrap_or_else(|| panic!("no stop message:\n{stderr}"));
    line.split("(t = ").nth(1).and_then(|s| s.split(' ').next()).and_then(|s| s.parse().ok()).unwrap_or_else(|| panic!("{line}"))
}

/// Particle frames of a recording, after checking that it was closed (its stream footer
/// ends the file) and that every message decodes.
fn recorded_frames(path: &Path) -> usize {
    let bytes = std::fs::read(path).unwrap();
    let footer = &bytes[bytes.len() - StreamFooter::ENCODED_SIZE_BYTES..];
    assert!(StreamFooter::from_rrd_bytes(footer).is_ok(), "the recording has no stream footer: it was not closed");
    let mut frames = 0;
    for msg in DecoderApp::decode_eager(std::io::BufReader::new(&bytes[..])).unwrap() {
        let LogMsg::ArrowMsg(_, arrow) = msg.expect("every message decodes") else { continue };
        let chunk = Chunk::from_arrow_msg(&arrow).unwrap();
        // Frames are on the timeline; the static annotation context is not one.
        if chunk.entity_path().to_string() == "/world/particles" && !chunk.is_static() {
            frames += chunk.num_rows();
        }
    }
    frames
}

/// Everything a stopped run must leave: its last row at the stop, as many frames as rows
/// (same interval, both at t = 0 and at the stop), a summary, the plots.
fn assert_complete_outputs(stderr: &str, out: &Path) {
    let csv_path = out.join("series.csv");
    let text = std::fs::read_to_string(&csv_path).unwrap();
    assert!(text.ends_with('\n'), "the CSV ends on a complete row");
    let csv = SeriesCsv::read(&csv_path).unwrap();
    let (first, last) = (csv.rows[0][0], csv.rows.last().unwrap()[0]);
    let stopped = stop_time(stderr);
    println!("{} rows from t = {first} to {last} s, stopped at {stopped} s", csv.rows.len());
    assert_eq!(first, 0.0);
    assert!(csv.rows.len() >= 3, "the run went on for a while: {} rows", csv.rows.len());
    assert!((last - stopped).abs() <= 1e-6 * stopped, "the last row is the state it stopped in: {last} vs {stopped}");
    let summary = std::fs::read_to_string(out.join("series.summary.ron")).unwrap();
    assert!(summary.contains(&format!("samples: {},", csv.rows.len())), "{summary}");
    // The kinetic energy's figure (both energies once the balls roll on the floor, the
    // translational alone before: where the run stopped decides).
    let figure = ["kinetic_energy_J.png", "kinetic_translational_J.png"].map(|f| out.join("plots").join(f)).into_iter().find(|f| f.exists());
    let png = std::fs::read(figure.expect("a figure of the kinetic energy")).unwrap();
    assert_eq!(&png[1..4], b"PNG");
    assert_eq!(recorded_frames(&out.join("run.rrd")), csv.rows.len(), "one frame per row");
    for file in ["series.csv", "series.summary.ron", "run.rrd"] {
        assert!(stderr.contains(&format!("wrote {}", out.join(file).display())), "it says it wrote {file}:\n{stderr}");
    }
}

#[test]
fn sigint_stops_the_run_with_complete_outputs_and_exit_130() {
    let (code, stderr, out) = interrupted_run("int", libc::SIGINT);
    println!("{stderr}");
    assert_eq!(code, Some(130), "{stderr}");
    assert_complete_outputs(&stderr, &out);
}

#[test]
fn sigterm_stops_the_run_with_complete_outputs_and_exit_143() {
    let (code, stderr, out) = interrupted_run("term", libc::SIGTERM);
    println!("{stderr}");
    assert_eq!(code, Some(143), "{stderr}");
    assert_complete_outputs(&stderr, &out);
}

#[test]
fn a_run_stopped_by_sigint_resumes_bit_for_bit_from_the_checkpoint_of_its_stop() {
    // The scene is long (2.7e9 particle-steps), so it writes checkpoints by default, and one
    // at the step a signal stops it.
    let (code, stderr, out) = interrupted_run("resume", libc::SIGINT);
    assert_eq!(code, Some(130), "{stderr}");
    let stopped = stop_time(&stderr);
    let checkpoints = flexdem::checkpoint::written(&out.join("checkpoints"));
    assert_eq!(checkpoints.len(), 1, "{stderr}");
    let (scene, until) = (out.parent().unwrap().join("scene.ron"), format!("{:.3}", stopped + 0.01));
    let run = |args: &[&str]| {
        let (code, stderr) = common::flexdem(args);
        assert_eq!(code, 0, "{args:?}:\n{stderr}");
        stderr
    };
    let resumed = run(&["run", scene.to_str().unwrap(), "--out", out.to_str().unwrap(), "--resume", "--until", &until]);
    assert!(resumed.contains("continuing from"), "{resumed}");
    let straight = out.parent().unwrap().join("straight");
    run(&["run", scene.to_str().unwrap(), "--out", straight.to_str().unwrap(), "--until", &until]);
    let read = |dir: &Path| std::fs::read(dir.join("series.csv")).unwrap();
    assert!(read(&out) == read(&straight), "the resumed series differ from the straight run's");
}

#[test]
fn a_continued_recording_opens_on_the_state_it_continues_from() {
    // Its earliest data on the sim_time timeline, particles and series alike, is the frame of
    // the checkpoint's instant: the viewer opens where the particles are.
    let dir = common::fresh_dir("interrupt-recording");
    let out = dir.join("run");
    let run = |args: &[&str]| {
        let (code, stderr) = common::flexdem(args);
        assert_eq!(code, 0, "{args:?}:\n{stderr}");
    };
    run(&["run", "tests/restart_net.ron", "--out", out.to_str().unwrap(), "--until", "0.25"]);
    run(&["run", "tests/restart_net.ron", "--out", out.to_str().unwrap(), "--resume"]);
    let first = flexdem::checkpoint::written(&out.join("checkpoints"))[0].clone();
    let restart = flexdem::checkpoint::Checkpoint::read(&first).unwrap().time;
    let stem = first.file_stem().unwrap().to_str().unwrap().to_owned();
    let bytes = std::fs::read(out.join(format!("run.from_{stem}.rrd"))).unwrap();
    let (mut earliest_frame, mut earliest_any) = (i64::MAX, i64::MAX);
    for msg in DecoderApp::decode_eager(std::io::BufReader::new(&bytes[..])).unwrap() {
        let LogMsg::ArrowMsg(_, arrow) = msg.unwrap() else { continue };
        let chunk = Chunk::from_arrow_msg(&arrow).unwrap();
        let Some(times) = chunk.timelines().iter().find(|(name, _)| name.as_str() == "sim_time").map(|(_, c)| c.times_raw().to_vec()) else { continue };
        let min = times.iter().copied().min().unwrap_or(i64::MAX);
        earliest_any = earliest_any.min(min);
        if chunk.entity_path().to_string() == "/world/particles" {
            earliest_frame = earliest_frame.min(min);
        }
    }
    let ns = (restart * 1e9).round() as i64;
    assert!((earliest_frame - ns).abs() <= 1, "first frame at {earliest_frame} ns, the checkpoint at {ns} ns");
    assert_eq!(earliest_any, earliest_frame, "nothing before the state it continues from");
    // Both files are one recording to the viewer: the continued part has the first's id.
    let ids = |bytes: &[u8]| {
        let mut ids: Vec<String> = DecoderApp::decode_eager(std::io::BufReader::new(bytes))
            .unwrap()
            .filter_map(|msg| match msg.unwrap() {
                LogMsg::ArrowMsg(store, _) if store.is_recording() => Some(store.recording_id().to_string()),
                _ => None,
            })
            .collect();
        ids.dedup();
        ids
    };
    let first_ids = ids(&std::fs::read(out.join("run.rrd")).unwrap());
    assert_eq!(first_ids.len(), 1, "{first_ids:?}");
    assert_eq!(ids(&bytes), first_ids, "the continued recording's id");
}

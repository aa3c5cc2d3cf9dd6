//! Checkpoint and restart: a run stopped at 0.2 s and continued from its checkpoint ends
//! bit for bit where the straight 0.4 s run ends (tests/restart_net.ron: a net tearing under
//! debris, a batch spawned before the checkpoint and one after, a moving wall, contact
//! moments, the energy ledger, a time mean). A scenario that differs in what shaped the
//! state is refused, naming the difference; one that only changes debris still to come is
//! accepted and ends as its own straight run.

mod common;
use common::*;
use std::path::{Path, PathBuf};

const SCENARIO: &str = "tests/restart_net.ron";

fn run(args: &[&str]) -> String {
    let (code, stderr) = flexdem(args);
    assert_eq!(code, 0, "{args:?}:\n{stderr}");
    stderr
}

fn out(dir: &Path, name: &str) -> String {
    dir.join(name).to_str().unwrap().to_owned()
}

/// The one checkpoint in `run`'s checkpoint folder.
fn checkpoint_of(run: &str) -> PathBuf {
    let files = flexdem::checkpoint::written(&Path::new(run).join("checkpoints"));
    assert_eq!(files.len(), 1, "{files:?}");
    files[0].clone()
}

fn same_file(a: &str, b: &str, file: &str) {
    let (x, y) = (std::fs::read(Path::new(a).join(file)).unwrap(), std::fs::read(Path::new(b).join(file)).unwrap());
    assert!(x == y, "{file} of {a} and {b} differ");
}

/// The two runs' last checkpoints hold the same state, piece by piece (but the dump
/// collection, which lists only the frames in each run's own folder, and the recording's
/// id, each run's own).
fn assert_same_end(a: &str, b: &str) {
    let read = |run: &str| flexdem::checkpoint::Checkpoint::read(&checkpoint_of(run)).unwrap();
    let (x, y) = (read(a), read(b));
    assert_eq!((x.step, x.time.to_bits()), (y.step, y.time.to_bits()));
    let names: Vec<&String> = x.sections.iter().map(|s| &s.0).collect();
    assert_eq!(names, y.sections.iter().map(|s| &s.0).collect::<Vec<_>>());
    for (p, q) in x.sections.iter().zip(&y.sections).filter(|(p, _)| !["dump.collections", "record.recording_id?"].contains(&p.0.as_str())) {
        assert!(p.1 == q.1, "the final states differ in {}", p.0);
    }
}

/// Times of the bonds broken in a run.
fn break_times(run: &str) -> Vec<f64> {
    let mut reader = csv::Reader::from_path(Path::new(run).join("broken_bonds.csv")).unwrap();
    reader.records().map(|r| r.unwrap()[0].parse().unwrap()).collect()
}

#[test]
fn a_run_continued_from_its_checkpoint_ends_bit_for_bit_as_the_straight_run() {
    let dir = fresh_dir("restart-bitwise");
    let (straight, first, second) = (out(&dir, "straight"), out(&dir, "first"), out(&dir, "second"));
    run(&["run", SCENARIO, "--out", &straight, "--threads", "1"]);
    run(&["run", SCENARIO, "--out", &first, "--threads", "1", "--until", "0.2"]);
    let checkpoint = checkpoint_of(&first);
    // On two threads: the continuation does not depend on the thread count either.
    let stderr = run(&["run", SCENARIO, "--out", &second, "--threads", "2", "--restart", checkpoint.to_str().unwrap()]);
    assert!(stderr.contains("continuing from") && stderr.contains("t = 0.2000"), "{stderr}");
    // The series from t = 0 (rows before the restart come from the checkpoint), the
    // broken-bond log, and the whole final state (the last step's checkpoint).
    same_file(&straight, &second, "series.csv");
    same_file(&straight, &second, "broken_bonds.csv");
    assert_same_end(&straight, &second);
    // What the test exercises across the restart: bonds break on both sides of it, and the
    // third batch (start 0.3 s) appears after it.
    let times = break_times(&straight);
    assert!(times.iter().any(|t| *t < 0.2) && times.iter().any(|t| *t > 0.2), "breaks at {times:?}");
    let state = flexdem::checkpoint::Checkpoint::read(&checkpoint_of(&straight)).unwrap();
    assert!(state.sections.iter().any(|s| s.0 == "bond.bonds") && state.sections.iter().any(|s| s.0 == "wall.offsets"));
    // The continuation's dump collection lists every frame of the straight run: those
    // before the checkpoint where the first part wrote them, by a relative path.
    let frames = |run: &str| {
        let dump = Path::new(run).join("dump");
        let text = std::fs::read_to_string(dump.join("particles.pvd")).unwrap();
        let entries: Vec<(String, String)> = text
            .lines()
            .filter(|l| l.contains("<DataSet"))
            .map(|l| {
                let attr = |name: &str| l.split(&format!("{name}=\"")).nth(1).unwrap().split('"').next().unwrap().to_owned();
                (attr("timestep"), attr("file"))
            })
            .collect();
        for (_, file) in &entries {
            assert!(dump.join(file).exists(), "{run}: {file} is listed but not there");
        }
        entries
    };
    let (all, continued) = (frames(&straight), frames(&second));
    println!("{continued:?}");
    assert_eq!(all.iter().map(|e| &e.0).collect::<Vec<_>>(), continued.iter().map(|e| &e.0).collect::<Vec<_>>(), "the same frames at the same times");
    assert!(continued.iter().any(|e| e.1.starts_with("../../first/dump/particles_")), "{continued:?}");
}

#[test]
fn resume_continues_an_interrupted_run_in_its_folder() {
    let dir = fresh_dir("restart-resume");
    let (straight, resumed) = (out(&dir, "straight"), out(&dir, "resumed"));
    run(&["run", SCENARIO, "--out", &straight]);
    run(&["run", SCENARIO, "--out", &resumed, "--until", "0.25"]);
    let stderr = run(&["run", SCENARIO, "--out", &resumed, "--resume"]);
    assert!(stderr.contains("t = 0.2500"), "{stderr}");
    same_file(&straight, &resumed, "series.csv");
    same_file(&straight, &resumed, "broken_bonds.csv");
    // The dump collection lists the frames of both parts; the first part's recording stays,
    // the second is its own file.
    same_file(&straight, &resumed, "dump/particles.pvd");
    assert!(Path::new(&resumed).join("run.rrd").exists());
    let second = flexdem::checkpoint::written(&Path::new(&resumed).join("checkpoints"))[0].file_stem().unwrap().to_str().unwrap().to_owned();
    assert!(Path::new(&resumed).join(format!("run.from_{second}.rrd")).exists(), "{second}");
}

/// The test scenario with `from` replaced by `to`, written into `dir`.
fn edited(dir: &Path, name: &str, from: &str, to: &str) -> String {
    let text = std::fs::read_to_string(SCENARIO).unwrap();
    assert!(text.contains(from), "{from}");
    let path = dir.join(name);
    std::fs::write(&path, text.replacen(from, to, 1)).unwrap();
    path.to_str().unwrap().to_owned()
}

#[test]
fn a_restart_with_other_state_shaping_settings_is_refused_naming_each_difference() {
    let dir = fresh_dir("restart-refused");
    let first = out(&dir, "first");
    run(&["run", SCENARIO, "--out", &first, "--until", "0.2"]);
    let checkpoint = checkpoint_of(&first);
    let refused = |scenario: &str| {
        let (code, stderr) = flexdem(&["run", scenario, "--out", &out(&dir, "refused"), "--restart", checkpoint.to_str().unwrap()]);
        assert_eq!(code, 2, "{stderr}");
        assert!(!dir.join("refused").exists(), "a refused restart writes nothing");
        stderr
    };
    let friction = edited(&dir, "friction.ron", "(between: (\"debris\", \"mesh\"),   friction: 0.5", "(between: (\"debris\", \"mesh\"),   friction: 0.4");
    let stderr = refused(&friction);
    assert!(stderr.contains("interactions[1]") && stderr.contains("friction: 0.5") && stderr.contains("friction: 0.4"), "{stderr}");
    // A generator that had started (the debris at t = 0).
    let started = edited(&dir, "started.ron", "count: 20", "count: 21");
    let stderr = refused(&started);
    assert!(stderr.contains("generators[1] (\"debris\", started)") && stderr.contains("count: 20"), "{stderr}");
    // Debris still to come listed first: the started generators' places, and their
    // particles' group numbers, would move.
    let moved = edited(&dir, "moved.ron", "    generators: [\n", "    generators: [\n        (name: \"early\", material: \"debris\", start_time: 0.35, layout: List([(position: (0.3, 0.3, 0.8), radius: 0.04)])),\n");
    let stderr = refused(&moved);
    assert!(stderr.contains("keep their place in the list") && stderr.contains("[0, 1, 2, 4]") && stderr.contains("[1, 2, 3, 5]"), "{stderr}");
    // The series of the Csv, whose rows the run continues.
    let series = edited(&dir, "series.ron", "            Mesh(group: \"mesh\"),\n", "");
    let stderr = refused(&series);
    assert!(stderr.contains("outputs: Csv: the series differ"), "{stderr}");
    // Without its recording, or with one the checkpoint's run did not have: outputs may change.
    let no_recording = edited(&dir, "no_recording.ron", "        Rrd(file: \"run.rrd\", interval: 0.05),\n", "");
    let (code, stderr) = flexdem(&["run", &no_recording, "--out", &out(&dir, "no_recording"), "--until", "0.25", "--restart", checkpoint.to_str().unwrap()]);
    assert_eq!(code, 0, "{stderr}");
    let plain = out(&dir, "plain");
    run(&["run", &no_recording, "--out", &plain, "--until", "0.2"]);
    let (code, stderr) = flexdem(&["run", SCENARIO, "--out", &out(&dir, "recording_added"), "--until", "0.25", "--restart", checkpoint_of(&plain).to_str().unwrap()]);
    assert_eq!(code, 0, "{stderr}");
    // Up to a time the checkpoint has passed: nothing would run, yet it would say "done".
    let (code, stderr) = flexdem(&["run", SCENARIO, "--out", &out(&dir, "refused"), "--until", "0.1", "--restart", checkpoint.to_str().unwrap()]);
    assert!(code == 2 && stderr.contains("nothing is left to run"), "{stderr}");
    // Into the folder that holds the checkpoint, which the run would empty.
    let (code, stderr) = flexdem(&["run", SCENARIO, "--out", &first, "--restart", checkpoint.to_str().unwrap()]);
    assert!(code == 2 && stderr.contains("inside the run folder") && checkpoint.exists(), "{stderr}");
    // Not a checkpoint, and a damaged one.
    let bogus = dir.join("bogus.checkpoint");
    std::fs::write(&bogus, "not a checkpoint").unwrap();
    let (code, stderr) = flexdem(&["run", SCENARIO, "--out", &out(&dir, "refused"), "--restart", bogus.to_str().unwrap()]);
    assert!(code == 2 && stderr.contains("is not a flexdem checkpoint"), "{stderr}");
    let bytes = std::fs::read(&checkpoint).unwrap();
    let cut = dir.join("cut.checkpoint");
    std::fs::write(&cut, &bytes[..bytes.len() / 2]).unwrap();
    let (code, stderr) = flexdem(&["run", SCENARIO, "--out", &out(&dir, "refused"), "--restart", cut.to_str().unwrap()]);
    assert!(code == 2 && stderr.contains("is damaged"), "{stderr}");
}

#[test]
fn other_debris_still_to_come_continue_a_settled_state_as_their_own_straight_run() {
    // The study's use: settle once, then release different debris from the same state.
    let dir = fresh_dir("restart-other-debris");
    let (first, straight, second) = (out(&dir, "first"), out(&dir, "straight"), out(&dir, "second"));
    run(&["run", SCENARIO, "--out", &first, "--until", "0.2"]);
    let other = edited(&dir, "other.ron", "count: 10, min: (0.1, 0.1, 0.5), max: (0.5, 0.5, 0.8), seed: 3", "count: 6, min: (0.1, 0.1, 0.5), max: (0.5, 0.5, 0.8), seed: 4");
    run(&["run", &other, "--out", &straight]);
    run(&["run", &other, "--out", &second, "--restart", checkpoint_of(&first).to_str().unwrap()]);
    same_file(&straight, &second, "series.csv");
    assert_same_end(&straight, &second);
}

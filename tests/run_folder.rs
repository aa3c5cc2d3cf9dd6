//! The run folder of `flexdem run`: it keeps a copy of the scenario and a run.log; an
//! earlier run's folder is replaced with a warning (no stale file survives); a folder that
//! flexdem did not write is refused and left untouched.

mod common;
use common::*;

const SCENARIO: &str = "scenarios/first.ron";

#[test]
fn a_run_keeps_its_scenario_and_a_log() {
    let dir = fresh_dir("run-folder-log");
    let out = dir.join("run");
    let (code, stderr) = flexdem(&["run", SCENARIO, "--out", out.to_str().unwrap(), "--steps", "200"]);
    assert_eq!(code, 0, "{stderr}");
    assert_eq!(std::fs::read(out.join("scenario.ron")).unwrap(), std::fs::read(SCENARIO).unwrap(), "the copy is the file");
    let log = std::fs::read_to_string(out.join("run.log")).unwrap();
    println!("{log}");
    for needle in ["flexdem 0.", "(commit ", "command: ", "scenario: first", "threads: ", "dt: ", "steps: 200", "steps run: 200", "wall time: ", "exit: done", "series.csv"] {
        assert!(log.contains(needle), "run.log lacks {needle:?}:\n{log}");
    }
}

#[test]
fn an_earlier_run_is_replaced_with_a_warning() {
    let dir = fresh_dir("run-folder-replace");
    let out = dir.join("run");
    let args = ["run", SCENARIO, "--out", out.to_str().unwrap(), "--steps", "100"];
    assert_eq!(flexdem(&args).0, 0);
    std::fs::write(out.join("particles_stale.csv"), "an earlier run's frame").unwrap();
    let (code, stderr) = flexdem(&args);
    assert_eq!(code, 0, "{stderr}");
    assert!(stderr.contains("held an earlier run") && stderr.contains("replaced"), "no warning:\n{stderr}");
    assert!(!out.join("particles_stale.csv").exists(), "a stale file survived the new run");
    assert!(out.join("run.log").exists());
}

#[test]
fn a_folder_flexdem_did_not_write_is_refused_and_left_alone() {
    let dir = fresh_dir("run-folder-foreign");
    std::fs::write(dir.join("thesis.tex"), "months of work").unwrap();
    let (code, stderr) = flexdem(&["run", SCENARIO, "--out", dir.to_str().unwrap(), "--steps", "10"]);
    assert_eq!(code, 2, "{stderr}");
    assert!(stderr.contains("not a flexdem run") && stderr.contains("--out"), "unclear refusal:\n{stderr}");
    assert_eq!(std::fs::read_to_string(dir.join("thesis.tex")).unwrap(), "months of work");
    assert_eq!(std::fs::read_dir(&dir).unwrap().count(), 1, "nothing was written");
}

/// Running the copy an earlier run kept (`runs/<name>/scenario.ron`) replaces that run's
/// folder, the copy in it included, and keeps the scenario. Before, the folder was emptied
/// first and the copy could no longer be read: the run stopped after deleting it.
#[test]
fn the_scenario_copy_of_an_earlier_run_runs_again() {
    let dir = fresh_dir("run-folder-rerun");
    let text = std::fs::read_to_string(SCENARIO).unwrap().replace("name: \"first\"", "name: \"rerun\"");
    let first = dir.join("first.ron");
    std::fs::write(&first, &text).unwrap();
    let out = dir.join("runs").join("rerun");
    let run_in = |scenario: &std::path::Path| {
        let status = std::process::Command::new(env!("CARGO_BIN_EXE_flexdem"))
            .args(["run", scenario.to_str().unwrap(), "--steps", "100"])
            .current_dir(&dir)
            .output()
            .unwrap();
        (status.status.code(), String::from_utf8_lossy(&status.stderr).to_string())
    };
    assert_eq!(run_in(&first).0, Some(0));
    let (code, stderr) = run_in(&out.join("scenario.ron"));
    assert_eq!(code, Some(0), "{stderr}");
    assert_eq!(std::fs::read_to_string(out.join("scenario.ron")).unwrap(), text, "the copy survives its own re-run");
}

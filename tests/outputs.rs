//! No lost output: every output file is created before the first step (an unwritable run
//! folder is exit 2 before anything runs), `flexdem check` leaves an earlier run's files
//! as they are, a write that fails mid-run stops the run with its CSV cut at a row boundary,
//! and the series start at t = 0 and end at the run's last step.

mod common;
use flexdem::diagnostics::SeriesCsv;
use std::path::Path;
use std::process::Command;

/// Spheres launched sideways over a floor for `duration` s, with the given outputs.
fn scenario(duration: f64, outputs: &str) -> String {
    format!(
        "(name: \"outputs\", solver: (dt: Fixed(1e-5), duration: {duration}, gravity: (0, 0, -9.81)),
          materials: [(name: \"rock\", density: 2500, shear_modulus: 1e8, poisson: 0.25)],
          interactions: [(between: (\"rock\", \"rock\"), friction: 0.3, restitution: 0.5)],
          generators: [(name: \"balls\", material: \"rock\", velocity: (1, 0, 0),
                        layout: Lattice(radius: 0.05, origin: (0, 0, 0.2), spacing: (0.11, 0.11, 0.11), count: (2, 2, 2)))],
          walls: [(name: \"floor\", material: \"rock\", shape: Plane(point: (0, 0, 0), normal: (0, 0, 1)))],
          outputs: [{outputs}])"
    )
}

/// Writes a scenario file into `dir`; returns its path.
fn write_scenario(dir: &Path, text: &str) -> String {
    let path = dir.join("scene.ron");
    std::fs::write(&path, text).unwrap();
    path.to_str().unwrap().to_owned()
}

/// A CSV-only scene whose `--out` lies under a regular file (a folder that can never be
/// created, even as root): exit 2 before any step, the message naming the path. Before,
/// the CSV was opened at the first row: the run went to its end, exited 0, saved nothing.
#[test]
fn an_output_folder_that_cannot_be_created_stops_the_run_before_its_first_step() {
    let dir = common::fresh_dir("outputs-unwritable");
    let scene = write_scenario(&dir, &scenario(0.01, "Csv(file: \"series.csv\", interval: 0.001), Plots(dir: \"plots\")"));
    let blocker = dir.join("a_file");
    std::fs::write(&blocker, "not a folder").unwrap();
    let out = blocker.join("run");
    let (code, stderr) = common::flexdem(&["run", &scene, "--out", out.to_str().unwrap()]);
    println!("{stderr}");
    assert_eq!(code, 2, "exit 2 for an output that cannot be created:\n{stderr}");
    assert!(stderr.contains(&out.display().to_string()), "the message names the path:\n{stderr}");
    assert!(!stderr.contains("particles, dt"), "no step ran (the start line is printed once the outputs are open):\n{stderr}");
}

/// `flexdem check` builds the whole simulation but opens no output: an earlier run's
/// recording, series and summary keep their bytes. Before, check truncated run.rrd.
#[test]
fn check_leaves_an_earlier_runs_files_untouched() {
    let dir = common::fresh_dir("outputs-check");
    let scene = write_scenario(
        &dir,
        &scenario(0.01, "Csv(file: \"series.csv\", interval: 0.001), Plots(dir: \"plots\"), Rrd(file: \"run.rrd\", interval: 0.001)"),
    );
    // `check` has no --out: the run folder is runs/<name> under the working directory.
    let run = dir.join("runs/outputs");
    std::fs::create_dir_all(&run).unwrap();
    let earlier = [("run.rrd", "an earlier recording"), ("series.csv", "time_s\n1\n"), ("series.summary.ron", "(samples: 1)\n")];
    for (file, text) in earlier {
        std::fs::write(run.join(file), text).unwrap();
    }
    let out = Command::new(env!("CARGO_BIN_EXE_flexdem")).args(["check", &scene]).current_dir(&dir).output().unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(0), "{stderr}");
    for (file, text) in earlier {
        assert_eq!(std::fs::read_to_string(run.join(file)).unwrap(), text, "check changed {file}");
    }
    assert!(!run.join("plots").exists(), "check created the plot folder");
}

/// The CLI with a file-size limit on the process (RLIMIT_FSIZE, as a full disk: a write
/// past it fails with EFBIG instead of raising SIGXFSZ, which is ignored). Returns the exit
/// code and stderr.
fn run_with_file_size_limit(args: &[&str], limit: u64) -> (Option<i32>, String) {
    use std::os::unix::process::CommandExt;
    let mut command = Command::new(env!("CARGO_BIN_EXE_flexdem"));
    command.args(args);
    // SAFETY: only async-signal-safe calls (signal, setrlimit) between fork and exec.
    unsafe {
        command.pre_exec(move || {
            libc::signal(libc::SIGXFSZ, libc::SIG_IGN);
            let limit = libc::rlimit { rlim_cur: limit, rlim_max: limit };
            if libc::setrlimit(libc::RLIMIT_FSIZE, &limit) != 0 {
                return Err(std::io::Error::last_os_error());
            }
            Ok(())
        });
    }
    let out = command.output().unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr).to_string();
    assert!(!stderr.contains("panicked"), "{args:?} panicked:\n{stderr}");
    (out.status.code(), stderr)
}

/// A run whose CSV can hold only ~25 of its 201 rows: the run stops at the failed write,
/// non-zero, with a message naming the file; the CSV ends on a complete row (the row that
/// did not fit is cut away, not left half-written) and reads back; the summary holds what
/// the CSV holds. Before, a warning switched the series off and the run went on, exit 0.
#[test]
fn a_write_error_mid_run_stops_it_and_leaves_the_csv_at_a_row_boundary() {
    let dir = common::fresh_dir("outputs-write-error");
    let scene = write_scenario(&dir, &scenario(0.2, "Csv(file: \"series.csv\", interval: 0.001)"));
    let out = dir.join("run");
    // Rows are ~75 bytes: a limit not on a row boundary makes the failing row half-fit.
    let (code, stderr) = run_with_file_size_limit(&["run", &scene, "--out", out.to_str().unwrap()], 2000);
    println!("{stderr}");
    let csv_path = out.join("series.csv");
    assert!(code.is_some_and(|c| c != 0), "a failed write is a non-zero exit, got {code:?}:\n{stderr}");
    assert!(stderr.contains(&format!("cannot write {}", csv_path.display())), "the message names the file:\n{stderr}");
    assert!(!stderr.contains("done:"), "the run stopped:\n{stderr}");
    let text = std::fs::read_to_string(&csv_path).unwrap();
    assert!(text.ends_with('\n'), "the CSV ends on a complete row: …{:?}", &text[text.len().saturating_sub(80)..]);
    let csv = SeriesCsv::read(&csv_path).unwrap();
    assert!(csv.rows.len() >= 10 && csv.rows.len() < 201, "rows up to the failure: {}", csv.rows.len());
    let summary = std::fs::read_to_string(out.join("series.summary.ron")).unwrap();
    assert!(summary.contains(&format!("samples: {},", csv.rows.len())), "the summary counts the CSV's rows:\n{summary}");
}

/// The first row is the state at t = 0 (before the first step): eight 0.05 m rock spheres at
/// 1 m/s hold ½ m v² each, m = 2500 · 4/3 π r³. A run shorter than one interval (10 steps,
/// interval 100) writes that row and its last one, at t = 10 dt. Before, the first row was
/// at t = interval and such a run wrote no CSV at all.
#[test]
fn the_series_start_at_t0_and_a_run_shorter_than_an_interval_writes_its_first_and_last_rows() {
    let dir = common::fresh_dir("outputs-t0");
    let scene = write_scenario(&dir, &scenario(0.01, "Csv(file: \"series.csv\", interval: 0.001)"));
    let out = dir.join("run");
    let (code, stderr) = common::flexdem(&["run", &scene, "--out", out.to_str().unwrap(), "--steps", "10"]);
    assert_eq!(code, 0, "{stderr}");
    let csv = SeriesCsv::read(&out.join("series.csv")).unwrap();
    let times: Vec<f64> = csv.rows.iter().map(|r| r[0]).collect();
    assert_eq!(times.len(), 2, "the t = 0 and the last row: {times:?}");
    assert_eq!(times[0], 0.0);
    assert!((times[1] - 1e-4).abs() < 1e-12, "the last row at 10 dt: {times:?}");
    let kinetic = csv.column("kinetic_translational_J").unwrap();
    let m = 2500.0 * 4.0 / 3.0 * std::f64::consts::PI * 0.05f64.powi(3);
    let expected = 8.0 * 0.5 * m * 1.0;
    assert!((csv.rows[0][kinetic] / expected - 1.0).abs() < 1e-9, "E_k(0) = {} J, expected {expected} J", csv.rows[0][kinetic]);
}

/// `run --until T` stops at the simulated time T (the series end there, the progress lines
/// say t / T), and a T past the scenario's duration is refused before anything runs.
#[test]
fn run_until_stops_at_the_given_time() {
    let dir = common::fresh_dir("outputs-until");
    let scene = write_scenario(&dir, &scenario(0.01, "Csv(file: \"series.csv\", interval: 0.001)"));
    let out = dir.join("run");
    let (code, stderr) = common::flexdem(&["run", &scene, "--out", out.to_str().unwrap(), "--until", "0.004"]);
    assert_eq!(code, 0, "{stderr}");
    let csv = SeriesCsv::read(&out.join("series.csv")).unwrap();
    let last = csv.rows.last().unwrap()[0];
    assert!((last - 0.004).abs() < 1e-12, "the series end at 0.004 s: {last}");
    assert!(stderr.contains("100 %  t = 4.0000e-3 / 4.0000e-3 s"), "{stderr}");
    let (code, stderr) = common::flexdem(&["run", &scene, "--out", out.to_str().unwrap(), "--until", "0.02"]);
    assert_eq!(code, 2, "{stderr}");
    assert!(stderr.contains("--until 0.02 s") && stderr.contains("duration (0.01 s"), "{stderr}");
}

/// Without a terminal the run logs a progress line every 5 % with t / T, the kinetic energy
/// and the contacts, and for a bonded scene a second line with the bonds, the largest
/// tension and the broken ones; every line fits 80 columns.
#[test]
fn the_progress_lines_name_the_bonds_and_fit_80_columns() {
    let out = common::fresh_dir("outputs-progress").join("run");
    let (code, stderr) = common::flexdem(&["run", "scenarios/net_catch.ron", "--out", out.to_str().unwrap(), "--steps", "2000"]);
    assert_eq!(code, 0, "{stderr}");
    let progress: Vec<&str> = stderr.lines().filter(|l| l.contains("s to go")).collect();
    let bonds: Vec<&str> = stderr.lines().filter(|l| l.contains("bonds, largest tension")).collect();
    println!("{}\n{}", progress[0], bonds[0]);
    assert_eq!(progress.len(), 20, "a line every 5 %:\n{stderr}");
    assert_eq!(bonds.len(), 20, "each with its bond line:\n{stderr}");
    assert!(bonds.iter().all(|l| l.contains(" 0 broken")), "nothing breaks in 2000 steps");
    for l in progress.iter().chain(&bonds) {
        assert!(l.chars().count() <= 80, "{} columns: {l}", l.chars().count());
    }
}

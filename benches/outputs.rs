//! What outputs cost: slope10k (10,000 spheres, 2 threads) with no outputs, with the CSV
//! diagnostics the study uses (sampled every 10 ms), and with those plus a Rerun recording
//! every 10 ms of simulated time. Each configuration runs twice, interleaved, because this
//! machine is noisy; compare the ratios. `FLEXDEM_BENCH_STEPS=N` shortens the runs
//! (default 20,000 steps = 0.4 s simulated, 40 samples and 40 frames).

use flexdem::scenario::{OutputSpec, SeriesSpec};
use flexdem::{Scene, Simulation};
use std::path::Path;
use std::time::Instant;

fn configuration(outputs: &str) -> Scene {
    let debris = || "debris".to_owned();
    let csv = OutputSpec::Csv {
        file: "series.csv".to_owned(),
        interval: 0.01,
        span: None,
        series: vec![
            SeriesSpec::Kinetic { group: debris(), impact: vec!["end".to_owned()] },
            SeriesSpec::Front { group: debris(), direction: glam::DVec3::X },
            SeriesSpec::DeadZone { group: debris(), min: glam::DVec3::new(8.0, 0.0, 0.0), max: glam::DVec3::new(12.0, 4.3, 5.0), rest_speed: 0.1 },
            SeriesSpec::Force { name: "end".to_owned(), group: debris(), on: vec!["end".to_owned()], normal: glam::DVec3::X, area_cell: Some(0.2) },
        ],
        means: vec![],
    };
    let rrd = OutputSpec::Rrd { file: "run.rrd".to_owned(), interval: 0.01, max_speed: None, max_tension: None };
    let outputs_of = match outputs {
        "none" => vec![],
        "csv" => vec![csv],
        _ => vec![csv, rrd],
    };
    let mut scene = Scene::load_edited(Path::new("scenarios/slope10k.ron"), |s| s.outputs = outputs_of).unwrap_or_else(|e| panic!("{e}"));
    scene.out_dir = std::env::temp_dir().join(format!("flexdem-bench-outputs-{outputs}"));
    scene
}

fn main() {
    let base = Scene::load(Path::new("scenarios/slope10k.ron")).unwrap_or_else(|e| panic!("{e}"));
    let steps: u64 = std::env::var("FLEXDEM_BENCH_STEPS").ok().and_then(|s| s.parse().ok()).unwrap_or(base.step_count());
    let n = base.particle_count() as f64;
    let pool = rayon::ThreadPoolBuilder::new().num_threads(2).build().unwrap();
    let kinds = ["none", "csv", "csv+rrd"];
    let mut rates = vec![Vec::new(); kinds.len()];
    for _round in 0..2 {
        for (k, kind) in kinds.iter().enumerate() {
            let scene = configuration(kind);
            let rate = pool.install(|| {
                let mut sim = Simulation::new(&scene).unwrap();
                let start = Instant::now();
                sim.run_steps(steps, |_| {}).unwrap();
                sim.finish("slope10k").unwrap();
                n * steps as f64 / start.elapsed().as_secs_f64()
            });
            println!("slope10k, 2 threads, outputs {kind:<8} {:>6.2} M particle-steps/s", rate / 1e6);
            rates[k].push(rate);
        }
    }
    let best = |k: usize| rates[k].iter().copied().fold(0.0, f64::max);
    for k in 1..kinds.len() {
        println!("outputs {:<8} cost {:+.1} % of the step rate (best of 2 against best of 2)", kinds[k], 100.0 * (1.0 - best(k) / best(0)));
    }
}

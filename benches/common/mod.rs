//! Shared benchmark driver: run a scenario on 1 and 2 threads, report particle-steps/s.

use flexdem::diagnostics::{bond_sample, global_sample};
use flexdem::{Scene, Simulation};
use std::path::Path;
use std::time::Instant;

/// Runs `scenario` (outputs off) for its duration, or `FLEXDEM_BENCH_STEPS` steps, on 1 and
/// 2 threads, and prints the throughput and the final state's main figures.
pub fn throughput(scenario: &str) {
    let scene = Scene::load(Path::new(scenario)).unwrap_or_else(|e| panic!("{e}"));
    let steps = scene.step_count();
    throughput_of(scene, steps);
}

/// [`throughput`] of a scene already loaded, `steps` steps unless `FLEXDEM_BENCH_STEPS` says.
pub fn throughput_of(mut scene: Scene, steps: u64) {
    scene.drop_outputs();
    let name = scene.name.clone();
    let steps: u64 = std::env::var("FLEXDEM_BENCH_STEPS").ok().and_then(|s| s.parse().ok()).unwrap_or(steps);
    let n = scene.particle_count() as f64;
    let mut rates = Vec::new();
    for threads in [1, 2] {
        let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
        let (rate, summary) = pool.install(|| {
            let mut sim = Simulation::new(&scene).unwrap();
            let start = Instant::now();
            sim.run_steps(steps, |_| {}).unwrap();
            let wall = start.elapsed().as_secs_f64();
            let list = sim.world.get_resource::<flexdem::broad_phase::NeighborList>().map(|l| (l.generation, l.pairs.len()));
            let s = global_sample(&mut sim.world);
            let mut summary = format!(
                "E_kin trans {:.4e} J, rot {:.4e} J, {} contacts",
                s.kinetic_translational, s.kinetic_rotational, s.contacts
            );
            if let Some((rebuilds, pairs)) = list {
                summary += &format!(", {rebuilds} list rebuilds, {pairs} listed pairs");
            }
            if let Some((bonds, broken, tension)) = bond_sample(&mut sim.world) {
                summary += &format!(", {bonds} bonds ({broken} broken), max tension {tension:.4e} N");
            }
            (n * steps as f64 / wall, summary)
        });
        println!("{name}  {threads} thread(s): {:>6.2} M particle-steps/s  ({steps} steps; {summary})", rate / 1e6);
        rates.push(rate);
    }
    println!("{name}  2-thread speed-up: {:.2}", rates[1] / rates[0]);
}

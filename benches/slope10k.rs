//! Throughput of the reference scene `scenarios/slope10k.ron` (10,000 spheres flowing down
//! a 40° slope, 20,000 steps) on 1 and 2 threads, in particle-steps per second.
//!
//! `cargo bench --bench slope10k` runs the whole scene; `FLEXDEM_BENCH_STEPS=N` shortens it.
//! Outputs are switched off so that only the step is measured. The final kinetic energies are
//! printed as the physical cross-check against YADE, LAMMPS and LIGGGHTS.

use flexdem::diagnostics::global_sample;
use flexdem::{Scene, Simulation};
use std::path::Path;
use std::time::Instant;

fn main() {
    let mut scene = Scene::load(Path::new("scenarios/slope10k.ron")).unwrap_or_else(|e| panic!("{e}"));
    scene.scenario.outputs.clear();
    let steps: u64 = std::env::var("FLEXDEM_BENCH_STEPS").ok().and_then(|s| s.parse().ok()).unwrap_or(scene.step_count());
    let n = scene.particle_count() as f64;
    let mut rates = Vec::new();
    for threads in [1, 2] {
        let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
        let (rate, sample, rebuilds) = pool.install(|| {
            let mut sim = Simulation::new(&scene).unwrap();
            let start = Instant::now();
            sim.run_steps(steps, |_| {}).unwrap();
            let wall = start.elapsed().as_secs_f64();
            let list = sim.world.resource::<flexdem::broad_phase::NeighborList>();
            let rebuilds = (list.generation, list.pairs.len());
            (n * steps as f64 / wall, global_sample(&mut sim.world), rebuilds)
        });
        println!(
            "slope10k  {threads} thread(s): {:>6.2} M particle-steps/s   ({steps} steps, {} list rebuilds, {} listed pairs, E_kin trans {:.4e} J, rot {:.4e} J, {} contacts)",
            rate / 1e6,
            rebuilds.0,
            rebuilds.1,
            sample.kinetic_translational,
            sample.kinetic_rotational,
            sample.contacts
        );
        rates.push(rate);
    }
    println!("slope10k  2-thread speed-up: {:.2}", rates[1] / rates[0]);
}

//! `flexdem check`: what a scenario would run, without running it or touching a file.

use flexdem::{Scene, Simulation};
use std::process::ExitCode;

pub fn check(scene: &Scene) -> ExitCode {
    // Built only: no output is opened, an earlier run's files stay as they are.
    let sim = match Simulation::build(scene) {
        Ok(sim) => sim,
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::from(2);
        }
    };
    println!("scenario   {}", scene.name);
    println!("particles  {}   walls {}", scene.particle_count(), scene.walls.len());
    println!("Rayleigh   {:.4e} s (smallest over particle kinds)", scene.rayleigh_dt);
    for plugin in &scene.plugins {
        if let Some(bound) = plugin.step_bound() {
            let set_by = bound.particle.map(|p| format!(", set by particle {p}")).unwrap_or_default();
            println!("{:<10} {:.4e} s ({} limit{set_by})", plugin.name(), bound.dt, bound.what);
        }
    }
    println!(
        "time step  {:.4e} s = {:.1} % of the binding {} limit; {} steps for {} s",
        scene.dt,
        100.0 * scene.dt / scene.binding.dt,
        scene.binding.what,
        scene.step_count(),
        scene.duration
    );
    if !scene.walls.is_empty() {
        println!("\nwalls (the side facing the particles)");
        for wall in &scene.walls {
            let removed = wall.remove_at.map(|t| format!("; removed at t = {t} s")).unwrap_or_default();
            println!("  {:<18} {}{removed}", wall.name, flexdem::wall::describe_side(&wall.shape));
        }
    }
    println!("\nplugins");
    for (name, reason) in &sim.enabled {
        println!("  {name:<18} {reason}");
    }
    match &scene.checkpoints {
        Some(plan) => println!("\ncheckpoints  {}", plan.describe(scene.dt)),
        None => println!("\ncheckpoints  none (no Checkpoint output; the run is short)"),
    }
    println!("\nsystems, in step order");
    for (k, name) in sim.system_names().iter().enumerate() {
        println!("  {:>2}. {name}", k + 1);
    }
    ExitCode::SUCCESS
}

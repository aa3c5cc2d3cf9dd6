//! Whether a scenario may continue a checkpoint: everything that shaped the saved state must
//! be the same. What may differ: `solver.duration` and `solver.threads`, the `outputs`, and
//! the generators that had not started by the checkpoint's time (other debris, released onto
//! a structure that settled once). Everything else is compared field by field; each
//! difference is named with both values.

use super::{load_file, parse_str, Scenario};
use crate::spawn::config::GeneratorSpec;
use crate::checkpoint::Checkpoint;
use std::path::Path;
use std::fmt::Debug;

/// The first line where two pretty-printed values differ: `(saved, new)`.
fn first_difference(saved: &impl Debug, new: &impl Debug) -> Option<(String, String)> {
    let (a, b) = (format!("{saved:#?}"), format!("{new:#?}"));
    if a == b {
        return None;
    }
    let (mut la, mut lb) = (a.lines(), b.lines());
    loop {
        match (la.next(), lb.next()) {
            (Some(x), Some(y)) if x == y => continue,
            (x, y) => return Some((x.unwrap_or("(nothing)").trim().to_owned(), y.unwrap_or("(nothing)").trim().to_owned())),
        }
    }
}

fn compare(out: &mut Vec<String>, what: &str, saved: &impl Debug, new: &impl Debug) {
    if let Some((a, b)) = first_difference(saved, new) {
        out.push(format!("{what}: the checkpoint's scenario has `{a}`, this one `{b}`"));
    }
}

/// A list compared item by item (named by `name` where it has one).
fn compare_list<T: Debug>(out: &mut Vec<String>, what: &str, saved: &[T], new: &[T], name: impl Fn(&T) -> Option<String>) {
    if saved.len() != new.len() {
        out.push(format!("{what}: the checkpoint's scenario has {} entries, this one {}", saved.len(), new.len()));
        return;
    }
    for (k, (a, b)) in saved.iter().zip(new).enumerate() {
        let label = name(a).map_or_else(|| format!("{what}[{k}]"), |n| format!("{what}[{k}] (\"{n}\")"));
        compare(out, &label, a, b);
    }
}

/// What differs between the checkpoint's scenario and the one that continues it (empty: it
/// may). `time` and `dt` are the checkpoint's: a generator started if its particles were
/// spawned by then.
pub fn differences(saved: &Scenario, new: &Scenario, time: f64, dt: f64) -> Vec<String> {
    let mut out = Vec::new();
    let mut solver = saved.solver.clone();
    (solver.duration, solver.threads) = (new.solver.duration, new.solver.threads);
    compare(&mut out, "solver", &solver, &new.solver);
    compare_list(&mut out, "materials", &saved.materials, &new.materials, |m| Some(m.name.clone()));
    compare_list(&mut out, "interactions", &saved.interactions, &new.interactions, |_| None);
    compare_list(&mut out, "bond_types", &saved.bond_types, &new.bond_types, |b| Some(b.name.clone()));
    compare_list(&mut out, "auto_bonds", &saved.auto_bonds, &new.auto_bonds, |_| None);
    compare_list(&mut out, "walls", &saved.walls, &new.walls, |w| w.name.clone());
    compare_list(&mut out, "dissipators", &saved.dissipators, &new.dissipators, |_| None);
    started_generators(&mut out, saved, new, time, dt);
    out
}

/// Whether something due at `at` (a generator's start, an auto-bonding rule's time) had
/// happened by a checkpoint at `time` with step `dt`: its last step began at time − dt and
/// took what was due by then, as the spawn and the bond formation do (`at ≤ t + 1e-12` at
/// a step's start).
fn due_by(at: f64, time: f64, dt: f64) -> bool {
    at <= time - dt + 1e-12
}

/// Whether a generator's particles were spawned by a checkpoint at `time` with step `dt`.
fn started(g: &GeneratorSpec, time: f64, dt: f64) -> bool {
    due_by(g.start_time, time, dt)
}

/// The generators that had started by the checkpoint (time, dt): the same, at the same
/// places in the list (their particles' group numbers follow it).
fn started_generators(out: &mut Vec<String>, saved: &Scenario, new: &Scenario, time: f64, dt: f64) {
    let spawned = |list: &[GeneratorSpec]| -> Vec<(usize, GeneratorSpec)> {
        list.iter().enumerate().filter(|(_, g)| started(g, time, dt)).map(|(k, g)| (k, g.clone())).collect()
    };
    let (a, b) = (spawned(&saved.generators), spawned(&new.generators));
    let places = |l: &[(usize, GeneratorSpec)]| l.iter().map(|g| g.0).collect::<Vec<_>>();
    if places(&a) != places(&b) {
        out.push(format!(
            "generators: those that had started by t = {time:.6} s are the entries {:?} of the checkpoint's scenario, {:?} of this one: they keep their place in the list (their particles' group numbers follow it)",
            places(&a),
            places(&b)
        ));
        return;
    }
    for ((k, x), (_, y)) in a.iter().zip(&b) {
        let label = x.name.as_ref().map_or_else(|| format!("generators[{k}]"), |n| format!("generators[{k}] (\"{n}\", started)"));
        compare(out, &label, x, y);
    }
}

/// The auto-bonding rules of `new` (their places in its list) that the checkpoint's scenario
/// has too, the same in every field, and that had fired by the checkpoint (time, dt): they
/// have bonded the loaded particles already, so they bond only pairs with a new particle.
/// Any other rule bonds as written, the loaded particles too ("settle, then bond"). (A
/// fired rule skips every pair among the loaded particles, also those of a batch that
/// appeared after it fired.)
pub fn fired_rules(saved: &Scenario, new: &Scenario, time: f64, dt: f64) -> Vec<usize> {
    (0..new.auto_bonds.len()).filter(|&k| saved.auto_bonds.iter().any(|r| *r == new.auto_bonds[k] && due_by(r.at, time, dt))).collect()
}

/// What keeps a scenario from starting at t = 0 from a checkpoint's bodies (`start_from`):
/// the materials and bond types their particles and bonds refer to, and the generators that
/// made them (at the same places, and first in spawn order: every other generator of the
/// new scenario starts later or is listed after them at the same time). Walls, interactions,
/// the solver, dissipators and outputs may all differ.
pub fn start_differences(saved: &Scenario, new: &Scenario, time: f64, dt: f64) -> Vec<String> {
    let mut out = Vec::new();
    compare_list(&mut out, "materials", &saved.materials, &new.materials, |m| Some(m.name.clone()));
    compare_list(&mut out, "bond_types", &saved.bond_types, &new.bond_types, |b| Some(b.name.clone()));
    let loaded: Vec<usize> = saved.generators.iter().enumerate().filter(|(_, g)| started(g, time, dt)).map(|(k, _)| k).collect();
    for &k in &loaded {
        let x = &saved.generators[k];
        let label = x.name.as_ref().map_or_else(|| format!("generators[{k}]"), |n| format!("generators[{k}] (\"{n}\", in the checkpoint)"));
        match new.generators.get(k) {
            Some(y) => compare(&mut out, &label, x, y),
            None => out.push(format!("{label}: this scenario has no generator {k}: keep the generators of the loaded bodies at their places in the list")),
        }
    }
    let last = loaded.iter().map(|&k| (new.generators.get(k).map_or(0.0, |g| g.start_time), k)).max_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
    if let Some((t, k)) = last {
        for (j, g) in new.generators.iter().enumerate().filter(|(j, _)| !loaded.contains(j)) {
            if (g.start_time, j) < (t, k) {
                out.push(format!(
                    "generators[{j}]{}: starts at {} s, before generator {k} of the loaded state in spawn order: list it after the generators the checkpoint holds, or start it later (particle ids follow spawn order)",
                    g.name.as_ref().map_or_else(String::new, |n| format!(" (\"{n}\")")),
                    g.start_time
                ));
            }
        }
    }
    out
}

/// Whether the scenario file `scenario` may continue `checkpoint` (read from `file`); the
/// error lists every difference that forbids it.
pub fn check(checkpoint: &Checkpoint, file: &Path, scenario: &Path) -> Result<(), String> {
    let (new, _) = load_file(scenario).map_err(|e| e.to_string())?;
    let saved = parse_str(&format!("{} (its scenario)", file.display()), &checkpoint.scenario).map_err(|e| e.to_string())?;
    let differences = differences(&saved, &new, checkpoint.time, checkpoint.dt);
    if differences.is_empty() {
        return Ok(());
    }
    Err(format!(
        "{} cannot continue {}: its scenario differs from the one that wrote the checkpoint in what shaped the state:\n  {}\n  = hint: a restart may change the duration, the outputs and the generators that start after t = {:.6} s",
        scenario.display(),
        file.display(),
        differences.join("\n  "),
        checkpoint.time
    ))
}

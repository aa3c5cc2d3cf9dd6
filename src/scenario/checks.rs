//! Checks of names, output paths and sizes that a scenario must pass before anything is
//! allocated or written: each failure is a located error.

use crate::bond::auto_bond::AutoBond;
use crate::world::locate::{At, Source};
use super::{GeneratorSpec, OutputSpec, Scenario, ScenarioError, SeriesSpec, SpawnBatch};
use crate::world::components::Motion;
use crate::spawn::overlap::{bonded_pairs, pair_overlap, wall_overlap, Overlap, Sphere};
use crate::wall::{Wall, WallShape};
use glam::DVec3;
use std::path::{Component, Path};

/// A group, wall or series name ends up in CSV headers and file names: no separators,
/// quotes or control characters.
fn check_name(name: &str, what: &str, src: &Source, at: &[At]) -> Result<(), ScenarioError> {
    let bad = name.chars().find(|c| matches!(c, ',' | '"' | '\'' | '/' | '\\') || c.is_control());
    if name.is_empty() || name.trim() != name || bad.is_some() {
        let why = match bad {
            Some(c) => format!("it contains {c:?}"),
            None => "it is empty or starts or ends with a space".to_owned(),
        };
        return Err(src
            .error_in(at, format!("the {what} name {name:?} cannot be used: {why}"))
            .with_hint("names become CSV column headers and file names: use letters, digits, '_' and '-'"));
    }
    Ok(())
}

/// An output file or folder stays inside the run folder: relative, no `..`.
fn check_output_path(path: &str, src: &Source, at: &[At]) -> Result<(), ScenarioError> {
    let p = Path::new(path);
    let escapes = p.components().any(|c| !matches!(c, Component::Normal(_) | Component::CurDir));
    if path.is_empty() || escapes {
        return Err(src
            .error_in(at, format!("the output path {path:?} must be a relative path inside the run folder"))
            .with_hint("give a file name such as \"series.csv\"; choose the run folder with --out"));
    }
    Ok(())
}

/// Names of the run, generators, walls and diagnostics; output paths; one output of each
/// kind; no two diagnostics of one kind on one group.
pub fn check_names(scenario: &Scenario, src: &Source) -> Result<(), ScenarioError> {
    let name = &scenario.name;
    let at_name = [At::Field("name")];
    check_name(name, "run", src, &at_name)?;
    if name == "." || name == ".." {
        return Err(src.error_in(&at_name, format!("the run name {name:?} is not a folder name")));
    }
    let mut groups: Vec<&str> = Vec::new();
    for (g, generator) in scenario.generators.iter().enumerate() {
        if let Some(n) = &generator.name {
            check_name(n, "generator", src, &[At::Field("generators"), At::Item(g), At::Field("name")])?;
            groups.push(n);
        }
    }
    // Walls without a name are called `wall<N>` (their place in the list).
    let mut walls: Vec<String> = Vec::new();
    for (w, wall) in scenario.walls.iter().enumerate() {
        let at = [At::Field("walls"), At::Item(w), At::Field("name")];
        if let Some(n) = &wall.name {
            check_name(n, "wall", src, &at)?;
        }
        let n = wall.name.clone().unwrap_or_else(|| format!("wall{w}"));
        if walls.contains(&n) {
            return Err(src.error_in(&at, format!("two walls are named \"{n}\" (an unnamed wall is called wall<N>): diagnostics could not tell them apart")));
        }
        if groups.contains(&n.as_str()) {
            return Err(src.error_in(&at, format!("the wall \"{n}\" has the name of a generator: a diagnostic naming it would be ambiguous")));
        }
        walls.push(n);
    }
    for (k, spec) in scenario.interactions.iter().enumerate() {
        let same = |o: &super::InteractionSpec| {
            let (a, b) = (&o.between.0, &o.between.1);
            (a, b) == (&spec.between.0, &spec.between.1) || (b, a) == (&spec.between.0, &spec.between.1)
        };
        if scenario.interactions[..k].iter().any(same) {
            let (a, b) = &spec.between;
            return Err(src
                .error_in(&[At::Field("interactions"), At::Item(k), At::Field("between")], format!("the interaction between \"{a}\" and \"{b}\" is given twice"))
                .with_hint("keep one entry per material pair (the order of the two names does not matter)"));
        }
    }
    check_outputs(&scenario.outputs, src)
}

fn check_outputs(outputs: &[OutputSpec], src: &Source) -> Result<(), ScenarioError> {
    // (kind, path, is a folder): folder outputs name their files apart, so they may share one.
    let mut paths: Vec<(&str, &str, bool)> = Vec::new();
    for (o, output) in outputs.iter().enumerate() {
        let (kind, path, field) = match output {
            OutputSpec::Csv { file, .. } => ("Csv", file, "file"),
            OutputSpec::Plots { dir, .. } => ("Plots", dir, "dir"),
            OutputSpec::Rrd { file, .. } => ("Rrd", file, "file"),
            OutputSpec::Particles { dir, .. } => ("Particles", dir, "dir"),
            OutputSpec::Bonds { dir, .. } => ("Bonds", dir, "dir"),
            OutputSpec::Checkpoint { dir, .. } => ("Checkpoint", dir, "dir"),
        };
        let folder = field == "dir";
        let at = [At::Field("outputs"), At::Item(o), At::Field(field)];
        if paths.iter().any(|(k, ..)| *k == kind) {
            return Err(src
                .error_in(&[At::Field("outputs"), At::Item(o)], format!("a second {kind} output: a run writes at most one"))
                .with_hint(if kind == "Csv" { "put every series into the one Csv output's `series` list" } else { "keep one" }));
        }
        check_output_path(path, src, &at)?;
        let clean = |p: &str| Path::new(p).components().filter(|c| *c != Component::CurDir).collect::<std::path::PathBuf>();
        if let Some((other, ..)) = paths.iter().find(|(_, p, f)| !(folder && *f) && clean(p) == clean(path)) {
            return Err(src.error_in(&at, format!("the {kind} output would write to {path:?}, which the {other} output writes too")));
        }
        // The summary is written beside the CSV.
        if let OutputSpec::Csv { file, series, interval, means, .. } = output {
            for (m, mean) in means.iter().enumerate() {
                for (w, window) in mean.windows.iter().enumerate() {
                    if window.intervals(*interval).is_none() {
                        return Err(src
                            .error_in(&[At::Field("outputs"), At::Item(o), At::Field("means"), At::Item(m), At::Field("windows"), At::Item(w)], format!("a mean over {} s is not a whole number of sampling intervals ({interval} s)", window.0))
                            .with_hint("give windows that are multiples of the Csv's interval"));
                    }
                }
            }
            let summary = Path::new(file).with_extension("summary.ron");
            if let Some((other, ..)) = paths.iter().find(|(_, p, _)| clean(p) == summary) {
                return Err(src.error_in(&at, format!("the Csv's summary {} is the {other} output's path", summary.display())));
            }
            check_series(series, o, src)?;
        }
        paths.push((kind, path, folder));
    }
    Ok(())
}

/// Two diagnostics of one kind on one group (or one `Force` name) would write the same
/// columns.
fn check_series(series: &[SeriesSpec], o: usize, src: &Source) -> Result<(), ScenarioError> {
    let key = |s: &SeriesSpec| -> (&'static str, Option<String>) {
        match s {
            SeriesSpec::Kinetic { group, .. } => ("Kinetic", Some(group.clone())),
            SeriesSpec::DeadZone { group, .. } => ("DeadZone", Some(group.clone())),
            SeriesSpec::Front { group, .. } => ("Front", Some(group.clone())),
            SeriesSpec::Approach { group, .. } => ("Approach", Some(group.clone())),
            // Both write `<group>_max_tension`.
            SeriesSpec::Cable { group, .. } | SeriesSpec::Mesh { group } => ("Cable or Mesh", Some(group.clone())),
            SeriesSpec::Force { name, .. } => ("Force", Some(name.clone())),
            SeriesSpec::Energy => ("Energy", None),
        }
    };
    let global = crate::diagnostics::global_headers();
    for (s, spec) in series.iter().enumerate() {
        if let SeriesSpec::Force { name, .. } = spec {
            let at = [At::Field("outputs"), At::Item(o), At::Field("series"), At::Item(s), At::Field("name")];
            check_name(name, "series", src, &at)?;
            if let Some(clash) = crate::diagnostics::structure_force::force_columns(name, true).iter().map(|c| c.header()).find(|h| global.contains(h)) {
                return Err(src
                    .error_in(&at, format!("a Force named \"{name}\" would write the column {clash}, which the scene-wide series already has"))
                    .with_hint("name the Force after its structure, e.g. \"barrier\""));
            }
        }
        let k = key(spec);
        if series[..s].iter().any(|t| key(t) == k) {
            let on = k.1.map(|g| format!(" for \"{g}\"")).unwrap_or_default();
            return Err(src
                .error_in(&[At::Field("outputs"), At::Item(o), At::Field("series"), At::Item(s)], format!("a second {} series{on}: both would write the same columns", k.0))
                .with_hint("each group (or Force name) may appear once per kind of series"));
        }
    }
    Ok(())
}

/// Particles created overlapping each other or a wall (see [`crate::spawn::overlap`]): the
/// batches of one start time against each other and against the walls where those are then.
/// Later batches meet the particles already present in the Spawn stage.
pub fn check_initial_overlaps(
    batches: &[SpawnBatch],
    walls: &[Wall],
    rules: &[AutoBond],
    generators: &[GeneratorSpec],
    tolerance: f64,
    src: &Source,
) -> Result<(), ScenarioError> {
    let generator = |g: usize| match &generators[g].name {
        Some(name) => format!("generator \"{name}\""),
        None => format!("generator {}", g + 1),
    };
    let hint = format!(
        "move them apart; if the overlap is intended, bond the pair or raise solver.overlap_tolerance (now {tolerance} of the smaller radius)"
    );
    let mut first = 0;
    while first < batches.len() {
        let t = batches[first].start_time;
        let end = first + batches[first..].iter().take_while(|b| b.start_time == t).count();
        let group = &batches[first..end];
        first = end;
        let particles: Vec<_> = group.iter().flat_map(|b| b.particles.iter().map(move |p| (p, b.generator.0))).collect();
        let Some(base) = particles.first().map(|(p, _)| p.id.0) else { continue };
        let spheres: Vec<Sphere> = particles.iter().map(|(p, _)| Sphere { x: p.position.0, r: p.radius.0, free: p.motion == Motion::Free }).collect();
        let x: Vec<DVec3> = spheres.iter().map(|s| s.x).collect();
        let materials: Vec<u16> = particles.iter().map(|(p, _)| p.material.0).collect();
        let bonds = group.iter().flat_map(|b| &b.bonds).map(|b| (b.i - base, b.j - base));
        let bonded = bonded_pairs(bonds, rules, t, &x, &materials);
        let at = |k: usize| [At::Field("generators"), At::Item(particles[k].1), At::Field("layout")];
        let percent = |depth: f64, r: f64| 100.0 * depth / r;
        if let Some(Overlap::Pair { a, b, depth }) = pair_overlap(&spheres, 0, &bonded, tolerance) {
            let (pa, pb) = (particles[a].0, particles[b].0);
            let r = pa.radius.0.min(pb.radius.0);
            let from = if particles[a].1 == particles[b].1 { String::new() } else { format!(" (the first from {})", generator(particles[a].1)) };
            return Err(src
                .error_in(&at(b), format!(
                    "{} creates particles {} at {:?} and {} at {:?} overlapping by {depth:.3e} m, {:.0} % of the smaller radius{from}: the first step would catapult them apart",
                    generator(particles[b].1), pa.id.0, pa.position.0.to_array(), pb.id.0, pb.position.0.to_array(), percent(depth, r)
                ))
                .with_hint(hint));
        }
        let moved: Vec<(&WallShape, DVec3)> = walls.iter().map(|w| (&w.shape, w.velocity * t)).collect();
        if let Some(Overlap::Wall { p, wall, depth }) = wall_overlap(&spheres, 0, &moved, tolerance) {
            let q = particles[p].0;
            return Err(src
                .error_in(&at(p), format!(
                    "{} creates particle {} at {:?} overlapping the wall \"{}\" by {depth:.3e} m, {:.0} % of its radius: the first step would catapult it",
                    generator(particles[p].1), q.id.0, q.position.0.to_array(), walls[wall].name, percent(depth, q.radius.0)
                ))
                .with_hint(hint));
        }
    }
    Ok(())
}

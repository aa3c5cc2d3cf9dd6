//! Dumps: the state of every particle (`Particles` output) and of every bond (`Bonds`) at
//! chosen times, as the field's tools read them. Plugin: [`DumpPlugin`], on when the
//! outputs ask for a dump.
//!
//! Each frame is written twice, for two kinds of reader:
//! - VTK XML poly data (`.vtp`, written with vtkio) for ParaView, with a `.pvd` collection
//!   that opens every frame at its simulated time; the walls come as a second block of the
//!   particles' collection;
//! - CSV (the `csv` crate), one row per particle or bond with names and units in the
//!   header, for Python (`csv`, numpy, pandas), spreadsheets and scripts. Chosen over Parquet
//!   or `.npz`: it needs no new dependency, Python's standard library reads it, and numbers
//!   are written in their shortest exact form, so a value read back equals the state to the bit.
//!
//! Frames come every `interval`, at listed `times` and at the step of listed events (the
//! first impact on a structure, the first bond break; `crate::diagnostics::events`).
//!
//! Files are named by step (`particles_000012000.vtp`), so that they sort in time order.
//! A frame is written in the Record stage, after the step's diagnostics: velocities are
//! the end-of-step ones, forces and torques the step's totals without gravity (zero at t = 0).

mod bonds;
mod collection;
mod particles;
mod vtk;
mod walls;

pub use bonds::BondRecord;
pub use crate::world::frames::FrameSteps;
pub use particles::ParticleRecord;

use crate::bond::BondTypes;
use crate::diagnostics::config::{EventSpec, OutputSpec};
use crate::diagnostics::events::{describe, EventLog};
use crate::output::WriteFailure;
use crate::plugin::{BuildCtx, Plugin};
use crate::schedule::OutputSystems;
use crate::world::error::ScenarioError;
use crate::world::index::Index;
use crate::world::locate::{At, Source};
use crate::world::time::Clock;
use crate::world::run_state::RunState;
use bevy_ecs::prelude::*;
use collection::{Collection, Part};
use glam::DVec3;
use std::path::{Path, PathBuf};

/// What a dump holds.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum DumpKind {
    /// Every particle (and the walls).
    Particles,
    /// Every intact bond.
    Bonds,
}

impl DumpKind {
    /// File name stem: `particles`, `bonds`.
    pub fn stem(self) -> &'static str {
        match self {
            DumpKind::Particles => "particles",
            DumpKind::Bonds => "bonds",
        }
    }
}

/// One dump as the scenario asks for it.
#[derive(Clone, Debug)]
struct DumpSpec {
    kind: DumpKind,
    dir: PathBuf,
    interval: Option<f64>,
    times: Vec<f64>,
    events: Vec<EventSpec>,
}

/// The dumps a scene writes; on when the outputs have a `Particles` or `Bonds` output.
pub struct DumpPlugin {
    dumps: Vec<DumpSpec>,
}

impl DumpPlugin {
    /// Reads the dump outputs: each needs an `interval` or `times` within the run, and a
    /// bond dump needs bonds.
    pub fn resolve(outputs: &[OutputSpec], duration: f64, has_bonds: bool, src: &Source) -> Result<Option<Self>, ScenarioError> {
        let mut dumps = Vec::new();
        for (o, output) in outputs.iter().enumerate() {
            let (kind, dir, interval, times, events) = match output {
                OutputSpec::Particles { dir, interval, times, events } => (DumpKind::Particles, dir, interval, times, events),
                OutputSpec::Bonds { dir, interval, times, events } => (DumpKind::Bonds, dir, interval, times, events),
                _ => continue,
            };
            let at = [At::Field("outputs"), At::Item(o)];
            if interval.is_none() && times.is_empty() && events.is_empty() {
                return Err(src
                    .error_in(&at, format!("a {} dump without `interval`, `times` or `events` writes no frame", kind.stem()))
                    .with_hint("add interval: 0.1 (a frame every 0.1 s), times: [1.0, 2.0] or events: [FirstBreak]"));
            }
            if let Some(k) = events.iter().position(|e| *e == EventSpec::FirstBreak).filter(|_| !has_bonds) {
                return Err(src
                    .error_in(&[At::Field("outputs"), At::Item(o), At::Field("events"), At::Item(k)], "a dump on the first bond break, but the scene has no bonds")
                    .with_hint("remove FirstBreak, or dump on an Impact"));
            }
            if let Some(k) = times.iter().position(|t| *t > duration) {
                return Err(src
                    .error_in(&[At::Field("outputs"), At::Item(o), At::Field("times"), At::Item(k)], format!("the time {} s is after the end of the run ({duration} s)", times[k]))
                    .with_hint("list times within solver.duration"));
            }
            if kind == DumpKind::Bonds && !has_bonds {
                return Err(src.error_in(&at, "a Bonds dump, but the scene has no bonds").with_hint("remove it, or dump Particles"));
            }
            dumps.push(DumpSpec { kind, dir: PathBuf::from(dir), interval: *interval, times: times.clone(), events: events.clone() });
        }
        Ok((!dumps.is_empty()).then_some(DumpPlugin { dumps }))
    }
}

/// A dump while the run writes it.
struct OpenDump {
    kind: DumpKind,
    dir: PathBuf,
    frames: FrameSteps,
    /// Events that write a frame at their step.
    events: Vec<EventSpec>,
    /// Step of the last frame written (the end-of-run sampling pass repeats the last step).
    last: Option<u64>,
    collection: Collection,
    frames_written: usize,
}

/// Every dump of the run, and what their frames need of the scene.
#[derive(Resource)]
pub struct Dumps {
    open: Vec<OpenDump>,
    index: Index,
    /// Where planes are drawn.
    plane_square: (DVec3, f64),
    /// Some wall moves: each particle frame has its own wall file.
    moving_walls: bool,
    /// The static wall file is written (once, with the first particle frame).
    walls_written: bool,
}

/// Writes every dump whose frame is due at this step (and at t = 0, in the sampling pass).
pub fn write_dumps(world: &mut World) {
    let clock = *world.resource::<Clock>();
    let Some(mut dumps) = world.remove_resource::<Dumps>() else { return };
    let mut particles: Option<Vec<ParticleRecord>> = None;
    for k in 0..dumps.open.len() {
        let d = &dumps.open[k];
        let on_event = world.get_resource::<EventLog>().is_some_and(|log| d.events.iter().any(|e| log.happened_at(e, clock.step)));
        if !(d.frames.due(clock.step) || on_event) || d.last == Some(clock.step) {
            continue;
        }
        dumps.open[k].last = Some(clock.step);
        let records = particles.get_or_insert_with(|| particles::gather(world));
        if let Err(e) = write_frame(world, &mut dumps, k, clock, records) {
            world.resource_mut::<WriteFailure>().report(e);
        }
    }
    world.insert_resource(dumps);
}

/// Writes frame files of dump `k`, then rewrites its collection.
fn write_frame(world: &mut World, dumps: &mut Dumps, k: usize, clock: Clock, particles: &[ParticleRecord]) -> Result<(), String> {
    let (kind, dir) = (dumps.open[k].kind, dumps.open[k].dir.clone());
    let name = format!("{}_{:09}", kind.stem(), clock.step);
    let vtp = format!("{name}.vtp");
    let export = |vtk: vtkio::model::Vtk, file: &str| vtk.export(dir.join(file)).map_err(|e| cannot(&dir.join(file), e));
    let mut parts = vec![Part { part: 0, file: vtp.as_str() }];
    let walls_file;
    match kind {
        DumpKind::Particles => {
            export(particles::to_vtk(particles), &vtp)?;
            let csv = dir.join(format!("{name}.csv"));
            particles::write_csv(&csv, particles, &dumps.index).map_err(|e| cannot(&csv, e))?;
            walls_file = if dumps.moving_walls { format!("walls_{:09}.vtp", clock.step) } else { "walls.vtp".to_owned() };
            if dumps.moving_walls || !dumps.walls_written {
                export(walls::to_vtk(world, &dumps.index.walls, dumps.plane_square, clock.time), &walls_file)?;
                dumps.walls_written = true;
            }
            parts.push(Part { part: 1, file: walls_file.as_str() });
        }
        DumpKind::Bonds => {
            let records = bonds::gather(world);
            export(bonds::to_vtk(&records, particles), &vtp)?;
            let csv = dir.join(format!("{name}.csv"));
            let types = world.resource::<BondTypes>();
            bonds::write_csv(&csv, &records, particles, types, &dumps.index).map_err(|e| cannot(&csv, e))?;
        }
    }
    let d = &mut dumps.open[k];
    d.collection.add(clock.time, &parts);
    d.frames_written += 1;
    let pvd = collection_path(d);
    d.collection.write(&pvd).map_err(|e| cannot(&pvd, e))
}

fn collection_path(d: &OpenDump) -> PathBuf {
    d.dir.join(format!("{}.pvd", d.kind.stem()))
}

fn cannot(path: &Path, e: impl std::fmt::Display) -> String {
    format!("cannot write the dump file {}: {e}", path.display())
}

/// What a checkpoint holds of the dumps: each one's collection so far and its last frame.
type SavedDumps = Vec<(Collection, Option<u64>)>;

fn saved_dumps(dumps: &Dumps) -> SavedDumps {
    dumps.open.iter().map(|d| (d.collection.clone(), d.last)).collect()
}

/// The collections of a checkpoint (`open_outputs` finds where their frames are).
fn restore_dumps(dumps: &mut Dumps, saved: SavedDumps) -> Result<(), String> {
    if saved.len() != dumps.open.len() {
        return Err("the checkpoint's dumps differ from this scene's: a continued run keeps its Particles and Bonds outputs".to_owned());
    }
    for (d, (collection, last)) in dumps.open.iter_mut().zip(saved) {
        (d.collection, d.last) = (collection, last);
    }
    Ok(())
}

impl Plugin for DumpPlugin {
    fn run_state(&self, state: &mut RunState) {
        state.part::<Dumps, SavedDumps>("dump.collections", saved_dumps, restore_dumps);
    }
    fn name(&self) -> &'static str {
        "dump"
    }
    fn writes_outputs(&self) -> bool {
        true
    }
    fn reason(&self) -> String {
        let each = |d: &DumpSpec| {
            let mut when = Vec::new();
            if let Some(i) = d.interval {
                when.push(format!("every {i} s"));
            }
            if !d.times.is_empty() {
                when.push(format!("at {} s", d.times.iter().map(|t| t.to_string()).collect::<Vec<_>>().join(", ")));
            }
            if !d.events.is_empty() {
                when.push(format!("at the {}", d.events.iter().map(describe).collect::<Vec<_>>().join(", the ")));
            }
            format!("{} to {}/ {}", d.kind.stem(), d.dir.display(), when.join(" and "))
        };
        self.dumps.iter().map(each).collect::<Vec<_>>().join("; ")
    }
    fn build(&self, ctx: &BuildCtx, world: &mut World, schedule: &mut Schedule) -> Result<(), String> {
        let open = self
            .dumps
            .iter()
            .map(|d| OpenDump {
                kind: d.kind,
                dir: ctx.out_dir.join(&d.dir),
                frames: FrameSteps::new(d.interval, &d.times, ctx.dt),
                events: d.events.clone(),
                last: None,
                collection: Collection::default(),
                frames_written: 0,
            })
            .collect();
        let moving_walls = walls::any_moving(world);
        let plane_square = ctx.index.particles.plane_square();
        world.insert_resource(Dumps { open, index: ctx.index.clone(), plane_square, moving_walls, walls_written: false });
        schedule.add_systems(write_dumps.in_set(OutputSystems::Dumps));
        Ok(())
    }
    fn open_outputs(&self, world: &mut World) -> Result<(), String> {
        let first = world.get_resource::<crate::world::run_state::ContinuedFrom>().map(|c| c.dumps.clone()).unwrap_or_default();
        let mut dumps = world.resource_mut::<Dumps>();
        // A continued run has the same dumps in the same order (checked when restored).
        for (k, d) in dumps.open.iter_mut().enumerate() {
            std::fs::create_dir_all(&d.dir).map_err(|e| format!("cannot create the dump folder {}: {e}", d.dir.display()))?;
            d.collection.relink(&d.dir, first.get(k).map(PathBuf::as_path));
        }
        // The static walls' file, written with the first frame: again unless it is here.
        dumps.walls_written = dumps.open.iter().any(|d| d.kind == DumpKind::Particles && d.collection.names("walls.vtp"));
        Ok(())
    }
    fn finish_outputs(&self, world: &mut World, _scenario: &str) -> Result<Vec<PathBuf>, String> {
        Ok(world.resource::<Dumps>().open.iter().filter(|d| d.frames_written > 0).map(collection_path).collect())
    }
}

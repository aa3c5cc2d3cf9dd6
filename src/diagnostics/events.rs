//! Events: instants a run detects at the step they happen, not at a sample: the first
//! contact of a group with a structure (`Impact`) and the first bond that breaks
//! (`FirstBreak`). Plugin: [`EventsPlugin`], on when an output waits for one (a dump's
//! `events`, a `Kinetic` series' `impact`). Each event happens once; its step, time and
//! cause stay in [`EventLog`] (a checkpoint holds it), are listed at the run's end and
//! written to `events.csv` in the run folder.
//!
//! Looked for at samples, an impact is found up to a sampling interval late, or never: a
//! ball bouncing off a floor touches it for less than a millisecond, between two 10 ms
//! samples. The log places it at the step (tests/events.rs).

use super::config::{EventSpec, OutputSpec, SeriesSpec};
use super::kinetic::group_kinetic_energy;
use super::{by_id, for_each_touching, group_index, Targets, Touching};
use crate::world::components::{GroupIndex, Particle};
use crate::bond::BrokenBonds;
use crate::plugin::{BuildCtx, Plugin};
use crate::schedule::{DiagnosticsSystems, SamplingOnly};
use crate::world::run_state::RunState;
use crate::world::time::Clock;
use bevy_ecs::prelude::*;
use serde::{Deserialize, Serialize};
use std::path::PathBuf;

/// File name of the event list inside the run folder.
pub const FILE: &str = "events.csv";

/// When and why an event happened.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Happened {
    /// The step whose forces first showed it.
    pub step: u64,
    /// Simulated time at the end of that step, s.
    pub time: f64,
    /// What caused it: the particle and what it touched, or the bond that broke.
    pub cause: String,
    /// For an impact: the group's kinetic energy (translational + rotational) at the end
    /// of the step before, the last state the structure had not touched, J.
    pub energy_before: f64,
}

/// What a watch looks for, resolved.
enum Look {
    Impact { group: u16, targets: Targets },
    FirstBreak,
}

struct Watch {
    spec: EventSpec,
    look: Look,
    /// For an impact: the group's kinetic energy at the end of the last step, J.
    energy: f64,
    happened: Option<Happened>,
}

/// Every event the run waits for, and those that have happened.
#[derive(Resource)]
pub struct EventLog {
    watches: Vec<Watch>,
    /// Every particle's group by id (refreshed when particles enter).
    groups: Vec<u16>,
    walls: Vec<String>,
    /// `events.csv` of the run folder.
    file: PathBuf,
}

impl EventLog {
    /// When the event happened, if it has.
    pub fn happened(&self, spec: &EventSpec) -> Option<&Happened> {
        self.watches.iter().find(|w| w.spec == *spec)?.happened.as_ref()
    }

    /// Whether the event happened at this step.
    pub fn happened_at(&self, spec: &EventSpec, step: u64) -> bool {
        self.happened(spec).is_some_and(|h| h.step == step)
    }

    /// Every event watched, in order, with when it happened.
    pub fn list(&self) -> impl Iterator<Item = (&EventSpec, Option<&Happened>)> {
        self.watches.iter().map(|w| (&w.spec, w.happened.as_ref()))
    }

    fn pending(&self) -> bool {
        self.watches.iter().any(|w| w.happened.is_none())
    }

    fn touched(&self, t: Touching) -> String {
        match t {
            Touching::Wall { particle, wall, .. } => format!("particle {particle} touches the wall \"{}\"", self.walls[wall as usize]),
            Touching::Pair { particle, other, .. } => format!("particle {particle} touches particle {other}"),
        }
    }
}

/// `impact of "debris" on "wall"`, `first bond break`.
pub fn describe(spec: &EventSpec) -> String {
    match spec {
        EventSpec::Impact { group, on } => {
            let on: Vec<String> = on.iter().map(|n| format!("\"{n}\"")).collect();
            format!("impact of \"{group}\" on {}", on.join(", "))
        }
        EventSpec::FirstBreak => "first bond break".to_owned(),
    }
}

/// Looks for every pending event at the end of the step (in the sampling pass, which has
/// no forces, only the groups' energies are taken).
fn watch_events(world: &mut World) {
    let stepping = !world.contains_resource::<SamplingOnly>();
    let clock = *world.resource::<Clock>();
    world.resource_scope(|world, mut log: Mut<EventLog>| {
        let count = world.query_filtered::<(), With<Particle>>().iter(world).len();
        if log.groups.len() != count {
            log.groups = by_id::<GroupIndex>(world).into_iter().map(|g| g.0).collect();
        }
        for k in 0..log.watches.len() {
            if log.watches[k].happened.is_some() {
                continue;
            }
            let (energy, cause) = match &log.watches[k].look {
                Look::Impact { group, targets } => {
                    let mut first = None;
                    if stepping {
                        for_each_touching(world, &log.groups, *group, targets, |t| {
                            first.get_or_insert(t);
                        });
                    }
                    match first {
                        Some(t) => (log.watches[k].energy, Some(log.touched(t))),
                        None => {
                            let (translational, rotational) = group_kinetic_energy(world, *group);
                            (translational + rotational, None)
                        }
                    }
                }
                Look::FirstBreak => {
                    let first = world.get_resource::<BrokenBonds>().and_then(|b| b.0.first()).filter(|_| stepping);
                    let cause = first.map(|b| {
                        let (i, j) = b.particles;
                        let x = b.position;
                        format!("bond {i}–{j} (\"{}\") at ({:.3}, {:.3}, {:.3}) m fails in {:?}", b.kind, x.x, x.y, x.z, b.criterion)
                    });
                    (f64::NAN, cause)
                }
            };
            let watch = &mut log.watches[k];
            watch.energy = energy;
            if let Some(cause) = cause {
                watch.happened = Some(Happened { step: clock.step, time: clock.time, cause, energy_before: energy });
            }
        }
    });
}

fn pending(log: Res<EventLog>) -> bool {
    log.pending()
}

/// The events a scene's outputs wait for.
pub struct EventsPlugin {
    specs: Vec<EventSpec>,
}

impl EventsPlugin {
    /// The events of the dumps and the impacts of the `Kinetic` series (names checked when
    /// the outputs were); off when none is asked for.
    pub fn resolve(outputs: &[OutputSpec]) -> Option<Self> {
        let mut specs: Vec<EventSpec> = Vec::new();
        for output in outputs {
            let asked: Vec<EventSpec> = match output {
                OutputSpec::Particles { events, .. } | OutputSpec::Bonds { events, .. } => events.clone(),
                OutputSpec::Csv { series, .. } => series
                    .iter()
                    .filter_map(|s| match s {
                        SeriesSpec::Kinetic { group, impact } if !impact.is_empty() => Some(EventSpec::Impact { group: group.clone(), on: impact.clone() }),
                        _ => None,
                    })
                    .collect(),
                _ => Vec::new(),
            };
            for spec in asked {
                if !specs.contains(&spec) {
                    specs.push(spec);
                }
            }
        }
        (!specs.is_empty()).then_some(EventsPlugin { specs })
    }
}

/// What a checkpoint holds of the log: per event, the last energy and when it happened.
type SavedEvents = Vec<(EventSpec, f64, Option<Happened>)>;

fn saved_events(log: &EventLog) -> SavedEvents {
    log.watches.iter().map(|w| (w.spec.clone(), w.energy, w.happened.clone())).collect()
}

fn restore_events(log: &mut EventLog, saved: SavedEvents) -> Result<(), String> {
    for w in &mut log.watches {
        let Some((_, energy, happened)) = saved.iter().find(|s| s.0 == w.spec) else {
            return Err(format!("this scene waits for the event {}, which the checkpoint's run did not watch: it may have happened before the checkpoint", describe(&w.spec)));
        };
        (w.energy, w.happened) = (*energy, happened.clone());
    }
    Ok(())
}

impl Plugin for EventsPlugin {
    fn name(&self) -> &'static str {
        "events"
    }
    fn reason(&self) -> String {
        self.specs.iter().map(describe).collect::<Vec<_>>().join("; ")
    }
    fn writes_outputs(&self) -> bool {
        true
    }
    fn build(&self, ctx: &BuildCtx, world: &mut World, schedule: &mut Schedule) -> Result<(), String> {
        let index = ctx.index;
        let mut watches = Vec::new();
        for spec in &self.specs {
            let look = match spec {
                EventSpec::Impact { group, on } => Look::Impact { group: group_index(index, group)?, targets: Targets::new(index, on)? },
                EventSpec::FirstBreak => Look::FirstBreak,
            };
            watches.push(Watch { spec: spec.clone(), look, energy: f64::NAN, happened: None });
        }
        world.insert_resource(EventLog { watches, groups: Vec::new(), walls: index.walls.clone(), file: ctx.out_dir.join(FILE) });
        schedule.add_systems(watch_events.run_if(pending).in_set(DiagnosticsSystems::Events));
        Ok(())
    }
    fn run_state(&self, state: &mut RunState) {
        state.part::<EventLog, SavedEvents>("events", saved_events, restore_events);
    }
    fn finish_outputs(&self, world: &mut World, _scenario: &str) -> Result<Vec<PathBuf>, String> {
        let log = world.resource::<EventLog>();
        write_csv(log).map_err(|e| format!("cannot write the event list {}: {e}", log.file.display()))?;
        Ok(vec![log.file.clone()])
    }
}

/// One row per event watched; one that did not happen has no step, time or energy.
fn write_csv(log: &EventLog) -> Result<(), csv::Error> {
    let mut w = csv::Writer::from_path(&log.file)?;
    w.write_record(["event", "step", "time_s", "cause", "energy_before_J"])?;
    for (spec, happened) in log.list() {
        let cell = |v: Option<String>| v.unwrap_or_default();
        let h = happened;
        w.write_record([
            describe(spec),
            cell(h.map(|h| h.step.to_string())),
            cell(h.map(|h| h.time.to_string())),
            h.map_or_else(|| "did not happen".to_owned(), |h| h.cause.clone()),
            cell(h.filter(|h| h.energy_before.is_finite()).map(|h| h.energy_before.to_string())),
        ])?;
    }
    w.flush()?;
    Ok(())
}

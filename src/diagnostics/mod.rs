//! Diagnostics: global time series written as CSV. Plugin: [`CsvSeriesPlugin`] (on only
//! when the scenario asks for a CSV output).

pub mod energy;

use crate::bond::{BondState, BondTypes, BrokenBonds};
use crate::components::*;
use crate::contact::PairContacts;
use crate::plugin::Plugin;
use crate::scenario::{OutputSpec, Scene};
use crate::schedule::StepSet;
use crate::solver::{Clock, SolverParams};
use crate::wall::WallContacts;
use bevy_ecs::prelude::*;
use std::io::Write;

/// One row of the global series.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct GlobalSample {
    /// Simulated time, s.
    pub time: f64,
    /// Translational kinetic energy, J.
    pub kinetic_translational: f64,
    /// Rotational kinetic energy, J.
    pub kinetic_rotational: f64,
    /// Touching particle pairs.
    pub contacts: usize,
    /// Touching particle–wall contacts.
    pub wall_contacts: usize,
}

impl GlobalSample {
    /// CSV header with units.
    pub const HEADER: &'static str = "time_s,kinetic_translational_J,kinetic_rotational_J,contacts,wall_contacts";

    fn csv_row(&self) -> String {
        format!("{:.9e},{:.9e},{:.9e},{},{}", self.time, self.kinetic_translational, self.kinetic_rotational, self.contacts, self.wall_contacts)
    }
}

/// Samples the global series from the world.
pub fn global_sample(world: &mut World) -> GlobalSample {
    let time = world.resource::<Clock>().time;
    let mut q = world.query_filtered::<(&Velocity, &AngularVelocity, &Mass, &MomentOfInertia, &Motion), With<Particle>>();
    let (kinetic_translational, kinetic_rotational) = energy::kinetic_energy(
        q.iter(world).filter(|p| *p.4 != Motion::Fixed).map(|(v, w, m, i, _)| (v.0, w.0, m.0, i.0)),
    );
    let contacts = world.get_resource::<PairContacts>().map_or(0, |c| c.touching());
    let wall_contacts = world.get_resource::<WallContacts>().map_or(0, |c| c.touching());
    GlobalSample { time, kinetic_translational, kinetic_rotational, contacts, wall_contacts }
}

/// Bond count, broken bonds and the largest tension −F_n over all bonds (N), if any bonds.
pub fn bond_sample(world: &mut World) -> Option<(usize, usize, f64)> {
    world.get_resource::<BondTypes>()?;
    let broken = world.get_resource::<BrokenBonds>().map_or(0, |b| b.0.len());
    let mut q = world.query::<&BondState>();
    let (count, tension) = q.iter(world).fold((0, 0.0f64), |(n, t), s| (n + 1, t.max(-s.loads.f_n)));
    Some((count, broken, tension))
}

/// Distance between the centroids of two particle groups, m.
pub fn group_span(world: &mut World, groups: (u16, u16)) -> f64 {
    let mut q = world.query_filtered::<(&GroupIndex, &Position), With<Particle>>();
    let mut sums = [(glam::DVec3::ZERO, 0usize); 2];
    for (g, x) in q.iter(world) {
        for (k, target) in [groups.0, groups.1].into_iter().enumerate() {
            if g.0 == target {
                sums[k].0 += x.0;
                sums[k].1 += 1;
            }
        }
    }
    let centroid = |k: usize| sums[k].0 / sums[k].1.max(1) as f64;
    centroid(0).distance(centroid(1))
}

/// A CSV series: opened at its first row (so that `flexdem check` never touches an earlier
/// run's output), sampled every `interval_steps`.
#[derive(Resource)]
pub struct CsvSeries {
    path: std::path::PathBuf,
    header: String,
    writer: Option<std::io::BufWriter<std::fs::File>>,
    interval_steps: u64,
    bonds: bool,
    span: Option<(u16, u16)>,
}

impl CsvSeries {
    fn write_row(&mut self, row: &str) -> std::io::Result<()> {
        if self.writer.is_none() {
            if let Some(dir) = self.path.parent() {
                std::fs::create_dir_all(dir)?;
            }
            let mut w = std::io::BufWriter::new(std::fs::File::create(&self.path)?);
            writeln!(w, "{}", self.header)?;
            self.writer = Some(w);
        }
        writeln!(self.writer.as_mut().expect("opened above"), "{row}")
    }
}

/// Writes a row when the sampling interval has elapsed.
pub fn write_csv_series(world: &mut World) {
    let step = world.resource::<Clock>().step;
    let (due, bonds, span) = {
        let csv = world.resource::<CsvSeries>();
        (csv.interval_steps, csv.bonds, csv.span)
    };
    if step % due != 0 {
        return;
    }
    let mut row = global_sample(world).csv_row();
    if bonds && let Some((count, broken, tension)) = bond_sample(world) {
        row += &format!(",{count},{broken},{tension:.9e}");
    }
    if let Some(groups) = span {
        row += &format!(",{:.9e}", group_span(world, groups));
    }
    let mut csv = world.resource_mut::<CsvSeries>();
    if let Err(e) = csv.write_row(&row) {
        // An output that cannot be written must not kill a long run: say so once, go on.
        eprintln!("warning: cannot write {}: {e}; the series is switched off", csv.path.display());
        csv.interval_steps = u64::MAX;
    }
}

/// CSV of time, kinetic energies and contact counts.
pub struct CsvSeriesPlugin;

impl Plugin for CsvSeriesPlugin {
    fn name(&self) -> &'static str {
        "csv_series"
    }
    fn wanted(&self, scene: &Scene) -> Option<String> {
        scene.scenario.outputs.iter().find_map(|o| match o {
            OutputSpec::Csv { file, interval, .. } => Some(format!("{file} every {interval} s")),
            _ => None,
        })
    }
    fn build(&self, scene: &Scene, world: &mut World, schedule: &mut Schedule) -> Result<(), String> {
        let Some((file, interval, span)) = scene.scenario.outputs.iter().find_map(|o| match o {
            OutputSpec::Csv { file, interval, span } => Some((file, interval, span)),
            _ => None,
        }) else {
            return Ok(());
        };
        let group = |name: &str| {
            scene.groups.iter().position(|g| g == name).map(|g| g as u16).ok_or_else(|| {
                format!("the CSV span names the group \"{name}\", but no generator has that name (groups: {:?})", scene.groups)
            })
        };
        let span = match span {
            Some((a, b)) => Some((group(a)?, group(b)?)),
            None => None,
        };
        let bonds = crate::bond::BondPlugin.wanted(scene).is_some();
        let dt = world.resource::<SolverParams>().dt;
        let mut header = GlobalSample::HEADER.to_owned();
        if bonds {
            header += ",bonds,broken_bonds,max_bond_tension_N";
        }
        if span.is_some() {
            header += ",span_m";
        }
        let interval_steps = ((interval / dt).round() as u64).max(1);
        world.insert_resource(CsvSeries { path: scene.out_dir.join(file), header, writer: None, interval_steps, bonds, span });
        schedule.add_systems(write_csv_series.in_set(StepSet::Diagnostics));
        Ok(())
    }
}

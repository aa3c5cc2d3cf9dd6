//! Diagnostics: global time series written as CSV. Plugin: [`CsvSeriesPlugin`] (on only
//! when the scenario asks for a CSV output).

pub mod energy;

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

/// An open CSV series and its sampling interval.
#[derive(Resource)]
pub struct CsvSeries {
    writer: std::io::BufWriter<std::fs::File>,
    interval_steps: u64,
}

/// Writes a row when the sampling interval has elapsed.
pub fn write_csv_series(world: &mut World) {
    let step = world.resource::<Clock>().step;
    let due = world.resource::<CsvSeries>().interval_steps;
    if step % due != 0 {
        return;
    }
    let row = global_sample(world).csv_row();
    let mut csv = world.resource_mut::<CsvSeries>();
    writeln!(csv.writer, "{row}").expect("cannot write the CSV series");
}

/// CSV of time, kinetic energies and contact counts.
pub struct CsvSeriesPlugin;

impl Plugin for CsvSeriesPlugin {
    fn name(&self) -> &'static str {
        "csv_series"
    }
    fn wanted(&self, scene: &Scene) -> Option<String> {
        scene.scenario.outputs.iter().find_map(|o| match o {
            OutputSpec::Csv { file, interval } => Some(format!("{file} every {interval} s")),
        })
    }
    fn build(&self, scene: &Scene, world: &mut World, schedule: &mut Schedule) -> Result<(), String> {
        let Some(OutputSpec::Csv { file, interval }) = scene.scenario.outputs.first() else { return Ok(()) };
        let dt = world.resource::<SolverParams>().dt;
        let path = scene.out_dir.join(file);
        let fail = |e: std::io::Error| format!("cannot write {}: {e}", path.display());
        std::fs::create_dir_all(&scene.out_dir).map_err(fail)?;
        let mut writer = std::io::BufWriter::new(std::fs::File::create(&path).map_err(fail)?);
        writeln!(writer, "{}", GlobalSample::HEADER).map_err(fail)?;
        let interval_steps = ((interval / dt).round() as u64).max(1);
        world.insert_resource(CsvSeries { writer, interval_steps });
        schedule.add_systems(write_csv_series.in_set(StepSet::Diagnostics));
        Ok(())
    }
}

//! Rerun recordings (`.rrd`): particles, bonds, walls and the global series on a
//! simulated-time timeline. Plugin: [`RecordPlugin`], on only when the scenario has an
//! `Rrd` output (and the crate's `record` feature is on, as by default).
//!
//! What a frame holds:
//! - `world/particles`: points with their radii, coloured by speed on viridis (dark purple
//!   at rest → yellow at `max_speed`, or at the frame's largest speed; the range in
//!   `legend/speed`), their group as class (named by a static annotation context), id,
//!   speed and force as extra components (shown on hover);
//! - `world/bonds`: one line per intact bond, coloured by tension (grey unloaded → red at
//!   `max_tension`, or at the frame's largest; compressed bonds blue); broken bonds are removed from the lines
//!   and shown as yellow points at their centre in `world/broken_bonds`;
//! - `world/walls/<name>`: wall geometry (static; moving walls are logged every frame);
//! - `series/*`: kinetic energies, contact counts and the largest bond tension, as scalars;
//! - `events`: each event of the run (an impact, the first break) as a text log entry at
//!   the step it happened, with its cause.
//!
//! The stream is built in memory; the file is created by [`Plugin::open_outputs`] (never
//! by `flexdem check`), flushed after every frame (a write that fails stops the run) and
//! closed by [`Plugin::finish_outputs`], which writes its footer.

mod colors;
mod layout;

use crate::bond::{Bond, BondState, BrokenBonds};
use crate::world::components::*;
use crate::diagnostics::{bond_sample, global_sample, SeriesTable};
use crate::output::WriteFailure;
use crate::plugin::{BuildCtx, Plugin};
use crate::diagnostics::config::OutputSpec;
use crate::diagnostics::events::{describe, EventLog};
use std::path::PathBuf;
use crate::schedule::{OutputSystems, SamplingOnly};
use crate::world::time::Clock;
use crate::world::run_state::RunState;
use crate::wall::{Wall, WallOffset};
use bevy_ecs::prelude::*;
use glam::DVec3;

/// The recording and its frame interval.
#[derive(Resource)]
pub struct Recorder {
    rec: rerun::RecordingStream,
    /// The `.rrd` file, and whether the stream writes to it yet.
    path: std::path::PathBuf,
    opened: bool,
    interval_steps: u64,
    /// Step of the last frame logged.
    last_frame: Option<u64>,
    /// Where planes are drawn ([`crate::world::index::ParticleSummary::plane_square`]).
    plane_square: (DVec3, f64),
    max_speed: Option<f64>,
    max_tension: Option<f64>,
    /// What the layout was made from.
    layout: layout::Layout,
    /// The recording id: a continued run's recording has its first part's, so that the
    /// viewer shows the two files as one recording.
    id: String,
    /// Group names, the particles' classes.
    groups: Vec<String>,
}

/// A recording in memory (`id`: a new one if none), with what never changes: the axes,
/// the groups' classes and the walls that stand still.
fn new_stream(id: Option<&str>, groups: &[String], world: &mut World, plane_square: (DVec3, f64)) -> Result<(rerun::RecordingStream, String), String> {
    let mut builder = rerun::RecordingStreamBuilder::new("flexdem");
    if let Some(id) = id {
        builder = builder.recording_id(id);
    }
    let rec = builder.buffered().map_err(|e| format!("cannot start the recording: {e}"))?;
    let id = rec.store_info().map(|i| i.recording_id().to_string()).ok_or("the recording has no id")?;
    rec.set_log_time_enabled(false);
    rec.log_static("world", &rerun::ViewCoordinates::RIGHT_HAND_Z_UP()).map_err(|e| e.to_string())?;
    // Group names on hover, their colours for a view that colours by class.
    let classes: Vec<rerun::datatypes::ClassDescription> = groups.iter().enumerate().map(|(k, name)| (k as u16, name.as_str(), colors::group(k)).into()).collect();
    rec.log_static("world/particles", &rerun::AnnotationContext::new(classes)).map_err(|e| e.to_string())?;
    log_walls(&rec, world, plane_square, false).map_err(|e| format!("cannot record the walls: {e}"))?;
    Ok((rec, id))
}

/// A continued run records under its first part's id (a fresh stream, its static parts again).
fn restore_id(world: &mut World, id: String) -> Result<(), String> {
    if id.is_empty() || !world.contains_resource::<Recorder>() {
        return Ok(());
    }
    let (groups, plane_square) = {
        let r = world.resource::<Recorder>();
        (r.groups.clone(), r.plane_square)
    };
    let (rec, id) = new_stream(Some(&id), &groups, world, plane_square)?;
    let mut recorder = world.resource_mut::<Recorder>();
    (recorder.rec, recorder.id) = (rec, id);
    Ok(())
}

fn to_f32(v: DVec3) -> [f32; 3] {
    [v.x as f32, v.y as f32, v.z as f32]
}

fn log_walls(rec: &rerun::RecordingStream, world: &mut World, (centre, half_size): (DVec3, f64), moving_only: bool) -> rerun::RecordingStreamResult<()> {
    let time = world.resource::<Clock>().time;
    let mut q = world.query::<(&Wall, &WallOffset)>();
    for (wall, offset) in q.iter(world) {
        // A wall that moves or is removed during the run is logged every frame.
        let moving = wall.velocity != DVec3::ZERO || wall.remove_at.is_some();
        if moving_only != moving {
            continue;
        }
        let path = format!("world/walls/{}", wall.name);
        if !wall.stands_at(time) {
            rec.log(path, &rerun::Clear::flat())?;
            continue;
        }
        let (vertices, triangles) = wall.shape.triangles(offset.0, centre, half_size);
        let mesh = rerun::Mesh3D::new(vertices.into_iter().map(to_f32)).with_triangle_indices(triangles).with_albedo_factor(rerun::datatypes::Rgba32::from_unmultiplied_rgba(150, 150, 150, 120));
        if moving { rec.log(path, &mesh)? } else { rec.log_static(path, &mesh)? }
    }
    Ok(())
}

fn log_frame(world: &mut World) -> rerun::RecordingStreamResult<()> {
    let clock = *world.resource::<Clock>();
    let (rec, plane_square, max_speed, max_tension) = {
        let r = world.resource::<Recorder>();
        (r.rec.clone(), r.plane_square, r.max_speed, r.max_tension)
    };
    rec.set_time_sequence("step", clock.step as i64);
    rec.set_duration_secs("sim_time", clock.time);

    let mut q = world.query_filtered::<(&ParticleId, &GroupIndex, &Position, &Velocity, &Force, &Radius), With<Particle>>();
    let (mut ids, mut groups, mut points, mut radii, mut speeds, mut forces) = (Vec::new(), Vec::new(), Vec::new(), Vec::new(), Vec::new(), Vec::new());
    for (id, g, x, v, f, r) in q.iter(world) {
        ids.push(id.0);
        groups.push(g.0);
        points.push(to_f32(x.0));
        radii.push(r.0 as f32);
        speeds.push(v.0.length());
        forces.push(f.0.length());
    }
    let top = max_speed.unwrap_or_else(|| speeds.iter().copied().fold(0.0, f64::max));
    let colors: Vec<rerun::Color> = speeds.iter().map(|s| colors::speed(*s, top)).collect();
    // The group is the class (its name shows on hover, from the annotation context); id,
    // speed and force ride along as extra components, one value per point.
    let points3d = rerun::Points3D::new(points.clone()).with_radii(radii).with_colors(colors).with_class_ids(groups);
    let extra = rerun::AnyValues::default()
        .with_component_from_data("id", std::sync::Arc::new(rerun::external::arrow::array::UInt32Array::from(ids)))
        .with_component_from_data("speed_m_per_s", std::sync::Arc::new(rerun::external::arrow::array::Float64Array::from(speeds)))
        .with_component_from_data("force_N", std::sync::Arc::new(rerun::external::arrow::array::Float64Array::from(forces)));
    rec.log("world/particles", &[&points3d as &dyn rerun::AsComponents, &extra])?;
    rec.log("legend/speed", &rerun::TextDocument::new(format!("particles: speed on viridis, from 0 (dark purple) to {top:.3} m/s (yellow){}", if max_speed.is_some() { "" } else { ", the frame's fastest" })))?;

    if world.contains_resource::<crate::bond::BondTypes>() {
        let mut bonds = world.query::<(&Bond, &BondState)>();
        let (mut strips, mut tensions) = (Vec::new(), Vec::new());
        for (b, s) in bonds.iter(world) {
            strips.push(vec![points[b.i as usize], points[b.j as usize]]);
            tensions.push(-s.loads.f_n);
        }
        let top = max_tension.unwrap_or_else(|| tensions.iter().copied().fold(0.0, f64::max));
        let colors: Vec<rerun::Color> = tensions.iter().map(|t| colors::tension(*t, top)).collect();
        rec.log("world/bonds", &rerun::LineStrips3D::new(strips).with_colors(colors).with_radii([0.002f32]))?;
        if let Some(broken) = world.get_resource::<BrokenBonds>() {
            let centres: Vec<[f32; 3]> = broken.0.iter().map(|b| to_f32(b.position)).collect();
            rec.log("world/broken_bonds", &rerun::Points3D::new(centres).with_colors([rerun::Color::from_rgb(255, 220, 0)]).with_radii([0.01f32]))?;
        }
    }
    log_walls(&rec, world, plane_square, true)?;

    // With a Csv output, the series are logged as they are sampled (record_series).
    if !world.contains_resource::<SeriesTable>() {
        let g = global_sample(world);
        rec.log("series/kinetic_translational_J", &rerun::Scalars::single(g.kinetic_translational))?;
        rec.log("series/kinetic_rotational_J", &rerun::Scalars::single(g.kinetic_rotational))?;
        rec.log("series/contacts", &rerun::Scalars::single(g.contacts as f64))?;
        rec.log("series/wall_contacts", &rerun::Scalars::single(g.wall_contacts as f64))?;
        if let Some((_, broken, tension)) = bond_sample(world) {
            rec.log("series/max_bond_tension_N", &rerun::Scalars::single(tension))?;
            rec.log("series/broken_bonds", &rerun::Scalars::single(broken as f64))?;
        }
    }
    Ok(())
}

/// Logs a frame when the interval has elapsed, and in the sampling pass (t = 0, the end
/// of a run) unless this step has its frame already; then flushes it to the file, so that a
/// write that failed (disk full) is reported at once.
pub fn record_frame(world: &mut World) {
    let step = world.resource::<Clock>().step;
    let sampling = world.contains_resource::<SamplingOnly>();
    let recorder = world.resource::<Recorder>();
    let due = if sampling { recorder.last_frame != Some(step) } else { step % recorder.interval_steps == 0 };
    if !due {
        return;
    }
    world.resource_mut::<Recorder>().last_frame = Some(step);
    let recorder = world.resource::<Recorder>();
    let (rec, opened) = (recorder.rec.clone(), recorder.opened);
    let result = log_frame(world).map_err(|e| e.to_string()).and_then(|()| if opened { rec.flush_blocking().map_err(|e| e.to_string()) } else { Ok(()) });
    if let Err(e) = result {
        let message = format!("cannot write the recording {}: {e}", world.resource::<Recorder>().path.display());
        world.resource_mut::<WriteFailure>().report(message);
    }
}

/// Logs the events that happened at this step under `events`, at the step's time: the
/// impact or the break and its cause. Not in a sampling pass: the end of a run samples the
/// last step again, whose events are logged already.
pub fn record_events(clock: Res<Clock>, log: Option<Res<EventLog>>, recorder: Res<Recorder>, sampling: Option<Res<SamplingOnly>>, mut failure: ResMut<WriteFailure>) {
    let Some(log) = log.filter(|_| sampling.is_none()) else { return };
    for (event, happened) in log.list() {
        let Some(h) = happened.filter(|h| h.step == clock.step) else { continue };
        recorder.rec.set_time_sequence("step", clock.step as i64);
        recorder.rec.set_duration_secs("sim_time", h.time);
        let text = format!("{}: {}", describe(event), h.cause);
        if let Err(e) = recorder.rec.log("events", &rerun::TextLog::new(text).with_level(rerun::TextLogLevel::INFO)) {
            failure.report(format!("cannot record the events in {}: {e}", recorder.path.display()));
        }
    }
}

/// Logs every column of the series row sampled in this step, at the sample's time.
pub fn record_series(clock: Res<Clock>, table: Option<Res<SeriesTable>>, recorder: Res<Recorder>, mut failure: ResMut<WriteFailure>) {
    let Some(table) = table else { return };
    if table.sampled_step != Some(clock.step) {
        return;
    }
    let row = table.rows.last().expect("a row was just sampled");
    recorder.rec.set_time_sequence("step", clock.step as i64);
    recorder.rec.set_duration_secs("sim_time", row[0]);
    for (column, value) in table.columns.iter().zip(row).skip(1) {
        if value.is_finite()
            && let Err(e) = recorder.rec.log(format!("series/{}", column.header()), &rerun::Scalars::single(*value))
        {
            failure.report(format!("cannot record the series in {}: {e}", recorder.path.display()));
        }
    }
}

/// The Rerun recorder; on when the scenario asks for an `Rrd` output.
pub struct RecordPlugin {
    path: PathBuf,
    interval: f64,
    max_speed: Option<f64>,
    max_tension: Option<f64>,
}

impl RecordPlugin {
    /// On when the outputs have an `Rrd` (its path is inside the output folder).
    pub fn resolve(outputs: &[OutputSpec]) -> Option<Self> {
        outputs.iter().find_map(|o| match o {
            OutputSpec::Rrd { file, interval, max_speed, max_tension } => {
                Some(RecordPlugin { path: PathBuf::from(file), interval: *interval, max_speed: *max_speed, max_tension: *max_tension })
            }
            _ => None,
        })
    }
}

impl Plugin for RecordPlugin {
    fn name(&self) -> &'static str {
        "record"
    }
    fn writes_outputs(&self) -> bool {
        true
    }
    fn reason(&self) -> String {
        let file = self.path.file_name().map(|f| f.to_string_lossy().into_owned()).unwrap_or_default();
        format!("{file} every {} s", self.interval)
    }
    fn build(&self, ctx: &BuildCtx, world: &mut World, schedule: &mut Schedule) -> Result<(), String> {
        let (interval, max_speed, max_tension) = (self.interval, self.max_speed, self.max_tension);
        // In memory until the file is opened: `flexdem check` builds it too. The wall plugin,
        // built before this one, has spawned the walls.
        let plane_square = ctx.index.particles.plane_square();
        let groups = ctx.index.groups.clone();
        let (rec, id) = new_stream(None, &groups, world, plane_square)?;
        // The series are known once the diagnostics plugin (built before this one) has run.
        let columns = match world.get_resource::<SeriesTable>() {
            Some(t) => t.columns[1..].to_vec(),
            None => [("kinetic_translational", "J"), ("kinetic_rotational", "J"), ("contacts", ""), ("wall_contacts", ""), ("max_bond_tension", "N"), ("broken_bonds", "")]
                .map(|(n, u)| crate::diagnostics::Column::new(n, u))
                .to_vec(),
        };
        // Whichever the build order: the scene watches events if it has their plugin.
        let layout = layout::Layout { columns, events: ctx.plugins.iter().any(|p| p.name() == "events"), duration: ctx.steps as f64 * ctx.dt, from: 0.0 };
        layout.send(&rec).map_err(|e| format!("cannot write the viewer layout: {e}"))?;
        let interval_steps = ((interval / ctx.dt).round() as u64).max(1);
        let path = ctx.out_dir.join(&self.path);
        world.insert_resource(Recorder { rec, path, opened: false, interval_steps, last_frame: None, plane_square, max_speed, max_tension, layout, id, groups });
        // Until the recording is closed (finish_outputs takes it).
        let open = resource_exists::<Recorder>;
        // The series and events of the step first: the frame's flush writes them to the file.
        schedule.add_systems((record_series, record_events, record_frame).chain().run_if(open).in_set(OutputSystems::Recording));
        Ok(())
    }

    fn run_state(&self, state: &mut RunState) {
        // (After the recording is closed there is no id to save.)
        state.custom::<String>("record.recording_id", |world| world.get_resource::<Recorder>().map(|r| r.id.clone()).unwrap_or_default(), restore_id).optional();
    }

    fn open_outputs(&self, world: &mut World) -> Result<(), String> {
        let Clock { step, time, .. } = *world.resource::<Clock>();
        let mut recorder = world.resource_mut::<Recorder>();
        // A continued run's recording is its own file, named after the step it starts at (the
        // first run's, if it is in the same folder, stays as it was), with the first's id.
        if step > 0 {
            let stem = recorder.path.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default();
            recorder.path = recorder.path.with_file_name(format!("{stem}.from_step_{step:09}.rrd"));
        }
        if let Some(dir) = recorder.path.parent() {
            std::fs::create_dir_all(dir).map_err(|e| format!("cannot create the output folder {}: {e}", dir.display()))?;
        }
        // What was logged in memory so far goes to the file first.
        recorder.rec.save(&recorder.path).map_err(|e| format!("cannot create the recording {}: {e}", recorder.path.display()))?;
        recorder.opened = true;
        if step == 0 {
            return Ok(());
        }
        // A continued run: it opens on the state it continues from and plays what is left
        // in the same minute (the frames and series before are in the first run's file;
        // series logged here from t = 0 would open the viewer where no particle is yet).
        let (rec, path) = (recorder.rec.clone(), recorder.path.clone());
        let failed = |e: rerun::RecordingStreamError| format!("cannot write the recording {}: {e}", path.display());
        recorder.layout.from = time;
        recorder.last_frame = Some(step);
        recorder.layout.send(&rec).map_err(failed)?;
        log_frame(world).map_err(failed)
    }

    fn finish_outputs(&self, world: &mut World, _scenario: &str) -> Result<Vec<std::path::PathBuf>, String> {
        let Some(recorder) = world.remove_resource::<Recorder>() else { return Ok(Vec::new()) };
        if !recorder.opened {
            return Ok(Vec::new());
        }
        // The layout again, without the series that never changed (a count that stayed 0):
        // as curves they say nothing.
        let mut layout = recorder.layout.clone();
        if let Some(table) = world.get_resource::<SeriesTable>() {
            layout.columns = (1..table.columns.len()).filter(|&c| table.changes(c)).map(|c| table.columns[c].clone()).collect();
        }
        let resent = if layout.columns.len() < recorder.layout.columns.len() { layout.send(&recorder.rec).map_err(|e| e.to_string()) } else { Ok(()) };
        let flushed = resent.and_then(|()| recorder.rec.flush_blocking().map_err(|e| e.to_string()));
        // Dropping the last handle ends the stream: the file gets its footer.
        let Recorder { rec, path, .. } = recorder;
        drop(rec);
        flushed.map_err(|e| format!("cannot write the recording {}: {e}", path.display()))?;
        Ok(vec![path])
    }
}

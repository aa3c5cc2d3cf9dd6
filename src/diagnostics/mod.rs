//! Diagnostics: time series sampled at an interval, written as CSV (with a summary of
//! every series' peaks and, if asked, one PNG plot per series). Plugin:
//! [`DiagnosticsPlugin`], on only when the scenario has a `Csv` output; each entry of its
//! `series` list adds one system to the Diagnostics stage.
//!
//! Every diagnostic writes its columns into the [`SeriesTable`]; the systems run in the
//! order of the scenario's list, then the row is committed.

pub mod config;
pub mod kinetic;
pub mod approach;
pub mod dead_zone;
pub mod events;
pub mod figures;
pub mod front;
pub mod ledger;
pub mod means;
pub mod resolve;
pub mod series;
pub mod structure_force;
pub mod tension;

pub use crate::world::series::{Column, Diagnostic};
pub use series::{SeriesCsv, SeriesTable};

use crate::bond::{BondState, BondTypes, BrokenBonds};
use crate::broad_phase::NeighborList;
use crate::world::components::*;
use crate::contact::PairContacts;
use crate::output::WriteFailure;
use crate::plugin::{BuildCtx, Plugin};
use crate::world::energy::{kinetic_energy, EnergyTerms};
use crate::world::index::Index;
use crate::world::locate::{At, Source};
use std::path::PathBuf;
use config::{OutputSpec, SeriesSpec};
use crate::schedule::{DiagnosticsSystems, SamplingOnly};
use crate::world::time::Clock;
use crate::wall::WallContacts;
use crate::world::run_state::RunState;
use bevy_ecs::prelude::*;
use glam::DVec3;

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

/// Samples the global series from the world.
pub fn global_sample(world: &mut World) -> GlobalSample {
    let time = world.resource::<Clock>().time;
    let mut q = world.query_filtered::<(&Velocity, &AngularVelocity, &Mass, &MomentOfInertia, &Motion), With<Particle>>();
    let (kinetic_translational, kinetic_rotational) = kinetic_energy(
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
    let mut sums = [(DVec3::ZERO, 0usize); 2];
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

/// The scene-wide series: kinetic energies, contact counts, bonds, an optional span.
struct Global {
    bonds: bool,
    span: Option<(u16, u16)>,
}

/// Every header the scene-wide series may write (with bonds and a span): a diagnostic's
/// name must not make one of these (a `Force` named "wall" would write `wall_contacts`).
pub fn global_headers() -> Vec<String> {
    Global { bonds: true, span: Some((0, 0)) }.columns().iter().map(Column::header).collect()
}

impl Diagnostic for Global {
    fn name(&self) -> String {
        "global".to_owned()
    }
    fn columns(&self) -> Vec<Column> {
        let mut c = vec![
            Column::new("kinetic_translational", "J"),
            Column::new("kinetic_rotational", "J"),
            Column::new("contacts", ""),
            Column::new("wall_contacts", ""),
        ];
        if self.bonds {
            c.extend([Column::new("bonds", ""), Column::new("broken_bonds", ""), Column::new("max_bond_tension", "N")]);
        }
        if self.span.is_some() {
            c.push(Column::new("span", "m"));
        }
        c
    }
    fn sample(&mut self, world: &mut World) -> Vec<f64> {
        let g = global_sample(world);
        let mut v = vec![g.kinetic_translational, g.kinetic_rotational, g.contacts as f64, g.wall_contacts as f64];
        if self.bonds
            && let Some((count, broken, tension)) = bond_sample(world)
        {
            v.extend([count as f64, broken as f64, tension]);
        }
        if let Some(groups) = self.span {
            v.push(group_span(world, groups));
        }
        v
    }
}

/// Particles and walls named by a diagnostic (a structure, an impact target).
#[derive(Clone, Debug, Default)]
pub struct Targets {
    /// Indexed by group: is the group a target?
    pub groups: Vec<bool>,
    /// Indexed by wall: is the wall a target?
    pub walls: Vec<bool>,
}

impl Targets {
    /// Resolves names of groups or walls (checked when the scene was resolved).
    pub fn new(index: &Index, names: &[String]) -> Result<Self, String> {
        let mut t = Targets { groups: vec![false; index.groups.len()], walls: vec![false; index.walls.len()] };
        for name in names {
            match (index.groups.iter().position(|g| g == name), index.walls.iter().position(|w| w == name)) {
                (Some(g), _) => t.groups[g] = true,
                (None, Some(w)) => t.walls[w] = true,
                (None, None) => return Err(format!("\"{name}\" is neither a group nor a wall")),
            }
        }
        Ok(t)
    }
}

/// One component of every particle, indexed by particle id (ids are spawn order; table
/// rows may differ while batches are still spawning).
pub fn by_id<C: Component + Clone>(world: &mut World) -> Vec<C> {
    let mut q = world.query_filtered::<(&ParticleId, &C), With<Particle>>();
    let mut rows: Vec<(u32, C)> = q.iter(world).map(|(id, c)| (id.0, c.clone())).collect();
    rows.sort_unstable_by_key(|r| r.0);
    rows.into_iter().map(|r| r.1).collect()
}

/// What a group's particle touches on a structure.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Touched {
    /// A particle of a target group (its id).
    Particle(u32),
    /// A target wall (its index).
    Wall(u16),
}

/// One touching contact between a particle of a group and a structure.
#[derive(Clone, Copy, Debug)]
pub struct TargetContact {
    /// Id of the group's particle.
    pub particle: u32,
    /// What it touches.
    pub touched: Touched,
    /// Force on the target, N.
    pub force: DVec3,
    /// Contact point, m.
    pub point: DVec3,
}

/// Where a touching contact between a group's particle and a target is stored.
#[derive(Clone, Copy, Debug)]
pub enum Touching {
    /// An entry of the pair list.
    Pair {
        /// Its place in the list.
        k: usize,
        /// The group's particle (id).
        particle: usize,
        /// The target particle (id).
        other: usize,
    },
    /// An entry of the wall contacts.
    Wall {
        /// Its place in the contacts.
        k: usize,
        /// The group's particle (id).
        particle: usize,
        /// The wall's index.
        wall: u16,
    },
}

/// Calls `visit` for every touching contact between a particle of `group` and a target
/// particle or wall, in a fixed order (pairs in list order, then walls by particle);
/// `groups` is every particle's group by id.
pub fn for_each_touching(world: &World, groups: &[u16], group: u16, targets: &Targets, mut visit: impl FnMut(Touching)) {
    // Against walls only, the pair list is not scanned.
    if targets.groups.iter().any(|t| *t)
        && let (Some(list), Some(contacts)) = (world.get_resource::<NeighborList>(), world.get_resource::<PairContacts>())
    {
        for (k, &[i, j]) in list.pairs.iter().enumerate() {
            if contacts.normal[k] == 0.0 {
                continue;
            }
            let (i, j) = (i as usize, j as usize);
            if groups[i] == group && targets.groups[groups[j] as usize] {
                visit(Touching::Pair { k, particle: i, other: j });
            } else if groups[j] == group && targets.groups[groups[i] as usize] {
                visit(Touching::Pair { k, particle: j, other: i });
            }
        }
    }
    if let Some(walls) = world.get_resource::<WallContacts>() {
        for p in 0..walls.start.len().saturating_sub(1) {
            if groups[p] != group {
                continue;
            }
            for k in walls.start[p] as usize..walls.start[p + 1] as usize {
                let wall = walls.keys[k].0;
                if walls.normal[k] != 0.0 && targets.walls[wall as usize] {
                    visit(Touching::Wall { k, particle: p, wall });
                }
            }
        }
    }
}

/// Calls `visit` for every touching contact between a particle of `group` and a target
/// particle or wall, with its force and point, in [`for_each_touching`]'s order.
pub fn for_each_target_contact(world: &mut World, group: u16, targets: &Targets, mut visit: impl FnMut(&TargetContact)) {
    // Group, centre and radius by id, in one pass (a time mean runs this every step).
    let mut q = world.query_filtered::<(&ParticleId, &GroupIndex, &Position, &Radius), With<Particle>>();
    let n = q.iter(world).len();
    let (mut groups, mut x, mut r) = (vec![0u16; n], vec![DVec3::ZERO; n], vec![0.0; n]);
    for (id, g, p, radius) in q.iter(world) {
        let k = id.0 as usize;
        (groups[k], x[k], r[k]) = (g.0, p.0, radius.0);
    }
    let world = &*world;
    for_each_touching(world, &groups, group, targets, |t| match t {
        Touching::Pair { k, particle, other } => {
            let contacts = world.resource::<PairContacts>();
            // The force on the target; the contact point R − δ/2 from the pair's first
            // particle (list order) towards the second.
            let [i, j] = world.resource::<NeighborList>().pairs[k].map(|i| i as usize);
            let sign = if particle == i { -1.0 } else { 1.0 };
            let d = x[j] - x[i];
            let dist = d.length();
            visit(&TargetContact {
                particle: particle as u32,
                touched: Touched::Particle(other as u32),
                force: sign * contacts.output[k].force,
                point: x[i] + (r[i] - 0.5 * (r[i] + r[j] - dist)) * d / dist,
            });
        }
        Touching::Wall { k, particle: p, wall } => {
            let walls = world.resource::<WallContacts>();
            let (n, delta) = walls.geometry[k];
            visit(&TargetContact { particle: p as u32, touched: Touched::Wall(wall), force: -walls.force[k], point: x[p] + (r[p] - 0.5 * delta) * n });
        }
    });
}

/// The group index of a name (checked when the scene was resolved).
pub fn group_index(index: &Index, name: &str) -> Result<u16, String> {
    index.group(name).ok_or_else(|| {
        format!("a diagnostic names the group \"{name}\", but no generator has that name (groups: {:?})", index.groups)
    })
}

fn build_diagnostic(spec: &SeriesSpec, index: &Index, terms: &EnergyTerms) -> Result<Box<dyn Diagnostic>, String> {
    Ok(match spec {
        SeriesSpec::Kinetic { group, impact } => {
            Box::new(kinetic::GroupKinetic::new(group, group_index(index, group)?, impact))
        }
        SeriesSpec::DeadZone { group, min, max, rest_speed } => {
            Box::new(dead_zone::DeadZone { name: group.clone(), group: group_index(index, group)?, min: *min, max: *max, rest_speed: *rest_speed })
        }
        SeriesSpec::Approach { group, min, max } => {
            Box::new(approach::Approach { name: group.clone(), group: group_index(index, group)?, min: *min, max: *max })
        }
        SeriesSpec::Energy => Box::new(ledger::EnergyLedger::new(terms)),
        SeriesSpec::Front { group, direction } => {
            Box::new(front::Front { name: group.clone(), group: group_index(index, group)?, direction: direction.normalize() })
        }
        SeriesSpec::Cable { group, direction } => Box::new(tension::CableTension::new(group, group_index(index, group)?, *direction)),
        SeriesSpec::Mesh { group } => Box::new(tension::MeshTension { name: group.clone(), group: group_index(index, group)? }),
        SeriesSpec::Force { name, group, on, normal, area_cell } => Box::new(structure_force::StructureForce {
            name: name.clone(),
            group: group_index(index, group)?,
            targets: Targets::new(index, on)?,
            normal: normal.normalize(),
            area_cell: *area_cell,
        }),
    })
}

/// Ordering slots of the Diagnostics stage: one per diagnostic, then the commit.
#[derive(SystemSet, Clone, Copy, Debug, PartialEq, Eq, Hash)]
struct SeriesSlot(usize);

/// Every interval; in the sampling pass (t = 0, the end of a run), unless this step has
/// its row already.
fn sample_due(clock: Res<Clock>, table: Res<SeriesTable>, sampling: Option<Res<SamplingOnly>>) -> bool {
    match sampling {
        Some(_) => table.sampled_step != Some(clock.step),
        None => clock.step % table.interval_steps == 0,
    }
}

/// Every step, and in the sampling passes (t = 0, the end of a run).
fn every_step(clock: Res<Clock>, table: Res<SeriesTable>, sampling: Option<Res<SamplingOnly>>) -> bool {
    sampling.is_none() || sample_due(clock, table, sampling)
}

fn close_means(mut table: ResMut<SeriesTable>, mut means: ResMut<means::TimeMeans>) {
    means.close_interval(&mut table.current);
}

fn commit_row(clock: Res<Clock>, mut table: ResMut<SeriesTable>, mut failure: ResMut<WriteFailure>) {
    table.current[0] = clock.time;
    if let Err(e) = table.commit(clock.step) {
        failure.report(e);
    }
}

/// The diagnostics of the series, in column order (a resource, so a checkpoint reaches what
/// they carry from sample to sample).
#[derive(Resource)]
pub struct SeriesSources(pub Vec<Box<dyn Diagnostic>>);

/// Time series, CSV, summary and plots.
pub struct DiagnosticsPlugin {
    file: PathBuf,
    interval: f64,
    span: Option<(String, String)>,
    series: Vec<SeriesSpec>,
    means: Vec<means::MeanSpec>,
    plots: Option<PlotsSpec>,
    bonds: bool,
}

/// The `Plots` output as written, with the scenario text to point at a listed column that
/// the run turns out not to have (its columns are known only once every plugin is built).
struct PlotsSpec {
    dir: PathBuf,
    series: Vec<String>,
    output: usize,
    src: Source,
}

impl DiagnosticsPlugin {
    /// On when the outputs have a `Csv` (its paths are inside the output folder); `bonds`
    /// adds the bond columns to the global series.
    pub fn resolve(outputs: &[OutputSpec], bonds: bool, src: &Source) -> Option<Self> {
        let (file, interval, span, series, means) = outputs.iter().find_map(|o| match o {
            OutputSpec::Csv { file, interval, span, series, means } => Some((file, *interval, span, series, means)),
            _ => None,
        })?;
        let plots = outputs.iter().enumerate().find_map(|(output, o)| match o {
            OutputSpec::Plots { dir, series } => Some(PlotsSpec { dir: PathBuf::from(dir), series: series.clone(), output, src: src.clone() }),
            _ => None,
        });
        Some(DiagnosticsPlugin { file: PathBuf::from(file), interval, span: span.clone(), series: series.clone(), means: means.clone(), plots, bonds })
    }

    /// The energy ledger is among the series.
    pub fn ledger(&self) -> bool {
        self.series.iter().any(|s| matches!(s, SeriesSpec::Energy))
    }
}

impl Plugin for DiagnosticsPlugin {
    fn name(&self) -> &'static str {
        "diagnostics"
    }
    fn writes_outputs(&self) -> bool {
        true
    }
    fn reason(&self) -> String {
        let file = self.file.file_name().map(|f| f.to_string_lossy().into_owned()).unwrap_or_default();
        format!("{file} every {} s, {} series", self.interval, self.series.len())
    }
    fn build(&self, ctx: &BuildCtx, world: &mut World, schedule: &mut Schedule) -> Result<(), String> {
        let index = ctx.index;
        let span = match &self.span {
            Some((a, b)) => Some((group_index(index, a)?, group_index(index, b)?)),
            None => None,
        };
        let mut diagnostics: Vec<Box<dyn Diagnostic>> = vec![Box::new(Global { bonds: self.bonds, span })];
        // The energy terms every plugin registered (built before this one), and their series.
        let terms = world.resource::<EnergyTerms>().clone();
        for spec in &self.series {
            diagnostics.push(build_diagnostic(spec, index, &terms)?);
        }
        diagnostics.extend(ctx.plugins.iter().flat_map(|p| p.series()));
        let mut table = SeriesTable::new(ctx.out_dir.join(&self.file), (self.interval / ctx.dt).round() as u64);
        let mut placed = Vec::new();
        for d in diagnostics {
            let columns = d.columns();
            if let Some(twice) = columns.iter().find(|c| table.column(&c.header()).is_some()) {
                return Err(format!("two diagnostics write the series \"{}\": each group or name may appear once per kind", twice.header()));
            }
            let count = columns.len();
            placed.push((table.add_columns(columns), count, d));
        }
        let means = means::TimeMeans::new(&self.means, &mut table, self.interval)?;
        if let Some(p) = &self.plots {
            let plots = series::Plots::new(ctx.out_dir.join(&p.dir), &p.series, &table.columns).map_err(|(item, why)| {
                let at = [At::Field("outputs"), At::Item(p.output), At::Field("series"), At::Item(item)];
                p.src.error_in(&at, why).to_string()
            })?;
            table.plots = Some(plots);
        }
        let sources: Vec<usize> = means.sources().collect();
        let count = placed.len();
        let mut boxed = SeriesSources(Vec::new());
        for (slot, (first, len, d)) in placed.into_iter().enumerate() {
            let name = format!("diagnostics::{}", d.name());
            boxed.0.push(d);
            let system = IntoSystem::into_system(move |world: &mut World| {
                let values = world.resource_scope(|world, mut sources: Mut<SeriesSources>| sources.0[slot].sample(world));
                world.resource_mut::<SeriesTable>().current[first..first + values.len()].copy_from_slice(&values);
            })
            .with_name(name);
            schedule.configure_sets(SeriesSlot(slot).in_set(DiagnosticsSystems::Series));
            if slot > 0 {
                schedule.configure_sets(SeriesSlot(slot).after(SeriesSlot(slot - 1)));
            }
            // A column that is averaged is measured at every step.
            if sources.iter().any(|c| (first..first + len).contains(c)) {
                schedule.add_systems(system.run_if(every_step).in_set(SeriesSlot(slot)));
            } else {
                schedule.add_systems(system.run_if(sample_due).in_set(SeriesSlot(slot)));
            }
        }
        schedule.configure_sets(SeriesSlot(count).in_set(DiagnosticsSystems::Series).after(SeriesSlot(count - 1)));
        if sources.is_empty() {
            schedule.add_systems(commit_row.run_if(sample_due).in_set(SeriesSlot(count)));
        } else {
            schedule.add_systems((means::accumulate_means, close_means.run_if(sample_due), commit_row.run_if(sample_due)).chain().in_set(SeriesSlot(count)));
            world.insert_resource(means);
        }
        world.insert_resource(table);
        world.insert_resource(boxed);
        Ok(())
    }
    fn run_state(&self, state: &mut RunState) {
        state.part::<SeriesTable, _>("diagnostics.series", SeriesTable::saved, SeriesTable::restore);
        state.part::<SeriesSources, _>("diagnostics.sources", |s| s.0.iter().map(|d| d.save_state()).collect::<Vec<_>>(), |s, saved| {
            s.0.iter_mut().zip(saved).try_for_each(|(d, bytes)| d.restore_state(&bytes))
        });
        state.resource::<means::TimeMeans>("diagnostics.means");
    }
    fn open_outputs(&self, world: &mut World) -> Result<(), String> {
        world.resource_mut::<SeriesTable>().open()
    }
    fn finish_outputs(&self, world: &mut World, scenario: &str) -> Result<Vec<std::path::PathBuf>, String> {
        world.resource_mut::<SeriesTable>().finish(scenario)
    }
}

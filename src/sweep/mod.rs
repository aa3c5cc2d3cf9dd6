//! `flexdem sweep`: error against run time. A sweep file names a base scenario, knobs and
//! their values (time step, shear-modulus scale, skin), observables (a column of the
//! series and what is taken of it), a reference (an analytic value, or the finest setting)
//! and an ensemble of perturbed runs per setting. The runs go one after the other; each
//! is recorded in `runs/<name>/sweep.csv` as it ends, so an interrupted sweep resumes
//! where it stopped; the report (`sweep.md`, plots of error against wall time) follows
//! from that file alone.

pub mod config;
pub mod observe;
pub mod record;
pub mod report;

use crate::diagnostics::config::OutputSpec;
use crate::diagnostics::SeriesTable;
use crate::scenario::{load_ron, Scenario};
use crate::spawn::config::Perturbation;
use crate::world::error::ScenarioError;
use crate::world::locate::{At, Source};
use crate::{RunError, Scene, Simulation};
use config::{Knob, SweepSpec};
use record::RunRecord;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// A loaded sweep: its file, its settings and where its runs go.
pub struct Sweep {
    /// The sweep file as written.
    pub spec: SweepSpec,
    /// Its text, for located errors.
    pub source: Source,
    /// The base scenario's path.
    pub scenario: PathBuf,
    /// Output folder (`runs/<name>` by default).
    pub out_dir: PathBuf,
    /// Every combination of knob values, in run order: the value index of each knob.
    pub settings: Vec<Vec<usize>>,
}

/// One run of the sweep: a setting and an ensemble member (0: unperturbed).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct RunKey {
    /// Index in [`Sweep::settings`].
    pub setting: usize,
    /// Ensemble member.
    pub member: usize,
}

impl Sweep {
    /// Reads a sweep file; errors are located in it (or in the base scenario).
    pub fn load(path: &Path) -> Result<Sweep, ScenarioError> {
        let file = path.display().to_string();
        let text = std::fs::read_to_string(path).map_err(|e| ScenarioError::file(&file, format!("cannot read the sweep: {e}")))?;
        let spec: SweepSpec = load_ron(&file, &text)?;
        let source = Source { file, text };
        let scenario = path.parent().unwrap_or(Path::new(".")).join(&spec.scenario);
        let sweep = Sweep { out_dir: Path::new("runs").join(&spec.name), settings: product(&spec.knobs), spec, source, scenario };
        sweep.check()?;
        Ok(sweep)
    }

    fn check(&self) -> Result<(), ScenarioError> {
        let s = &self.spec;
        let src = &self.source;
        if s.name.is_empty() || s.name.contains(['/', '\\']) || s.name.starts_with('.') {
            return Err(src.error_in(&[At::Field("name")], "the sweep's name names its output folder runs/<name>: it must be a plain, non-empty file name"));
        }
        if s.knobs.is_empty() {
            return Err(src.error_in(&[At::Field("knobs")], "a sweep needs at least one knob").with_hint("e.g. knobs: [Dt([RayleighFraction(0.1), RayleighFraction(0.2)])]"));
        }
        for (k, knob) in s.knobs.iter().enumerate() {
            if knob.is_empty() {
                return Err(src.error_in(&[At::Field("knobs"), At::Item(k)], "this knob has no values"));
            }
            if let Some(k2) = s.knobs[..k].iter().position(|o| o.name() == knob.name()) {
                return Err(src.error_in(&[At::Field("knobs"), At::Item(k)], format!("the knob {} is given twice (also item {k2})", knob.name())));
            }
            let bad = match knob {
                Knob::ShearModulusScale { values, .. } | Knob::Skin(values) => values.iter().find(|v| !(v.is_finite() && **v > 0.0)).copied(),
                Knob::RollingFrictionScale(values) => values.iter().find(|v| !(v.is_finite() && **v >= 0.0)).copied(),
                Knob::Dt(_) | Knob::SlidingSpring(_) | Knob::FrictionLimit(_) | Knob::DashpotVelocity(_) | Knob::RollingModel(_) => None,
            };
            if let Some(v) = bad {
                return Err(src.error_in(&[At::Field("knobs"), At::Item(k)], format!("{v} is not a positive finite number (≥ 0 for a rolling-friction scale)")));
            }
        }
        if s.observables.is_empty() {
            return Err(src.error_in(&[At::Field("observables")], "a sweep needs at least one observable")
                .with_hint("e.g. observables: [(name: \"peak_force\", column: \"barrier_normal_force_N\", measure: Max)]"));
        }
        for (k, o) in s.observables.iter().enumerate() {
            if s.observables[..k].iter().any(|p| p.name == o.name) {
                return Err(src.error_in(&[At::Field("observables"), At::Item(k), At::Field("name")], format!("two observables are named \"{}\"", o.name)));
            }
            if let Some(scale) = o.scale.filter(|c| !(c.is_finite() && *c > 0.0)) {
                return Err(src.error_in(&[At::Field("observables"), At::Item(k), At::Field("scale")], format!("a scale of {scale} makes no relative error")).with_hint("give a positive value"));
            }
            if let Some(r) = o.reference.filter(|r| !(r.is_finite() && (*r != 0.0 || o.scale.is_some()))) {
                return Err(src
                    .error_in(&[At::Field("observables"), At::Item(k), At::Field("reference")], format!("a reference of {r} has no relative error"))
                    .with_hint("errors are relative to the reference: give a finite, non-zero value, leave it out to compare with the reference setting, or give the scale the error is relative to (scale: 1 for a quantity that is already relative)"));
            }
        }
        if s.reference_setting >= self.settings.len() {
            return Err(src.error_in(&[At::Field("reference_setting")], format!("there are {} settings (0 to {})", self.settings.len(), self.settings.len() - 1)));
        }
        if s.ensemble.runs == 0 {
            return Err(src.error_in(&[At::Field("ensemble"), At::Field("runs")], "an ensemble needs at least one run"));
        }
        Ok(())
    }

    /// Whether recorded runs belong to this sweep: each row's setting exists with the same
    /// label, and its member is within the ensemble. The error names the first that does not.
    pub fn check_recorded(&self, runs: &[RunRecord], csv: &Path) -> Result<(), String> {
        for r in runs {
            let expected = (r.setting < self.settings.len()).then(|| self.label(r.setting));
            if expected.as_deref() != Some(r.label.as_str()) || r.member >= self.spec.ensemble.runs {
                return Err(format!(
                    "{} holds run (setting {}, member {}: {}), which this sweep file does not make ({}): move the file away to start afresh",
                    csv.display(),
                    r.setting,
                    r.member,
                    r.label,
                    expected.map_or("no such setting".to_owned(), |l| format!("its setting {} is {l}, with {} members", r.setting, self.spec.ensemble.runs))
                ));
            }
        }
        Ok(())
    }

    /// Every run, in order: setting by setting, each ensemble member.
    pub fn runs(&self) -> Vec<RunKey> {
        (0..self.settings.len()).flat_map(|setting| (0..self.spec.ensemble.runs).map(move |member| RunKey { setting, member })).collect()
    }

    /// The setting as text: `dt=RayleighFraction(0.1) skin=0.002`.
    pub fn label(&self, setting: usize) -> String {
        let values = &self.settings[setting];
        self.spec.knobs.iter().zip(values).map(|(knob, &v)| format!("{}={}", knob.name(), knob.value_text(v))).collect::<Vec<_>>().join(" ")
    }

    /// The scene of one run: the base scenario with the setting's knob values, member's
    /// perturbation and only its `Csv` output, written to `<out_dir>/s<setting>_m<member>/`.
    pub fn scene(&self, run: RunKey) -> Result<Scene, ScenarioError> {
        let values = self.settings[run.setting].clone();
        let knobs = self.spec.knobs.clone();
        let jitter = self.spec.ensemble.jitter;
        let mut unknown: Option<(usize, String)> = None;
        let mut scene = Scene::load_edited(&self.scenario, |s: &mut Scenario| {
            for (k, (knob, &v)) in knobs.iter().zip(&values).enumerate() {
                match knob {
                    Knob::Dt(steps) => s.solver.dt = steps[v],
                    Knob::Skin(skins) => s.solver.skin = Some(skins[v]),
                    Knob::SlidingSpring(variants) => s.solver.sliding_spring = variants[v],
                    Knob::FrictionLimit(variants) => s.solver.friction_limit = variants[v],
                    Knob::DashpotVelocity(variants) => s.solver.dashpot_velocity = variants[v],
                    Knob::RollingModel(variants) => s.solver.rolling_model = variants[v],
                    Knob::RollingFrictionScale(scales) => s.interactions.iter_mut().for_each(|i| i.rolling_friction *= scales[v]),
                    Knob::ShearModulusScale { materials, values } => {
                        for name in materials {
                            match s.materials.iter_mut().find(|m| &m.name == name) {
                                Some(m) => {
                                    m.youngs_modulus = m.youngs_modulus.map(|e| e * values[v]);
                                    m.shear_modulus = m.shear_modulus.map(|g| g * values[v]);
                                }
                                None => unknown = Some((k, name.clone())),
                            }
                        }
                    }
                }
            }
            // Member 0 is the scene as written minus any perturbation; the others are seeded by their number.
            s.solver.perturb = (run.member > 0).then_some(Perturbation { size: jitter, seed: run.member as u64 });
            s.outputs.retain(|o| matches!(o, OutputSpec::Csv { .. }));
        })?;
        if let Some((k, name)) = unknown {
            return Err(self.source.error_in(&[At::Field("knobs"), At::Item(k), At::Field("materials")], format!("the scenario has no material \"{name}\"")));
        }
        scene.out_dir = self.out_dir.join(format!("s{}_m{}", run.setting, run.member));
        Ok(scene)
    }

    /// Checks that the base scenario writes every observable's column: builds the first
    /// run's simulation (no file is touched) and looks at its series.
    pub fn check_columns(&self, scene: &Scene) -> Result<(), ScenarioError> {
        let sim = Simulation::build(scene).map_err(|e| ScenarioError::file(&self.scenario.display().to_string(), e))?;
        let Some(table) = sim.world.get_resource::<SeriesTable>() else {
            return Err(self.source.error_in(&[At::Field("scenario")], "the base scenario has no Csv output: the observables read its columns")
                .with_hint("add Csv(file: \"series.csv\", interval: …, series: […]) to its outputs"));
        };
        for (k, o) in self.spec.observables.iter().enumerate() {
            if table.column(&o.column).is_none() {
                let headers: Vec<String> = table.columns.iter().map(|c| c.header()).collect();
                return Err(self
                    .source
                    .error_in(&[At::Field("observables"), At::Item(k), At::Field("column")], format!("the scenario's series have no column \"{}\"", o.column))
                    .with_hint(format!("its columns: {}", headers.join(", "))));
            }
        }
        Ok(())
    }
}

/// Every combination of knob values, the first knob varying slowest.
fn product(knobs: &[Knob]) -> Vec<Vec<usize>> {
    knobs.iter().fold(vec![Vec::new()], |acc, knob| {
        acc.into_iter().flat_map(|prefix| (0..knob.len()).map(move |v| [prefix.clone(), vec![v]].concat())).collect()
    })
}

/// How one run ended.
pub enum Outcome {
    /// It ran (to its end, or to a stop that its record states).
    Recorded(RunRecord),
    /// A signal asked the sweep to stop: the run is not recorded.
    Interrupted {
        /// The signal number.
        signal: i32,
    },
}

/// Runs one scene to its end and measures it. `progress` is called every step with the
/// step number; `stop` ends the run early (an interrupted sweep). An error is a scene that
/// could not be set up (an output folder that cannot be created).
pub fn run_one(sweep: &Sweep, run: RunKey, scene: &Scene, stop: crate::interrupt::StopRequest, mut progress: impl FnMut(u64)) -> Result<Outcome, String> {
    let mut sim = Simulation::new(scene)?;
    sim.stop_on(stop);
    let steps = sim.total_steps;
    let start = Instant::now();
    let result = sim.run_steps(steps, |clock| progress(clock.step));
    let wall = start.elapsed().as_secs_f64();
    let finished = sim.finish(&scene.name);
    let status = match (&result, &finished) {
        (Err(RunError::Interrupted { signal, .. }), _) => return Ok(Outcome::Interrupted { signal: *signal }),
        (Err(e), _) => format!("stopped: {e}"),
        (Ok(()), Err(e)) => format!("output failed: {e}"),
        (Ok(()), Ok(_)) => "ok".to_owned(),
    };
    let table = sim.world.resource::<SeriesTable>();
    let observables = sweep
        .spec
        .observables
        .iter()
        .map(|o| table.column(&o.column).and_then(|c| observe::measure(&table.series(c), o.measure)))
        .collect();
    Ok(Outcome::Recorded(RunRecord {
        setting: run.setting,
        member: run.member,
        label: sweep.label(run.setting),
        dt: scene.dt,
        steps: sim.clock().step,
        particles: scene.particle_count(),
        wall,
        status,
        observables,
    }))
}

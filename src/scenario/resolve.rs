//! The resolution pipeline: a parsed [`Scenario`] becomes a [`Scene`], read top to bottom.
//! Each section is resolved by the plugin that owns it; what one needs from another is an
//! argument, so the order is checked by the compiler. The list of plugins below is also
//! their build order. A new plugin is one more line here.

use super::checks::{check_initial_overlaps, check_names};
use super::scene::{Scene, MAX_ADVISED_FRACTION};
use super::{Scenario, Solver, TimeStep};
use crate::bond::resolve::{resolve_auto_bonds, resolve_bond_types};
use crate::bond::{BondPlugin, BreakagePlugin};
use crate::broad_phase::{self, BroadPhasePlugin};
use crate::contact::resolve::resolve_interactions;
use crate::contact::rolling::RollingModel;
use crate::contact::{ContactConfig, ContactLaw, ParticleContactPlugin};
use crate::diagnostics::resolve::check_output_names;
use crate::diagnostics::DiagnosticsPlugin;
use crate::dissipator::DissipatorPlugin;
use crate::dump::DumpPlugin;
use crate::external::{DampingPlugin, LoadPlugin};
use crate::integrate::IntegratePlugin;
use crate::plugin::Plugin;
use crate::spawn::resolve::resolve_generators;
use crate::spawn::SpawnPlugin;
use crate::wall::resolve::resolve_walls;
use crate::wall::{PenetrationLimits, WallContactPlugin};
use crate::world::error::ScenarioError;
use crate::world::index::Index;
use crate::world::locate::{At, Source};
use crate::world::material::resolve_materials;
use crate::world::stability::StepBound;
use glam::DVec3;
use std::path::Path;
use std::sync::Arc;

/// Resolves a parsed scenario (relative asset paths are taken from `base`).
pub fn resolve(s: &Scenario, src: &Source, base: &Path) -> Result<Scene, ScenarioError> {
    check_names(s, src)?;
    let materials = resolve_materials(&s.materials, src)?;
    let bond_types = resolve_bond_types(&s.bond_types, src)?;
    let spawned = resolve_generators(&s.generators, &materials, &bond_types, s.solver.max_particles, s.solver.perturb, src)?;
    let auto_bonds = resolve_auto_bonds(&s.auto_bonds, &materials, &bond_types, src)?;
    let walls = resolve_walls(&s.walls, &materials, base, src)?;
    let wall_materials: Vec<u16> = walls.iter().map(|w| w.material).collect();
    let interactions = resolve_interactions(&s.interactions, &materials, &spawned.materials_used, &wall_materials, src)?;
    check_initial_overlaps(&spawned.batches, &walls, &auto_bonds, &s.generators, s.solver.overlap_tolerance, src)?;
    let wall_names: Vec<String> = walls.iter().map(|w| w.name.clone()).collect();
    #[cfg(not(feature = "record"))]
    if s.outputs.iter().any(|o| matches!(o, crate::diagnostics::config::OutputSpec::Rrd { .. })) {
        return Err(src
            .error_in(&[At::Field("outputs")], "this flexdem was built without the `record` feature, so it cannot write .rrd files")
            .with_hint("build with the default features (cargo build --release)"));
    }
    check_output_names(&s.outputs, &spawned.groups, &wall_names, src)?;
    let index = Index { materials, interactions, groups: spawned.groups.clone(), walls: wall_names, particles: spawned.summary };
    let out_dir = Path::new("runs").join(&s.name);

    let contact = ContactConfig::new(
        ContactLaw { normal_force: s.solver.normal_force, sliding_spring: s.solver.sliding_spring, friction_limit: s.solver.friction_limit },
        s.solver.rolling_model,
        &index.interactions,
    );
    let skin = broad_phase::skin(s.solver.skin, &index.particles);
    let penetration = PenetrationLimits { warning: s.solver.wall_penetration_warning, stop: s.solver.max_wall_penetration };
    let particles: Vec<_> = spawned.batches.iter().flat_map(|b| &b.particles).collect();
    let generated_bonds = spawned.batches.iter().map(|b| (b.start_time, b.bonds.clone())).collect();
    let start_from = match &s.start_from {
        Some(file) => Some(start_state(s, &base.join(file), src)?),
        None => None,
    };
    let bonds = BondPlugin::resolve(&bond_types, &auto_bonds, generated_bonds, &particles)
        .map(|b| match &start_from {
            Some((_, fired, loaded)) => b.fired_before(fired, *loaded),
            None => b,
        });
    let breakage = BreakagePlugin::resolve(bonds.as_ref(), !s.outputs.is_empty());
    let loads = spawned
        .batches
        .iter()
        .filter(|b| b.load != DVec3::ZERO)
        .flat_map(|b| b.particles.iter().map(move |p| (p.id.0, b.load)))
        .collect();
    let dissipators = DissipatorPlugin::resolve(&s.dissipators, &index, &particles, src)?;
    let diagnostics = DiagnosticsPlugin::resolve(&s.outputs, bonds.is_some(), src);
    let dumps = DumpPlugin::resolve(&s.outputs, s.solver.duration, bonds.is_some(), src)?;
    let ledger = diagnostics.as_ref().is_some_and(|d| d.ledger());

    let mut plugins = Plugins::default();
    plugins.add_some(SpawnPlugin::resolve(&spawned.batches, &spawned.groups, s.solver.overlap_tolerance, &auto_bonds));
    plugins.add(IntegratePlugin::new(s.solver.damping, s.solver.dashpot_velocity));
    plugins.add_some(BroadPhasePlugin::resolve(skin, &index.particles));
    plugins.add_some(ParticleContactPlugin::resolve(contact, &index.particles));
    plugins.add_some(WallContactPlugin::resolve(&walls, contact, penetration, skin, &index.particles));
    plugins.add_some(bonds);
    plugins.add_some(breakage);
    plugins.add_some(LoadPlugin::resolve(loads));
    plugins.add_some(DampingPlugin::resolve(s.solver.damping));
    plugins.add_some(dissipators);
    plugins.add_some(crate::diagnostics::events::EventsPlugin::resolve(&s.outputs));
    plugins.add_some(diagnostics);
    #[cfg(feature = "record")]
    plugins.add_some(crate::record::RecordPlugin::resolve(&s.outputs));
    plugins.add_some(dumps);

    // The Hertz contact's bound (any contact, with particles or walls), then the plugins'.
    let rayleigh = StepBound { dt: spawned.rayleigh_dt, what: "Rayleigh", particle: None };
    let binding = plugins.0.iter().filter_map(|p| p.step_bound()).fold(rayleigh, StepBound::min);
    let mut warnings = Vec::new();
    let dt = choose_dt(&s.solver, spawned.rayleigh_dt, binding, src, &mut warnings)?;
    // Measured (docs/error_vs_runtime.md §1c): predicted dashpots with rolling friction go
    // wrong between about 17 and 30 % of the Rayleigh step (losses doubled, ledger off 34 %).
    let fraction = dt / spawned.rayleigh_dt;
    if s.solver.dashpot_velocity == crate::world::kicks::DashpotVelocity::Predicted
        && s.interactions.iter().any(|i| i.rolling_friction > 0.0)
        && fraction > 0.15
    {
        warnings.push(
            src.error_in(
                &[At::Field("solver"), At::Field("dashpot_velocity")],
                format!("Predicted dashpots with rolling friction at {:.0} % of the Rayleigh step: above 15 % they were measured to double the dashpot losses of a dense layer", 100.0 * fraction),
            )
            .with_hint("use the default HalfStep, or a step below 15 % of the Rayleigh step (docs/error_vs_runtime.md §1c)"),
        );
    }
    // Measured (docs/error_vs_runtime.md §4): the constant rolling torque chatters near rest,
    // and a pile's impulse, deposit and static load move with the step beyond their spread.
    if s.solver.rolling_model == RollingModel::ConstantTorque && s.interactions.iter().any(|i| i.rolling_friction > 0.0) && fraction > 0.05 {
        warnings.push(
            src.error_in(
                &[At::Field("solver"), At::Field("rolling_model")],
                format!("the constant rolling torque at {:.0} % of the Rayleigh step: where particles come to rest its results depend on the step (measured: the rigid study's impulse 20 % lower at 20 % than at 5 %; a column that stands at 5 % collapses at 20 %)", 100.0 * fraction),
            )
            .with_hint("use rolling_model: ElasticPlastic (on the same study: within its ensemble's spread at 10 %, 6 % low in impulse at 20 %; docs/error_vs_runtime.md §4), or 5 % of the Rayleigh step"),
        );
    }
    let spawn_times = spawned.batches.iter().filter_map(|b| Some((b.particles.first()?.id.0, b.start_time))).collect();
    let steps = (s.solver.duration / dt).round() as u64;
    let asked = s.outputs.iter().find_map(|o| match o {
        crate::diagnostics::config::OutputSpec::Checkpoint { dir, interval, times } => Some((dir.as_str(), *interval, times.as_slice())),
        _ => None,
    });
    let checkpoints = crate::checkpoint::plan(asked, !s.outputs.is_empty(), dt, steps, index.particles.count);
    Ok(Scene {
        name: s.name.clone(),
        out_dir,
        dt,
        duration: s.solver.duration,
        gravity: s.solver.gravity,
        threads: s.solver.threads,
        rayleigh_dt: spawned.rayleigh_dt,
        binding,
        energy_input: plugins.0.iter().any(|p| p.energy_input()),
        ledger,
        index,
        walls,
        spawn_times,
        checkpoints,
        start_from: start_from.map(|s| Arc::new(s.0)),
        plugins: plugins.0,
        warnings,
    })
}

/// The enabled plugins, in build order.
#[derive(Default)]
struct Plugins(Vec<Arc<dyn Plugin>>);

impl Plugins {
    fn add(&mut self, plugin: impl Plugin + 'static) {
        self.0.push(Arc::new(plugin));
    }
    fn add_some(&mut self, plugin: Option<impl Plugin + 'static>) {
        if let Some(p) = plugin {
            self.add(p);
        }
    }
}

/// The time step the solver section asks for, checked against the binding bound (and the
/// global damping against it); warnings above [`MAX_ADVISED_FRACTION`] of the bound.
fn choose_dt(solver: &Solver, rayleigh_dt: f64, binding: StepBound, src: &Source, warnings: &mut Vec<ScenarioError>) -> Result<f64, ScenarioError> {
    let dt_at = [At::Field("solver"), At::Field("dt")];
    let dt = match solver.dt {
        TimeStep::Fixed(dt) => dt,
        TimeStep::RayleighFraction(f) if rayleigh_dt.is_finite() => f * rayleigh_dt,
        TimeStep::RayleighFraction(_) => {
            return Err(src
                .error_in(&dt_at, "RayleighFraction needs particles to define the Rayleigh step")
                .with_hint("give the step as Fixed(seconds)"));
        }
    };
    let StepBound { dt: limit, what: which, particle } = binding;
    if dt > limit && !solver.allow_unstable_dt {
        let set_by = particle.map(|p| format!(" (set by particle {p})")).unwrap_or_default();
        return Err(src
            .error_in(&dt_at, format!("the time step {dt:.4e} s is above the {which} limit {limit:.4e} s{set_by}: the run would be unstable"))
            .with_hint(format!(
                "use dt: Fixed({:.2e}) (20 % of the limit) or smaller; set allow_unstable_dt: true only to test instability",
                0.2 * limit
            )));
    }
    if dt > MAX_ADVISED_FRACTION * limit && dt <= limit {
        warnings.push(
            src.error_in(
                &dt_at,
                format!(
                    "the time step is {:.0} % of the {which} limit: above {:.0} % contacts are resolved in few steps and energy errors grow",
                    100.0 * dt / limit,
                    100.0 * MAX_ADVISED_FRACTION
                ),
            )
            .with_hint("EDEM's guidance is 10–40 % of the Rayleigh step"),
        );
    }
    // The damped velocity is multiplied by (1 − c Δt) per step: at c Δt ≥ 1 it reverses.
    let c_dt = solver.damping * dt;
    if c_dt >= 1.0 && !solver.allow_unstable_dt {
        return Err(src
            .error_in(
                &[At::Field("solver"), At::Field("damping")],
                format!("global damping c Δt = {c_dt:.3} ≥ 1: each step would reverse the particles' velocities instead of damping them"),
            )
            .with_hint(format!("use damping below {:.3e} 1/s (0.1 / Δt) for quasi-static settling", 0.1 / dt)));
    }
    Ok(dt)
}

/// The checkpoint a scene starts from, read and checked against the scenario (a located
/// error names each difference that forbids it), with the auto-bonding rules that had fired
/// in it and its particle count.
fn start_state(s: &Scenario, path: &Path, src: &Source) -> Result<(crate::checkpoint::Checkpoint, Vec<usize>, u32), ScenarioError> {
    let at = [At::Field("start_from")];
    let checkpoint = crate::checkpoint::Checkpoint::read(path).map_err(|e| {
        src.error_in(&at, e).with_hint("run the scenario that writes this checkpoint first (its `Checkpoint` output; a shipped scene's header names that run), or give the path of one, relative to this file")
    })?;
    let saved = super::parse_str(&format!("{} (its scenario)", path.display()), &checkpoint.scenario).map_err(|e| src.error_in(&at, e.to_string()))?;
    let differences = super::restart::start_differences(&saved, s, checkpoint.time, checkpoint.dt);
    if !differences.is_empty() {
        return Err(src
            .error_in(&at, format!("this scene cannot start from {}:\n  {}", path.display(), differences.join("\n  ")))
            .with_hint("a scene started from a checkpoint keeps the materials, bond types and generators of the bodies it holds; walls, interactions, solver and later generators may change"));
    }
    let loaded = crate::checkpoint::particles::count(&checkpoint.sections).map_err(|e| src.error_in(&at, e))?;
    let fired = super::restart::fired_rules(&saved, s, checkpoint.time, checkpoint.dt);
    Ok((checkpoint, fired, loaded))
}

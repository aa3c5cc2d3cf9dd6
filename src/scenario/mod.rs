//! The scenario file: its root (this file: one field per section, each section's types
//! from the plugin that owns it), parsing with located errors ([`load`]) and the resolution
//! pipeline into a runnable [`Scene`] ([`resolve`]).
//!
//! Every struct rejects unknown fields; numbers that must be positive are checked while
//! parsing, so the error points at the offending value. `scenarios/*.ron` are commented
//! examples of every field.

mod checks;
mod load;
pub mod resolve;
pub mod restart;
mod scene;

pub use crate::world::error::ScenarioError;
pub use crate::world::locate::{At, Source};
pub use load::{load_file, load_ron, parse_str};
pub use crate::spawn::SpawnBatch;
pub use scene::Scene;

// Each section's types belong to the plugin that reads them.
pub use crate::bond::config::{AutoBondSpec, BondRadius, BondTypeSpec};
pub use crate::contact::config::InteractionSpec;
pub use crate::diagnostics::config::{OutputSpec, SeriesSpec};
pub use crate::spawn::config::{GeneratorSpec, Layout, ListedParticle, RimEdges};
pub use crate::wall::config::{WallShapeSpec, WallSide, WallSpec};
pub use crate::world::material::MaterialSpec;

use crate::contact::NormalForceClip;
use glam::DVec3;
use crate::world::checked::{finite, non_negative, positive, positive_opt};
use serde::Deserialize;

/// A whole scenario file.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scenario {
    /// Name used for the output folder and the recording.
    pub name: String,
    /// Time stepping, gravity, threads.
    pub solver: Solver,
    /// Materials of particles and walls.
    pub materials: Vec<MaterialSpec>,
    /// Friction and restitution of every material pair that can touch.
    #[serde(default)]
    pub interactions: Vec<InteractionSpec>,
    /// Particle generators, spawned at their start time.
    #[serde(default)]
    pub generators: Vec<GeneratorSpec>,
    /// Parallel-bond types, referred to by cables and auto-bonding rules.
    #[serde(default)]
    pub bond_types: Vec<BondTypeSpec>,
    /// EDEM-style bond formation between touching particles of two materials.
    #[serde(default)]
    pub auto_bonds: Vec<AutoBondSpec>,
    /// Rigid walls.
    #[serde(default)]
    pub walls: Vec<WallSpec>,
    /// Brake rings on cables.
    #[serde(default)]
    pub dissipators: Vec<crate::dissipator::config::DissipatorSpec>,
    /// What the run writes.
    #[serde(default)]
    pub outputs: Vec<OutputSpec>,
    /// A checkpoint (path relative to this file) whose bodies are this scene's state at
    /// t = 0: its particles, bonds and their contacts (a packing or a net that settled once);
    /// the contacts with the walls both scenes share keep their histories; the clock, the
    /// energy accounts and the series start afresh, and walls, interactions,
    /// solver and later generators may differ (`scenario::restart::start_differences`).
    #[serde(default)]
    pub start_from: Option<String>,
}

/// Solver settings.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Solver {
    /// Time step.
    pub dt: TimeStep,
    /// Simulated duration, s.
    #[serde(deserialize_with = "positive")]
    pub duration: f64,
    /// Gravity vector, m/s² (tilt it to model a slope).
    #[serde(default, deserialize_with = "finite")]
    pub gravity: DVec3,
    /// Worker threads; 0 = all cores.
    #[serde(default)]
    pub threads: usize,
    /// Verlet skin, m; default 0.4 × the smallest radius.
    #[serde(default, deserialize_with = "positive_opt")]
    pub skin: Option<f64>,
    /// Accept a step above the stability limit (for stability tests only).
    #[serde(default)]
    pub allow_unstable_dt: bool,
    /// Global viscous damping c, 1/s: adds −c m v to every free particle (0 = off). For
    /// quasi-static settling only; it is not a physical dissipation.
    #[serde(default, deserialize_with = "non_negative")]
    pub damping: f64,
    /// Normal force clipping (default: unclipped, as EDEM).
    #[serde(default)]
    pub normal_force: NormalForceClip,
    /// What the tangential spring holds while a contact slides: `Cap` (default) or
    /// `CapLessDashpot` (LAMMPS' reset, the spring at most the cap; converges faster with
    /// dashpots, docs/error_vs_runtime.md §2, §2b).
    #[serde(default)]
    pub sliding_spring: crate::contact::SlidingSpring,
    /// Which normal force bounds friction: `Elastic` (default: μ × the Hertz force, so a
    /// sliding impact's tangential impulse is μ × its normal impulse at any restitution,
    /// tests/chung_ooi.rs) or `PositiveTotal` (μ max(F_n, 0), flexdem before 2026-12-17).
    #[serde(default)]
    pub friction_limit: crate::contact::FrictionLimit,
    /// The rolling resistance where an interaction has `rolling_friction` > 0:
    /// `ConstantTorque` (default, EDEM's, as in the reference study) or `ElasticPlastic`
    /// (rolling and twisting springs with plastic limits; `contact::rolling`).
    #[serde(default)]
    pub rolling_model: crate::contact::rolling::RollingModel,
    /// The velocity the contact dashpots act with: `HalfStep` (default, v(n+½)) or
    /// `Predicted` (v(n+½) + a(n) Δt/2, the end-of-step velocity to O(Δt²);
    /// docs/error_vs_runtime.md).
    #[serde(default)]
    pub dashpot_velocity: crate::world::kicks::DashpotVelocity,
    /// Largest number of particles the scene may create (checked before anything is
    /// allocated; default 10 million: about 15 GiB).
    #[serde(default = "default_max_particles")]
    pub max_particles: u64,
    /// Largest overlap between particles, or a particle and a wall, accepted where they are
    /// created, as a fraction of the smaller radius (default 0.01); bonded pairs are exempt.
    #[serde(default = "default_overlap_tolerance", deserialize_with = "non_negative")]
    pub overlap_tolerance: f64,
    /// Perturbs the initial positions of the free particles (an ensemble member; default none).
    #[serde(default)]
    pub perturb: Option<crate::spawn::config::Perturbation>,
    /// Wall overlap, as a fraction of the particle's radius, beyond which the run stops
    /// (default 0.3; see `wall::penetration`).
    #[serde(default = "default_max_wall_penetration", deserialize_with = "positive")]
    pub max_wall_penetration: f64,
    /// Wall overlap fraction beyond which contacts are counted in the run summary (default 0.1).
    #[serde(default = "default_wall_penetration_warning", deserialize_with = "positive")]
    pub wall_penetration_warning: f64,
}

fn default_overlap_tolerance() -> f64 {
    crate::spawn::overlap::DEFAULT_TOLERANCE
}

fn default_max_wall_penetration() -> f64 {
    crate::wall::penetration::DEFAULT_STOP
}

fn default_wall_penetration_warning() -> f64 {
    crate::wall::penetration::DEFAULT_WARNING
}

fn default_max_particles() -> u64 {
    crate::spawn::budget::DEFAULT_MAX_PARTICLES
}

/// How the time step is chosen.
#[derive(Clone, Copy, Debug, Deserialize, PartialEq)]
pub enum TimeStep {
    /// Absolute step, s.
    Fixed(#[serde(deserialize_with = "positive")] f64),
    /// Fraction of the Rayleigh step of the smallest particle (EDEM users: 0.1–0.4).
    RayleighFraction(#[serde(deserialize_with = "positive")] f64),
}


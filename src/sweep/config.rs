//! The sweep file (RON): a base scenario, the knobs and their values, what to measure,
//! the reference, the ensemble and the tolerance of the recommendation.
//!
//! ```ron
//! (
//!     name: "chung_ooi_1_dt",
//!     scenario: "../scenarios/verification/chung_ooi_1.ron",   // relative to this file
//!     knobs: [Dt([RayleighFraction(0.05), RayleighFraction(0.1), RayleighFraction(0.2)])],
//!     observables: [
//!         (name: "peak_force", column: "contact_normal_force_N", measure: Max, reference: Some(10.70e3)),
//!     ],
//!     tolerance: 0.01,
//! )
//! ```

use super::observe::Measure;
use crate::contact::{FrictionLimit, SlidingSpring};
use crate::world::kicks::DashpotVelocity;
use crate::scenario::TimeStep;
use crate::world::checked::positive;
use serde::Deserialize;

/// A sweep.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SweepSpec {
    /// Name: the output folder is `runs/<name>/`.
    pub name: String,
    /// The base scenario, relative to the sweep file.
    pub scenario: String,
    /// What varies; the sweep runs every combination (the first value of each first).
    pub knobs: Vec<Knob>,
    /// What is measured of each run.
    pub observables: Vec<ObservableSpec>,
    /// The setting (index in the order the combinations run, from 0) observables without a
    /// given reference are compared with: list the finest value of each knob first.
    #[serde(default)]
    pub reference_setting: usize,
    /// Runs per setting with perturbed initial positions (1: the base state only).
    #[serde(default)]
    pub ensemble: Ensemble,
    /// Largest relative error of every observable for a setting to be recommended.
    #[serde(default = "default_tolerance", deserialize_with = "positive")]
    pub tolerance: f64,
}

fn default_tolerance() -> f64 {
    0.01
}

/// One knob and its values.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub enum Knob {
    /// The scenario's `solver.dt`.
    Dt(Vec<TimeStep>),
    /// A factor on the shear modulus (and so on Young's modulus, at the same Poisson
    /// ratio) of the named materials: the usual speed-up, softer particles and a larger
    /// Rayleigh step; peak contact forces scale as E*^(2/5).
    ShearModulusScale {
        /// Material names.
        materials: Vec<String>,
        /// Factors.
        values: Vec<f64>,
    },
    /// The neighbour-list skin, m (`solver.skin`): speed only, the results must not move.
    Skin(Vec<f64>),
    /// The contact law's variant: what the tangential spring holds while sliding
    /// (`solver.sliding_spring`: `Cap` or `CapLessDashpot`).
    SlidingSpring(Vec<SlidingSpring>),
    /// Which normal force bounds friction (`solver.friction_limit`: `PositiveTotal` or
    /// `Elastic`).
    FrictionLimit(Vec<FrictionLimit>),
    /// Which velocity the dashpots act with (`solver.dashpot_velocity`: `HalfStep` or
    /// `Predicted`).
    DashpotVelocity(Vec<DashpotVelocity>),
    /// A factor on the rolling friction of every interaction (0 turns it off): tells what
    /// of a result the rolling-friction model makes.
    RollingFrictionScale(Vec<f64>),
    /// The rolling resistance model (`solver.rolling_model`).
    RollingModel(Vec<crate::contact::rolling::RollingModel>),
}

impl Knob {
    /// Number of values.
    pub fn len(&self) -> usize {
        match self {
            Knob::Dt(v) => v.len(),
            Knob::ShearModulusScale { values, .. } => values.len(),
            Knob::Skin(v) => v.len(),
            Knob::SlidingSpring(v) => v.len(),
            Knob::FrictionLimit(v) => v.len(),
            Knob::DashpotVelocity(v) => v.len(),
            Knob::RollingFrictionScale(v) => v.len(),
            Knob::RollingModel(v) => v.len(),
        }
    }

    /// No values.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Its name in tables and in `sweep.csv`.
    pub fn name(&self) -> &'static str {
        match self {
            Knob::Dt(_) => "dt",
            Knob::ShearModulusScale { .. } => "shear_modulus_scale",
            Knob::Skin(_) => "skin",
            Knob::SlidingSpring(_) => "sliding_spring",
            Knob::FrictionLimit(_) => "friction_limit",
            Knob::DashpotVelocity(_) => "dashpot_velocity",
            Knob::RollingFrictionScale(_) => "rolling_friction_scale",
            Knob::RollingModel(_) => "rolling_model",
        }
    }

    /// Value `k` as text: `RayleighFraction(0.1)`, `0.01`.
    pub fn value_text(&self, k: usize) -> String {
        match self {
            Knob::Dt(v) => match v[k] {
                TimeStep::Fixed(dt) => format!("Fixed({dt})"),
                TimeStep::RayleighFraction(f) => format!("RayleighFraction({f})"),
            },
            Knob::ShearModulusScale { values, .. } => format!("{}", values[k]),
            Knob::Skin(v) => format!("{}", v[k]),
            Knob::SlidingSpring(v) => format!("{:?}", v[k]),
            Knob::FrictionLimit(v) => format!("{:?}", v[k]),
            Knob::DashpotVelocity(v) => format!("{:?}", v[k]),
            Knob::RollingFrictionScale(v) => format!("{}", v[k]),
            Knob::RollingModel(v) => format!("{:?}", v[k]),
        }
    }
}

/// One observable: a column of the scenario's `Csv` output and what is taken of it.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct ObservableSpec {
    /// Name in the report.
    pub name: String,
    /// Column header of the series CSV, e.g. `barrier_normal_force_N`.
    pub column: String,
    /// What is taken of it.
    pub measure: Measure,
    /// The analytic or published value it is compared with (default: the reference setting's).
    #[serde(default)]
    pub reference: Option<f64>,
    /// What the error is relative to, if not the reference: the error is
    /// |mean − reference| / scale. For a quantity whose reference is zero (the closure
    /// error of an energy ledger, already relative to the energy in play: scale 1).
    #[serde(default)]
    pub scale: Option<f64>,
}

/// The ensemble of each setting: perturbed copies of the initial state.
#[derive(Clone, Copy, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Ensemble {
    /// Runs per setting; run 0 is the unperturbed scene.
    pub runs: usize,
    /// Size of the perturbation of every free particle's initial position, fraction of its
    /// radius.
    #[serde(deserialize_with = "positive")]
    pub jitter: f64,
}

impl Default for Ensemble {
    fn default() -> Self {
        Ensemble { runs: 1, jitter: 1e-9 }
    }
}

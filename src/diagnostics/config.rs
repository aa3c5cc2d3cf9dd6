//! The `outputs` section: the CSV series, the plots and the recording a run writes.

use crate::world::checked::{finite, finite_opt, non_negative_list, positive, positive_opt};
use glam::DVec3;
use serde::Deserialize;
pub use super::means::MeanSpec;

/// Outputs of a run.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub enum OutputSpec {
    /// CSV of global series: time, kinetic energies, contact counts and, with bonds, the
    /// bond count, broken bonds and the largest bond tension.
    Csv {
        /// File name inside the run folder.
        file: String,
        /// Sampling interval of simulated time, s.
        #[serde(deserialize_with = "positive")]
        interval: f64,
        /// Also write the distance between the centroids of two named groups, m (e.g. the
        /// two clamps of a tension test).
        #[serde(default)]
        span: Option<(String, String)>,
        /// Diagnostics, each adding its columns (and a system) to the series.
        #[serde(default)]
        series: Vec<SeriesSpec>,
        /// Time means of columns, from every step: `(column: "barrier_normal_force_N",
        /// windows: [0.01, 0.05])` adds `barrier_normal_force_mean_10ms_N` and `…_mean_50ms_N`,
        /// each row the mean over the window that ends there.
        #[serde(default)]
        means: Vec<MeanSpec>,
    },
    /// PNG figures of the series (needs a `Csv` output), written at the end of the run: one
    /// per quantity, the columns sharing a prefix and a unit on the same axes
    /// (`src/diagnostics/figures.rs`), the structures' forces first. By default every
    /// quantity that changes during the run (not event times, coordinates or constants);
    /// `series` lists the columns to draw instead.
    Plots {
        /// Folder inside the run folder.
        dir: String,
        /// Column headers as in the CSV (`"net_normal_force_N"`); empty: the default.
        #[serde(default)]
        series: Vec<String>,
    },
    /// Per-particle state at chosen times, for ParaView and Python (`src/dump`): in `dir`,
    /// per frame `particles_<step>.vtp` (VTK point data) and `particles_<step>.csv`, the
    /// walls as `walls.vtp` (per frame if a wall moves), and `particles.pvd`, the collection
    /// ParaView opens with the frames' times. Frames every `interval` s from t = 0, at `times`
    /// and at the step of each of `events` (e.g. `[Impact(group: "debris", on: ["wall"])]`).
    Particles {
        /// Folder inside the run folder (default `dump`).
        #[serde(default = "dump_dir")]
        dir: String,
        /// A frame every this many seconds of simulated time, from t = 0.
        #[serde(default, deserialize_with = "positive_opt")]
        interval: Option<f64>,
        /// Frames at these times too, s (each at the nearest step).
        #[serde(default, deserialize_with = "non_negative_list")]
        times: Vec<f64>,
        /// Frames at the step these events happen too.
        #[serde(default)]
        events: Vec<EventSpec>,
    },
    /// Per-bond state at chosen times (`src/dump`): in `dir`, per frame `bonds_<step>.vtp`
    /// (VTK lines between the particle centres, cell data) and `bonds_<step>.csv`, and
    /// `bonds.pvd`: ends, type, length, tension, shear force, moments, stresses over strengths.
    Bonds {
        /// Folder inside the run folder (default `dump`).
        #[serde(default = "dump_dir")]
        dir: String,
        /// A frame every this many seconds of simulated time, from t = 0.
        #[serde(default, deserialize_with = "positive_opt")]
        interval: Option<f64>,
        /// Frames at these times too, s (each at the nearest step).
        #[serde(default, deserialize_with = "non_negative_list")]
        times: Vec<f64>,
        /// Frames at the step these events happen too.
        #[serde(default)]
        events: Vec<EventSpec>,
    },
    /// Checkpoints: the whole run state in `dir/step_<step>.checkpoint`, every `interval` s,
    /// at `times` and at the run's last step (its end, `--until`, a Ctrl-C); `flexdem run
    /// SCENARIO --restart FILE` continues from one, bit for bit. Without this output, a run
    /// longer than about a minute writes one every 10 % of its duration and at its end, and
    /// keeps the newest (`flexdem run SCENARIO --resume` continues from it).
    Checkpoint {
        /// Folder inside the run folder (default `checkpoints`).
        #[serde(default = "checkpoint_dir")]
        dir: String,
        /// One every this many seconds of simulated time.
        #[serde(default, deserialize_with = "positive_opt")]
        interval: Option<f64>,
        /// One at each of these times too, s (each at the nearest step).
        #[serde(default, deserialize_with = "non_negative_list")]
        times: Vec<f64>,
    },
    /// A Rerun recording (`.rrd`): particles, bonds, walls and the series, one frame per
    /// interval of simulated time. Open it with `rerun FILE.rrd` (README).
    Rrd {
        /// File name inside the run folder.
        file: String,
        /// Frame interval of simulated time, s.
        #[serde(deserialize_with = "positive")]
        interval: f64,
        /// Speed shown red, m/s (default: each frame's largest speed).
        #[serde(default, deserialize_with = "positive_opt")]
        max_speed: Option<f64>,
        /// Bond tension shown red, N (default: each frame's largest tension).
        #[serde(default, deserialize_with = "positive_opt")]
        max_tension: Option<f64>,
    },
}

/// An instant a run detects at the step it happens (not at a sample); each happens once.
/// `flexdem run` lists them at its end and in `events.csv` of the run folder.
#[derive(Clone, Debug, Deserialize, serde::Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub enum EventSpec {
    /// The first contact between a particle of `group` and the structure `on` (groups or
    /// walls): the step whose forces first include it.
    Impact {
        /// Group name.
        group: String,
        /// Groups and walls of the structure.
        on: Vec<String>,
    },
    /// The first bond that breaks.
    FirstBreak,
}

/// A diagnostic of the `Csv` output's `series` list. Groups are generator names; a
/// structure (`impact`, `on`) is a list of group or wall names.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub enum SeriesSpec {
    /// Kinetic energy of a group (translational, rotational) and W_k = E / E_tol, E_tol the
    /// energy at the end of the step before the first contact with `impact` (its `Impact`
    /// event; the energy at the first sample if `impact` is empty).
    Kinetic {
        /// Group name.
        group: String,
        /// Structure whose first contact starts the impact.
        #[serde(default)]
        impact: Vec<String>,
    },
    /// Mass of a group at rest inside a box and F_m, its fraction of the group's mass.
    DeadZone {
        /// Group name.
        group: String,
        /// Box corner, m.
        #[serde(deserialize_with = "finite")]
        min: DVec3,
        /// Box corner, m.
        #[serde(deserialize_with = "finite")]
        max: DVec3,
        /// Speed below which a particle is at rest, m/s (default 0.1).
        #[serde(default = "rest_speed", deserialize_with = "positive")]
        rest_speed: f64,
    },
    /// How far a group has run along `direction` (its foremost particle), its largest and
    /// its mean speed.
    Front {
        /// Group name.
        group: String,
        /// Direction of travel.
        #[serde(deserialize_with = "finite")]
        direction: DVec3,
    },
    /// The flow arriving at a structure, in a box just upstream of it: mean speed and layer
    /// depth (the surface height above `min.z`, averaged over the box's plan).
    Approach {
        /// Group name.
        group: String,
        /// Box corner, m.
        #[serde(deserialize_with = "finite")]
        min: DVec3,
        /// Box corner, m.
        #[serde(deserialize_with = "finite")]
        max: DVec3,
    },
    /// Largest bond tension of a cable, the force at each of its anchors and the
    /// displacement of its mid-point (along `direction`, or its length).
    Cable {
        /// Group name.
        group: String,
        /// Direction of the reported deflection.
        #[serde(default, deserialize_with = "finite_opt")]
        direction: Option<DVec3>,
    },
    /// The energy ledger of the whole scene: kinetic, potential, elastic (contacts, bonds),
    /// losses (dashpots, friction, rolling friction, global damping, broken bonds), input
    /// work, and the closure error (absolute and relative to the energy in play).
    Energy,
    /// Largest bond tension inside a mesh and where it is.
    Mesh {
        /// Group name.
        group: String,
    },
    /// Contact force of a group on a structure: magnitude, component along `normal`, number
    /// of contacts and (with `area_cell`) the loaded area.
    Force {
        /// Column prefix.
        name: String,
        /// Group exerting the force.
        group: String,
        /// Groups and walls receiving it.
        on: Vec<String>,
        /// Normal of the structure, pointing along the flow into it.
        #[serde(deserialize_with = "finite")]
        normal: DVec3,
        /// Cell size for the loaded area, m.
        #[serde(default, deserialize_with = "positive_opt")]
        area_cell: Option<f64>,
    },
}

fn dump_dir() -> String {
    "dump".to_owned()
}

fn checkpoint_dir() -> String {
    "checkpoints".to_owned()
}

fn rest_speed() -> f64 {
    crate::diagnostics::dead_zone::DEFAULT_REST_SPEED
}

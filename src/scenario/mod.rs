//! The scenario file: RON types (this file), parsing with located errors ([`load`]) and
//! resolution into a runnable [`Scene`] ([`scene`]).
//!
//! Every struct rejects unknown fields; numbers that must be positive are checked while
//! parsing, so the error points at the offending value. `scenarios/*.ron` are commented
//! examples of every field.

pub mod bonds;
mod checks;
mod error;
mod load;
mod scene;

pub use error::ScenarioError;
pub use load::{load_file, parse_str, At};
pub use scene::{Scene, SpawnBatch};

use crate::contact::NormalForceClip;
use glam::DVec3;
use serde::{Deserialize, Deserializer};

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
    /// What the run writes.
    #[serde(default)]
    pub outputs: Vec<OutputSpec>,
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
    /// Largest number of particles the scene may create (checked before anything is
    /// allocated; default 10 million: about 15 GiB).
    #[serde(default = "default_max_particles")]
    pub max_particles: u64,
    /// Largest overlap between particles, or a particle and a wall, accepted where they are
    /// created, as a fraction of the smaller radius (default 0.01); bonded pairs are exempt.
    #[serde(default = "default_overlap_tolerance", deserialize_with = "non_negative")]
    pub overlap_tolerance: f64,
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
    checks::DEFAULT_MAX_PARTICLES
}

/// How the time step is chosen.
#[derive(Clone, Copy, Debug, Deserialize, PartialEq)]
pub enum TimeStep {
    /// Absolute step, s.
    Fixed(#[serde(deserialize_with = "positive")] f64),
    /// Fraction of the Rayleigh step of the smallest particle (EDEM users: 0.1–0.4).
    RayleighFraction(#[serde(deserialize_with = "positive")] f64),
}

/// A material. Give exactly one of `youngs_modulus` and `shear_modulus`.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MaterialSpec {
    /// Name referred to by generators, walls and interactions.
    pub name: String,
    /// Density, kg/m³.
    #[serde(deserialize_with = "positive")]
    pub density: f64,
    /// Young's modulus E, Pa.
    #[serde(default, deserialize_with = "positive_opt")]
    pub youngs_modulus: Option<f64>,
    /// Shear modulus G, Pa.
    #[serde(default, deserialize_with = "positive_opt")]
    pub shear_modulus: Option<f64>,
    /// Poisson ratio ν, −1 < ν < 0.5.
    pub poisson: f64,
}

/// Contact properties of a material pair.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct InteractionSpec {
    /// The two material names (order does not matter).
    pub between: (String, String),
    /// Static friction coefficient μ_s.
    #[serde(deserialize_with = "non_negative")]
    pub friction: f64,
    /// Rolling friction coefficient μ_r (0 = off).
    #[serde(default, deserialize_with = "non_negative")]
    pub rolling_friction: f64,
    /// Coefficient of restitution, 0 ≤ e ≤ 1.
    #[serde(deserialize_with = "unit_interval")]
    pub restitution: f64,
}

/// A particle generator: what to make (`layout`) and the fields every layout shares.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GeneratorSpec {
    /// Name of the group (structure) these particles form, for diagnostics.
    #[serde(default)]
    pub name: Option<String>,
    /// Material name.
    pub material: String,
    /// Initial velocity, m/s.
    #[serde(default, deserialize_with = "finite")]
    pub velocity: DVec3,
    /// `Free` (default), `Fixed` (never moves) or `Driven` (moves at `velocity` whatever
    /// the forces).
    #[serde(default)]
    pub motion: crate::components::Motion,
    /// Constant external force on each particle, N.
    #[serde(default, deserialize_with = "finite")]
    pub load: DVec3,
    /// Simulated time at which the particles appear, s.
    #[serde(default, deserialize_with = "non_negative")]
    pub start_time: f64,
    /// Where the spheres go.
    pub layout: Layout,
}

/// Particle layouts.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub enum Layout {
    /// A simple cubic block: centres at origin + (i sx, j sy, k sz).
    Lattice {
        /// Sphere radius, m.
        #[serde(deserialize_with = "positive")]
        radius: f64,
        /// Centre of the first sphere, m.
        #[serde(deserialize_with = "finite")]
        origin: DVec3,
        /// Centre spacing along x, y, z, m.
        #[serde(deserialize_with = "finite")]
        spacing: DVec3,
        /// Number of spheres along x, y, z.
        count: (u32, u32, u32),
    },
    /// Random non-overlapping spheres in a box (random sequential addition).
    RandomBox {
        /// Smallest radius, m.
        #[serde(deserialize_with = "positive")]
        radius_min: f64,
        /// Largest radius, m (uniform in between).
        #[serde(deserialize_with = "positive")]
        radius_max: f64,
        /// Number of spheres.
        count: u32,
        /// Box corner with the smallest coordinates, m.
        #[serde(deserialize_with = "finite")]
        min: DVec3,
        /// Box corner with the largest coordinates, m.
        #[serde(deserialize_with = "finite")]
        max: DVec3,
        /// Random seed.
        #[serde(default)]
        seed: u64,
    },
    /// Explicitly listed spheres.
    List(Vec<ListedParticle>),
    /// A cable: spheres along a polyline, bonded to their neighbours.
    Cable {
        /// Polyline vertices, m (at least two).
        #[serde(deserialize_with = "finite_list")]
        points: Vec<DVec3>,
        /// Sphere radius, m.
        #[serde(deserialize_with = "positive")]
        radius: f64,
        /// Centre spacing, m (default 2 radius: touching spheres).
        #[serde(default, deserialize_with = "positive_opt")]
        spacing: Option<f64>,
        /// Bond type name.
        bond: String,
    },
    /// Spheres evenly on a circle around `center`, perpendicular to `axis`: with
    /// `motion: Fixed` and an auto-bonding rule to the cable, the study's end fixing (the
    /// cable passes through the ring; once the bonds break it slides through).
    Ring {
        /// Centre of the circle, m.
        #[serde(deserialize_with = "finite")]
        center: DVec3,
        /// Normal of the circle's plane (the cable direction).
        #[serde(deserialize_with = "finite")]
        axis: DVec3,
        /// Radius of the circle through the sphere centres, m.
        #[serde(deserialize_with = "positive")]
        ring_radius: f64,
        /// Sphere radius, m.
        #[serde(deserialize_with = "positive")]
        radius: f64,
        /// Number of spheres.
        count: u32,
    },
    /// A net of bonded wires: one wire every `opening` along `u` and along `v` (unit
    /// vectors of the net's plane) across `extent`; wires share the sphere where they cross.
    Net {
        /// Corner of the net, m.
        #[serde(deserialize_with = "finite")]
        origin: DVec3,
        /// First wire direction.
        #[serde(deserialize_with = "finite")]
        u: DVec3,
        /// Second wire direction.
        #[serde(deserialize_with = "finite")]
        v: DVec3,
        /// Size along u and v, m.
        #[serde(deserialize_with = "finite_pair")]
        extent: (f64, f64),
        /// Distance between parallel wires, m (a whole multiple of the spacing).
        #[serde(deserialize_with = "positive")]
        opening: f64,
        /// Sphere radius, m.
        #[serde(deserialize_with = "positive")]
        radius: f64,
        /// Centre spacing along a wire, m (default 2 radius).
        #[serde(default, deserialize_with = "positive_opt")]
        spacing: Option<f64>,
        /// Bond type name.
        bond: String,
        /// Length of the edge at v = extent.1, m, centred above the edge at v = 0 (default
        /// extent.0: a parallelogram; larger: a trapezoid widening upwards, as a net in a
        /// channel with sloping banks).
        #[serde(default, deserialize_with = "positive_opt")]
        top_width: Option<f64>,
        /// Motion of the spheres on the outer rim (default: the generator's).
        #[serde(default)]
        rim: Option<crate::components::Motion>,
        /// Which edges `rim` applies to (default: all four).
        #[serde(default)]
        rim_edges: RimEdges,
    },
}

/// A parallel-bond type (PHYSICS.md §2).
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BondTypeSpec {
    /// Name referred to by cables and auto-bonding rules.
    pub name: String,
    /// Normal stiffness per unit area S_n, N/m³.
    #[serde(deserialize_with = "positive")]
    pub s_n: f64,
    /// Shear stiffness per unit area S_t, N/m³.
    #[serde(deserialize_with = "positive")]
    pub s_t: f64,
    /// Critical normal stress σ_c, Pa (absent: never breaks in tension).
    #[serde(default, deserialize_with = "positive_opt")]
    pub sigma_c: Option<f64>,
    /// Critical shear stress τ_c, Pa (absent: never breaks in shear).
    #[serde(default, deserialize_with = "positive_opt")]
    pub tau_c: Option<f64>,
    /// Bond radius: `Absolute(m)` or `Scale(f)` × the smaller sphere radius (default Scale(1)).
    #[serde(default)]
    pub radius: BondRadius,
}

/// How the bond radius R_B is given.
#[derive(Clone, Copy, Debug, Deserialize, PartialEq)]
pub enum BondRadius {
    /// R_B in metres.
    Absolute(#[serde(deserialize_with = "positive")] f64),
    /// R_B = f × min(R_i, R_j).
    Scale(#[serde(deserialize_with = "positive")] f64),
}

impl Default for BondRadius {
    fn default() -> Self {
        BondRadius::Scale(1.0)
    }
}

/// Bonds every pair of particles of two materials whose contact radii overlap
/// (|x_i − x_j| < 2 contact_radius) at time `at`, as EDEM's bond formation does.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AutoBondSpec {
    /// The two material names.
    pub between: (String, String),
    /// Contact radius of the pair, m (the study's Table 2).
    #[serde(deserialize_with = "positive")]
    pub contact_radius: f64,
    /// Bond type name.
    pub bond: String,
    /// Formation time, s.
    #[serde(default, deserialize_with = "non_negative")]
    pub at: f64,
}

/// One explicitly listed sphere.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ListedParticle {
    /// Centre, m.
    #[serde(deserialize_with = "finite")]
    pub position: DVec3,
    /// Radius, m.
    #[serde(deserialize_with = "positive")]
    pub radius: f64,
    /// Initial velocity, m/s (added to the generator's).
    #[serde(default, deserialize_with = "finite")]
    pub velocity: DVec3,
    /// Initial angular velocity, rad/s.
    #[serde(default, deserialize_with = "finite")]
    pub angular_velocity: DVec3,
}

/// A rigid wall.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WallSpec {
    /// Name (for diagnostics).
    #[serde(default)]
    pub name: Option<String>,
    /// Material name.
    pub material: String,
    /// Prescribed translational velocity, m/s.
    #[serde(default, deserialize_with = "finite")]
    pub velocity: DVec3,
    /// Geometry.
    pub shape: WallShapeSpec,
}

/// Wall geometry.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub enum WallShapeSpec {
    /// Infinite plane; particles live on the side the normal points to.
    Plane {
        /// A point on the plane, m.
        #[serde(deserialize_with = "finite")]
        point: DVec3,
        /// Normal pointing into the particle side.
        #[serde(deserialize_with = "finite")]
        normal: DVec3,
    },
    /// Finite rectangle: corner `origin`, edges `u` and `v`. One-sided: particles live on the
    /// side of u × v (right-hand rule), unless `side: Flip`.
    Rectangle {
        /// One corner, m.
        #[serde(deserialize_with = "finite")]
        origin: DVec3,
        /// First edge vector, m.
        #[serde(deserialize_with = "finite")]
        u: DVec3,
        /// Second edge vector, m (perpendicular to `u`).
        #[serde(deserialize_with = "finite")]
        v: DVec3,
        /// Which side faces the particles.
        #[serde(default)]
        side: WallSide,
    },
    /// Triangle mesh given inline. One-sided: particles live on the side of the triangles'
    /// normals by the right-hand rule over (a, b, c), unless `side: Flip`.
    Mesh {
        /// Vertex positions, m.
        #[serde(deserialize_with = "finite_list")]
        vertices: Vec<DVec3>,
        /// Vertex index triples.
        triangles: Vec<(u32, u32, u32)>,
        /// Which side faces the particles.
        #[serde(default)]
        side: WallSide,
    },
    /// Triangle mesh from an ASCII or binary STL file, relative to the scenario file;
    /// one-sided as `Mesh`, from the facets' winding.
    Stl {
        /// Path of the STL file.
        file: String,
        /// Scale applied to the coordinates (e.g. 0.001 for millimetres).
        #[serde(default = "one", deserialize_with = "positive")]
        scale: f64,
        /// Offset added after scaling, m.
        #[serde(default, deserialize_with = "finite")]
        offset: DVec3,
        /// Which side faces the particles.
        #[serde(default)]
        side: WallSide,
    },
}

/// Which side of a rectangle or mesh wall faces the particles.
#[derive(Clone, Copy, Debug, Default, Deserialize, PartialEq, Eq)]
pub enum WallSide {
    /// The side of the normal by the right-hand rule: u × v, or each triangle's winding.
    #[default]
    Winding,
    /// The other side.
    Flip,
}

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
    },
    /// One PNG plot per series column (needs a `Csv` output), written at the end of the run.
    Plots {
        /// Folder inside the run folder.
        dir: String,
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

/// Edges of a net that its `rim` motion applies to.
#[derive(Clone, Copy, Debug, Default, Deserialize, PartialEq, Eq)]
pub enum RimEdges {
    /// The whole outer rim.
    #[default]
    All,
    /// Only the two sides (the ends of the wires along u): a net hung between two banks,
    /// its top and bottom edges left to the cables.
    Sides,
}

/// A diagnostic of the `Csv` output's `series` list. Groups are generator names; a
/// structure (`impact`, `on`) is a list of group or wall names.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub enum SeriesSpec {
    /// Kinetic energy of a group (translational, rotational) and W_k = E / E_tol, E_tol at
    /// the first contact with `impact` (at the first sample if `impact` is empty).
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

fn rest_speed() -> f64 {
    crate::diagnostics::dead_zone::DEFAULT_REST_SPEED
}

fn one() -> f64 {
    1.0
}

/// A vector with finite components (NaN and ±inf are refused where they are written).
fn finite<'de, D: Deserializer<'de>>(d: D) -> Result<DVec3, D::Error> {
    let v = DVec3::deserialize(d)?;
    if v.is_finite() {
        Ok(v)
    } else {
        Err(serde::de::Error::custom(format!("expected a vector of finite numbers, found ({}, {}, {})", v.x, v.y, v.z)))
    }
}

fn finite_opt<'de, D: Deserializer<'de>>(d: D) -> Result<Option<DVec3>, D::Error> {
    finite(d).map(Some)
}

fn finite_list<'de, D: Deserializer<'de>>(d: D) -> Result<Vec<DVec3>, D::Error> {
    let list = Vec::<DVec3>::deserialize(d)?;
    match list.iter().position(|v| !v.is_finite()) {
        None => Ok(list),
        Some(k) => {
            let v = list[k];
            Err(serde::de::Error::custom(format!("entry {} of the list is not finite: ({}, {}, {})", k + 1, v.x, v.y, v.z)))
        }
    }
}

fn finite_pair<'de, D: Deserializer<'de>>(d: D) -> Result<(f64, f64), D::Error> {
    let (a, b) = <(f64, f64)>::deserialize(d)?;
    if a.is_finite() && b.is_finite() {
        Ok((a, b))
    } else {
        Err(serde::de::Error::custom(format!("expected two finite numbers, found ({a}, {b})")))
    }
}

fn positive<'de, D: Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
    let v = f64::deserialize(d)?;
    if v > 0.0 && v.is_finite() {
        Ok(v)
    } else {
        Err(serde::de::Error::custom(format!("expected a positive number, found {v}")))
    }
}

fn positive_opt<'de, D: Deserializer<'de>>(d: D) -> Result<Option<f64>, D::Error> {
    positive(d).map(Some)
}

fn non_negative<'de, D: Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
    let v = f64::deserialize(d)?;
    if v >= 0.0 && v.is_finite() {
        Ok(v)
    } else {
        Err(serde::de::Error::custom(format!("expected a number ≥ 0, found {v}")))
    }
}

fn unit_interval<'de, D: Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
    let v = f64::deserialize(d)?;
    if (0.0..=1.0).contains(&v) {
        Ok(v)
    } else {
        Err(serde::de::Error::custom(format!("expected a number in [0, 1], found {v}")))
    }
}

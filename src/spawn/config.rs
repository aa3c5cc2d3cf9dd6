//! The `generators` section: what particles to make, where, when, and how they move.

use crate::world::checked::{axes_opt, finite, finite_list, finite_pair, non_negative, positive, positive_opt};
use glam::DVec3;
use serde::Deserialize;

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
    pub motion: crate::world::components::Motion,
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
    /// A simple cubic block: centres at origin + i sx a + j sy b + k sz c, the axes a, b, c
    /// x, y, z by default.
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
        /// Directions of the rows along i and j, e.g. `((0.766, 0, -0.643), (0, 1, 0))` for
        /// rows down a 40° slope and across it (default x and y). The second is made
        /// perpendicular to the first; the third row direction is their cross product.
        #[serde(default, deserialize_with = "axes_opt")]
        axes: Option<(DVec3, DVec3)>,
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
        rim: Option<crate::world::components::Motion>,
        /// Which edges `rim` applies to (default: all four).
        #[serde(default)]
        rim_edges: RimEdges,
    },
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

/// A perturbation of the initial state (`solver.perturb`): every free particle is moved by
/// up to `size` × its radius along each axis, the same for the same seed. Copies of one
/// scene with different seeds are an ensemble: a granular flow is chaotic, and the spread
/// of an observable over the ensemble is the least difference that means anything.
#[derive(Clone, Copy, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Perturbation {
    /// Largest displacement along each axis, fraction of the particle's radius.
    #[serde(deserialize_with = "positive")]
    pub size: f64,
    /// Seed of the displacements.
    pub seed: u64,
}

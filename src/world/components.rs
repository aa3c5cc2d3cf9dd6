//! Particle components: the per-particle state every system reads and writes.
//!
//! All particles are spawned with the same [`ParticleBundle`], so they share one archetype
//! and therefore one table: every component below is one dense column, and the hot loops
//! ([`crate::world::table::ParticleSlices`]) borrow them as plain slices indexed by table row.
//! Per-particle flags are component *values* ([`Motion`]), never marker components, because
//! a marker on some particles would split the table.

use bevy_ecs::prelude::*;
use glam::DVec3;

/// Marks an entity as a particle (filters particle queries; resources are entities too).
#[derive(Component, Clone, Copy, Debug, Default)]
pub struct Particle;

/// Centre position, m.
#[derive(Component, Clone, Copy, Debug, Default, PartialEq)]
pub struct Position(pub DVec3);

impl From<Position> for DVec3 {
    fn from(p: Position) -> DVec3 {
        p.0
    }
}

/// Translational velocity, m/s.
#[derive(Component, Clone, Copy, Debug, Default, PartialEq)]
pub struct Velocity(pub DVec3);

/// Angular velocity, rad/s.
#[derive(Component, Clone, Copy, Debug, Default, PartialEq)]
pub struct AngularVelocity(pub DVec3);

/// Total force of the current step, N (cleared after the first half-kick).
#[derive(Component, Clone, Copy, Debug, Default, PartialEq)]
pub struct Force(pub DVec3);

/// Total torque of the current step, N·m.
#[derive(Component, Clone, Copy, Debug, Default, PartialEq)]
pub struct Torque(pub DVec3);

/// Sphere radius, m.
#[derive(Component, Clone, Copy, Debug, PartialEq)]
pub struct Radius(pub f64);

/// Mass, kg.
#[derive(Component, Clone, Copy, Debug, PartialEq)]
pub struct Mass(pub f64);

/// Moment of inertia of the sphere about its centre, kg·m² (2/5 m R²).
#[derive(Component, Clone, Copy, Debug, PartialEq)]
pub struct MomentOfInertia(pub f64);

/// Index into [`crate::world::material::MaterialTable`].
#[derive(Component, Clone, Copy, Debug, PartialEq, Eq)]
pub struct MaterialIndex(pub u16);

/// Index into [`crate::spawn::GroupNames`]: the generator (structure) that made the particle.
#[derive(Component, Clone, Copy, Debug, PartialEq, Eq)]
pub struct GroupIndex(pub u16);

/// Stable particle number in spawn order (entity indices are recycled, table rows move).
#[derive(Component, Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub struct ParticleId(pub u32);

/// How the integrator treats the particle.
#[derive(Component, Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum Motion {
    /// Integrated from forces and gravity.
    #[default]
    Free,
    /// Never moves; takes part in contacts as an immovable sphere.
    Fixed,
    /// Moves at its initial velocity whatever the forces (a pulling clamp, a conveyor).
    Driven,
}

impl Motion {
    /// 1/m for free particles, 0 for fixed and driven ones (they act as infinitely heavy).
    #[inline]
    pub fn inverse_mass(self, mass: f64) -> f64 {
        if self == Motion::Free { 1.0 / mass } else { 0.0 }
    }
}

/// Everything a particle is made of. Spawn particles only through this bundle.
#[derive(Bundle, Clone, Debug)]
#[allow(missing_docs)] // each field is the component of the same name above
pub struct ParticleBundle {
    pub particle: Particle,
    pub id: ParticleId,
    pub position: Position,
    pub velocity: Velocity,
    pub angular_velocity: AngularVelocity,
    pub force: Force,
    pub torque: Torque,
    pub radius: Radius,
    pub mass: Mass,
    pub inertia: MomentOfInertia,
    pub material: MaterialIndex,
    pub group: GroupIndex,
    pub motion: Motion,
}

impl ParticleBundle {
    /// A solid sphere of the given radius and density at rest.
    pub fn sphere(id: u32, position: DVec3, radius: f64, density: f64, material: u16) -> Self {
        let mass = density * 4.0 / 3.0 * std::f64::consts::PI * radius.powi(3);
        Self {
            particle: Particle,
            id: ParticleId(id),
            position: Position(position),
            velocity: Velocity(DVec3::ZERO),
            angular_velocity: AngularVelocity(DVec3::ZERO),
            force: Force(DVec3::ZERO),
            torque: Torque(DVec3::ZERO),
            radius: Radius(radius),
            mass: Mass(mass),
            inertia: MomentOfInertia(0.4 * mass * radius * radius),
            material: MaterialIndex(material),
            group: GroupIndex(0),
            motion: Motion::Free,
        }
    }
}

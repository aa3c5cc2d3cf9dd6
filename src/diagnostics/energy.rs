//! Energies of the particle state (plain functions; sums in the given order, deterministic).

use glam::DVec3;

/// Translational and rotational kinetic energy of (v, ω, m, I) tuples, J.
pub fn kinetic_energy(particles: impl Iterator<Item = (DVec3, DVec3, f64, f64)>) -> (f64, f64) {
    particles.fold((0.0, 0.0), |(trans, rot), (v, w, m, i)| (trans + 0.5 * m * v.length_squared(), rot + 0.5 * i * w.length_squared()))
}

/// Kinetic (translation and rotation) plus gravitational potential energy −m g·x of one
/// particle of mass `m` and moment of inertia `inertia`, J.
pub fn mechanical_energy(m: f64, inertia: f64, x: DVec3, v: DVec3, w: DVec3, gravity: DVec3) -> f64 {
    0.5 * m * v.length_squared() + 0.5 * inertia * w.length_squared() - m * gravity.dot(x)
}

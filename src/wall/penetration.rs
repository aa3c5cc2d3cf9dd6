//! The wall penetration monitor: the deepest wall overlap of each step, as a fraction of the
//! particle's radius, reduced inside the wall pass (no pass of its own). Contacts deeper
//! than the warning fraction are counted for the run summary; one deeper than the stop
//! fraction stops the run, naming particle, wall, step, time and the likely cause.
//!
//! Defaults: warning at δ = 0.1 r, where Hertz's small-contact assumption ends (the contact
//! radius √(r δ) is already a third of r); stop at δ = 0.3 r, where the contact radius is
//! more than half the sphere's: the force law describes nothing physical there, and a
//! sphere that deep is on its way through a thin wall. Both are `solver` settings
//! (`wall_penetration_warning`, `max_wall_penetration`).

use bevy_ecs::prelude::*;
use std::fmt;

/// Default warning fraction δ/r (see the module doc).
pub const DEFAULT_WARNING: f64 = 0.1;
/// Default stop fraction δ/r (see the module doc).
pub const DEFAULT_STOP: f64 = 0.3;

/// Below this many steps per contact an impact is not resolved by the time step.
const MIN_STEPS_PER_CONTACT: f64 = 10.0;

/// One wall contact, with what is needed to explain its depth.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Penetration {
    /// Overlap over radius, δ/r.
    pub ratio: f64,
    /// Overlap δ, m.
    pub delta: f64,
    /// Particle radius r, m.
    pub radius: f64,
    /// Particle mass, kg.
    pub mass: f64,
    /// Effective modulus E* of the particle–wall pair, Pa.
    pub e_star: f64,
    /// Normal approach speed (v_particle − v_wall) · n, m/s (positive: moving into the wall).
    pub approach_speed: f64,
    /// Wall normal force, N.
    pub wall_force: f64,
    /// Force pressing the particle into the wall, N: its particle contacts and its weight,
    /// along n.
    pub pressing: f64,
    /// Row of the particle in the particle table.
    pub row: u32,
    /// Index of the wall.
    pub wall: u16,
}

impl Penetration {
    /// True when the centre is behind the wall's face (δ > r).
    pub fn centre_behind(&self) -> bool {
        self.delta > self.radius
    }
}

/// What one step's wall pass saw (and the merge of several chunks' worth).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct StepDepth {
    /// The deepest contact.
    pub deepest: Option<Penetration>,
    /// Contacts deeper than the warning fraction.
    pub beyond_warning: u64,
}

impl StepDepth {
    /// Counts one contact.
    pub fn add(&mut self, p: Penetration, warning: f64) {
        self.beyond_warning += (p.ratio > warning) as u64;
        if self.deepest.is_none_or(|d| deeper(&p, &d)) {
            self.deepest = Some(p);
        }
    }

    /// Both tallies together; the result does not depend on how the particles were split.
    pub fn merge(self, other: StepDepth) -> StepDepth {
        let deepest = match (self.deepest, other.deepest) {
            (Some(a), Some(b)) => Some(if deeper(&b, &a) { b } else { a }),
            (a, b) => a.or(b),
        };
        StepDepth { deepest, beyond_warning: self.beyond_warning + other.beyond_warning }
    }
}

/// Deeper, or as deep on an earlier row (a total order, so the reduction is deterministic).
fn deeper(a: &Penetration, b: &Penetration) -> bool {
    a.ratio > b.ratio || (a.ratio == b.ratio && a.row < b.row)
}

/// The deepest contact of the run so far.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct DeepestContact {
    /// δ/r.
    pub ratio: f64,
    /// Stable id of the particle.
    pub particle: u32,
    /// Name of the wall.
    pub wall: String,
    /// Step (1-based: the step being computed).
    pub step: u64,
    /// Simulated time, s.
    pub time: f64,
}

/// Why the run stopped: a contact deeper than the stop fraction.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct PenetrationReport {
    /// The contact.
    pub contact: DeepestContact,
    /// The stop fraction.
    pub stop: f64,
    /// Whether the centre was behind the face.
    pub centre_behind: bool,
    /// The likely cause, from what the scene tells.
    pub cause: String,
}

impl fmt::Display for PenetrationReport {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let c = &self.contact;
        let behind = if self.centre_behind { ", its centre behind the wall's face" } else { "" };
        write!(
            f,
            "particle {} is {:.3} of its radius deep in wall \"{}\"{behind} at step {} (t = {:.6e} s), deeper than \
             solver.max_wall_penetration = {}: the contact is no longer meaningful. Likely cause: {}",
            c.particle, c.ratio, c.wall, c.step, c.time, self.stop, self.cause
        )
    }
}

/// The monitor's settings and findings (a resource of the wall plugin).
#[derive(Resource, Clone, Debug, serde::Serialize, serde::Deserialize)]
pub struct WallPenetration {
    /// Warning fraction δ/r: deeper contacts are counted.
    pub warning: f64,
    /// Stop fraction δ/r: a deeper contact stops the run.
    pub stop: f64,
    /// Contact-steps deeper than the warning fraction (a contact that stays deep counts once
    /// per step).
    pub beyond_warning: u64,
    /// The deepest contact of the run.
    pub deepest: Option<DeepestContact>,
    /// Set when a contact passed the stop fraction; the run stops after the step.
    pub stopped: Option<PenetrationReport>,
    /// Names of the walls, by index.
    pub wall_names: Vec<String>,
    /// Largest particle radius of the scene, m.
    pub largest_radius: f64,
}

/// What the cause needs beyond the contact itself.
#[derive(Clone, Copy, Debug)]
pub struct CauseContext {
    /// Time step, s.
    pub dt: f64,
    /// |g|, m/s².
    pub gravity: f64,
    /// Largest particle radius of the scene, m.
    pub largest_radius: f64,
    /// The stop fraction.
    pub stop: f64,
}

impl WallPenetration {
    /// Records one step's tally; `id` gives the stable id of a particle row.
    pub fn record(&mut self, depth: StepDepth, step: u64, time: f64, context: CauseContext, id: impl Fn(u32) -> u32) {
        self.beyond_warning += depth.beyond_warning;
        let Some(p) = depth.deepest else { return };
        let contact = DeepestContact { ratio: p.ratio, particle: id(p.row), wall: self.wall_names[p.wall as usize].clone(), step, time };
        if p.ratio > self.stop && self.stopped.is_none() {
            let cause = likely_cause(&p, &context);
            self.stopped = Some(PenetrationReport { contact: contact.clone(), stop: self.stop, centre_behind: p.centre_behind(), cause });
        }
        if self.deepest.as_ref().is_none_or(|d| p.ratio > d.ratio) {
            self.deepest = Some(contact);
        }
    }

    /// The run summary's line, if any particle touched a wall.
    pub fn summary(&self) -> Option<String> {
        let d = self.deepest.as_ref()?;
        Some(format!(
            "wall penetration: deepest {:.3} of a radius (particle {}, wall \"{}\", step {}, t = {:.4} s); {} contact-steps deeper than {} (stop at {})",
            d.ratio, d.particle, d.wall, d.step, d.time, self.beyond_warning, self.warning, self.stop
        ))
    }
}

/// Hertz's largest overlap of a head-on impact at `v` (docs/physics.md §8):
/// δ = (15 m v² / (16 E* √R))^(2/5), m.
pub fn hertz_impact_overlap(m: f64, v: f64, e_star: f64, r: f64) -> f64 {
    (15.0 * m * v * v / (16.0 * e_star * r.sqrt())).powf(0.4)
}

/// The likely cause of a contact deeper than the stop fraction, checked in this order:
///
/// 1. it was already too deep a step earlier (δ − v_n Δt > stop r): it did not sink in, it
///    arrived deep (from behind a one-sided face, created overlapping, a wall moved into it);
/// 2. it is pressed in (its particle contacts and weight push it into the wall with more
///    than half the wall's force): a load too heavy for its size and stiffness, typically a
///    large body over small grains (the radius ratio);
/// 3. the impact is shorter than ten steps: the time step;
/// 4. otherwise it is too soft for its speed: the speed is the one whose kinetic energy the
///    Hertz spring holds at this depth, v² = v_n² + 2 U/m with U = (8/15) E* √R δ^(5/2).
pub fn likely_cause(p: &Penetration, c: &CauseContext) -> String {
    let (r, m, e) = (p.radius, p.mass, p.e_star);
    let v_n = p.approach_speed.max(0.0);
    let before = p.delta - v_n * c.dt;
    if before > c.stop * r {
        return format!(
            "it was already {:.2} of its radius deep a step earlier, so it did not sink in: it arrived deep. Either it came from \
             behind the wall (a Rectangle or Mesh wall holds from its front only: the side of its normal, u × v or the triangles' \
             winding; `side: Flip` turns it), it was created overlapping the wall, or the wall moved into it",
            before / r
        );
    }
    if p.pressing > 0.5 * p.wall_force {
        let static_overlap = (3.0 * p.pressing / (4.0 * e * r.sqrt())).powf(2.0 / 3.0);
        let weight = if c.gravity > 0.0 { format!(" ({:.3e} × its weight)", p.pressing / (m * c.gravity)) } else { String::new() };
        return format!(
            "it is pressed into the wall with {:.3e} N by the particles on it and gravity{weight}; at E* = {e:.3e} Pa a sphere of \
             radius {r:.3e} m carries that load only at δ = {:.2} r. The largest particle of the scene is {:.0} × its radius: a heavy \
             body over grains this small needs stiffer grains, larger grains or a smaller radius ratio",
            p.pressing,
            static_overlap / r,
            c.largest_radius / r
        );
    }
    let u = 8.0 / 15.0 * e * r.sqrt() * p.delta.powf(2.5);
    let v = (v_n * v_n + 2.0 * u / m).sqrt();
    let t_c = 2.868 * (m * m / (r * e * e * v)).powf(0.2);
    if t_c < MIN_STEPS_PER_CONTACT * c.dt {
        return format!(
            "the time step: an impact at {v:.3} m/s lasts t_c = {t_c:.3e} s, only {:.1} steps of {:.3e} s (at least {MIN_STEPS_PER_CONTACT} \
             are needed to resolve it): lower dt",
            t_c / c.dt,
            c.dt
        );
    }
    let e_needed = 15.0 * m * v * v / (16.0 * r.sqrt() * (c.stop * r).powf(2.5));
    format!(
        "too soft for the speed: at E* = {e:.3e} Pa a head-on impact at {v:.3} m/s reaches δ = {:.2} r (Hertz, docs/physics.md §8); to stay \
         within {} r it needs E* ≥ {e_needed:.3e} Pa (for like materials E ≈ 2 (1 − ν²) E*), or a slower impact",
        hertz_impact_overlap(m, v, e, r) / r,
        c.stop
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A sphere of r = 0.01 m, ρ = 2500, E* = 1e5 Pa.
    fn soft(delta: f64, approach_speed: f64, pressing: f64) -> Penetration {
        let (r, m, e): (f64, f64, f64) = (0.01, 2500.0 * 4.0 / 3.0 * std::f64::consts::PI * 1e-6, 1e5);
        let wall_force = 4.0 / 3.0 * e * r.sqrt() * delta.powf(1.5);
        Penetration { ratio: delta / r, delta, radius: r, mass: m, e_star: e, approach_speed, wall_force, pressing, row: 0, wall: 0 }
    }

    const CONTEXT: CauseContext = CauseContext { dt: 1e-5, gravity: 9.81, largest_radius: 0.01, stop: 0.3 };

    #[test]
    fn the_causes_are_told_apart() {
        assert!(likely_cause(&soft(0.006, 1.0, 0.0), &CONTEXT).starts_with("it was already 0.60"));
        // 0.31 r deep, 20 m/s: at most 0.29 r a step earlier, so these sank in.
        assert!(likely_cause(&soft(0.0031, 20.0, 2.0), &CONTEXT).starts_with("it is pressed into the wall"));
        let coarse = CauseContext { dt: 2e-3, ..CONTEXT };
        let cause = likely_cause(&soft(0.0031, 20.0, 0.0), &coarse);
        assert!(cause.starts_with("the time step"), "{cause}");
        let soft_cause = likely_cause(&soft(0.0031, 20.0, 0.0), &CONTEXT);
        assert!(soft_cause.starts_with("too soft for the speed"), "{soft_cause}");
    }

    #[test]
    fn the_stiffness_asked_for_holds_the_impact_at_the_stop_depth() {
        // The E* the message asks for gives, at the same speed, δ = stop r exactly.
        let p = soft(0.0031, 20.0, 0.0);
        let u = 8.0 / 15.0 * p.e_star * p.radius.sqrt() * p.delta.powf(2.5);
        let v = (400.0 + 2.0 * u / p.mass).sqrt();
        let e_needed = 15.0 * p.mass * v * v / (16.0 * p.radius.sqrt() * (0.3 * p.radius).powf(2.5));
        assert!((hertz_impact_overlap(p.mass, v, e_needed, p.radius) / (0.3 * p.radius) - 1.0).abs() < 1e-12);
        // At rest at the deepest point (v_n = 0) the speed told is the one whose impact
        // reaches exactly this overlap at this E*: U = (8/15) E* √R δ^(5/2) is Hertz's energy.
        let at_rest = soft(0.0031, 0.0, 0.0);
        let v = (2.0 * 8.0 / 15.0 * at_rest.e_star * at_rest.radius.sqrt() * at_rest.delta.powf(2.5) / at_rest.mass).sqrt();
        assert!((hertz_impact_overlap(at_rest.mass, v, at_rest.e_star, at_rest.radius) / at_rest.delta - 1.0).abs() < 1e-12);
    }

    #[test]
    fn the_merge_is_deterministic() {
        let a = Penetration { row: 5, ..soft(0.002, 0.0, 0.0) };
        let b = Penetration { row: 3, ..a };
        let (mut x, mut y) = (StepDepth::default(), StepDepth::default());
        x.add(a, 0.1);
        y.add(b, 0.1);
        assert_eq!(x.merge(y).deepest.unwrap().row, 3);
        assert_eq!(y.merge(x).deepest.unwrap().row, 3);
        assert_eq!(x.merge(y).beyond_warning, 2);
    }
}

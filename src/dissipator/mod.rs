//! Energy dissipators on cables: the brake ring ([`brake_ring`], the kernel), an
//! elasto-plastic slip element between a cable's end sphere and its anchor. Plugin:
//! [`DissipatorPlugin`], on when the scenario has a `dissipators` section.
//!
//! This folder is the worked example of a plugin: its scenario section ([`config`]), its
//! resolution (names to particles, with located errors), its bound on the time step, its
//! place in the step ([`PostForceSystems::Dissipators`]), its energy terms (elastic, slip)
//! and its series, all here; the rest of the engine names none of it.

pub mod brake_ring;
pub mod config;

use brake_ring::{brake_ring, time_step_bound, BrakeRingForce, BrakeRingParams, BrakeRingState};
use config::{CableEnd, DissipatorSpec};
use crate::plugin::{BuildCtx, Plugin};
use crate::schedule::PostForceSystems;
use crate::world::components::{Force, Motion, Particle, ParticleBundle, Position};
use crate::world::energy::{Account, EnergyTerms};
use crate::world::error::ScenarioError;
use crate::world::index::Index;
use crate::world::locate::{At, Source};
use crate::world::series::{Column, Diagnostic};
use crate::world::stability::StepBound;
use crate::world::table::single_table;
use crate::world::run_state::RunState;
use bevy_ecs::prelude::*;
use glam::DVec3;

/// One brake ring of the scene.
#[derive(Clone, Debug, serde::Serialize, serde::Deserialize)]
pub struct Ring {
    /// Its name (series prefix).
    pub name: String,
    /// The cable sphere it holds (its id = table row).
    pub particle: u32,
    /// The fixed anchor point, m.
    pub anchor: DVec3,
    /// Its law.
    pub params: BrakeRingParams,
    /// Its state (slip, dissipated energy, lock).
    pub state: BrakeRingState,
    /// What it did in the last step.
    pub last: BrakeRingForce,
    /// Elastic energy its spring held when it ruptured (the last intact step's), J: lost.
    pub released: f64,
}

/// A scene started from a checkpoint's bodies: a ring the checkpoint's scene had too (same
/// sphere, anchor and law) keeps its state, its rest length and slip, with no energy
/// dissipated yet on this run's clock; another ring starts unstressed where its sphere is
/// now (the rest length the build took from the sphere's generated place would pull a
/// settled cable at t = 0).
fn start_rings(world: &mut World, saved: BrakeRings) -> Result<(), String> {
    let mut q = world.query_filtered::<(&crate::world::components::ParticleId, &Position), With<Particle>>();
    let place: std::collections::HashMap<u32, DVec3> = q.iter(world).map(|(id, x)| (id.0, x.0)).collect();
    for ring in &mut world.resource_mut::<BrakeRings>().0 {
        match saved.0.iter().find(|s| s.particle == ring.particle && s.anchor == ring.anchor && s.params == ring.params) {
            Some(s) => (ring.state, ring.last, ring.released) = (BrakeRingState { dissipated: 0.0, ..s.state }, s.last, 0.0),
            None => ring.state = BrakeRingState::new(place.get(&ring.particle).map_or(ring.state.rest_length, |x| x.distance(ring.anchor))),
        }
    }
    Ok(())
}

/// The rings, updated every step.
#[derive(Resource, Clone, Debug, Default, serde::Serialize, serde::Deserialize)]
pub struct BrakeRings(pub Vec<Ring>);

/// Each ring pulls its sphere toward its anchor (PostForce stage, after damping: a ring
/// is an element of the structure, not a drive).
pub fn apply_brake_rings(mut rings: ResMut<BrakeRings>, mut q: Query<(&Position, &mut Force), With<Particle>>) {
    let Some((x, mut force)) = single_table(q.contiguous_iter_mut().expect("dense particle table")) else { return };
    let force = force.bypass_change_detection();
    for ring in rings.0.iter_mut() {
        // A cable spawned later has no sphere yet.
        let Some(x_p) = x.get(ring.particle as usize) else { continue };
        let (held, intact) = (ring.last.elastic_energy, !ring.state.broken);
        ring.last = brake_ring(&ring.params, &mut ring.state, x_p.0, ring.anchor);
        if intact && ring.state.broken {
            ring.released = held;
        }
        force[ring.particle as usize].0 += ring.last.force_on_i;
    }
}

/// Brake rings on cables.
pub struct DissipatorPlugin {
    rings: Vec<Ring>,
    bound: StepBound,
}

impl DissipatorPlugin {
    /// Resolves the `dissipators` section: the cable's end sphere by name, with located
    /// errors. `particles` are all particles in id order. `None` without dissipators.
    pub fn resolve(specs: &[DissipatorSpec], index: &Index, particles: &[&ParticleBundle], src: &Source) -> Result<Option<Self>, ScenarioError> {
        if specs.is_empty() {
            return Ok(None);
        }
        let mut rings = Vec::new();
        let mut bound = StepBound { what: "brake ring stiffness", ..StepBound::NONE };
        for (k, spec) in specs.iter().enumerate() {
            let at = |field: &'static str| [At::Field("dissipators"), At::Item(k), At::Field(field)];
            let group = index.group(&spec.cable).filter(|&g| g > 0).ok_or_else(|| {
                src.error_in(&at("cable"), format!("the brake ring \"{}\" holds the cable \"{}\", which no generator makes", spec.name, spec.cable))
                    .with_hint(format!("named generators: {}", index.groups[1..].iter().map(|g| format!("\"{g}\"")).collect::<Vec<_>>().join(", ")))
            })?;
            let mut members = particles.iter().filter(|p| p.group.0 == group);
            let end = match spec.end {
                CableEnd::First => members.next(),
                CableEnd::Last => members.last(),
            };
            let end = end.ok_or_else(|| src.error_in(&at("cable"), format!("the cable \"{}\" has no spheres", spec.cable)))?;
            if end.motion != Motion::Free {
                return Err(src.error_in(&at("end"), format!("the end sphere of \"{}\" does not move: a brake ring on it would do nothing", spec.cable)));
            }
            let rest_length = end.position.0.distance(spec.anchor);
            let params = BrakeRingParams {
                k_e: spec.stiffness,
                f_y: spec.activation_force,
                k_h: spec.hardening,
                stroke: spec.stroke,
                f_break: spec.break_force,
            };
            let dt = time_step_bound(params.k_e, end.mass.0, f64::INFINITY);
            bound = bound.min(StepBound { dt, what: "brake ring stiffness", particle: Some(end.id.0) });
            rings.push(Ring {
                name: spec.name.clone(),
                particle: end.id.0,
                anchor: spec.anchor,
                params,
                state: BrakeRingState::new(rest_length),
                last: BrakeRingForce::default(),
                released: 0.0,
            });
        }
        Ok(Some(DissipatorPlugin { rings, bound }))
    }
}

impl Plugin for DissipatorPlugin {
    fn run_state(&self, state: &mut RunState) {
        state.custom_initial_or_default("dissipator.rings", |w| w.resource::<BrakeRings>().clone(), |w, rings| {
            w.insert_resource(rings);
            Ok(())
        }, start_rings);
    }
    fn name(&self) -> &'static str {
        "dissipator"
    }
    fn reason(&self) -> String {
        format!("{} brake rings", self.rings.len())
    }
    fn step_bound(&self) -> Option<StepBound> {
        Some(self.bound)
    }
    fn series(&self) -> Vec<Box<dyn Diagnostic>> {
        vec![Box::new(RingSeries { names: self.rings.iter().map(|r| r.name.clone()).collect() })]
    }
    fn build(&self, _ctx: &BuildCtx, world: &mut World, schedule: &mut Schedule) -> Result<(), String> {
        world.insert_resource(BrakeRings(self.rings.clone()));
        schedule.add_systems(apply_brake_rings.in_set(PostForceSystems::Dissipators));
        // Its energy terms: what the rings hold, what their slip has dissipated, and what
        // rings that ruptured held then.
        let mut terms = world.resource_mut::<EnergyTerms>();
        terms.register("brake_elastic", Account::Held, |w| w.resource::<BrakeRings>().0.iter().map(|r| r.last.elastic_energy).sum());
        terms.register("brake_slip", Account::Lost, |w| w.resource::<BrakeRings>().0.iter().map(|r| r.state.dissipated).sum());
        if self.rings.iter().any(|r| r.params.f_break.is_some()) {
            terms.register("brake_rupture", Account::Lost, |w| w.resource::<BrakeRings>().0.iter().map(|r| r.released).sum());
        }
        Ok(())
    }
}

/// Force, slip and dissipated energy of every ring.
struct RingSeries {
    names: Vec<String>,
}

impl Diagnostic for RingSeries {
    fn columns(&self) -> Vec<Column> {
        self.names
            .iter()
            .flat_map(|n| [Column::new(format!("{n}_force"), "N"), Column::new(format!("{n}_slip"), "m"), Column::new(format!("{n}_dissipated"), "J")])
            .collect()
    }
    fn sample(&mut self, world: &mut World) -> Vec<f64> {
        world.resource::<BrakeRings>().0.iter().flat_map(|r| [r.last.tension, r.state.slip, r.state.dissipated]).collect()
    }
    fn name(&self) -> String {
        "brake_rings".to_owned()
    }
}

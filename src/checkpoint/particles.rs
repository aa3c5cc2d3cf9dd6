//! The state every scene has: the clock and the particles (all their components, in id
//! order, which is table-row order: a restart spawns them back into the same rows).

use crate::world::run_state::RunState;
use crate::world::components::*;
use crate::world::time::Clock;
use bevy_ecs::prelude::*;
use glam::DVec3;
use serde::{Deserialize, Serialize};

/// One particle, every component.
#[derive(Serialize, Deserialize)]
struct SavedParticle {
    id: u32,
    position: DVec3,
    velocity: DVec3,
    angular_velocity: DVec3,
    /// The force and torque of the last step: the next step's first half-kick uses them.
    force: DVec3,
    torque: DVec3,
    radius: f64,
    mass: f64,
    inertia: f64,
    material: u16,
    group: u16,
    motion: Motion,
}

fn save(world: &mut World) -> Vec<SavedParticle> {
    let mut q = world.query_filtered::<(&ParticleId, &Position, &Velocity, &AngularVelocity, &Force, &Torque, &Radius, &Mass, &MomentOfInertia, &MaterialIndex, &GroupIndex, &Motion), With<Particle>>();
    let mut out: Vec<SavedParticle> = q
        .iter(world)
        .map(|(id, x, v, w, f, t, r, m, i, mat, g, motion)| SavedParticle {
            id: id.0,
            position: x.0,
            velocity: v.0,
            angular_velocity: w.0,
            force: f.0,
            torque: t.0,
            radius: r.0,
            mass: m.0,
            inertia: i.0,
            material: mat.0,
            group: g.0,
            motion: *motion,
        })
        .collect();
    out.sort_by_key(|p| p.id);
    out
}

/// The saved particles instead of those the build spawned with the same ids; the build's
/// others (a scene started from the state adds debris at t = 0) follow them. The table is
/// refilled in id order: row = id.
fn restore(world: &mut World, saved: Vec<SavedParticle>) -> Result<(), String> {
    if let Some((k, p)) = saved.iter().enumerate().find(|(k, p)| p.id != *k as u32) {
        return Err(format!("the checkpoint's particle {k} has id {}: its particles are not numbered in order", p.id));
    }
    let others: Vec<SavedParticle> = self::save(world).into_iter().filter(|p| p.id as usize >= saved.len()).collect();
    if let Some(p) = others.first().filter(|p| p.id as usize != saved.len()) {
        return Err(format!("the scene's particles at t = 0 start at id {} after the checkpoint's {}: they do not follow them", p.id, saved.len()));
    }
    let built: Vec<Entity> = world.query_filtered::<Entity, With<Particle>>().iter(world).collect();
    for e in built {
        world.despawn(e);
    }
    world.insert_resource(crate::world::run_state::LoadedParticles(saved.len() as u32));
    world.spawn_batch(saved.into_iter().chain(others).map(|p| ParticleBundle {
        particle: Particle,
        id: ParticleId(p.id),
        position: Position(p.position),
        velocity: Velocity(p.velocity),
        angular_velocity: AngularVelocity(p.angular_velocity),
        force: Force(p.force),
        torque: Torque(p.torque),
        radius: Radius(p.radius),
        mass: Mass(p.mass),
        inertia: MomentOfInertia(p.inertia),
        material: MaterialIndex(p.material),
        group: GroupIndex(p.group),
        motion: p.motion,
    }));
    Ok(())
}

/// How many particles a checkpoint's sections hold.
pub fn count(sections: &[(String, Vec<u8>)]) -> Result<u32, String> {
    let bytes = sections.iter().find(|s| s.0 == "particles").ok_or("the checkpoint holds no particles")?;
    Ok(crate::world::run_state::decode::<Vec<SavedParticle>>("particles", &bytes.1)?.len() as u32)
}

/// Declares the clock and the particles (first: the plugins' state refers to them).
pub fn declare(state: &mut RunState) {
    state.resource::<Clock>("clock");
    state.custom("particles", save, restore).initial_state();
}

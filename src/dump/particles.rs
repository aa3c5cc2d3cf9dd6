//! A particle frame: every particle's state, as VTK point data and as a CSV table.

use super::vtk::{point_cloud, scalars, vectors};
use crate::world::components::*;
use crate::world::index::Index;
use bevy_ecs::prelude::*;
use glam::DVec3;
use serde::Serialize;
use std::path::Path;

/// One particle's state in a frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ParticleRecord {
    /// Stable id.
    pub id: u32,
    /// Index into the scene's group (generator) names.
    pub group: u16,
    /// Index into the materials.
    pub material: u16,
    /// How the integrator treats it.
    pub motion: Motion,
    /// m.
    pub radius: f64,
    /// kg.
    pub mass: f64,
    /// m.
    pub position: DVec3,
    /// m/s.
    pub velocity: DVec3,
    /// rad/s.
    pub angular_velocity: DVec3,
    /// Total force of the step without gravity, N.
    pub force: DVec3,
    /// Total torque of the step, N·m.
    pub torque: DVec3,
}

/// Every particle, sorted by id.
pub fn gather(world: &mut World) -> Vec<ParticleRecord> {
    let mut q = world.query_filtered::<(
        (&ParticleId, &GroupIndex, &MaterialIndex, &Motion, &Radius, &Mass),
        (&Position, &Velocity, &AngularVelocity, &Force, &Torque),
    ), With<Particle>>();
    let mut records: Vec<ParticleRecord> = q
        .iter(world)
        .map(|((id, g, m, motion, r, mass), (x, v, w, f, t))| ParticleRecord {
            id: id.0,
            group: g.0,
            material: m.0,
            motion: *motion,
            radius: r.0,
            mass: mass.0,
            position: x.0,
            velocity: v.0,
            angular_velocity: w.0,
            force: f.0,
            torque: t.0,
        })
        .collect();
    records.sort_by_key(|r| r.id);
    records
}

/// Motion as a number for VTK (0 free, 1 fixed, 2 driven) and as a word for the CSV.
fn motion_code(m: Motion) -> (u8, &'static str) {
    match m {
        Motion::Free => (0, "free"),
        Motion::Fixed => (1, "fixed"),
        Motion::Driven => (2, "driven"),
    }
}

/// The frame as VTK poly data: one vertex per particle, its state as point data.
pub fn to_vtk(records: &[ParticleRecord]) -> vtkio::model::Vtk {
    let column = |f: &dyn Fn(&ParticleRecord) -> DVec3| records.iter().map(f).collect::<Vec<_>>();
    let data = vec![
        scalars("id", records.iter().map(|r| r.id).collect::<Vec<u32>>()),
        scalars("group", records.iter().map(|r| i32::from(r.group)).collect::<Vec<i32>>()),
        scalars("material", records.iter().map(|r| i32::from(r.material)).collect::<Vec<i32>>()),
        scalars("motion", records.iter().map(|r| motion_code(r.motion).0).collect::<Vec<u8>>()),
        scalars("radius", records.iter().map(|r| r.radius).collect::<Vec<f64>>()),
        scalars("mass", records.iter().map(|r| r.mass).collect::<Vec<f64>>()),
        scalars("speed", records.iter().map(|r| r.velocity.length()).collect::<Vec<f64>>()),
        vectors("velocity", &column(&|r| r.velocity)),
        vectors("angular_velocity", &column(&|r| r.angular_velocity)),
        vectors("force", &column(&|r| r.force)),
        vectors("torque", &column(&|r| r.torque)),
    ];
    point_cloud("flexdem particles", &column(&|r| r.position), None, data, Vec::new())
}

/// A CSV row (headers carry the units, in their SI case).
#[derive(Serialize)]
#[allow(non_snake_case)]
struct Row<'a> {
    id: u32,
    group: &'a str,
    material: &'a str,
    motion: &'static str,
    radius_m: f64,
    mass_kg: f64,
    x_m: f64,
    y_m: f64,
    z_m: f64,
    vx_m_s: f64,
    vy_m_s: f64,
    vz_m_s: f64,
    wx_rad_s: f64,
    wy_rad_s: f64,
    wz_rad_s: f64,
    fx_N: f64,
    fy_N: f64,
    fz_N: f64,
    tx_N_m: f64,
    ty_N_m: f64,
    tz_N_m: f64,
}

/// Writes the frame as CSV, one row per particle, groups and materials by name.
pub fn write_csv(path: &Path, records: &[ParticleRecord], index: &Index) -> Result<(), csv::Error> {
    let mut w = csv::Writer::from_path(path)?;
    for r in records {
        let material = index.materials.materials.get(usize::from(r.material)).map(|m| m.name.as_str()).unwrap_or("");
        let ([x, y, z], [vx, vy, vz]) = (r.position.to_array(), r.velocity.to_array());
        let ([wx, wy, wz], [fx, fy, fz], [tx, ty, tz]) = (r.angular_velocity.to_array(), r.force.to_array(), r.torque.to_array());
        w.serialize(Row {
            id: r.id,
            group: index.groups.get(usize::from(r.group)).map(String::as_str).unwrap_or(""),
            material,
            motion: motion_code(r.motion).1,
            radius_m: r.radius,
            mass_kg: r.mass,
            x_m: x,
            y_m: y,
            z_m: z,
            vx_m_s: vx,
            vy_m_s: vy,
            vz_m_s: vz,
            wx_rad_s: wx,
            wy_rad_s: wy,
            wz_rad_s: wz,
            fx_N: fx,
            fy_N: fy,
            fz_N: fz,
            tx_N_m: tx,
            ty_N_m: ty,
            tz_N_m: tz,
        })?;
    }
    w.flush()?;
    Ok(())
}

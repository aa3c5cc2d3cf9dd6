//! A bond frame: every intact bond's loads, as VTK lines between the particle centres (cell
//! data) and as a CSV table.

use super::particles::ParticleRecord;
use super::vtk::{point_cloud, scalars, Cells};
use crate::bond::parallel_bond::bond_stresses;
use crate::bond::{Bond, BondState, BondTypes};
use crate::world::index::Index;
use bevy_ecs::prelude::*;
use serde::Serialize;
use std::path::Path;

/// One bond's state in a frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BondRecord {
    /// Particle ids of its ends.
    pub i: u32,
    /// See `i`.
    pub j: u32,
    /// Index into the bond types.
    pub kind: u16,
    /// Centre distance, m.
    pub length: f64,
    /// Normal force, tension positive, N.
    pub tension: f64,
    /// Magnitude of the shear force, N.
    pub shear: f64,
    /// Magnitude of the twisting moment, N·m.
    pub twist: f64,
    /// Magnitude of the bending moment, N·m.
    pub bending: f64,
    /// σ_max, Pa (tension positive).
    pub sigma_max: f64,
    /// τ_max, Pa.
    pub tau_max: f64,
    /// σ_max / σ_c (0 for an unbreakable type).
    pub tension_utilisation: f64,
    /// τ_max / τ_c (0 for an unbreakable type).
    pub shear_utilisation: f64,
}

/// Every intact bond, sorted by its ends.
pub fn gather(world: &mut World) -> Vec<BondRecord> {
    let Some(types) = world.get_resource::<BondTypes>().cloned() else { return Vec::new() };
    let mut q = world.query::<(&Bond, &BondState)>();
    let mut records: Vec<BondRecord> = q
        .iter(world)
        .map(|(b, s)| {
            let (sigma, tau) = bond_stresses(&b.section, &s.loads);
            let p = &types.params[usize::from(b.kind)];
            BondRecord {
                i: b.i,
                j: b.j,
                kind: b.kind,
                length: 2.0 * s.loads.half_length,
                tension: -s.loads.f_n,
                shear: s.loads.f_t.length(),
                twist: s.loads.m_n.abs(),
                bending: s.loads.m_t.length(),
                sigma_max: sigma,
                tau_max: tau,
                tension_utilisation: sigma / p.sigma_c,
                shear_utilisation: tau / p.tau_c,
            }
        })
        .collect();
    records.sort_by_key(|r| (r.i, r.j));
    records
}

/// Row of particle `id` in `particles` (sorted by id).
fn row(particles: &[ParticleRecord], id: u32) -> u64 {
    particles.binary_search_by_key(&id, |p| p.id).expect("a bond's particles exist") as u64
}

/// The frame as VTK poly data: the particle centres as points, one line cell per bond.
pub fn to_vtk(bonds: &[BondRecord], particles: &[ParticleRecord]) -> vtkio::model::Vtk {
    let lines = bonds.iter().map(|b| [row(particles, b.i), row(particles, b.j)]).collect();
    let column = |f: fn(&BondRecord) -> f64| bonds.iter().map(f).collect::<Vec<f64>>();
    let cell = vec![
        scalars("i", bonds.iter().map(|b| b.i).collect::<Vec<u32>>()),
        scalars("j", bonds.iter().map(|b| b.j).collect::<Vec<u32>>()),
        scalars("type", bonds.iter().map(|b| i32::from(b.kind)).collect::<Vec<i32>>()),
        scalars("length", column(|b| b.length)),
        scalars("tension", column(|b| b.tension)),
        scalars("shear_force", column(|b| b.shear)),
        scalars("twisting_moment", column(|b| b.twist)),
        scalars("bending_moment", column(|b| b.bending)),
        scalars("sigma_max", column(|b| b.sigma_max)),
        scalars("tau_max", column(|b| b.tau_max)),
        scalars("tension_utilisation", column(|b| b.tension_utilisation)),
        scalars("shear_utilisation", column(|b| b.shear_utilisation)),
    ];
    let points: Vec<_> = particles.iter().map(|p| p.position).collect();
    point_cloud("flexdem bonds", &points, Some(Cells::Lines(lines)), Vec::new(), cell)
}

/// A CSV row (headers carry the units, in their SI case).
#[derive(Serialize)]
#[allow(non_snake_case)]
struct Row<'a> {
    i: u32,
    j: u32,
    group: &'a str,
    bond_type: &'a str,
    length_m: f64,
    tension_N: f64,
    shear_force_N: f64,
    twisting_moment_N_m: f64,
    bending_moment_N_m: f64,
    sigma_max_Pa: f64,
    tau_max_Pa: f64,
    tension_utilisation: f64,
    shear_utilisation: f64,
}

/// Writes the frame as CSV, one row per bond; `group` is the group of its first particle.
pub fn write_csv(path: &Path, bonds: &[BondRecord], particles: &[ParticleRecord], types: &BondTypes, index: &Index) -> Result<(), csv::Error> {
    let mut w = csv::Writer::from_path(path)?;
    for b in bonds {
        let group = particles[row(particles, b.i) as usize].group;
        w.serialize(Row {
            i: b.i,
            j: b.j,
            group: index.groups.get(usize::from(group)).map(String::as_str).unwrap_or(""),
            bond_type: &types.names[usize::from(b.kind)],
            length_m: b.length,
            tension_N: b.tension,
            shear_force_N: b.shear,
            twisting_moment_N_m: b.twist,
            bending_moment_N_m: b.bending,
            sigma_max_Pa: b.sigma_max,
            tau_max_Pa: b.tau_max,
            tension_utilisation: b.tension_utilisation,
            shear_utilisation: b.shear_utilisation,
        })?;
    }
    w.flush()?;
    Ok(())
}

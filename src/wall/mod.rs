//! Rigid walls: planes, rectangles and triangle meshes, optionally moving at a prescribed
//! velocity. Plugin: [`WallContactPlugin`]; geometry in [`geometry`] and [`mesh_contact`],
//! the one-sided contact rule in [`sided`], the penetration monitor in [`penetration`].
//!
//! Each particle keeps a candidate list of wall elements within the skin, rebuilt when the
//! particles plus the walls have moved more than half the skin; each step then evaluates
//! Hertz-Mindlin (wall side: infinite mass, R* = R_i, the wall material's E and ν) for the
//! candidates only. Every wall has a side: a plane its normal's, a rectangle u × v's, a
//! mesh its triangles' winding (either turned by `side: Flip`).

pub mod config;
pub mod energy;
pub mod geometry;
pub mod mesh_contact;
pub mod penetration;
pub mod resolve;
mod shape;
pub mod sided;
mod stl;

pub use shape::{TriMesh, Wall, WallOffset, WallShape};
pub use penetration::WallPenetration;
pub use stl::parse_stl;

use crate::broad_phase::{carried, carry_over, grid::max_displacement_sq, group_starts, NeighborList};
use crate::world::components::*;
use crate::contact::rolling::{rolling_torque, ContactMoments, RollingModel, SpinSprings};
use crate::contact::{hertz_mindlin, ContactConfig, ContactLaw, ContactPoint};
use crate::world::material::InteractionTable;
use crate::world::table::{single_table, split_by_chunks, split_by_chunks_or_empty, ForceQuery, CHUNK};
use crate::plugin::{BuildCtx, Plugin};
use crate::world::index::ParticleSummary;
use crate::schedule::{stepping, ContactSystems, DiagnosticsSystems, Stage};
use crate::world::energy::{Account, EnergyTerms};
use crate::world::kicks::HalfKicks;
use crate::contact::energy::ContactLosses;
use energy::{accrue_wall_energy, wall_elastic_energy, WallEnergy};
use crate::world::time::{Clock, StepParams};
use crate::world::run_state::RunState;
use bevy_ecs::prelude::*;
use geometry::{closest_point_on_rectangle, rectangle_hit};
use glam::DVec3;
use mesh_contact::{dedup_mesh_hits, triangle_hit, MeshFeature, TriangleHit};
use penetration::{CauseContext, Penetration, StepDepth};
use rayon::prelude::*;
use sided::sided_contact;

/// Position of a wall in the scenario's wall list.
#[derive(Component, Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub struct WallIndex(pub u16);

/// Candidate (wall, element) pairs per particle, with their contact history.
#[derive(Resource, Clone, Debug, Default, serde::Serialize, serde::Deserialize)]
pub struct WallContacts {
    /// Skin, m.
    pub skin: f64,
    /// `keys[start[p]..start[p + 1]]` are particle p's candidates (wall, element), ascending.
    pub start: Vec<u32>,
    /// Candidate keys.
    pub keys: Vec<(u16, u32)>,
    /// Tangential history per candidate, m.
    pub shear: Vec<DVec3>,
    /// Rolling and twisting moments per candidate (the torque on the particle is their
    /// opposite); empty unless the rolling model has springs.
    pub rolling: Vec<ContactMoments>,
    /// Whether `rolling` is kept.
    pub keeps_rolling: bool,
    /// Normal force per candidate, N (0 when not touching or not counted).
    pub normal: Vec<f64>,
    /// Force on the particle per candidate, N (valid where `normal != 0`; for diagnostics).
    pub force: Vec<DVec3>,
    /// Contact normal (particle → wall) and overlap per candidate (valid where `normal != 0`;
    /// for the energy ledger).
    pub geometry: Vec<(DVec3, f64)>,
    /// Material of each wall.
    pub wall_material: Vec<u16>,
    /// Elastic energy the contacts of removed walls held when they went, J.
    pub released: f64,
    /// Which walls stood at the last rebuild (a removed wall has no candidates).
    standing: Vec<bool>,
    reference: Vec<DVec3>,
    wall_reference: Vec<DVec3>,
    list_generation: u64,
    displacement_at_build: f64,
    /// Number of rebuilds.
    pub generation: u64,
}

impl WallContacts {
    /// Number of touching particle–wall contacts.
    pub fn touching(&self) -> usize {
        self.normal.iter().filter(|f| **f != 0.0).count()
    }

    /// True when some candidate may be missing. With a neighbour list, its per-step
    /// displacement bound is reused (no extra pass): a particle has moved at most
    /// `list.max_displacement + displacement_at_build` since this list was built.
    fn is_stale(&self, positions: &[Position], walls: &[(&Wall, DVec3)], list: Option<&NeighborList>, t: f64) -> bool {
        if positions.len() != self.reference.len() || walls.len() != self.wall_reference.len() {
            return true;
        }
        if walls.iter().zip(&self.standing).any(|((w, _), s)| w.stands_at(t) != *s) {
            return true;
        }
        let wall_moved = walls.iter().zip(&self.wall_reference).map(|((_, o), r)| o.distance(*r)).fold(0.0, f64::max);
        let particle_moved = match list {
            Some(list) if list.generation != self.list_generation => return true,
            Some(list) => list.max_displacement + self.displacement_at_build,
            None => max_displacement_sq(positions, &self.reference).sqrt(),
        };
        particle_moved + wall_moved > 0.5 * self.skin
    }

    fn rebuild(&mut self, positions: &[Position], radii: &[Radius], walls: &[(&Wall, DVec3)], list: Option<&NeighborList>, t: f64) {
        const CHUNK: usize = 512;
        let n = positions.len();
        let skin = self.skin;
        let standing: Vec<bool> = walls.iter().map(|(w, _)| w.stands_at(t)).collect();
        let lists: Vec<Vec<(u32, (u16, u32))>> = (0..n.div_ceil(CHUNK))
            .into_par_iter()
            .map(|c| {
                let mut out = Vec::new();
                for p in c * CHUNK..((c + 1) * CHUNK).min(n) {
                    let (x, reach) = (positions[p].0, radii[p].0 + skin);
                    for (w, (wall, offset)) in walls.iter().enumerate().filter(|(w, _)| standing[*w]) {
                        for e in 0..wall.shape.element_count() {
                            if distance_to_element(&wall.shape, e as u32, *offset, x) < reach {
                                out.push((p as u32, (w as u16, e as u32)));
                            }
                        }
                    }
                }
                out
            })
            .collect();
        let flat: Vec<(u32, (u16, u32))> = lists.concat();
        let start = group_starts(n, flat.iter().map(|c| c.0));
        let keys: Vec<(u16, u32)> = flat.iter().map(|c| c.1).collect();
        let moved = carry_over(&self.keys, &self.start, &keys, &start);
        self.shear = carried(&moved, &self.shear);
        if self.keeps_rolling {
            self.rolling = carried(&moved, &self.rolling);
        }
        self.normal = vec![0.0; keys.len()];
        self.force = vec![DVec3::ZERO; keys.len()];
        self.geometry = vec![(DVec3::ZERO, 0.0); keys.len()];
        self.keys = keys;
        self.start = start;
        self.reference = positions.iter().map(|p| p.0).collect();
        self.wall_reference = walls.iter().map(|(_, o)| *o).collect();
        self.standing = standing;
        self.list_generation = list.map_or(0, |l| l.generation);
        self.displacement_at_build = list.map_or(0.0, |l| l.max_displacement);
        self.generation += 1;
    }
}

/// Distance from `x` to element `e` of a wall (signed for planes: negative behind).
/// The wall contact's relative velocity as the dashpots see it: `v_rel`, or with `kicks`
/// the velocity predicted at the step's end (the wall is not kicked; `arm` = R − δ/2).
#[inline]
pub fn predicted(v_rel: DVec3, kicks: Option<&HalfKicks>, row: usize, arm: f64, n: DVec3) -> DVec3 {
    match kicks {
        Some(k) => v_rel - k.dv[row] - (arm * k.dw[row]).cross(n),
        None => v_rel,
    }
}

fn distance_to_element(shape: &WallShape, e: u32, offset: DVec3, x: DVec3) -> f64 {
    match shape {
        WallShape::Plane { point, normal } => (x - (*point + offset)).dot(*normal),
        WallShape::Rectangle { origin, u, v } => closest_point_on_rectangle(x, *origin + offset, *u, *v).distance(x),
        WallShape::Mesh(mesh) => triangle_hit(mesh, e, offset, x).0.distance(x),
    }
}

/// Contact normal (from the particle towards the wall) and overlap, if touching.
fn plane_or_rectangle_contact(shape: &WallShape, offset: DVec3, x: DVec3, r: f64) -> Option<(DVec3, f64)> {
    match shape {
        WallShape::Plane { point, normal } => {
            let d = (x - (*point + offset)).dot(*normal);
            (d < r).then_some((-*normal, r - d))
        }
        WallShape::Rectangle { origin, u, v } => {
            let (q, on_face) = rectangle_hit(x, *origin + offset, *u, *v);
            let normal = u.cross(*v).normalize();
            sided_contact(q, x, r, on_face.then_some(normal), normal)
        }
        WallShape::Mesh(_) => None,
    }
}

/// Outward normal of the mesh surface at a hit's feature (`None` on the open rim).
fn outward_normal(mesh: &TriMesh, feature: MeshFeature) -> Option<DVec3> {
    match feature {
        MeshFeature::Face(t) => Some(mesh.face_normal(t)).filter(|n| *n != DVec3::ZERO),
        MeshFeature::Edge(a, b) => mesh.edge_normal(a, b),
        MeshFeature::Vertex(v) => mesh.vertex_normal(v),
    }
}

/// Which side of a wall faces the particles, for `flexdem check`.
pub fn describe_side(shape: &WallShape) -> String {
    let v = |n: DVec3| format!("({:.4}, {:.4}, {:.4})", n.x, n.y, n.z);
    match shape {
        WallShape::Plane { normal, .. } => format!("plane, particles on the side of {}", v(*normal)),
        WallShape::Rectangle { u, v: e, .. } => format!("rectangle, particles on the side of u × v = {}", v(u.cross(*e).normalize())),
        WallShape::Mesh(mesh) => {
            let (mean, area) = mesh.mean_normal();
            format!(
                "mesh of {} triangles ({area:.4} m²), particles on the side of its normals: area-weighted mean {} (length {:.3}: 1 when flat)",
                mesh.triangles.len(),
                v(mean.normalize_or_zero()),
                mean.length()
            )
        }
    }
}

/// Moves walls with their prescribed velocity (drift stage).
pub fn move_walls(solver: Res<StepParams>, mut walls: Query<(&Wall, &mut WallOffset)>) {
    for (wall, mut offset) in &mut walls {
        offset.0 += wall.velocity * solver.dt;
    }
}


/// Evaluates every particle's wall candidates and adds the forces.
pub fn compute_wall_contacts(
    mut contacts: ResMut<WallContacts>,
    list: Option<Res<NeighborList>>,
    table: Res<InteractionTable>,
    solver: Res<StepParams>,
    config: Res<ContactConfig>,
    clock: Res<Clock>,
    mut monitor: ResMut<WallPenetration>,
    wall_query: Query<(&WallIndex, &Wall, &WallOffset)>,
    ids: Query<&ParticleId, With<Particle>>,
    kicks: Option<Res<HalfKicks>>,
    mut particles: ForceQuery,
) {
    let Some((x, v, w, r, m, mat, motion, mut force, mut torque)) =
        single_table(particles.contiguous_iter_mut().expect("dense particle table"))
    else {
        return;
    };
    let mut walls: Vec<(WallIndex, &Wall, DVec3)> = wall_query.iter().map(|(i, w, o)| (*i, w, o.0)).collect();
    walls.sort_by_key(|w| w.0);
    let walls: Vec<(&Wall, DVec3)> = walls.into_iter().map(|(_, w, o)| (w, o)).collect();
    let list = list.as_deref();
    // Forces act at the step's end: a wall removed at t is gone for the first step that ends at t or later.
    let t = clock.time + solver.dt;
    if contacts.is_stale(x, &walls, list, t) {
        contacts.released += removed_walls_energy(&contacts, &walls, r, mat, &table, &config.law, t);
        contacts.rebuild(x, r, &walls, list, t);
    }
    let c = &mut *contacts;
    let (start, keys) = (&c.start, &c.keys);
    // Split the candidate buffers at the fixed particle chunks, so each task owns its piece.
    type Piece<'a> = ((((&'a mut [DVec3], &'a mut [f64]), &'a mut [DVec3]), &'a mut [(DVec3, f64)]), &'a mut [ContactMoments]);
    let pieces: Vec<Piece> = split_by_chunks(&mut c.shear, start)
        .into_iter()
        .zip(split_by_chunks(&mut c.normal, start))
        .zip(split_by_chunks(&mut c.force, start))
        .zip(split_by_chunks(&mut c.geometry, start))
        .zip(split_by_chunks_or_empty(&mut c.rolling, start))
        .collect();
    let ctx = WallStep {
        table: &table,
        walls: &walls,
        keys,
        dt: solver.dt,
        law: config.law,
        kicks: kicks.as_deref(),
        rolling: config.rolling,
        gravity: solver.gravity,
        warning: monitor.warning,
    };
    let depth = (
        force.bypass_change_detection().par_chunks_mut(CHUNK),
        torque.bypass_change_detection().par_chunks_mut(CHUNK),
        pieces,
    )
        .into_par_iter()
        .enumerate()
        .map_init(Vec::<TriangleHit>::new, |hits, (ch, (fs, ts, ((((shear, normal), forces), geometry), moments)))| {
            let mut depth = StepDepth::default();
            let base = start[ch * CHUNK] as usize;
            for (q, (f, t)) in fs.iter_mut().zip(ts.iter_mut()).enumerate() {
                let p = ch * CHUNK + q;
                let (lo, hi) = (start[p] as usize - base, start[p + 1] as usize - base);
                normal[lo..hi].fill(0.0);
                if motion[p] == Motion::Free && hi > lo {
                    let body = WallBody {
                        x: x[p].0,
                        v: v[p].0,
                        w: w[p].0,
                        r: r[p].0,
                        m: m[p].0,
                        material: mat[p].0,
                        pair_force: f.0,
                        row: p as u32,
                    };
                    let slots = Slots {
                        shear: &mut shear[lo..hi],
                        normal: &mut normal[lo..hi],
                        force: &mut forces[lo..hi],
                        geometry: &mut geometry[lo..hi],
                        rolling: if moments.is_empty() { &mut [] } else { &mut moments[lo..hi] },
                    };
                    let (df, dtq) = ctx.particle(&body, start[p] as usize, slots, hits, &mut depth);
                    f.0 += df;
                    t.0 += dtq;
                }
                for (k, fn_) in (lo..hi).zip(&normal[lo..hi]) {
                    if *fn_ == 0.0 {
                        shear[k] = DVec3::ZERO;
                        if let Some(m) = moments.get_mut(k) {
                            *m = ContactMoments::default();
                        }
                    }
                }
            }
            depth
        })
        .reduce(StepDepth::default, StepDepth::merge);
    let context = CauseContext { dt: solver.dt, gravity: solver.gravity.length(), largest_radius: monitor.largest_radius, stop: monitor.stop };
    let id = |row: u32| single_table(ids.contiguous_iter().expect("dense particle table")).map_or(row, |ids| ids[row as usize].0);
    monitor.record(depth, clock.step + 1, clock.time + solver.dt, context, id);
}

/// Elastic energy held by the touching contacts of the walls that stood at the last rebuild
/// and are gone at `t`, J (it leaves the ledger's held terms when they go).
fn removed_walls_energy(c: &WallContacts, walls: &[(&Wall, DVec3)], radii: &[Radius], materials: &[MaterialIndex], table: &InteractionTable, law: &ContactLaw, t: f64) -> f64 {
    let gone: Vec<bool> = walls.iter().zip(&c.standing).map(|((w, _), s)| *s && !w.stands_at(t)).collect();
    if !gone.contains(&true) {
        return 0.0;
    }
    let mut energy = 0.0;
    for p in 0..c.start.len().saturating_sub(1) {
        for k in c.start[p] as usize..c.start[p + 1] as usize {
            let wall = c.keys[k].0 as usize;
            if gone[wall] {
                energy += energy::candidate_elastic_energy(c, k, radii[p].0, table.get(materials[p].0, c.wall_material[wall]), law);
            }
        }
    }
    energy
}

/// The particle's state as the wall kernel needs it.
struct WallBody {
    x: DVec3,
    v: DVec3,
    w: DVec3,
    r: f64,
    m: f64,
    material: u16,
    /// Particle contact forces on it so far this step, N (for the penetration monitor).
    pair_force: DVec3,
    row: u32,
}

/// One particle's candidate buffers.
struct Slots<'a> {
    shear: &'a mut [DVec3],
    normal: &'a mut [f64],
    force: &'a mut [DVec3],
    geometry: &'a mut [(DVec3, f64)],
    /// Rolling moments (empty unless kept).
    rolling: &'a mut [ContactMoments],
}

/// What every particle's wall evaluation shares within one step.
struct WallStep<'a> {
    table: &'a InteractionTable,
    walls: &'a [(&'a Wall, DVec3)],
    keys: &'a [(u16, u32)],
    dt: f64,
    law: crate::contact::ContactLaw,
    /// This step's half-kicks, when the dashpots act with the predicted velocity.
    kicks: Option<&'a HalfKicks>,
    rolling: Option<RollingModel>,
    gravity: DVec3,
    /// Warning fraction of the penetration monitor.
    warning: f64,
}

impl WallStep<'_> {
    /// Force and torque on one particle from its candidates `first..first + shear.len()`;
    /// its contacts are added to the step's `depth`.
    fn particle(&self, b: &WallBody, first: usize, slots: Slots, hits: &mut Vec<TriangleHit>, depth: &mut StepDepth) -> (DVec3, DVec3) {
        let Slots { shear, normal, force: forces, geometry, rolling: moments } = slots;
        let (mut force, mut torque, mut rolling_load) = (DVec3::ZERO, DVec3::ZERO, 0.0);
        let mut apply = |n: DVec3, delta_n: f64, wall: &Wall, wall_index: u16, slot: usize, shear: &mut [DVec3], normal: &mut [f64]| {
            let arm = b.r - 0.5 * delta_n;
            let v_rel = wall.velocity - b.v - (arm * b.w).cross(n);
            let v_damp = predicted(v_rel, self.kicks, b.row as usize, arm, n);
            let point = ContactPoint { n, delta_n, r_star: b.r, m_star: b.m, v_rel, v_damp };
            let coefficients = self.table.get(b.material, wall.material);
            let res = hertz_mindlin(coefficients, &point, &self.law, &mut shear[slot], self.dt);
            force += res.force_on_i;
            torque += arm * n.cross(res.force_on_i);
            match self.rolling {
                Some(RollingModel::ConstantTorque) => rolling_load += coefficients.rolling_friction * res.normal.max(0.0),
                // R_r = R against a wall; walls do not spin.
                Some(RollingModel::ElasticPlastic) => {
                    torque -= SpinSprings::at(coefficients, &self.law, &point, res.normal, b.r).update(n, b.w, &mut moments[slot], self.dt);
                }
                None => {}
            }
            normal[slot] = if res.normal == 0.0 { f64::MIN_POSITIVE } else { res.normal };
            forces[slot] = res.force_on_i;
            geometry[slot] = (n, delta_n);
            let contact = Penetration {
                ratio: delta_n / b.r,
                delta: delta_n,
                radius: b.r,
                mass: b.m,
                e_star: coefficients.e_star,
                approach_speed: (b.v - wall.velocity).dot(n),
                wall_force: res.normal,
                pressing: (b.pair_force + b.m * self.gravity).dot(n),
                row: b.row,
                wall: wall_index,
            };
            depth.add(contact, self.warning);
        };
        let mut k = 0;
        while k < shear.len() {
            let wi = self.keys[first + k].0;
            let (wall, offset) = self.walls[wi as usize];
            match &wall.shape {
                WallShape::Mesh(mesh) => {
                    // All candidates of this mesh are contiguous: collect, dedup, apply.
                    hits.clear();
                    let mut end = k;
                    while end < shear.len() && self.keys[first + end].0 == wi {
                        let tri = self.keys[first + end].1;
                        let (q, feature) = triangle_hit(mesh, tri, offset, b.x);
                        if q.distance_squared(b.x) < b.r * b.r {
                            hits.push(TriangleHit { slot: end, triangle: tri, point: q, feature, counts: false });
                        }
                        end += 1;
                    }
                    dedup_mesh_hits(mesh, hits);
                    for h in hits.iter().filter(|h| h.counts) {
                        let face_n = mesh.face_normal(h.triangle);
                        if let Some((n, delta)) = sided_contact(h.point, b.x, b.r, outward_normal(mesh, h.feature), face_n) {
                            apply(n, delta, wall, wi, h.slot, shear, normal);
                        }
                    }
                    k = end;
                }
                shape => {
                    if let Some((n, delta)) = plane_or_rectangle_contact(shape, offset, b.x, b.r) {
                        apply(n, delta, wall, wi, k, shear, normal);
                    }
                    k += 1;
                }
            }
        }
        if self.rolling == Some(RollingModel::ConstantTorque) {
            torque += rolling_torque(rolling_load, b.r, b.w);
        }
        (force, torque)
    }
}

/// How deep a particle may go into a wall, as fractions of its radius.
#[derive(Clone, Copy, Debug)]
pub struct PenetrationLimits {
    /// Deeper is counted and reported in the summary.
    pub warning: f64,
    /// Deeper stops the run.
    pub stop: f64,
}

/// Particle–wall contacts; on only when the scene has walls and particles.
pub struct WallContactPlugin {
    walls: Vec<Wall>,
    config: ContactConfig,
    limits: PenetrationLimits,
    skin: f64,
    r_max: f64,
}

impl WallContactPlugin {
    /// On when there are walls and particles to touch them.
    pub fn resolve(walls: &[Wall], config: ContactConfig, limits: PenetrationLimits, skin: f64, particles: &ParticleSummary) -> Option<Self> {
        (!walls.is_empty() && particles.count > 0).then(|| WallContactPlugin { walls: walls.to_vec(), config, limits, skin, r_max: particles.r_max })
    }
}

/// The wall contacts with what identifies each wall (name, material, shape, velocity), by
/// index: a scene started from them keeps the histories on the walls it shares.
#[derive(serde::Serialize, serde::Deserialize)]
struct SavedContacts {
    walls: Vec<String>,
    contacts: WallContacts,
}

fn wall_identities(world: &mut World) -> Vec<String> {
    let mut walls: Vec<(WallIndex, String)> =
        world.query::<(&WallIndex, &Wall)>().iter(world).map(|(i, w)| (*i, format!("{} {} {:?} {:?}", w.name, w.material, w.shape, w.velocity))).collect();
    walls.sort_by_key(|w| w.0);
    walls.into_iter().map(|w| w.1).collect()
}

fn save_contacts(world: &mut World) -> SavedContacts {
    SavedContacts { walls: wall_identities(world), contacts: world.resource::<WallContacts>().clone() }
}

/// A continued run: the contacts as they were, with the new build's settings.
fn restore_contacts(world: &mut World, saved: SavedContacts) -> Result<(), String> {
    let mut contacts = saved.contacts;
    let new = world.resource::<WallContacts>();
    if new.skin != contacts.skin {
        contacts.reference.clear(); // built for another skin: rebuilt at the next step
    }
    contacts.skin = new.skin;
    contacts.wall_material.clone_from(&new.wall_material);
    world.insert_resource(contacts);
    Ok(())
}

/// A scene started from the state: the candidates of the walls it shares (same name,
/// material, shape and velocity) keep their histories under the walls' new indices, the
/// others go; the list is rebuilt at the first step (the histories follow their keys).
fn start_contacts(world: &mut World, saved: SavedContacts) -> Result<(), String> {
    let now = wall_identities(world);
    let index: Vec<Option<u16>> = saved.walls.iter().map(|w| now.iter().position(|n| n == w).map(|k| k as u16)).collect();
    // A shared wall is the same body: where it moved to comes with its contacts.
    if let Some(StartOffsets(offsets)) = world.remove_resource::<StartOffsets>() {
        let mut q = world.query::<(&WallIndex, &mut WallOffset)>();
        for (i, mut o) in q.iter_mut(world) {
            if let Some(old) = index.iter().position(|n| *n == Some(i.0)) {
                o.0 = offsets.get(old).copied().unwrap_or_default();
            }
        }
    }
    let old = saved.contacts;
    let mut fresh = std::mem::take(&mut *world.resource_mut::<WallContacts>());
    let particles = old.start.len().saturating_sub(1);
    let (mut keys, mut shear, mut rolling, mut start) = (Vec::new(), Vec::new(), Vec::new(), vec![0u32]);
    for p in 0..particles {
        let mut group: Vec<((u16, u32), usize)> =
            (old.start[p] as usize..old.start[p + 1] as usize).filter_map(|k| index[old.keys[k].0 as usize].map(|w| ((w, old.keys[k].1), k))).collect();
        group.sort_by_key(|g| g.0);
        for (key, k) in group {
            keys.push(key);
            shear.push(old.shear[k]);
            if fresh.keeps_rolling && old.keeps_rolling {
                rolling.push(old.rolling[k]);
            }
        }
        start.push(keys.len() as u32);
    }
    if fresh.keeps_rolling && !old.keeps_rolling {
        rolling = vec![ContactMoments::default(); keys.len()];
    }
    // Not touching until the first step computes them (what the t = 0 sample reads).
    (fresh.normal, fresh.force, fresh.geometry) = (vec![0.0; keys.len()], vec![DVec3::ZERO; keys.len()], vec![(DVec3::ZERO, 0.0); keys.len()]);
    (fresh.keys, fresh.shear, fresh.rolling, fresh.start) = (keys, shear, rolling, start);
    world.insert_resource(fresh);
    Ok(())
}

/// A checkpoint's wall displacements (by its wall index), for [`start_contacts`] to give
/// the walls this scene shares with it.
#[derive(Resource)]
struct StartOffsets(Vec<DVec3>);

fn start_offsets(world: &mut World, offsets: Vec<DVec3>) -> Result<(), String> {
    world.insert_resource(StartOffsets(offsets));
    Ok(())
}

/// The walls' displacements, by wall index.
fn save_offsets(world: &mut World) -> Vec<DVec3> {
    let mut walls: Vec<(WallIndex, DVec3)> = world.query::<(&WallIndex, &WallOffset)>().iter(world).map(|(i, o)| (*i, o.0)).collect();
    walls.sort_by_key(|w| w.0);
    walls.into_iter().map(|w| w.1).collect()
}

fn restore_offsets(world: &mut World, offsets: Vec<DVec3>) -> Result<(), String> {
    let mut q = world.query::<(&WallIndex, &mut WallOffset)>();
    for (i, mut o) in q.iter_mut(world) {
        o.0 = *offsets.get(i.0 as usize).ok_or("the checkpoint has fewer walls than the scene")?;
    }
    Ok(())
}

impl Plugin for WallContactPlugin {
    fn run_state(&self, state: &mut RunState) {
        // Before the contacts: a start from a checkpoint moves the shared walls with them.
        state.custom_initial("wall.offsets", save_offsets, restore_offsets, start_offsets);
        state.custom_initial("wall.contacts", save_contacts, restore_contacts, start_contacts);
        state.part::<WallPenetration, _>("wall.penetration", |p| (p.beyond_warning, p.deepest.clone()), |p, (n, deepest)| {
            (p.beyond_warning, p.deepest) = (n, deepest);
            Ok(())
        });
        state.resource::<WallEnergy>("wall.energy");
    }
    fn name(&self) -> &'static str {
        "wall_contact"
    }
    fn reason(&self) -> String {
        let moving = self.walls.iter().filter(|w| w.velocity != DVec3::ZERO).count();
        let removed = self.walls.iter().filter(|w| w.remove_at.is_some()).count();
        let removed = if removed > 0 { format!(", {removed} removed during the run") } else { String::new() };
        format!("{} walls ({} moving{removed})", self.walls.len(), moving)
    }
    fn energy_input(&self) -> bool {
        self.walls.iter().any(|w| w.velocity != DVec3::ZERO)
    }
    fn build(&self, ctx: &BuildCtx, world: &mut World, schedule: &mut Schedule) -> Result<(), String> {
        for (i, wall) in self.walls.iter().enumerate() {
            world.spawn((WallIndex(i as u16), wall.clone(), WallOffset::default()));
        }
        world.insert_resource(self.config);
        world.insert_resource(WallPenetration {
            warning: self.limits.warning,
            stop: self.limits.stop,
            beyond_warning: 0,
            deepest: None,
            stopped: None,
            wall_names: self.walls.iter().map(|w| w.name.clone()).collect(),
            largest_radius: self.r_max,
        });
        world.insert_resource(WallContacts {
            skin: self.skin,
            wall_material: self.walls.iter().map(|w| w.material).collect(),
            keeps_rolling: self.config.rolling == Some(RollingModel::ElasticPlastic),
            ..Default::default()
        });
        schedule.add_systems(compute_wall_contacts.in_set(ContactSystems::Walls));
        if self.energy_input() {
            schedule.add_systems(move_walls.in_set(Stage::IntegrateFirst));
        }
        let mut terms = world.resource_mut::<EnergyTerms>();
        terms.register("contact_elastic", Account::Held, wall_elastic_energy);
        if ctx.ledger {
            ContactLosses::register::<WallEnergy>(&mut terms, self.config.rolling.is_some());
            if self.energy_input() {
                terms.register("input", Account::Input, |w| w.resource::<WallEnergy>().input);
            }
            if self.walls.iter().any(|w| w.remove_at.is_some()) {
                terms.register("wall_removed", Account::Lost, |w| w.resource::<WallContacts>().released);
            }
            world.init_resource::<WallEnergy>();
            schedule.add_systems(accrue_wall_energy.run_if(stepping).in_set(DiagnosticsSystems::Terms));
        }
        Ok(())
    }
}

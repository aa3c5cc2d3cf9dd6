//! The energy ledger of a whole scene: what it holds (kinetic, gravitational potential,
//! elastic in contacts and bonds), what it has lost (contact dashpots, friction, rolling
//! friction, global damping, broken bonds), the work put in (constant loads, driven
//! particles, moving walls) and what particles spawned after the start brought in (their
//! kinetic and potential energy as they enter). The closure error is
//! E_kin + E_pot + E_elastic + losses − input − entered − (the same at the first sample).
//!
//! The losses are integrated every step by [`accumulate_energy_ledger`] from the contacts
//! as the force stages left them, the entering energy by [`count_entered_energy`]; the
//! stored energies are evaluated at each sample.

use super::{Column, Diagnostic};
use crate::bond::{elastic_energy, Bond, BondState, BondTypes, BrokenBonds};
use crate::broad_phase::NeighborList;
use crate::world::components::*;
use crate::contact::hertz_mindlin::{hertz_normal_energy, tangential_energy};
use crate::contact::{contact_dissipation, pair_point, ContactPoint, PairBody, PairContacts, ContactConfig};
use crate::external::{Damping, ExternalLoads};
use crate::world::energy::{EnergyTerm, EnergyTerms};
use crate::world::material::InteractionTable;
use crate::world::time::StepParams;
use crate::wall::{Wall, WallContacts, WallIndex};
use bevy_ecs::prelude::*;
use glam::DVec3;

/// Energy lost or put in since the start, J.
#[derive(Resource, Clone, Copy, Debug, Default, PartialEq)]
pub struct LedgerTotals {
    /// By contact dashpots.
    pub damping: f64,
    /// By sliding friction.
    pub friction: f64,
    /// By rolling friction.
    pub rolling: f64,
    /// By global viscous damping.
    pub global_damping: f64,
    /// Work of constant loads, driven particles and moving walls.
    pub input: f64,
    /// Kinetic and potential energy of the particles spawned after the start, as they entered.
    pub entered: f64,
    /// Particles accounted for (ids below this), once the ledger has started.
    counted: Option<u32>,
}

/// Adds the energy of the particles spawned since the last call to [`LedgerTotals::entered`]
/// (every step, after it, and in the sampling pass). The particles there at the first call
/// are the ledger's reference, not an entry. Measured at the end of the entering step: in
/// free flight velocity Verlet keeps kinetic plus potential energy exactly.
pub fn count_entered_energy(world: &mut World) {
    let g = world.resource::<StepParams>().gravity;
    let counted = world.resource::<LedgerTotals>().counted;
    let mut q = world.query_filtered::<(&ParticleId, &Position, &Velocity, &AngularVelocity, &Mass, &MomentOfInertia, &Motion), With<Particle>>();
    let (mut entered, mut count) = (0.0, 0u32);
    for (id, x, v, w, m, inertia, motion) in q.iter(world) {
        count += 1;
        if counted.is_some_and(|seen| id.0 >= seen) && *motion == Motion::Free {
            entered += super::energy::mechanical_energy(m.0, inertia.0, x.0, v.0, w.0, g);
        }
    }
    let mut totals = world.resource_mut::<LedgerTotals>();
    totals.entered += entered;
    totals.counted = Some(count);
}

/// Per-particle state the ledger reads, by id.
struct Bodies {
    x: Vec<DVec3>,
    v: Vec<DVec3>,
    w: Vec<DVec3>,
    /// Velocities at mid-step, as the force stages saw them.
    v_half: Vec<DVec3>,
    w_half: Vec<DVec3>,
    r: Vec<f64>,
    m: Vec<f64>,
    material: Vec<u16>,
    motion: Vec<Motion>,
    force: Vec<DVec3>,
    torque: Vec<DVec3>,
}

fn bodies(world: &mut World) -> Bodies {
    let (dt, g) = {
        let s = world.resource::<StepParams>();
        (s.dt, s.gravity)
    };
    type Row<'a> = (&'a ParticleId, &'a Position, &'a Velocity, &'a AngularVelocity, &'a Radius, &'a Mass, &'a MomentOfInertia, &'a MaterialIndex, &'a Motion, &'a Force, &'a Torque);
    let mut q = world.query_filtered::<Row, With<Particle>>();
    let n = q.iter(world).len();
    let mut b = Bodies {
        x: vec![DVec3::ZERO; n],
        v: vec![DVec3::ZERO; n],
        w: vec![DVec3::ZERO; n],
        v_half: vec![DVec3::ZERO; n],
        w_half: vec![DVec3::ZERO; n],
        r: vec![0.0; n],
        m: vec![0.0; n],
        material: vec![0; n],
        motion: vec![Motion::Free; n],
        force: vec![DVec3::ZERO; n],
        torque: vec![DVec3::ZERO; n],
    };
    for (id, x, v, w, r, m, inertia, mat, motion, f, t) in q.iter(world) {
        let k = id.0 as usize;
        (b.x[k], b.v[k], b.w[k], b.r[k], b.m[k], b.material[k], b.motion[k], b.force[k], b.torque[k]) = (x.0, v.0, w.0, r.0, m.0, mat.0, *motion, f.0, t.0);
        // Undo the final half-kick: the velocities the contact laws were evaluated with.
        (b.v_half[k], b.w_half[k]) = match motion {
            Motion::Free => (v.0 - (f.0 / m.0 + g) * (0.5 * dt), w.0 - t.0 / inertia.0 * (0.5 * dt)),
            _ => (v.0, w.0),
        };
    }
    b
}

impl Bodies {
    fn pair_body(&self, k: usize, half: bool) -> PairBody {
        let (v, w) = if half { (self.v_half[k], self.w_half[k]) } else { (self.v[k], self.w[k]) };
        PairBody { x: self.x[k], v, w, r: self.r[k], inv_m: self.motion[k].inverse_mass(self.m[k]) }
    }
}

/// What the ledger needs of one touching contact.
struct Touch<'a> {
    c: &'a crate::world::material::PairCoefficients,
    /// The contact as the force law saw it (mid-step velocities).
    point: ContactPoint,
    /// Relative velocity at the end of the step.
    v_rel_now: DVec3,
    force: DVec3,
    normal: f64,
    shear: DVec3,
    /// The particle(s) touching (`usize::MAX` for a wall).
    bodies: [usize; 2],
}

/// Visits every touching contact.
fn for_each_contact(world: &World, b: &Bodies, wall_velocity: &[DVec3], mut visit: impl FnMut(Touch)) {
    let table = world.resource::<InteractionTable>();
    if let (Some(list), Some(contacts)) = (world.get_resource::<NeighborList>(), world.get_resource::<PairContacts>()) {
        for (k, &[i, j]) in list.pairs.iter().enumerate() {
            if contacts.normal[k] == 0.0 {
                continue;
            }
            let (i, j) = (i as usize, j as usize);
            let dist = b.x[i].distance(b.x[j]);
            let (point, ..) = pair_point(&b.pair_body(i, true), &b.pair_body(j, true), dist);
            let v_rel_now = pair_point(&b.pair_body(i, false), &b.pair_body(j, false), dist).0.v_rel;
            let (force, normal, shear) = (contacts.output[k].force, contacts.normal[k], contacts.shear[k]);
            visit(Touch { c: table.get(b.material[i], b.material[j]), point, v_rel_now, force, normal, shear, bodies: [i, j] });
        }
    }
    if let Some(walls) = world.get_resource::<WallContacts>() {
        for p in 0..walls.start.len().saturating_sub(1) {
            for k in walls.start[p] as usize..walls.start[p + 1] as usize {
                if walls.normal[k] == 0.0 {
                    continue;
                }
                let (n, delta_n) = walls.geometry[k];
                let wall_material = walls.wall_material[walls.keys[k].0 as usize];
                let arm = b.r[p] - 0.5 * delta_n;
                let wall_v = wall_velocity[walls.keys[k].0 as usize];
                let v_rel = wall_v - b.v_half[p] - (arm * b.w_half[p]).cross(n);
                let v_rel_now = wall_v - b.v[p] - (arm * b.w[p]).cross(n);
                let point = ContactPoint { n, delta_n, r_star: b.r[p], m_star: b.m[p], v_rel };
                let (force, normal, shear) = (walls.force[k], walls.normal[k], walls.shear[k]);
                visit(Touch { c: table.get(b.material[p], wall_material), point, v_rel_now, force, normal, shear, bodies: [p, usize::MAX] });
            }
        }
    }
}

/// Velocity of every wall, by index.
fn wall_velocities(world: &mut World) -> Vec<DVec3> {
    let mut q = world.query::<(&WallIndex, &Wall)>();
    let mut v = vec![DVec3::ZERO; q.iter(world).len()];
    for (i, w) in q.iter(world) {
        v[i.0 as usize] = w.velocity;
    }
    v
}

/// Integrates the losses and the input work of this step (every step, when the scenario
/// asks for the ledger).
pub fn accumulate_energy_ledger(world: &mut World) {
    let b = bodies(world);
    let dt = world.resource::<StepParams>().dt;
    let rolling = world.get_resource::<ContactConfig>().is_some_and(|c| c.rolling);
    let walls = wall_velocities(world);
    let mut step = LedgerTotals::default();
    for_each_contact(world, &b, &walls, |t| {
        let (damping, friction) = contact_dissipation(t.c, &t.point, t.v_rel_now, t.force, t.normal);
        step.damping += damping;
        step.friction += friction;
        if rolling {
            // τ = −μ_r F_n R ω̂ (mid-step spin), doing work at the end-of-step spin.
            for p in t.bodies.into_iter().filter(|&p| p != usize::MAX && b.w_half[p] != DVec3::ZERO) {
                step.rolling += t.c.rolling_friction * t.normal.max(0.0) * b.r[p] * b.w_half[p].normalize().dot(b.w[p]);
            }
        }
    });
    // Moving walls: their drive does the work the contacts do on the particles.
    if walls.iter().any(|v| *v != DVec3::ZERO)
        && let Some(contacts) = world.get_resource::<WallContacts>()
    {
        for k in (0..contacts.keys.len()).filter(|&k| contacts.normal[k] != 0.0) {
            step.input += contacts.force[k].dot(walls[contacts.keys[k].0 as usize]);
        }
    }
    for p in 0..b.x.len() {
        match b.motion[p] {
            // A driven particle's drive cancels the force and torque on it: it does −F · v − T · ω.
            Motion::Driven => step.input -= b.force[p].dot(b.v[p]) + b.torque[p].dot(b.w[p]),
            Motion::Free => {
                // Damping acted with the mid-step velocity, and works at the end-of-step one.
                if let Some(c) = world.get_resource::<Damping>() {
                    step.global_damping += c.0 * b.m[p] * b.v_half[p].dot(b.v[p]);
                }
            }
            Motion::Fixed => {}
        }
    }
    if let Some(loads) = world.get_resource::<ExternalLoads>() {
        // Loads of batches not spawned yet have no particle yet.
        step.input += loads.0.iter().filter_map(|&(row, f)| b.v.get(row as usize).map(|v| f.dot(*v))).sum::<f64>();
    }
    let mut totals = world.get_resource_or_init::<LedgerTotals>();
    totals.damping += step.damping * dt;
    totals.friction += step.friction * dt;
    totals.rolling += step.rolling * dt;
    totals.global_damping += step.global_damping * dt;
    totals.input += step.input * dt;
}

/// The energy the scene holds, J.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct HeldEnergy {
    /// Kinetic energy of the free particles (translation and rotation).
    pub kinetic: f64,
    /// Their gravitational potential energy −m g·x.
    pub potential: f64,
    /// Elastic energy in the particle and wall contacts.
    pub contact: f64,
    /// Elastic energy in the bonds.
    pub bond: f64,
}

impl HeldEnergy {
    /// Their sum.
    pub fn total(&self) -> f64 {
        self.kinetic + self.potential + self.contact + self.bond
    }
}

/// What the scene holds now: kinetic, potential and elastic energy.
pub fn held_energy(world: &mut World) -> HeldEnergy {
    let b = bodies(world);
    let g = world.resource::<StepParams>().gravity;
    let mut q = world.query_filtered::<(&ParticleId, &MomentOfInertia), With<Particle>>();
    let mut kinetic = 0.0;
    let mut potential = 0.0;
    for (id, inertia) in q.iter(world) {
        let p = id.0 as usize;
        if b.motion[p] == Motion::Free {
            kinetic += 0.5 * b.m[p] * b.v[p].length_squared() + 0.5 * inertia.0 * b.w[p].length_squared();
            potential -= b.m[p] * g.dot(b.x[p]);
        }
    }
    let walls = wall_velocities(world);
    let mut contact = 0.0;
    for_each_contact(world, &b, &walls, |t| {
        let p = &t.point;
        contact += hertz_normal_energy(t.c.e_star, p.r_star, p.delta_n) + tangential_energy(t.c.g_star, p.r_star, p.delta_n, t.shear);
    });
    let bond = match world.get_resource::<BondTypes>().cloned() {
        Some(types) => {
            let mut q = world.query::<(&Bond, &BondState)>();
            q.iter(world).map(|(bd, s)| elastic_energy(&types.params[bd.kind as usize], &bd.section, &s.loads)).sum()
        }
        None => 0.0,
    };
    HeldEnergy { kinetic, potential, contact, bond }
}

/// The ledger's series.
#[derive(Default)]
pub struct EnergyLedger {
    start: Option<f64>,
    scale: f64,
    /// Names of the terms other plugins registered (their columns come before the closure).
    terms: Vec<String>,
}

impl EnergyLedger {
    /// The ledger with the terms the plugins registered.
    pub fn new(terms: &[EnergyTerm]) -> Self {
        EnergyLedger { terms: terms.iter().map(|t| t.name.clone()).collect(), ..Default::default() }
    }
}

impl Diagnostic for EnergyLedger {
    fn columns(&self) -> Vec<Column> {
        let built_in = ["kinetic", "potential", "contact_elastic", "bond_elastic", "damping", "friction", "rolling", "global_damping", "broken_bonds", "input", "entered"];
        let mut c: Vec<Column> = built_in.iter().map(|n| n.to_string()).chain(self.terms.iter().cloned()).chain(["closure_error".to_owned()])
            .map(|n| Column::new(format!("energy_{n}"), "J"))
            .collect();
        c.push(Column::new("energy_closure_relative", ""));
        c
    }

    fn sample(&mut self, world: &mut World) -> Vec<f64> {
        let HeldEnergy { kinetic, potential, contact, bond } = held_energy(world);
        let broken = world.get_resource::<BrokenBonds>().map_or(0.0, |l| l.0.iter().map(|b| b.energy).sum());
        let t = world.get_resource::<LedgerTotals>().copied().unwrap_or_default();
        let terms = world.get_resource::<EnergyTerms>().cloned().unwrap_or_default();
        let held = kinetic + potential + contact + bond;
        let lost = t.damping + t.friction + t.rolling + t.global_damping + broken;
        let total = held + lost - t.input - t.entered + terms.balance();
        let start = *self.start.get_or_insert(total);
        // The scale of the closure: the largest energy that has been in play so far.
        let registered: f64 = terms.0.iter().map(|t| t.value.abs()).sum();
        self.scale = self.scale.max(kinetic + contact + bond + lost + t.input.abs() + registered);
        let error = total - start;
        let mut row = vec![kinetic, potential, contact, bond, t.damping, t.friction, t.rolling, t.global_damping, broken, t.input, t.entered];
        row.extend(self.terms.iter().map(|name| terms.0.iter().find(|t| &t.name == name).map_or(0.0, |t| t.value)));
        row.extend([error, error / self.scale.max(f64::MIN_POSITIVE)]);
        row
    }
}

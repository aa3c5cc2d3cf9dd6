//! Bond parameters from a cable's macroscopic properties, checked by the tension test.
//!
//! A cable of diameter d, Young's modulus E and break force F_b, modelled by touching
//! spheres of radius r bonded with R_B = r (the study's choice), has per bond (length
//! L_b = 2r): S_n A_B L_b = E A (same axial stiffness per length), S_t = S_n G / E, and
//! σ_c = F_b / A_B (the bond breaks when the cable force reaches F_b); τ_c = σ_c unless
//! given, so tension governs.

use crate::bond::BrokenBonds;
use crate::world::components::{GroupIndex, ParticleId};
use crate::{Scene, Simulation};
use std::f64::consts::PI;
use std::path::Path;

/// What the cable must do.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CableTargets {
    /// Cable diameter, m.
    pub diameter: f64,
    /// Young's modulus of the cable, Pa.
    pub youngs_modulus: f64,
    /// Break force, N.
    pub break_force: f64,
    /// Poisson ratio (gives G = E / (2 (1 + ν))).
    pub poisson: f64,
    /// Sphere radius of the model, m.
    pub sphere_radius: f64,
    /// Shear strength over tensile strength of the bond.
    pub shear_ratio: f64,
}

/// Derived parallel-bond parameters.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CalibratedBond {
    /// S_n, N/m³.
    pub s_n: f64,
    /// S_t, N/m³.
    pub s_t: f64,
    /// σ_c, Pa.
    pub sigma_c: f64,
    /// τ_c, Pa.
    pub tau_c: f64,
    /// R_B, m.
    pub bond_radius: f64,
}

impl CalibratedBond {
    /// The bond type as a `bond_types` entry of a scenario, named `name`.
    pub fn bond_type_entry(&self, name: &str) -> String {
        format!(
            "(name: \"{name}\", s_n: {:.6e}, s_t: {:.6e}, sigma_c: {:.6e}, tau_c: {:.6e}, radius: Absolute({}))",
            self.s_n, self.s_t, self.sigma_c, self.tau_c, self.bond_radius
        )
    }
}

/// The parameters (module formulas).
pub fn calibrate(t: &CableTargets) -> CalibratedBond {
    let r = t.sphere_radius;
    let a_cable = PI * t.diameter * t.diameter / 4.0;
    let a_bond = PI * r * r;
    let s_n = t.youngs_modulus * a_cable / (a_bond * 2.0 * r);
    let sigma_c = t.break_force / a_bond;
    CalibratedBond { s_n, s_t: s_n / (2.0 * (1.0 + t.poisson)), sigma_c, tau_c: t.shear_ratio * sigma_c, bond_radius: r }
}

/// The tension test as a scenario: a 1 m cable between two clamps bonded 5× stiffer,
/// pulled apart at 1 m/s (the study's Fig. 4), with the given cable bond.
pub fn tension_test_scenario(t: &CableTargets, b: &CalibratedBond, name: &str) -> String {
    let r = t.sphere_radius;
    let k = b.s_n * PI * r * r;
    let m = 5500.0 * 4.0 / 3.0 * PI * r.powi(3);
    let dt = 0.05 / (5.0 * k / m).sqrt();
    let duration = 2.0 * t.break_force / (k / (0.5 / r)) + 0.05; // twice the elongation at break, at 1 m/s
    format!(
        "// {name}: the cable tension test with bonds from `flexdem calibrate`
// (d = {d} m, E = {e:e} Pa, F_b = {f:e} N, ν = {nu}, sphere radius {r} m).
Scenario(
    name: \"{name}\",
    solver: (dt: Fixed({dt:.3e}), duration: {duration:.3}),
    materials: [
        (name: \"cable\", density: 5500, shear_modulus: 3e10, poisson: 0.15),
        (name: \"fixed\", density: 5000, shear_modulus: 3e10, poisson: 0.15),
    ],
    interactions: [
        (between: (\"cable\", \"cable\"), friction: 0.5, rolling_friction: 0.1, restitution: 0.1),
        (between: (\"cable\", \"fixed\"), friction: 0.6, rolling_friction: 0.2, restitution: 0.2),
    ],
    bond_types: [
        {cable_bond},
        (name: \"clamp\", s_n: {sn5:.6e}, s_t: {st5:.6e}, radius: Absolute({rb})),
    ],
    auto_bonds: [(between: (\"fixed\", \"cable\"), contact_radius: {rc}, bond: \"clamp\")],
    generators: [
        (name: \"left\", material: \"fixed\", motion: Driven, velocity: (-0.5, 0, 0), layout: List([(position: (0, 0, 0), radius: {r})])),
        (name: \"cable\", material: \"cable\", layout: Cable(points: [({s}, 0, 0), ({e_end}, 0, 0)], radius: {r}, bond: \"cable\")),
        (name: \"right\", material: \"fixed\", motion: Driven, velocity: (0.5, 0, 0), layout: List([(position: (1.0, 0, 0), radius: {r})])),
    ],
    outputs: [Csv(file: \"tension.csv\", interval: 1e-3, span: (\"left\", \"right\"))],
)
",
        d = t.diameter,
        e = t.youngs_modulus,
        f = t.break_force,
        nu = t.poisson,
        cable_bond = b.bond_type_entry("cable"),
        sn5 = 5.0 * b.s_n,
        st5 = 5.0 * b.s_t,
        rb = b.bond_radius,
        rc = 1.45 * r,
        s = 2.0 * r,
        e_end = 1.0 - 2.0 * r,
    )
}

/// Outcome of a tension test.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TensionResult {
    /// Largest cable force before the first break, N.
    pub force_at_break: f64,
    /// Clamp separation minus 1 m at the break, m.
    pub elongation: f64,
    /// Strain of the cable between its end spheres at the break.
    pub strain: f64,
    /// Simulated time of the break, s (None: it did not break).
    pub time: Option<f64>,
}

/// Runs a tension-test scenario until the first bond breaks.
pub fn run_tension_test(text: &str) -> Result<TensionResult, String> {
    let file = "tension-test";
    let mut scenario = crate::scenario::parse_str(file, text).map_err(|e| e.to_string())?;
    scenario.outputs.clear();
    let source = crate::scenario::Source { file: file.to_owned(), text: text.to_owned() };
    let scene = Scene::resolve(&scenario, &source, Path::new(".")).map_err(|e| e.to_string())?;
    let cable = scene.index.group("cable").ok_or("no group named cable")?;
    let mut sim = Simulation::new(&scene)?;
    let cable_ends = {
        let mut q = sim.world.query::<(&ParticleId, &GroupIndex)>();
        let mut ids: Vec<u32> = q.iter(&sim.world).filter(|(_, g)| g.0 == cable).map(|(id, _)| id.0).collect();
        ids.sort_unstable();
        (*ids.first().ok_or("empty cable")?, *ids.last().ok_or("empty cable")?)
    };
    let p0 = sim.particles();
    let rest = p0[cable_ends.0 as usize].position.distance(p0[cable_ends.1 as usize].position);
    let span0 = p0[0].position.distance(p0[p0.len() - 1].position);
    let mut result = TensionResult { force_at_break: 0.0, elongation: 0.0, strain: 0.0, time: None };
    for _ in 0..sim.total_steps {
        let before = crate::diagnostics::bond_sample(&mut sim.world).map_or(0.0, |s| s.2);
        let p = sim.particles();
        sim.step().map_err(|e| e.to_string())?;
        if !sim.world.resource::<BrokenBonds>().0.is_empty() {
            result.force_at_break = before.max(crate::diagnostics::bond_sample(&mut sim.world).map_or(0.0, |s| s.2));
            result.elongation = p[0].position.distance(p[p.len() - 1].position) - span0;
            result.strain = p[cable_ends.0 as usize].position.distance(p[cable_ends.1 as usize].position) / rest - 1.0;
            result.time = Some(sim.clock().time);
            return Ok(result);
        }
    }
    Ok(result)
}

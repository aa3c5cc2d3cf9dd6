//! Materials and the pairwise interaction table, resolved once into per-pair coefficients.

use super::checked::{positive, positive_opt};
use super::error::ScenarioError;
use super::locate::{At, Source};
use bevy_ecs::prelude::*;
use serde::Deserialize;

/// Elastic and mass properties of one material (docs/physics.md §1).
#[derive(Clone, Debug, PartialEq)]
pub struct Material {
    /// Name used by the scenario.
    pub name: String,
    /// Density, kg/m³.
    pub density: f64,
    /// Young's modulus E, Pa.
    pub youngs_modulus: f64,
    /// Shear modulus G = E / (2 (1 + ν)), Pa.
    pub shear_modulus: f64,
    /// Poisson ratio ν.
    pub poisson: f64,
}

impl Material {
    /// Builds a material from E or G (exactly one given) and ν.
    pub fn new(name: &str, density: f64, youngs: Option<f64>, shear: Option<f64>, poisson: f64) -> Self {
        let (e, g) = match (youngs, shear) {
            (Some(e), _) => (e, e / (2.0 * (1.0 + poisson))),
            (None, Some(g)) => (2.0 * g * (1.0 + poisson), g),
            (None, None) => panic!("material {name}: E or G is required (validated by the scenario loader)"),
        };
        Self { name: name.to_owned(), density, youngs_modulus: e, shear_modulus: g, poisson }
    }
}

/// Friction and restitution between two materials, as given by the scenario.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct InteractionProps {
    /// Static (Coulomb) friction coefficient μ_s.
    pub friction: f64,
    /// Rolling friction coefficient μ_r (EDEM constant directional torque).
    pub rolling_friction: f64,
    /// Coefficient of restitution e.
    pub restitution: f64,
}

/// Precomputed Hertz-Mindlin coefficients of one material pair (docs/physics.md §1).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PairCoefficients {
    /// Effective Young's modulus E*, Pa.
    pub e_star: f64,
    /// Effective shear modulus G*, Pa.
    pub g_star: f64,
    /// −2 √(5/6) β, so that the damping coefficient is `damping_factor * √(S m*)` (≥ 0).
    pub damping_factor: f64,
    /// Static friction μ_s.
    pub friction: f64,
    /// Rolling friction μ_r.
    pub rolling_friction: f64,
}

impl PairCoefficients {
    /// Combines two materials and their interaction.
    pub fn new(a: &Material, b: &Material, props: InteractionProps) -> Self {
        let e_star = 1.0 / ((1.0 - a.poisson.powi(2)) / a.youngs_modulus + (1.0 - b.poisson.powi(2)) / b.youngs_modulus);
        let g_star = 1.0 / ((2.0 - a.poisson) / a.shear_modulus + (2.0 - b.poisson) / b.shear_modulus);
        Self {
            e_star,
            g_star,
            damping_factor: -2.0 * (5.0f64 / 6.0).sqrt() * damping_ratio(props.restitution),
            friction: props.friction,
            rolling_friction: props.rolling_friction,
        }
    }
}

/// β = ln e / √(ln² e + π²) (negative for e < 1, zero for e = 1, −1 for e → 0).
pub fn damping_ratio(restitution: f64) -> f64 {
    if restitution <= 0.0 {
        return -1.0;
    }
    let ln_e = restitution.ln();
    ln_e / (ln_e * ln_e + std::f64::consts::PI.powi(2)).sqrt()
}

/// All materials of the scene (particles and walls), indexed by [`crate::world::components::MaterialIndex`].
#[derive(Resource, Clone, Debug, Default)]
pub struct MaterialTable {
    /// Materials in scenario order.
    pub materials: Vec<Material>,
}

/// Dense n × n table of pair coefficients; symmetric.
#[derive(Resource, Clone, Debug, Default)]
pub struct InteractionTable {
    n: usize,
    pairs: Vec<PairCoefficients>,
}

impl MaterialTable {
    /// The index of the material `name`, or a located error saying which are defined;
    /// `what` names the user ("a generator", "a wall").
    pub fn index_of(&self, name: &str, what: &str, src: &Source, at: &[At]) -> Result<u16, ScenarioError> {
        self.materials.iter().position(|m| m.name == name).map(|i| i as u16).ok_or_else(|| {
            src.error_in(at, format!("{what} uses the material \"{name}\", which is not defined")).with_hint(format!(
                "defined materials: {}",
                self.materials.iter().map(|m| format!("\"{}\"", m.name)).collect::<Vec<_>>().join(", ")
            ))
        })
    }
}

impl InteractionTable {
    /// Builds the table; `props(a, b)` gives the interaction of materials a and b.
    pub fn new(materials: &[Material], props: impl Fn(usize, usize) -> InteractionProps) -> Self {
        let n = materials.len();
        let mut pairs = Vec::with_capacity(n * n);
        for a in 0..n {
            for b in 0..n {
                pairs.push(PairCoefficients::new(&materials[a], &materials[b], props(a, b)));
            }
        }
        Self { n, pairs }
    }

    /// Coefficients of the pair (a, b).
    #[inline]
    pub fn get(&self, a: u16, b: u16) -> &PairCoefficients {
        &self.pairs[a as usize * self.n + b as usize]
    }

    /// True when some pair has a non-zero rolling friction.
    pub fn any_rolling_friction(&self) -> bool {
        self.pairs.iter().any(|p| p.rolling_friction != 0.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn damping_ratio_limits() {
        assert_eq!(damping_ratio(1.0), 0.0);
        assert_eq!(damping_ratio(0.0), -1.0);
        // e = 0.5: ln 0.5 = −0.6931, β = −0.6931 / √(0.4805 + 9.8696) = −0.21545
        assert!((damping_ratio(0.5) + 0.215_45).abs() < 1e-5);
    }

    #[test]
    fn effective_moduli_of_identical_materials() {
        let m = Material::new("glass", 2800.0, Some(4.8e10), None, 0.2);
        let c = PairCoefficients::new(&m, &m, InteractionProps { friction: 0.3, rolling_friction: 0.0, restitution: 1.0 });
        assert!((c.e_star - 4.8e10 / (2.0 * (1.0 - 0.04))).abs() < 1.0);
        assert!((c.g_star - m.shear_modulus / (2.0 * 1.8)).abs() < 1.0);
    }
}

/// A material. Give exactly one of `youngs_modulus` and `shear_modulus`.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MaterialSpec {
    /// Name referred to by generators, walls and interactions.
    pub name: String,
    /// Density, kg/m³.
    #[serde(deserialize_with = "positive")]
    pub density: f64,
    /// Young's modulus E, Pa.
    #[serde(default, deserialize_with = "positive_opt")]
    pub youngs_modulus: Option<f64>,
    /// Shear modulus G, Pa.
    #[serde(default, deserialize_with = "positive_opt")]
    pub shear_modulus: Option<f64>,
    /// Poisson ratio ν, −1 < ν < 0.5.
    pub poisson: f64,
}

/// Resolves the `materials` section (names unique, exactly one of E and G, −1 < ν < 0.5).
pub fn resolve_materials(specs: &[MaterialSpec], src: &Source) -> Result<MaterialTable, ScenarioError> {
    let mut materials = Vec::new();
    for (i, m) in specs.iter().enumerate() {
        let at = |field: &'static str| [At::Field("materials"), At::Item(i), At::Field(field)];
        if specs[..i].iter().any(|o| o.name == m.name) {
            return Err(src.error_in(&at("name"), format!("the material \"{}\" is defined twice", m.name)));
        }
        if m.youngs_modulus.is_some() == m.shear_modulus.is_some() {
            return Err(src
                .error_in(&at("name"), format!("the material \"{}\" needs exactly one of youngs_modulus and shear_modulus", m.name))
                .with_hint("G = E / (2 (1 + ν)) is derived from the other"));
        }
        if !(m.poisson > -1.0 && m.poisson < 0.5) {
            return Err(src.error_in(&at("poisson"), format!("the Poisson ratio of \"{}\" is {}, expected −1 < ν < 0.5", m.name, m.poisson)));
        }
        materials.push(Material::new(&m.name, m.density, m.youngs_modulus, m.shear_modulus, m.poisson));
    }
    Ok(MaterialTable { materials })
}

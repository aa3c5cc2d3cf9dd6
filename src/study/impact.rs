//! The empirical normal impact force of a debris flow on a barrier (Xiao et al. 2019,
//! eqs 4–10, after Kwan and Hübl & Holzinger): F = F_p + F_d + F_g with
//! - F_p = ½ k ρ g h² cos θ W (static pressure of the flowing layer, eq 5),
//! - F_d = ½ ρ v² C_D A cos θ, C_D = a Fr^−n, Fr = v/√(g h) (dynamic pressure, eqs 8–9),
//! - F_g = G sin(θ − δ₁) cos δ₂ / cos(δ₁ + δ₂) (weight of the dead zone, eq 10).
//!
//! The study uses a = 9, n = 1.2 (for 0.8 < Fr < 6) and k = 1. Hübl & Holzinger's
//! p = 5 ρ v^0.8 (g h)^0.6 = 5 ρ v² Fr^−1.2 is, with the ½ of F_d, a = 10, n = 1.2.
//! Every coefficient is a field.

/// The earth-pressure coefficient k of F_p.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum EarthPressure {
    /// A given k (the study and Kwan: 1).
    Coefficient(f64),
    /// Coulomb–Rankine active coefficient k_ac (eq 6).
    Active(RankineAngles),
    /// Coulomb–Rankine passive coefficient k_pc (eq 7).
    Passive(RankineAngles),
}

/// Angles of eqs 6–7, degrees.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RankineAngles {
    /// φ: internal friction angle of the debris.
    pub phi: f64,
    /// α: angle between the vertical and the wall.
    pub alpha: f64,
    /// δ: wall–debris friction angle.
    pub delta: f64,
    /// β: angle of the deposit surface to the horizontal.
    pub beta: f64,
}

impl EarthPressure {
    /// The value of k.
    pub fn value(&self) -> f64 {
        let rad = f64::to_radians;
        match *self {
            EarthPressure::Coefficient(k) => k,
            EarthPressure::Active(r) | EarthPressure::Passive(r) => {
                let (phi, alpha, delta, beta) = (rad(r.phi), rad(r.alpha), rad(r.delta), rad(r.beta));
                if matches!(self, EarthPressure::Active(_)) {
                    let root = ((phi + delta).sin() * (phi - beta).sin() / ((alpha + delta).cos() * (alpha - beta).cos())).sqrt();
                    (phi - alpha).cos().powi(2) / (alpha.cos().powi(2) * (alpha + delta).cos() * (1.0 + root).powi(2))
                } else {
                    let root = ((phi + delta).sin() * (phi + beta).sin() / ((alpha - delta).cos() * (alpha - beta).cos())).sqrt();
                    (phi + alpha).cos().powi(2) / (alpha.cos().powi(2) * (alpha - delta).cos() * (1.0 - root).powi(2))
                }
            }
        }
    }
}

/// Inputs of the formula (SI units, angles in degrees).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ImpactInputs {
    /// Debris density ρ, kg/m³.
    pub density: f64,
    /// Flow velocity v, m/s.
    pub velocity: f64,
    /// Flow depth h, m.
    pub depth: f64,
    /// Barrier (deposit) width W, m.
    pub width: f64,
    /// Impact area A, m² (None: h W).
    pub area: Option<f64>,
    /// Slope θ, degrees.
    pub slope: f64,
    /// Earth-pressure coefficient.
    pub k: EarthPressure,
    /// C_D = a Fr^−n: a.
    pub a: f64,
    /// C_D = a Fr^−n: n.
    pub n: f64,
    /// Dead-zone weight G, N.
    pub dead_zone_weight: f64,
    /// δ₁: debris–base friction angle, degrees.
    pub delta1: f64,
    /// δ₂: debris–barrier friction angle, degrees.
    pub delta2: f64,
    /// Gravity g, m/s².
    pub g: f64,
}

/// The force and its parts, N.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ImpactForce {
    /// Froude number v/√(g h).
    pub froude: f64,
    /// Dynamic pressure coefficient C_D.
    pub c_d: f64,
    /// Static part F_p.
    pub f_p: f64,
    /// Dynamic part F_d.
    pub f_d: f64,
    /// Dead-zone part F_g.
    pub f_g: f64,
    /// F = F_p + F_d + F_g.
    pub total: f64,
}

/// Evaluates eqs 4–10.
pub fn empirical_impact_force(i: &ImpactInputs) -> ImpactForce {
    let cos_t = i.slope.to_radians().cos();
    let froude = i.velocity / (i.g * i.depth).sqrt();
    let c_d = i.a * froude.powf(-i.n);
    let area = i.area.unwrap_or(i.depth * i.width);
    let f_p = 0.5 * i.k.value() * i.density * i.g * i.depth * i.depth * cos_t * i.width;
    let f_d = 0.5 * i.density * i.velocity * i.velocity * c_d * area * cos_t;
    let (d1, d2) = (i.delta1.to_radians(), i.delta2.to_radians());
    let f_g = i.dead_zone_weight * (i.slope.to_radians() - d1).sin() * d2.cos() / (d1 + d2).cos();
    ImpactForce { froude, c_d, f_p, f_d, f_g, total: f_p + f_d + f_g }
}

/// The inputs of the formula read from a finished run at the time of its peak normal force.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RunInputs {
    /// Time of the peak normal force, s.
    pub time: f64,
    /// The run's peak normal force on the structure, N.
    pub peak_force: f64,
    /// Mean speed of the arriving flow, m/s (`<group>_approach_speed`).
    pub velocity: f64,
    /// Depth of the arriving flow, m (`<group>_approach_depth`).
    pub depth: f64,
    /// Loaded area of the structure, m² (`<structure>_loaded_area`, if the run has it).
    pub area: Option<f64>,
    /// Weight of the dead zone, N (`<group>_dead_zone_mass` × g).
    pub dead_zone_weight: f64,
}

/// The paper's deposit width W: "the mean length of the cables over the deposit", 13.5 m
/// (堆积宽度 l 取堆积区锚索的平均长度 13.5 m). The paper takes W from the barrier's geometry,
/// not from a run, and the impact area as h W.
pub const PAPER_WIDTH: f64 = 13.5;

/// Reads v, h, the dead-zone weight (and the loaded area, if there) from a run's series at the sample
/// of the peak `<structure>_normal_force_N`.
pub fn run_inputs(csv: &crate::diagnostics::SeriesCsv, structure: &str, group: &str, g: f64) -> Result<RunInputs, String> {
    let force = csv.column(&format!("{structure}_normal_force_N"))?;
    let columns = [
        csv.column(&format!("{group}_approach_speed_m_per_s"))?,
        csv.column(&format!("{group}_approach_depth_m"))?,
        csv.column(&format!("{group}_dead_zone_mass_kg"))?,
    ];
    let area = csv.column(&format!("{structure}_loaded_area_m2")).ok();
    let row = csv
        .rows
        .iter()
        .filter(|r| r[force].is_finite())
        .max_by(|a, b| a[force].total_cmp(&b[force]))
        .ok_or("the run has no samples")?;
    let [velocity, depth, mass] = columns.map(|c| row[c]);
    if !(velocity > 0.0 && depth > 0.0) {
        return Err(format!("no flow in the approach window at the peak (t = {} s): speed {velocity}, depth {depth}", row[0]));
    }
    Ok(RunInputs { time: row[0], peak_force: row[force], velocity, depth, area: area.map(|c| row[c]), dead_zone_weight: mass * g })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hand_computed_case() {
        // ρ 2000, v 4, h 1, W 10, θ 30°, k 1, a 9, n 1.2, G 1e5 N, δ₁ = δ₂ = 20°, g 10.
        let i = ImpactInputs {
            density: 2000.0, velocity: 4.0, depth: 1.0, width: 10.0, area: None, slope: 30.0,
            k: EarthPressure::Coefficient(1.0), a: 9.0, n: 1.2, dead_zone_weight: 1e5, delta1: 20.0, delta2: 20.0, g: 10.0,
        };
        let f = empirical_impact_force(&i);
        // Worked on a calculator: Fr = 4/√10 = 1.264911; C_D = 9 × 1.264911^−1.2 = 6.788448
        assert!((f.froude - 1.264_911).abs() < 1e-6);
        assert!((f.c_d - 6.788_448).abs() < 1e-5, "{}", f.c_d);
        // F_p = ½ 2000 10 1 cos30° 10 = 86,602.54; F_d = ½ 2000 16 C_D 10 cos30° = 940,635.0
        assert!((f.f_p - 86_602.54).abs() < 0.01);
        assert!((f.f_d - 940_635.0).abs() < 0.5, "{}", f.f_d);
        // F_g = 1e5 sin10° cos20° / cos40° = 21,301.10
        assert!((f.f_g - 21_301.10).abs() < 0.05, "{}", f.f_g);
        assert_eq!(f.total, f.f_p + f.f_d + f.f_g);
    }

    #[test]
    fn rankine_reduces_to_the_classical_case() {
        // Vertical smooth wall, horizontal backfill: k_ac = (1 − sin φ)/(1 + sin φ), k_pc its inverse.
        let r = RankineAngles { phi: 30.0, alpha: 0.0, delta: 0.0, beta: 0.0 };
        assert!((EarthPressure::Active(r).value() - 1.0 / 3.0).abs() < 1e-12);
        assert!((EarthPressure::Passive(r).value() - 3.0).abs() < 1e-12);
        // With wall friction δ = 15°, φ = 30° (Coulomb's tables: K_a 0.301, K_p 4.98).
        let r = RankineAngles { phi: 30.0, alpha: 0.0, delta: 15.0, beta: 0.0 };
        assert!((EarthPressure::Active(r).value() - 0.3014).abs() < 5e-4, "{}", EarthPressure::Active(r).value());
        assert!((EarthPressure::Passive(r).value() - 4.977).abs() < 5e-3, "{}", EarthPressure::Passive(r).value());
    }
}

//! Stability limits of the explicit integrator.

/// Rayleigh time step of a sphere: Δt_R = π R √(ρ/G) / (0.1631 ν + 0.8766), s (docs/physics.md §1).
pub fn rayleigh_time_step(radius: f64, density: f64, shear_modulus: f64, poisson: f64) -> f64 {
    std::f64::consts::PI * radius * (density / shear_modulus).sqrt() / (0.1631 * poisson + 0.8766)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rayleigh_step_of_the_slope_debris() {
        // R 0.1, ρ 2500, G 1e10, ν 0.2: π·0.1·5e-4 / 0.90922 = 1.7276e-4 s
        let dt = rayleigh_time_step(0.1, 2500.0, 1e10, 0.2);
        assert!((dt - 1.7276e-4).abs() < 1e-8, "{dt}");
    }
}

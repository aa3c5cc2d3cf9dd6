//! `flexdem calibrate`: cable bond parameters from a cable's diameter, modulus and strength.

use std::process::ExitCode;

pub fn calibrate(t: &flexdem::study::calibrate::CableTargets, write: Option<&std::path::Path>) -> ExitCode {
    use flexdem::study::calibrate::*;
    if [t.diameter, t.youngs_modulus, t.break_force, t.sphere_radius, t.shear_ratio].iter().any(|v| !(*v > 0.0 && v.is_finite()))
        || !(t.poisson > -1.0 && t.poisson < 0.5)
    {
        eprintln!("error: diameter, modulus, break force, sphere radius and shear ratio must be positive, −1 < ν < 0.5");
        return ExitCode::from(2);
    }
    let b = calibrate(t);
    println!("bond radius R_B  {:.4e} m", b.bond_radius);
    println!("S_n              {:.4e} N/m³   (S_n A_B 2r = E A)", b.s_n);
    println!("S_t              {:.4e} N/m³   (S_n G/E)", b.s_t);
    println!("sigma_c          {:.4e} Pa     (F_b / A_B)", b.sigma_c);
    println!("tau_c            {:.4e} Pa", b.tau_c);
    println!("\nto paste into a scenario's bond_types:\n    {},", b.bond_type_entry("cable"));
    let text = tension_test_scenario(t, &b, "cable_tension_calibrated");
    if let Some(path) = write {
        if let Err(e) = std::fs::write(path, &text) {
            eprintln!("error: cannot write {}: {e}", path.display());
            return ExitCode::from(2);
        }
        println!("tension test written to {}", path.display());
    }
    println!("\nverifying with the tension test (1 m, clamps 5x stiffer, 1 m/s) ...");
    match run_tension_test(&text) {
        Ok(r) => {
            let strain_target = t.break_force / (t.youngs_modulus * std::f64::consts::PI * t.diameter.powi(2) / 4.0);
            match r.time {
                Some(time) => println!(
                    "broke at t = {time:.4} s: force {:.4e} N (target {:.4e}), cable strain {:.4} (target F_b/EA = {strain_target:.4}), clamp elongation {:.4} m",
                    r.force_at_break, t.break_force, r.strain, r.elongation
                ),
                None => println!("did not break within the test duration"),
            }
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(3)
        }
    }
}

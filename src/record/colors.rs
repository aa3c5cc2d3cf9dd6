//! Colour maps of the recording.

/// Blue (at rest) to red (at `top`), linearly.
pub fn speed(s: f64, top: f64) -> rerun::Color {
    ramp(if top > 0.0 { s / top } else { 0.0 }, [40, 90, 220], [230, 40, 30])
}

/// Tension: grey (0) to red (`top`); compression blue.
pub fn tension(t: f64, top: f64) -> rerun::Color {
    if t < 0.0 {
        return rerun::Color::from_rgb(60, 110, 230);
    }
    ramp(if top > 0.0 { t / top } else { 0.0 }, [170, 170, 170], [230, 30, 30])
}

fn ramp(f: f64, a: [u8; 3], b: [u8; 3]) -> rerun::Color {
    let f = f.clamp(0.0, 1.0);
    let mix = |k: usize| (a[k] as f64 + (b[k] as f64 - a[k] as f64) * f).round() as u8;
    rerun::Color::from_rgb(mix(0), mix(1), mix(2))
}

//! Colour maps of the recording.

/// Viridis (matplotlib's perceptual map: even steps in lightness, readable in grey and by
/// colour-blind viewers), sampled at nine stops and interpolated linearly.
const VIRIDIS: [[u8; 3]; 9] = [
    [68, 1, 84],
    [71, 44, 122],
    [59, 81, 139],
    [44, 113, 142],
    [33, 144, 141],
    [39, 173, 129],
    [92, 200, 99],
    [170, 220, 50],
    [253, 231, 37],
];

/// Speed on viridis: dark purple at rest, yellow at `top` and above.
pub fn speed(s: f64, top: f64) -> rerun::Color {
    let f = if top > 0.0 { (s / top).clamp(0.0, 1.0) } else { 0.0 };
    let x = f * (VIRIDIS.len() - 1) as f64;
    let k = (x.floor() as usize).min(VIRIDIS.len() - 2);
    ramp(x - k as f64, VIRIDIS[k], VIRIDIS[k + 1])
}

/// Distinct colours of the groups (Tableau 10), by group number.
pub fn group(k: usize) -> rerun::datatypes::Rgba32 {
    const TABLEAU: [[u8; 3]; 10] =
        [[78, 121, 167], [242, 142, 43], [225, 87, 89], [118, 183, 178], [89, 161, 79], [237, 201, 72], [176, 122, 161], [255, 157, 167], [156, 117, 95], [186, 176, 172]];
    let [r, g, b] = TABLEAU[k % TABLEAU.len()];
    rerun::datatypes::Rgba32::from_rgb(r, g, b)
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn speed_runs_from_the_first_to_the_last_viridis_stop() {
        assert_eq!(speed(0.0, 2.0), rerun::Color::from_rgb(68, 1, 84));
        assert_eq!(speed(2.0, 2.0), rerun::Color::from_rgb(253, 231, 37));
        assert_eq!(speed(9.0, 2.0), rerun::Color::from_rgb(253, 231, 37), "clamped above the top");
        assert_eq!(speed(1.0, 2.0), rerun::Color::from_rgb(33, 144, 141), "the middle stop");
    }
}

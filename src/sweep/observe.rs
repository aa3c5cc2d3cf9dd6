//! Kernel: what a sweep measures of one time series (t, y): its peak, its value at a time,
//! its final value, its time integral, the time it first crosses a level. Plain functions
//! on plain data.
//!
//! A peak is refined by the parabola through the largest sample and its two neighbours, so
//! the sampling interval adds an error of third order, not second, and a sweep over the
//! time step sees the integrator's error rather than where the samples happened to fall.

use serde::{Deserialize, Serialize};

/// What is taken of a series.
#[derive(Clone, Copy, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub enum Measure {
    /// The largest value (refined between samples).
    Max,
    /// The smallest value (refined between samples).
    Min,
    /// The largest magnitude |y| over the samples (a signed error that may drift either
    /// way; not refined between samples, as an error need not be smooth).
    MaxAbs,
    /// The value at this time, s (linear between samples).
    At(f64),
    /// The last value.
    Final,
    /// The time integral over the run (trapezoid rule), e.g. an impulse.
    Integral,
    /// The first time the series reaches this level, s (linear between samples).
    FirstCrossing(f64),
    /// The angular frequency of an oscillation, rad/s: π per half period between the first
    /// and the last of the times the series crosses its time mean (cubic between samples),
    /// over whole periods, so that an offset of the mean from the centre cancels.
    Frequency,
}

impl Measure {
    /// Short text for tables: `max`, `at 0.4 s`, `first ≥ 100`.
    pub fn describe(&self) -> String {
        match self {
            Measure::Max => "max".to_owned(),
            Measure::Min => "min".to_owned(),
            Measure::MaxAbs => "max |·|".to_owned(),
            Measure::At(t) => format!("at {t} s"),
            Measure::Final => "final".to_owned(),
            Measure::Integral => "time integral".to_owned(),
            Measure::FirstCrossing(level) => format!("first reaches {level}"),
            Measure::Frequency => "frequency".to_owned(),
        }
    }
}

/// The measure of the series `(t, y)` (in time order; non-finite values are skipped), or
/// `None` when it is not defined (an empty series, a time outside it, a level never reached).
pub fn measure(series: &[(f64, f64)], m: Measure) -> Option<f64> {
    let mut s: Vec<(f64, f64)> = series.iter().copied().filter(|p| p.0.is_finite() && p.1.is_finite()).collect();
    // A sample whose time does not follow the one before (a row written twice) is passed
    // over: interpolations and the peak's parabola divide by time differences.
    s.dedup_by(|b, a| b.0 <= a.0);
    let last = *s.last()?;
    match m {
        Measure::Max => Some(peak(&s, 1.0)),
        Measure::Min => Some(-peak(&s, -1.0)),
        Measure::MaxAbs => Some(s.iter().map(|p| p.1.abs()).fold(0.0, f64::max)),
        Measure::Final => Some(last.1),
        Measure::Integral => Some(integral(&s)),
        Measure::At(t) => {
            if t < s[0].0 || t > last.0 {
                return None;
            }
            let k = s.partition_point(|p| p.0 < t);
            if k == 0 {
                return Some(s[0].1);
            }
            let (a, b) = (s[k - 1], s[k]);
            Some(a.1 + (b.1 - a.1) * (t - a.0) / (b.0 - a.0))
        }
        Measure::FirstCrossing(level) => {
            let above = |y: f64| if s[0].1 <= level { y >= level } else { y <= level };
            let k = s.iter().position(|p| above(p.1))?;
            if k == 0 {
                return Some(s[0].0);
            }
            let (a, b) = (s[k - 1], s[k]);
            Some(a.0 + (b.0 - a.0) * (level - a.1) / (b.1 - a.1))
        }
        Measure::Frequency => frequency(&s),
    }
}

/// Trapezoid rule.
fn integral(s: &[(f64, f64)]) -> f64 {
    s.windows(2).map(|w| 0.5 * (w[0].1 + w[1].1) * (w[1].0 - w[0].0)).sum()
}

/// See `Measure::Frequency`; `None` with less than one whole period.
fn frequency(s: &[(f64, f64)]) -> Option<f64> {
    let span = s.last()?.0 - s[0].0;
    if span <= 0.0 {
        return None;
    }
    let mean = integral(s) / span;
    let crossings: Vec<f64> = (0..s.len() - 1).filter(|&k| (s[k].1 < mean) != (s[k + 1].1 < mean)).map(|k| crossing(s, k, mean)).collect();
    let half_periods = crossings.len().saturating_sub(1) / 2 * 2;
    (half_periods >= 2).then(|| std::f64::consts::PI * half_periods as f64 / (crossings[half_periods] - crossings[0]))
}

/// Where the cubic through the samples k − 1 … k + 2 (clamped to the series) reaches `level`
/// between samples k and k + 1, by bisection: sampled every step, a linear crossing would err
/// by as much as the integrator does.
fn crossing(s: &[(f64, f64)], k: usize, level: f64) -> f64 {
    let first = k.saturating_sub(1).min(s.len().saturating_sub(4));
    let p = &s[first..(first + 4).min(s.len())];
    let cubic = |t: f64| -> f64 {
        p.iter().enumerate().map(|(i, a)| a.1 * p.iter().enumerate().filter(|(j, _)| *j != i).map(|(_, b)| (t - b.0) / (a.0 - b.0)).product::<f64>()).sum::<f64>() - level
    };
    let (mut lo, mut hi) = (s[k].0, s[k + 1].0);
    let rising = cubic(lo) < 0.0;
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        if (cubic(mid) < 0.0) == rising {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

/// The largest value of `sign · y`, refined by a parabola through the largest sample and its
/// neighbours when they are equally spaced in time (a peak at either end is taken as is).
fn peak(s: &[(f64, f64)], sign: f64) -> f64 {
    let k = (0..s.len()).fold(0, |best, i| if sign * s[i].1 > sign * s[best].1 { i } else { best });
    let y = sign * s[k].1;
    if k == 0 || k + 1 == s.len() {
        return y;
    }
    let (h0, h1) = (s[k].0 - s[k - 1].0, s[k + 1].0 - s[k].0);
    if (h0 - h1).abs() > 1e-6 * h0.max(h1) {
        return y;
    }
    let (a, c) = (sign * s[k - 1].1, sign * s[k + 1].1);
    let curvature = a - 2.0 * y + c;
    if curvature >= 0.0 {
        return y;
    }
    // Vertex of the parabola through (−h, a), (0, y), (h, c).
    y - (c - a) * (c - a) / (8.0 * curvature)
}

/// The observed order of convergence: the least-squares slope of log |error| against
/// log h over the points with a non-zero error, or `None` with fewer than two.
pub fn order_of_convergence(points: &[(f64, f64)]) -> Option<f64> {
    let p: Vec<(f64, f64)> = points.iter().filter(|(h, e)| *h > 0.0 && *e > 0.0 && e.is_finite()).map(|(h, e)| (h.ln(), e.ln())).collect();
    if p.len() < 2 {
        return None;
    }
    let n = p.len() as f64;
    let (mx, my) = (p.iter().map(|q| q.0).sum::<f64>() / n, p.iter().map(|q| q.1).sum::<f64>() / n);
    let sxx: f64 = p.iter().map(|q| (q.0 - mx).powi(2)).sum();
    (sxx > 0.0).then(|| p.iter().map(|q| (q.0 - mx) * (q.1 - my)).sum::<f64>() / sxx)
}

/// Mean and sample standard deviation (0 for one value).
pub fn mean_and_spread(values: &[f64]) -> (f64, f64) {
    let n = values.len() as f64;
    let mean = values.iter().sum::<f64>() / n;
    let var = if values.len() > 1 { values.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (n - 1.0) } else { 0.0 };
    (mean, var.sqrt())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sampled(f: impl Fn(f64) -> f64, t0: f64, h: f64, n: usize) -> Vec<(f64, f64)> {
        (0..n).map(|k| t0 + k as f64 * h).map(|t| (t, f(t))).collect()
    }

    #[test]
    fn a_parabolic_peak_is_found_between_samples_exactly() {
        // y = 5 − 3 (t − 0.237)²: samples every 0.1 miss the top by up to 0.0075.
        let s = sampled(|t| 5.0 - 3.0 * (t - 0.237).powi(2), 0.0, 0.1, 6);
        assert!((measure(&s, Measure::Max).unwrap() - 5.0).abs() < 1e-12);
        let neg: Vec<_> = s.iter().map(|&(t, y)| (t, -y)).collect();
        assert!((measure(&neg, Measure::Min).unwrap() + 5.0).abs() < 1e-12);
        // The largest magnitude, on either side of zero.
        let drift = [(0.0, 0.0), (1.0, 2e-4), (2.0, -3e-4), (3.0, 1e-4)];
        assert_eq!(measure(&drift, Measure::MaxAbs), Some(3e-4));
        assert_eq!(measure(&drift[..2], Measure::MaxAbs), Some(2e-4));
    }

    #[test]
    fn a_smooth_peak_sampled_coarsely_has_a_third_order_error() {
        // sin peaks at π/2; the refined error falls as h³ (8× per halving), the raw one as h².
        let err = |h: f64| {
            let s = sampled(f64::sin, 0.3, h, (2.5 / h) as usize);
            (measure(&s, Measure::Max).unwrap() - 1.0).abs()
        };
        let (e1, e2, e3) = (err(0.1), err(0.05), err(0.025));
        let p = order_of_convergence(&[(0.1, e1), (0.05, e2), (0.025, e3)]).unwrap();
        assert!(e1 < 1e-3 && p > 2.5, "errors {e1:.2e} {e2:.2e} {e3:.2e}, order {p:.2}");
    }

    #[test]
    fn values_at_a_time_integrals_and_crossings_interpolate_linearly() {
        let s = sampled(|t| 2.0 * t, 0.0, 0.5, 5); // y = 2t on [0, 2]
        assert_eq!(measure(&s, Measure::At(0.75)), Some(1.5));
        assert_eq!(measure(&s, Measure::At(2.5)), None, "after the end");
        assert_eq!(measure(&s, Measure::Final), Some(4.0));
        assert!((measure(&s, Measure::Integral).unwrap() - 4.0).abs() < 1e-12, "∫ 2t dt over [0, 2] = 4");
        assert_eq!(measure(&s, Measure::FirstCrossing(3.0)), Some(1.5));
        assert_eq!(measure(&s, Measure::FirstCrossing(9.0)), None, "never reached");
        // A falling series crosses a level below its start.
        let fall: Vec<_> = s.iter().map(|&(t, y)| (t, -y)).collect();
        assert_eq!(measure(&fall, Measure::FirstCrossing(-1.0)), Some(0.5));
        // NaN marks an undefined sample (W_k before the impact): skipped.
        let gap = vec![(0.0, f64::NAN), (1.0, 3.0)];
        assert_eq!(measure(&gap, Measure::Max), Some(3.0));
    }

    #[test]
    fn a_frequency_is_found_from_whole_periods_with_a_cubic_between_samples() {
        // 3.7 periods of a shifted sine sampled about 10 and 20 times a period: the time mean
        // is off the centre, which would make half periods alternate; whole periods cancel
        // it. What is left is the cubic's error at the first and last crossings, fourth
        // order in the sampling interval locally (measured here: 8.8e-6 and 8.2e-7, a ratio
        // of 10.7, as the two crossings' errors partly cancel; a whole number of samples a
        // period would cancel them exactly: every crossing would sit at the same place
        // between its samples).
        let omega = 2.0 * std::f64::consts::PI * 1.3;
        let error = |per_period: f64| {
            let s = sampled(|t| 0.2 + 1e-3 * (omega * t + 0.4).sin(), 0.0, 1.0 / (1.3 * per_period), (per_period * 3.7) as usize);
            (measure(&s, Measure::Frequency).unwrap() / omega - 1.0).abs()
        };
        let (coarse, fine) = (error(10.37), error(20.74));
        println!("relative error {coarse:.3e} at 10.37 samples a period, {fine:.3e} at 20.74");
        assert!(fine < 1e-6, "{fine}");
        assert!(coarse / fine > 8.0, "halving the interval gains more than a third order's 8: {}", coarse / fine);
        // Less than one period: undefined.
        let s = sampled(|t| (omega * t).sin(), 0.0, 1.0 / (1.3 * 40.0), 30);
        assert_eq!(measure(&s, Measure::Frequency), None);
        // A row written twice is passed over.
        let mut twice = sampled(|t| (omega * t).sin(), 0.0, 1.0 / (1.3 * 40.0), 148);
        twice.insert(50, twice[50]);
        assert!((measure(&twice, Measure::Frequency).unwrap() / omega - 1.0).abs() < 1e-6);
    }

    #[test]
    fn the_order_of_a_power_law_is_its_exponent() {
        let pts: Vec<_> = [0.4, 0.2, 0.1, 0.05].iter().map(|&h: &f64| (h, 3.0 * h * h)).collect();
        assert!((order_of_convergence(&pts).unwrap() - 2.0).abs() < 1e-12);
        assert_eq!(order_of_convergence(&[(0.1, 0.0), (0.2, 1.0)]), None, "a zero error has no logarithm");
        assert_eq!(mean_and_spread(&[1.0, 3.0]), (2.0, 2f64.sqrt()));
        assert_eq!(mean_and_spread(&[4.0]), (4.0, 0.0));
    }
}

//! PNG line plots of time series, in the style of the study's figures: time on x, one
//! quantity per figure with its unit, several runs on the same axes when compared.
//!
//! Text is drawn with the bundled DejaVu Sans (assets/fonts), so no system font library
//! is needed.

use plotters::prelude::*;
use std::path::Path;

/// One curve: a legend label and its (x, y) points.
pub struct Curve<'a> {
    /// Legend text (empty: no legend).
    pub label: &'a str,
    /// Points in x order.
    pub points: Vec<(f64, f64)>,
}

/// A reference point drawn as a black cross, e.g. a published value.
pub struct Mark {
    /// Position.
    pub x: f64,
    /// Position.
    pub y: f64,
    /// Legend text (empty: no legend).
    pub label: String,
}

const FONT: &str = "sans-serif";
const PALETTE: [RGBColor; 8] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(148, 103, 189),
    RGBColor(255, 127, 14),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(127, 127, 127),
];

fn register_font() {
    static ONCE: std::sync::Once = std::sync::Once::new();
    ONCE.call_once(|| {
        let bytes: &'static [u8] = include_bytes!("../assets/fonts/DejaVuSans.ttf");
        plotters::style::register_font(FONT, FontStyle::Normal, bytes).unwrap_or_else(|_| panic!("the bundled font is a valid TTF"));
    });
}

/// Axis range with a little margin; a flat series gets a unit-wide band.
fn range(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) = values.filter(|v| v.is_finite()).fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| (a.min(v), b.max(v)));
    if !lo.is_finite() {
        return (0.0, 1.0);
    }
    let pad = if hi > lo { 0.05 * (hi - lo) } else { 0.5 * lo.abs().max(1.0) };
    (lo - pad, hi + pad)
}

/// Tick label: plain for moderate magnitudes, scientific otherwise; a tick at zero that a
/// sum of steps left at −2.8e-17 reads 0.
fn tick(v: &f64) -> String {
    let a = v.abs();
    if a < 1e-12 {
        "0".to_owned()
    } else if !(1e-3..1e5).contains(&a) {
        format!("{v:.2e}")
    } else {
        format!("{}", (v * 1e6).round() / 1e6)
    }
}

/// Writes a 900 × 560 PNG with the curves; the error says which file could not be written.
pub fn line_plot(path: &Path, title: &str, x_label: &str, y_label: &str, curves: &[Curve]) -> Result<(), String> {
    draw(path, title, x_label, y_label, curves, &[], &tick, &tick, Markers::None)
}

/// [`line_plot`] with reference points (the axes take them in).
pub fn line_plot_with_marks(path: &Path, title: &str, x_label: &str, y_label: &str, curves: &[Curve], marks: &[Mark]) -> Result<(), String> {
    draw(path, title, x_label, y_label, curves, marks, &tick, &tick, Markers::None)
}

/// [`line_plot`] on logarithmic axes, each point marked (positive values only: others are
/// left out), e.g. a sweep's error against its wall time.
pub fn log_log_plot(path: &Path, title: &str, x_label: &str, y_label: &str, curves: &[Curve]) -> Result<(), String> {
    let logs: Vec<Curve> = curves
        .iter()
        .map(|c| Curve { label: c.label, points: c.points.iter().filter(|p| p.0 > 0.0 && p.1 > 0.0).map(|p| (p.0.log10(), p.1.log10())).collect() })
        .collect();
    let power = |v: &f64| format!("{:.1e}", 10f64.powf(*v));
    draw(path, title, x_label, y_label, &logs, &[], &power, &power, Markers::OnCurves)
}

/// Log-log scatter with each curve's front: every point as a marker, and a line through
/// the points no cheaper point beats (the least y reached at each x or before; the least
/// error a given run time buys, when points of several knobs mix).
pub fn log_log_front_plot(path: &Path, title: &str, x_label: &str, y_label: &str, curves: &[Curve]) -> Result<(), String> {
    let log = |p: &(f64, f64)| (p.0.log10(), p.1.log10());
    let mut scatter = Vec::new();
    let fronts: Vec<Curve> = curves
        .iter()
        .map(|c| {
            let mut points: Vec<(f64, f64)> = c.points.iter().filter(|p| p.0 > 0.0 && p.1 > 0.0).map(log).collect();
            points.sort_by(|a, b| a.0.total_cmp(&b.0));
            let mut front: Vec<(f64, f64)> = Vec::new();
            for p in &points {
                if front.last().is_none_or(|f| p.1 < f.1) {
                    front.push(*p);
                }
            }
            scatter.push(points);
            Curve { label: c.label, points: front }
        })
        .collect();
    let power = |v: &f64| format!("{:.1e}", 10f64.powf(*v));
    draw(path, title, x_label, y_label, &fronts, &[], &power, &power, Markers::Points(&scatter))
}

/// Where markers go.
enum Markers<'a> {
    /// Lines only.
    None,
    /// On every point of each curve.
    OnCurves,
    /// At these points, one list per curve (in its colour).
    Points(&'a [Vec<(f64, f64)>]),
}

/// Draws the figure into `path`: SVG for a `.svg` name, PNG otherwise (900 × 560).
#[allow(clippy::too_many_arguments)]
fn draw(path: &Path, title: &str, x_label: &str, y_label: &str, curves: &[Curve], marks: &[Mark], x_tick: &dyn Fn(&f64) -> String, y_tick: &dyn Fn(&f64) -> String, markers: Markers) -> Result<(), String> {
    register_font();
    let size = (900, 560);
    let svg = path.extension().is_some_and(|e| e.eq_ignore_ascii_case("svg"));
    let drawn = if svg {
        render(SVGBackend::new(path, size).into_drawing_area(), title, x_label, y_label, curves, marks, x_tick, y_tick, markers)
    } else {
        render(BitMapBackend::new(path, size).into_drawing_area(), title, x_label, y_label, curves, marks, x_tick, y_tick, markers)
    };
    drawn.map_err(|e| format!("cannot draw {}: {e}", path.display()))
}

#[allow(clippy::too_many_arguments)]
fn render<DB: DrawingBackend>(root: DrawingArea<DB, plotters::coord::Shift>, title: &str, x_label: &str, y_label: &str, curves: &[Curve], marks: &[Mark], x_tick: &dyn Fn(&f64) -> String, y_tick: &dyn Fn(&f64) -> String, markers: Markers) -> Result<(), String> {
    let fail = |e: &dyn std::fmt::Display| e.to_string();
    root.fill(&WHITE).map_err(|e| fail(&e))?;
    let scattered: &[Vec<(f64, f64)>] = if let Markers::Points(p) = markers { p } else { &[] };
    let all = || curves.iter().map(|c| &c.points).chain(scattered).flatten();
    let x = range(all().map(|p| p.0).chain(marks.iter().map(|m| m.x)));
    let y = range(all().map(|p| p.1).chain(marks.iter().map(|m| m.y)));
    let mut chart = ChartBuilder::on(&root)
        .caption(title, (FONT, 24))
        .margin(14)
        .x_label_area_size(48)
        .y_label_area_size(86)
        .build_cartesian_2d(x.0..x.1, y.0..y.1)
        .map_err(|e| fail(&e))?;
    chart
        .configure_mesh()
        .x_desc(x_label)
        .y_desc(y_label)
        .label_style((FONT, 15))
        .axis_desc_style((FONT, 18))
        .x_label_formatter(x_tick)
        .y_label_formatter(y_tick)
        .light_line_style(RGBColor(235, 235, 235))
        .draw()
        .map_err(|e| fail(&e))?;
    for (k, curve) in curves.iter().enumerate() {
        let color = PALETTE[k % PALETTE.len()];
        let series = chart.draw_series(LineSeries::new(curve.points.iter().copied(), color.stroke_width(2))).map_err(|e| fail(&e))?;
        if !curve.label.is_empty() {
            series.label(curve.label).legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(2)));
        }
        let dots = match markers {
            Markers::None => &[][..],
            Markers::OnCurves => &curve.points[..],
            Markers::Points(p) => p.get(k).map_or(&[][..], |v| &v[..]),
        };
        chart.draw_series(dots.iter().map(|&p| Circle::new(p, 4, color.filled()))).map_err(|e| fail(&e))?;
    }
    for mark in marks {
        let series = chart.draw_series(std::iter::once(Cross::new((mark.x, mark.y), 8, BLACK.stroke_width(3)))).map_err(|e| fail(&e))?;
        if !mark.label.is_empty() {
            series.label(mark.label.as_str()).legend(|(x, y)| Cross::new((x + 10, y), 6, BLACK.stroke_width(2)));
        }
    }
    if curves.iter().any(|c| !c.label.is_empty()) || marks.iter().any(|m| !m.label.is_empty()) {
        // Error plots fall to the right: their lower left corner is the empty one.
        let corner = if matches!(markers, Markers::Points(_)) { SeriesLabelPosition::LowerLeft } else { SeriesLabelPosition::UpperRight };
        chart
            .configure_series_labels()
            .position(corner)
            .label_font((FONT, 16))
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .draw()
            .map_err(|e| fail(&e))?;
    }
    root.present().map_err(|e| fail(&e))
}

#[cfg(test)]
mod tests {
    #[test]
    fn tick_labels_are_plain_for_moderate_values_and_zero_for_rounding_noise() {
        let labels: Vec<String> = [-2.7755575615628914e-17, 0.005, 0.00125, 0.45, 12500.0, 2.5e5, 4e-4].iter().map(super::tick).collect();
        assert_eq!(labels, ["0", "0.005", "0.00125", "0.45", "12500", "2.50e5", "4.00e-4"]);
    }
}

//! `flexdem plot`: one column of several runs' series in one PNG (or SVG).

use std::process::ExitCode;

pub fn plot(column: &str, out: &std::path::Path, scale: f64, label: Option<&str>, title: &str, markers: &[String], runs: &[String]) -> ExitCode {
    if let Some(dir) = out.parent().filter(|d| !d.as_os_str().is_empty() && !d.is_dir()) {
        eprintln!("error: --out {}: the folder {} does not exist", out.display(), dir.display());
        return ExitCode::from(2);
    }
    let mut marks = Vec::new();
    for m in markers {
        let parts: Vec<&str> = m.splitn(3, ',').collect();
        match (parts.first().map(|t| t.trim().parse::<f64>()), parts.get(1).map(|v| v.trim().parse::<f64>())) {
            (Some(Ok(t)), Some(Ok(v))) if t.is_finite() && v.is_finite() => {
                marks.push(flexdem::plot::Mark { x: t, y: v / scale, label: parts.get(2).unwrap_or(&"").to_string() })
            }
            _ => {
                eprintln!("error: --marker {m:?}: expected TIME,VALUE[,LABEL] with two numbers, e.g. 2.41,38580,study");
                return ExitCode::from(2);
            }
        }
    }
    let mut curves = Vec::new();
    for run in runs {
        let (source, legend) = run.split_once('=').unwrap_or((run, ""));
        let (file, column) = source.split_once('@').unwrap_or((source, column));
        let csv = match flexdem::diagnostics::SeriesCsv::read(std::path::Path::new(file)) {
            Ok(csv) => csv,
            Err(e) => {
                eprintln!("error: {e}");
                return ExitCode::from(2);
            }
        };
        let points: Vec<(f64, f64)> = match csv.column(column) {
            Ok(c) => csv.series(c).into_iter().filter(|p| p.1.is_finite()).map(|(t, v)| (t, v / scale)).collect(),
            Err(e) => {
                eprintln!("error: {file}: {e}");
                return ExitCode::from(2);
            }
        };
        curves.push((legend.to_owned(), points));
    }
    let curves: Vec<flexdem::plot::Curve> = curves.iter().map(|(l, p)| flexdem::plot::Curve { label: l, points: p.clone() }).collect();
    match flexdem::plot::line_plot_with_marks(out, title, "time (s)", label.unwrap_or(column), &curves, &marks) {
        Ok(()) => {
            println!("wrote {}", out.display());
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(2)
        }
    }
}

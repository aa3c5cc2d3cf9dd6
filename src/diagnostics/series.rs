//! The table every diagnostic writes its columns into: one row per sampling interval,
//! kept in memory (for the summary and the plots) and streamed to the CSV file.

pub use crate::world::series::Column;
use bevy_ecs::prelude::*;
use serde::Serialize;
use std::fs::File;
use std::io::{Seek, SeekFrom, Write};
use std::path::{Path, PathBuf};

/// A series CSV read back: its header cells and rows.
#[derive(Clone, Debug, PartialEq)]
pub struct SeriesCsv {
    /// Header cells, e.g. `time_s`.
    pub headers: Vec<String>,
    /// Rows of values.
    pub rows: Vec<Vec<f64>>,
}

impl SeriesCsv {
    /// Reads a CSV written by a run; errors name the file and line.
    pub fn read(path: &std::path::Path) -> Result<Self, String> {
        let text = std::fs::read_to_string(path).map_err(|e| format!("cannot read {}: {e}", path.display()))?;
        // A run still writing (or killed) may have left a last line without its newline.
        let complete = if text.ends_with('\n') { &text[..] } else { &text[..text.rfind('\n').map_or(0, |k| k + 1)] };
        let mut lines = complete.lines();
        let headers: Vec<String> = lines.next().ok_or_else(|| format!("{} is empty", path.display()))?.split(',').map(str::to_owned).collect();
        let mut rows = Vec::new();
        for (k, line) in lines.enumerate() {
            let row: Result<Vec<f64>, _> = line.split(',').map(str::parse::<f64>).collect();
            match row {
                Ok(r) if r.len() == headers.len() => rows.push(r),
                _ => return Err(format!("{}:{}: expected {} numbers", path.display(), k + 2, headers.len())),
            }
        }
        Ok(Self { headers, rows })
    }

    /// Index of a column, or an error listing the columns there are.
    pub fn column(&self, header: &str) -> Result<usize, String> {
        self.headers.iter().position(|h| h == header).ok_or_else(|| format!("no column {header} (columns: {})", self.headers.join(", ")))
    }

    /// (time, value) of one column.
    pub fn series(&self, column: usize) -> Vec<(f64, f64)> {
        self.rows.iter().map(|r| (r[0], r[column])).collect()
    }
}

/// Peak of one column over a run.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Peak {
    /// Column header (name and unit).
    pub series: String,
    /// Largest value.
    pub max: f64,
    /// Simulated time of the largest value, s.
    pub max_time: f64,
    /// Smallest value.
    pub min: f64,
    /// Simulated time of the smallest value, s.
    pub min_time: f64,
    /// Value at the last sample.
    pub last: f64,
}

/// The run's series (column 0 is the simulated time).
#[derive(Resource)]
pub struct SeriesTable {
    /// Columns, time first.
    pub columns: Vec<Column>,
    /// Every sampled row.
    pub rows: Vec<Vec<f64>>,
    /// The row being filled in this step.
    pub current: Vec<f64>,
    /// Steps between samples.
    pub interval_steps: u64,
    /// Step of the last completed row.
    pub sampled_step: Option<u64>,
    csv: PathBuf,
    /// The files, once [`SeriesTable::open`] created them.
    files: Option<OpenFiles>,
    /// The figures asked for, if any.
    pub plots: Option<Plots>,
}

/// The `Plots` output: its folder and the columns listed (indices into the table's columns;
/// empty: every quantity that changes).
pub struct Plots {
    dir: PathBuf,
    listed: Vec<usize>,
}

impl Plots {
    /// The folder and the listed column headers, checked against the table's columns. An
    /// error names the listed item (0-based) it is about.
    pub fn new(dir: PathBuf, listed: &[String], columns: &[Column]) -> Result<Self, (usize, String)> {
        let find = |(item, h): (usize, &String)| -> Result<usize, (usize, String)> {
            let k = columns.iter().skip(1).position(|c| c.header() == *h).map(|k| k + 1).ok_or_else(|| {
                let all: Vec<String> = columns.iter().skip(1).filter(|c| c.is_curve()).map(Column::header).collect();
                (item, format!("\"{h}\" is not a column of this run's series; those that can be drawn are: {}", all.join(", ")))
            })?;
            if !columns[k].is_curve() {
                return Err((item, format!("\"{h}\" is an event time or a coordinate: the CSV has it, but as a curve it says nothing")));
            }
            Ok(k)
        };
        let mut found: Vec<usize> = listed.iter().enumerate().map(find).collect::<Result<_, _>>()?;
        // A column listed twice is drawn once.
        let mut seen = std::collections::HashSet::new();
        found.retain(|k| seen.insert(*k));
        Ok(Plots { dir, listed: found })
    }
}

/// The CSV and the summary file of a table whose outputs are open.
struct OpenFiles {
    csv: CsvFile,
    /// Written by [`SeriesTable::finish`] (`None` once written).
    summary: Option<File>,
}

/// A CSV file written one complete row at a time.
struct CsvFile {
    file: File,
    /// Bytes up to the end of the last complete row.
    length: u64,
}

impl CsvFile {
    /// Appends one line; if the write fails, cuts the file back to the previous line's end
    /// (a disk that filled up mid-row leaves no partial row behind).
    fn append(&mut self, line: &str) -> std::io::Result<()> {
        match self.file.write_all(line.as_bytes()) {
            Ok(()) => {
                self.length += line.len() as u64;
                Ok(())
            }
            Err(e) => {
                // Not possible on a device (/dev/full); then nothing was written either.
                let _ = self.file.set_len(self.length).and_then(|()| self.file.seek(SeekFrom::Start(self.length)));
                Err(e)
            }
        }
    }
}

/// One CSV row, with its newline.
fn csv_line(row: &[f64]) -> String {
    let cells: Vec<String> = row.iter().map(|v| format!("{v:.9e}")).collect();
    cells.join(",") + "\n"
}

/// What a checkpoint holds of the table: the headers (to compare), the rows so far, the row
/// being filled and the step last sampled.
#[derive(Serialize, serde::Deserialize)]
pub struct SavedSeries {
    headers: Vec<String>,
    rows: Vec<Vec<f64>>,
    current: Vec<f64>,
    sampled_step: Option<u64>,
}

/// `cannot write PATH: ERROR`.
fn cannot(what: &str, path: &Path, e: impl std::fmt::Display) -> String {
    format!("cannot {what} {}: {e}", path.display())
}

impl SeriesTable {
    /// An empty table for `csv`; nothing is written before [`SeriesTable::open`].
    pub fn new(csv: PathBuf, interval_steps: u64) -> Self {
        Self {
            columns: vec![Column::new("time", "s")],
            rows: Vec::new(),
            current: vec![0.0],
            interval_steps: interval_steps.max(1),
            sampled_step: None,
            csv,
            files: None,
            plots: None,
        }
    }

    /// The summary file, `<csv stem>.summary.ron` beside the CSV.
    pub fn summary_path(&self) -> PathBuf {
        self.csv.with_extension("summary.ron")
    }

    /// Creates the run folder, the CSV with its header, the summary file (written at the
    /// end) and the plot folder. An error names the path that cannot be written.
    pub fn open(&mut self) -> Result<(), String> {
        if let Some(dir) = self.csv.parent() {
            std::fs::create_dir_all(dir).map_err(|e| cannot("create the output folder", dir, e))?;
        }
        let file = File::create(&self.csv).map_err(|e| cannot("create", &self.csv, e))?;
        let mut csv = CsvFile { file, length: 0 };
        let header = self.columns.iter().map(Column::header).collect::<Vec<_>>().join(",") + "\n";
        csv.append(&header).map_err(|e| cannot("write", &self.csv, e))?;
        // A restarted run's table holds the run so far: the file starts with it.
        for row in &self.rows {
            csv.append(&csv_line(row)).map_err(|e| cannot("write", &self.csv, e))?;
        }
        let summary_path = self.summary_path();
        let summary = File::create(&summary_path).map_err(|e| cannot("create", &summary_path, e))?;
        if let Some(plots) = &self.plots {
            std::fs::create_dir_all(&plots.dir).map_err(|e| cannot("create the plot folder", &plots.dir, e))?;
        }
        self.files = Some(OpenFiles { csv, summary: Some(summary) });
        Ok(())
    }

    /// Its run state, for a checkpoint.
    pub fn saved(&self) -> SavedSeries {
        let headers = self.columns.iter().map(Column::header).collect();
        SavedSeries { headers, rows: self.rows.clone(), current: self.current.clone(), sampled_step: self.sampled_step }
    }

    /// Puts a checkpoint's rows back; the columns must be the same (an error names the
    /// first that differs).
    pub fn restore(&mut self, saved: SavedSeries) -> Result<(), String> {
        let headers: Vec<String> = self.columns.iter().map(Column::header).collect();
        if headers != saved.headers {
            let k = headers.iter().zip(&saved.headers).position(|(a, b)| a != b).unwrap_or(headers.len().min(saved.headers.len()));
            let at = |h: &[String]| h.get(k).cloned().unwrap_or_else(|| "(no column)".to_owned());
            return Err(format!(
                "outputs: Csv: the series differ from the checkpoint's, whose rows this run continues: column {k} is {} in the checkpoint, {} here (keep the Csv's series and means as they were)",
                at(&saved.headers),
                at(&headers)
            ));
        }
        (self.rows, self.current, self.sampled_step) = (saved.rows, saved.current, saved.sampled_step);
        Ok(())
    }

    /// Appends columns; returns the index of the first.
    pub fn add_columns(&mut self, columns: Vec<Column>) -> usize {
        let first = self.columns.len();
        self.current.resize(first + columns.len(), f64::NAN);
        self.columns.extend(columns);
        first
    }

    /// Index of a column by its header, e.g. `Cab5_max_tension_N`.
    pub fn column(&self, header: &str) -> Option<usize> {
        self.columns.iter().position(|c| c.header() == header)
    }

    /// (time, value) of one column over the run.
    pub fn series(&self, column: usize) -> Vec<(f64, f64)> {
        self.rows.iter().map(|r| (r[0], r[column])).collect()
    }

    /// Completes the current row: writes it to the CSV (if open) and keeps it. A row that
    /// cannot be written is not kept either, so the summary tells what the CSV holds.
    pub fn commit(&mut self, step: u64) -> Result<(), String> {
        if let Some(files) = &mut self.files {
            // One unbuffered write per row: the file is readable, row by row, during a run.
            files.csv.append(&csv_line(&self.current)).map_err(|e| cannot("write", &self.csv, e))?;
        }
        self.rows.push(self.current.clone());
        self.sampled_step = Some(step);
        Ok(())
    }

    /// Peak of every column but time.
    pub fn peaks(&self) -> Vec<Peak> {
        (1..self.columns.len())
            .map(|c| {
                let mut p = Peak { series: self.columns[c].header(), max: f64::NAN, max_time: 0.0, min: f64::NAN, min_time: 0.0, last: f64::NAN };
                for r in &self.rows {
                    let v = r[c];
                    if v.is_nan() {
                        continue;
                    }
                    if !(v <= p.max) {
                        (p.max, p.max_time) = (v, r[0]);
                    }
                    if !(v >= p.min) {
                        (p.min, p.min_time) = (v, r[0]);
                    }
                    p.last = v;
                }
                p
            })
            .collect()
    }

    /// Writes the summary and the plots (the CSV is complete row by row); returns the files
    /// written, the CSV first. Does nothing for a table that was never opened.
    pub fn finish(&mut self, scenario: &str) -> Result<Vec<PathBuf>, String> {
        let Some(mut summary_file) = self.files.as_mut().and_then(|f| f.summary.take()) else {
            return Ok(Vec::new());
        };
        let mut written = vec![self.csv.clone()];
        #[derive(Serialize)]
        struct Summary<'a> {
            scenario: &'a str,
            samples: usize,
            end_time: f64,
            series: Vec<Peak>,
        }
        let end_time = self.rows.last().map_or(0.0, |r| r[0]);
        let summary = Summary { scenario, samples: self.rows.len(), end_time, series: self.peaks() };
        let text = ron::ser::to_string_pretty(&summary, ron::ser::PrettyConfig::default()).map_err(|e| e.to_string())?;
        let path = self.summary_path();
        summary_file.write_all((text + "\n").as_bytes()).map_err(|e| cannot("write", &path, e))?;
        written.push(path);
        if let Some(plots) = &self.plots {
            for figure in self.figures(plots) {
                let columns = &figure.columns;
                let path = plots.dir.join(format!("{}.png", super::figures::file_stem(&figure.title)));
                // NaN marks "not yet defined" (W_k before impact): left out of the curve.
                let curves: Vec<crate::plot::Curve> = columns
                    .iter()
                    .zip(&figure.labels)
                    .map(|(&c, label)| crate::plot::Curve { label, points: self.series(c).into_iter().filter(|p| p.1.is_finite()).collect() })
                    .collect();
                crate::plot::line_plot(&path, &format!("{scenario}: {}", figure.title), "time (s)", &figure.y_label, &curves)?;
                written.push(path);
            }
        }
        Ok(written)
    }

    /// Whether column `c`'s finite values are not all the same (a count that stayed 0 does
    /// not change; an impact time, undefined until the impact, does not either). With fewer
    /// than two rows (a run stopped at its start) nothing can be told: every column counts.
    pub fn changes(&self, c: usize) -> bool {
        if self.rows.len() < 2 {
            return true;
        }
        let mut values = self.rows.iter().map(|r| r[c]).filter(|v| v.is_finite());
        values.next().is_some_and(|first| values.any(|v| v != first))
    }

    /// The figures to draw, their columns as indices into the table: those of the listed
    /// columns, or of every column whose finite values are not all the same.
    fn figures(&self, plots: &Plots) -> Vec<super::figures::Figure> {
        let chosen: Vec<usize> = if plots.listed.is_empty() {
            (1..self.columns.len()).filter(|&c| self.changes(c)).collect()
        } else {
            plots.listed.clone()
        };
        let columns: Vec<Column> = chosen.iter().map(|&c| self.columns[c].clone()).collect();
        let mut figures = super::figures::figures(&columns);
        for f in &mut figures {
            f.columns = f.columns.iter().map(|&k| chosen[k]).collect();
        }
        figures
    }
}

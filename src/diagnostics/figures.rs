//! Which series go together on one figure, and its title: the recording's tabs and the
//! `Plots` output share them. Columns sharing a prefix and a unit go together (`debris
//! energy (J)`: both kinetic energies), so that no figure mixes units; the structures'
//! forces come first (a `Force` diagnostic's normal force), then cable and mesh tensions,
//! then the rest. Coordinates (`mesh_max_tension_x_m`) and event times
//! (`debris_impact_time_s`) get no figure: as curves they say nothing.

use crate::world::series::Column;

/// One figure: its title and the columns drawn on it.
#[derive(Clone, Debug, PartialEq)]
pub struct Figure {
    /// `net force (N)`, `Cab5 tension (N)`, `debris` (no unit).
    pub title: String,
    /// What the y axis shows: `force (N)`, or with one column its name in words and unit
    /// (`net normal force (N)`).
    pub y_label: String,
    /// The columns, by index into the list the figures were made from.
    pub columns: Vec<usize>,
    /// Each column's legend entry (`Cab5`, `kinetic translational`; empty alone).
    pub labels: Vec<String>,
}

/// (words for the quantity, unit shown) of a column; `None` for a column without a unit.
/// Columns of one prefix and one such quantity share a figure.
fn quantity(c: &Column) -> Option<(&'static str, &'static str)> {
    Some(match c.unit {
        "N" if c.name.contains("tension") => ("tension", "N"),
        "N" => ("force", "N"),
        "J" => ("energy", "J"),
        "m/s" => ("speed", "m/s"),
        "m²" => ("area", "m²"),
        "kg" => ("mass", "kg"),
        "" => return None,
        other => ("", other),
    })
}

/// A column's name in words: `wall_contacts` → `wall contacts`, `debris_W_k` → `debris W_k`
/// (a one-letter subscript stays attached).
fn words(name: &str) -> String {
    let mut out = String::new();
    let mut last = "";
    for token in name.split('_') {
        if !out.is_empty() {
            out.push(if last.chars().count() == 1 && token.chars().count() == 1 { '_' } else { ' ' });
        }
        out.push_str(token);
        last = token;
    }
    out
}

/// Title of the figure of several columns: their prefix, what they measure, the unit
/// (`net force (N)`, `debris energy (J)`); a count or a ratio by its name in words (`wall
/// contacts`, `debris W_k`), on a figure of its own. A figure of one column gets its name
/// in words and unit instead (`Cab5 max tension (N)`).
fn group_title(c: &Column) -> String {
    let prefix = c.name.split('_').next().unwrap_or(&c.name);
    match quantity(c) {
        None => words(&c.name),
        // `energy_kinetic`: not "energy energy (J)".
        Some((what, unit)) if what.is_empty() || what == prefix => format!("{prefix} ({unit})"),
        Some((what, unit)) => format!("{prefix} {what} ({unit})"),
    }
}

/// A column's name in words, with its unit.
fn name_with_unit(c: &Column) -> String {
    if c.unit.is_empty() { words(&c.name) } else { format!("{} ({})", words(&c.name), c.unit) }
}

/// The figures of the `columns` that read as curves, in order of first appearance, then
/// ranked: structure forces, tensions, the rest. A quantity that three or more structures
/// have (`Cab1_max_tension` … `Cab6_max_tension`, `mesh_max_tension`) gets one figure with
/// a curve each, as the study's figures compare them; other columns share a figure with
/// those of their prefix and unit.
pub fn figures(columns: &[Column]) -> Vec<Figure> {
    let split = |c: &Column| -> (String, String) {
        match c.name.split_once('_') {
            Some((p, s)) => (p.to_owned(), s.to_owned()),
            None => (c.name.clone(), String::new()),
        }
    };
    let curves: Vec<usize> = (0..columns.len()).filter(|&k| columns[k].is_curve()).collect();
    let shared = |suffix: &str, unit: &str| {
        let prefixes: std::collections::BTreeSet<String> = curves.iter().filter(|&&k| columns[k].unit == unit).map(|&k| split(&columns[k])).filter(|(_, s)| s == suffix).map(|(p, _)| p).collect();
        !suffix.is_empty() && prefixes.len() >= 3
    };
    // (shared by structures, figure): a structures' figure and a prefix's never merge.
    let mut out: Vec<(bool, Figure)> = Vec::new();
    for &k in &curves {
        let c = &columns[k];
        let (prefix, suffix) = split(c);
        let across = shared(&suffix, c.unit);
        let (title, y_label, label) = if across {
            let named = name_with_unit(&Column::new(suffix.clone(), c.unit));
            (named.clone(), named, prefix)
        } else {
            let y_label = match quantity(c) {
                None => words(&c.name),
                Some(("", unit)) => format!("({unit})"),
                Some((what, unit)) => format!("{what} ({unit})"),
            };
            (group_title(c), y_label, if suffix.is_empty() { c.name.clone() } else { words(&suffix) })
        };
        match out.iter_mut().find(|(a, f)| *a == across && f.title == title) {
            Some((_, f)) => {
                f.columns.push(k);
                f.labels.push(label);
            }
            None => out.push((across, Figure { title, y_label, columns: vec![k], labels: vec![label] })),
        }
    }
    let mut out: Vec<Figure> = out.into_iter().map(|(_, f)| f).collect();
    let rank = |f: &Figure| {
        let headers: Vec<String> = f.columns.iter().map(|&k| columns[k].header()).collect();
        if headers.iter().any(|h| h.contains("_normal_force")) {
            0
        } else if headers.iter().any(|h| h.contains("_max_tension")) && !headers.iter().any(|h| h.starts_with("max_bond")) {
            1
        } else {
            2
        }
    };
    out.sort_by_key(rank);
    // A figure of one column says which it is, and needs no legend.
    for f in out.iter_mut().filter(|f| f.columns.len() == 1) {
        (f.title, f.y_label) = (name_with_unit(&columns[f.columns[0]]), name_with_unit(&columns[f.columns[0]]));
        f.labels = vec![String::new()];
    }
    // Figures that came out with one title show one quantity: one figure, so that no file
    // or tab is written twice (the scene's `contacts` and the structures' `net_contacts`, …).
    let mut merged: Vec<Figure> = Vec::new();
    for f in out {
        let named = |f: &Figure| -> Vec<String> { f.columns.iter().zip(&f.labels).map(|(&k, l)| if l.is_empty() { words(&columns[k].name) } else { l.clone() }).collect() };
        match merged.iter_mut().find(|m| m.title == f.title) {
            Some(m) => {
                m.labels = named(m);
                m.labels.extend(named(&f));
                m.columns.extend(f.columns);
                m.y_label = m.title.clone();
            }
            None => merged.push(f),
        }
    }
    merged
}

/// A file name for a figure: its title with every run of other characters than letters and
/// digits made one `_` (`net force (N)` → `net_force_N`).
pub fn file_stem(title: &str) -> String {
    let mut out = String::new();
    for c in title.replace('²', "2").chars() {
        if c.is_alphanumeric() {
            out.push(c);
        } else if !out.ends_with('_') {
            out.push('_');
        }
    }
    out.trim_matches('_').to_owned()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn figures_group_by_prefix_and_unit_put_the_structure_force_first_and_leave_out_coordinates() {
        let c = [
            Column::new("debris_kinetic_translational", "J"),
            Column::new("debris_W_k", ""),
            Column::new("debris_impact_time", "s"),
            Column::new("debris_kinetic_rotational", "J"),
            Column::new("mesh_max_tension", "N"),
            Column::new("mesh_max_tension_x", "m"),
            Column::new("net_force", "N"),
            Column::new("net_normal_force", "N"),
            Column::new("contacts", ""),
            Column::new("debris_approach_speed", "m/s"),
            Column::new("net_loaded_area", "m²"),
        ];
        let g = figures(&c);
        let titles: Vec<&str> = g.iter().map(|f| f.title.as_str()).collect();
        assert_eq!(titles, ["net force (N)", "mesh max tension (N)", "debris energy (J)", "debris W_k", "contacts", "debris approach speed (m/s)", "net loaded area (m²)"]);
        assert_eq!(g[2].columns, [0, 3], "both kinetic energies");
        assert_eq!(g[1].columns, [4], "the coordinates of the largest tension get no figure");
        assert_eq!((g[0].y_label.as_str(), g[3].y_label.as_str()), ("force (N)", "debris W_k"));
        assert_eq!(g[1].y_label, "mesh max tension (N)");
        assert_eq!(figures(&[Column::new("wall_contacts", "")])[0].title, "wall contacts");
        assert_eq!(file_stem(&g[6].title), "net_loaded_area_m2");
        assert_eq!(file_stem("debris speed (m/s)"), "debris_speed_m_s");
        assert_eq!(g[2].labels, ["kinetic translational", "kinetic rotational"]);
        // A quantity of three structures or more: one figure, a curve each.
        let mut cables: Vec<Column> = (1..=3).flat_map(|k| [Column::new(format!("Cab{k}_max_tension"), "N"), Column::new(format!("Cab{k}_midpoint_deflection"), "m")]).collect();
        cables.push(Column::new("mesh_max_tension", "N"));
        cables.push(Column::new("max_bond_tension", "N"));
        let g = figures(&cables);
        let titles: Vec<&str> = g.iter().map(|f| f.title.as_str()).collect();
        assert_eq!(titles, ["max tension (N)", "midpoint deflection (m)", "max bond tension (N)"]);
        assert_eq!((g[0].columns.as_slice(), g[0].labels.join(" ")), ([0, 2, 4, 6].as_slice(), "Cab1 Cab2 Cab3 mesh".to_owned()));
        // net_catch's columns: the scene's contacts and those of three structures (wall_contacts
        // reads as one) are one figure; the ledger's energies are not "energy energy".
        let c: Vec<Column> = ["contacts", "wall_contacts", "net_contacts", "floor_contacts"].iter().map(|n| Column::new(*n, "")).chain([Column::new("energy_kinetic", "J"), Column::new("energy_elastic", "J")]).collect();
        let g = figures(&c);
        let titles: Vec<&str> = g.iter().map(|f| f.title.as_str()).collect();
        assert_eq!(titles, ["contacts", "energy (J)"]);
        assert_eq!((g[0].columns.as_slice(), g[0].labels.join(",")), ([0, 1, 2, 3].as_slice(), "contacts,wall,net,floor".to_owned()));
    }
}

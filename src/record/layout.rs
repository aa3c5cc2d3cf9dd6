//! The viewer layout sent with a recording (a Rerun blueprint): the 3D scene on the left,
//! the series on the right, one tab per group of columns sharing a prefix and a unit (e.g.
//! `debris` in J: both kinetic energies), so that no plot mixes units.

use crate::diagnostics::Column;
use rerun::blueprint::{Blueprint, BlueprintActivation, Horizontal, Spatial3DView, Tabs, TimeSeriesView};

/// Columns grouped by (prefix before the first `_`, unit), in order of first appearance.
fn groups(columns: &[Column]) -> Vec<(String, Vec<String>)> {
    let mut out: Vec<(String, Vec<String>)> = Vec::new();
    for c in columns {
        let prefix = c.name.split('_').next().unwrap_or(&c.name);
        let title = if c.unit.is_empty() { prefix.to_owned() } else { format!("{prefix} ({})", c.unit) };
        match out.iter_mut().find(|(t, _)| *t == title) {
            Some((_, headers)) => headers.push(c.header()),
            None => out.push((title, vec![c.header()])),
        }
    }
    out
}

/// Sends the layout for a recording whose series are `columns` (time excluded).
pub fn send_layout(rec: &rerun::RecordingStream, columns: &[Column]) -> rerun::RecordingStreamResult<()> {
    let scene = Spatial3DView::new("scene").with_origin("/world");
    let tabs: Vec<rerun::blueprint::ContainerLike> = groups(columns)
        .into_iter()
        .map(|(title, headers)| TimeSeriesView::new(title).with_origin("/series").with_contents(headers.iter().map(|h| format!("+ /series/{h}"))).into())
        .collect();
    let root = if tabs.is_empty() { Horizontal::new([scene.into()]) } else { Horizontal::new([scene.into(), Tabs::new(tabs).into()]).with_column_shares([3.0, 2.0]) };
    Blueprint::new(root).send(rec, BlueprintActivation::default())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn series_are_grouped_by_prefix_and_unit() {
        let c = [Column::new("debris_kinetic_translational", "J"), Column::new("debris_W_k", ""), Column::new("debris_kinetic_rotational", "J"), Column::new("contacts", "")];
        let g = groups(&c);
        assert_eq!(g.len(), 3);
        assert_eq!(g[0], ("debris (J)".to_owned(), vec!["debris_kinetic_translational_J".to_owned(), "debris_kinetic_rotational_J".to_owned()]));
        assert_eq!(g[1].0, "debris");
        assert_eq!(g[2].0, "contacts");
    }
}

//! The viewer layout sent with a recording (a Rerun blueprint), so that it opens on the
//! action: the 3D scene on the left, the series on the right in tabs, the structure's force
//! first; the simulated-time timeline playing the whole run in about a minute; the side
//! panels collapsed.
//!
//! Tabs group the columns sharing a prefix and a unit (`debris energy (J)`: both kinetic
//! energies), so that no plot mixes units. Coordinates (`mesh_max_tension_x_m`) and event
//! times (`debris_impact_time_s`) stay in the recording but get no tab: as curves they say
//! nothing. The events of the run (the first impact, the first break) get the last tab, a
//! log of their times and causes.

use crate::diagnostics::Column;
use rerun::blueprint::components::{LoopMode, PanelState, PlayState};
use rerun::blueprint::{Blueprint, BlueprintActivation, BlueprintPanel, Horizontal, SelectionPanel, Spatial3DView, Tabs, TextLogView, TimePanel, TimeSeriesView};

/// Seconds of viewing the whole run takes at the recording's playback speed.
pub const VIEWING_SECONDS: f64 = 60.0;

/// Tab title of a column: its prefix, what it measures, the unit (`net force (N)`,
/// `Cab5 tension (N)`).
fn title(c: &Column) -> String {
    let prefix = c.name.split('_').next().unwrap_or(&c.name);
    let (what, shown) = match &*c.unit {
        "N" if c.name.contains("tension") => ("tension", "N"),
        "N" => ("force", "N"),
        "J" => ("energy", "J"),
        "m/s" => ("speed", "m/s"),
        "m²" => ("area", "m²"),
        "kg" => ("mass", "kg"),
        "" => return prefix.to_owned(),
        other => return format!("{prefix} ({other})"),
    };
    format!("{prefix} {what} ({shown})")
}

/// Plotted columns grouped by title (prefix before the first `_` and unit), in order of
/// first appearance, then the structures' forces first (a `Force` diagnostic's normal force),
/// then cable and mesh tensions, then the rest.
fn groups(columns: &[Column]) -> Vec<(String, Vec<String>)> {
    let mut out: Vec<(String, Vec<String>)> = Vec::new();
    for c in columns.iter().filter(|c| c.is_curve()) {
        let title = title(c);
        match out.iter_mut().find(|(t, _)| *t == title) {
            Some((_, headers)) => headers.push(c.header()),
            None => out.push((title, vec![c.header()])),
        }
    }
    let rank = |headers: &[String]| {
        if headers.iter().any(|h| h.contains("_normal_force")) {
            0
        } else if headers.iter().any(|h| h.contains("_max_tension")) && !headers.iter().any(|h| h.starts_with("max_bond")) {
            1
        } else {
            2
        }
    };
    out.sort_by_key(|(_, headers)| rank(headers));
    out
}

/// Sends the layout for a recording of a run lasting `duration` s whose series are
/// `columns` (time excluded), whose frames start at `from` s (a continued run's: it plays
/// what is left in the same minute).
pub fn send_layout(rec: &rerun::RecordingStream, columns: &[Column], events: bool, duration: f64, from: f64) -> rerun::RecordingStreamResult<()> {
    let scene = Spatial3DView::new("scene").with_origin("/world");
    let mut tabs: Vec<rerun::blueprint::ContainerLike> = groups(columns)
        .into_iter()
        .map(|(title, headers)| TimeSeriesView::new(title).with_origin("/series").with_contents(headers.iter().map(|h| format!("+ /series/{h}"))).into())
        .collect();
    // The events as they happen (a click on one moves the time cursor there).
    if events {
        tabs.push(TextLogView::new("events").with_origin("/events").into());
    }
    let root = if tabs.is_empty() { Horizontal::new([scene.into()]) } else { Horizontal::new([scene.into(), Tabs::new(tabs).into()]).with_column_shares([3.0, 2.0]) };
    // Collapsed: the play controls and the time slider, without the streams list.
    let time = TimePanel::new()
        .with_state(PanelState::Collapsed)
        .with_timeline("sim_time")
        .with_playback_speed((duration - from).max(f64::MIN_POSITIVE) / VIEWING_SECONDS)
        .with_play_state(PlayState::Playing)
        .with_loop_mode(LoopMode::All);
    Blueprint::new(root)
        .with_blueprint_panel(BlueprintPanel::from_state(PanelState::Collapsed))
        .with_selection_panel(SelectionPanel::from_state(PanelState::Collapsed))
        .with_time_panel(time)
        .send(rec, BlueprintActivation::default())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tabs_group_by_prefix_and_unit_put_the_structure_force_first_and_leave_out_coordinates() {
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
        let g = groups(&c);
        let titles: Vec<&str> = g.iter().map(|(t, _)| t.as_str()).collect();
        assert_eq!(titles, ["net force (N)", "mesh tension (N)", "debris energy (J)", "debris", "contacts", "debris speed (m/s)", "net area (m²)"]);
        assert_eq!(g[2].1, ["debris_kinetic_translational_J", "debris_kinetic_rotational_J"]);
        assert_eq!(g[1].1, ["mesh_max_tension_N"], "the coordinates of the largest tension get no tab");
    }
}

//! The viewer layout sent with a recording (a Rerun blueprint), so that it opens on the
//! action: the 3D scene on the left, the series on the right in tabs, the structure's force
//! first; the simulated-time timeline playing the whole run in about a minute; the side
//! panels collapsed.
//!
//! The tabs are the figures of [`crate::diagnostics::figures`] (columns sharing a prefix and
//! a unit; coordinates and event times stay in the recording but get no tab). The events of
//! the run (the first impact, the first break) get the last tab, a log of their times and
//! causes.

use crate::diagnostics::figures::figures;
use crate::diagnostics::Column;
use rerun::blueprint::components::{LoopMode, PanelState, PlayState};
use rerun::blueprint::{Blueprint, BlueprintActivation, BlueprintPanel, Horizontal, SelectionPanel, Spatial3DView, Tabs, TextLogView, TimePanel, TimeSeriesView};

/// Seconds of viewing the whole run takes at the recording's playback speed.
pub const VIEWING_SECONDS: f64 = 60.0;

/// What a recording's layout is made from.
#[derive(Clone, Debug)]
pub struct Layout {
    /// The series (time excluded).
    pub columns: Vec<Column>,
    /// The scene watches events: they get a tab.
    pub events: bool,
    /// The run's duration, s.
    pub duration: f64,
    /// Where this file's frames start, s (a continued run's: it plays what is left in the
    /// same minute).
    pub from: f64,
}

impl Layout {
    /// Sends it. At the end of a run it is sent again without the series that did not
    /// change: the viewer takes the last layout sent.
    pub fn send(&self, rec: &rerun::RecordingStream) -> rerun::RecordingStreamResult<()> {
        send_layout(rec, &self.columns, self.events, self.duration, self.from)
    }
}

fn send_layout(rec: &rerun::RecordingStream, columns: &[Column], events: bool, duration: f64, from: f64) -> rerun::RecordingStreamResult<()> {
    let scene = Spatial3DView::new("scene").with_origin("/world");
    let mut tabs: Vec<rerun::blueprint::ContainerLike> = figures(columns)
        .into_iter()
        .map(|f| TimeSeriesView::new(f.title).with_origin("/series").with_contents(f.columns.iter().map(|&k| format!("+ /series/{}", columns[k].header()))).into())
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

//! Checking the `outputs` section against the scene: every group or wall a diagnostic names
//! exists, directions are not zero, plots have series to draw.

use super::config::{EventSpec, OutputSpec, SeriesSpec};
use crate::world::error::ScenarioError;
use crate::world::locate::{At, Source};
use glam::DVec3;

/// Every group or wall a diagnostic names must exist; plots need the series.
pub fn check_output_names(outputs: &[OutputSpec], groups: &[String], walls: &[String], src: &Source) -> Result<(), ScenarioError> {
    let output_at = |o: usize| [At::Field("outputs"), At::Item(o)];
    let quoted = |names: &mut dyn Iterator<Item = &String>| names.map(|n| format!("\"{n}\"")).collect::<Vec<_>>().join(", ");
    let group = |name: &String, at: &[At]| -> Result<(), ScenarioError> {
        if groups.contains(name) {
            return Ok(());
        }
        Err(src
            .error_in(at, format!("a diagnostic names the group \"{name}\", but no generator has that name"))
            .with_hint(format!("named generators: {}", quoted(&mut groups.iter().skip(1)))))
    };
    let structure = |name: &String, at: &[At]| -> Result<(), ScenarioError> {
        if groups.contains(name) || walls.contains(name) {
            return Ok(());
        }
        Err(src
            .error_in(at, format!("a diagnostic names the structure \"{name}\", which is neither a generator nor a wall"))
            .with_hint(format!("generators: {}; walls: {}", quoted(&mut groups.iter().skip(1)), quoted(&mut walls.iter()))))
    };
    let mut has_csv = false;
    for (o, output) in outputs.iter().enumerate() {
        if let OutputSpec::Particles { events, .. } | OutputSpec::Bonds { events, .. } = output {
            for (e, event) in events.iter().enumerate() {
                if let EventSpec::Impact { group: g, on } = event {
                    let field = |f: &'static str| [At::Field("outputs"), At::Item(o), At::Field("events"), At::Item(e), At::Field(f)];
                    group(g, &field("group"))?;
                    if on.is_empty() {
                        return Err(src.error_in(&field("on"), "an Impact event needs the structure it hits").with_hint("name its groups or walls: on: [\"wall\"]"));
                    }
                    on.iter().try_for_each(|n| structure(n, &field("on")))?;
                }
            }
        }
        let OutputSpec::Csv { span, series, .. } = output else { continue };
        has_csv = true;
        if let Some((a, b)) = span {
            let at = [At::Field("outputs"), At::Item(o), At::Field("span")];
            group(a, &at)?;
            group(b, &at)?;
        }
        for (s, spec) in series.iter().enumerate() {
            let field = |f: &'static str| [At::Field("outputs"), At::Item(o), At::Field("series"), At::Item(s), At::Field(f)];
            match spec {
                SeriesSpec::Kinetic { group: g, impact } => {
                    group(g, &field("group"))?;
                    impact.iter().try_for_each(|n| structure(n, &field("impact")))?;
                }
                SeriesSpec::Energy => {}
                SeriesSpec::Front { group: g, direction } => {
                    group(g, &field("group"))?;
                    if *direction == DVec3::ZERO {
                        return Err(src.error_in(&field("direction"), "the direction of a Front diagnostic must not be zero"));
                    }
                }
                SeriesSpec::Cable { direction: Some(d), .. } if *d == DVec3::ZERO => {
                    return Err(src.error_in(&field("direction"), "the direction of a Cable diagnostic must not be zero"));
                }
                SeriesSpec::DeadZone { group: g, .. } | SeriesSpec::Approach { group: g, .. } | SeriesSpec::Cable { group: g, .. } | SeriesSpec::Mesh { group: g } => group(g, &field("group"))?,
                SeriesSpec::Force { group: g, on, normal, .. } => {
                    group(g, &field("group"))?;
                    on.iter().try_for_each(|n| structure(n, &field("on")))?;
                    if *normal == DVec3::ZERO {
                        return Err(src.error_in(&field("normal"), "the normal of a Force diagnostic must not be zero"));
                    }
                }
            }
        }
    }
    if let Some(o) = outputs.iter().position(|o| matches!(o, OutputSpec::Plots { .. })).filter(|_| !has_csv) {
        return Err(src.error_in(&output_at(o), "Plots draws the series of a Csv output, and there is none").with_hint("add Csv(file: \"series.csv\", interval: 0.01)"));
    }
    Ok(())
}

//! Reading a scenario file: RON parsing with located, hinted errors.

use super::Scenario;
use crate::world::error::ScenarioError;
use crate::world::locate::Source;
use std::path::Path;

/// Reads and parses a scenario file.
pub fn load_file(path: &Path) -> Result<(Scenario, Source), ScenarioError> {
    let file = path.display().to_string();
    let text = std::fs::read_to_string(path)
        .map_err(|e| ScenarioError::file(&file, format!("cannot read the scenario: {e}")))?;
    // Editors on Windows may start the file with a byte-order mark; RON does not know it.
    let text = match text.strip_prefix('\u{feff}') {
        Some(rest) => rest.to_owned(),
        None => text,
    };
    let scenario = parse_str(&file, &text)?;
    Ok((scenario, Source { file, text }))
}

/// Parses scenario text; `file` names it in errors.
pub fn parse_str(file: &str, text: &str) -> Result<Scenario, ScenarioError> {
    load_ron(file, text)
}

/// Parses RON text (a scenario, a sweep) with located, hinted errors; `file` names it.
pub fn load_ron<T: serde::de::DeserializeOwned>(file: &str, text: &str) -> Result<T, ScenarioError> {
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    ron::Options::default()
        .with_default_extension(ron::extensions::Extensions::IMPLICIT_SOME)
        .from_str::<T>(text)
        .map_err(|e| {
            let message = e.code.to_string();
            let err = ScenarioError::at(file, text, e.span.start.line, e.span.start.col, message.clone());
            match hint_for(&message) {
                Some(h) => err.with_hint(h),
                None => err,
            }
        })
}

fn hint_for(message: &str) -> Option<&'static str> {
    if message.contains("Expected opening `(`") {
        Some("vectors are written as tuples (x, y, z) and structs as Name(field: value, ...)")
    } else if message.contains("Expected opening `[`") {
        Some("lists are written in square brackets: [a, b, c]")
    } else if message.contains("Unexpected field") || message.contains("Unexpected variant") {
        Some("check the spelling; the message lists what is accepted here")
    } else if message.contains("missing field") {
        Some("this field has no default and must be given")
    } else if message.contains("Expected comma") || message.contains("Expected closing") {
        Some("a comma or a closing bracket is missing just before this point")
    } else {
        None
    }
}

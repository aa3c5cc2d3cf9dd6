//! Reading a scenario file: RON parsing with located, hinted errors.

use super::{Scenario, ScenarioError};
use std::path::Path;

/// The text of a scenario file, kept to locate errors found after parsing.
#[derive(Clone, Debug)]
pub struct Source {
    /// Path as the user gave it.
    pub file: String,
    /// Full text.
    pub text: String,
}

impl Source {
    /// An error at the first occurrence of `needle` (or at the top of the file).
    pub fn error_at(&self, needle: &str, message: impl Into<String>) -> ScenarioError {
        let (line, col) = self.locate(needle).unwrap_or((1, 1));
        ScenarioError::at(&self.file, &self.text, line, col, message)
    }

    /// 1-based line and column of the first occurrence of `needle` outside comments.
    pub fn locate(&self, needle: &str) -> Option<(usize, usize)> {
        for (i, line) in self.text.lines().enumerate() {
            let code = line.split("//").next().unwrap_or("");
            if let Some(col) = code.find(needle) {
                return Some((i + 1, code[..col].chars().count() + 1));
            }
        }
        None
    }
}

/// Reads and parses a scenario file.
pub fn load_file(path: &Path) -> Result<(Scenario, Source), ScenarioError> {
    let file = path.display().to_string();
    let text = std::fs::read_to_string(path)
        .map_err(|e| ScenarioError::file(&file, format!("cannot read the scenario: {e}")))?;
    let scenario = parse_str(&file, &text)?;
    Ok((scenario, Source { file, text }))
}

/// Parses scenario text; `file` names it in errors.
pub fn parse_str(file: &str, text: &str) -> Result<Scenario, ScenarioError> {
    ron::Options::default()
        .with_default_extension(ron::extensions::Extensions::IMPLICIT_SOME)
        .from_str::<Scenario>(text)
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn locate_skips_comments() {
        let s = Source { file: "x".into(), text: "// dt here\n  dt: 1,\n".into() };
        assert_eq!(s.locate("dt"), Some((2, 3)));
    }
}

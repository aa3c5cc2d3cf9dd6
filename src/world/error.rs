//! Scenario errors that name the file, line and column, show the line and give a hint.

use std::fmt;

/// An error in a scenario file (or a file it refers to).
#[derive(Clone, Debug, PartialEq)]
pub struct ScenarioError {
    /// File the error is in.
    pub file: String,
    /// 1-based line; 0 when the error has no position (e.g. unreadable file).
    pub line: usize,
    /// 1-based column.
    pub col: usize,
    /// What is wrong.
    pub message: String,
    /// The source line, when known.
    pub source_line: Option<String>,
    /// How to fix it.
    pub hint: Option<String>,
}

impl ScenarioError {
    /// An error at a position of `text`.
    pub fn at(file: &str, text: &str, line: usize, col: usize, message: impl Into<String>) -> Self {
        let source_line = text.lines().nth(line.saturating_sub(1)).map(str::to_owned);
        Self { file: file.to_owned(), line, col, message: message.into(), source_line, hint: None }
    }

    /// An error about a whole file.
    pub fn file(file: &str, message: impl Into<String>) -> Self {
        Self { file: file.to_owned(), line: 0, col: 0, message: message.into(), source_line: None, hint: None }
    }

    /// Adds a hint.
    pub fn with_hint(mut self, hint: impl Into<String>) -> Self {
        self.hint = Some(hint.into());
        self
    }
}

impl ScenarioError {
    /// The same message shown as a warning (the scene still runs).
    pub fn as_warning(&self) -> String {
        let mut out = String::new();
        self.render(&mut out, "warning").expect("writing to a String");
        out
    }

    fn render(&self, f: &mut impl fmt::Write, label: &str) -> fmt::Result {
        if self.line == 0 {
            write!(f, "{}: {label}: {}", self.file, self.message)?;
        } else {
            write!(f, "{}:{}:{}: {label}: {}", self.file, self.line, self.col, self.message)?;
        }
        if let Some(text) = &self.source_line {
            let gutter = format!("{}", self.line);
            let pad = " ".repeat(gutter.len());
            write!(f, "\n{pad} |\n{gutter} | {text}\n{pad} | {:>width$}", "^", width = self.col.max(1))?;
        }
        if let Some(hint) = &self.hint {
            write!(f, "\n  = hint: {hint}")?;
        }
        Ok(())
    }
}

impl fmt::Display for ScenarioError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        self.render(f, "error")
    }
}

impl std::error::Error for ScenarioError {}

//! Locating a value in the scenario text from its path (field names and list items), for
//! errors found after parsing: the caret points at the value itself.

use super::error::ScenarioError;

/// The text of a scenario file, kept to locate errors found after parsing.
#[derive(Clone, Debug)]
pub struct Source {
    /// Path as the user gave it.
    pub file: String,
    /// Full text.
    pub text: String,
}

/// One step of a path into the scenario text: a struct field or a list item.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum At<'a> {
    /// The field `name:` of the struct at hand.
    Field(&'a str),
    /// The item (0-based) of the list or tuple at hand.
    Item(usize),
}

impl Source {
    /// An error at the value a path leads to, e.g. `[Field("solver"), Field("dt")]` or
    /// `[Field("generators"), Item(2)]`; as deep as the path can be followed (at worst the
    /// top of the file).
    pub fn error_in(&self, path: &[At], message: impl Into<String>) -> ScenarioError {
        let offset = locate_path(&self.text, path);
        let (line, col) = line_col(&self.text, offset);
        ScenarioError::at(&self.file, &self.text, line, col, message)
    }

    /// Where the value a path leads to is written, as `file:line:col`.
    pub fn place(&self, path: &[At]) -> String {
        let (line, col) = line_col(&self.text, locate_path(&self.text, path));
        format!("{}:{line}:{col}", self.file)
    }
}

/// 1-based line and column (in characters) of a byte offset.
fn line_col(text: &str, offset: usize) -> (usize, usize) {
    let before = &text[..offset];
    let line = before.matches('\n').count() + 1;
    let col = before.rsplit('\n').next().unwrap_or("").chars().count() + 1;
    (line, col)
}

/// Byte offset of the deepest point of `path` found in RON text (comments and strings
/// skipped): the first character of the field's value or of the item.
fn locate_path(text: &str, path: &[At]) -> usize {
    let b = text.as_bytes();
    let Some(mut open) = value_bracket(b, skip_blank(b, 0)) else { return 0 };
    let mut found = skip_blank(b, 0);
    for step in path {
        let here = match *step {
            At::Field(name) => find_field(b, open, name),
            At::Item(k) => find_item(b, open, k),
        };
        let Some((mark, value)) = here else { break };
        found = mark;
        match value_bracket(b, value) {
            Some(o) => open = o,
            None => break,
        }
    }
    found
}

/// Next offset that is not whitespace or a comment.
fn skip_blank(b: &[u8], mut i: usize) -> usize {
    loop {
        while i < b.len() && b[i].is_ascii_whitespace() {
            i += 1;
        }
        if b[i..].starts_with(b"//") {
            while i < b.len() && b[i] != b'\n' {
                i += 1;
            }
        } else if b[i..].starts_with(b"/*") {
            i = b[i + 2..].windows(2).position(|w| w == b"*/").map_or(b.len(), |k| i + k + 4);
        } else {
            return i;
        }
    }
}

/// End (exclusive) of the string or char literal starting at `i`.
fn skip_literal(b: &[u8], i: usize) -> usize {
    let quote = b[i];
    let mut k = i + 1;
    while k < b.len() && b[k] != quote {
        k += if b[k] == b'\\' { 2 } else { 1 };
    }
    (k + 1).min(b.len())
}

/// If the value at `i` is bracketed (`Name(...)`, `(...)`, `[...]`, `{...}`), the offset
/// just inside its opening bracket.
fn value_bracket(b: &[u8], i: usize) -> Option<usize> {
    let mut k = i;
    while k < b.len() && (b[k].is_ascii_alphanumeric() || b[k] == b'_') {
        k += 1;
    }
    let k = skip_blank(b, k);
    matches!(b.get(k), Some(b'(' | b'[' | b'{')).then_some(k + 1)
}

/// Calls `visit(offset)` at every character of the bracket opened just before `open` that
/// lies at that bracket's own level (outside nested brackets, literals and comments), until
/// `visit` returns a value or the bracket closes.
fn walk<T>(b: &[u8], open: usize, mut visit: impl FnMut(usize) -> Option<T>) -> Option<T> {
    let (mut i, mut depth) = (open, 0usize);
    while i < b.len() {
        let j = skip_blank(b, i);
        if j != i {
            i = j;
            continue;
        }
        match b[i] {
            b'"' | b'\'' => {
                i = skip_literal(b, i);
                continue;
            }
            b'(' | b'[' | b'{' => depth += 1,
            b')' | b']' | b'}' if depth == 0 => return None,
            b')' | b']' | b'}' => depth -= 1,
            _ if depth == 0 => {
                if let Some(t) = visit(i) {
                    return Some(t);
                }
            }
            _ => {}
        }
        i += 1;
    }
    None
}

/// (offset to point at, offset of the value) for the field `name:` at this level.
fn find_field(b: &[u8], open: usize, name: &str) -> Option<(usize, usize)> {
    let n = name.as_bytes();
    let word = |c: u8| c.is_ascii_alphanumeric() || c == b'_';
    walk(b, open, |i| {
        if !b[i..].starts_with(n) || (i > 0 && word(b[i - 1])) || b.get(i + n.len()).is_some_and(|&c| word(c)) {
            return None;
        }
        let colon = skip_blank(b, i + n.len());
        (b.get(colon) == Some(&b':') && b.get(colon + 1) != Some(&b':')).then(|| {
            let value = skip_blank(b, colon + 1);
            (value, value)
        })
    })
}

/// (offset, offset) of the k-th item at this level.
fn find_item(b: &[u8], open: usize, k: usize) -> Option<(usize, usize)> {
    let item_at = |start: usize| (!matches!(b.get(start), Some(b')' | b']' | b'}') | None)).then_some((start, start));
    if k == 0 {
        return item_at(skip_blank(b, open));
    }
    let mut commas = 0;
    walk(b, open, |i| {
        if b[i] == b',' {
            commas += 1;
            if commas == k {
                return item_at(skip_blank(b, i + 1));
            }
        }
        None
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paths_lead_to_the_field_or_item() {
        let text = "// dt: 3\nScenario(name: \"dt\", solver: (duration: 1, /* dt: 2 */ dt: Fixed(1e-3)),\n  generators: [(material: \"a\", layout: List([])), (material: \"b\", layout: Lattice(radius: 1))])";
        let s = Source { file: "x".into(), text: text.into() };
        let at = |path: &[At]| line_col(&s.text, locate_path(&s.text, path));
        assert_eq!(at(&[At::Field("solver"), At::Field("dt")]), (2, 60));
        assert_eq!(at(&[At::Field("generators"), At::Item(1)]), (3, 51));
        assert_eq!(at(&[At::Field("generators"), At::Item(1), At::Field("layout"), At::Field("radius")]), (3, 91));
        // As deep as the path goes: no third generator, so the list itself.
        assert_eq!(at(&[At::Field("generators"), At::Item(2)]), (3, 15));
        assert_eq!(at(&[At::Field("walls")]), (2, 1));
    }
}

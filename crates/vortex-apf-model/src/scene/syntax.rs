//! Toml's parse errors made into one-line messages that name the file, line, column and key,
//! with a value left open reported at its key rather than where the parser gave up.

use super::SceneError;

/// Turns toml's multi-line report into `file:line:column: key `k`: message`.
pub(super) fn syntax_error(e: &toml::de::Error, text: &str, source_name: &str) -> SceneError {
    let offset = e.span().map_or(0, |span| span.start);
    let (mut line, mut column) = line_column(text, offset);
    let mut message = e.message().trim().replace('\n', " ");
    // The parser stops where it can no longer go on, which for a value left open (an array or
    // an inline table not closed, a multi-line string not ended) is lines past its key: report
    // the key's line, and say where the parser stopped.
    if let Some(start) = open_value_at(text, offset) {
        let (key_line, key_column) = line_column(text, start);
        if key_line < line {
            message =
                format!("{message} (found at {line}:{column}, inside the value that starts here)");
            (line, column) = (key_line, key_column);
        }
    }
    let message = match key_at_line(text, line) {
        Some(key) if !message.contains(&format!("`{key}`")) => format!("key `{key}`: {message}"),
        _ => message,
    };
    SceneError::Syntax {
        source_name: source_name.to_string(),
        line,
        column,
        message,
    }
}

/// Where the value still open at `offset` starts (its first character after `key =`), if
/// `offset` lies inside an assignment's value that has not ended: within brackets or braces it
/// opened, or within a string. Comments and strings are followed as TOML reads them, so
/// brackets inside them do not count.
fn open_value_at(text: &str, offset: usize) -> Option<usize> {
    #[derive(Clone, Copy)]
    enum Str {
        Basic,
        Literal,
        MultiBasic,
        MultiLiteral,
    }
    let bytes = &text.as_bytes()[..offset.min(text.len())];
    // The value being read: where it starts, and how deep in brackets it is.
    let mut value: Option<(usize, usize)> = None;
    let mut string: Option<Str> = None;
    let mut comment = false;
    let mut i = 0;
    while i < bytes.len() {
        let (c, rest) = (bytes[i], &bytes[i..]);
        if comment {
            comment = c != b'\n';
        } else if let Some(kind) = string {
            match (kind, c) {
                (Str::Basic | Str::MultiBasic, b'\\') => i += 1,
                (Str::Basic, b'"') | (Str::Literal, b'\'') | (Str::Basic | Str::Literal, b'\n') => {
                    string = None
                }
                (Str::MultiBasic, _) if rest.starts_with(b"\"\"\"") => {
                    string = None;
                    i += 2;
                }
                (Str::MultiLiteral, _) if rest.starts_with(b"'''") => {
                    string = None;
                    i += 2;
                }
                _ => {}
            }
        } else {
            match (c, &mut value) {
                (b'#', _) => comment = true,
                (b'"', _) if rest.starts_with(b"\"\"\"") => {
                    string = Some(Str::MultiBasic);
                    i += 2;
                }
                (b'\'', _) if rest.starts_with(b"'''") => {
                    string = Some(Str::MultiLiteral);
                    i += 2;
                }
                (b'"', _) => string = Some(Str::Basic),
                (b'\'', _) => string = Some(Str::Literal),
                (b'=', None) => {
                    let blanks = rest[1..].iter().take_while(|b| matches!(b, b' ' | b'\t'));
                    value = Some((i + 1 + blanks.count(), 0));
                }
                (b'[' | b'{', Some((_, depth))) => *depth += 1,
                (b']' | b'}', Some((_, depth))) => *depth = depth.saturating_sub(1),
                _ => {}
            }
        }
        // A line's end ends a value that is not inside brackets or a multi-line string.
        if c == b'\n' && string.is_none() && !comment && matches!(value, Some((_, 0))) {
            value = None;
        }
        i += 1;
    }
    match value {
        Some((start, depth)) if depth > 0 || string.is_some() => Some(start),
        _ => None,
    }
}

fn line_column(text: &str, offset: usize) -> (usize, usize) {
    let before = &text[..offset.min(text.len())];
    let line = before.matches('\n').count() + 1;
    let column = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
    (line, column)
}

/// The dotted key assigned on `line` (1-based), prefixed with its `[section]`, if the line is an
/// assignment. Lets type errors name the key even though toml reports only a position.
fn key_at_line(text: &str, line: usize) -> Option<String> {
    let lines: Vec<&str> = text.lines().collect();
    let here = lines.get(line.checked_sub(1)?)?;
    let (key, _) = here.split_once('=')?;
    let key = key.trim();
    if key.is_empty() || key.starts_with('[') {
        return None;
    }
    let section = lines[..line - 1]
        .iter()
        .rev()
        .map(|l| l.trim())
        .find(|l| l.starts_with('['))
        .map(|l| l.trim_matches(|c| c == '[' || c == ']').trim().to_string());
    Some(match section {
        Some(s) => format!("{s}.{key}"),
        None => key.to_string(),
    })
}

#[cfg(test)]
mod tests {
    use crate::scene::Scene;

    #[test]
    fn syntax_errors_name_line_and_key() {
        let text = "name = \"x\"\nbounds = [0.0, 0.0, 1.0, 1.0]\nstart = [0.1, 0.1]\ngoal = [0.9, 0.9]\n[gains]\nk_a = \"one\"\nk_r = 1.0\nrho0 = 0.2\n";
        let e = Scene::from_toml_str(text, "bad.toml", &[])
            .unwrap_err()
            .to_string();
        assert!(e.starts_with("bad.toml:6:"), "{e}");
        assert!(e.contains("gains.k_a"), "{e}");
        assert_eq!(e.lines().count(), 1, "{e}");
    }
    /// A value left open is reported on its key's line, not where the parser gave up.
    #[test]
    fn an_open_value_is_reported_at_its_key() {
        let error = |text: &str| {
            Scene::from_toml_str(text, "bad.toml", &[])
                .unwrap_err()
                .to_string()
        };
        let head = "name = \"x # not a comment [\"\nbounds = [0.0, 0.0, 1.0, 1.0] # [\n";
        let array = format!("{head}start = [0.1, 0.1]\ngoal = [0.9, 0.9\n\n[gains]\nk_a = 1.0\n");
        let e = error(&array);
        assert!(e.starts_with("bad.toml:4:8: key `goal`: "), "{e}");
        assert!(e.contains("found at 6:1"), "{e}");
        let table = format!("{head}start = {{ x = 0.1,\n\ngoal = [0.9, 0.9]\n");
        let e = error(&table);
        assert!(e.starts_with("bad.toml:3:9: key `start`: "), "{e}");
        let multiline = "bounds = [0.0, 0.0,\n  1.0, 1.0\nstart = [0.1, 0.1]\n";
        let e = error(multiline);
        assert!(e.starts_with("bad.toml:1:10: key `bounds`: "), "{e}");
        let section = "[gains]\nk_a = [1.0,\n2.0\n";
        let e = error(section);
        assert!(e.starts_with("bad.toml:2:7: key `gains.k_a`: "), "{e}");
        let string = "name = '''x\n\nstart = [0.1, 0.1]\n";
        let e = error(string);
        assert!(e.starts_with("bad.toml:1:8: key `name`: "), "{e}");
        // Errors on the key's own line stay where they are.
        let e = error("name = \"x\"\nstart = [0.1 0.1]\n");
        assert!(e.starts_with("bad.toml:2:"), "{e}");
        assert!(!e.contains("found at"), "{e}");
    }
}

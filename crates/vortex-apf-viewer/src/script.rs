//! Scripts of timed input for `view --script`: one event per line, positions in world units so a
//! script does not depend on the window's size or layout.
//!
//! ```text
//! # milliseconds  event  arguments
//! 0     move 120 200
//! 100   press            # add `mod` for Ctrl held
//! 150   release
//! 200   drag 200 200 230 260   # press at A, move in steps, release at B
//! 400   key m
//! 500   wheel 2
//! ```

use glam::DVec2;

#[derive(Debug, Clone, PartialEq)]
pub enum Action {
    Move(DVec2),
    Press { modifier: bool },
    Release,
    Drag { from: DVec2, to: DVec2 },
    Key(char),
    Delete,
    Escape,
    Wheel(f64),
}

#[derive(Debug, Clone, PartialEq)]
pub struct TimedAction {
    pub at_ms: u64,
    pub action: Action,
}

#[derive(Debug, thiserror::Error)]
#[error("{source_name}:{line}: {message}")]
pub struct ScriptError {
    pub source_name: String,
    pub line: usize,
    pub message: String,
}

/// Parses a script; events are returned in file order, which must also be time order.
///
/// This walks the lines and owns the error's place (source and line number); the helpers below
/// read one line's parts and answer with just the message, so each reads on its own.
pub fn parse(text: &str, source_name: &str) -> Result<Vec<TimedAction>, ScriptError> {
    let mut actions: Vec<TimedAction> = Vec::new();
    for (index, raw) in text.lines().enumerate() {
        let fail = |message: String| ScriptError {
            source_name: source_name.to_string(),
            line: index + 1,
            message,
        };
        let line = raw.split('#').next().unwrap_or("").trim();
        if line.is_empty() {
            continue;
        }
        let words: Vec<&str> = line.split_whitespace().collect();
        let last_time = actions.last().map_or(0, |previous| previous.at_ms);
        let at_ms = parse_time(words[0], last_time).map_err(fail)?;
        let event = *words
            .get(1)
            .ok_or_else(|| fail("missing the event after the time".into()))?;
        let action = parse_action(event, &words[2..]).map_err(fail)?;
        actions.push(TimedAction { at_ms, action });
    }
    Ok(actions)
}

/// A line's leading time in milliseconds, which may not come before the previous event's
/// `last_time`: a script plays in file order, so an earlier time could not be honoured.
fn parse_time(word: &str, last_time: u64) -> Result<u64, String> {
    let at_ms: u64 = word
        .parse()
        .map_err(|_| format!("`{word}` is not a time in milliseconds"))?;
    if at_ms < last_time {
        return Err(format!(
            "time {at_ms} ms comes before the previous event's {last_time} ms"
        ));
    }
    Ok(at_ms)
}

/// One event from its name and the words after it; the error names what the event takes.
fn parse_action(event: &str, args: &[&str]) -> Result<Action, String> {
    let action = match event {
        "move" => {
            let v = numbers(event, args, 2)?;
            Action::Move(DVec2::new(v[0], v[1]))
        }
        "press" => match args {
            [] => Action::Press { modifier: false },
            ["mod"] => Action::Press { modifier: true },
            _ => return Err("`press` takes nothing or `mod`".into()),
        },
        "release" => {
            numbers(event, args, 0)?;
            Action::Release
        }
        "drag" => {
            let v = numbers(event, args, 4)?;
            Action::Drag {
                from: DVec2::new(v[0], v[1]),
                to: DVec2::new(v[2], v[3]),
            }
        }
        "wheel" => Action::Wheel(numbers(event, args, 1)?[0]),
        "key" => parse_key(args)?,
        other => {
            return Err(format!(
                "unknown event `{other}` (expected move, press, release, drag, key or wheel)"
            ))
        }
    };
    Ok(action)
}

/// `key`'s argument: one character, or the name of a key that has no character of its own.
fn parse_key(args: &[&str]) -> Result<Action, String> {
    match args {
        ["delete"] => Ok(Action::Delete),
        ["escape"] => Ok(Action::Escape),
        [k] if k.chars().count() == 1 => Ok(Action::Key(k.chars().next().expect("one char"))),
        _ => Err("`key` takes one character, `delete` or `escape`".into()),
    }
}

/// Exactly `count` finite numbers for `event`; NaN and infinities are refused, as no position or
/// wheel step can be one.
fn numbers(event: &str, args: &[&str], count: usize) -> Result<Vec<f64>, String> {
    if args.len() != count {
        return Err(format!(
            "`{event}` takes {count} numbers, got {}",
            args.len()
        ));
    }
    args.iter()
        .map(|a| {
            a.parse::<f64>()
                .ok()
                .filter(|v| v.is_finite())
                .ok_or_else(|| format!("`{a}` is not a number"))
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_every_event_and_names_bad_lines() {
        let script = "0 move 1 2\n10 press mod # note\n\n20 release\n30 drag 1 2 3 4\n40 key m\n50 key delete\n60 wheel -1.5\n";
        let actions = parse(script, "s.txt").unwrap();
        assert_eq!(actions.len(), 7);
        assert_eq!(actions[1].action, Action::Press { modifier: true });
        assert_eq!(
            actions[3].action,
            Action::Drag {
                from: DVec2::new(1.0, 2.0),
                to: DVec2::new(3.0, 4.0)
            }
        );
        assert_eq!(actions[6].action, Action::Wheel(-1.5));

        let err = parse("0 move 1 2\n5 jump 3\n", "s.txt")
            .unwrap_err()
            .to_string();
        assert!(err.starts_with("s.txt:2: unknown event `jump`"), "{err}");
        let err = parse("10 key m\n5 key d\n", "s.txt")
            .unwrap_err()
            .to_string();
        assert!(err.contains("s.txt:2") && err.contains("before"), "{err}");
        assert!(parse("0 move 1 nan\n", "s").is_err());
    }
}

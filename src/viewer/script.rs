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
pub fn parse(text: &str, source_name: &str) -> Result<Vec<TimedAction>, ScriptError> {
    let mut actions = Vec::new();
    let mut last_time = 0;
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
        let at_ms: u64 = words[0]
            .parse()
            .map_err(|_| fail(format!("`{}` is not a time in milliseconds", words[0])))?;
        if at_ms < last_time {
            return Err(fail(format!(
                "time {at_ms} ms comes before the previous event's {last_time} ms"
            )));
        }
        last_time = at_ms;
        let event = *words
            .get(1)
            .ok_or_else(|| fail("missing the event after the time".into()))?;
        let args = &words[2..];
        let numbers = |count: usize| -> Result<Vec<f64>, ScriptError> {
            if args.len() != count {
                return Err(fail(format!(
                    "`{event}` takes {count} numbers, got {}",
                    args.len()
                )));
            }
            args.iter()
                .map(|a| {
                    a.parse::<f64>()
                        .ok()
                        .filter(|v| v.is_finite())
                        .ok_or_else(|| fail(format!("`{a}` is not a number")))
                })
                .collect()
        };
        let action = match event {
            "move" => {
                let v = numbers(2)?;
                Action::Move(DVec2::new(v[0], v[1]))
            }
            "press" => match args {
                [] => Action::Press { modifier: false },
                ["mod"] => Action::Press { modifier: true },
                _ => return Err(fail("`press` takes nothing or `mod`".into())),
            },
            "release" => {
                numbers(0)?;
                Action::Release
            }
            "drag" => {
                let v = numbers(4)?;
                Action::Drag {
                    from: DVec2::new(v[0], v[1]),
                    to: DVec2::new(v[2], v[3]),
                }
            }
            "wheel" => Action::Wheel(numbers(1)?[0]),
            "key" => match args {
                ["delete"] => Action::Delete,
                ["escape"] => Action::Escape,
                [k] if k.chars().count() == 1 => Action::Key(k.chars().next().expect("one char")),
                _ => {
                    return Err(fail(
                        "`key` takes one character, `delete` or `escape`".into(),
                    ))
                }
            },
            other => {
                return Err(fail(format!(
                    "unknown event `{other}` (expected move, press, release, drag, key or wheel)"
                )))
            }
        };
        actions.push(TimedAction { at_ms, action });
    }
    Ok(actions)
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

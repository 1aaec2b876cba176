//! `--set section.key=value`: assignments applied to a scene's parsed TOML table before the
//! scene is validated.

use super::SceneError;

/// Applies one `section.key=value` (or `key=value` at the top level; `obstacles.N.key` indexes
/// an array, and `robots.key` sets the key in every entry of an array of tables) to the parsed
/// table. The value is read as TOML, and as a plain string if that fails,
/// so `field.mode=vortex` needs no quotes.
pub(super) fn apply_override(table: &mut toml::Table, assignment: &str) -> Result<(), SceneError> {
    let fail = |message: String| SceneError::Override {
        assignment: assignment.to_string(),
        message,
    };
    let (path, value_text) = assignment
        .split_once('=')
        .ok_or_else(|| fail("expected section.key=value".into()))?;
    let value = parse_override_value(value_text.trim());
    let parts: Vec<&str> = path.trim().split('.').collect();
    if parts.iter().any(|p| p.is_empty()) {
        return Err(fail("empty key".into()));
    }
    let (last, parents) = parts.split_last().expect("split yields at least one part");
    let mut node = toml::Value::Table(std::mem::take(table));
    let result = (|| {
        let mut cursor = &mut node;
        for part in parents {
            cursor = match cursor {
                toml::Value::Table(t) => t
                    .entry(part.to_string())
                    .or_insert_with(|| toml::Value::Table(toml::Table::new())),
                toml::Value::Array(a) => {
                    let i: usize = part
                        .parse()
                        .map_err(|_| fail(format!("`{part}` is not an array index")))?;
                    let len = a.len();
                    a.get_mut(i)
                        .ok_or_else(|| fail(format!("index {i} is out of range (length {len})")))?
                }
                _ => return Err(fail(format!("`{part}` is not a section"))),
            };
        }
        match cursor {
            toml::Value::Table(t) => {
                t.insert(last.to_string(), value);
                Ok(())
            }
            // `robots.on_arrival=leave`: a key of an array of tables is set in every entry.
            toml::Value::Array(a) if !a.is_empty() && a.iter().all(toml::Value::is_table) => {
                for entry in a.iter_mut().filter_map(toml::Value::as_table_mut) {
                    entry.insert(last.to_string(), value.clone());
                }
                Ok(())
            }
            _ => Err(fail(format!(
                "cannot set `{last}` inside a value that is not a section"
            ))),
        }
    })();
    if let toml::Value::Table(t) = node {
        *table = t;
    }
    result
}

fn parse_override_value(text: &str) -> toml::Value {
    let wrapped = format!("v = {text}");
    match toml::from_str::<toml::Table>(&wrapped) {
        Ok(mut t) => t
            .remove("v")
            .unwrap_or(toml::Value::String(text.to_string())),
        Err(_) => toml::Value::String(text.to_string()),
    }
}

#[cfg(test)]
mod tests {
    use crate::scene::{builtin_text, FieldMode, Scene, Shape};

    #[test]
    fn overrides_change_keys() {
        let s = Scene::from_toml_str(
            builtin_text("sarog").unwrap(),
            "t",
            &[
                "gains.rho0=40".into(),
                "field.mode=conventional".into(),
                "obstacles.1.radius=5".into(),
            ],
        )
        .unwrap();
        assert_eq!(s.gains.rho0, 40.0);
        assert_eq!(s.field.mode, FieldMode::Conventional);
        assert!(matches!(s.obstacles[1].shape, Shape::Circle { radius, .. } if radius == 5.0));
    }
}

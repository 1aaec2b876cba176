//! The names the model registers (modes, directions, outcomes, built-in scenes), for Python to
//! list and check against, and the parsing of one name with the CLI's message. Modes come from
//! `FieldMode::ALL`, so a mode added to the model is accepted here with no edit.

use pyo3::prelude::*;
use vortex_apf_model::scene::{Direction, FieldMode, BUILTIN_SCENES};
use vortex_apf_model::Outcome;

use crate::errors::bad_input;

/// Every direction, in the CLI's order.
const DIRECTIONS: [Direction; 3] = [Direction::Cw, Direction::Ccw, Direction::Auto];

/// `a, b or c`, as the CLI's messages list choices.
fn choices(names: &[&str]) -> String {
    match names.split_last() {
        Some((last, rest)) if !rest.is_empty() => format!("{} or {last}", rest.join(", ")),
        Some((last, _)) => last.to_string(),
        None => String::new(),
    }
}

pub fn parse_mode(name: &str) -> PyResult<FieldMode> {
    FieldMode::parse(name).ok_or_else(|| {
        let known: Vec<&str> = FieldMode::ALL.iter().map(|m| m.name()).collect();
        bad_input(format!(
            "unknown mode `{name}` (expected {})",
            choices(&known)
        ))
    })
}

pub fn parse_direction(name: &str) -> PyResult<Direction> {
    DIRECTIONS
        .into_iter()
        .find(|d| d.name() == name)
        .ok_or_else(|| {
            let known: Vec<&str> = DIRECTIONS.iter().map(|d| d.name()).collect();
            bad_input(format!(
                "unknown direction `{name}` (expected {})",
                choices(&known)
            ))
        })
}

/// The field modes the model knows, in its order.
#[pyfunction]
pub fn mode_names() -> Vec<&'static str> {
    FieldMode::ALL.iter().map(|m| m.name()).collect()
}

/// The vortex directions.
#[pyfunction]
pub fn direction_names() -> Vec<&'static str> {
    DIRECTIONS.iter().map(|d| d.name()).collect()
}

/// The planner's outcomes; a basin map's code for each is its index here.
#[pyfunction]
pub fn outcome_names() -> Vec<&'static str> {
    Outcome::ALL.iter().map(|o| o.name()).collect()
}

/// The built-in scenes' names.
#[pyfunction]
pub fn builtin_scene_names() -> Vec<&'static str> {
    BUILTIN_SCENES.iter().map(|(name, _)| *name).collect()
}

//! `plan`: trace one path and report how it ended.

use std::io::Write;

use anyhow::Result;
use clap::Args;
use vortex_apf_model::planner::{self, PlanResult};
use vortex_apf_model::scene::{Direction, FieldMode, Scene};

use super::{load_scene, GlobalArgs};

#[derive(Args)]
pub struct PlanArgs {
    /// Field mode: conventional, vortex, hybrid or harmonic (default: the scene's `field.mode`).
    #[arg(long, value_parser = parse_mode)]
    mode: Option<FieldMode>,
    /// Vortex direction (default: the scene's `field.direction`).
    #[arg(long, value_parser = parse_direction)]
    direction: Option<Direction>,
    /// Print one JSON object instead of the readable summary.
    #[arg(long)]
    json: bool,
}

fn parse_mode(s: &str) -> Result<FieldMode, String> {
    let known: Vec<&str> = FieldMode::ALL.iter().map(|m| m.name()).collect();
    FieldMode::parse(s)
        .ok_or_else(|| format!("unknown mode `{s}` (expected one of {})", known.join(", ")))
}

fn parse_direction(s: &str) -> Result<Direction, String> {
    [Direction::Cw, Direction::Ccw, Direction::Auto]
        .into_iter()
        .find(|d| d.name() == s)
        .ok_or_else(|| format!("unknown direction `{s}` (expected cw, ccw or auto)"))
}

pub fn run(global: &GlobalArgs, args: PlanArgs) -> Result<()> {
    let mut scene = load_scene(global)?;
    if let Some(mode) = args.mode {
        scene.field.mode = mode;
    }
    if let Some(direction) = args.direction {
        scene.field.direction = direction;
    }
    let result = planner::plan(&scene);
    let mut out = std::io::stdout().lock();
    if args.json {
        let mut value = serde_json::to_value(&result)?;
        value["scene"] = serde_json::Value::String(scene.name.clone());
        serde_json::to_writer_pretty(&mut out, &value)?;
        writeln!(out)?;
    } else {
        write_summary(&mut out, &scene, &result)?;
    }
    Ok(())
}

/// Obstacles the summary lists by clearance; `--json` keeps every one.
const CLOSEST_LISTED: usize = 5;

fn write_summary(out: &mut impl Write, scene: &Scene, r: &PlanResult) -> std::io::Result<()> {
    writeln!(
        out,
        "scene {}: mode {}, direction {}",
        scene.name, r.mode, r.direction
    )?;
    write!(
        out,
        "outcome: {} after {} iterations",
        r.outcome.name(),
        r.iterations
    )?;
    if let Some(trap) = &r.trap {
        let turning = if trap.spirals { ", spiralling" } else { "" };
        write!(
            out,
            " ({}{turning} at ({:.2}, {:.2}))",
            trap.kind.name(),
            trap.position.x,
            trap.position.y
        )?;
    }
    if let Some(i) = r.collided_with {
        write!(out, " (hit obstacle {i})")?;
    }
    writeln!(out)?;
    writeln!(
        out,
        "path length {:.2}, distance to goal {:.2}, turning {:.2} rad",
        r.path_length, r.distance_to_goal, r.turning
    )?;
    let count = r.min_clearance.len();
    if count > 0 {
        let closest: Vec<String> = r
            .closest(CLOSEST_LISTED)
            .iter()
            .map(|(i, c)| format!("#{i} {c:.2}"))
            .collect();
        let which = if count <= CLOSEST_LISTED {
            format!("all {count} obstacles")
        } else {
            format!("the {CLOSEST_LISTED} nearest of {count} obstacles")
        };
        writeln!(out, "closest approaches ({which}): {}", closest.join(", "))?;
    }
    match r.map_clearance {
        Some(c) => writeln!(out, "closest to a blocked map cell: {c:.3}"),
        None if scene.map.is_some() => {
            writeln!(out, "never within rho0 of a blocked map cell")
        }
        None => Ok(()),
    }
}

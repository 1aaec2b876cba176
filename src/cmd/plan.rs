//! `plan`: trace one path and report how it ended (every robot's, for a scene with several).

use std::io::Write;

use anyhow::Result;
use clap::Args;
use vortex_apf_model::planner::{self, PlanResult, Timing};
use vortex_apf_model::scene::{listed, Direction, Escape, FieldMode, Scene};

use super::{load_scene, GlobalArgs};

#[derive(Args)]
pub struct PlanArgs {
    /// Field mode: conventional, vortex, hybrid or harmonic (default: the scene's `field.mode`);
    /// in a scene with several robots, every robot's.
    #[arg(long, value_parser = parse_mode)]
    mode: Option<FieldMode>,
    /// Vortex direction (default: the scene's `field.direction`).
    #[arg(long, value_parser = parse_direction)]
    direction: Option<Direction>,
    /// What the planner does on a trap: none, random-walk (walks of `planner.walk_steps`
    /// steps, at most `planner.walk_tries`, seeded by `planner.seed`) or guided (the attraction
    /// pulls `planner.lookahead` ahead along an A* path). Default: the scene's `planner.escape`.
    #[arg(long, value_parser = parse_escape)]
    escape: Option<Escape>,
    /// Print one JSON object instead of the readable summary.
    #[arg(long)]
    json: bool,
}

fn parse_mode(s: &str) -> Result<FieldMode, String> {
    FieldMode::parse(s).ok_or_else(|| {
        format!(
            "unknown mode `{s}` (expected {})",
            FieldMode::names_listed()
        )
    })
}

fn parse_direction(s: &str) -> Result<Direction, String> {
    Direction::parse(s).ok_or_else(|| {
        let names = listed(&Direction::ALL.map(Direction::name));
        format!("unknown direction `{s}` (expected {names})")
    })
}

fn parse_escape(s: &str) -> Result<Escape, String> {
    Escape::parse(s)
        .ok_or_else(|| format!("unknown escape `{s}` (expected {})", Escape::names_listed()))
}

pub fn run(global: &GlobalArgs, args: PlanArgs) -> Result<()> {
    let mut scene = load_scene(global)?;
    if let Some(escape) = args.escape {
        scene.planner.escape = escape;
    }
    if let Some(mode) = args.mode {
        super::check_modes(global, &scene, &[mode])?;
        scene.field.mode = mode;
    } else if args.escape.is_some() {
        super::check_modes(global, &scene, &[scene.field.mode])?;
    }
    if let Some(swarm) = &scene.swarm {
        return super::plan_swarm::run(global, &scene, swarm, args.json);
    }
    if scene.crowd.is_some() {
        let runs = super::plan_crowd::variants(&scene, args.mode, args.direction);
        return super::plan_crowd::run(&scene, runs, args.json);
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
        "scene {}: mode {}, direction {}, escape {}",
        scene.name, r.mode, r.direction, r.escape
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
    match r.escape {
        Escape::None => {}
        Escape::RandomWalk => writeln!(out, "random walks taken: {}", r.escapes)?,
        Escape::Guided if r.escapes == 0 => writeln!(
            out,
            "no A* guide (the goal's cell is blocked): plain attraction"
        )?,
        Escape::Guided => writeln!(out, "guided along the A* path")?,
    }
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
        Some(c) => writeln!(out, "closest to a blocked map cell: {c:.3}")?,
        None if scene.map.is_some() => writeln!(out, "never within rho0 of a blocked map cell")?,
        None => {}
    }
    match &r.timing {
        Some(timing) => write_timing(out, timing),
        None => Ok(()),
    }
}

/// A moving scene's clock: when the run started and arrived, and its closest approach.
fn write_timing(out: &mut impl Write, timing: &Timing) -> std::io::Result<()> {
    let arrival = match timing.arrival_time {
        Some(t) => format!("arrived at t = {t:.2} s"),
        None => "did not arrive".into(),
    };
    writeln!(
        out,
        "in time: started at t = {:.2} s, {:.3} s an iteration, {arrival}",
        timing.start_time, timing.step_time
    )?;
    if let (Some(c), Some(t)) = (timing.clearance, timing.min_clearance_time) {
        writeln!(out, "closest to any body: {c:.3} at t = {t:.2} s")?;
    }
    match &timing.drive {
        Some(d) => writeln!(
            out,
            "unicycle: largest turn rate {:.3} rad/s, acceleration {:.3}, angular acceleration \
             {:.3} rad/s²",
            d.max_turn_rate, d.max_acceleration, d.max_angular_acceleration
        ),
        None => Ok(()),
    }
}

//! `plan` on a scene with `[[robots]]`: every robot planned together, once as the scene is
//! written and once with plain repulsion for every robot, so the deadlock the vortex fixes is
//! in view (or once, in the mode `--mode` names).

use std::io::Write;

use anyhow::Result;
use vortex_apf_model::planner::{self, CrowdReport, Hit, RobotReport};
use vortex_apf_model::scene::{Direction, FieldMode, Scene};

/// The runs `plan` makes of a crowd scene: `(name, scene)` pairs.
pub fn variants(
    scene: &Scene,
    mode: Option<FieldMode>,
    direction: Option<Direction>,
) -> Vec<(String, Scene)> {
    if let Some(mode) = mode {
        return vec![(
            mode.name().to_string(),
            scene.clone().with_every_robot_in(mode, direction),
        )];
    }
    let written = match direction {
        Some(direction) => scene.clone().with_every_robot_turning(direction),
        None => scene.clone(),
    };
    let mut runs = vec![("scene".to_string(), written)];
    let crowd = scene.crowd.as_ref().expect("a crowd scene");
    if crowd
        .robots
        .iter()
        .any(|r| r.mode != FieldMode::Conventional)
    {
        let plain = scene
            .clone()
            .with_every_robot_in(FieldMode::Conventional, None);
        runs.push((FieldMode::Conventional.name().to_string(), plain));
    }
    runs
}

/// Plans every variant and writes the JSON object or the readable summary.
pub fn run(scene: &Scene, runs: Vec<(String, Scene)>, json: bool) -> Result<()> {
    let reports: Vec<CrowdReport> = runs
        .iter()
        .map(|(name, s)| planner::plan_crowd(s).report(s, name))
        .collect();
    let mut out = std::io::stdout().lock();
    if json {
        let value = serde_json::json!({
            "scene": scene.name,
            "robots": scene.crowd.as_ref().map_or(0, |c| c.robots.len()),
            "runs": reports,
        });
        serde_json::to_writer_pretty(&mut out, &value)?;
        writeln!(out)?;
        return Ok(());
    }
    for report in &reports {
        write_summary(&mut out, scene, report)?;
    }
    Ok(())
}

fn write_summary(out: &mut impl Write, scene: &Scene, r: &CrowdReport) -> std::io::Result<()> {
    let n = r.robots.len();
    writeln!(out, "scene {}: {n} robots, run `{}`", scene.name, r.variant)?;
    for robot in &r.robots {
        writeln!(out, "  {}", robot_line(robot))?;
    }
    let makespan = match r.makespan {
        Some(t) => format!("makespan {t:.2} s"),
        None => "not every robot arrived".into(),
    };
    let reached = r.robots.iter().filter(|x| x.arrival.is_some()).count();
    write!(
        out,
        "  reached {reached}/{n}, collisions {}, deadlocks {}, {makespan}, arrival sum {:.2} s",
        r.collisions, r.deadlocks, r.arrival_sum
    )?;
    if let (Some(d), Some(t)) = (r.least_separation, r.least_separation_time) {
        write!(out, ", least separation {d:.3} at t = {t:.2} s")?;
    }
    writeln!(out)
}

fn robot_line(r: &RobotReport) -> String {
    let how = match (r.arrival, r.hit) {
        (Some(t), _) => format!("reached at t = {t:.2} s"),
        (None, Some(Hit::Robot(j))) => format!("collided with robot {j}"),
        (None, Some(Hit::Body(i))) => format!("collided with obstacle {i}"),
        (None, None) => format!("{} after {} iterations", r.outcome.name(), r.iterations),
    };
    let end = r.path.last().expect("a path holds its start");
    format!(
        "robot {} ({} {}): {how}, length {:.2}, ends at ({:.2}, {:.2})",
        r.robot,
        r.mode.name(),
        r.direction.name(),
        r.length,
        end[0],
        end[1]
    )
}

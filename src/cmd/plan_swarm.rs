//! `plan` on a scene with `[swarm]`: the swarm stepped until every robot has arrived or the
//! iterations run out, checked every [`CHECK_EVERY`] steps, on the evaluator `--backend` picks.

use std::io::Write;
use std::time::Instant;

use anyhow::Result;
use vortex_apf_model::scene::{Scene, SceneSwarm};
use vortex_apf_model::swarm::SwarmRule;

use super::{open_evaluator, GlobalArgs};

/// Steps between two looks at the swarm (how many arrived, how close two robots are): a look
/// reads the robots back from the GPU.
const CHECK_EVERY: usize = 100;

/// What a swarm's run came to.
struct SwarmRun {
    scene: String,
    robots: usize,
    mode: &'static str,
    direction: &'static str,
    steps: usize,
    /// Simulated seconds: steps × planner.step / planner.speed.
    seconds: f64,
    arrived: usize,
    /// The least surface distance between two robots at the checks (negative: overlapping).
    least_separation: Option<f64>,
    checked_every: usize,
    steps_per_second: f64,
    evaluated_on: String,
}

pub fn run(global: &GlobalArgs, scene: &Scene, swarm: &SceneSwarm, json: bool) -> Result<()> {
    let rule = SwarmRule::from_scene(scene, swarm.radius).map_err(super::UsageError)?;
    let evaluator = open_evaluator(global)?;
    let mut robots = swarm.generate();
    let (mut steps, mut least) = (0, rule_report_gap(&robots, &rule));
    let started = Instant::now();
    while steps < scene.planner.max_iterations && robots.arrived_count() < robots.len() {
        let batch = CHECK_EVERY.min(scene.planner.max_iterations - steps);
        robots = evaluator.swarm(&robots, &rule, batch)?;
        steps += batch;
        least = min_option(least, rule_report_gap(&robots, &rule));
    }
    let elapsed = started.elapsed().as_secs_f64();
    let on = match evaluator.on_gpu() {
        true => "the GPU's swarm kernel (f32)".to_string(),
        false => "the CPU (f64)".to_string(),
    };
    let run = SwarmRun {
        scene: scene.name.clone(),
        robots: robots.len(),
        mode: scene.field.mode.name(),
        direction: scene.field.direction.name(),
        steps,
        seconds: steps as f64 * scene.planner.step / scene.planner.speed,
        arrived: robots.arrived_count(),
        least_separation: least,
        checked_every: CHECK_EVERY,
        steps_per_second: steps as f64 / elapsed.max(1e-9),
        evaluated_on: on,
    };
    let mut out = std::io::stdout().lock();
    if json {
        serde_json::to_writer_pretty(&mut out, &run.to_json())?;
        return Ok(writeln!(out)?);
    }
    write_summary(&mut out, &run)
}

impl SwarmRun {
    /// What `plan --json` prints for a swarm.
    fn to_json(&self) -> serde_json::Value {
        serde_json::json!({
            "scene": self.scene,
            "robots": self.robots,
            "mode": self.mode,
            "direction": self.direction,
            "steps": self.steps,
            "seconds": self.seconds,
            "arrived": self.arrived,
            "least_separation": self.least_separation,
            "checked_every": self.checked_every,
            "steps_per_second": self.steps_per_second,
            "evaluated_on": self.evaluated_on,
        })
    }
}

fn rule_report_gap(robots: &vortex_apf_model::swarm::Swarm, rule: &SwarmRule) -> Option<f64> {
    robots.report(rule).min_separation
}

fn min_option(a: Option<f64>, b: Option<f64>) -> Option<f64> {
    match (a, b) {
        (Some(a), Some(b)) => Some(a.min(b)),
        (a, b) => a.or(b),
    }
}

fn write_summary(out: &mut impl Write, r: &SwarmRun) -> Result<()> {
    writeln!(
        out,
        "scene {}: a swarm of {} robots, mode {}, direction {}",
        r.scene, r.robots, r.mode, r.direction
    )?;
    writeln!(
        out,
        "arrived {}/{} after {} steps ({:.2} s simulated)",
        r.arrived, r.robots, r.steps, r.seconds
    )?;
    if let Some(gap) = r.least_separation {
        writeln!(
            out,
            "least separation {gap:.3} (surface to surface, looked at every {} steps)",
            r.checked_every
        )?;
    }
    writeln!(
        out,
        "{:.1} steps/s on {}",
        r.steps_per_second, r.evaluated_on
    )?;
    Ok(())
}

//! A scene with several robots in the viewer: how long its run lasts on the clock, every robot
//! as far as it has got at the time shown, and the run's figures for the outcome box.

use vortex_apf_model::grid::FieldGrid;
use vortex_apf_model::planner::{CrowdPlan, RobotOutcome, RobotPlan};
use vortex_apf_model::scene::{Crowd, Scene};
use vortex_apf_render::figure::FieldFigure;
use vortex_apf_render::Style;

use crate::overlays::crowd_figure;

/// Seconds the clock stays on the run's last instant before it starts again.
pub const HOLD_AT_END: f64 = 1.0;

/// How long the run lasts: every iteration is one shared period.
pub fn duration(run: &CrowdPlan) -> f64 {
    run.iterations as f64 * run.step_time
}

/// The run with every robot's path cut at time `t` (each ends where that robot is then).
pub fn until(run: &CrowdPlan, t: f64) -> CrowdPlan {
    CrowdPlan {
        robots: run
            .robots
            .iter()
            .map(|r| RobotPlan {
                plan: r.plan.until(t),
                ..r.clone()
            })
            .collect(),
        ..run.clone()
    }
}

/// The figure of `shown` (the run cut at the time shown, [`until`]) over `grid`: every robot as
/// far as it has got, a robot still on its way labelled so rather than with its outcome.
pub fn figure_now<'a>(
    grid: &'a FieldGrid,
    view: &'a Scene,
    (crowd, run, shown): (&Crowd, &CrowdPlan, &CrowdPlan),
    style: &Style,
) -> FieldFigure<'a> {
    let mut figure = crowd_figure(grid, view, (crowd, shown), style);
    let robots = run.robots.iter().zip(&shown.robots);
    for (i, (path, (whole, now))) in figure.paths.iter_mut().zip(robots).enumerate() {
        if now.plan.path.len() < whole.plan.path.len() {
            path.label = format!("robot {i}: on its way");
        }
    }
    figure
}

/// The run's figures, two lines: how many robots reached their goals, collided and stopped
/// in a deadlock, and when the last one arrived.
pub fn describe(run: &CrowdPlan) -> [String; 2] {
    let n = run.robots.len();
    let makespan = run.makespan().map_or("–".into(), |m| format!("{m:.1} s"));
    let separation = run
        .least_separation
        .map_or("–".into(), |(d, t)| format!("{d:.1} at {t:.1} s"));
    [
        format!(
            "{n} robots: reached {}/{n}   collisions {}   deadlocks {}   trapped {}",
            run.count(RobotOutcome::Reached),
            run.count(RobotOutcome::Collided),
            run.count(RobotOutcome::Deadlock),
            run.count(RobotOutcome::Trapped),
        ),
        format!(
            "makespan {makespan}   least separation {separation}   {} steps",
            run.iterations
        ),
    ]
}

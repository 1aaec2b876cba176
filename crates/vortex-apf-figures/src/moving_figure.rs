//! The `moving` figure and the report's section on moving obstacles: the built-in `crossing`
//! (a disc crossing the robot's line, timed to meet it) at four instants, the field of each
//! instant with every mode's path so far, and a table of how each mode's run went in time.

use std::fmt::Write as _;

use image::RgbaImage;

use crate::options::FigureOptions;
use crate::painter::Painter;
use crate::study::{SceneVariants, Study};
use vortex_apf_model::planner::{self, PlanResult};
use vortex_apf_model::scene::{Direction, FieldMode, Scene};
use vortex_apf_render::panels::side_by_side;
use vortex_apf_render::RenderError;
use vortex_apf_viewer::overlays::{plan_label, scene_figure};

/// The built-in moving scene the figure shows, whatever scene the rest of the set is drawn for.
pub const MOVING_SCENE: &str = "crossing";

/// The set-ups compared: plain repulsion, the vortex and both together, `auto` turning.
const SETUPS: [(FieldMode, Direction); 3] = [
    (FieldMode::Conventional, Direction::Auto),
    (FieldMode::Vortex, Direction::Auto),
    (FieldMode::Hybrid, Direction::Auto),
];

/// The instants drawn, as shares of the first arrival (or of the longest run when none
/// arrives): the start, the approach, about when the disc crosses, and after it.
const INSTANTS: [f64; 4] = [0.0, 1.0 / 3.0, 0.5, 0.75];

/// The scene and every set-up's run in it.
pub struct MovingRuns {
    pub scene: Scene,
    pub plans: Vec<PlanResult>,
}

impl MovingRuns {
    pub fn new() -> MovingRuns {
        let scene = Scene::builtin(MOVING_SCENE).expect("the built-in moving scene is valid");
        let plans = SETUPS
            .iter()
            .map(|&(mode, direction)| planner::plan(&scene.with_setup(mode, direction)))
            .collect();
        MovingRuns { scene, plans }
    }

    /// The scene times the panels show.
    pub fn instants(&self) -> [f64; 4] {
        let t0 = self.scene.time;
        let arrivals = self
            .plans
            .iter()
            .filter_map(|p| p.timing.as_ref()?.arrival_time);
        let span = arrivals
            .reduce(f64::min)
            .map(|t| t - t0)
            .unwrap_or_else(|| {
                let ends = self
                    .plans
                    .iter()
                    .filter_map(|p| p.timing.as_ref()?.times.last());
                ends.copied().fold(0.0, f64::max) - t0
            });
        INSTANTS.map(|share| t0 + share * span)
    }
}

impl Default for MovingRuns {
    fn default() -> Self {
        MovingRuns::new()
    }
}

pub(crate) fn moving(p: &Painter, _: &Study, o: &FigureOptions) -> Result<RgbaImage, RenderError> {
    let runs = MovingRuns::new();
    let size = (o.size.0 / 2, o.size.1 / 2);
    let style = o.lic_style();
    let panels = runs
        .instants()
        .iter()
        .map(|&t| {
            let now = runs.scene.at(t);
            let grid = p.grid(&now, o.grid / 2)?;
            let plans: Vec<PlanResult> = runs.plans.iter().map(|r| r.until(t)).collect();
            let mut fig = scene_figure(&grid, &now, &plans, &style);
            fig.title = format!("t = {t:.1} s");
            p.field(&fig, &style, size)
        })
        .collect::<Result<Vec<_>, _>>()?;
    Ok(side_by_side(&panels))
}

pub(crate) fn moving_caption(_: &Study) -> String {
    let runs = MovingRuns::new();
    let ends: Vec<String> = runs.plans.iter().map(run_words).collect();
    let disc = &runs.scene.obstacles[0];
    format!(
        "The built-in scene `{MOVING_SCENE}`: a disc of radius {} crosses the robot's straight \
         line at {:.0} units a second, timed to meet it; the robot runs at {:.0} units a \
         second. Each panel is the field at one instant with every path so far. {}.",
        disc.extent(),
        disc.motion.velocity(0.0).length(),
        runs.scene.planner.speed,
        ends.join("; ")
    )
}

/// "vortex (auto): reached the goal at t = 16.0 s, 10.4 from the disc at its closest (6.9 s)".
fn run_words(plan: &PlanResult) -> String {
    let label = plan_label(plan);
    let Some(timing) = &plan.timing else {
        return label;
    };
    let arrival = timing
        .arrival_time
        .map_or(String::new(), |t| format!(" at t = {t:.1} s"));
    let closest = match (timing.clearance, timing.min_clearance_time) {
        (Some(c), Some(t)) => format!(", {c:.1} from the disc at its closest ({t:.1} s)"),
        _ => String::new(),
    };
    format!("{label}{arrival}{closest}")
}

/// The report's table of the runs: outcome, arrival, closest approach and when.
pub fn moving_table(page: &mut String, runs: &MovingRuns) {
    page.push_str(
        "<p>A moving obstacle: every set-up planned in time on the built-in scene \
         <code>crossing</code>, each iteration seeing the disc where it is then, each step \
         checked against the disc's sweep.</p>\n<table>\n<tr><th>set-up</th><th>outcome</th>\
         <th>arrival (s)</th><th>closest approach</th><th>when (s)</th></tr>\n",
    );
    let num = |v: Option<f64>, digits: usize| v.map_or("–".into(), |x| format!("{x:.digits$}"));
    for plan in &runs.plans {
        let timing = plan.timing.as_ref();
        let _ = writeln!(
            page,
            "<tr><td>{} ({})</td><td>{}</td><td class=\"n\">{}</td><td class=\"n\">{}</td>\
             <td class=\"n\">{}</td></tr>",
            plan.mode,
            plan.direction,
            plan.outcome.name().replace('_', " "),
            num(timing.and_then(|t| t.arrival_time), 2),
            num(timing.and_then(|t| t.clearance), 2),
            num(timing.and_then(|t| t.min_clearance_time), 2),
        );
    }
    page.push_str("</table>\n");
}

//! The remedies side by side: every way out of local minima the model knows, each run on the
//! built-in scenes that trap conventional APF, as paths, basin maps and one table.
//!
//! [`RemedyStudy`] is computed once per figure set (the paths figure, the basins figure and the
//! report's table read the same runs): for each scene of [`REMEDY_SCENES`] and each variant of
//! [`REMEDIES`], the plan from the scene's start, the basin map, and the median ratio of the
//! reached starts' path lengths to their A* reference. A variant that does not apply to a scene
//! (the navigation function on a polygon or a map) keeps the scene's own one-line reason.

use crate::basins::basin_spec;
use vortex_apf_gpu::evaluator::Evaluator;
use vortex_apf_model::astar::{reference_length, AstarConfig};
use vortex_apf_model::basins::{basins_cpu_walking_on, BasinMap};
use vortex_apf_model::planner::{self, Outcome, PlanResult};
use vortex_apf_model::scene::{Direction, Escape, FieldMode, Scene, Variant};
use vortex_apf_render::RenderError;

/// The built-in scenes the remedies are compared on: the paper's SAROG line, a U-shaped trap, a
/// goal inside an obstacle's influence, and a real map.
pub const REMEDY_SCENES: [&str; 4] = ["sarog", "u-trap", "near-goal", "tb3-world"];

/// Conventional APF as the baseline, the vortex, the two modified potentials, the two escapes
/// (on the conventional field, where they were proposed) and the harmonic reference.
pub const REMEDIES: [Variant; 7] = [
    Variant::plain(FieldMode::Conventional, Direction::Auto),
    Variant::plain(FieldMode::Vortex, Direction::Auto),
    Variant::plain(FieldMode::GeCui, Direction::Auto),
    Variant::plain(FieldMode::Navigation, Direction::Auto),
    Variant {
        mode: FieldMode::Conventional,
        direction: Direction::Auto,
        escape: Escape::RandomWalk,
    },
    Variant {
        mode: FieldMode::Conventional,
        direction: Direction::Auto,
        escape: Escape::Guided,
    },
    Variant::plain(FieldMode::Harmonic, Direction::Auto),
];

/// Basin starts along a scene's longer side: fewer than the paper's basin figure (seven maps a
/// scene, the escapes robot by robot on the CPU), still enough for the failure lines.
pub const REMEDY_BASIN_CELLS: u32 = 120;

/// Basin starts whose path length is compared with an A* path, at most, per scene: an even
/// subsample of the basin map's cells (an A* search each).
const RATIO_STARTS: usize = 256;

/// One variant on one scene.
pub struct RemedyRun {
    pub variant: Variant,
    /// The scene set to the variant.
    pub scene: Scene,
    /// What it did, or why it does not apply to the scene.
    pub result: Result<RemedyResult, String>,
}

pub struct RemedyResult {
    /// From the scene's start.
    pub plan: PlanResult,
    pub basins: BasinMap,
    /// The median over the sampled reached starts of path length / A* length; `None` when none
    /// of them reached.
    pub median_ratio: Option<f64>,
}

impl RemedyResult {
    /// The share of the free basin starts that end in `outcome`.
    pub fn share(&self, outcome: Outcome) -> f64 {
        let index = vortex_apf_model::basins::outcome_index(outcome);
        self.basins.shares()[index]
    }
}

/// Every variant on one scene, in [`REMEDIES`] order.
pub struct RemedyScene {
    pub name: &'static str,
    pub runs: Vec<RemedyRun>,
}

pub struct RemedyStudy {
    pub scenes: Vec<RemedyScene>,
}

impl RemedyStudy {
    /// Runs every remedy on every scene; the basin maps on `evaluator`.
    pub fn new(evaluator: &Evaluator) -> Result<RemedyStudy, RenderError> {
        let scenes = REMEDY_SCENES
            .iter()
            .map(|&name| {
                let scene = Scene::builtin(name).expect("the remedies' scenes are built in");
                remedy_scene(evaluator, name, &scene)
            })
            .collect::<Result<_, _>>()?;
        Ok(RemedyStudy { scenes })
    }
}

fn remedy_scene(
    evaluator: &Evaluator,
    name: &'static str,
    scene: &Scene,
) -> Result<RemedyScene, RenderError> {
    let spec = basin_spec(scene.bounds, REMEDY_BASIN_CELLS)?;
    let starts = ratio_starts(spec.cells());
    let references = reference_lengths(scene, spec, &starts);
    // The maps without an escape that the f64 planner drew and that a random walk of the same
    // variant follows: it goes on from their traps rather than tracing every robot again.
    let mut plain: Vec<(Variant, BasinMap)> = Vec::new();
    let mut runs = Vec::with_capacity(REMEDIES.len());
    for variant in REMEDIES {
        let mut s = scene.clone();
        variant.apply_to(&mut s);
        let result = match s.check_mode(variant.mode, name) {
            Err(e) => Err(e.to_string()),
            Ok(()) => {
                let on_cpu = !evaluator.on_gpu();
                let without_escape = Variant {
                    escape: Escape::None,
                    ..variant
                };
                let walked_from = plain
                    .iter()
                    .find(|(v, _)| variant.escape == Escape::RandomWalk && *v == without_escape);
                let basins = match walked_from {
                    Some((_, map)) => basins_cpu_walking_on(&s, map),
                    None => evaluator.basins(&s, spec)?,
                };
                let walking = Variant {
                    escape: Escape::RandomWalk,
                    ..variant
                };
                if on_cpu && variant.escape == Escape::None && REMEDIES.contains(&walking) {
                    plain.push((variant, basins.clone()));
                }
                let median_ratio = median_ratio(&s, &basins, &starts, &references);
                Ok(RemedyResult {
                    plan: planner::plan(&s),
                    basins,
                    median_ratio,
                })
            }
        };
        runs.push(RemedyRun {
            variant,
            scene: s,
            result,
        });
    }
    Ok(RemedyScene { name, runs })
}

/// An even subsample of a basin map's `cells`, at most [`RATIO_STARTS`] of them.
fn ratio_starts(cells: usize) -> Vec<usize> {
    let stride = cells.div_ceil(RATIO_STARTS).max(1);
    (0..cells).step_by(stride).collect()
}

/// The A* reference length from each of `starts` (basin cells of `spec`) to the goal, at a
/// resolution and margin of 1/200 of the scene's longer side (2 units on the 400-unit scenes,
/// as `sweep` uses); `None` where no path exists.
fn reference_lengths(
    scene: &Scene,
    spec: vortex_apf_model::grid::GridSpec,
    starts: &[usize],
) -> Vec<Option<f64>> {
    let cell = scene.bounds.size().max_element() / 200.0;
    let cfg = AstarConfig {
        resolution: cell,
        margin: cell,
    };
    vortex_apf_model::par::map_slice(starts, |&k| {
        let mut from = scene.clone();
        from.start = spec.position(k as u32 % spec.width, k as u32 / spec.width);
        reference_length(&from, cfg)
    })
}

/// The median of path length over A* length across the sampled starts that reached the goal.
/// Every step is `planner.step` long, so a run's path length is its steps times the step, plus
/// what is left to the goal from where it stopped within the goal's tolerance (the A* path runs
/// to the goal itself). Starts already within the tolerance take no step and are left out.
fn median_ratio(
    scene: &Scene,
    basins: &BasinMap,
    starts: &[usize],
    references: &[Option<f64>],
) -> Option<f64> {
    let ratios = starts
        .iter()
        .zip(references)
        .filter(|&(&k, _)| basins.outcomes[k] == Outcome::Reached && !basins.blocked[k])
        .filter(|&(&k, _)| basins.iterations[k] > 0)
        .filter_map(|(&k, reference)| {
            let length = basins.iterations[k] as f64 * scene.planner.step
                + basins.ends[k].distance(scene.goal);
            reference.filter(|&r| r > 0.0).map(|r| length / r)
        })
        .collect();
    vortex_apf_study::stats::median(ratios)
}

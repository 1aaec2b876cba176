//! The paper's claim, checked: over seeded random scenes, how many stationary points of each
//! field attract a robot (away from the goal), and what share of starts ends trapped.
//!
//! The claim under test (the paper's section on the vortex field): turning the repulsion by 90°
//! leaves no local minimum beside a convex obstacle, so a robot is never caught. A stationary
//! point attracts when both eigenvalues of F_t's Jacobian have negative real parts
//! ([`critical::find`] classifies it as a minimum); the goal is one and is not counted. Basin
//! shares come from a CPU basin map ([`basins::basins_cpu`]): one robot per cell, each run to
//! its end. Convex families are random points, discs and convex polygons, each either sparse
//! (no two influence zones overlap) or dense (they may); the non-convex ones are the built-in
//! `u-trap` and `tb3-world` (a ROS map) scenes.

use glam::DVec2;
use serde::Serialize;
use vortex_apf_model::basins::{self, BasinMap};
use vortex_apf_model::critical::{self, CriticalPoint};
use vortex_apf_model::field::StationaryKind;
use vortex_apf_model::grid::{FieldGrid, GridSpec};
use vortex_apf_model::random_scene::{RandomSceneSpec, ShapeKind};
use vortex_apf_model::rng::Rng;
use vortex_apf_model::scene::Shape;
use vortex_apf_model::{FieldMode, Outcome, Scene};

/// What to run: how many random scenes per family, their seed, the grids, and the modes.
#[derive(Debug, Clone)]
pub struct TrapStudy {
    pub scenes: usize,
    pub seed: u64,
    /// Cells a side of the grid that brackets stationary points.
    pub grid: u32,
    /// Cells a side of the basin map (one robot per cell).
    pub basin_grid: u32,
    pub modes: Vec<FieldMode>,
}

/// One family of scenes in one mode, summed over its scenes.
#[derive(Debug, Clone, Serialize)]
pub struct TrapRow {
    pub family: String,
    pub convex: bool,
    pub mode: String,
    pub scenes: usize,
    /// Scenes with at least one attracting stationary point away from the goal.
    pub scenes_with_trap: usize,
    /// Attracting stationary points away from the goal, over all scenes.
    pub attracting: usize,
    /// Saddles away from the goal, over all scenes (they stop only a robot exactly on them).
    pub saddles: usize,
    /// Mean over scenes of the share of free starts that end trapped.
    pub trapped_share: f64,
}

/// Obstacles per sparse and per dense random scene.
const SPARSE_OBSTACLES: usize = 4;
const DENSE_OBSTACLES: usize = 12;
/// Draws allowed to find a sparse scene before the family is given up as impossible.
const SPARSE_TRIES: usize = 10_000;

/// Stationary points found on a `grid`² grid that attract (minima), and saddles, both away
/// from the goal: within one cell of it a point is the goal itself.
pub fn count_stationary(scene: &Scene, grid: u32) -> (usize, usize) {
    let spec = GridSpec::new(scene.bounds, grid, grid).expect("the study's grid sizes are valid");
    let points = critical::find(scene, &FieldGrid::cpu(scene, spec));
    let cell = spec.cell_size().length();
    let away: Vec<&CriticalPoint> = points
        .iter()
        .filter(|p| DVec2::from(p.position).distance(scene.goal) > cell)
        .collect();
    let count = |kind| away.iter().filter(|p| p.kind == kind).count();
    (
        count(StationaryKind::Minimum),
        count(StationaryKind::Saddle),
    )
}

/// Share of the free starts of a `grid`² basin map that end trapped.
pub fn trapped_share(scene: &Scene, grid: u32) -> f64 {
    let spec = GridSpec::new(scene.bounds, grid, grid).expect("the study's grid sizes are valid");
    let map: BasinMap = basins::basins_cpu(scene, spec);
    map.shares()[basins::outcome_index(Outcome::Trapped)]
}

/// Whether any two obstacles' influence zones overlap, judged on their bounding circles (so a
/// polygon's zone may be taken to overlap when it only nearly does).
pub fn influence_overlaps(scene: &Scene) -> bool {
    let circles: Vec<(DVec2, f64)> = scene
        .obstacles
        .iter()
        .map(|o| {
            let c = o.centroid();
            (c, reach(&o.shape, c) + o.rho0)
        })
        .collect();
    circles.iter().enumerate().any(|(i, a)| {
        circles[i + 1..]
            .iter()
            .any(|b| a.0.distance(b.0) < a.1 + b.1)
    })
}

/// The distance from `c` to the farthest point of a body.
fn reach(shape: &Shape, c: DVec2) -> f64 {
    match shape {
        Shape::Point { center } => center.distance(c),
        Shape::Circle { center, radius } => center.distance(c) + radius,
        Shape::Polygon { vertices, rounding } => {
            let corners = vertices.iter().map(|v| v.distance(c)).fold(0.0, f64::max);
            corners + rounding
        }
    }
}

/// The study's scene families: `(name, convex, scenes)`.
pub fn families(study: &TrapStudy) -> Vec<(String, bool, Vec<Scene>)> {
    let mut out = Vec::new();
    for kind in ShapeKind::ALL {
        for dense in [false, true] {
            let mut rng = Rng::new(study.seed ^ ((kind as u64) << 8) ^ u64::from(dense));
            let n = if dense {
                DENSE_OBSTACLES
            } else {
                SPARSE_OBSTACLES
            };
            let spec = RandomSceneSpec::new(n, vec![kind], false);
            let scenes = (0..study.scenes)
                .filter_map(|_| draw(&spec, dense, &mut rng))
                .collect();
            let overlap = if dense { "may overlap" } else { "apart" };
            out.push((format!("{} ({overlap})", kind.name()), true, scenes));
        }
    }
    for name in ["u-trap", "tb3-world"] {
        let scene = Scene::builtin(name).expect("the built-in scenes are valid");
        out.push((name.to_string(), false, vec![scene]));
    }
    out
}

/// A random scene of `spec`; a sparse one is redrawn until no influence zones overlap.
fn draw(spec: &RandomSceneSpec, dense: bool, rng: &mut Rng) -> Option<Scene> {
    if dense {
        return Some(spec.generate(rng));
    }
    (0..SPARSE_TRIES)
        .map(|_| spec.generate(rng))
        .find(|s| !influence_overlaps(s))
}

/// Runs the study: one row per family and mode, in that order.
pub fn run(study: &TrapStudy) -> Vec<TrapRow> {
    let mut rows = Vec::new();
    for (family, convex, scenes) in families(study) {
        for &mode in &study.modes {
            let mut row = TrapRow {
                family: family.clone(),
                convex,
                mode: mode.name().to_string(),
                scenes: scenes.len(),
                scenes_with_trap: 0,
                attracting: 0,
                saddles: 0,
                trapped_share: 0.0,
            };
            for scene in &scenes {
                let mut scene = scene.clone();
                scene.field.mode = mode;
                let (attracting, saddles) = count_stationary(&scene, study.grid);
                row.scenes_with_trap += usize::from(attracting > 0);
                row.attracting += attracting;
                row.saddles += saddles;
                row.trapped_share += trapped_share(&scene, study.basin_grid);
            }
            row.trapped_share /= scenes.len().max(1) as f64;
            rows.push(row);
        }
    }
    rows
}

/// The rows as a Markdown table, as the README shows them.
pub fn markdown(rows: &[TrapRow]) -> String {
    let mut out = String::from(
        "| scenes | mode | n | with an attracting point | attracting points | saddles | trapped share |\n\
         |---|---|---|---|---|---|---|\n",
    );
    for r in rows {
        out.push_str(&format!(
            "| {} | {} | {} | {} | {} | {} | {:.1}% |\n",
            r.family,
            r.mode,
            r.scenes,
            r.scenes_with_trap,
            r.attracting,
            r.saddles,
            100.0 * r.trapped_share
        ));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_empty_scene_has_nothing_but_the_goal() {
        let mut scene = Scene::default_scene();
        scene.obstacles.clear();
        for mode in [FieldMode::Conventional, FieldMode::Vortex] {
            scene.field.mode = mode;
            assert_eq!(count_stationary(&scene, 64), (0, 0), "{mode}");
            assert_eq!(trapped_share(&scene, 8), 0.0, "{mode}");
        }
    }

    /// The paper's scene in conventional mode: the stall point on the start–goal line is a
    /// saddle (critical.rs pins it), so nothing attracts, yet the robot started on the line stops.
    #[test]
    fn the_paper_scene_has_one_saddle_and_no_attracting_point() {
        let mut scene = Scene::default_scene();
        scene.field.mode = FieldMode::Conventional;
        let (attracting, saddles) = count_stationary(&scene, 256);
        assert_eq!(attracting, 0);
        assert!(saddles >= 1, "{saddles}");
    }

    /// Inside the U, conventional APF has a minimum that catches every robot started there.
    #[test]
    fn the_u_trap_attracts_in_conventional_mode() {
        let mut scene = Scene::builtin("u-trap").unwrap();
        scene.field.mode = FieldMode::Conventional;
        let (attracting, _) = count_stationary(&scene, 128);
        assert!(attracting >= 1, "{attracting}");
        assert!(trapped_share(&scene, 16) > 0.0);
    }

    #[test]
    fn sparse_families_keep_their_influence_zones_apart() {
        let study = TrapStudy {
            scenes: 2,
            seed: 3,
            grid: 32,
            basin_grid: 4,
            modes: vec![FieldMode::Vortex],
        };
        for (name, convex, scenes) in families(&study) {
            if name.ends_with("(apart)") {
                assert_eq!(scenes.len(), 2, "{name}");
                assert!(scenes.iter().all(|s| !influence_overlaps(s)), "{name}");
            }
            assert_eq!(convex, !matches!(name.as_str(), "u-trap" | "tb3-world"));
        }
    }
}

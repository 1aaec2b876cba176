//! Basin maps: a robot started at every cell centre, each run to its outcome, so a map shows from
//! where a method reaches the goal and where it is trapped, orbits or collides.
//!
//! The CPU version here runs the f64 planner itself and is the reference for the GPU version.

use glam::DVec2;

use crate::grid::GridSpec;
use crate::planner::{run_from, walk_on_from, Outcome, RunEnd};
use crate::scene::Scene;

/// Per-cell results, row-major with row index = y index, as every grid in the crate.
#[derive(Debug, Clone, PartialEq)]
pub struct BasinMap {
    pub spec: GridSpec,
    pub outcomes: Vec<Outcome>,
    pub iterations: Vec<u32>,
    pub ends: Vec<DVec2>,
    /// Cells whose centre lies on a blocked cell of the scene's map ([`blocked_starts`]), one
    /// per cell as `outcomes`: no robot can start there, so they are a class of their own,
    /// apart from the outcomes.
    pub blocked: Vec<bool>,
}

impl BasinMap {
    /// Fraction of the free starts (cells not [`BasinMap::blocked`]) ending in each outcome, in
    /// [`Outcome::ALL`] order: they sum to 1 (all 0 when no start is free).
    pub fn shares(&self) -> [f64; Outcome::ALL.len()] {
        let mut counts = [0usize; Outcome::ALL.len()];
        for (o, _) in self.outcomes.iter().zip(&self.blocked).filter(|c| !c.1) {
            counts[outcome_index(*o)] += 1;
        }
        let free = counts.iter().sum::<usize>();
        counts.map(|c| c as f64 / free.max(1) as f64)
    }

    /// Fraction of all cells that are blocked starts.
    pub fn blocked_share(&self) -> f64 {
        let blocked = self.blocked.iter().filter(|&&b| b).count();
        blocked as f64 / self.outcomes.len().max(1) as f64
    }
}

/// Whether each cell centre of `spec` lies on a blocked cell of the scene's map (occupied, and
/// unknown unless the scene counts it free), row-major as a [`BasinMap`]. A robot started there
/// is inside a wall before it moves: that says where the map is, not how a planner fares, so
/// basin maps count those starts apart. All false on a scene without a map.
pub fn blocked_starts(scene: &Scene, spec: GridSpec) -> Vec<bool> {
    let Some(map) = &scene.map else {
        return vec![false; spec.cells()];
    };
    (0..spec.cells())
        .map(|k| {
            let (i, j) = (k as u32 % spec.width, k as u32 / spec.width);
            map.bodies.component_at(spec.position(i, j)).is_some()
        })
        .collect()
}

pub fn outcome_index(o: Outcome) -> usize {
    Outcome::ALL
        .iter()
        .position(|x| *x == o)
        .expect("ALL lists every outcome")
}

/// Plans from every cell centre of `spec` with the scene's mode and direction, on all cores.
/// The obstacles are indexed once for the whole map, and each robot keeps only how its run
/// ended ([`run_from`]), so a step costs the obstacles near the robot.
pub fn basins_cpu(scene: &Scene, spec: GridSpec) -> BasinMap {
    basins_cpu_counted(scene, spec, &|_| {})
}

/// [`basins_cpu`] of a scene that escapes by random walks, from `plain`: the map [`basins_cpu`]
/// drew of the same scene over the same grid without an escape. A walking robot's run is the
/// plain one until its first trap, so only the robots `plain` saw trapped are traced, each from
/// its trap on: the same map for a fraction of the steps where both are drawn.
pub fn basins_cpu_walking_on(scene: &Scene, plain: &BasinMap) -> BasinMap {
    let prepared = crate::planner::Prepared::new(scene);
    traced(plain.spec, plain.blocked.clone(), |index, start| {
        let before = RunEnd {
            outcome: plain.outcomes[index],
            iterations: plain.iterations[index] as usize,
            end: plain.ends[index],
        };
        walk_on_from(&prepared, start, &before)
    })
}

/// [`basins_cpu`], calling `robots_done(n)` as each run of n robots ends (from any thread): a map
/// of a dense scene takes seconds to minutes on the CPU, and a shell can show how far it is.
pub fn basins_cpu_counted(
    scene: &Scene,
    spec: GridSpec,
    robots_done: &(dyn Fn(u64) + Sync),
) -> BasinMap {
    let prepared = crate::planner::Prepared::new(scene);
    traced(spec, blocked_starts(scene, spec), |_, start| {
        let r = run_from(&prepared, start);
        robots_done(1);
        r
    })
}

/// The map of `run(cell, its centre)` over every cell of `spec`, on all cores.
fn traced(
    spec: GridSpec,
    blocked: Vec<bool>,
    run: impl Fn(usize, DVec2) -> RunEnd + Sync + Send,
) -> BasinMap {
    let runs = crate::par::map_indices_uneven(spec.cells(), |index| {
        let (i, j) = (index as u32 % spec.width, index as u32 / spec.width);
        run(index, spec.position(i, j))
    });
    BasinMap {
        spec,
        outcomes: runs.iter().map(|r| r.outcome).collect(),
        iterations: runs.iter().map(|r| r.iterations as u32).collect(),
        ends: runs.iter().map(|r| r.end).collect(),
        blocked,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::random_scene::{RandomSceneSpec, ShapeKind};
    use crate::rng::Rng;
    use crate::scene::{Direction, Escape, FieldMode};

    /// `scene` in conventional mode, without an escape and with random walks of `tries`.
    fn plain_and_walking(scene: &Scene, tries: usize) -> (Scene, Scene) {
        let mut plain = scene.clone();
        plain.field.mode = FieldMode::Conventional;
        plain.field.direction = Direction::Auto;
        plain.planner.escape = Escape::None;
        let mut walking = plain.clone();
        walking.planner.escape = Escape::RandomWalk;
        walking.planner.walk_tries = tries;
        (plain, walking)
    }

    #[test]
    fn walking_on_from_the_plain_map_draws_the_walking_map() {
        let mut scenes: Vec<Scene> = ["sarog", "u-trap", "near-goal", "tb3-world"]
            .iter()
            .map(|name| Scene::builtin(name).unwrap())
            .collect();
        let spec = RandomSceneSpec::new(12, ShapeKind::ALL.to_vec(), false);
        let mut rng = Rng::new(7);
        scenes.extend((0..3).map(|_| spec.generate(&mut rng)));
        let (mut trapped, mut escaped) = (0, 0);
        for scene in &scenes {
            for tries in [0, 1, 10] {
                let (plain, walking) = plain_and_walking(scene, tries);
                let grid = GridSpec::new(scene.bounds, 36, 30).unwrap();
                let before = basins_cpu(&plain, grid);
                let expected = basins_cpu(&walking, grid);
                assert_eq!(
                    basins_cpu_walking_on(&walking, &before),
                    expected,
                    "{} with {tries} walks",
                    scene.name
                );
                trapped += before
                    .outcomes
                    .iter()
                    .filter(|&&o| o == Outcome::Trapped)
                    .count();
                escaped += (before.outcomes.iter().zip(&expected.outcomes))
                    .filter(|(a, b)| a != b)
                    .count();
            }
        }
        // Robots were trapped, and walking changed how some of them ended.
        assert!(
            trapped > 100 && escaped > 50,
            "{trapped} trapped, {escaped} escaped"
        );
    }
}

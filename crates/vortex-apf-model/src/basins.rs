//! Basin maps: a robot started at every cell centre, each run to its outcome, so a map shows from
//! where a method reaches the goal and where it is trapped, orbits or collides.
//!
//! The CPU version here runs the f64 planner itself and is the reference for the GPU version.

use glam::DVec2;

use crate::grid::GridSpec;
use crate::planner::{run_from, Outcome};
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

/// [`basins_cpu`], calling `robots_done(n)` as each run of n robots ends (from any thread): a map
/// of a dense scene takes seconds to minutes on the CPU, and a shell can show how far it is.
pub fn basins_cpu_counted(
    scene: &Scene,
    spec: GridSpec,
    robots_done: &(dyn Fn(u64) + Sync),
) -> BasinMap {
    let prepared = crate::planner::Prepared::new(scene);
    let runs: Vec<(Outcome, u32, DVec2)> = crate::par::map_indices(spec.cells(), |index| {
        let (i, j) = (index as u32 % spec.width, index as u32 / spec.width);
        let r = run_from(&prepared, spec.position(i, j));
        robots_done(1);
        (r.outcome, r.iterations as u32, r.end)
    });
    BasinMap {
        spec,
        outcomes: runs.iter().map(|r| r.0).collect(),
        iterations: runs.iter().map(|r| r.1).collect(),
        ends: runs.iter().map(|r| r.2).collect(),
        blocked: blocked_starts(scene, spec),
    }
}

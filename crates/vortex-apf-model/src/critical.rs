//! Stationary points of F_t from a grid: where the robot stops (minima: traps unless it is the
//! goal), balances (saddles) or is pushed away from (maxima).
//!
//! The grid only says where to look: a square of four neighbouring cell centres in which both
//! components of F_t change sign. Newton's method on the f64 model then finds the point itself,
//! and the real parts of the Jacobian's eigenvalues classify it ([`field::classify`]); the
//! vortex field is not a gradient, so this, not the Hessian of U_t, is what works in every mode.

use glam::DVec2;

use crate::field::{self, StationaryKind};
use crate::grid::FieldGrid;
use crate::obstacle_index::ObstacleIndex;
use crate::scene::Scene;

#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct CriticalPoint {
    pub position: [f64; 2],
    pub kind: StationaryKind,
    /// U_t at the point.
    pub potential: f64,
    /// The flow turns around the point (complex eigenvalues).
    pub spirals: bool,
}

const NEWTON_STEPS: usize = 40;

/// Every stationary point the grid brackets, refined and classified, ordered by position
/// (y, then x) so the list is stable.
pub fn find(scene: &Scene, grid: &FieldGrid) -> Vec<CriticalPoint> {
    let spec = grid.spec;
    let cell = spec.cell_size();
    // Small against a cell, large against f64 rounding of the world's coordinates.
    let h = 1e-3 * cell.min_element();
    // Through the index: the same samples bit for bit, at the cost of the obstacles near each
    // point (a dense scene brackets a square at nearly every obstacle).
    let index = ObstacleIndex::new(scene);
    let force = |q: DVec2| index.evaluate(q).f_t;
    let mut points: Vec<CriticalPoint> = Vec::new();
    for j in 0..spec.height.saturating_sub(1) {
        for i in 0..spec.width.saturating_sub(1) {
            let corners =
                [(i, j), (i + 1, j), (i, j + 1), (i + 1, j + 1)].map(|(a, b)| spec.index(a, b));
            if !changes_sign(&grid.force_x, corners) || !changes_sign(&grid.force_y, corners) {
                continue;
            }
            let lo = spec.position(i, j);
            // A solved field is flat where the solve never reached (walls, unknown cells and
            // regions cut off from the goal): every square there would bracket a "root".
            if index
                .harmonic()
                .is_some_and(|h| !h.reaches(lo + 0.5 * cell))
            {
                continue;
            }
            let scale = corners
                .iter()
                .map(|&k| DVec2::new(grid.force_x[k] as f64, grid.force_y[k] as f64).length())
                .fold(0.0, f64::max);
            // The square grown by a cell on every side: a root found farther away belongs to
            // another square, and a Newton run that leaves it has lost its way.
            let (near_lo, near_hi) = (lo - cell, lo + 2.0 * cell);
            let Some(q) = newton(&force, lo + 0.5 * cell, h, scale, cell) else {
                continue;
            };
            if q.cmplt(near_lo).any() || q.cmpgt(near_hi).any() {
                continue;
            }
            if points
                .iter()
                .any(|p| DVec2::from(p.position).distance(q) < cell.length())
            {
                continue;
            }
            let s = field::classify(field::jacobian(force, q, h));
            points.push(CriticalPoint {
                position: q.to_array(),
                kind: s.kind,
                potential: index.evaluate(q).u_t,
                spirals: s.spirals,
            });
        }
    }
    points.sort_by(|a, b| {
        a.position[1]
            .total_cmp(&b.position[1])
            .then(a.position[0].total_cmp(&b.position[0]))
    });
    points
}

/// Whether the values at the four corners include both signs (a zero counts as either).
fn changes_sign(values: &[f32], corners: [usize; 4]) -> bool {
    let v = corners.map(|k| values[k]);
    v.iter().any(|&x| x <= 0.0) && v.iter().any(|&x| x >= 0.0)
}

/// Newton's method on F(q) = 0 from `q`, each step at most a cell long. Converged when |F| is a
/// negligible part of `scale` (the force around the square); `None` when it does not converge,
/// as at a point obstacle's centre, where F_t flips sign without vanishing.
fn newton(
    force: &impl Fn(DVec2) -> DVec2,
    mut q: DVec2,
    h: f64,
    scale: f64,
    cell: DVec2,
) -> Option<DVec2> {
    let tolerance = 1e-9 * scale.max(f64::MIN_POSITIVE);
    for _ in 0..NEWTON_STEPS {
        let f = force(q);
        if f.length() <= tolerance {
            return Some(q);
        }
        let [[a, b], [c, d]] = field::jacobian(force, q, h);
        let det = a * d - b * c;
        if det == 0.0 || !det.is_finite() {
            return None;
        }
        let step = DVec2::new(-(d * f.x - b * f.y) / det, -(a * f.y - c * f.x) / det);
        let limit = cell.length();
        q += if step.length() > limit {
            step * (limit / step.length())
        } else {
            step
        };
    }
    (force(q).length() <= tolerance * 1e3).then_some(q)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::grid::GridSpec;
    use crate::scene::FieldMode;

    fn critical_points(mode: FieldMode) -> (Scene, Vec<CriticalPoint>) {
        let mut scene = Scene::default_scene();
        scene.field.mode = mode;
        let grid = FieldGrid::cpu(&scene, GridSpec::new(scene.bounds, 256, 256).unwrap());
        let points = find(&scene, &grid);
        (scene, points)
    }

    /// The stall point of the paper's scene: on the start–goal line, on the start side of
    /// obstacle 2, inside its influence.
    fn is_stall_point(scene: &Scene, p: &CriticalPoint) -> bool {
        let q = DVec2::from(p.position);
        let o2 = scene.obstacles[1].centroid();
        let along = (scene.start - o2).normalize();
        let offset = q - o2;
        offset.dot(along) > 0.0
            && offset.perp_dot(along).abs() < 1e-6
            && offset.length() < scene.obstacles[1].rho0
    }

    #[test]
    fn conventional_mode_has_the_stall_point_and_the_goal() {
        let (scene, points) = critical_points(FieldMode::Conventional);
        let stall = points
            .iter()
            .filter(|p| is_stall_point(&scene, p))
            .collect::<Vec<_>>();
        assert_eq!(stall.len(), 1, "{points:?}");
        assert_eq!(stall[0].kind, StationaryKind::Saddle);
        let goal = points
            .iter()
            .find(|p| DVec2::from(p.position).distance(scene.goal) < 1e-6)
            .unwrap_or_else(|| panic!("no critical point at the goal: {points:?}"));
        assert_eq!(goal.kind, StationaryKind::Minimum);
        assert!(goal.potential.abs() < 1e-6);
    }

    #[test]
    fn vortex_mode_has_no_stall_point() {
        let (scene, points) = critical_points(FieldMode::Vortex);
        assert!(
            !points.iter().any(|p| is_stall_point(&scene, p)),
            "{points:?}"
        );
        assert!(points
            .iter()
            .any(|p| DVec2::from(p.position).distance(scene.goal) < 1e-6));
    }
}

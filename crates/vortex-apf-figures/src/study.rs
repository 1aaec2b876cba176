//! What the figures and the report are about, computed once: the scene, the planner's result
//! for every mode and direction, and the variants of the scene that isolate one term of the
//! model (attraction alone, repulsion alone, one obstacle's vortex).

use std::sync::{Mutex, OnceLock};
use std::thread::Scope;

use glam::DVec2;

use crate::remedies::RemedyStudy;
use vortex_apf_gpu::evaluator::{Backend, Evaluator};
use vortex_apf_gpu::GpuContext;
use vortex_apf_render::RenderError;

use vortex_apf_model::planner::{self, PlanResult};
use vortex_apf_model::scene::{Bounds, Direction, FieldMode, Scene};

/// Every planner set-up the report's table lists, in its order.
pub const SETUPS: [(FieldMode, Direction); 8] = [
    (FieldMode::Conventional, Direction::Cw),
    (FieldMode::Vortex, Direction::Cw),
    (FieldMode::Vortex, Direction::Ccw),
    (FieldMode::Vortex, Direction::Auto),
    (FieldMode::Hybrid, Direction::Cw),
    (FieldMode::Hybrid, Direction::Ccw),
    (FieldMode::Hybrid, Direction::Auto),
    (FieldMode::Harmonic, Direction::Auto),
];

/// The set-ups the comparison figure draws: one per way of going round an obstacle, and the
/// harmonic potential as the reference that has no local minimum.
pub const COMPARED: [(FieldMode, Direction); 6] = [
    (FieldMode::Conventional, Direction::Cw),
    (FieldMode::Vortex, Direction::Cw),
    (FieldMode::Vortex, Direction::Ccw),
    (FieldMode::Vortex, Direction::Auto),
    (FieldMode::Hybrid, Direction::Auto),
    (FieldMode::Harmonic, Direction::Auto),
];

pub struct Study {
    pub scene: Scene,
    /// One result per entry of [`SETUPS`], in that order.
    pub plans: Vec<PlanResult>,
    /// The remedies on their own scenes (not this one), run when a figure first needs them.
    pub remedies: OnceLock<RemedyStudy>,
    /// Held while the remedies' study runs, so a second caller waits for it instead of running
    /// it again.
    running_remedies: Mutex<()>,
}

impl Study {
    pub fn new(scene: &Scene) -> Study {
        let plans = SETUPS
            .iter()
            .map(|&(mode, direction)| planner::plan(&scene.with_setup(mode, direction)))
            .collect();
        Study {
            scene: scene.clone(),
            plans,
            remedies: OnceLock::new(),
            running_remedies: Mutex::new(()),
        }
    }

    /// The remedies' study, run on `evaluator` the first time it is asked for; a caller that
    /// finds it running waits for that run.
    pub fn remedies(&self, evaluator: &Evaluator) -> Result<&RemedyStudy, RenderError> {
        if let Some(study) = self.remedies.get() {
            return Ok(study);
        }
        // A run that panicked left nothing behind: the next caller simply runs it again.
        let _running = self
            .running_remedies
            .lock()
            .unwrap_or_else(|poisoned| poisoned.into_inner());
        if let Some(study) = self.remedies.get() {
            return Ok(study);
        }
        let study = RemedyStudy::new(evaluator)?;
        Ok(self.remedies.get_or_init(|| study))
    }

    /// Starts the remedies' study on a thread of `scope`, on an evaluator of its own on `ctx`,
    /// so that it runs while the figures that do not need it are drawn: the study is most of a
    /// figure set's work and parallel, the drawing largely serial. [`Study::remedies`] then
    /// waits for it; should it fail, that call runs it again and reports the error.
    pub fn start_remedies<'scope, 'env>(
        &'env self,
        scope: &'scope Scope<'scope, 'env>,
        ctx: &'env GpuContext,
        backend: Backend,
    ) {
        scope.spawn(move || {
            let evaluator = Evaluator::on(ctx, backend);
            let _ = self.remedies(&evaluator);
        });
    }

    /// The result of one set-up (a mode without vortex ignores the direction).
    pub fn plan(&self, mode: FieldMode, direction: Direction) -> &PlanResult {
        let index = SETUPS
            .iter()
            .position(|&(m, d)| m == mode && (d == direction || !mode.has_vortex()))
            .expect("SETUPS lists every mode and direction");
        &self.plans[index]
    }

    /// The obstacle that blocks the straight way most: nearest the start–goal segment (in the
    /// paper's scene, obstacle 2, which sits on it). `None` without obstacles.
    pub fn blocking_obstacle(&self) -> Option<usize> {
        let (a, b) = (self.scene.start, self.scene.goal);
        let distance = |p: DVec2| {
            let ab = b - a;
            let t = ((p - a).dot(ab) / ab.length_squared().max(f64::MIN_POSITIVE)).clamp(0.0, 1.0);
            p.distance(a + t * ab)
        };
        (0..self.scene.obstacles.len()).min_by(|&i, &j| {
            let di = distance(self.scene.obstacles[i].centroid());
            let dj = distance(self.scene.obstacles[j].centroid());
            di.total_cmp(&dj)
        })
    }
}

/// Variants of a scene that keep one term of the model, so its potential can be drawn alone.
pub trait SceneVariants {
    /// The scene planned with this mode and direction.
    fn with_setup(&self, mode: FieldMode, direction: Direction) -> Scene;
    /// No obstacles: U_t is the attractive potential U_a.
    fn attraction_only(&self) -> Scene;
    /// No attraction (k_a = 0): U_t is the repulsive potential U_r.
    fn repulsion_only(&self) -> Scene;
    /// Obstacle `index` alone, without attraction, in vortex mode turning `direction`, over a
    /// square window around it: F_t is that obstacle's vortex field F_v.
    fn vortex_of(&self, index: usize, direction: Direction) -> Scene;
}

impl SceneVariants for Scene {
    fn with_setup(&self, mode: FieldMode, direction: Direction) -> Scene {
        let mut s = self.clone();
        s.field.mode = mode;
        s.field.direction = direction;
        s
    }

    fn attraction_only(&self) -> Scene {
        let mut s = self.clone();
        s.obstacles.clear();
        s
    }

    fn repulsion_only(&self) -> Scene {
        let mut s = self.clone();
        s.gains.k_a = 0.0;
        s
    }

    fn vortex_of(&self, index: usize, direction: Direction) -> Scene {
        let mut s = self.with_setup(FieldMode::Vortex, direction);
        let obstacle = s.obstacles.swap_remove(index);
        let centre = obstacle.centroid();
        // Room for the whole influence ring and a margin where the field is zero.
        let half = 1.25 * (obstacle.extent() + obstacle.rho0);
        s.bounds = Bounds {
            min: centre - DVec2::splat(half),
            max: centre + DVec2::splat(half),
        };
        s.obstacles = vec![obstacle];
        s.gains.k_a = 0.0;
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use vortex_apf_model::field;

    #[test]
    fn variants_isolate_one_term() {
        let scene = Scene::default_scene();
        let q = DVec2::new(190.0, 215.0);
        let full = field::evaluate(&scene, q);
        assert_eq!(field::evaluate(&scene.attraction_only(), q).u_t, full.u_a);
        assert_eq!(field::evaluate(&scene.repulsion_only(), q).u_t, full.u_r);
        let vortex = scene.vortex_of(1, Direction::Ccw);
        let s = field::evaluate(&vortex, q);
        assert_eq!(s.f_t, s.f_v);
        assert!(s.f_v.length() > 0.0 && vortex.bounds.contains(q));
    }

    #[test]
    fn the_paper_scene_is_blocked_by_obstacle_2() {
        let study = Study::new(&Scene::default_scene());
        assert_eq!(study.blocking_obstacle(), Some(1));
        assert_eq!(study.plans.len(), SETUPS.len());
        let conventional = study.plan(FieldMode::Conventional, Direction::Auto);
        assert_eq!(conventional.mode, FieldMode::Conventional);
        assert_eq!(
            study.plan(FieldMode::Vortex, Direction::Ccw).direction,
            Direction::Ccw
        );
    }
}

//! Massless tracers carried along F_t: each moves along the force's direction at a fixed speed
//! (the force's magnitude spans orders of magnitude, its direction is what shows the flow), so
//! the vortex field's circulation around the obstacles becomes visible motion. They are seeded,
//! and a tracer that reaches the goal, leaves the bounds, enters a body or has lived its span
//! starts again at a fresh random place, so none pile up in a trap.

use std::collections::VecDeque;

use glam::DVec2;

use vortex_apf_model::obstacle_index::ObstacleIndex;
use vortex_apf_model::rng::Rng;

/// The tracers' seed: the same animation every time.
const SEED: u64 = 0x7ace_5eed;
/// Positions kept per tracer for its tail, this frame's included.
const TAIL: usize = 6;
/// A tracer's life, in seconds: drawn between these.
const LIFE: (f64, f64) = (2.0, 4.0);
/// Sub-steps per bounds' longer side: a step never crosses more of the field than this allows.
const STEPS_PER_SIDE: f64 = 400.0;

struct Tracer {
    tail: VecDeque<DVec2>,
    age: f64,
    life: f64,
}

/// The tracers of one animation. Each call is handed the field they move in, as an index over
/// a still scene: the same one every frame, or a moving scene's snapshot of the frame.
pub struct Tracers {
    rng: Rng,
    items: Vec<Tracer>,
}

impl Tracers {
    /// `count` tracers spread over the scene's free space, their ages staggered so that they do
    /// not all start again at once.
    pub fn new(index: &ObstacleIndex, count: usize) -> Tracers {
        let mut tracers = Tracers {
            rng: Rng::new(SEED),
            items: Vec::with_capacity(count),
        };
        for _ in 0..count {
            let mut t = tracers.spawn(index);
            t.age = tracers.rng.range(0.0, t.life);
            tracers.items.push(t);
        }
        tracers
    }

    /// A tracer at a random free place.
    fn spawn(&mut self, index: &ObstacleIndex) -> Tracer {
        let bounds = index.scene().bounds;
        let mut at = bounds.min;
        for _ in 0..32 {
            at = DVec2::new(
                self.rng.range(bounds.min.x, bounds.max.x),
                self.rng.range(bounds.min.y, bounds.max.y),
            );
            if index.obstacle_containing(at).is_none() {
                break;
            }
        }
        Tracer {
            tail: VecDeque::from([at]),
            age: 0.0,
            life: self.rng.range(LIFE.0, LIFE.1),
        }
    }

    /// Moves every tracer `distance` along the field over `dt` seconds, starting again those
    /// that end their run.
    pub fn advance(&mut self, index: &ObstacleIndex, dt: f64, distance: f64) {
        let scene = index.scene();
        let h = scene.bounds.size().max_element() / STEPS_PER_SIDE;
        let steps = (distance / h).ceil().max(1.0) as usize;
        for k in 0..self.items.len() {
            let head = *self.items[k].tail.back().expect("a tracer has a position");
            let moved = carry(index, head, distance / steps as f64, steps);
            let t = &mut self.items[k];
            t.age += dt;
            match moved {
                Some(q) if t.age < t.life => {
                    t.tail.push_back(q);
                    if t.tail.len() > TAIL {
                        t.tail.pop_front();
                    }
                }
                _ => self.items[k] = self.spawn(index),
            }
        }
    }

    /// Each tracer's recent positions, oldest first.
    pub fn tails(&self) -> Vec<Vec<DVec2>> {
        self.items
            .iter()
            .map(|t| t.tail.iter().copied().collect())
            .collect()
    }
}

/// `q` after `steps` steps of `h` along F_t's direction in `index`'s scene; `None` when it
/// reaches the goal, leaves the bounds, enters a body (a map's blocked cell included) or meets
/// a point with no direction.
fn carry(index: &ObstacleIndex, mut q: DVec2, h: f64, steps: usize) -> Option<DVec2> {
    let scene = index.scene();
    let near_goal = 2.0 * scene.planner.goal_tolerance.max(h);
    for _ in 0..steps {
        let f = index.evaluate(q).f_t;
        let n = f.length();
        if !(n > 0.0 && n.is_finite()) {
            return None;
        }
        q += h * f / n;
        let inside = q.cmpge(scene.bounds.min).all() && q.cmple(scene.bounds.max).all();
        if !inside || q.distance(scene.goal) < near_goal {
            return None;
        }
        // Every step, not only the frame's last: a tracer must not cross a thin wall
        // between two frames and draw its tail through it.
        if index.obstacle_containing(q).is_some() {
            return None;
        }
    }
    Some(q)
}

#[cfg(test)]
mod tests {
    use super::*;
    use vortex_apf_model::scene::Scene;

    #[test]
    fn tracers_on_a_map_stay_off_its_blocked_cells() {
        let scene = Scene::builtin("tb3-world").unwrap();
        let bodies = &scene.map.as_ref().unwrap().bodies;
        let index = ObstacleIndex::new(&scene);
        let mut tracers = Tracers::new(&index, 200);
        let mut points = 0;
        for _ in 0..20 {
            tracers.advance(&index, 1.0 / 30.0, 0.1);
            for p in tracers.tails().iter().flatten() {
                assert!(
                    bodies.component_at(*p).is_none(),
                    "a tracer at {p} on a wall"
                );
                points += 1;
            }
        }
        // Nearly half the map is blocked: tracers seeded anywhere would land there by the dozen.
        assert!(points > 2000, "{points}");
    }

    #[test]
    fn tracers_stay_in_the_free_space_and_follow_the_force() {
        let scene = Scene::default_scene();
        let index = ObstacleIndex::new(&scene);
        let mut tracers = Tracers::new(&index, 50);
        for _ in 0..30 {
            tracers.advance(&index, 1.0 / 30.0, 2.0);
        }
        let mut moved = 0;
        for tail in tracers.tails() {
            for p in &tail {
                assert!(scene.bounds.min.cmple(*p).all() && p.cmple(scene.bounds.max).all());
                assert!(index.obstacle_containing(*p).is_none());
            }
            if let [.., a, b] = tail[..] {
                // Each frame's move is two units along F_t at `a`, give or take the curve.
                let f = index.evaluate(a).f_t.normalize();
                assert!((b - a).normalize().dot(f) > 0.9);
                assert!((a.distance(b) - 2.0).abs() < 0.05);
                moved += 1;
            }
        }
        assert!(moved > 25, "{moved}");
        // The same seed gives the same tracers.
        let mut again = Tracers::new(&index, 50);
        for _ in 0..30 {
            again.advance(&index, 1.0 / 30.0, 2.0);
        }
        assert_eq!(again.tails(), tracers.tails());
    }
}

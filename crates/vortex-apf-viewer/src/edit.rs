//! Editing a scene by pointer: what is under the cursor, and moves that keep the scene valid
//! (start and goal inside the bounds and outside every body), so a saved scene always loads.

use glam::DVec2;

use vortex_apf_model::geometry::signed_distance;
use vortex_apf_model::scene::{Obstacle, Scene, Shape};

/// Something the pointer can grab.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Handle {
    Start,
    Goal,
    Obstacle(usize),
}

/// The handle at `at`, if one is within `tolerance` world units: start and goal first (they are
/// small and often sit near obstacles), then the obstacle drawn last.
pub fn hit(scene: &Scene, at: DVec2, tolerance: f64) -> Option<Handle> {
    if scene.start.distance(at) <= tolerance {
        return Some(Handle::Start);
    }
    if scene.goal.distance(at) <= tolerance {
        return Some(Handle::Goal);
    }
    scene
        .obstacles
        .iter()
        .rposition(|o| signed_distance(&o.shape, at) <= tolerance)
        .map(Handle::Obstacle)
}

/// Where a handle is, for dragging it by the offset between this and the pointer.
pub fn position(scene: &Scene, handle: Handle) -> DVec2 {
    match handle {
        Handle::Start => scene.start,
        Handle::Goal => scene.goal,
        Handle::Obstacle(i) => scene.obstacles[i].centroid(),
    }
}

/// Moves a handle to `to` (an obstacle by its centroid) as the scene stands at time `t`: a
/// moving body or goal is moved by the same shift at every instant (its path with it). Refuses,
/// returning false, a move that would make the scene invalid at its start time; the pointer
/// then simply does not take the handle there.
pub(crate) fn move_to(scene: &mut Scene, handle: Handle, to: DVec2, t: f64) -> bool {
    let mut moved = scene.clone();
    match handle {
        Handle::Start => moved.start = to,
        Handle::Goal if moved.goal_motion.is_still() => moved.goal = to,
        Handle::Goal => {
            let shift = to - moved.goal_at(t);
            moved.goal += shift;
            moved.goal_motion = moved.goal_motion.translated(shift);
        }
        Handle::Obstacle(i) => {
            let shift = to - moved.obstacles[i].at(t).centroid();
            moved.obstacles[i] = moved.obstacles[i].translated(shift);
        }
    }
    let now = moved.snapshot();
    let valid = now.bounds.contains(now.start)
        && now.bounds.contains(now.goal)
        && now.start != now.goal
        && now.obstacle_containing(now.start).is_none()
        && now.obstacle_containing(now.goal).is_none();
    drop(now);
    if valid {
        *scene = moved;
    }
    valid
}

/// Adds a point obstacle at `at` (the paper's kind) unless that would cover start or goal.
pub(crate) fn add_point_obstacle(scene: &mut Scene, at: DVec2) -> bool {
    let obstacle = Obstacle {
        shape: Shape::Point { center: at },
        rho0: scene.gains.rho0,
        rho0_overridden: false,
        motion: Default::default(),
    };
    let margin = scene.gains.rho_min;
    let covers = |p: DVec2| signed_distance(&obstacle.shape, p) < margin;
    if covers(scene.start) || covers(scene.goal) {
        return false;
    }
    scene.obstacles.push(obstacle);
    true
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn grab_move_and_refuse() {
        let mut scene = Scene::default_scene();
        assert_eq!(
            hit(&scene, DVec2::new(51.0, 349.0), 3.0),
            Some(Handle::Start)
        );
        assert_eq!(
            hit(&scene, DVec2::new(201.0, 200.0), 3.0),
            Some(Handle::Obstacle(1))
        );
        assert_eq!(hit(&scene, DVec2::new(100.0, 200.0), 3.0), None);

        assert!(move_to(
            &mut scene,
            Handle::Obstacle(1),
            DVec2::new(210.0, 190.0),
            0.0
        ));
        assert_eq!(scene.obstacles[1].centroid(), DVec2::new(210.0, 190.0));
        // Onto the goal, or the start out of the world: refused, scene unchanged.
        let before = scene.clone();
        let goal = scene.goal;
        assert!(!move_to(&mut scene, Handle::Obstacle(1), goal, 0.0));
        assert!(!move_to(
            &mut scene,
            Handle::Start,
            DVec2::new(-5.0, 10.0),
            0.0
        ));
        assert_eq!(scene, before);

        assert!(add_point_obstacle(&mut scene, DVec2::new(100.0, 100.0)));
        assert!(!add_point_obstacle(&mut scene, goal));
        assert_eq!(scene.obstacles.len(), 4);
    }

    #[test]
    fn a_moving_body_is_grabbed_and_moved_where_it_is_shown() {
        let mut scene = Scene::builtin("sarog-moving").unwrap();
        let t = 2.0;
        // Obstacle 2 is at (230, 230) then, at the end of its first leg.
        let shown = scene.at(t).obstacles[1].centroid();
        assert_eq!(hit(&scene.at(t), shown, 1.0), Some(Handle::Obstacle(1)));
        let to = shown + DVec2::new(-10.0, 5.0);
        assert!(move_to(&mut scene, Handle::Obstacle(1), to, t));
        assert!((scene.at(t).obstacles[1].centroid() - to).length() < 1e-9);
        // Its whole path moved: at another time it is shifted the same.
        let later = Scene::builtin("sarog-moving").unwrap().at(5.0).obstacles[1].centroid();
        let shift = scene.at(5.0).obstacles[1].centroid() - later;
        assert!((shift - DVec2::new(-10.0, 5.0)).length() < 1e-9);
    }
}

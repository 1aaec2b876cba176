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

/// Moves a handle to `to` (an obstacle by its centroid). Refuses, returning false, a move that
/// would make the scene invalid; the pointer then simply does not take the handle there.
pub(crate) fn move_to(scene: &mut Scene, handle: Handle, to: DVec2) -> bool {
    let mut moved = scene.clone();
    match handle {
        Handle::Start => moved.start = to,
        Handle::Goal => moved.goal = to,
        Handle::Obstacle(i) => {
            let shift = to - moved.obstacles[i].centroid();
            translate(&mut moved.obstacles[i], shift);
        }
    }
    let valid = moved.bounds.contains(moved.start)
        && moved.bounds.contains(moved.goal)
        && moved.start != moved.goal
        && moved.obstacle_containing(moved.start).is_none()
        && moved.obstacle_containing(moved.goal).is_none();
    if valid {
        *scene = moved;
    }
    valid
}

fn translate(obstacle: &mut Obstacle, shift: DVec2) {
    match &mut obstacle.shape {
        Shape::Point { center } | Shape::Circle { center, .. } => *center += shift,
        Shape::Polygon { vertices } => vertices.iter_mut().for_each(|v| *v += shift),
    }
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
            DVec2::new(210.0, 190.0)
        ));
        assert_eq!(scene.obstacles[1].centroid(), DVec2::new(210.0, 190.0));
        // Onto the goal, or the start out of the world: refused, scene unchanged.
        let before = scene.clone();
        let goal = scene.goal;
        assert!(!move_to(&mut scene, Handle::Obstacle(1), goal));
        assert!(!move_to(&mut scene, Handle::Start, DVec2::new(-5.0, 10.0)));
        assert_eq!(scene, before);

        assert!(add_point_obstacle(&mut scene, DVec2::new(100.0, 100.0)));
        assert!(!add_point_obstacle(&mut scene, goal));
        assert_eq!(scene.obstacles.len(), 4);
    }
}

//! Editing a scene by pointer: what is under the cursor, and moves that keep the scene valid
//! (start and goal inside the bounds and outside every body), so a saved scene always loads.

use glam::DVec2;

use vortex_apf_model::geometry::signed_distance;
use vortex_apf_model::planner::robot_scenes;
use vortex_apf_model::scene::{Crowd, Obstacle, OnArrival, Scene, Shape};

/// Something the pointer can grab.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Handle {
    Start,
    Goal,
    Obstacle(usize),
    /// The start of robot i of a scene with several.
    RobotStart(usize),
    /// The goal of robot i of a scene with several.
    RobotGoal(usize),
}

/// The robot's start or goal of `crowd` nearest `at`, if one is within `tolerance`. Where a
/// goal sits on another robot's start (robots that swap places), the goal is taken: goals are
/// what the frame marks, and once it is dragged aside the start is free to grab.
pub fn hit_robot(crowd: &Crowd, at: DVec2, tolerance: f64) -> Option<Handle> {
    let goals = crowd.robots.iter().enumerate();
    let goals = goals.map(|(i, r)| (Handle::RobotGoal(i), r.goal));
    let starts = crowd.robots.iter().enumerate();
    let starts = starts.map(|(i, r)| (Handle::RobotStart(i), r.start));
    let mut best: Option<(Handle, f64)> = None;
    for (handle, p) in goals.chain(starts) {
        let d = p.distance(at);
        if d <= tolerance && best.is_none_or(|(_, nearest)| d < nearest) {
            best = Some((handle, d));
        }
    }
    best.map(|(handle, _)| handle)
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
        Handle::RobotStart(i) => robot(scene, i).start,
        Handle::RobotGoal(i) => robot(scene, i).goal,
    }
}

fn robot(scene: &Scene, i: usize) -> &vortex_apf_model::scene::CrowdRobot {
    &scene
        .crowd
        .as_ref()
        .expect("a robot handle of a scene with robots")
        .robots[i]
}

/// Moves robot i's start or goal; robot 0's are the scene's own start and goal too.
fn move_robot(scene: &mut Scene, i: usize, goal: bool, to: DVec2) {
    let robot = &mut scene.crowd.as_mut().expect("a scene with robots").robots[i];
    let (mine, first) = match goal {
        true => (&mut robot.goal, &mut scene.goal),
        false => (&mut robot.start, &mut scene.start),
    };
    *mine = to;
    if i == 0 {
        *first = to;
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
        Handle::RobotStart(i) => move_robot(&mut moved, i, false, to),
        Handle::RobotGoal(i) => move_robot(&mut moved, i, true, to),
    }
    let valid = match &moved.crowd {
        Some(crowd) => crowd_valid(&moved, crowd),
        None => endpoints_clear(&moved),
    };
    if valid {
        *scene = moved;
    }
    valid
}

/// Start and goal inside the bounds, apart, and outside every body at the scene's time.
fn endpoints_clear(scene: &Scene) -> bool {
    let now = scene.snapshot();
    now.bounds.contains(now.start)
        && now.bounds.contains(now.goal)
        && now.start != now.goal
        && now.obstacle_containing(now.start).is_none()
        && now.obstacle_containing(now.goal).is_none()
}

/// What a scene with robots must keep to load again: every robot's start and goal clear of
/// the bodies as that robot sees them (grown by its radius), no two bodies overlapping at the
/// start, and no two goals overlapping where a robot stays at its goal.
fn crowd_valid(scene: &Scene, crowd: &Crowd) -> bool {
    let robots = &crowd.robots;
    let each_clear = robot_scenes(scene).iter().all(endpoints_clear);
    let pairs_apart = (0..robots.len()).all(|j| {
        (0..j).all(|i| {
            let (a, b) = (&robots[i], &robots[j]);
            let stays = a.on_arrival == OnArrival::Stay || b.on_arrival == OnArrival::Stay;
            crowd.gap(i, j, a.start, b.start) >= 0.0
                && (!stays || crowd.gap(i, j, a.goal, b.goal) >= 0.0)
        })
    });
    each_clear && pairs_apart
}

/// Adds a point obstacle at `at` (the paper's kind) unless that would cover start or goal, or
/// the scene is a swarm's.
pub(crate) fn add_point_obstacle(scene: &mut Scene, at: DVec2) -> bool {
    // A swarm's step sums the other robots alone: a body would not be felt.
    if scene.swarm.is_some() {
        return false;
    }
    let obstacle = Obstacle {
        shape: Shape::Point { center: at },
        rho0: scene.gains.rho0,
        rho0_overridden: false,
        motion: Default::default(),
    };
    let margin = scene.gains.rho_min;
    let covers = |p: DVec2, radius: f64| signed_distance(&obstacle.shape, p) < margin + radius;
    if covers(scene.start, 0.0) || covers(scene.goal, 0.0) {
        return false;
    }
    let robots = scene.crowd.iter().flat_map(|c| &c.robots);
    if robots
        .into_iter()
        .any(|r| covers(r.start, r.radius) || covers(r.goal, r.radius))
    {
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

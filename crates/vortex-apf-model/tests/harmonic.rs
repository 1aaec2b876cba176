//! The harmonic solve's checks: the discretisation, the log-space solve and its stopping rule,
//! no minimum but the goal, the long corridor an f32 φ cannot hold, and finite values in the
//! degenerate grids.

use std::sync::Arc;

use glam::DVec2;

use vortex_apf_model::field::StationaryKind;
use vortex_apf_model::harmonic::*;
use vortex_apf_model::map::{MapBodies, Occupancy, OccupancyGrid, UnknownAs};
use vortex_apf_model::planner::{plan, plan_from, Outcome};
use vortex_apf_model::random_scene::{RandomSceneSpec, ShapeKind};
use vortex_apf_model::rng::Rng;
use vortex_apf_model::scene::{FieldMode, Scene, SceneMap};

/// A map scene from rows of text ('#' blocked, '.' free), the first row at the top, with unit
/// cells, harmonic mode and unit planner steps.
fn map_scene(name: &str, rows: &[&str], start: (u32, u32), goal: (u32, u32)) -> Scene {
    let (width, height) = (rows[0].len() as u32, rows.len() as u32);
    let cells = rows
        .iter()
        .rev()
        .flat_map(|r| {
            r.bytes().map(|b| match b {
                b'#' => Occupancy::Occupied,
                _ => Occupancy::Free,
            })
        })
        .collect();
    let grid = OccupancyGrid {
        width,
        height,
        resolution: 1.0,
        origin: DVec2::ZERO,
        cells,
    };
    let mut scene = Scene::default_scene();
    scene.name = name.into();
    scene.bounds = grid.extent();
    scene.obstacles.clear();
    scene.start = grid.centre(start.0, start.1);
    scene.goal = grid.centre(goal.0, goal.1);
    scene.map = Some(SceneMap {
        file: format!("{name}.map"),
        bodies: Arc::new(MapBodies::new(grid, UnknownAs::Obstacle)),
    });
    scene.field.mode = FieldMode::Harmonic;
    scene.gains.rho0 = 3.0;
    scene.gains.rho_min = 0.01;
    scene.planner.step = 0.5;
    scene.planner.goal_tolerance = 0.5;
    scene
}

/// A corridor of `width` free cells and `length` cells, walled all round, goal at the left end.
fn corridor(length: usize, width: usize) -> Scene {
    let wall = "#".repeat(length + 2);
    let inside = format!("#{}#", ".".repeat(length));
    let mut rows = vec![wall.as_str()];
    rows.extend(std::iter::repeat_n(inside.as_str(), width));
    rows.push(&wall);
    let mid = 1 + width as u32 / 2;
    let mut scene = map_scene(
        &format!("corridor-{length}x{width}"),
        &rows,
        (length as u32, mid),
        (1, mid),
    );
    scene.planner.max_iterations = 8 * length;
    scene
}

/// Greedy descent over the 4-neighbours of the grid: from `start`, to the highest neighbour while
/// it is higher; true when it ends on the goal.
fn greedy_reaches<T: PartialOrd + Copy>(grid: &HarmonicGrid, v: &[T], start: (u32, u32)) -> bool {
    let (mut i, mut j) = start;
    for _ in 0..grid.cells.len() {
        if grid.at(i, j) == Cell::Goal {
            return true;
        }
        let best = [(-1, 0), (1, 0), (0, -1), (0, 1)]
            .into_iter()
            .map(|(di, dj)| (i as i64 + di, j as i64 + dj))
            .filter(|&(x, y)| x >= 0 && y >= 0 && x < grid.width as i64 && y < grid.height as i64)
            .map(|(x, y)| (x as u32, y as u32))
            .filter(|&(x, y)| grid.at(x, y) != Cell::Obstacle)
            .fold(None, |best: Option<(u32, u32)>, c| match best {
                Some(b) if v[grid.index(b.0, b.1)] >= v[grid.index(c.0, c.1)] => Some(b),
                _ => Some(c),
            });
        match best {
            Some(b) if v[grid.index(b.0, b.1)] > v[grid.index(i, j)] => (i, j) = b,
            _ => return false,
        }
    }
    false
}

/// Every reached free cell but the goal has a 4-neighbour with a higher v: the discrete field
/// has no minimum of U = −v anywhere but the goal.
fn assert_no_minimum_but_the_goal(field: &HarmonicField) {
    let (grid, v) = (&field.grid, &field.solution.v);
    for j in 0..grid.height {
        for i in 0..grid.width {
            if grid.at(i, j) != Cell::Free || !field.cell_reached(i, j) {
                continue;
            }
            let here = v[grid.index(i, j)];
            let higher = [(-1i64, 0i64), (1, 0), (0, -1), (0, 1)]
                .into_iter()
                .any(|(di, dj)| {
                    let (x, y) = (i as i64 + di, j as i64 + dj);
                    x >= 0
                        && y >= 0
                        && x < grid.width as i64
                        && y < grid.height as i64
                        && grid.at(x as u32, y as u32) != Cell::Obstacle
                        && v[grid.index(x as u32, y as u32)] > here
                });
            assert!(higher, "cell ({i}, {j}) is a minimum of U: v = {here}");
        }
    }
}

#[test]
fn a_geometric_grid_has_square_cells_blocks_bodies_points_and_the_outside() {
    let mut scene = Scene::default_scene();
    scene.bounds.max.y = 300.0;
    scene.goal = DVec2::new(250.0, 150.0);
    let settings = HarmonicSettings {
        cells: 40,
        ..Default::default()
    };
    let grid = HarmonicGrid::of_scene(&scene, &settings);
    assert_eq!((grid.width, grid.height), (40, 30));
    assert_eq!(grid.cell, 10.0);
    // The point obstacles at (125, 125) and (200, 200) block the cells holding them.
    assert_eq!(grid.at(12, 12), Cell::Obstacle);
    assert_eq!(grid.at(20, 20), Cell::Obstacle);
    assert_eq!(grid.at(25, 15), Cell::Goal);
    assert_eq!(grid.goal(), (25, 15));
    let blocked = grid.cells.iter().filter(|&&c| c == Cell::Obstacle).count();
    // Three points, one of them (275, 275) inside the bounds at cell (27, 27).
    assert_eq!(blocked, 3);
}

#[test]
fn the_coarser_grid_keeps_the_goal_and_closes_on_any_blocked_child() {
    let scene = map_scene("coarse", &["..#", "...", "..."], (0, 0), (2, 0));
    let grid = HarmonicGrid::of_scene(&scene, &HarmonicSettings::default());
    let coarse = grid.coarser();
    assert_eq!((coarse.width, coarse.height), (2, 2));
    assert_eq!(coarse.at(0, 0), Cell::Free);
    // (2, 0) is the goal; the right column's second child is past the edge.
    assert_eq!(coarse.at(1, 0), Cell::Goal);
    // Past the top edge, and (2, 2) is blocked.
    assert_eq!(coarse.at(0, 1), Cell::Obstacle);
    assert_eq!(coarse.at(1, 1), Cell::Obstacle);
}

#[test]
fn a_thousand_cell_corridor_is_descended_from_its_far_end() {
    let scene = corridor(1000, 8);
    let field = field_for(&scene);
    assert!(field.solution.converged, "{:?}", field.solution.sweeps);
    assert!(field.solution.v.iter().all(|v| v.is_finite()));
    let far = field.grid.cell_of(scene.start);
    assert!(field.cell_reached(far.0, far.1));
    assert!(greedy_reaches(&field.grid, &field.solution.v, far));
    assert_no_minimum_but_the_goal(&field);
    let r = plan(&scene);
    assert_eq!(r.outcome, Outcome::Reached, "after {} steps", r.iterations);
    assert!(r.path_length < 1.1 * 1000.0, "{}", r.path_length);
}

/// A corridor one cell wide, started off its centre line and walked in steps of a whole cell:
/// across it the interpolated force flips at the centre line, and parts that each followed it
/// crossed the line back and forth, advancing by its small share along the corridor. Along the
/// crease the robot walks the corridor at about a cell a step.
#[test]
fn a_one_cell_corridor_is_walked_along_its_crease() {
    let mut scene = corridor(60, 1);
    scene.start.y += 0.3;
    scene.planner.step = 1.0;
    let r = plan(&scene);
    assert_eq!(r.outcome, Outcome::Reached, "after {} steps", r.iterations);
    assert!(r.iterations < 90, "{} steps for 59 cells", r.iterations);
}

#[test]
fn a_part_turned_back_by_more_than_a_right_angle_follows_the_crease() {
    use vortex_apf_model::planner::along_crease;
    let last = DVec2::new(1.0, -0.05).normalize();
    let back = DVec2::new(-1.0, -0.05).normalize();
    let along = along_crease(last, back);
    assert!((along - DVec2::new(0.0, -1.0)).length() < 1e-12, "{along}");
    let turned = DVec2::new(0.1, 1.0).normalize();
    assert_eq!(
        along_crease(last, turned),
        turned,
        "a right angle or less is followed"
    );
    assert_eq!(
        along_crease(last, -last),
        -last,
        "an exact reversal keeps the force"
    );
}

/// The same corridor solved for φ itself in f32 (red-black Gauss–Seidel on the plain 5-point
/// mean): φ rounds to exactly 1 a few dozen cells from the goal, so greedy descent from the far
/// end has nowhere to go. This is why the solve is in log space.
#[test]
fn a_float32_solve_of_phi_itself_leaves_the_far_end_on_a_plateau() {
    let scene = corridor(1000, 8);
    let grid = HarmonicGrid::of_scene(&scene, &HarmonicSettings::default());
    let mut phi: Vec<f32> = grid
        .cells
        .iter()
        .map(|&c| if c == Cell::Goal { 0.0 } else { 1.0 })
        .collect();
    let at = |phi: &[f32], i: i64, j: i64| {
        let inside = i >= 0 && j >= 0 && i < grid.width as i64 && j < grid.height as i64;
        if inside {
            phi[grid.index(i as u32, j as u32)]
        } else {
            1.0
        }
    };
    for _ in 0..4000 {
        for parity in 0..2 {
            for j in 0..grid.height as i64 {
                for i in 0..grid.width as i64 {
                    let k = grid.index(i as u32, j as u32);
                    if (i + j) % 2 != parity || grid.cells[k] != Cell::Free {
                        continue;
                    }
                    let sum = at(&phi, i - 1, j)
                        + at(&phi, i + 1, j)
                        + at(&phi, i, j - 1)
                        + at(&phi, i, j + 1);
                    phi[k] = 0.25 * sum;
                }
            }
        }
    }
    // Descent on φ goes downhill: flip the sign for the helper, which climbs.
    let minus: Vec<f32> = phi.iter().map(|p| -p).collect();
    let far = grid.cell_of(scene.start);
    assert!(!greedy_reaches(&grid, &minus, far));
    let plateau = (0..grid.width)
        .find(|&i| (1..grid.height - 1).all(|j| phi[grid.index(i, j)] == 1.0))
        .expect("φ is exactly 1 somewhere along the corridor");
    assert!(
        plateau < 60,
        "the plateau starts {plateau} cells from the goal"
    );
    // The log-space solve of the same grid climbs to the goal from there.
    let field = field_for(&scene);
    assert!(greedy_reaches(&field.grid, &field.solution.v, far));
}

#[test]
fn a_walled_in_goal_leaves_every_start_unreachable_and_every_value_finite() {
    let rows = [
        "#######", "#.....#", "#.###.#", "#.#.#.#", "#.###.#", "#.....#", "#######",
    ];
    let scene = map_scene("walled-goal", &rows, (1, 1), (3, 3));
    let field = field_for(&scene);
    assert!(field.solution.v.iter().all(|v| v.is_finite()));
    assert!(field.solution.converged);
    let r = plan(&scene);
    assert_eq!(r.outcome, Outcome::Unreachable);
    assert_eq!(r.iterations, 0);
    for j in 0..7 {
        for i in 0..7 {
            let (u, f) = field.sample(DVec2::new(i as f64 + 0.3, j as f64 + 0.6));
            assert!(u.is_finite() && f.is_finite(), "({i}, {j}): {u} {f}");
        }
    }
    // Starting at the goal itself is already there.
    assert_eq!(plan_from(&scene, scene.goal).outcome, Outcome::Reached);
}

#[test]
fn a_region_the_coarse_goal_cell_joins_but_a_wall_cuts_off_is_unreachable_and_the_solve_stops() {
    // The goal at column 16 of 32, a wall down column 17: the 2 × 2 coarse cell holding the goal
    // keeps the wall's cell open, so coarse levels reach the right half; the fine level does not.
    let row = format!("{}#{}", ".".repeat(17), ".".repeat(14));
    let rows = vec![row.as_str(); 32];
    let scene = map_scene("cut-off", &rows, (28, 20), (16, 16));
    let field = field_for(&scene);
    let solution = &field.solution;
    assert!(solution.converged, "last change {}", solution.last_change);
    assert!(
        solution.total_sweeps < 1_000,
        "{} sweeps: a level ran out its budget",
        solution.total_sweeps
    );
    for j in 0..32 {
        for i in 18..32 {
            let v = solution.v[j * 32 + i];
            assert!(v <= UNREACHED_LOG, "({i}, {j}) holds {v}");
        }
    }
    assert_eq!(plan(&scene).outcome, Outcome::Unreachable);
    assert!(solution.v[16 * 32 + 2] > UNREACHED_LOG);
}

#[test]
fn a_single_free_cell_and_a_map_of_only_the_goal_stay_finite() {
    let lone = map_scene(
        "lone-cell",
        &["###", "#.#", "###", "#.#", "###"],
        (1, 3),
        (1, 1),
    );
    let field = field_for(&lone);
    assert!(field.solution.v.iter().all(|v| v.is_finite()));
    assert!(!field.cell_reached(1, 3));
    assert_eq!(plan(&lone).outcome, Outcome::Unreachable);
    let only_goal = map_scene("only-goal", &["###", "#.#", "###"], (1, 1), (1, 1));
    let field = field_for(&only_goal);
    assert!(field.solution.v.iter().all(|v| v.is_finite()));
    assert!(field.solution.converged);
    assert_eq!(field.solution.v[field.grid.index(1, 1)], 0.0);
    let (u, f) = field.sample(DVec2::new(0.2, 2.9));
    assert!(u.is_finite() && f.is_finite());
}

#[test]
fn an_exhausted_sweep_budget_is_used_and_warned_about() {
    let mut scene = corridor(200, 4);
    scene.name = "short-budget".into();
    scene.field.harmonic.max_sweeps = 3;
    let field = field_for(&scene);
    assert!(!field.solution.converged);
    assert_eq!(field.solution.sweeps, 3);
    let warnings = take_warnings();
    let ours: Vec<&String> = warnings
        .iter()
        .filter(|w| w.contains("`short-budget`"))
        .collect();
    assert_eq!(ours.len(), 1, "{warnings:?}");
    assert!(
        ours[0].contains("field.harmonic_max_sweeps = 3"),
        "{}",
        ours[0]
    );
    // Three sweeps carry the goal's news only a few cells: the far end is not reached yet.
    assert_eq!(plan(&scene).outcome, Outcome::Unreachable);
}

#[test]
fn moving_the_start_reuses_the_solve_and_moving_the_goal_does_not() {
    let mut scene = corridor(60, 3);
    scene.name = "cache".into();
    let first = field_for(&scene);
    scene.start.x -= 10.0;
    assert!(Arc::ptr_eq(&first, &field_for(&scene)));
    scene.goal.x += 5.0;
    assert!(!Arc::ptr_eq(&first, &field_for(&scene)));
}

#[test]
fn random_scenes_have_no_minimum_but_the_goal_and_their_robots_arrive() {
    for seed in 0..6 {
        let spec = RandomSceneSpec::new(12, ShapeKind::ALL.to_vec(), seed % 2 == 0);
        let mut scene = spec.generate(&mut Rng::new(seed));
        scene.field.mode = FieldMode::Harmonic;
        scene.field.harmonic.cells = 128;
        let field = field_for(&scene);
        assert!(field.solution.converged, "seed {seed}");
        assert!(field.solution.v.iter().all(|v| v.is_finite()));
        assert_no_minimum_but_the_goal(&field);
        let r = plan(&scene);
        if field.reaches(scene.start) {
            assert_eq!(r.outcome, Outcome::Reached, "seed {seed}: {:?}", r.trap);
        } else {
            assert_eq!(r.outcome, Outcome::Unreachable, "seed {seed}");
        }
    }
}

#[test]
fn the_turtlebot3_world_is_descended_to_the_goal() {
    let mut scene = Scene::builtin("tb3-world").unwrap();
    scene.field.mode = FieldMode::Harmonic;
    let field = field_for(&scene);
    assert!(field.solution.converged);
    assert_no_minimum_but_the_goal(&field);
    let r = plan(&scene);
    assert_eq!(
        r.outcome,
        Outcome::Reached,
        "{:?} after {}",
        r.trap,
        r.iterations
    );
}

/// A basin map of `scene` on a `side`² grid: every free start the solve does not connect to the
/// goal is `unreachable`, and at least `share` of the others reach it. Any other start is trapped
/// at a saddle of U, never at a minimum: the fixed step zigzags across a valley whose floor
/// falls too slowly for the stall window (see the README's harmonic section).
fn assert_basins_reach(scene: &Scene, side: u32, share: f64) {
    use vortex_apf_model::basins::basins_cpu;
    use vortex_apf_model::grid::GridSpec;
    let spec = GridSpec::new(scene.bounds, side, side).unwrap();
    let map = basins_cpu(scene, spec);
    let field = field_for(scene);
    let (mut reached, mut connected) = (0, 0);
    for (k, (&outcome, &blocked)) in map.outcomes.iter().zip(&map.blocked).enumerate() {
        let q = spec.position(k as u32 % side, k as u32 / side);
        if blocked || scene.obstacle_containing(q).is_some() {
            continue;
        }
        if !field.reaches(q) {
            assert_eq!(outcome, Outcome::Unreachable, "{}: start {q}", scene.name);
            continue;
        }
        connected += 1;
        match outcome {
            Outcome::Reached => reached += 1,
            Outcome::Trapped => {
                let trap = plan_from(scene, q).trap.expect("a trapped run says where");
                assert_ne!(trap.kind, StationaryKind::Minimum, "{}: {q}", scene.name);
            }
            other => panic!("{}: start {q} ended {other:?}", scene.name),
        }
    }
    let got = reached as f64 / connected.max(1) as f64;
    assert!(
        got >= share,
        "{}: {reached} of {connected} reached",
        scene.name
    );
}

#[test]
fn basin_maps_reach_the_goal_from_every_connected_start() {
    for seed in 0..2 {
        let spec = RandomSceneSpec::new(20, ShapeKind::ALL.to_vec(), true);
        let mut scene = spec.generate(&mut Rng::new(40 + seed));
        scene.name = format!("basins-random-{seed}");
        scene.field.mode = FieldMode::Harmonic;
        scene.field.harmonic.cells = 128;
        assert_basins_reach(&scene, 32, 0.95);
    }
    let rows = [
        "##########",
        "#....#...#",
        "#.##.#.#.#",
        "#.#..#.#.#",
        "#.#.##.#.#",
        "#...#..#.#",
        "###.#.##.#",
        "#...#....#",
        "##########",
    ];
    let mut maze = map_scene("basins-maze", &rows, (1, 1), (8, 1));
    maze.planner.max_iterations = 400;
    assert_basins_reach(&maze, 30, 1.0);
    let mut tb3 = Scene::builtin("tb3-world").unwrap();
    tb3.field.mode = FieldMode::Harmonic;
    tb3.bounds = vortex_apf_model::scene::Bounds {
        min: glam::DVec2::new(-2.2, -2.2),
        max: glam::DVec2::new(2.2, 2.2),
    };
    assert_basins_reach(&tb3, 24, 1.0);
}

#[test]
fn the_critical_points_hold_no_minimum_but_the_goal() {
    use vortex_apf_model::critical::find;
    use vortex_apf_model::grid::{FieldGrid, GridSpec};
    let spec = RandomSceneSpec::new(15, ShapeKind::ALL.to_vec(), true);
    let mut scene = spec.generate(&mut Rng::new(7));
    scene.field.mode = FieldMode::Harmonic;
    scene.field.harmonic.cells = 128;
    let grid = FieldGrid::cpu(&scene, GridSpec::new(scene.bounds, 200, 200).unwrap());
    let cell = field_for(&scene).grid.cell;
    let points = find(&scene, &grid);
    let minima: Vec<_> = points
        .iter()
        .filter(|p| p.kind == StationaryKind::Minimum)
        .filter(|p| {
            scene
                .obstacle_containing(DVec2::from_array(p.position))
                .is_none()
        })
        .collect();
    assert!(!minima.is_empty(), "the goal is a minimum of U");
    for m in minima {
        let d = DVec2::from_array(m.position).distance(scene.goal);
        assert!(d < cell, "a minimum {d} from the goal: {m:?}");
    }
}

#[test]
fn a_maps_critical_points_lie_where_the_solve_reached_and_only_the_goal_is_a_minimum() {
    use vortex_apf_model::critical::find;
    use vortex_apf_model::grid::{FieldGrid, GridSpec};
    let mut scene = Scene::builtin("tb3-world").unwrap();
    scene.field.mode = FieldMode::Harmonic;
    // The map's unknown surroundings are one flat plateau of the interpolant: none of it may
    // come back as stationary points (it once gave thousands, and took minutes).
    let grid = FieldGrid::cpu(&scene, GridSpec::new(scene.bounds, 256, 256).unwrap());
    let field = field_for(&scene);
    let points = find(&scene, &grid);
    for p in &points {
        assert!(field.reaches(DVec2::from_array(p.position)), "{p:?}");
    }
    let minima: Vec<_> = points
        .iter()
        .filter(|p| p.kind == StationaryKind::Minimum)
        .collect();
    assert_eq!(minima.len(), 1, "{minima:?}");
    let d = DVec2::from_array(minima[0].position).distance(scene.goal);
    assert!(d < field.grid.cell, "the minimum is {d} from the goal");
}

#[test]
fn a_step_is_cut_into_parts_of_at_most_a_quarter_of_a_solve_cell() {
    use vortex_apf_model::planner::sub_steps;
    let field = field_for(&corridor(20, 3));
    assert_eq!(field.grid.cell, 1.0);
    assert_eq!(sub_steps(1.0, None), 1, "closed-form fields step whole");
    assert_eq!(sub_steps(0.25, Some(&field)), 1);
    assert_eq!(
        sub_steps(1.0, Some(&field)),
        4,
        "a whole number of quarter cells"
    );
    assert_eq!(sub_steps(0.6, Some(&field)), 3);
    assert_eq!(sub_steps(0.01, Some(&field)), 1);
}

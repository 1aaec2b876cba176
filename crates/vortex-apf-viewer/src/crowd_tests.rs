//! A crowd in the viewer, end to end without a window: planned, dragged, played and drawn.

use glam::DVec2;
use vortex_apf_model::grid::{FieldGrid, GridSpec};
use vortex_apf_model::scene::{Scene, BUILTIN_SCENES};
use vortex_apf_render::Style;

use crate::crowd::{describe, duration, figure_now, HOLD_AT_END};
use crate::frame::draw_list;
use crate::input::Input;
use crate::state::ViewerState;
use crate::test_plot::plot;
use vortex_apf_model::planner::RobotOutcome;

/// Pixel of a world point in the test plot (world 0..400, y up).
fn px(p: DVec2) -> DVec2 {
    DVec2::new(p.x, 400.0 - p.y)
}

fn state(name: &str) -> ViewerState {
    ViewerState::new(Scene::builtin(name).unwrap(), Style::default())
}

fn drag(state: &mut ViewerState, from: DVec2, to: DVec2) {
    let button = |pressed| Input::Button {
        pressed,
        modifier: false,
    };
    state.handle(Input::CursorMoved(px(from)), plot());
    state.handle(button(true), plot());
    state.handle(Input::CursorMoved(px(to)), plot());
    state.handle(button(false), plot());
}

#[test]
fn a_crowd_scene_plans_every_robot_and_plays() {
    let state = state("circle-8");
    let run = state.crowd.as_ref().expect("a crowd's run");
    assert_eq!(run.robots.len(), 8);
    assert!(run.robots.iter().all(|r| r.plan.path.len() > 1));
    assert_eq!(state.plan.path, run.robots[0].plan.path);
    assert!(state.clock.playing, "a crowd in a still world has a clock");
    let lines = describe(run);
    assert!(lines[0].contains("8 robots: reached"), "{}", lines[0]);
    assert!(lines[1].starts_with("makespan"), "{}", lines[1]);
}

#[test]
fn dragging_robot_2s_goal_moves_it_and_replans() {
    let mut state = state("circle-8");
    let goal = state.scene.crowd.as_ref().unwrap().robots[2].goal;
    let before = state.crowd.as_ref().unwrap().robots[2].plan.path.clone();
    // Robot 6 starts on robot 2's goal: the goal is what the pointer takes.
    let to = goal + DVec2::new(0.0, 30.0);
    drag(&mut state, goal, to);
    let crowd = state.scene.crowd.as_ref().unwrap();
    assert_eq!(crowd.robots[2].goal, to);
    assert_eq!(crowd.robots[6].start, goal, "robot 6 stays where it was");
    let after = &state.crowd.as_ref().unwrap().robots[2];
    assert_ne!(after.plan.path, before, "the crowd was planned again");
    if after.outcome == RobotOutcome::Reached {
        let end = *after.plan.path.last().unwrap();
        assert!(end.distance(to) <= state.scene.planner.goal_tolerance + 1e-9);
    }
}

#[test]
fn robot_0s_start_is_the_scenes_and_a_bad_move_is_refused() {
    let mut state = state("swap");
    let start = state.scene.start;
    // Robot 1's goal sits on robot 0's start and is taken first; then the start is free.
    let aside = start + DVec2::new(0.0, -40.0);
    drag(&mut state, start, aside);
    assert_eq!(state.scene.crowd.as_ref().unwrap().robots[1].goal, aside);
    assert_eq!(state.scene.start, start);
    let to = start + DVec2::new(0.0, 40.0);
    drag(&mut state, start, to);
    assert_eq!(state.scene.start, to);
    assert_eq!(state.scene.crowd.as_ref().unwrap().robots[0].start, to);
    assert_eq!(state.plan.path[0], to);
    // Onto robot 1's start: the bodies would overlap, so the start stays.
    let other = state.scene.crowd.as_ref().unwrap().robots[1].start;
    let goal_0 = state.scene.goal;
    drag(&mut state, to, other + DVec2::new(-5.0, 0.0));
    assert_eq!(state.scene.start, to);
    assert_eq!(state.scene.goal, goal_0);
}

#[test]
fn the_frame_at_a_time_shows_every_robot_where_the_run_has_it() {
    let mut state = state("crossing-4");
    state.clock.playing = false;
    let run = state.crowd.clone().unwrap();
    let longest = run.robots.iter().max_by_key(|r| r.plan.path.len()).unwrap();
    let times = longest.plan.timing.as_ref().unwrap().times.clone();
    for k in [0, 1, times.len() / 2, times.len() - 1] {
        state.clock.time = times[k];
        let shown = state.crowd_now().unwrap();
        let ends: Vec<DVec2> = shown
            .robots
            .iter()
            .map(|r| *r.plan.path.last().unwrap())
            .collect();
        assert_eq!(ends, run.positions_at(k), "at step {k}");
    }
    let grid = FieldGrid::cpu(
        &state.now(),
        GridSpec::new(state.scene.bounds, 40, 40).unwrap(),
    );
    state.clock.time = times[1];
    let (crowd, shown) = (
        state.scene.crowd.as_ref().unwrap(),
        state.crowd_now().unwrap(),
    );
    let view = state.now();
    let figure = figure_now(&grid, &view, (crowd, &run, &shown), &state.style);
    assert_eq!(figure.paths[0].label, "robot 0: on its way");
    assert_eq!(figure.paths[0].points.len(), 2);
    draw_list(&state, &grid, None, 640, 480).unwrap();
}

#[test]
fn the_run_plays_again_after_its_end() {
    let mut state = state("swap");
    let length = duration(state.crowd.as_ref().unwrap()) + HOLD_AT_END;
    assert!(state.tick(0.5 * length));
    assert!(state.tick(0.75 * length));
    assert!(state.clock.time < 0.5 * length, "{}", state.clock.time);
}

/// Every built-in scene opens, plays, takes every key and draws a frame.
#[test]
fn every_built_in_scene_plays_and_draws() {
    for (name, _) in BUILTIN_SCENES {
        let mut state = state(name);
        for key in ['m', 'd', 'e', 'u', 'b', ' ', ' ', 'u', 'r'] {
            state.handle(Input::Key(key), plot());
            state.tick(1.5);
        }
        let spec = GridSpec::new(state.camera.view, 24, 24).unwrap();
        let grid = FieldGrid::cpu(&state.now(), spec);
        draw_list(&state, &grid, None, 640, 480).unwrap_or_else(|e| panic!("{name}: {e}"));
    }
}

//! The planner's escapes: each frees a trap the plain field stops in, and a random walk is the
//! same for a seed whatever runs it.

use super::*;
use crate::grid::GridSpec;

fn with_escape(name: &str, mode: FieldMode, escape: Escape) -> Scene {
    let mut scene = Scene::builtin(name).unwrap();
    scene.field.mode = mode;
    scene.planner.escape = escape;
    scene
}

#[test]
fn random_walk_frees_the_sarog_trap_that_conventional_apf_stops_in() {
    let plain = plan(&with_escape("sarog", FieldMode::Conventional, Escape::None));
    assert_eq!(plain.outcome, Outcome::Trapped);
    assert_eq!(plain.escapes, 0);
    let mut scene = with_escape("sarog", FieldMode::Conventional, Escape::RandomWalk);
    scene.planner.max_iterations = 4000;
    let walked = plan(&scene);
    assert_eq!(walked.outcome, Outcome::Reached, "{:?}", walked.trap);
    assert!(walked.escapes >= 1 && walked.escapes <= scene.planner.walk_tries);
    assert_eq!(walked.escape, Escape::RandomWalk);
}

#[test]
fn random_walk_gives_up_after_its_tries() {
    let mut scene = with_escape("u-trap", FieldMode::Conventional, Escape::RandomWalk);
    scene.planner.walk_steps = 3;
    scene.planner.walk_tries = 2;
    let r = plan(&scene);
    assert_eq!(r.outcome, Outcome::Trapped);
    assert_eq!(r.escapes, 2);
}

#[test]
fn a_seed_gives_the_same_walk_and_another_seed_another() {
    let mut scene = with_escape("sarog", FieldMode::Conventional, Escape::RandomWalk);
    scene.planner.max_iterations = 4000;
    scene.planner.seed = 7;
    let a = plan(&scene);
    let b = plan(&scene);
    assert_eq!(a.path, b.path);
    scene.planner.seed = 8;
    let c = plan(&scene);
    assert_ne!(a.path, c.path);
}

#[test]
fn a_basin_map_with_walks_does_not_depend_on_the_thread_count() {
    let mut scene = with_escape("sarog", FieldMode::Conventional, Escape::RandomWalk);
    scene.planner.walk_steps = 40;
    let spec = GridSpec::new(scene.bounds, 24, 24).unwrap();
    let prepared = Prepared::new(&scene);
    let start = |index: usize| spec.position(index as u32 % spec.width, index as u32 / spec.width);
    // As the CPU basin map runs its robots: spread over the thread pool.
    let parallel = crate::par::map_indices(spec.cells(), |index| run_from(&prepared, start(index)));
    let mut walked = 0;
    for (index, run) in parallel.iter().enumerate() {
        let alone = run_from(&prepared, start(index));
        assert_eq!(*run, alone, "cell {index}");
        walked += (alone.iterations > 0) as usize;
    }
    assert!(walked > 0);
}

#[test]
fn guided_reaches_out_of_the_u_trap() {
    let plain = plan(&with_escape(
        "u-trap",
        FieldMode::Conventional,
        Escape::None,
    ));
    assert_eq!(plain.outcome, Outcome::Trapped);
    let guided = plan(&with_escape(
        "u-trap",
        FieldMode::Conventional,
        Escape::Guided,
    ));
    assert_eq!(guided.outcome, Outcome::Reached, "{:?}", guided.trap);
    assert_eq!(guided.escapes, 1);
}

/// On the TurtleBot3 map the plain field stops in front of the first pillar. The guide takes the
/// robot round it; with conventional repulsion it then stops 0.35 m short, because the goal lies
/// within ρ0 of the centre pillar (the near-goal trap), and with Ge & Cui's repulsion it arrives.
#[test]
fn guided_reaches_on_a_map_where_plain_apf_is_trapped() {
    for mode in [FieldMode::Conventional, FieldMode::GeCui] {
        let plain = plan(&with_escape("tb3-world", mode, Escape::None));
        assert_eq!(plain.outcome, Outcome::Trapped, "{mode}");
        assert!(
            plain.distance_to_goal > 2.0,
            "{mode}: {}",
            plain.distance_to_goal
        );
    }
    let guided = plan(&with_escape(
        "tb3-world",
        FieldMode::Conventional,
        Escape::Guided,
    ));
    assert!(guided.distance_to_goal < 0.5, "{}", guided.distance_to_goal);
    let guided = plan(&with_escape("tb3-world", FieldMode::GeCui, Escape::Guided));
    assert_eq!(guided.outcome, Outcome::Reached, "{:?}", guided.trap);
}

#[test]
fn the_guides_aim_lies_ahead_on_a_free_path_and_ends_at_the_goal() {
    let scene = with_escape("u-trap", FieldMode::Conventional, Escape::Guided);
    let prepared = Prepared::new(&scene);
    let guide = prepared.guide.as_ref().expect("u-trap's goal is free");
    let aim = guide.aim(scene.start, 30.0).unwrap();
    assert!(aim.distance(scene.start) <= 30.0 * std::f64::consts::SQRT_2 + 4.0);
    assert!(aim.distance(scene.goal) < scene.start.distance(scene.goal));
    assert!(scene.obstacle_containing(aim).is_none());
    assert_eq!(
        guide.aim(scene.goal + DVec2::new(3.0, 0.0), 30.0),
        Some(scene.goal)
    );
}

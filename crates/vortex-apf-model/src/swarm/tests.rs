use glam::DVec2;

use super::*;
use crate::scene::{AttractiveLaw, Bounds, Direction, FieldMode, Scene};

fn square(x0: f64, y0: f64, x1: f64, y1: f64) -> Bounds {
    Bounds {
        min: DVec2::new(x0, y0),
        max: DVec2::new(x1, y1),
    }
}

/// Robots of radius 0.5 that feel each other within 2 units of surface distance, pulled with
/// constant strength (conic law) so that repulsion matters far from the goal too.
fn rule(mode: FieldMode, direction: Direction) -> SwarmRule {
    let mut gains = Scene::default_scene().gains;
    gains.k_a = 1.0;
    gains.k_r = 1.0;
    gains.rho0 = 2.0;
    gains.attractive = AttractiveLaw::Conic;
    SwarmRule::new(gains, mode, direction, (0.1, 0.2), 0.5).unwrap()
}

fn spec(count: usize, goal: GoalRule, seed: u64) -> SwarmSpec {
    SwarmSpec {
        count,
        start: square(0.0, 0.0, 60.0, 40.0),
        goal,
        seed,
    }
}

fn least_centre_distance(points: &[DVec2]) -> f64 {
    let mut least = f64::INFINITY;
    for (i, p) in points.iter().enumerate() {
        for q in &points[i + 1..] {
            least = least.min(p.distance(*q));
        }
    }
    least
}

#[test]
fn starts_keep_apart_inside_the_region_and_repeat_for_a_seed() {
    let s = spec(500, GoalRule::Opposite, 3);
    let swarm = s.generate(0.5).unwrap();
    assert_eq!(swarm.len(), 500);
    assert!(swarm.positions.iter().all(|&q| s.start.contains(q)));
    assert!(least_centre_distance(&swarm.positions) >= 2.0 * 0.5 * (1.0 + MIN_GAP));
    assert!(least_centre_distance(&swarm.goals) >= 2.0 * 0.5 * (1.0 + MIN_GAP));
    assert_eq!(swarm, s.generate(0.5).unwrap());
    assert_ne!(
        swarm,
        spec(500, GoalRule::Opposite, 4).generate(0.5).unwrap()
    );
    assert_eq!(swarm.arrived_count(), 0);
}

#[test]
fn goals_follow_their_rule() {
    let centre = DVec2::new(30.0, 20.0);
    let opposite = spec(50, GoalRule::Opposite, 1).generate(0.5).unwrap();
    for (q, g) in opposite.positions.iter().zip(&opposite.goals) {
        assert!((*q + *g - 2.0 * centre).length() < 1e-12);
    }
    let mx = spec(50, GoalRule::MirrorX, 1).generate(0.5).unwrap();
    for (q, g) in mx.positions.iter().zip(&mx.goals) {
        assert_eq!((q.y, q.x + g.x), (g.y, 2.0 * centre.x));
    }
    let my = spec(50, GoalRule::MirrorY, 1).generate(0.5).unwrap();
    for (q, g) in my.positions.iter().zip(&my.goals) {
        assert_eq!((q.x, q.y + g.y), (g.x, 2.0 * centre.y));
    }
    let region = square(100.0, 100.0, 130.0, 120.0);
    let r = spec(50, GoalRule::Region(region), 1).generate(0.5).unwrap();
    assert!(r.goals.iter().all(|&g| region.contains(g)));
}

#[test]
fn too_many_robots_for_the_region_are_refused_with_what_fits() {
    // 60 × 40 at centres 1.5 apart holds 40 × 26 = 1,040 robots.
    let e = spec(2000, GoalRule::Opposite, 0).generate(0.5).unwrap_err();
    assert!(
        e.contains("start region") && e.contains("at most 1040"),
        "{e}"
    );
    assert!(spec(1040, GoalRule::Opposite, 0).generate(0.5).is_ok());
    let tiny = GoalRule::Region(square(0.0, 0.0, 3.0, 3.0));
    let e = spec(10, tiny, 0).generate(0.5).unwrap_err();
    assert!(e.contains("goal region"), "{e}");
}

#[test]
fn the_swarm_table_reads_and_names_the_key_it_refuses() {
    let read = |text: &str| toml::from_str::<SwarmTable>(text).unwrap().validate();
    let ok = read("count = 20\nstart = [0, 0, 10, 10]\ngoal = \"mirror-x\"\nseed = 5").unwrap();
    assert_eq!((ok.count, ok.goal, ok.seed), (20, GoalRule::MirrorX, 5));
    let region = read("count = 2\nstart = [0, 0, 10, 10]\ngoal = [20, 0, 30, 10]").unwrap();
    assert_eq!(region.goal, GoalRule::Region(square(20.0, 0.0, 30.0, 10.0)));
    assert_eq!(region.seed, 0);
    let cases = [
        (
            "count = 0\nstart = [0, 0, 1, 1]\ngoal = \"opposite\"",
            "swarm.count",
        ),
        (
            "count = 3\nstart = [0, 0, 0, 1]\ngoal = \"opposite\"",
            "swarm.start",
        ),
        (
            "count = 3\nstart = [0, 0, 1, 1]\ngoal = \"sideways\"",
            "swarm.goal",
        ),
        (
            "count = 3\nstart = [0, 0, 1, 1]\ngoal = [5, 5, 4, 6]",
            "swarm.goal",
        ),
    ];
    for (text, key) in cases {
        let e = read(text).unwrap_err();
        assert!(e.starts_with(key), "{text}: {e}");
    }
    let unknown = toml::from_str::<SwarmTable>(
        "count = 3\nstart = [0, 0, 1, 1]\ngoal = \"opposite\"\nspeed = 2",
    );
    assert!(unknown.is_err());
}

#[test]
fn modes_a_swarm_cannot_step_are_refused() {
    let gains = Scene::default_scene().gains;
    let make = |mode, direction| SwarmRule::new(gains, mode, direction, (1.0, 1.0), 0.5);
    for mode in [FieldMode::Harmonic, FieldMode::GeCui, FieldMode::Navigation] {
        let e = make(mode, Direction::Cw).unwrap_err();
        assert!(e.contains("field.mode"), "{e}");
    }
    let e = make(FieldMode::Vortex, Direction::Auto).unwrap_err();
    assert!(e.contains("field.direction"), "{e}");
    assert!(make(FieldMode::Conventional, Direction::Auto).is_ok());
    assert!(SwarmRule::new(gains, FieldMode::Vortex, Direction::Cw, (0.0, 1.0), 0.5).is_err());
}

#[test]
fn binned_steps_equal_all_pairs_steps_bit_for_bit() {
    let modes = [
        (FieldMode::Conventional, Direction::Cw),
        (FieldMode::Vortex, Direction::Cw),
        (FieldMode::Vortex, Direction::Ccw),
        (FieldMode::Hybrid, Direction::Ccw),
    ];
    for (seed, (mode, direction)) in modes.into_iter().enumerate() {
        let rule = rule(mode, direction);
        let goal = [GoalRule::Opposite, GoalRule::MirrorX, GoalRule::MirrorY][seed % 3];
        let mut binned = spec(600, goal, seed as u64).generate(0.5).unwrap();
        let mut all_pairs = binned.clone();
        for step in 0..40 {
            let a = binned.step(&rule);
            let b = all_pairs.step_all_pairs(&rule);
            assert_eq!(a, b, "{mode} step {step}");
            assert_eq!(binned, all_pairs, "{mode} step {step}");
        }
        assert!(binned.positions.iter().all(|q| q.is_finite()));
        assert!(binned.report(&rule).min_separation.is_some());
    }
}

#[test]
fn robots_far_outside_the_start_box_still_find_their_neighbours() {
    // A sparse swarm, two close pairs far apart: the cells coarsen, and the pairs still repel.
    let rule = rule(FieldMode::Conventional, Direction::Cw);
    let positions = vec![
        DVec2::new(0.0, 0.0),
        DVec2::new(1.5, 0.0),
        DVec2::new(5000.0, -3000.0),
        DVec2::new(5000.0, -2998.6),
    ];
    let mut binned = Swarm::new(positions.clone(), positions.clone());
    let mut all_pairs = binned.clone();
    let report = binned.step(&rule);
    assert_eq!(report, all_pairs.step_all_pairs(&rule));
    assert_eq!(binned, all_pairs);
    assert!(
        (report.min_separation.unwrap() - 0.4).abs() < 1e-9,
        "{report:?}"
    );
}

#[test]
fn arrived_robots_stay_and_still_repel() {
    let rule = rule(FieldMode::Conventional, Direction::Cw);
    let goal = DVec2::new(0.0, 0.0);
    // Robot 0 sits on its goal; robot 1 is pulled toward robot 0's spot and is pushed back.
    let mut swarm = Swarm::new(
        vec![goal, DVec2::new(1.2, 0.0)],
        vec![goal, DVec2::new(0.0, 0.0)],
    );
    let first = swarm.step(&rule);
    assert_eq!(first.arrived, 0, "flags are set by a step");
    assert_eq!(swarm.positions[0], goal);
    assert!(swarm.arrived[0]);
    for _ in 0..200 {
        swarm.step(&rule);
    }
    assert_eq!(swarm.positions[0], goal);
    assert!(
        !swarm.arrived[1],
        "robot 1 cannot reach a goal robot 0 holds"
    );
    assert!(swarm.positions[1].x > 1.0, "{:?}", swarm.positions[1]);
}

#[test]
fn a_vortex_swap_brings_robots_home_without_collisions() {
    let rule = rule(FieldMode::Vortex, Direction::Cw);
    let s = SwarmSpec {
        count: 40,
        start: square(0.0, 0.0, 30.0, 30.0),
        goal: GoalRule::MirrorX,
        seed: 9,
    };
    let mut swarm = s.generate(0.5).unwrap();
    let reports = swarm.run(&rule, 3000);
    let closest = reports
        .iter()
        .filter_map(|r| r.min_separation)
        .fold(f64::INFINITY, f64::min);
    assert!(closest > 0.0, "robots overlapped: {closest}");
    assert!(
        swarm.arrived_count() >= 36,
        "{} arrived",
        swarm.arrived_count()
    );
}

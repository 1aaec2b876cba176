//! Properties over random valid scenes and random input bytes: nothing is ever non-finite, every
//! run ends in one of its outcomes, and no input makes scene parsing panic. On crowded random
//! scenes (10^3–10^4 obstacles) the spatial index changes nothing: its field, bodies, plans and
//! grids are the exhaustive evaluation's.

use glam::DVec2;
use proptest::prelude::*;
use vortex_apf::field::evaluate;
use vortex_apf::geometry::signed_distance;
use vortex_apf::grid::{FieldGrid, GridSpec};
use vortex_apf::obstacle_index::ObstacleIndex;
use vortex_apf::planner::{plan, plan_with, Outcome, Prepared};
use vortex_apf::random_scene::{RandomSceneSpec, ShapeKind};
use vortex_apf::rng::Rng;
use vortex_apf::scene::{Direction, FieldMode, Scene, Shape, BUILTIN_SCENES};

fn scene_strategy() -> impl Strategy<Value = Scene> {
    (
        any::<u64>(),
        0usize..25,
        proptest::sample::subsequence(ShapeKind::ALL.to_vec(), 1..=3),
        any::<bool>(),
        0usize..3,
        0usize..3,
    )
        .prop_map(|(seed, count, shapes, aligned, mode, direction)| {
            let mut scene =
                RandomSceneSpec::new(count, shapes, aligned).generate(&mut Rng::new(seed));
            scene.field.mode = FieldMode::ALL[mode];
            scene.field.direction = [Direction::Cw, Direction::Ccw, Direction::Auto][direction];
            scene
        })
}

/// Positions where singularities hide: centres, vertices, the goal, bounds corners, plus random.
fn awkward_points(scene: &Scene, seed: u64) -> Vec<DVec2> {
    let mut points = vec![scene.goal, scene.start, scene.bounds.min, scene.bounds.max];
    for o in &scene.obstacles {
        points.push(o.centroid());
        if let Shape::Polygon { vertices, .. } = &o.shape {
            points.extend(vertices);
        }
    }
    let mut rng = Rng::new(seed);
    let size = scene.bounds.size();
    points.extend(
        (0..64).map(|_| scene.bounds.min + DVec2::new(rng.unit() * size.x, rng.unit() * size.y)),
    );
    points
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn the_field_is_finite_everywhere(scene in scene_strategy(), seed in any::<u64>()) {
        for q in awkward_points(&scene, seed) {
            let s = evaluate(&scene, q);
            for v in [s.u_a, s.u_r, s.u_t, s.f_a.x, s.f_a.y, s.f_r.x, s.f_r.y, s.f_v.x, s.f_v.y, s.f_t.x, s.f_t.y] {
                prop_assert!(v.is_finite(), "non-finite field at {q}: {s:?}");
            }
        }
    }

    #[test]
    fn every_run_ends_in_one_outcome_and_reached_paths_stay_clear(scene in scene_strategy()) {
        let r = plan(&scene);
        prop_assert!(r.iterations <= scene.planner.max_iterations);
        prop_assert!(r.path.iter().all(|p| p.is_finite()));
        match r.outcome {
            Outcome::Reached => {
                prop_assert!(r.distance_to_goal <= scene.planner.goal_tolerance);
                for p in &r.path {
                    prop_assert!(scene.obstacle_containing(*p).is_none(), "reached path enters a body at {p}");
                }
            }
            Outcome::Trapped => prop_assert!(r.trap.is_some()),
            Outcome::Collided => {
                let i = r.collided_with.unwrap();
                let end = *r.path.last().unwrap();
                prop_assert!(signed_distance(&scene.obstacles[i].shape, end) < scene.body_margin(&scene.obstacles[i]) + 1e-12);
            }
            Outcome::IterationLimit => prop_assert_eq!(r.iterations, scene.planner.max_iterations),
            Outcome::Unreachable => prop_assert_eq!(r.iterations, 0),
        }
    }

    #[test]
    fn parsing_arbitrary_bytes_never_panics(bytes in proptest::collection::vec(any::<u8>(), 0..400)) {
        let text = String::from_utf8_lossy(&bytes);
        let _ = Scene::from_toml_str(&text, "fuzz.toml", &[]);
    }

    #[test]
    fn mutated_scenes_are_parsed_or_refused_never_panic(
        which in 0usize..BUILTIN_SCENES.len(),
        cut in any::<prop::sample::Index>(),
        insert in "[ -~\n]{0,12}",
    ) {
        let text = BUILTIN_SCENES[which].1;
        let mut at = cut.index(text.len() + 1);
        while !text.is_char_boundary(at) {
            at -= 1;
        }
        let mutated = format!("{}{}{}", &text[..at], insert, &text[at..]);
        if let Err(e) = Scene::from_toml_str(&mutated, "mutated.toml", &[]) {
            let message = e.to_string();
            prop_assert!(message.starts_with("mutated.toml"), "{message}");
            prop_assert!(message.lines().count() <= 3, "{message}");
        }
    }
}

/// A random scene of `count` obstacles of every shape in a world sized for about one obstacle's
/// influence per position on average: crowded enough that every step meets obstacles, sparse
/// enough that robots travel.
fn crowded_scene(seed: u64, count: usize) -> Scene {
    let mut spec = RandomSceneSpec::new(count, ShapeKind::ALL.to_vec(), seed.is_multiple_of(2));
    spec.world = 40.0 * (count as f64).sqrt();
    RandomSceneSpec::generate(&spec, &mut Rng::new(seed))
}

#[test]
fn the_index_gives_the_unindexed_field_and_bodies_on_crowded_scenes() {
    for (seed, count) in [(1, 1_000), (2, 3_000), (3, 10_000)] {
        let scene = crowded_scene(seed, count);
        let index = ObstacleIndex::new(&scene);
        let bins = index.bins().expect("a built index has bins");
        assert!(
            bins.count[0] > 8 && bins.count[1] > 8,
            "{count} obstacles: {:?}",
            bins.count
        );
        // Every centre and vertex of the smaller scenes, a sample of them in the larger.
        let step = (count / 1_000).max(1);
        let mut points: Vec<DVec2> = awkward_points(&scene, seed)
            .into_iter()
            .step_by(step)
            .collect();
        let mut rng = Rng::new(seed);
        let size = scene.bounds.size();
        // Beyond the bounds too: the robot may leave them.
        points.extend((0..4000).map(|_| {
            scene.bounds.min - 0.1 * size + DVec2::new(rng.unit(), rng.unit()) * 1.2 * size
        }));
        let mut felt = 0;
        for q in points {
            let (fast, slow) = (index.evaluate(q), evaluate(&scene, q));
            for (a, b) in [
                (fast.u_t, slow.u_t),
                (fast.f_t.x, slow.f_t.x),
                (fast.f_t.y, slow.f_t.y),
                (fast.f_r.x, slow.f_r.x),
                (fast.f_v.y, slow.f_v.y),
            ] {
                assert!(
                    (a - b).abs() <= 1e-12 * b.abs(),
                    "{count} obstacles, at {q}: {fast:?} vs {slow:?}"
                );
            }
            // In fact the same sum, term for term.
            assert_eq!(fast, slow, "{count} obstacles, at {q}");
            assert_eq!(
                index.obstacle_containing(q),
                scene.obstacle_containing(q),
                "{count} obstacles, at {q}"
            );
            // Every obstacle within its ρ0 is a candidate.
            let near: Vec<usize> = index.near(q).collect();
            assert!(near.windows(2).all(|w| w[0] < w[1]));
            for (i, o) in scene.obstacles.iter().enumerate() {
                if signed_distance(&o.shape, q) <= o.rho0 {
                    assert!(near.binary_search(&i).is_ok(), "obstacle {i} at {q}");
                    felt += 1;
                }
            }
        }
        assert!(
            felt > 1000,
            "{count} obstacles: the probes must feel obstacles"
        );
    }
}

#[test]
fn indexed_plans_equal_exhaustive_ones_on_crowded_scenes() {
    let mut outcomes = std::collections::BTreeSet::new();
    for (seed, count) in [(11, 1_000), (12, 2_000), (13, 4_000), (14, 10_000)] {
        for (mode, direction) in [
            (FieldMode::Vortex, Direction::Auto),
            (FieldMode::Conventional, Direction::Cw),
            (FieldMode::Hybrid, Direction::Ccw),
        ] {
            let mut scene = crowded_scene(seed, count);
            scene.field.mode = mode;
            scene.field.direction = direction;
            let fast = plan(&scene);
            let slow = plan_with(
                &Prepared {
                    index: ObstacleIndex::exhaustive(&scene),
                    guide: None,
                },
                scene.start,
            );
            let what = format!("{count} obstacles, {mode} {direction}");
            assert_eq!(fast.outcome, slow.outcome, "{what}");
            assert_eq!(fast.iterations, slow.iterations, "{what}");
            assert_eq!(fast.collided_with, slow.collided_with, "{what}");
            assert_eq!(fast.path.len(), slow.path.len(), "{what}");
            for (a, b) in fast.path.iter().zip(&slow.path) {
                assert!(a.distance(*b) <= 1e-6, "{what}: {a} vs {b}");
            }
            // The clearances, found from the whole path after the run, are the minima over its
            // points.
            for (i, o) in scene.obstacles.iter().enumerate() {
                let brute = fast
                    .path
                    .iter()
                    .map(|&p| signed_distance(&o.shape, p))
                    .fold(f64::INFINITY, f64::min);
                assert_eq!(fast.min_clearance[i], brute, "{what}, obstacle {i}");
            }
            assert_eq!(fast, slow, "{what}");
            outcomes.insert(fast.outcome.name());
        }
    }
    assert!(
        outcomes.len() >= 2,
        "the runs must end in different ways: {outcomes:?}"
    );
}

#[test]
fn indexed_cpu_grids_equal_the_unindexed_model() {
    for (seed, count) in [(21, 2_000), (22, 10_000)] {
        let scene = crowded_scene(seed, count);
        let spec = GridSpec::new(scene.bounds, 96, 80).unwrap();
        let grid = FieldGrid::cpu(&scene, spec);
        for j in 0..spec.height {
            for i in 0..spec.width {
                let s = evaluate(&scene, spec.position(i, j));
                let k = spec.index(i, j);
                assert_eq!(
                    (grid.potential[k], grid.force_x[k], grid.force_y[k]),
                    (s.u_t as f32, s.f_t.x as f32, s.f_t.y as f32),
                    "{count} obstacles, cell ({i}, {j})"
                );
            }
        }
    }
}

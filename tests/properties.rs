//! Properties over random valid scenes and random input bytes: nothing is ever non-finite, every
//! run ends in one of its outcomes, and no input makes scene parsing panic.

use glam::DVec2;
use proptest::prelude::*;
use vortex_apf::field::evaluate;
use vortex_apf::geometry::signed_distance;
use vortex_apf::planner::{plan, Outcome};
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
        if let Shape::Polygon { vertices } = &o.shape {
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

//! Tests of the remedy fields (`remedies.rs`) through the rest of the model: their gradients,
//! the planner on the traps they remove, and `critical` on the navigation function's minima.
//! A module of their own, beside the model's, because they use modules that use `remedies`.

use glam::DVec2;

use crate::critical;
use crate::field::{evaluate, StationaryKind};
use crate::grid::{FieldGrid, GridSpec};
use crate::remedies::*;
use crate::scene::{FieldMode, DEFAULT_NAV_K};
use crate::scene::{Scene, Shape};

fn minima(scene: &Scene, n: u32) -> Vec<[f64; 2]> {
    let grid = FieldGrid::cpu(scene, GridSpec::new(scene.bounds, n, n).unwrap());
    critical::find(scene, &grid)
        .into_iter()
        .filter(|p| p.kind == StationaryKind::Minimum)
        .map(|p| p.position)
        .collect()
}

/// A world of `count` disjoint discs in a 400 × 400 box, each clear of start and goal by 10.
fn disc_world(seed: u64, count: usize) -> Scene {
    let mut rng = crate::rng::Rng::new(seed);
    let mut scene = Scene::builtin("sarog").unwrap();
    scene.field.mode = FieldMode::Navigation;
    scene.start = DVec2::new(rng.range(20.0, 380.0), rng.range(20.0, 380.0));
    scene.goal = DVec2::new(rng.range(20.0, 380.0), rng.range(20.0, 380.0));
    let template = scene.obstacles[0].clone();
    scene.obstacles.clear();
    let mut tries = 0;
    while scene.obstacles.len() < count && tries < 10_000 {
        tries += 1;
        let center = DVec2::new(rng.range(40.0, 360.0), rng.range(40.0, 360.0));
        let radius = rng.range(8.0, 35.0);
        let clear_of_ends = [scene.start, scene.goal]
            .iter()
            .all(|p| p.distance(center) > radius + 10.0);
        let disjoint = scene.obstacles.iter().all(|o| match o.shape {
            Shape::Circle {
                center: c,
                radius: r,
            } => c.distance(center) > r + radius + 10.0,
            _ => true,
        });
        if clear_of_ends && disjoint {
            scene.obstacles.push(crate::scene::Obstacle {
                shape: Shape::Circle { center, radius },
                ..template.clone()
            });
        }
    }
    scene
}

/// Central-difference check of F_t = −∇U_t at `points`; returns how many were inside some
/// obstacle's influence (where the remedy's own terms are non-zero).
fn check_gradient(scene: &Scene, points: &[DVec2], tolerance: f64) -> usize {
    let h = 1e-5;
    let u = |p: DVec2| evaluate(scene, p).u_t;
    let mut felt = 0;
    for &q in points {
        let s = evaluate(scene, q);
        let grad = DVec2::new(
            (u(q + DVec2::X * h) - u(q - DVec2::X * h)) / (2.0 * h),
            (u(q + DVec2::Y * h) - u(q - DVec2::Y * h)) / (2.0 * h),
        );
        let err = (s.f_t + grad).length();
        assert!(
            err <= tolerance * (1e-12 + s.f_t.length() + grad.length()),
            "{} at {q}: F_t {:?} vs −∇U {:?}",
            scene.field.mode,
            s.f_t,
            -grad
        );
        if s.f_r.length() > 0.0 {
            felt += 1;
        }
    }
    felt
}

/// A ring of points about each disc of `scene`, at `gaps` beyond its boundary.
fn around_discs(scene: &Scene, gaps: &[f64]) -> Vec<DVec2> {
    let mut points = Vec::new();
    for o in &scene.obstacles {
        let radius = o.extent();
        for &gap in gaps {
            for a in 0..12 {
                let angle = a as f64 * 0.52 + 0.1;
                points.push(o.centroid() + DVec2::from_angle(angle) * (radius + gap));
            }
        }
    }
    points
}

#[test]
fn ge_cui_force_is_minus_the_gradient_of_its_potential() {
    for n in [2.0, 0.5, 3.0] {
        let mut scene = Scene::builtin("near-goal").unwrap();
        scene.field.mode = FieldMode::GeCui;
        scene.gains.ge_cui_n = n;
        let points = around_discs(&scene, &[3.0, 11.0, 25.0]);
        let felt = check_gradient(&scene, &points, 1e-5);
        assert!(felt > 40, "n = {n}: only {felt} points inside an influence");
    }
}

#[test]
fn ge_cui_repulsion_vanishes_at_the_goal_and_is_conventional_times_d_to_the_n() {
    let scene = Scene::builtin("near-goal").unwrap();
    let g = scene.gains;
    let at_goal = ge_cui_repulsion(&g, scene.goal, scene.goal, (10.0, DVec2::X), 40.0);
    assert_eq!(at_goal, (0.0, DVec2::ZERO));
    let q = DVec2::new(190.0, 150.0);
    let (u, _) = ge_cui_repulsion(&g, scene.goal, q, (10.0, DVec2::Y), 40.0);
    let (u_conventional, _) = crate::field::repulsion(&g, 10.0, DVec2::Y, 40.0);
    let d = q.distance(scene.goal);
    assert!((u - u_conventional * d * d).abs() <= 1e-9 * u);
}

#[test]
fn ge_cui_frees_the_near_goal_trap() {
    // The goal's neighbour alone: the scene's second disc, nearly on the start–goal line,
    // makes a SAROG saddle of its own, which Ge & Cui's repulsion does not claim to remove.
    // With the scene's k_r = 2·10⁵, dⁿ (d ≈ 20 near the goal) makes the repulsion hundreds
    // of times stronger and a minimum of its own forms on the ρ0 ring: Ge & Cui's gains are
    // for d of order one. k_r = 2·10⁴ and n = 1 keep the conventional trap (the robot stops
    // 2.5 short of the goal) and let the remedy show.
    let mut scene = Scene::builtin("near-goal").unwrap();
    scene.obstacles.truncate(1);
    scene.gains.k_r = 2e4;
    scene.gains.ge_cui_n = 1.0;
    scene.field.mode = FieldMode::Conventional;
    let conventional = crate::planner::plan(&scene);
    assert_ne!(conventional.outcome, crate::planner::Outcome::Reached);
    scene.field.mode = FieldMode::GeCui;
    let ge_cui = crate::planner::plan(&scene);
    assert_eq!(
        ge_cui.outcome,
        crate::planner::Outcome::Reached,
        "{ge_cui:?}"
    );
    assert!(conventional.distance_to_goal > 2.0 * scene.planner.goal_tolerance);
}

#[test]
fn navigation_force_is_minus_the_gradient_of_phi() {
    for name in ["sarog", "near-goal", "narrow-gap"] {
        let mut scene = Scene::builtin(name).unwrap();
        scene.field.mode = FieldMode::Navigation;
        scene.gains.nav_k = 2.0;
        let mut points = around_discs(&scene, &[3.0, 30.0]);
        points.push(scene.start);
        points.push(scene.goal + DVec2::new(5.0, -3.0));
        let felt = check_gradient(&scene, &points, 1e-4);
        assert!(felt > 20, "{name}");
    }
}

#[test]
fn navigation_is_finite_on_the_goal_bodies_and_the_worlds_edge() {
    let mut scene = disc_world(3, 5);
    scene.obstacles[0].shape = Shape::Point {
        center: DVec2::new(200.0, 200.0),
    };
    let mut points: Vec<DVec2> = scene.obstacles.iter().map(|o| o.centroid()).collect();
    points.extend([scene.goal, scene.bounds.min, scene.bounds.max]);
    points.push(DVec2::new(-500.0, 900.0));
    for q in points {
        let s = evaluate(&scene, q);
        for v in [s.u_t, s.f_t.x, s.f_t.y, s.f_a.x, s.f_r.y] {
            assert!(v.is_finite(), "{q}: {s:?}");
        }
        assert!((0.0..=1.0).contains(&s.u_t), "φ = {} at {q}", s.u_t);
    }
}

#[test]
fn the_default_k_is_the_smallest_that_leaves_only_the_goals_minimum() {
    let one_minimum = |name: &str, k: f64| {
        let mut scene = Scene::builtin(name).unwrap();
        scene.field.mode = FieldMode::Navigation;
        scene.gains.nav_k = k;
        let m = minima(&scene, 200);
        m.len() == 1 && DVec2::from(m[0]).distance(scene.goal) < 1e-6
    };
    let names = ["sarog", "near-goal", "narrow-gap"];
    for name in names {
        assert!(one_minimum(name, DEFAULT_NAV_K), "{name}");
    }
    assert!(!names.iter().all(|n| one_minimum(n, DEFAULT_NAV_K - 1.0)));
}

#[test]
fn navigation_has_one_minimum_on_random_disjoint_disc_worlds() {
    for seed in 0..12 {
        let scene = disc_world(seed, 3 + seed as usize % 4);
        let m = minima(&scene, 200);
        assert_eq!(m.len(), 1, "seed {seed}: minima {m:?}");
        assert!(
            DVec2::from(m[0]).distance(scene.goal) < 1e-6,
            "seed {seed}: {m:?}"
        );
    }
}

#[test]
fn navigation_refuses_polygons_and_maps_naming_the_first() {
    let u = Scene::builtin("u-trap").unwrap();
    let e = u.check_mode(FieldMode::Navigation, "u.toml").unwrap_err();
    let text = e.to_string();
    assert!(
        text.starts_with("u.toml: key `obstacles[0]`: is a polygon"),
        "{text}"
    );
    assert!(u.check_mode(FieldMode::GeCui, "u.toml").is_ok());
    let tb3 = Scene::builtin("tb3-world").unwrap();
    let text = tb3
        .check_mode(FieldMode::Navigation, "tb3")
        .unwrap_err()
        .to_string();
    assert!(text.contains("key `map`"), "{text}");
    let file = "bounds = [0.0, 0.0, 10.0, 10.0]\nstart = [1.0, 1.0]\ngoal = [9.0, 9.0]\n\
        [gains]\nk_a = 1.0\nk_r = 1.0\nrho0 = 2.0\n[field]\nmode = \"navigation\"\n\
        [[obstacles]]\ncenter = [5.0, 5.0]\n[[obstacles]]\nvertices = [[2.0, 6.0], [3.0, 6.0], [2.5, 7.0]]\n";
    let text = Scene::from_toml_str(file, "s.toml", &[])
        .unwrap_err()
        .to_string();
    assert!(
        text.starts_with("s.toml: key `obstacles[1]`: is a polygon"),
        "{text}"
    );
}

#[test]
fn remedy_gains_are_validated_with_their_key() {
    for (set, key) in [
        ("gains.ge_cui_n=0", "gains.ge_cui_n"),
        ("gains.nav_k=0.5", "gains.nav_k"),
        ("field.world=[0.0, 0.0, -1.0]", "field.world"),
        ("planner.walk_steps=0", "planner.walk_steps"),
        ("planner.lookahead=-1", "planner.lookahead"),
        ("planner.escape=jump", "planner.escape"),
    ] {
        let e = Scene::load(Some("sarog"), &[set.to_string()]).unwrap_err();
        assert!(e.to_string().contains(key), "{set}: {e}");
    }
    let s = Scene::load(Some("sarog"), &["field.world=[1.0, 2.0, 300.0]".into()]).unwrap();
    assert_eq!(s.navigation_world(), (DVec2::new(1.0, 2.0), 300.0));
    let back = Scene::from_toml_str(&s.to_toml_string(), "back", &[]).unwrap();
    assert_eq!(back, s);
}

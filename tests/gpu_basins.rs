//! The GPU basin map (shaders/basins.wgsl) against the f64 planner (src/planner.rs) on a sampled
//! subset of cells: the paper's scene and seeded random scenes, in every mode; and whole maps
//! against the CPU map (`basins_cpu`) where `auto` latches thousands of bodies, or overflows
//! its latch tables on purpose.
//!
//! f32 and f64 trajectories part ways where the flow splits (a saddle, a stall, the rim of a
//! body), so outcomes may disagree there; the test counts those cells and bounds their share.
//! These tests need an adapter; with none they fail. Run them with `WGPU_BACKEND=vulkan`
//! (lavapipe) and `WGPU_BACKEND=gl` (llvmpipe).

mod common;

use std::sync::OnceLock;

use common::basin_agreement::{
    assert_agrees, check_against_cpu_map, iterations_close, Agreement, MAX_DISAGREEMENT,
};
use common::shared_gpu;
use glam::DVec2;
use vortex_apf::basins::{basins_cpu, BasinMap};
use vortex_apf::evaluator::{Backend, Evaluator};
use vortex_apf::geometry::Shape;
use vortex_apf::gpu::basins::{LatchStore, LATCH_SLOTS};
use vortex_apf::gpu::model::SceneData;
use vortex_apf::gpu::BasinPipeline;
use vortex_apf::grid::GridSpec;
use vortex_apf::planner::{plan_from, Outcome};
use vortex_apf::random_scene::{RandomSceneSpec, ShapeKind};
use vortex_apf::rng::Rng;
use vortex_apf::scene::{Direction, FieldMode, Scene};

/// Largest share of cells whose outcome may differ on the navigation function, measured at 2.05% on `sarog` (lavapipe). The cells that
/// part are the ones on the line through obstacle 2 and the goal, which runs through cell centres
/// on the diagonal: a start exactly on it is on the stable line of the saddle behind obstacle 2,
/// so the f64 robot, whose steps keep it exactly collinear, stops at the saddle, while f32's
/// rounding puts the GPU robot off the line, from where it slides round to the goal (the CPU map
/// traps that whole diagonal, 0.4% of a 128² map; the GPU map 0.1%). The allowance is kept just
/// above the measurement.
const MAX_NAVIGATION_DISAGREEMENT: f64 = 0.025;

fn max_disagreement(mode: FieldMode) -> f64 {
    match mode {
        FieldMode::Navigation => MAX_NAVIGATION_DISAGREEMENT,
        _ => MAX_DISAGREEMENT,
    }
}

/// The basin pipeline on the shared device, built once (panics, as the device does, without an
/// adapter).
fn pipeline() -> &'static BasinPipeline {
    static PIPELINE: OnceLock<BasinPipeline> = OnceLock::new();
    PIPELINE.get_or_init(|| BasinPipeline::new(shared_gpu()))
}

/// Plans with the f64 planner from every `stride`-th cell of the GPU map and compares.
fn compare(scene: &Scene, map: &BasinMap, stride: usize) -> Agreement {
    let spec = map.spec;
    let mut a = Agreement::default();
    for index in (0..spec.cells()).step_by(stride) {
        let (i, j) = (index as u32 % spec.width, index as u32 / spec.width);
        let cpu = plan_from(scene, spec.position(i, j));
        a.sampled += 1;
        if cpu.outcome != map.outcomes[index] {
            a.disagreeing += 1;
        } else if iterations_close(map.iterations[index], cpu.iterations as u32) {
            a.agreeing_close += 1;
        }
        if cpu.outcome == Outcome::Collided && cpu.iterations == 0 {
            assert_eq!(
                map.outcomes[index],
                Outcome::Collided,
                "{}: a start inside a body is a collision at once",
                scene.name
            );
            assert_eq!(map.iterations[index], 0);
        }
    }
    a
}

fn check(scene: &Scene, size: u32, stride: usize) {
    let spec = GridSpec::new(scene.bounds, size, size).unwrap();
    let map = pipeline()
        .compute(shared_gpu(), scene, spec)
        .unwrap_or_else(|e| panic!("GPU basin map failed: {e}"));
    assert_eq!(map.outcomes.len(), spec.cells());
    assert!(map.ends.iter().all(|e| e.is_finite()));
    let a = compare(scene, &map, stride);
    let what = format!(
        "{} ({}, {})",
        scene.name, scene.field.mode, scene.field.direction
    );
    assert_agrees(&what, &a, map.shares(), max_disagreement(scene.field.mode));
}

/// `base` in every mode it allows (navigation takes discs and points only: the paper's scene
/// has it, the random scenes with polygons do not; the solved `harmonic` field's robots descend
/// the f64 solve the planner does, from the model's cache) and each of `directions` where they
/// matter.
fn in_every_mode(base: &Scene, directions: &[Direction]) -> Vec<Scene> {
    let mut out = Vec::new();
    for mode in FieldMode::ALL {
        if base.check_mode(mode, &base.name).is_err() {
            continue;
        }
        let directions = if mode.has_vortex() {
            directions
        } else {
            &[Direction::Auto]
        };
        for &direction in directions {
            let mut s = base.clone();
            s.field.mode = mode;
            s.field.direction = direction;
            out.push(s);
        }
    }
    out
}

#[test]
fn paper_scene_agrees_with_the_planner_in_every_mode() {
    let base = Scene::default_scene();
    for scene in in_every_mode(&base, &[Direction::Cw, Direction::Ccw, Direction::Auto]) {
        check(&scene, 64, 3);
    }
}

#[test]
fn random_scenes_agree_with_the_planner_in_every_mode() {
    // The third, of discs and points only, is a sphere world: navigation's too.
    let spheres = vec![ShapeKind::Points, ShapeKind::Discs];
    for (seed, obstacles, shapes) in [
        (3, 8, ShapeKind::ALL.to_vec()),
        (7, 15, ShapeKind::ALL.to_vec()),
        (5, 6, spheres),
    ] {
        let spec = RandomSceneSpec::new(obstacles, shapes, seed == 3);
        let mut base = spec.generate(&mut Rng::new(seed));
        base.name = format!("random-{obstacles}-seed-{seed}");
        for scene in in_every_mode(&base, &[Direction::Auto, Direction::Ccw]) {
            check(&scene, 48, 3);
        }
    }
}

#[test]
fn refuses_what_the_shader_cannot_hold() {
    let mut scene = Scene::default_scene();
    scene.planner.stall_window = 500;
    let spec = GridSpec::new(scene.bounds, 8, 8).unwrap();
    let e = pipeline()
        .compute(shared_gpu(), &scene, spec)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("stall_window") && e.contains("--backend cpu"),
        "{e}"
    );
}

/// Runs long enough, in bins busy enough, that one robot's loops would pass the 65535 iterations
/// Mesa's llvmpipe allows one invocation (src/gpu/kernel.rs MAX_LOOP_ITERATIONS): the kernel
/// cuts them into rounds, and the map still agrees with the planner.
#[test]
fn long_runs_in_busy_bins_agree_with_the_planner() {
    let spec = RandomSceneSpec::new(40, ShapeKind::ALL.to_vec(), false);
    let mut base = spec.generate(&mut Rng::new(5));
    base.name = "random-40-long".into();
    base.planner.max_iterations = 3000;
    let data = SceneData::new(&base, &base.bounds).unwrap();
    let loops = base.planner.max_iterations as u64 * (2 * data.bin_visit_cost + 1);
    assert!(
        loops > 65535,
        "{loops} loop iterations: no round would be cut"
    );
    for scene in in_every_mode(&base, &[Direction::Auto, Direction::Ccw]) {
        check(&scene, 24, 1);
    }
}

/// `u-trap` with its U closed by a fourth wall, in harmonic mode: the box's inside is free space
/// the solve never reaches. The kernel knows those starts from the solved grid, before any
/// step, exactly where the f64 planner does, and runs every other start as the planner does.
#[test]
fn a_walled_in_region_is_unreachable_on_the_gpu_as_on_the_cpu() {
    let mut scene = Scene::builtin("u-trap").unwrap();
    let mut closing = scene.obstacles[1].clone();
    closing.shape = Shape::Polygon {
        vertices: [
            (130.0, 120.0),
            (150.0, 120.0),
            (150.0, 280.0),
            (130.0, 280.0),
        ]
        .map(|(x, y)| DVec2::new(x, y))
        .to_vec(),
        rounding: 0.0,
    };
    scene.obstacles.push(closing);
    scene.field.mode = FieldMode::Harmonic;
    let spec = GridSpec::new(scene.bounds, 64, 64).unwrap();
    let gpu = pipeline()
        .compute(shared_gpu(), &scene, spec)
        .unwrap_or_else(|e| panic!("GPU basin map failed: {e}"));
    let cpu = basins_cpu(&scene, spec);
    let unreachable = |map: &BasinMap| -> Vec<usize> {
        (0..map.outcomes.len())
            .filter(|&k| map.outcomes[k] == Outcome::Unreachable)
            .collect()
    };
    let inside = unreachable(&cpu);
    // The box's inside is 70 × 120 of the 400 × 400 bounds: 5% of the starts.
    assert!(
        inside.len() > spec.cells() / 25,
        "{} unreachable",
        inside.len()
    );
    assert_eq!(unreachable(&gpu), inside);
    assert!(inside.iter().all(|&k| gpu.iterations[k] == 0));
    check_against_cpu_map("closed u-trap (harmonic)", &gpu, &cpu);
}

/// 5,000 point obstacles at about the density of the README's 200,000-point scene (one within ρ0
/// of a spot on average), in `auto`: a robot latches a body every few steps, dozens on its way,
/// in a scene of more bodies than the kernel's old 1,024-body bitset could name. (Denser or
/// larger scenes part f32 from f64 paths more often with or without latching: at 10,000 points
/// on 900 × 900, a fixed ccw direction already differs in 5% of cells.)
fn many_points() -> Scene {
    let spec = RandomSceneSpec {
        world: 640.0,
        ..RandomSceneSpec::new(5_000, vec![ShapeKind::Points], false)
    };
    let mut scene = spec.generate(&mut Rng::new(11));
    scene.name = "points-5000".into();
    scene.gains.rho0 = 5.0;
    for o in &mut scene.obstacles {
        o.rho0 = 5.0;
    }
    scene.field.mode = FieldMode::Vortex;
    scene.field.direction = Direction::Auto;
    scene.planner.step = 1.0;
    scene.planner.max_iterations = 3200;
    scene.planner.goal_tolerance = 1.0;
    scene
}

#[test]
fn thousands_of_points_latch_on_the_gpu_and_match_the_cpu_map() {
    let scene = many_points();
    assert!(scene.body_count() > 1024);
    let spec = GridSpec::new(scene.bounds, 32, 32).unwrap();
    let evaluator = Evaluator::on(shared_gpu(), Backend::Gpu);
    let gpu = evaluator.basins(&scene, spec).unwrap();
    assert!(
        evaluator.on_gpu(),
        "the basin map of {} bodies fell back to the CPU",
        scene.body_count()
    );
    check_against_cpu_map(&scene.name, &gpu, &basins_cpu(&scene, spec));
    let latched = pipeline()
        .compute_latching(shared_gpu(), &scene, spec, LatchStore::Table(LATCH_SLOTS))
        .unwrap();
    assert_eq!(latched.map, gpu);
    eprintln!(
        "{} of {} robots planned on the CPU",
        latched.planned_on_cpu.len(),
        spec.cells()
    );
    assert!(latched.planned_on_cpu.len() * 20 < spec.cells());
}

/// Latch tables of a single slot: every robot that comes within ρ0 of two bodies overflows and is
/// planned on the CPU, and those cells are the reference's own; the rest stay the kernel's.
#[test]
fn robots_whose_latch_table_overflows_are_planned_on_the_cpu() {
    let spec = RandomSceneSpec::new(15, ShapeKind::ALL.to_vec(), false);
    let mut scene = spec.generate(&mut Rng::new(7));
    scene.name = "random-15-seed-7".into();
    scene.field.mode = FieldMode::Vortex;
    scene.field.direction = Direction::Auto;
    let spec = GridSpec::new(scene.bounds, 32, 32).unwrap();
    let cpu = basins_cpu(&scene, spec);
    let full = pipeline()
        .compute_latching(shared_gpu(), &scene, spec, LatchStore::Table(LATCH_SLOTS))
        .unwrap();
    assert!(full.planned_on_cpu.is_empty(), "{:?}", full.planned_on_cpu);
    // A scene this small latches in bitsets unless told otherwise: the same map.
    let bits = pipeline().compute(shared_gpu(), &scene, spec).unwrap();
    assert_eq!(bits, full.map);
    let tiny = pipeline()
        .compute_latching(shared_gpu(), &scene, spec, LatchStore::Table(1))
        .unwrap();
    let overflowed = &tiny.planned_on_cpu;
    assert!(
        !overflowed.is_empty() && overflowed.len() < spec.cells(),
        "{} of {} robots overflowed",
        overflowed.len(),
        spec.cells()
    );
    for &k in overflowed {
        let cell = |m: &BasinMap| (m.outcomes[k], m.iterations[k], m.ends[k]);
        assert_eq!(cell(&tiny.map), cell(&cpu), "cell {k}");
    }
    for k in (0..spec.cells()).filter(|k| !overflowed.contains(k)) {
        assert_eq!(tiny.map.outcomes[k], full.map.outcomes[k], "cell {k}");
        assert_eq!(tiny.map.iterations[k], full.map.iterations[k], "cell {k}");
    }
    check_against_cpu_map("one latch slot", &tiny.map, &cpu);
}

/// A robot with a radius on `narrow-gap` (wider than the gap) and on `tb3-world` (its map's
/// cells grown): the GPU map of the grown bodies is the CPU's.
#[test]
fn a_robot_with_a_radius_maps_on_the_gpu_as_on_the_cpu() {
    for (name, radius) in [("narrow-gap", "16"), ("tb3-world", "0.105")] {
        let scene = Scene::load(Some(name), &[format!("robot.radius={radius}")]).unwrap();
        let spec = GridSpec::new(scene.bounds, 48, 36).unwrap();
        let gpu = pipeline().compute(shared_gpu(), &scene, spec).unwrap();
        let what = format!("{name}, robot radius {radius}");
        check_against_cpu_map(&what, &gpu, &basins_cpu(&scene, spec));
    }
}

/// Unicycles (`robot.model`) stepped in lockstep by the kernel's drive: with no limits but the
/// speed, with turn and acceleration limits and a heading away from the goal, with a body wider
/// than `narrow-gap`'s gap, and with TurtleBot3's numbers on its map (for fewer periods): the GPU
/// map is the CPU's.
#[test]
fn a_unicycle_maps_on_the_gpu_as_on_the_cpu() {
    let unicycle = |name: &str, keys: &[&str]| {
        let mut sets = vec!["robot.model=unicycle".to_string()];
        sets.extend(keys.iter().map(|k| k.to_string()));
        (name.to_string(), Scene::load(Some(name), &sets).unwrap())
    };
    let cases = [
        unicycle("sarog", &[]),
        unicycle(
            "sarog",
            &["robot.w_max=1.5", "robot.a_max=40", "robot.heading=3.0"],
        ),
        unicycle("narrow-gap", &["robot.radius=16", "robot.alpha_max=20"]),
        unicycle(
            "tb3-world",
            // A dispatch a period: a software adapter takes a minute over the whole 3072.
            &[
                "robot.radius=0.105",
                "robot.v_max=0.22",
                "robot.w_max=2.84",
                "planner.max_iterations=600",
            ],
        ),
    ];
    for (name, scene) in cases {
        let spec = GridSpec::new(scene.bounds, 20, 16).unwrap();
        let gpu = pipeline().compute(shared_gpu(), &scene, spec).unwrap();
        let what = format!("{name}, unicycle {:?}", scene.robot.drive);
        check_against_cpu_map(&what, &gpu, &basins_cpu(&scene, spec));
    }
}

//! The GPU field (shaders/field.wgsl on the model in shaders/model.wgsl) against the CPU
//! reference (src/field.rs) on seeded random scenes with every shape, attractive law, mode and
//! direction, with both kernels.
//!
//! These tests need an adapter; with none they fail, saying how to get one. Run them on each
//! software driver: `WGPU_BACKEND=vulkan` (lavapipe) and `WGPU_BACKEND=gl` (llvmpipe).

mod common;

use std::sync::OnceLock;

use common::{setup_variants, shared_gpu};
use glam::DVec2;
use vortex_apf::field;
use vortex_apf::geometry::{distance_and_normal, signed_distance};
use vortex_apf::gpu::{FieldPipeline, Kernel};
use vortex_apf::grid::{FieldGrid, GridSpec};
use vortex_apf::random_scene::{RandomSceneSpec, ShapeKind};
use vortex_apf::remedies;
use vortex_apf::rng::Rng;
use vortex_apf::scene::{AttractiveLaw, Bounds, Direction, FieldMode, Scene, Shape};

const EVERY_LAW: [AttractiveLaw; 3] = [
    AttractiveLaw::Quadratic,
    AttractiveLaw::Conic,
    AttractiveLaw::Hybrid,
];

/// Largest relative error allowed, away from the clamped singularities.
const TOLERANCE: f64 = 1e-4;
/// The same for Ge & Cui's repulsion: its dⁿ makes U_r the largest term by far, so the f32
/// error of ρ (a few ulps of the world's coordinates, through 1/ρ − 1/ρ0) is no longer diluted
/// by the attraction, as it is in the other modes. Measured: up to 1.3e-4 on lavapipe.
const GE_CUI_TOLERANCE: f64 = 3e-4;

fn tolerance(mode: FieldMode) -> f64 {
    match mode {
        FieldMode::GeCui => GE_CUI_TOLERANCE,
        _ => TOLERANCE,
    }
}

/// The field pipeline on the shared device, built once (panics, as the device does, without an
/// adapter).
fn pipeline() -> &'static FieldPipeline {
    static PIPELINE: OnceLock<FieldPipeline> = OnceLock::new();
    PIPELINE.get_or_init(|| FieldPipeline::new(shared_gpu()))
}

fn gpu_grid(scene: &Scene, spec: GridSpec, kernel: Kernel) -> FieldGrid {
    pipeline()
        .compute(shared_gpu(), scene, spec, kernel)
        .unwrap_or_else(|e| panic!("GPU field failed: {e}"))
}

/// A random valid scene from the library's generator (points, discs and convex polygons), made
/// harder for f32: bounds of random size with gains to match, the generator's world reaching a
/// tenth of the bounds' side past them on every side so some obstacles lie outside the bounds,
/// some obstacles with their own ρ0, and for odd seeds the whole scene shifted far from the
/// origin.
fn random_scene(seed: u64) -> Scene {
    random_scene_of(seed, &ShapeKind::ALL)
}

/// [`random_scene`] with obstacles of the given kinds only.
fn random_scene_of(seed: u64, shapes: &[ShapeKind]) -> Scene {
    let mut rng = Rng::new(seed);
    let size = rng.range(50.0, 500.0);
    let count = 3 + rng.below(6);
    let mut spec = RandomSceneSpec::new(count, shapes.to_vec(), false);
    let rim = 0.1 * size;
    spec.world = size + 2.0 * rim;
    let mut scene = spec.generate(&mut rng);
    scene.name = format!("random-{seed}");

    let g = &mut scene.gains;
    g.rho0 = size * rng.range(0.1, 0.25);
    g.k_a = rng.range(0.5, 2.0);
    // Repulsion comparable to attraction half-way into the influence region.
    g.k_r = g.k_a * size * g.rho0.powi(3) / 8.0 * rng.range(0.1, 10.0);
    g.d_star = size * rng.range(0.1, 0.5);
    let rho0 = g.rho0;
    for o in &mut scene.obstacles {
        o.rho0_overridden = rng.below(3) == 0;
        o.rho0 = if o.rho0_overridden {
            rho0 * rng.range(0.5, 1.5)
        } else {
            rho0
        };
    }

    // The world less its rim, grown where the start or the goal lies in the rim.
    scene.bounds = Bounds {
        min: DVec2::splat(rim).min(scene.start).min(scene.goal),
        max: DVec2::splat(size + rim).max(scene.start).max(scene.goal),
    };
    if !seed.is_multiple_of(2) {
        let shift = rng.range(-5000.0, 5000.0);
        scene = scene.transformed(0.0, DVec2::new(shift, 0.5 * shift));
    }

    // Through the scene file and back: the validation a scene read from disk gets.
    let text = scene.to_toml_string();
    Scene::from_toml_str(&text, &scene.name, &[])
        .unwrap_or_else(|e| panic!("random scene {seed} is invalid: {e}\n{text}"))
}

/// Whether the cell at `q` is close enough to a clamp, a kink or a tie of the model that f32
/// rounding of its position can change which branch is taken: bodies and the ρ_min clamp,
/// the ρ0 rings, the hybrid law's switch, the goal itself and (for `auto`) the obstacle–goal
/// lines. `slack` is a length a little above f32's resolution at the world's size.
fn near_a_singularity(scene: &Scene, q: DVec2, slack: f64) -> bool {
    let d_goal = q.distance(scene.goal);
    if d_goal < 10.0 * slack || (d_goal - scene.gains.d_star).abs() < slack {
        return true;
    }
    scene.obstacles.iter().any(|o| {
        let d = signed_distance(&o.shape, q);
        let near_body = d < scene.gains.rho_min + 50.0 * slack;
        // Ge & Cui's dⁿ makes U_r the largest term, so the digits f32 loses in 1/ρ − 1/ρ0 close
        // to the ring show where the attraction hides them in the other modes: ten times the
        // margin there.
        let ring_slack = match scene.field.mode {
            FieldMode::GeCui => 10.0 * slack,
            _ => slack,
        };
        let near_ring = (d - o.rho0).abs() < ring_slack;
        // Distance from q to the line through the obstacle's centroid and the goal.
        let c = o.centroid();
        let to_goal = scene.goal - c;
        let off_line = (q - c).perp_dot(to_goal).abs() / to_goal.length().max(f64::MIN_POSITIVE);
        let near_tie = scene.field.direction == Direction::Auto && d < o.rho0 && off_line < slack;
        near_body || near_ring || near_tie
    })
}

/// Sizes of the terms summed into U_t and F_t at `q`: an error relative to these is the f32
/// rounding of the terms, which the cancellation between them (near a stall point, say) would
/// otherwise magnify without bound.
fn term_scales(scene: &Scene, q: DVec2) -> (f64, f64) {
    match scene.field.mode {
        FieldMode::Navigation => {
            let n = remedies::navigation(scene, q);
            return (n.phi, n.f_a.length() + n.f_r.length());
        }
        FieldMode::GeCui => {
            let (u_a, f_a) = field::attractive(&scene.gains, scene.goal, q);
            return scene
                .obstacles
                .iter()
                .fold((u_a, f_a.length()), |(u, f), o| {
                    let body = distance_and_normal(&o.shape, q);
                    let (u_r, f_r) =
                        remedies::ge_cui_repulsion(&scene.gains, scene.goal, q, body, o.rho0);
                    (u + u_r, f + f_r.length())
                });
        }
        _ => {}
    }
    let (u_a, f_a) = field::attractive(&scene.gains, scene.goal, q);
    let shares = match scene.field.mode {
        FieldMode::Hybrid => 2.0,
        _ => 1.0,
    };
    scene
        .obstacles
        .iter()
        .fold((u_a, f_a.length()), |(u, f), o| {
            let (u_r, f_r) = field::repulsive(&scene.gains, o, q);
            (u + u_r, f + shares * f_r.length())
        })
}

#[derive(Debug, Default)]
struct Comparison {
    compared: usize,
    max_potential_error: f64,
    max_force_error: f64,
    worst: String,
}

/// Compares every cell that is clear of the singularities; checks every cell for finiteness.
fn compare(scene: &Scene, gpu: &FieldGrid, cpu: &FieldGrid) -> Comparison {
    let spec = cpu.spec;
    let slack = 1e-4 * spec.bounds.size().max_element();
    let mut c = Comparison::default();
    for j in 0..spec.height {
        for i in 0..spec.width {
            let k = spec.index(i, j);
            let q = spec.position(i, j);
            let (u, fx, fy) = (gpu.potential[k], gpu.force_x[k], gpu.force_y[k]);
            assert!(
                u.is_finite() && fx.is_finite() && fy.is_finite(),
                "{}: GPU value not finite at {q}: U {u}, F ({fx}, {fy})",
                scene.name
            );
            if near_a_singularity(scene, q, slack) {
                continue;
            }
            let (u_scale, f_scale) = term_scales(scene, q);
            // Never on zeros: U_t and the force terms are positive away from the goal, which
            // near_a_singularity has excluded.
            assert!(
                u_scale > 0.0 && f_scale > 0.0,
                "{}: zero scale at {q}",
                scene.name
            );
            let du = (u as f64 - cpu.potential[k] as f64).abs() / u_scale;
            let df = DVec2::new(
                fx as f64 - cpu.force_x[k] as f64,
                fy as f64 - cpu.force_y[k] as f64,
            )
            .length()
                / f_scale;
            if du.max(df) > c.max_potential_error.max(c.max_force_error) {
                c.worst = format!(
                    "cell ({i}, {j}) at {q}: U gpu {u} cpu {}, F gpu ({fx}, {fy}) cpu ({}, {})",
                    cpu.potential[k], cpu.force_x[k], cpu.force_y[k]
                );
            }
            c.max_potential_error = c.max_potential_error.max(du);
            c.max_force_error = c.max_force_error.max(df);
            c.compared += 1;
        }
    }
    c
}

fn check(scene: &Scene, spec: GridSpec, kernel: Kernel) -> Comparison {
    let cpu = FieldGrid::cpu(scene, spec);
    let gpu = gpu_grid(scene, spec, kernel);
    let c = compare(scene, &gpu, &cpu);
    let what = format!(
        "{} ({:?}, {}, {}, {kernel:?})",
        scene.name, scene.gains.attractive, scene.field.mode, scene.field.direction
    );
    assert!(
        c.compared * 10 >= spec.cells() * 7,
        "{what}: only {} of {} cells were clear of singularities",
        c.compared,
        spec.cells()
    );
    let limit = tolerance(scene.field.mode);
    assert!(
        c.max_potential_error <= limit && c.max_force_error <= limit,
        "{what}: relative error U {:.2e}, F {:.2e} (limit {limit:.0e}); worst {}",
        c.max_potential_error,
        c.max_force_error,
        c.worst
    );
    c
}

/// What the seeds of [`gpu_matches_cpu_on_random_scenes`] must exercise between them, so a
/// change to the generator cannot quietly make the comparison easier.
#[derive(Debug, Default)]
struct Coverage {
    points: bool,
    discs: bool,
    polygons: bool,
    own_rho0: bool,
    past_the_bounds: bool,
    far_from_the_origin: bool,
}

impl Coverage {
    fn add(&mut self, scene: &Scene) {
        for o in &scene.obstacles {
            match o.shape {
                Shape::Point { .. } => self.points = true,
                Shape::Circle { .. } => self.discs = true,
                Shape::Polygon { .. } => self.polygons = true,
            }
            self.own_rho0 |= o.rho0_overridden;
            self.past_the_bounds |= !scene.bounds.contains(o.centroid());
        }
        self.far_from_the_origin |= scene.bounds.min.abs().max_element() > 1000.0;
    }

    fn complete(&self) -> bool {
        self.points
            && self.discs
            && self.polygons
            && self.own_rho0
            && self.past_the_bounds
            && self.far_from_the_origin
    }
}

#[test]
fn gpu_matches_cpu_on_random_scenes() {
    let mut worst: (f64, f64) = (0.0, 0.0);
    let mut coverage = Coverage::default();
    for seed in 1..=6 {
        let base = random_scene(seed);
        coverage.add(&base);
        let spec = GridSpec::new(base.bounds, 97, 83).unwrap();
        for scene in setup_variants(&base, &EVERY_LAW) {
            for kernel in [Kernel::Binned, Kernel::AllPairs] {
                let c = check(&scene, spec, kernel);
                worst = (
                    worst.0.max(c.max_potential_error),
                    worst.1.max(c.max_force_error),
                );
            }
        }
    }
    eprintln!(
        "largest relative errors: U {:.2e}, F {:.2e}",
        worst.0, worst.1
    );
    assert!(
        coverage.complete(),
        "the random scenes miss a case: {coverage:?}"
    );
}

/// A robot with a radius: every body grown by it (points become discs, polygons rounded), the
/// GPU field equals the CPU's as for bodies as written.
#[test]
fn gpu_matches_cpu_with_every_body_grown_by_a_robot_radius() {
    let mut rounded = 0;
    for seed in 1..=3 {
        let mut scene = random_scene(seed);
        let r = 0.02 * scene.bounds.size().max_element();
        scene.robot.radius = r;
        for o in &mut scene.obstacles {
            o.shape = o.shape.grown(r);
        }
        rounded += scene
            .obstacles
            .iter()
            .filter(|o| matches!(o.shape, Shape::Polygon { rounding, .. } if rounding > 0.0))
            .count();
        let spec = GridSpec::new(scene.bounds, 97, 83).unwrap();
        for kernel in [Kernel::Binned, Kernel::AllPairs] {
            check(&scene, spec, kernel);
        }
    }
    assert!(rounded > 0, "no rounded polygon was compared");
}

/// The navigation function (which takes discs and points only, so the scenes above never show
/// it) and Ge & Cui's repulsion on sphere worlds, with both kernels: the log form keeps f32 as
/// close to the f64 model as the sums of the other modes.
#[test]
fn gpu_matches_cpu_for_the_remedy_modes_on_random_sphere_worlds() {
    let mut compared = 0;
    for seed in 11..=16 {
        let mut scene = random_scene_of(seed, &[ShapeKind::Points, ShapeKind::Discs]);
        let spec = GridSpec::new(scene.bounds, 97, 83).unwrap();
        for (mode, k) in [
            (FieldMode::Navigation, 4.0),
            (FieldMode::Navigation, 2.0),
            (FieldMode::GeCui, 4.0),
        ] {
            scene.field.mode = mode;
            scene.gains.nav_k = k;
            scene.gains.ge_cui_n = 1.0 + seed as f64 % 3.0;
            for kernel in [Kernel::Binned, Kernel::AllPairs] {
                compared += check(&scene, spec, kernel).compared;
            }
        }
    }
    assert!(compared > 0);
}

#[test]
fn binned_and_all_pairs_kernels_agree_exactly_where_every_obstacle_is_listed() {
    // Binning only skips obstacles that contribute exactly zero, and both kernels add the rest
    // in index order, so the two grids are bit for bit the same.
    for seed in [11, 12] {
        let scene = random_scene(seed);
        let spec = GridSpec::new(scene.bounds, 64, 64).unwrap();
        let binned = gpu_grid(&scene, spec, Kernel::Binned);
        let all = gpu_grid(&scene, spec, Kernel::AllPairs);
        assert_eq!(binned, all, "{}", scene.name);
    }
}

/// A scene on integer coordinates and a grid whose cell centres are exactly the integers from
/// the bounds' lower edge to their upper edge: cells sit on the bounds, on the goal, on point
/// obstacles' centres, on disc centres and on polygon vertices.
#[test]
fn finite_everywhere_including_centres_vertices_goal_and_bounds() {
    let text = r#"
        name = "on-the-grid"
        bounds = [0.0, 0.0, 100.0, 100.0]
        start = [5.0, 5.0]
        goal = [70.0, 20.0]
        [gains]
        k_a = 1.0
        k_r = 1.0e5
        rho0 = 20.0
        [[obstacles]]
        center = [50.0, 50.0]
        [[obstacles]]
        center = [0.0, 100.0]
        [[obstacles]]
        center = [30.0, 70.0]
        radius = 6.0
        [[obstacles]]
        vertices = [[60.0, 60.0], [80.0, 60.0], [80.0, 80.0], [60.0, 80.0]]
        [[obstacles]]
        vertices = [[10.0, 30.0], [30.0, 40.0], [12.0, 45.0]]
    "#;
    let base = Scene::from_toml_str(text, "on-the-grid", &[]).unwrap();
    let bounds = Bounds {
        min: DVec2::splat(-0.5),
        max: DVec2::splat(100.5),
    };
    let spec = GridSpec::new(bounds, 101, 101).unwrap();
    assert_eq!(spec.position(70, 20), base.goal);
    for scene in setup_variants(&base, &EVERY_LAW) {
        for kernel in [Kernel::Binned, Kernel::AllPairs] {
            check(&scene, spec, kernel);
        }
        let cpu = FieldGrid::cpu(&scene, spec);
        for v in cpu.potential.iter().chain(&cpu.force_x).chain(&cpu.force_y) {
            assert!(v.is_finite(), "{}: CPU grid value not finite", scene.name);
        }
    }
}

/// A grid of three tiles (the last one partial), so tile offsets, the two alternating buffer
/// sets and the short last band are all exercised.
#[test]
fn tiled_grid_matches_cpu_across_tile_boundaries() {
    let scene = Scene::default_scene();
    let spec = GridSpec::new(scene.bounds, 4096, 4200).unwrap();
    let c = check(&scene, spec, Kernel::Binned);
    assert!(c.compared > 0);
}

/// A solved field has no closed form per cell: the field kernel says so, by the mode's name,
/// rather than evaluate some other mode's formula (the Evaluator samples its solve instead).
#[test]
fn the_field_kernel_refuses_a_solved_field_by_name() {
    let mut scene = Scene::default_scene();
    scene.field.mode = FieldMode::Harmonic;
    let spec = GridSpec::new(scene.bounds, 8, 8).unwrap();
    let e = pipeline()
        .compute(shared_gpu(), &scene, spec, Kernel::Binned)
        .unwrap_err()
        .to_string();
    assert!(e.contains("the `harmonic` field is a solved grid"), "{e}");
}

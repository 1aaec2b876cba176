//! The GPU field (shaders/field.wgsl) against the CPU reference (src/field.rs) on seeded random
//! scenes with every shape, attractive law, mode and direction, with both kernels.
//!
//! These tests need an adapter; with none they fail, saying how to get one. Run them on each
//! software driver: `WGPU_BACKEND=vulkan` (lavapipe) and `WGPU_BACKEND=gl` (llvmpipe).

use std::sync::OnceLock;

use glam::DVec2;
use vortex_apf::field;
use vortex_apf::geometry::signed_distance;
use vortex_apf::gpu::{FieldPipeline, GpuContext, Kernel};
use vortex_apf::grid::{FieldGrid, GridSpec};
use vortex_apf::rng::Rng;
use vortex_apf::scene::{AttractiveLaw, Bounds, Direction, FieldMode, Scene};

/// Largest relative error allowed, away from the clamped singularities.
const TOLERANCE: f64 = 1e-4;

struct Gpu {
    ctx: GpuContext,
    pipeline: FieldPipeline,
}

fn gpu() -> &'static Gpu {
    static GPU: OnceLock<Result<Gpu, String>> = OnceLock::new();
    let gpu = GPU.get_or_init(|| {
        let ctx = GpuContext::headless().map_err(|e| e.to_string())?;
        eprintln!("GPU tests on {} ({})", ctx.info.name, ctx.info.backend);
        let pipeline = FieldPipeline::new(&ctx);
        Ok(Gpu { ctx, pipeline })
    });
    match gpu {
        Ok(gpu) => gpu,
        Err(e) => panic!("the GPU field tests need an adapter and found none: {e}"),
    }
}

fn gpu_grid(scene: &Scene, spec: GridSpec, kernel: Kernel) -> FieldGrid {
    let gpu = gpu();
    gpu.pipeline
        .compute(&gpu.ctx, scene, spec, kernel)
        .unwrap_or_else(|e| panic!("GPU field failed: {e}"))
}

/// A random valid scene: points, discs and convex polygons, some reaching past the bounds, some
/// with their own ρ0, in a world shifted far from the origin for some seeds.
fn random_scene(seed: u64) -> Scene {
    let mut rng = Rng::new(seed);
    let shift = if seed.is_multiple_of(2) {
        0.0
    } else {
        rng.range(-5000.0, 5000.0)
    };
    let size = rng.range(50.0, 500.0);
    let (x0, y0) = (shift, shift * 0.5);
    let rho0 = size * rng.range(0.1, 0.25);
    let k_a = rng.range(0.5, 2.0);
    // Repulsion comparable to attraction half-way into the influence region.
    let k_r = k_a * size * rho0.powi(3) / 8.0 * rng.range(0.1, 10.0);
    let goal = [
        x0 + rng.range(0.1, 0.9) * size,
        y0 + rng.range(0.1, 0.9) * size,
    ];
    let start = [
        x0 + rng.range(0.1, 0.9) * size,
        y0 + rng.range(0.1, 0.9) * size,
    ];
    let mut obstacles = String::new();
    let count = 3 + (rng.next_u64() % 6) as usize;
    let far_enough = |c: [f64; 2], r: f64| {
        [goal, start]
            .iter()
            .all(|p| DVec2::from(*p).distance(DVec2::from(c)) > r + 1e-3 * size)
    };
    let mut placed = 0;
    while placed < count {
        let c = [
            x0 + rng.range(-0.1, 1.1) * size,
            y0 + rng.range(-0.1, 1.1) * size,
        ];
        let r = size * rng.range(0.02, 0.08);
        if !far_enough(c, r) {
            continue;
        }
        obstacles += "[[obstacles]]\n";
        match placed % 3 {
            0 => obstacles += &format!("center = [{}, {}]\n", c[0], c[1]),
            1 => obstacles += &format!("center = [{}, {}]\nradius = {r}\n", c[0], c[1]),
            _ => {
                // Vertices at sorted random angles on a circle: always convex.
                let n = 3 + (rng.next_u64() % 5) as usize;
                let mut angles: Vec<f64> = (0..n)
                    .map(|k| (k as f64 + rng.range(0.1, 0.9)) * std::f64::consts::TAU / n as f64)
                    .collect();
                angles.sort_by(f64::total_cmp);
                let vs: Vec<String> = angles
                    .iter()
                    .map(|a| format!("[{}, {}]", c[0] + r * a.cos(), c[1] + r * a.sin()))
                    .collect();
                obstacles += &format!("vertices = [{}]\n", vs.join(", "));
            }
        }
        if rng.next_u64().is_multiple_of(3) {
            obstacles += &format!("rho0 = {}\n", rho0 * rng.range(0.5, 1.5));
        }
        placed += 1;
    }
    let text = format!(
        "name = \"random-{seed}\"\nbounds = [{x0}, {y0}, {}, {}]\nstart = [{}, {}]\ngoal = [{}, {}]\n\
         [gains]\nk_a = {k_a}\nk_r = {k_r}\nrho0 = {rho0}\nd_star = {}\n{obstacles}",
        x0 + size,
        y0 + size,
        start[0],
        start[1],
        goal[0],
        goal[1],
        size * rng.range(0.1, 0.5),
    );
    Scene::from_toml_str(&text, &format!("random-{seed}"), &[])
        .unwrap_or_else(|e| panic!("random scene {seed} is invalid: {e}\n{text}"))
}

/// Every attractive law × every mode × every direction that matters for it.
fn variants(scene: &Scene) -> Vec<Scene> {
    let mut out = Vec::new();
    for law in [
        AttractiveLaw::Quadratic,
        AttractiveLaw::Conic,
        AttractiveLaw::Hybrid,
    ] {
        for mode in FieldMode::ALL {
            let directions: &[Direction] = if mode.has_vortex() {
                &[Direction::Cw, Direction::Ccw, Direction::Auto]
            } else {
                &[Direction::Auto]
            };
            for &direction in directions {
                let mut s = scene.clone();
                s.gains.attractive = law;
                s.field.mode = mode;
                s.field.direction = direction;
                out.push(s);
            }
        }
    }
    out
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
        let near_ring = (d - o.rho0).abs() < slack;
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
    assert!(
        c.max_potential_error <= TOLERANCE && c.max_force_error <= TOLERANCE,
        "{what}: relative error U {:.2e}, F {:.2e} (limit {TOLERANCE:.0e}); worst {}",
        c.max_potential_error,
        c.max_force_error,
        c.worst
    );
    c
}

#[test]
fn gpu_matches_cpu_on_random_scenes() {
    let mut worst: (f64, f64) = (0.0, 0.0);
    for seed in 1..=6 {
        let base = random_scene(seed);
        let spec = GridSpec::new(base.bounds, 97, 83).unwrap();
        for scene in variants(&base) {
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
    for scene in variants(&base) {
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

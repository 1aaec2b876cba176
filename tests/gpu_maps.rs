//! The GPU kernels on map scenes against the f64 reference: the field (both kernels) and the
//! basin map, on the real maps in tests/data/maps and on seeded random maps of blocked blobs,
//! with geometric obstacles beside the map's components.
//!
//! A map component's ρ is the distance to the union of its cells' squares (src/map/bodies.rs);
//! the kernels find it from the map's boundary cells and look up the cell a position lies in
//! (src/gpu/model.rs, shaders/model.wgsl). The comparisons are those of tests/gpu_field.rs and
//! tests/gpu_basins.rs: relative error away from the clamps and kinks, and a bounded share of
//! basin outcomes that differ where f32 and f64 trajectories part.
//!
//! These tests need an adapter; with none they fail, saying how to get one.

mod common;

use std::collections::HashMap;
use std::sync::{Arc, OnceLock};

use common::{setup_variants as variants, shared_gpu};
use glam::DVec2;
use vortex_apf::geometry::signed_distance;
use vortex_apf::gpu::model::SceneData;
use vortex_apf::gpu::{BasinPipeline, FieldPipeline, Kernel};
use vortex_apf::grid::{FieldGrid, GridSpec};
use vortex_apf::map::{MapBodies, Occupancy, OccupancyGrid, UnknownAs};
use vortex_apf::planner::{plan_from, Outcome};
use vortex_apf::rng::Rng;
use vortex_apf::scene::{
    AttractiveLaw, Bounds, Direction, FieldMode, Obstacle, Scene, SceneMap, Shape,
};
use vortex_apf::{field, remedies};

/// Largest relative error allowed away from the singularities: tests/gpu_field.rs's. Both sides
/// compute the same distances to the same squares; f32 rounds positions to about 1e-7 of the
/// world's size, and the skipped band near every body (50 × 1e-4 of that size) keeps that below
/// 1e-5 of ρ, so the repulsion's 1/ρ² stays well inside this.
const TOLERANCE: f64 = 1e-4;
/// The same for Ge & Cui's repulsion, whose dⁿ makes U_r the largest term by far, so f32's error
/// in ρ is no longer diluted by the attraction (as tests/gpu_field.rs explains). On maps the
/// distance is to a cell's square, rounded like any other position: measured 3.9e-4 at worst
/// over the random maps (random-map-1, conic attraction), 5e-4 allowed.
const GE_CUI_TOLERANCE: f64 = 5e-4;

fn tolerance(scene: &Scene) -> f64 {
    match scene.field.mode {
        FieldMode::GeCui => GE_CUI_TOLERANCE,
        _ => TOLERANCE,
    }
}
/// Largest share of sampled basin cells whose outcome may differ: tests/gpu_basins.rs's.
const MAX_DISAGREEMENT: f64 = 0.02;
/// Share of agreeing cells whose iteration counts must be close: tests/gpu_basins.rs's.
const MIN_CLOSE_ITERATIONS: f64 = 0.9;

const MAPS: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/maps");

fn field_pipeline() -> &'static FieldPipeline {
    static PIPELINE: OnceLock<FieldPipeline> = OnceLock::new();
    PIPELINE.get_or_init(|| FieldPipeline::new(shared_gpu()))
}

fn basin_pipeline() -> &'static BasinPipeline {
    static PIPELINE: OnceLock<BasinPipeline> = OnceLock::new();
    PIPELINE.get_or_init(|| BasinPipeline::new(shared_gpu()))
}

fn gpu_grid(scene: &Scene, spec: GridSpec, kernel: Kernel) -> FieldGrid {
    field_pipeline()
        .compute(shared_gpu(), scene, spec, kernel)
        .unwrap_or_else(|e| panic!("{}: GPU field failed: {e}", scene.name))
}

/// A real map given as `--scene FILE`, with its generated gains and these overrides.
fn real_map(file: &str, overrides: &[&str]) -> Scene {
    let path = format!("{MAPS}/{file}");
    let overrides: Vec<String> = overrides.iter().map(|s| s.to_string()).collect();
    Scene::load(Some(&path), &overrides).unwrap_or_else(|e| panic!("{path}: {e}"))
}

/// The three real maps, each with a free start and goal, and a window of it for the grids: the
/// TurtleBot3 world's arena is a small hole in a large blocked (unknown) region.
fn real_maps() -> Vec<(Scene, Bounds)> {
    let tb3 = real_map(
        "turtlebot3_world/map.yaml",
        &["start=[0.08, 2.0]", "goal=[0.08, -1.84]"],
    );
    let depot = real_map(
        "nav2_depot/depot.yaml",
        &["start=[3.8, 7.3]", "goal=[25.0, 8.0]"],
    );
    let arena = real_map(
        "movingai_arena/arena.map",
        &["start=[8.5, 8.5]", "goal=[40.5, 40.5]"],
    );
    let window = Bounds {
        min: DVec2::new(-2.7, -2.6),
        max: DVec2::new(2.6, 2.7),
    };
    vec![
        (tb3, window),
        (depot.clone(), depot.bounds),
        (arena.clone(), arena.bounds),
    ]
}

/// A random map: `width` × `height` cells of random side and origin (far from the world's
/// origin for odd seeds), with blocked discs and boxes (some of them unknown cells, which block),
/// single blocked cells, and diagonal chains that 8-connectivity makes one component; gains for
/// its size as a map given by itself gets them; a point and a disc obstacle in free space beside
/// it, so map components are numbered after geometric obstacles.
fn random_map_scene(seed: u64) -> Scene {
    let mut rng = Rng::new(seed);
    let (width, height) = (40 + rng.below(50) as u32, 30 + rng.below(50) as u32);
    let resolution = rng.range(0.05, 2.0);
    let shift = if seed % 2 == 1 { 3000.0 } else { 0.0 };
    let origin = DVec2::new(rng.range(-20.0, 20.0), rng.range(-20.0, 20.0)) * resolution
        + DVec2::new(shift, -0.5 * shift);
    let mut cells = vec![Occupancy::Free; (width * height) as usize];
    let mut block = |i: i64, j: i64, what: Occupancy| {
        if (0..width as i64).contains(&i) && (0..height as i64).contains(&j) {
            cells[(j * width as i64 + i) as usize] = what;
        }
    };
    for _ in 0..3 + rng.below(6) {
        let (ci, cj) = (
            rng.below(width as usize) as i64,
            rng.below(height as usize) as i64,
        );
        let r = 1 + rng.below(5) as i64;
        let what = if rng.below(4) == 0 {
            Occupancy::Unknown
        } else {
            Occupancy::Occupied
        };
        let disc = rng.below(2) == 0;
        for j in cj - r..=cj + r {
            for i in ci - r..=ci + r {
                if !disc || (i - ci).pow(2) + (j - cj).pow(2) <= r * r {
                    block(i, j, what);
                }
            }
        }
    }
    for _ in 0..4 {
        let (i, j) = (
            rng.below(width as usize) as i64,
            rng.below(height as usize) as i64,
        );
        block(i, j, Occupancy::Occupied);
        if rng.below(2) == 0 {
            // A diagonal chain: one component through corners alone.
            for k in 1..4 {
                block(i + k, j + k, Occupancy::Occupied);
            }
        }
    }
    let grid = OccupancyGrid {
        width,
        height,
        resolution,
        origin,
        cells,
    };
    scene_on_map(&format!("random-map-{seed}"), grid, &mut rng)
}

/// A scene on `grid` with the default scene's planner rules, random gains and free endpoints.
fn scene_on_map(name: &str, grid: OccupancyGrid, rng: &mut Rng) -> Scene {
    let bodies = Arc::new(MapBodies::new(grid, UnknownAs::Obstacle));
    let extent = bodies.grid.extent();
    let r = bodies.grid.resolution;
    let diagonal = extent.size().length();
    let mut scene = Scene::default_scene();
    scene.name = name.to_string();
    scene.bounds = extent;
    let g = &mut scene.gains;
    g.k_a = rng.range(0.5, 2.0);
    g.rho0 = r * rng.range(3.0, 12.0);
    g.k_r = g.k_a * diagonal * g.rho0.powi(3) / 12.0 * rng.range(0.3, 3.0);
    g.d_star = diagonal * rng.range(0.1, 0.4);
    g.rho_min = 0.01 * r;
    scene.planner.step = r;
    scene.planner.goal_tolerance = 2.0 * r;
    scene.planner.max_iterations = 400;
    let rho0 = scene.gains.rho0;
    let free = |rng: &mut Rng| loop {
        let q = extent.min + extent.size() * DVec2::new(rng.unit(), rng.unit());
        if bodies.component_at(q).is_none() {
            return q;
        }
    };
    scene.obstacles = vec![
        Obstacle {
            shape: Shape::Point { center: free(rng) },
            rho0,
            rho0_overridden: false,
        },
        Obstacle {
            shape: Shape::Circle {
                center: free(rng),
                radius: 1.5 * r,
            },
            rho0: 0.7 * rho0,
            rho0_overridden: true,
        },
    ];
    scene.map = Some(SceneMap {
        file: format!("{name}.map"),
        bodies: Arc::clone(&bodies),
    });
    let endpoint = |rng: &mut Rng| loop {
        let q = free(rng);
        if scene.obstacle_containing(q).is_none() {
            return q;
        }
    };
    let (start, goal) = (endpoint(rng), endpoint(rng));
    scene.start = start;
    scene.goal = goal;
    scene
}

fn bodies(scene: &Scene) -> &MapBodies {
    &scene.map.as_ref().expect("a map scene").bodies
}

/// Every body's distance from `q`, with the centre `auto` measures sides about and its ρ0:
/// the geometric obstacles, then each map component within `reach` (0 for the one holding q).
fn body_distances(scene: &Scene, q: DVec2, reach: f64) -> Vec<(f64, DVec2, f64)> {
    let mut out: Vec<(f64, DVec2, f64)> = scene
        .obstacles
        .iter()
        .map(|o| (signed_distance(&o.shape, q), o.centroid(), o.rho0))
        .collect();
    let b = bodies(scene);
    b.near(q, reach, |c, d, _| {
        out.push((d, b.components[c].centroid, scene.gains.rho0))
    });
    out
}

/// The map's boundary cells in square buckets of side `side`, to find those near a position.
struct CellIndex {
    side: f64,
    buckets: HashMap<(i64, i64), Vec<(DVec2, usize)>>,
}

impl CellIndex {
    fn new(bodies: &MapBodies, side: f64) -> CellIndex {
        let mut buckets: HashMap<(i64, i64), Vec<(DVec2, usize)>> = HashMap::new();
        let g = &bodies.grid;
        for (i, j, c) in bodies.boundary_cells() {
            let min = g.origin + g.resolution * DVec2::new(i as f64, j as f64);
            let key = ((min.x / side).floor() as i64, (min.y / side).floor() as i64);
            buckets.entry(key).or_default().push((min, c as usize));
        }
        CellIndex { side, buckets }
    }

    /// The nearest point of every boundary cell within about `side` of `q`, with its component.
    fn near(&self, q: DVec2, resolution: f64) -> Vec<(DVec2, usize)> {
        let (bx, by) = (
            (q.x / self.side).floor() as i64,
            (q.y / self.side).floor() as i64,
        );
        let mut out = Vec::new();
        for y in by - 2..=by + 1 {
            for x in bx - 2..=bx + 1 {
                for &(min, c) in self.buckets.get(&(x, y)).into_iter().flatten() {
                    out.push((q.clamp(min, min + resolution), c));
                }
            }
        }
        out
    }
}

/// Whether a component's nearest point from `q` is ambiguous: another cell of it comes within
/// `eps` of the least distance at another point, so f32 may pick either, and ∇ρ flips between
/// them (the medial axis of a non-convex body, where the model itself is discontinuous).
fn on_a_medial_axis(scene: &Scene, index: &CellIndex, q: DVec2, eps: f64) -> bool {
    let b = bodies(scene);
    let near = index.near(q, b.grid.resolution);
    let mut best: HashMap<usize, (f64, DVec2)> = HashMap::new();
    for &(p, c) in &near {
        let d = q.distance(p);
        let e = best.entry(c).or_insert((d, p));
        if d < e.0 {
            *e = (d, p);
        }
    }
    near.iter().any(|&(p, c)| {
        let (d, nearest) = best[&c];
        d <= scene.gains.rho0 && q.distance(p) <= d + eps && p.distance(nearest) > eps
    })
}

/// Whether f32 rounding of the cell at `q` can change a branch of the model: the goal and the
/// hybrid switch; near a body (but not deep inside a blocked cell, whose ρ is exactly 0 on both
/// sides); a ρ0 ring; `auto`'s body–goal line; the edge of a blocked cell; or a component's
/// medial axis.
fn near_a_singularity(scene: &Scene, index: &CellIndex, q: DVec2, slack: f64) -> bool {
    let d_goal = q.distance(scene.goal);
    if d_goal < 10.0 * slack || (d_goal - scene.gains.d_star).abs() < slack {
        return true;
    }
    let b = bodies(scene);
    let inside = b.component_at(q);
    let on_an_edge = [(-1.0, -1.0), (-1.0, 1.0), (1.0, -1.0), (1.0, 1.0)]
        .iter()
        .any(|&(x, y)| b.component_at(q + slack * DVec2::new(x, y)) != inside);
    // f32 distances are good to a few ulps of the world's size: 1e-5 of it is well above that.
    if on_an_edge || on_a_medial_axis(scene, index, q, 0.1 * slack) {
        return true;
    }
    let reach = scene
        .gains
        .rho0
        .max(scene.obstacles.iter().map(|o| o.rho0).fold(0.0, f64::max));
    body_distances(scene, q, reach + slack)
        .into_iter()
        .any(|(d, centre, rho0)| {
            let near_body = d != 0.0 && d < scene.gains.rho_min + 50.0 * slack;
            let near_ring = (d - rho0).abs() < slack;
            let to_goal = scene.goal - centre;
            let off_line =
                (q - centre).perp_dot(to_goal).abs() / to_goal.length().max(f64::MIN_POSITIVE);
            let near_tie = scene.field.direction == Direction::Auto && d < rho0 && off_line < slack;
            near_body || near_ring || near_tie
        })
}

/// Sizes of the terms summed into U_t and F_t at `q` (see tests/gpu_field.rs), and whether a
/// map component's repulsion is among them.
fn term_scales(scene: &Scene, q: DVec2) -> (f64, f64, bool) {
    let g = &scene.gains;
    let (u_a, f_a) = field::attractive(g, scene.goal, q);
    let shares = if scene.field.mode == FieldMode::Hybrid {
        2.0
    } else {
        1.0
    };
    let (mut u, mut f) = (u_a, f_a.length());
    for o in &scene.obstacles {
        let (u_r, f_r) = match scene.field.mode {
            FieldMode::GeCui => {
                let body = vortex_apf::geometry::distance_and_normal(&o.shape, q);
                remedies::ge_cui_repulsion(g, scene.goal, q, body, o.rho0)
            }
            _ => field::repulsive(g, o, q),
        };
        u += u_r;
        f += shares * f_r.length();
    }
    let mut map_terms = false;
    bodies(scene).near(q, g.rho0, |_, d, away| {
        let (u_r, f_r) = match scene.field.mode {
            FieldMode::GeCui => remedies::ge_cui_repulsion(g, scene.goal, q, (d, away), g.rho0),
            _ => field::repulsion(g, d, away, g.rho0),
        };
        u += u_r;
        f += shares * f_r.length();
        map_terms |= u_r > 0.0;
    });
    (u, f, map_terms)
}

#[derive(Debug, Default)]
struct Comparison {
    compared: usize,
    /// Compared cells with a map component's repulsion in them.
    with_map_terms: usize,
    /// Compared cells inside a blocked cell.
    inside: usize,
    max_error: f64,
    worst: String,
}

/// Compares every cell clear of the singularities; checks every cell for finiteness.
fn compare(scene: &Scene, gpu: &FieldGrid, cpu: &FieldGrid) -> Comparison {
    let spec = cpu.spec;
    let slack = 1e-4 * spec.bounds.size().max_element();
    let index = CellIndex::new(bodies(scene), scene.gains.rho0 + slack);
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
            if near_a_singularity(scene, &index, q, slack) {
                continue;
            }
            let (u_scale, f_scale, map_terms) = term_scales(scene, q);
            let du = (u as f64 - cpu.potential[k] as f64).abs() / u_scale;
            let df = DVec2::new(
                fx as f64 - cpu.force_x[k] as f64,
                fy as f64 - cpu.force_y[k] as f64,
            )
            .length()
                / f_scale;
            if du.max(df) > c.max_error {
                c.max_error = du.max(df);
                c.worst = format!(
                    "cell ({i}, {j}) at {q}: U gpu {u} cpu {}, F gpu ({fx}, {fy}) cpu ({}, {})",
                    cpu.potential[k], cpu.force_x[k], cpu.force_y[k]
                );
            }
            c.compared += 1;
            c.with_map_terms += map_terms as usize;
            c.inside += bodies(scene).component_at(q).is_some() as usize;
        }
    }
    c
}

fn check_field(scene: &Scene, spec: GridSpec, kernel: Kernel) -> Comparison {
    let cpu = FieldGrid::cpu(scene, spec);
    let gpu = gpu_grid(scene, spec, kernel);
    let c = compare(scene, &gpu, &cpu);
    let what = format!(
        "{} ({:?}, {}, {}, {kernel:?})",
        scene.name, scene.gains.attractive, scene.field.mode, scene.field.direction
    );
    // The map must be felt where the comparison looks, or a kernel that ignored it would pass.
    assert!(
        c.compared * 2 >= spec.cells() && c.with_map_terms * 5 >= c.compared,
        "{what}: {} of {} cells compared, {} of them with a map component's repulsion",
        c.compared,
        spec.cells(),
        c.with_map_terms
    );
    let limit = tolerance(scene);
    assert!(
        c.max_error <= limit,
        "{what}: relative error {:.2e} (limit {limit:.0e}); worst {}",
        c.max_error,
        c.worst
    );
    c
}

#[test]
fn gpu_field_matches_cpu_on_the_real_maps() {
    for (base, window) in real_maps() {
        let spec = GridSpec::new(window, 151, 137).unwrap();
        let (mut worst, mut inside) = (0.0f64, 0);
        for scene in variants(&base, &[AttractiveLaw::Quadratic, AttractiveLaw::Hybrid]) {
            // The all-pairs kernel walks every boundary cell of the map for every grid cell:
            // once per map is enough, and binned_and_all_pairs_kernels_agree_exactly_on_maps
            // ties the two kernels together.
            let all_pairs = scene.field.mode == FieldMode::Hybrid
                && scene.field.direction == Direction::Auto
                && scene.gains.attractive == AttractiveLaw::Hybrid;
            let kernels: &[Kernel] = if all_pairs {
                &[Kernel::Binned, Kernel::AllPairs]
            } else {
                &[Kernel::Binned]
            };
            for &kernel in kernels {
                let c = check_field(&scene, spec, kernel);
                worst = worst.max(c.max_error);
                inside = c.inside;
            }
        }
        eprintln!(
            "{}: {} components, largest relative error {worst:.2e}, {inside} compared cells \
             inside blocked cells",
            base.name,
            bodies(&base).components.len()
        );
        assert!(inside > 0, "{}: no compared cell lies inside", base.name);
    }
}

#[test]
fn gpu_field_matches_cpu_on_random_maps() {
    let mut worst = 0.0f64;
    for seed in 1..=6 {
        let base = random_map_scene(seed);
        // Past the map on every side for even seeds: positions off the map find no cell.
        let mut bounds = base.bounds;
        if seed % 2 == 0 {
            let rim = 0.1 * bounds.size();
            bounds = Bounds {
                min: bounds.min - rim,
                max: bounds.max + rim,
            };
        }
        let spec = GridSpec::new(bounds, 97, 83).unwrap();
        let laws = [
            AttractiveLaw::Quadratic,
            AttractiveLaw::Conic,
            AttractiveLaw::Hybrid,
        ];
        for scene in variants(&base, &laws) {
            for kernel in [Kernel::Binned, Kernel::AllPairs] {
                worst = worst.max(check_field(&scene, spec, kernel).max_error);
            }
        }
    }
    eprintln!("random maps: largest relative error {worst:.2e}");
}

#[test]
fn binned_and_all_pairs_kernels_agree_exactly_on_maps() {
    // A bin lists every cell whose support reaches it in record order, so each component's
    // nearest listed cell is its nearest cell, and both kernels add the same terms in the same
    // order: the grids are bit for bit the same.
    let (depot, bounds) = real_maps().swap_remove(1);
    for scene in [random_map_scene(7), random_map_scene(8), depot] {
        let spec = GridSpec::new(bounds_of(&scene, bounds), 64, 48).unwrap();
        let mut s = scene.clone();
        s.field.mode = FieldMode::Hybrid;
        s.field.direction = Direction::Auto;
        let binned = gpu_grid(&s, spec, Kernel::Binned);
        let all = gpu_grid(&s, spec, Kernel::AllPairs);
        assert_eq!(binned, all, "{}", s.name);
    }
}

fn bounds_of(scene: &Scene, depot: Bounds) -> Bounds {
    if scene.name.starts_with("random") {
        scene.bounds
    } else {
        depot
    }
}

/// Cell centres on the arena map's cell corners and edges (integer coordinates), and for the
/// finer grid on its cell centres too: finite everywhere, and equal to the CPU away from edges.
#[test]
fn finite_on_cell_corners_and_edges() {
    let (arena, _) = real_maps().swap_remove(2);
    for (lower, size, corner) in [(-0.5, 50, (3, 7)), (-0.25, 99, (6, 14))] {
        let bounds = Bounds {
            min: DVec2::splat(lower),
            max: DVec2::splat(49.0 - lower),
        };
        let spec = GridSpec::new(bounds, size, size).unwrap();
        assert_eq!(spec.position(corner.0, corner.1), DVec2::new(3.0, 7.0));
        for scene in variants(&arena, &[AttractiveLaw::Conic]) {
            let gpu = gpu_grid(&scene, spec, Kernel::Binned);
            let c = compare(&scene, &gpu, &FieldGrid::cpu(&scene, spec));
            assert!(
                c.max_error <= tolerance(&scene),
                "{}: relative error {:.2e}; worst {}",
                scene.name,
                c.max_error,
                c.worst
            );
            assert!(size == 50 || c.compared > 0, "{}", scene.name);
        }
    }
}

#[derive(Debug, Default)]
struct Agreement {
    sampled: usize,
    disagreeing: usize,
    /// Disagreeing cells where the f64 planner keeps its outcome when the start is nudged.
    robust_disagreeing: usize,
    /// Agreeing cells whose iteration counts are close (tests/gpu_basins.rs's rule), or whose
    /// planner's count is not robust either.
    agreeing_close: usize,
    collided_at_start: usize,
}

fn iterations_close(gpu: u32, cpu: u32) -> bool {
    gpu.abs_diff(cpu) as f64 <= 2.0 + 0.02 * cpu as f64
}

/// Whether the f64 planner's run from `start` survives nudges of the start by `nudge` along
/// each axis, with the same outcome and (when `iterations` is asked) a close iteration count:
/// where it does not, the flow splits right there and f32 may take either branch.
fn robust(scene: &Scene, start: DVec2, nudge: f64, iterations: bool) -> bool {
    let run = |q: DVec2| {
        let r = plan_from(scene, q);
        (r.outcome, r.iterations as u32)
    };
    let (outcome, steps) = run(start);
    [DVec2::X, -DVec2::X, DVec2::Y, -DVec2::Y].iter().all(|&d| {
        let (o, n) = run(start + nudge * d);
        o == outcome && (!iterations || iterations_close(n, steps))
    })
}

/// The GPU basin map against the f64 planner from every `stride`-th cell. A map's walls split
/// the flow in many places (in vortex mode a robot slides along a wall with no repulsion at
/// all, and whether it slips past a corner hangs on the last digits), so a disagreement counts
/// only where the planner's own outcome is robust to nudging the start by 1e-5 of the grid's
/// size, far more than f32's rounding of it, and likewise a count that is not close; the
/// share of all disagreements is reported.
fn check_basins(scene: &Scene, spec: GridSpec, stride: usize) -> Agreement {
    let map = basin_pipeline()
        .compute(shared_gpu(), scene, spec)
        .unwrap_or_else(|e| panic!("{}: GPU basin map failed: {e}", scene.name));
    assert!(map.ends.iter().all(|e| e.is_finite()), "{}", scene.name);
    let what = format!(
        "{} ({}, {})",
        scene.name, scene.field.mode, scene.field.direction
    );
    let nudge = 1e-5 * spec.bounds.size().max_element();
    let mut a = Agreement::default();
    for index in (0..spec.cells()).step_by(stride) {
        let (i, j) = (index as u32 % spec.width, index as u32 / spec.width);
        let start = spec.position(i, j);
        let cpu = plan_from(scene, start);
        a.sampled += 1;
        if cpu.outcome != map.outcomes[index] {
            a.disagreeing += 1;
            a.robust_disagreeing += robust(scene, start, nudge, false) as usize;
        } else if iterations_close(map.iterations[index], cpu.iterations as u32)
            || !robust(scene, start, nudge, true)
        {
            a.agreeing_close += 1;
        }
        if cpu.outcome == Outcome::Collided && cpu.iterations == 0 {
            a.collided_at_start += 1;
            assert_eq!(
                (map.outcomes[index], map.iterations[index]),
                (Outcome::Collided, 0),
                "{what}: a start on a blocked cell is a collision at once"
            );
        }
    }
    let share = |n: usize| n as f64 / a.sampled as f64;
    let agreeing = a.sampled - a.disagreeing;
    eprintln!(
        "{what}: {} of {} sampled cells disagree ({:.2}%), {} where the planner is robust \
         ({:.2}%); {} of {agreeing} agreeing have close iteration counts (or unsettled ones \
         on the planner too); shares {:?}",
        a.disagreeing,
        a.sampled,
        100.0 * share(a.disagreeing),
        a.robust_disagreeing,
        100.0 * share(a.robust_disagreeing),
        a.agreeing_close,
        map.shares()
    );
    assert!(
        a.agreeing_close as f64 >= MIN_CLOSE_ITERATIONS * agreeing as f64,
        "{what}: only {} of {agreeing} agreeing cells have close iteration counts",
        a.agreeing_close
    );
    assert!(
        share(a.robust_disagreeing) <= MAX_DISAGREEMENT,
        "{what}: {:.2}% of outcomes disagree where the planner's is robust (limit {:.0}%)",
        100.0 * share(a.robust_disagreeing),
        100.0 * MAX_DISAGREEMENT
    );
    a
}

/// Conventional, and vortex and hybrid both latching (`auto`) and fixed (`ccw`).
fn basin_variants(base: &Scene) -> Vec<Scene> {
    variants(base, &[base.gains.attractive])
        .into_iter()
        .filter(|s| s.field.direction != Direction::Cw)
        .collect()
}

#[test]
fn gpu_basins_match_the_planner_on_the_real_maps() {
    for (mut base, window) in real_maps() {
        base.planner.max_iterations = 500;
        let spec = GridSpec::new(window, 41, 37).unwrap();
        for scene in basin_variants(&base) {
            let a = check_basins(&scene, spec, 2);
            assert!(
                a.collided_at_start > 0,
                "{}: no start on a blocked cell",
                scene.name
            );
        }
    }
}

#[test]
fn gpu_basins_match_the_planner_on_random_maps() {
    for seed in [3, 4, 5] {
        let base = random_map_scene(seed);
        let spec = GridSpec::new(base.bounds, 45, 39).unwrap();
        for scene in basin_variants(&base) {
            check_basins(&scene, spec, 2);
        }
    }
}

/// The harmonic field's robots on the real maps and random maps descend the solve the planner
/// does (the model's cache) on the GPU. The depot is left out: its 604 × 307-cell solve takes
/// half a minute on the f64 reference here, and the other maps already hold its kinds of cell.
#[test]
fn gpu_harmonic_basins_match_the_planner_on_maps() {
    let mut maps = real_maps();
    let depot = maps.remove(1);
    assert_eq!(depot.0.planner.max_iterations, 3644, "the depot is second");
    for seed in [3, 4, 5] {
        let scene = random_map_scene(seed);
        let bounds = scene.bounds;
        maps.push((scene, bounds));
    }
    for (mut scene, window) in maps {
        scene.field.mode = FieldMode::Harmonic;
        scene.planner.max_iterations = 500;
        let a = check_basins(&scene, GridSpec::new(window, 41, 37).unwrap(), 2);
        assert!(
            a.collided_at_start > 0,
            "{}: no start on a blocked cell",
            scene.name
        );
    }
}

/// The depot's own planner settings: 3644 iterations, which the kernel runs in many rounds (its
/// busiest bin lists over a hundred cells, and no invocation may loop more than 65535 times).
#[test]
fn long_runs_go_on_across_rounds() {
    let (depot, _) = real_maps().swap_remove(1);
    assert_eq!(depot.planner.max_iterations, 3644);
    let spec = GridSpec::new(depot.bounds, 23, 13).unwrap();
    for scene in basin_variants(&depot) {
        let a = check_basins(&scene, spec, 1);
        assert!(a.agreeing_close > 0, "{}", scene.name);
    }
}

/// A map of more isolated cells (map components) than the basin kernel's old 1,024-body latch
/// held: with `auto` each robot latches the components it meets in its own table, on the GPU,
/// and the map agrees with the planner as with a fixed direction.
#[test]
fn basin_latches_count_map_components() {
    let (width, height) = (80, 80);
    let cells = (0..width * height)
        .map(|k| {
            let (i, j) = (k % width, k / width);
            if i % 2 == 1 && j % 2 == 1 && j < 70 {
                Occupancy::Occupied
            } else {
                Occupancy::Free
            }
        })
        .collect();
    let grid = OccupancyGrid {
        width,
        height,
        resolution: 1.0,
        origin: DVec2::ZERO,
        cells,
    };
    let mut scene = scene_on_map("specks", grid, &mut Rng::new(1));
    assert!(scene.body_count() > 1024, "{}", scene.body_count());
    scene.field.mode = FieldMode::Vortex;
    for direction in [Direction::Auto, Direction::Ccw] {
        scene.field.direction = direction;
        check_basins(&scene, GridSpec::new(scene.bounds, 24, 24).unwrap(), 1);
    }
}

/// A map whose labels do not fit one storage binding is refused before anything is uploaded,
/// naming what does not fit.
#[test]
fn a_map_beyond_a_storage_binding_is_refused_with_a_reason() {
    let (depot, _) = real_maps().swap_remove(1);
    let data = SceneData::new(&depot, &depot.bounds).unwrap();
    assert!(data.check_fits(&shared_gpu().device.limits()).is_ok());
    // The depot's 604 × 307 labels alone need 725 KiB.
    let small = wgpu::Limits {
        max_storage_buffer_binding_size: 512 << 10,
        ..wgpu::Limits::default()
    };
    let message = data.check_fits(&small).unwrap_err().to_string();
    assert!(
        message.contains("map cell labels") && message.contains("--backend cpu"),
        "{message}"
    );
}

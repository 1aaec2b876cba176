//! The GPU field kernels (both) on map scenes against the f64 reference, on the real maps in
//! tests/data/maps and on seeded random maps of blocked blobs, with geometric obstacles beside
//! the map's components (tests/common/maps.rs); tests/gpu_map_basins.rs does the same for the
//! basin map.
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
use std::sync::OnceLock;

use common::maps::{random_map_scene, real_maps};
use common::{setup_variants as variants, shared_gpu};
use glam::DVec2;
use vortex_apf::geometry::signed_distance;
use vortex_apf::gpu::{FieldPipeline, Kernel};
use vortex_apf::grid::{FieldGrid, GridSpec};
use vortex_apf::map::MapBodies;
use vortex_apf::scene::{AttractiveLaw, Bounds, Direction, FieldMode, Scene};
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

fn field_pipeline() -> &'static FieldPipeline {
    static PIPELINE: OnceLock<FieldPipeline> = OnceLock::new();
    PIPELINE.get_or_init(|| FieldPipeline::new(shared_gpu()))
}

fn gpu_grid(scene: &Scene, spec: GridSpec, kernel: Kernel) -> FieldGrid {
    field_pipeline()
        .compute(shared_gpu(), scene, spec, kernel)
        .unwrap_or_else(|e| panic!("{}: GPU field failed: {e}", scene.name))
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

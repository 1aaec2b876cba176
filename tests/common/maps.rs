//! Map scenes for the GPU map tests: the real maps in tests/data/maps, and seeded random maps of
//! blocked blobs with geometric obstacles beside the map's components.

use std::sync::Arc;

use glam::DVec2;
use vortex_apf::map::{MapBodies, Occupancy, OccupancyGrid, UnknownAs};
use vortex_apf::rng::Rng;
use vortex_apf::scene::{Bounds, Obstacle, Scene, SceneMap, Shape};

const MAPS: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/maps");

/// A real map given as `--scene FILE`, with its generated gains and these overrides.
pub fn real_map(file: &str, overrides: &[&str]) -> Scene {
    let path = format!("{MAPS}/{file}");
    let overrides: Vec<String> = overrides.iter().map(|s| s.to_string()).collect();
    Scene::load(Some(&path), &overrides).unwrap_or_else(|e| panic!("{path}: {e}"))
}

/// The three real maps, each with a free start and goal, and a window of it for the grids: the
/// TurtleBot3 world's arena is a small hole in a large blocked (unknown) region.
pub fn real_maps() -> Vec<(Scene, Bounds)> {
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
pub fn random_map_scene(seed: u64) -> Scene {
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
pub fn scene_on_map(name: &str, grid: OccupancyGrid, rng: &mut Rng) -> Scene {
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
            motion: Default::default(),
        },
        Obstacle {
            shape: Shape::Circle {
                center: free(rng),
                radius: 1.5 * r,
            },
            rho0: 0.7 * rho0,
            rho0_overridden: true,
            motion: Default::default(),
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

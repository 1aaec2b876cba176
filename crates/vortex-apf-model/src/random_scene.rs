//! Seeded random scenes for studies and tests: start and goal well apart and clear of every
//! body, obstacles of the chosen shapes, optionally one placed exactly on the start–goal line.

use glam::DVec2;

use crate::geometry::{convex_ccw, signed_distance};
use crate::rng::Rng;
use crate::scene::{
    AttractiveLaw, Bounds, Direction, FieldConfig, FieldMode, Gains, Obstacle, PlannerConfig,
    Robot, Scene, Shape, DEFAULT_GE_CUI_N, DEFAULT_NAV_K, DEFAULT_RHO_MIN,
};

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ShapeKind {
    Points,
    Discs,
    Polygons,
}

impl ShapeKind {
    pub const ALL: [ShapeKind; 3] = [ShapeKind::Points, ShapeKind::Discs, ShapeKind::Polygons];

    pub fn name(self) -> &'static str {
        match self {
            ShapeKind::Points => "points",
            ShapeKind::Discs => "discs",
            ShapeKind::Polygons => "polygons",
        }
    }

    pub fn parse(s: &str) -> Option<ShapeKind> {
        ShapeKind::ALL.into_iter().find(|k| k.name() == s)
    }
}

#[derive(Debug, Clone, PartialEq)]
pub struct RandomSceneSpec {
    pub obstacles: usize,
    /// Shapes to draw from, uniformly; must not be empty.
    pub shapes: Vec<ShapeKind>,
    /// Put the first obstacle's centre exactly on the start–goal segment (the SAROG case).
    pub aligned: bool,
    /// Side of the square world.
    pub world: f64,
}

/// Smallest distance from start and goal to any body.
const CLEARANCE: f64 = 5.0;
/// Smallest start–goal distance, as a fraction of the world's side.
const SEPARATION: f64 = 0.5;

impl RandomSceneSpec {
    pub fn new(obstacles: usize, shapes: Vec<ShapeKind>, aligned: bool) -> Self {
        RandomSceneSpec {
            obstacles,
            shapes,
            aligned,
            world: 400.0,
        }
    }

    pub fn generate(&self, rng: &mut Rng) -> Scene {
        let w = self.world;
        let margin = 0.05 * w;
        let point = |rng: &mut Rng| {
            DVec2::new(rng.range(margin, w - margin), rng.range(margin, w - margin))
        };
        let start = point(rng);
        let goal = loop {
            let g = point(rng);
            if g.distance(start) >= SEPARATION * w {
                break g;
            }
        };
        let gains = Gains {
            k_a: 1.0,
            k_r: 1.0e5,
            rho0: 25.0,
            attractive: AttractiveLaw::Quadratic,
            d_star: 50.0,
            rho_min: DEFAULT_RHO_MIN,
            ge_cui_n: DEFAULT_GE_CUI_N,
            nav_k: DEFAULT_NAV_K,
            k_v: 0.0,
            k_av: 0.0,
        };
        let mut obstacles = Vec::with_capacity(self.obstacles);
        while obstacles.len() < self.obstacles {
            let centre = if self.aligned && obstacles.is_empty() {
                start.lerp(goal, rng.range(0.3, 0.7))
            } else {
                point(rng)
            };
            let kind = self.shapes[rng.below(self.shapes.len())];
            let shape = random_shape(kind, centre, rng);
            let clear = [start, goal]
                .iter()
                .all(|&p| signed_distance(&shape, p) >= CLEARANCE + gains.rho_min);
            if clear {
                obstacles.push(Obstacle {
                    shape,
                    rho0: gains.rho0,
                    rho0_overridden: false,
                    motion: Default::default(),
                });
            }
        }
        let planner = PlannerConfig::plain(1.0, (5.0 * w) as usize, 1.0, gains.rho0);
        Scene {
            name: format!("random-{}", self.obstacles),
            bounds: Bounds {
                min: DVec2::ZERO,
                max: DVec2::splat(w),
            },
            start,
            goal,
            goal_motion: Default::default(),
            time: 0.0,
            gains,
            field: FieldConfig {
                harmonic: Default::default(),
                mode: FieldMode::Vortex,
                direction: Direction::Auto,
                world: None,
            },
            robot: Robot::point(planner.speed, planner.step),
            crowd: None,
            swarm: None,
            planner,
            obstacles,
            render: Default::default(),
            map: None,
        }
    }
}

fn random_shape(kind: ShapeKind, centre: DVec2, rng: &mut Rng) -> Shape {
    match kind {
        ShapeKind::Points => Shape::Point { center: centre },
        ShapeKind::Discs => Shape::Circle {
            center: centre,
            radius: rng.range(4.0, 12.0),
        },
        ShapeKind::Polygons => {
            // Points on a circle taken in angular order always form a convex polygon; jittered
            // even spacing keeps it from degenerating into a sliver.
            let n = 3 + rng.below(4);
            let radius = rng.range(6.0, 15.0);
            let turn = rng.range(0.0, std::f64::consts::TAU);
            let gap = std::f64::consts::TAU / n as f64;
            let vertices: Vec<DVec2> = (0..n)
                .map(|i| {
                    let angle = turn + gap * (i as f64 + rng.range(-0.3, 0.3));
                    centre + radius * DVec2::from_angle(angle)
                })
                .collect();
            let ccw = convex_ccw(&vertices).expect("jittered points on a circle are convex");
            // Re-centre so the vertex mean (the obstacle's reference point) is `centre`.
            let mean = ccw.iter().copied().sum::<DVec2>() / n as f64;
            Shape::Polygon {
                vertices: ccw.into_iter().map(|v| v - mean + centre).collect(),
                rounding: 0.0,
            }
        }
    }
}

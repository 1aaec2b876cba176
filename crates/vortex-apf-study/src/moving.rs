//! The moving-obstacle study (`sweep --moving`): the sweep's random scenes with every obstacle
//! set moving in a seeded random heading, at each speed asked (as a multiple of the robot's),
//! every variant planned in time on each. Per speed and variant it counts how runs ended and
//! reports the closest approach to any body (median and 5th percentile) and the arrival time
//! over the straight-line time.
//!
//! With a velocity-aware gain ([`MovingConfig::k_v`] > 0) every variant is planned twice on each
//! scene and speed: as it is (`gains.k_v` = 0, the random scenes' own) and with `gains.k_v` set
//! to the gain ([`velocity_repulsion`](vortex_apf_model::planner::velocity_repulsion)), the
//! second labelled `VARIANT+velocity`, right after its plain twin.
//!
//! moving.csv has one row per run, its columns: `seed` (the study's), `scene` (its index in the
//! study), `scene_seed`, `obstacles`, `speed` (the bodies' over the robot's), `variant` (its
//! label, `+velocity` for the twin with the velocity-aware term), `outcome`, `iterations`,
//! `clearance` (the least distance to any body at any instant; empty if none) and `time_ratio`
//! (arrival time over the straight-line time; empty unless it reached).
//!
//! A scene's headings are drawn once, so its speeds differ in speed only, and they are seeded
//! per scene like the sweep's scenes: the result depends on neither the thread count, nor the
//! order of the work, nor how the study is split into shards (scene i is shard i mod N's, as in
//! the sweep).

use std::fmt::Write as _;

use glam::DVec2;

use crate::shard::Shard;
use crate::stats::{median, quantile};
use crate::sweep::{scene_obstacle_counts, SweepConfig, Variant};
use vortex_apf_model::planner::{plan, Outcome};
use vortex_apf_model::random_scene::RandomSceneSpec;
use vortex_apf_model::rng::Rng;
use vortex_apf_model::scene::{Motion, Scene};

/// The sweep's scenes and variants, and the obstacle speeds as multiples of the robot's.
#[derive(Debug, Clone, PartialEq)]
pub struct MovingConfig {
    pub sweep: SweepConfig,
    pub speeds: Vec<f64>,
    /// The velocity-aware repulsion's gain of each variant's `+velocity` twin; 0 plans no twins.
    pub k_v: f64,
}

impl MovingConfig {
    /// The runs of a scene at a speed, in order: each variant plain (`false`), then, when there
    /// is a gain, with the velocity-aware term (`true`).
    pub fn planned(&self) -> impl Iterator<Item = (Variant, bool)> + '_ {
        let twins: &[bool] = if self.k_v > 0.0 {
            &[false, true]
        } else {
            &[false]
        };
        let variants = self.sweep.variants.iter();
        variants.flat_map(move |&v| twins.iter().map(move |&velocity| (v, velocity)))
    }
}

/// A variant's label in the study: `VARIANT`, or `VARIANT+velocity` for its twin planned with
/// the velocity-aware term.
pub fn label(variant: Variant, velocity: bool) -> String {
    let label = variant.label();
    if velocity {
        format!("{label}+velocity")
    } else {
        label
    }
}

/// One scene at one speed, planned with one variant.
#[derive(Debug, Clone, PartialEq)]
pub struct MovingRun {
    pub scene: usize,
    pub scene_seed: u64,
    pub obstacles: usize,
    /// Obstacle speed over the robot's.
    pub speed: f64,
    pub variant: Variant,
    /// Planned with `gains.k_v` = the study's [`MovingConfig::k_v`] (the `+velocity` twin).
    pub velocity: bool,
    pub outcome: Outcome,
    pub iterations: usize,
    /// The least distance to any body over the run (at any instant).
    pub clearance: Option<f64>,
    /// Arrival time over the straight-line time, for reached runs.
    pub time_ratio: Option<f64>,
}

/// The scene `scene_seed` draws, every obstacle moving at `speed` times the robot's speed in
/// its own heading (the headings drawn after the scene from the same generator).
pub fn moving_scene(cfg: &SweepConfig, count: usize, scene_seed: u64, speed: f64) -> Scene {
    let mut rng = Rng::new(scene_seed);
    let spec = RandomSceneSpec::new(count, cfg.shapes.clone(), cfg.aligned);
    let mut scene = spec.generate(&mut rng);
    let robot = scene.planner.speed;
    for o in &mut scene.obstacles {
        let heading = DVec2::from_angle(rng.range(0.0, std::f64::consts::TAU));
        o.motion = Motion::Velocity(speed * robot * heading);
    }
    cfg.robot.put_in(scene)
}

fn run_scene(cfg: &MovingConfig, index: usize, count: usize) -> Vec<MovingRun> {
    let scene_seed = Rng::for_item(cfg.sweep.seed, index as u64).next_u64();
    let mut runs = Vec::new();
    for &speed in &cfg.speeds {
        let mut scene = moving_scene(&cfg.sweep, count, scene_seed, speed);
        let straight = scene.start.distance(scene.goal) / scene.planner.speed;
        for (variant, velocity) in cfg.planned() {
            if scene.check_mode(variant.mode, &scene.name).is_err() {
                continue;
            }
            variant.apply_to(&mut scene);
            scene.gains.k_v = if velocity { cfg.k_v } else { 0.0 };
            let r = plan(&scene);
            let timing = r.timing.as_ref();
            // A still run (speed 0) has no clock: it takes its steps at the robot's speed.
            let step_time = scene.planner.step / scene.planner.speed;
            let arrival = match timing {
                Some(t) => t.arrival_time.map(|a| a - t.start_time),
                None => (r.outcome == Outcome::Reached).then_some(r.iterations as f64 * step_time),
            };
            runs.push(MovingRun {
                scene: index,
                scene_seed,
                obstacles: count,
                speed,
                variant,
                velocity,
                outcome: r.outcome,
                iterations: r.iterations,
                clearance: timing.map_or_else(|| r.clearance(), |t| t.clearance),
                time_ratio: arrival.map(|a| a / straight),
            });
        }
    }
    runs
}

/// Plans every scene of `shard` ([`Shard::WHOLE`] for the whole study) at every speed with every
/// variant, in order; `progress` is called once per finished scene.
pub fn run_moving(cfg: &MovingConfig, shard: Shard, progress: impl Fn() + Sync) -> Vec<MovingRun> {
    let counts = scene_obstacle_counts(&cfg.sweep);
    let scenes: Vec<usize> = shard.items(counts.len()).collect();
    vortex_apf_model::par::map_slice(&scenes, |&i| {
        let runs = run_scene(cfg, i, counts[i]);
        progress();
        runs
    })
    .into_iter()
    .flatten()
    .collect()
}

/// One speed and variant (or its `+velocity` twin), summarised.
#[derive(Debug, Clone, PartialEq)]
pub struct MovingCell {
    pub speed: f64,
    pub variant: Variant,
    pub velocity: bool,
    pub runs: usize,
    pub reached: usize,
    pub collided: usize,
    pub trapped: usize,
    pub median_clearance: Option<f64>,
    pub p5_clearance: Option<f64>,
    pub median_time_ratio: Option<f64>,
}

/// Every speed and variant, in the order asked.
pub fn summarise_moving(cfg: &MovingConfig, runs: &[MovingRun]) -> Vec<MovingCell> {
    let mut cells = Vec::new();
    for &speed in &cfg.speeds {
        for (variant, velocity) in cfg.planned() {
            let these: Vec<&MovingRun> = runs
                .iter()
                .filter(|r| r.speed == speed && r.variant == variant && r.velocity == velocity)
                .collect();
            let count = |o: Outcome| these.iter().filter(|r| r.outcome == o).count();
            let clearances: Vec<f64> = these.iter().filter_map(|r| r.clearance).collect();
            cells.push(MovingCell {
                speed,
                variant,
                velocity,
                runs: these.len(),
                reached: count(Outcome::Reached),
                collided: count(Outcome::Collided),
                trapped: count(Outcome::Trapped),
                median_clearance: median(clearances.clone()),
                p5_clearance: quantile(clearances, 0.05),
                median_time_ratio: median(these.iter().filter_map(|r| r.time_ratio).collect()),
            });
        }
    }
    cells
}

/// moving.csv: one row per scene, speed and variant (and `+velocity` twin); the columns are in
/// the module's documentation.
pub fn moving_csv(cfg: &MovingConfig, runs: &[MovingRun]) -> String {
    let mut out = String::from(
        "seed,scene,scene_seed,obstacles,speed,variant,outcome,iterations,clearance,time_ratio\n",
    );
    let opt = |v: Option<f64>| v.map(|x| format!("{x:.6}")).unwrap_or_default();
    for r in runs {
        let _ = writeln!(
            out,
            "{},{},{},{},{},{},{},{},{},{}",
            cfg.sweep.seed,
            r.scene,
            r.scene_seed,
            r.obstacles,
            r.speed,
            label(r.variant, r.velocity),
            r.outcome.name(),
            r.iterations,
            opt(r.clearance),
            opt(r.time_ratio),
        );
    }
    out
}

/// moving.md: the table of [`summarise_moving`].
pub fn moving_markdown(cfg: &MovingConfig, cells: &[MovingCell]) -> String {
    let s = &cfg.sweep;
    let twins = if cfg.k_v > 0.0 {
        format!(
            ", each variant also with the velocity-aware term (+velocity, k_v = {})",
            cfg.k_v
        )
    } else {
        String::new()
    };
    let mut out = format!(
        "# Moving obstacles: {} scenes per count ({:?} obstacles), seed {}{twins}\n\n\
         | speed | variant | runs | reached | collided | trapped | clearance median | clearance 5% | time / straight |\n\
         |---|---|---|---|---|---|---|---|---|\n",
        s.scenes, s.obstacle_counts, s.seed
    );
    let pct = |n: usize, of: usize| format!("{:.1}%", 100.0 * n as f64 / of.max(1) as f64);
    let num = |v: Option<f64>| v.map_or("–".to_string(), |x| format!("{x:.3}"));
    for c in cells {
        let _ = writeln!(
            out,
            "| {} | {} | {} | {} | {} | {} | {} | {} | {} |",
            c.speed,
            label(c.variant, c.velocity),
            c.runs,
            pct(c.reached, c.runs),
            pct(c.collided, c.runs),
            pct(c.trapped, c.runs),
            num(c.median_clearance),
            num(c.p5_clearance),
            num(c.median_time_ratio),
        );
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sweep::run_sweep;
    use vortex_apf_model::random_scene::ShapeKind;
    use vortex_apf_model::scene::{Direction, FieldMode};

    fn config(speeds: Vec<f64>) -> MovingConfig {
        MovingConfig {
            sweep: SweepConfig {
                scenes: 6,
                seed: 7,
                obstacle_counts: vec![8],
                aligned: false,
                shapes: ShapeKind::ALL.to_vec(),
                variants: vec![
                    Variant::plain(FieldMode::Conventional, Direction::Auto),
                    Variant::plain(FieldMode::Vortex, Direction::Auto),
                ],
                robot: Default::default(),
            },
            speeds,
            k_v: 0.0,
        }
    }

    #[test]
    fn at_speed_zero_the_study_is_the_sweep_of_the_same_scenes() {
        let cfg = config(vec![0.0, 1.0]);
        let moving = run_moving(&cfg, Shard::WHOLE, || {});
        let still = run_sweep(&cfg.sweep, Shard::WHOLE, || {});
        let at_zero: Vec<&MovingRun> = moving.iter().filter(|r| r.speed == 0.0).collect();
        assert_eq!(at_zero.len(), still.len());
        for (m, s) in at_zero.iter().zip(&still) {
            assert_eq!(
                (m.scene, m.variant, m.outcome),
                (s.scene, s.variant, s.outcome)
            );
            assert_eq!(m.iterations, s.iterations);
        }
        // At speed 1 the same scenes move: some run differs from its still twin.
        let at_one = moving.iter().filter(|r| r.speed == 1.0);
        assert!(at_one
            .zip(&still)
            .any(|(m, s)| m.iterations != s.iterations));
    }

    #[test]
    fn a_gain_adds_a_velocity_twin_after_each_variant_and_leaves_the_plain_runs_alone() {
        let plain = config(vec![1.0]);
        let twinned = MovingConfig {
            k_v: 2000.0,
            ..plain.clone()
        };
        let without = run_moving(&plain, Shard::WHOLE, || {});
        let with = run_moving(&twinned, Shard::WHOLE, || {});
        assert_eq!(with.len(), 2 * without.len());
        let (twins, plains): (Vec<&MovingRun>, Vec<&MovingRun>) =
            with.iter().partition(|r| r.velocity);
        assert!(plains.iter().copied().eq(without.iter()));
        // Each twin follows its plain run, and the term changes some run.
        for pair in with.chunks(2) {
            assert_eq!(
                (pair[0].scene, pair[0].variant),
                (pair[1].scene, pair[1].variant)
            );
            assert!(!pair[0].velocity && pair[1].velocity);
        }
        assert!(twins
            .iter()
            .zip(&plains)
            .any(|(t, p)| t.iterations != p.iterations || t.clearance != p.clearance));
        let labels: Vec<String> = summarise_moving(&twinned, &with)
            .iter()
            .map(|c| label(c.variant, c.velocity))
            .collect();
        assert_eq!(
            labels,
            [
                "conventional",
                "conventional+velocity",
                "vortex-auto",
                "vortex-auto+velocity"
            ]
        );
    }

    #[test]
    fn a_scenes_headings_are_its_own_whatever_the_speed() {
        let cfg = config(vec![0.5, 1.5]);
        let slow = moving_scene(&cfg.sweep, 8, 42, 0.5);
        let fast = moving_scene(&cfg.sweep, 8, 42, 1.5);
        for (a, b) in slow.obstacles.iter().zip(&fast.obstacles) {
            let (va, vb) = (a.motion.velocity(0.0), b.motion.velocity(0.0));
            assert!((vb - 3.0 * va).length() < 1e-12);
            assert_eq!(a.shape, b.shape);
        }
        let cells = summarise_moving(&cfg, &run_moving(&cfg, Shard::WHOLE, || {}));
        assert_eq!(cells.len(), 4);
        assert!(cells.iter().all(|c| c.runs == 6));
    }
}

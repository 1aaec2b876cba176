//! The planner's runs as they were recorded: a digest of every outcome, step count and end of
//! basin maps over the remedies' scenes in every remedy, and of whole plans (paths, metrics,
//! traps) from random starts on random scenes. The planner's loop is tuned for speed; these
//! digests say the tuning changed no run, bit for bit. A deliberate change to the model changes
//! them too: then record the new digests printed by the failure.

use glam::DVec2;

use super::{plan_with, run_from, Outcome, Prepared};
use crate::grid::GridSpec;
use crate::random_scene::{RandomSceneSpec, ShapeKind};
use crate::rng::Rng;
use crate::scene::{Direction, Escape, FieldMode, Scene, Variant};

/// FNV-1a over 64-bit words: small, and enough to tell one run from another.
#[derive(Default)]
struct Digest(u64);

impl Digest {
    fn word(&mut self, w: u64) {
        let h = if self.0 == 0 {
            0xcbf2_9ce4_8422_2325
        } else {
            self.0
        };
        self.0 = (h ^ w).wrapping_mul(0x0000_0100_0000_01b3);
    }

    fn point(&mut self, p: DVec2) {
        self.word(p.x.to_bits());
        self.word(p.y.to_bits());
    }
}

/// An outcome as a number: its place in [`Outcome::ALL`].
fn outcome_index(outcome: Outcome) -> usize {
    Outcome::ALL
        .iter()
        .position(|&o| o == outcome)
        .expect("ALL lists every outcome")
}

const VARIANTS: [Variant; 8] = [
    Variant::plain(FieldMode::Conventional, Direction::Auto),
    Variant::plain(FieldMode::Vortex, Direction::Auto),
    Variant::plain(FieldMode::Vortex, Direction::Cw),
    Variant::plain(FieldMode::Hybrid, Direction::Ccw),
    Variant::plain(FieldMode::GeCui, Direction::Auto),
    Variant::plain(FieldMode::Navigation, Direction::Auto),
    Variant {
        mode: FieldMode::Conventional,
        direction: Direction::Auto,
        escape: Escape::RandomWalk,
    },
    Variant {
        mode: FieldMode::Conventional,
        direction: Direction::Auto,
        escape: Escape::Guided,
    },
];

/// Every run of a `cells`-square basin map of `scene`, through [`run_from`].
fn basin_digest(digest: &mut Digest, scene: &Scene, cells: u32) {
    let prepared = Prepared::new(scene);
    let spec = GridSpec::new(scene.bounds, cells, cells).expect("a valid grid");
    for j in 0..cells {
        for i in 0..cells {
            let run = run_from(&prepared, spec.position(i, j));
            digest.word(outcome_index(run.outcome) as u64);
            digest.word(run.iterations as u64);
            digest.point(run.end);
        }
    }
}

#[test]
fn basin_runs_on_the_remedies_scenes_are_the_recorded_ones() {
    let mut digest = Digest::default();
    for name in ["sarog", "u-trap", "near-goal", "tb3-world", "narrow-gap"] {
        let base = Scene::builtin(name).expect("a built-in scene");
        let harmonic = Variant::plain(FieldMode::Harmonic, Direction::Auto);
        for variant in VARIANTS.iter().chain([&harmonic]) {
            let mut scene = base.clone();
            variant.apply_to(&mut scene);
            if scene.check_mode(variant.mode, name).is_ok() {
                basin_digest(&mut digest, &scene, 40);
            }
        }
    }
    assert_eq!(
        digest.0, 0xa8ed_6165_ebab_c0f1,
        "basin runs changed: digest {:#x}",
        digest.0
    );
}

#[test]
fn whole_plans_on_random_scenes_are_the_recorded_ones() {
    let mut digest = Digest::default();
    for seed in 0..12u64 {
        let shapes = vec![ShapeKind::ALL[seed as usize % 3]];
        let spec = RandomSceneSpec::new(4 + seed as usize % 9, shapes, seed % 4 == 0);
        let mut rng = Rng::new(seed);
        let base = spec.generate(&mut rng);
        for variant in VARIANTS {
            let mut scene = base.clone();
            variant.apply_to(&mut scene);
            if scene.check_mode(variant.mode, "random").is_err() {
                continue;
            }
            let prepared = Prepared::new(&scene);
            for _ in 0..6 {
                let start = DVec2::new(rng.range(0.0, 400.0), rng.range(0.0, 400.0));
                let plan = plan_with(&prepared, start);
                digest.word(outcome_index(plan.outcome) as u64);
                digest.word(plan.iterations as u64);
                digest.word(plan.escapes as u64);
                plan.path.iter().for_each(|&p| digest.point(p));
                digest.word(plan.path_length.to_bits());
                digest.word(plan.turning.to_bits());
                plan.min_clearance
                    .iter()
                    .for_each(|c| digest.word(c.to_bits()));
                digest.word(plan.map_clearance.map_or(0, f64::to_bits));
                if let Some(trap) = plan.trap {
                    digest.point(trap.position);
                    digest.word(trap.kind as u64 + 2 * trap.spirals as u64);
                }
                digest.word(plan.collided_with.map_or(u64::MAX, |i| i as u64));
            }
        }
    }
    assert_eq!(
        digest.0, 0x8abe_787f_410d_953e,
        "plans changed: digest {:#x}",
        digest.0
    );
}

#[test]
fn a_basin_run_ends_where_the_whole_plan_ends() {
    // run_from keeps no path metrics; the run itself must be the plan's, step for step.
    for seed in 20..26u64 {
        let spec = RandomSceneSpec::new(8, ShapeKind::ALL.to_vec(), seed % 2 == 0);
        let mut rng = Rng::new(seed);
        let base = spec.generate(&mut rng);
        for variant in VARIANTS {
            let mut scene = base.clone();
            variant.apply_to(&mut scene);
            let prepared = Prepared::new(&scene);
            for _ in 0..8 {
                let start = DVec2::new(rng.range(0.0, 400.0), rng.range(0.0, 400.0));
                let (plan, run) = (plan_with(&prepared, start), run_from(&prepared, start));
                assert_eq!(
                    run.outcome,
                    plan.outcome,
                    "{} from {start}",
                    variant.label()
                );
                assert_eq!(run.iterations, plan.iterations, "{}", variant.label());
                assert_eq!(Some(&run.end), plan.path.last(), "{}", variant.label());
            }
        }
    }
}

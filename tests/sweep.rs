//! The planner study: reproducible, and it shows the vortex field's point on SAROG scenes.

use vortex_apf::planner::Outcome;
use vortex_apf::random_scene::ShapeKind;
use vortex_apf::shard::Shard;
use vortex_apf::sweep::{run_sweep, runs_csv, summarise, SweepConfig, Variant};
use vortex_apf::{Direction, FieldMode};

fn config(scenes: usize, aligned: bool) -> SweepConfig {
    SweepConfig {
        scenes,
        seed: 2024,
        obstacle_counts: vec![5, 10],
        aligned,
        shapes: ShapeKind::ALL.to_vec(),
        variants: Variant::STUDY.to_vec(),
    }
}

fn csv_with_threads(cfg: &SweepConfig, threads: usize) -> String {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap();
    pool.install(|| runs_csv(cfg, &run_sweep(cfg, Shard::WHOLE, || {})))
}

#[test]
fn same_seed_same_csv_whatever_the_thread_count() {
    let cfg = config(12, false);
    let one = csv_with_threads(&cfg, 1);
    let three = csv_with_threads(&cfg, 3);
    assert_eq!(one, three);
    assert_eq!(one.lines().count(), 1 + 2 * 12 * Variant::STUDY.len());
    let other_seed = SweepConfig {
        seed: 2025,
        ..cfg.clone()
    };
    assert_ne!(
        one,
        csv_with_threads(&other_seed, 2),
        "the seed must matter"
    );
}

#[test]
fn vortex_auto_beats_conventional_on_aligned_scenes() {
    let cfg = SweepConfig {
        obstacle_counts: vec![5],
        ..config(220, true)
    };
    let runs = run_sweep(&cfg, Shard::WHOLE, || {});
    let cells = summarise(&cfg, &runs);
    let rate = |mode, direction| {
        let c = cells
            .iter()
            .find(|c| c.variant == Variant::plain(mode, direction))
            .unwrap();
        assert!(
            c.solvable >= 200,
            "need at least 200 solvable aligned scenes, got {}",
            c.solvable
        );
        c.success_rate()
    };
    let conventional = rate(FieldMode::Conventional, Direction::Auto);
    let vortex = rate(FieldMode::Vortex, Direction::Auto);
    assert!(
        conventional < vortex,
        "conventional {conventional} vs vortex auto {vortex}"
    );
    // Each run ends in exactly one outcome, and the table accounts for every solvable run.
    for c in &cells {
        assert_eq!(
            c.reached + c.trapped + c.collided + c.iteration_limit + c.unreachable,
            c.solvable
        );
    }
    assert!(runs.iter().any(|r| r.outcome == Outcome::Trapped));
}

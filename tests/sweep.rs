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
        robot: Default::default(),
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

/// `vortex-apf sweep ARGS --out-dir OUT`.
fn sweep_cli(args: &[&str], out: &std::path::Path) -> std::process::Output {
    assert_cmd::Command::cargo_bin("vortex-apf")
        .unwrap()
        .arg("sweep")
        .args(args)
        .arg("--out-dir")
        .arg(out)
        .output()
        .unwrap()
}

fn scratch(name: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("vortex-apf-sweep-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

/// A moving study of 3 scenes of 10 obstacles at speed 1, conventional and vortex-cw, with
/// `extra`; its moving.csv and moving.md.
fn small_moving_study(extra: &[&str], out: &std::path::Path) -> (String, String) {
    let mut args = vec!["--scenes", "3", "--obstacles", "10", "--seed", "5"];
    args.extend(["--modes", "conventional,vortex-cw", "--moving", "1"]);
    args.extend(extra);
    let output = sweep_cli(&args, out);
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    let read = |name: &str| std::fs::read_to_string(out.join(name)).unwrap();
    (read("moving.csv"), read("moving.md"))
}

#[test]
fn a_moving_study_with_k_v_adds_a_velocity_twin_that_plans_otherwise() {
    let dir = scratch("k-v");
    let (plain_csv, _) = small_moving_study(&[], &dir.join("plain"));
    let (csv, md) = small_moving_study(&["--k-v", "2000"], &dir.join("k-v"));
    let mut lines = csv.lines();
    let header = lines.next().unwrap();
    assert_eq!(
        header,
        plain_csv.lines().next().unwrap(),
        "the same columns"
    );
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    assert_eq!(rows.len(), 3 * 2 * 2, "{csv}");
    assert!(rows.iter().all(|r| r.len() == header.split(',').count()));
    // Every variant's twin right after it, on the same scene and speed.
    let variant = header.split(',').position(|c| c == "variant").unwrap();
    for pair in rows.chunks(2) {
        assert_eq!(pair[1][variant], format!("{}+velocity", pair[0][variant]));
        assert_eq!(pair[0][..variant], pair[1][..variant]);
    }
    // The plain runs are the study without the term, and the term changes some run's ending,
    // length or closest approach.
    let plain: Vec<&str> = csv.lines().skip(1).step_by(2).collect();
    assert_eq!(plain, plain_csv.lines().skip(1).collect::<Vec<_>>());
    assert!(
        rows.chunks(2)
            .any(|p| p[0][variant + 1..] != p[1][variant + 1..]),
        "k_v changed nothing: {csv}"
    );
    for label in ["| conventional+velocity |", "| vortex-cw+velocity |"] {
        assert!(md.contains(label), "{md}");
    }
    assert!(md.contains("k_v = 2000"), "{md}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_bad_k_v_is_refused_in_one_line_with_nothing_written() {
    let out = scratch("bad-k-v");
    let moving = ["--scenes", "2", "--obstacles", "3", "--moving", "0,1"];
    let cases: [(&[&str], &str); 4] = [
        (&["--scenes", "2", "--k-v", "100"], "needs --moving"),
        (&["--k-v", "-1"], "--k-v -1"),
        (&["--k-v", "inf"], "--k-v inf"),
        (&["--k-v", "NaN"], "--k-v NaN"),
    ];
    for (i, (args, said)) in cases.into_iter().enumerate() {
        let args: Vec<&str> = if i == 0 {
            args.to_vec()
        } else {
            moving.iter().chain(args).copied().collect()
        };
        let output = sweep_cli(&args, &out);
        let stderr = String::from_utf8_lossy(&output.stderr);
        assert_eq!(output.status.code(), Some(2), "{args:?}: {stderr}");
        let errors: Vec<&str> = stderr.lines().filter(|l| l.starts_with("error:")).collect();
        assert_eq!(errors.len(), 1, "{stderr}");
        assert!(errors[0].contains(said), "`{said}` not in {stderr}");
        assert!(!out.exists(), "{args:?} wrote {}", out.display());
    }
}

/// `sweep` plans the scenes it generates: a `--set` key other than the robot's would reach none
/// of them, so it is refused rather than ignored.
#[test]
fn scene_keys_are_refused_where_they_would_reach_no_scene() {
    let out = scratch("set-refused");
    let output = sweep_cli(&["--set", "gains.rho0=40", "--scenes", "2"], &out);
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert_eq!(output.status.code(), Some(2), "{stderr}");
    assert!(
        stderr.contains("--set gains.rho0=40: a study generates its scenes, and only robot.*"),
        "{stderr}"
    );
    assert!(!out.exists(), "wrote {}", out.display());
}

/// A study's robot is in every scene it generates: the bodies grown by its radius, the drive a
/// unicycle's. Reached runs keep their body clear of every obstacle as written.
#[test]
fn a_studys_robot_is_planned_in_every_scene() {
    let keys = ["robot.model=unicycle", "robot.radius=3", "robot.w_max=1"].map(String::from);
    let robot = vortex_apf::study_robot::StudyRobot::from_keys(&keys).unwrap();
    let cfg = SweepConfig {
        robot,
        ..config(6, false)
    };
    let plain = run_sweep(&config(6, false), Shard::WHOLE, || {});
    let driven = run_sweep(&cfg, Shard::WHOLE, || {});
    assert_eq!(plain.len(), driven.len());
    assert!(plain.iter().zip(&driven).any(|(a, b)| a != b));
    for r in driven.iter().filter(|r| r.outcome == Outcome::Reached) {
        // Clearances are to the grown bodies: the robot's surface to the bodies as written.
        assert!(r.min_clearance >= 0.0, "{r:?}");
    }
}

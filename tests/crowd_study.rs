//! The crowd study: ORCA crosses circle-8 cleanly, the study's files depend neither on the
//! thread count nor on how it is sharded, and bad flags are refused with exit 2 and one line.

mod common;

use std::path::{Path, PathBuf};
use std::process::Output;

use assert_cmd::Command;
use vortex_apf::crowd::{self, orca, CrowdConfig, CrowdVariant, Kind};
use vortex_apf::figures::charts;
use vortex_apf::planner::RobotOutcome;
use vortex_apf::shard::Shard;
use vortex_apf::Scene;

const FILES: [&str; 4] = ["crowd.csv", "crowd-summary.json", "crowd.md", "crowd.png"];

fn cli() -> Command {
    let mut cmd = Command::cargo_bin("vortex-apf").unwrap();
    for var in [
        "SLURM_ARRAY_TASK_ID",
        "SLURM_ARRAY_TASK_COUNT",
        "SLURM_ARRAY_TASK_MIN",
    ] {
        cmd.env_remove(var);
    }
    cmd
}

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("vortex-apf-crowd-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// A small study: circles and swaps of 2 and 4 robots, two seeds, three variants.
const SMALL: [&str; 11] = [
    "crowd",
    "--counts",
    "2,4",
    "--seeds",
    "2",
    "--kinds",
    "circle,swap-obstacles",
    "--variants",
    "vortex-cw,velocity-aware,orca",
    "--seed",
    "5",
];

fn small(extra: &[&str], out: &Path) -> Output {
    let output = cli()
        .args(SMALL)
        .args(extra)
        .arg("--out-dir")
        .arg(out)
        .output()
        .unwrap();
    common::assert_succeeded(&output);
    output
}

#[test]
fn orca_takes_circle_8_across_without_a_collision() {
    let scene = Scene::builtin("circle-8").unwrap();
    let m = orca::run(&scene, 1);
    let reached = RobotOutcome::ALL
        .iter()
        .position(|&o| o == RobotOutcome::Reached)
        .unwrap();
    assert_eq!(m.outcomes[reached], 8, "{m:?}");
    assert!(m.least_separation.unwrap() >= 0.0, "{m:?}");
    assert!(m.makespan_ratio.unwrap() >= 1.0, "{m:?}");
}

#[test]
fn the_studys_files_do_not_depend_on_the_thread_count() {
    let cfg = CrowdConfig {
        kinds: Kind::ALL.to_vec(),
        counts: vec![2, 8],
        seeds: 2,
        seed: 11,
        variants: CrowdVariant::DEFAULT.to_vec(),
    };
    let texts = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        let runs = pool.install(|| crowd::run_crowd(&cfg, Shard::WHOLE, || {}));
        charts::crowd_files(&cfg, &runs).texts
    };
    let one = texts(1);
    assert_eq!(one, texts(2));
    let csv = &one[0].1;
    assert_eq!(
        csv.lines().count(),
        1 + 3 * 2 * 2 * CrowdVariant::DEFAULT.len()
    );
}

#[test]
fn shards_merged_give_the_unsharded_files() {
    let whole = scratch("whole");
    small(&[], &whole);
    let parts = scratch("parts");
    for shard in ["0/3", "1/3", "2/3"] {
        small(&["--shard", shard], &parts);
    }
    let merged = scratch("merged");
    let output = cli()
        .arg("merge")
        .arg(&parts)
        .arg("--out-dir")
        .arg(&merged)
        .output()
        .unwrap();
    common::assert_succeeded(&output);
    let stdout = String::from_utf8_lossy(&output.stdout);
    assert!(stdout.contains("crowd study (8 scenes)"), "{stdout}");
    for name in FILES {
        let a = std::fs::read(whole.join(name)).unwrap();
        let b = std::fs::read(merged.join(name)).unwrap();
        assert!(
            a == b,
            "{name} differs between the whole run and the merged shards"
        );
    }
    for dir in [whole, parts, merged] {
        let _ = std::fs::remove_dir_all(dir);
    }
}

#[test]
fn bad_flags_are_refused_with_one_line() {
    let out = scratch("refused");
    let cases: [(&[&str], &str); 6] = [
        (&["--counts", "1"], "at least 2 robots"),
        (&["--counts", "3", "--kinds", "swap"], "even"),
        (&["--seeds", "0"], "--seeds"),
        (&["--kinds", "square"], "unknown kind `square`"),
        (&["--variants", "harmonic"], "whole-field"),
        (&["--variants", "vortex"], "needs a direction"),
    ];
    for (args, words) in cases {
        let output = cli()
            .arg("crowd")
            .args(args)
            .arg("--out-dir")
            .arg(&out)
            .output()
            .unwrap();
        let stderr = String::from_utf8_lossy(&output.stderr);
        assert_eq!(output.status.code(), Some(2), "{args:?}: {stderr}");
        let errors: Vec<&str> = stderr.lines().filter(|l| l.starts_with("error:")).collect();
        assert_eq!(errors.len(), 1, "{args:?}: {stderr}");
        assert!(
            errors[0].contains(words),
            "{args:?}: `{words}` not in {}",
            errors[0]
        );
    }
    let set = cli()
        .args(["crowd", "--set", "gains.k_r=1", "--out-dir"])
        .arg(&out)
        .output()
        .unwrap();
    assert_eq!(set.status.code(), Some(2));
    let _ = std::fs::remove_dir_all(out);
}

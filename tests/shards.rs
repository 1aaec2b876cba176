//! Sharded studies: `sweep`, `sweep --moving` and `movingai` split N ways with `--shard K/N` (or
//! `auto`, from a Slurm array task's variables) and put back together by `merge` give byte for
//! byte the files of the unsharded run; `merge` refuses missing, doubled and foreign shards by
//! name, exit 2, with nothing written.

mod common;

use std::path::{Path, PathBuf};
use std::process::Output;

use assert_cmd::Command;

const STUDY_FILES: [&str; 3] = ["runs.csv", "summary.md", "success.png"];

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
    let dir = std::env::temp_dir().join(format!("vortex-apf-shards-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn arena() -> (PathBuf, PathBuf) {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/maps/movingai_arena");
    (dir.join("arena.map"), dir.join("arena.map.scen"))
}

fn ok(output: Output) -> Output {
    common::assert_succeeded(&output);
    output
}

/// A refusal: exit status 2 and one line on stderr holding every one of `words`.
fn refused(output: Output, words: &[&str]) {
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert_eq!(output.status.code(), Some(2), "{stderr}");
    let line = stderr
        .lines()
        .find(|l| l.starts_with("error:"))
        .unwrap_or_else(|| panic!("no error line in {stderr}"));
    for word in words {
        assert!(line.contains(word), "`{word}` not in: {line}");
    }
}

/// A small sweep of seed 3, or of `--seed` in `extra`.
fn sweep(extra: &[&str], out: &Path) -> Output {
    let seed = extra.contains(&"--seed");
    cli()
        .args(["sweep", "--scenes", "5", "--obstacles", "5,20"])
        .args(if seed { &[][..] } else { &["--seed", "3"][..] })
        .args(extra)
        .arg("--out-dir")
        .arg(out)
        .output()
        .unwrap()
}

/// The sweep of the moving study's tests: 4 scenes, 2 variants.
const SMALL_SCENES: [&str; 9] = [
    "sweep",
    "--scenes",
    "2",
    "--obstacles",
    "3,6",
    "--seed",
    "3",
    "--modes",
    "conventional,vortex-auto",
];

/// A small moving-obstacle study (4 scenes, 2 speeds, 2 variants) of seed 3, or of `--moving`
/// in `extra`.
fn moving(extra: &[&str], out: &Path) -> Output {
    let speeds = extra.contains(&"--moving");
    cli()
        .args(SMALL_SCENES)
        .args(if speeds {
            &[][..]
        } else {
            &["--moving", "0,1"][..]
        })
        .args(extra)
        .arg("--out-dir")
        .arg(out)
        .output()
        .unwrap()
}

/// The names of the files in `dir`, sorted.
fn listing(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    names
}

fn movingai(extra: &[&str], out: &Path) -> Output {
    let (map, scen) = arena();
    cli()
        .arg("movingai")
        .arg(map)
        .arg(scen)
        .args(["--limit", "30"])
        .args(extra)
        .arg("--out-dir")
        .arg(out)
        .output()
        .unwrap()
}

fn merge(shards: &Path, out: &Path) -> Output {
    cli()
        .arg("merge")
        .arg(shards)
        .arg("--out-dir")
        .arg(out)
        .output()
        .unwrap()
}

/// Merges `dir/shards`, which must hold three shard files and nothing else (a shard writes no
/// study files of its own), into `dir/merged`; merge must say it merged `study`.
fn merge_three(dir: &Path, study: &str) {
    assert_eq!(
        listing(&dir.join("shards")),
        [
            "shard-0-of-3.json",
            "shard-1-of-3.json",
            "shard-2-of-3.json"
        ]
    );
    let out = ok(merge(&dir.join("shards"), &dir.join("merged")));
    let said = String::from_utf8_lossy(&out.stdout);
    assert!(
        said.contains(&format!("merged 3 shards of {study}")),
        "{said}"
    );
}

fn assert_same_files(whole: &Path, merged: &Path) {
    assert_same(whole, merged, &STUDY_FILES);
}

fn assert_same(whole: &Path, merged: &Path, files: &[&str]) {
    for &name in files {
        let a = std::fs::read(whole.join(name)).unwrap_or_else(|e| panic!("{name}: {e}"));
        let b = std::fs::read(merged.join(name)).unwrap_or_else(|e| panic!("merged {name}: {e}"));
        assert!(a == b, "merged {name} differs from the unsharded run's");
    }
}

#[test]
fn a_sweep_in_three_shards_merges_into_the_unsharded_files() {
    let dir = scratch("sweep");
    ok(sweep(&[], &dir.join("whole")));
    for k in 0..3 {
        ok(sweep(&["--shard", &format!("{k}/3")], &dir.join("shards")));
    }
    merge_three(&dir, "a sweep study (10 scenes)");
    assert_same_files(&dir.join("whole"), &dir.join("merged"));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_moving_study_in_three_shards_merges_into_the_unsharded_files() {
    let dir = scratch("moving");
    ok(moving(&[], &dir.join("whole")));
    // Shard 1 of 3 holds scene 1 of the 4 (scene i is shard i mod 3's).
    for k in [2, 0, 1] {
        let out = ok(moving(&["--shard", &format!("{k}/3")], &dir.join("shards")));
        let said = String::from_utf8_lossy(&out.stdout).into_owned();
        let scenes = if k == 0 { 2 } else { 1 };
        let line = format!("shard {k}/3: {scenes} of 4 scenes x 2 speeds x 2 variants");
        assert!(said.contains(&line), "{said}");
    }
    merge_three(&dir, "a moving study (4 scenes)");
    // The moving study's two files, and not the still sweep's.
    assert_eq!(listing(&dir.join("whole")), ["moving.csv", "moving.md"]);
    assert_eq!(listing(&dir.join("merged")), ["moving.csv", "moving.md"]);
    assert_same(
        &dir.join("whole"),
        &dir.join("merged"),
        &["moving.csv", "moving.md"],
    );
    // 4 scenes x 2 speeds x 2 variants, and the header.
    let csv = std::fs::read_to_string(dir.join("merged/moving.csv")).unwrap();
    assert_eq!(csv.lines().count(), 1 + 4 * 2 * 2, "{csv}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn merge_refuses_moving_shards_of_other_studies_speeds_and_splits() {
    let dir = scratch("moving-refusals");
    let shards = dir.join("shards");
    let out = dir.join("out");
    ok(moving(&["--shard", "0/2"], &shards));
    refused(
        merge(&shards, &out),
        &["1 of 2 shards missing: shard-1-of-2.json"],
    );
    // The still sweep of the same scenes and variants, standing in for shard 1.
    let still = dir.join("still");
    ok(cli()
        .args(SMALL_SCENES)
        .args(["--shard", "1/2"])
        .arg("--out-dir")
        .arg(&still)
        .output()
        .unwrap());
    let stand_in = |from: &Path| {
        std::fs::copy(
            from.join("shard-1-of-2.json"),
            shards.join("shard-1-of-2.json"),
        )
        .unwrap();
    };
    stand_in(&still);
    refused(
        merge(&shards, &out),
        &[
            "shard-1-of-2.json",
            "from a different study",
            "study.command is",
        ],
    );
    // The same scenes at other speeds.
    let faster = dir.join("faster");
    ok(moving(&["--moving", "0,2", "--shard", "1/2"], &faster));
    stand_in(&faster);
    refused(
        merge(&shards, &out),
        &["shard-1-of-2.json", "study.speeds is"],
    );
    ok(moving(&["--shard", "1/2"], &shards));
    let copy = shards.join("shard-1-of-2 (copy).json");
    std::fs::copy(shards.join("shard-1-of-2.json"), &copy).unwrap();
    refused(
        merge(&shards, &out),
        &["shard 1/2 twice", "shard-1-of-2.json", "(copy)"],
    );
    std::fs::remove_file(&copy).unwrap();
    // A shard of another split of the same study.
    ok(moving(&["--shard", "0/3"], &shards));
    refused(merge(&shards, &out), &["shards is"]);
    assert!(!out.exists(), "a refused merge writes nothing");
    std::fs::remove_file(shards.join("shard-0-of-3.json")).unwrap();
    ok(merge(&shards, &out));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_velocity_aware_study_merges_only_with_shards_of_its_own_gain() {
    let dir = scratch("moving-k-v");
    let (shards, out) = (dir.join("shards"), dir.join("out"));
    let gain = ["--k-v", "2000"];
    ok(moving(&gain, &dir.join("whole")));
    ok(moving(&[&gain[..], &["--shard", "0/2"]].concat(), &shards));
    // Shard 1 of the same scenes with another gain, and with none.
    let stand_in = |extra: &[&str], name: &str| {
        let from = dir.join(name);
        ok(moving(&[extra, &["--shard", "1/2"]].concat(), &from));
        std::fs::copy(
            from.join("shard-1-of-2.json"),
            shards.join("shard-1-of-2.json"),
        )
        .unwrap();
    };
    stand_in(&["--k-v", "500"], "other-gain");
    refused(
        merge(&shards, &out),
        &["shard-1-of-2.json", "study.k_v is 500.0 here, 2000.0 there"],
    );
    stand_in(&[], "no-gain");
    refused(
        merge(&shards, &out),
        &["shard-1-of-2.json", "study.k_v is 0.0 here, 2000.0 there"],
    );
    assert!(!out.exists(), "a refused merge writes nothing");
    // With its own gain it merges into the unsharded run's files, twins and all.
    stand_in(&gain, "same-gain");
    ok(merge(&shards, &out));
    assert_same(&dir.join("whole"), &out, &["moving.csv", "moving.md"]);
    let csv = std::fs::read_to_string(out.join("moving.csv")).unwrap();
    assert_eq!(csv.matches("+velocity,").count(), 4 * 2 * 2, "{csv}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_benchmark_from_slurm_task_ids_merges_into_the_unsharded_files() {
    let dir = scratch("movingai");
    ok(movingai(&[], &dir.join("whole")));
    // Tasks numbered from 1, run out of order, one of them retried: the retry replaces its file.
    for id in [4, 2, 1, 3, 2] {
        let (map, scen) = arena();
        ok(cli()
            .arg("movingai")
            .arg(map)
            .arg(scen)
            .args(["--limit", "30", "--shard", "auto", "--out-dir"])
            .arg(dir.join("shards"))
            .env("SLURM_ARRAY_TASK_ID", id.to_string())
            .env("SLURM_ARRAY_TASK_COUNT", "4")
            .env("SLURM_ARRAY_TASK_MIN", "1")
            .output()
            .unwrap());
    }
    assert_eq!(std::fs::read_dir(dir.join("shards")).unwrap().count(), 4);
    ok(merge(&dir.join("shards"), &dir.join("merged")));
    assert_same_files(&dir.join("whole"), &dir.join("merged"));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn merge_refuses_missing_doubled_and_foreign_shards_by_name() {
    let dir = scratch("refusals");
    let shards = dir.join("shards");
    for k in [0, 2] {
        ok(movingai(&["--shard", &format!("{k}/3")], &shards));
    }
    let out = dir.join("out");
    refused(
        merge(&shards, &out),
        &["1 of 3 shards missing: shard-1-of-3.json"],
    );

    ok(movingai(&["--shard", "1/3"], &shards));
    let copy = shards.join("shard-2-of-3 (copy).json");
    std::fs::copy(shards.join("shard-2-of-3.json"), &copy).unwrap();
    refused(
        merge(&shards, &out),
        &["shard 2/3 twice", "shard-2-of-3.json", "(copy)"],
    );
    std::fs::remove_file(&copy).unwrap();

    // A shard of the same map with other gains, standing in for shard 1.
    let other = dir.join("other");
    ok(movingai(
        &["--set", "gains.rho0=8", "--shard", "1/3"],
        &other,
    ));
    std::fs::copy(
        other.join("shard-1-of-3.json"),
        shards.join("shard-1-of-3.json"),
    )
    .unwrap();
    refused(
        merge(&shards, &out),
        &[
            "shard-1-of-3.json",
            "from a different study",
            "study.scene.gains.",
        ],
    );

    // A shard of another split of the same study.
    ok(movingai(&["--shard", "1/2"], &shards));
    std::fs::remove_file(shards.join("shard-1-of-3.json")).unwrap();
    refused(
        merge(&shards, &out),
        &["shard-1-of-2.json", "shards is 2 here, 3 there"],
    );
    std::fs::remove_file(shards.join("shard-1-of-2.json")).unwrap();

    std::fs::write(
        shards.join("shard-1-of-3.json"),
        "{\"format\": \"something else\"}",
    )
    .unwrap();
    refused(
        merge(&shards, &out),
        &["shard-1-of-3.json", "not a shard file"],
    );
    refused(merge(&dir.join("empty"), &out), &["empty", "cannot read"]);
    assert!(!out.exists(), "a refused merge writes nothing");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn merge_refuses_shards_of_other_seeds_and_versions() {
    let dir = scratch("seeds");
    let shards = dir.join("shards");
    ok(sweep(&["--shard", "0/2"], &shards));
    let other = dir.join("other");
    ok(sweep(&["--seed", "4", "--shard", "1/2"], &other));
    std::fs::copy(
        other.join("shard-1-of-2.json"),
        shards.join("shard-1-of-2.json"),
    )
    .unwrap();
    refused(
        merge(&shards, &dir.join("out")),
        &[
            "shard-1-of-2.json",
            "study.seed is 4 here, 3 there",
            "shard-0-of-2.json",
        ],
    );
    // The same shard as written by another version of the program.
    ok(sweep(&["--shard", "1/2"], &shards));
    let path = shards.join("shard-0-of-2.json");
    let text = std::fs::read_to_string(&path).unwrap();
    let version = format!("\"version\":\"{}\"", env!("CARGO_PKG_VERSION"));
    assert!(text.contains(&version));
    std::fs::write(&path, text.replace(&version, "\"version\":\"0.0.1\"")).unwrap();
    refused(merge(&shards, &dir.join("out")), &["version is"]);
    assert!(!dir.join("out").exists());
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn bad_shard_values_are_refused_before_any_work() {
    let dir = scratch("bad-values");
    let out = dir.join("out");
    refused(sweep(&["--shard", "3/3"], &out), &["--shard", "3/3"]);
    refused(sweep(&["--shard", "two"], &out), &["--shard", "K/N"]);
    refused(
        sweep(&["--shard", "auto"], &out),
        &["--shard", "SLURM_ARRAY_TASK_ID is not set"],
    );
    let (map, scen) = arena();
    refused(
        cli()
            .arg("movingai")
            .arg(&map)
            .arg(&scen)
            .args(["--shard", "0/2"])
            .output()
            .unwrap(),
        &["--shard needs --out-dir"],
    );
    refused(movingai(&["--shard", "0/2", "--json"], &out), &["--json"]);
    assert!(!out.exists(), "nothing written");
    let _ = std::fs::remove_dir_all(&dir);
}

/// `--set robot.*` reaches every scene a sweep generates, and its shards merge only with parts
/// planned for the same robot; other keys are refused, as a misspelt robot key is.
#[test]
fn a_sweep_for_a_robot_merges_only_with_shards_of_the_same_robot() {
    let dir = scratch("sweep-robot");
    let (shards, out) = (dir.join("shards"), dir.join("out"));
    let robot = ["--set", "robot.model=unicycle", "--set", "robot.radius=2"];
    ok(sweep(&robot, &dir.join("whole")));
    ok(sweep(&[&robot[..], &["--shard", "0/2"]].concat(), &shards));
    let point = dir.join("point");
    ok(sweep(&["--shard", "1/2"], &point));
    std::fs::copy(
        point.join("shard-1-of-2.json"),
        shards.join("shard-1-of-2.json"),
    )
    .unwrap();
    refused(merge(&shards, &out), &["shard-1-of-2.json", "study.robot"]);
    ok(sweep(&[&robot[..], &["--shard", "1/2"]].concat(), &shards));
    ok(merge(&shards, &out));
    assert_same(&dir.join("whole"), &out, &["runs.csv", "summary.md"]);
    let whole = std::fs::read_to_string(dir.join("whole/runs.csv")).unwrap();
    ok(sweep(&[], &dir.join("plain")));
    let plain = std::fs::read_to_string(dir.join("plain/runs.csv")).unwrap();
    assert_ne!(whole, plain, "the robot changed no run");
    refused(
        sweep(&["--set", "gains.rho0=3"], &dir.join("bad")),
        &["gains.rho0", "only robot.* keys"],
    );
    refused(
        sweep(&["--set", "robot.model=wheel"], &dir.join("bad")),
        &["robot.model", "wheel"],
    );
    assert!(!dir.join("bad").exists(), "a refused study writes nothing");
    let _ = std::fs::remove_dir_all(&dir);
}

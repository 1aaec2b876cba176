//! The remedies from the command line: `plan` reports escapes, the remedy gains and the
//! navigation function's sphere-world rule are checked with one line and exit 2, and the variant
//! grammar `MODE[-DIRECTION][+ESCAPE]` runs in `movingai` and `sweep`.

mod common;

use std::path::{Path, PathBuf};

use assert_cmd::Command;
use common::exit_and_stderr;

fn cli() -> Command {
    Command::cargo_bin("vortex-apf").unwrap()
}

fn arena() -> (PathBuf, PathBuf) {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/maps/movingai_arena");
    (dir.join("arena.map"), dir.join("arena.map.scen"))
}

fn plan_json(args: &[&str]) -> serde_json::Value {
    let out = cli().args(args).args(["plan", "--json"]).output().unwrap();
    common::success_json(&out)
}

fn refused(args: &[&str], says: &str) {
    let out = cli().args(args).output().unwrap();
    let (code, stderr) = exit_and_stderr(&out);
    assert_eq!(code, 2, "{args:?}: {stderr}");
    assert_eq!(stderr.trim().lines().count(), 1, "{args:?}: {stderr}");
    assert!(stderr.contains(says), "{args:?}: {stderr}");
    assert!(out.stdout.is_empty(), "{args:?}");
}

/// A value clap's parser refuses: exit 2 and the reason on its first line (clap adds its usage
/// hint below).
fn refused_flag(args: &[&str], says: &str) {
    let out = cli().args(args).output().unwrap();
    let (code, stderr) = exit_and_stderr(&out);
    assert_eq!(code, 2, "{args:?}: {stderr}");
    assert!(
        stderr.lines().next().unwrap_or("").contains(says),
        "{args:?}: {stderr}"
    );
    assert!(out.stdout.is_empty(), "{args:?}");
}

#[test]
fn plan_json_counts_the_escapes() {
    let plain = plan_json(&["--set", "field.mode=conventional"]);
    assert_eq!(plain["outcome"], "trapped");
    assert_eq!(plain["escape"], "none");
    assert_eq!(plain["escapes"], 0);
    let walked = plan_json(&[
        "--set",
        "field.mode=conventional",
        "--set",
        "planner.escape=random-walk",
        "--set",
        "planner.max_iterations=4000",
    ]);
    assert_eq!(walked["outcome"], "reached");
    assert!(walked["escapes"].as_u64().unwrap() >= 1);
    let guided = plan_json(&[
        "--scene",
        "u-trap",
        "--set",
        "field.mode=conventional",
        "--set",
        "planner.escape=guided",
    ]);
    assert_eq!(guided["outcome"], "reached");
    assert_eq!(guided["escape"], "guided");
    assert_eq!(guided["escapes"], 1);
}

#[test]
fn the_plan_flags_take_every_registered_mode_and_escape() {
    let out = cli()
        .args([
            "--scene", "u-trap", "plan", "--mode", "ge-cui", "--escape", "guided",
        ])
        .output()
        .unwrap();
    common::assert_succeeded(&out);
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        text.contains("mode ge-cui") && text.contains("escape guided"),
        "{text}"
    );
    refused_flag(
        &["plan", "--escape", "teleport"],
        "expected none, random-walk or guided",
    );
}

#[test]
fn navigation_is_refused_off_sphere_worlds_naming_the_first_obstacle() {
    let polygon = "key `obstacles[0]`: is a polygon";
    refused(
        &["--scene", "u-trap", "plan", "--mode", "navigation"],
        polygon,
    );
    refused(
        &[
            "--scene",
            "u-trap",
            "--set",
            "field.mode=navigation",
            "plan",
        ],
        polygon,
    );
    refused(
        &[
            "--scene",
            "tb3-world",
            "critical",
            "--set",
            "field.mode=navigation",
        ],
        "key `map`",
    );
    let out = std::env::temp_dir().join(format!("vortex-apf-remedies-{}.png", std::process::id()));
    let out_arg = out.display().to_string();
    refused(
        &[
            "--scene",
            "u-trap",
            "render",
            "--modes",
            "navigation",
            "--out",
            &out_arg,
        ],
        polygon,
    );
    refused(
        &[
            "--scene",
            "u-trap",
            "basins",
            "--modes",
            "navigation",
            "--out",
            &out_arg,
        ],
        polygon,
    );
    assert!(!out.exists());
}

#[test]
fn remedy_gains_are_checked_with_their_key() {
    refused(
        &["--set", "gains.ge_cui_n=-1", "plan"],
        "key `gains.ge_cui_n`",
    );
    refused(
        &["--set", "gains.nav_k=0", "plan"],
        "key `gains.nav_k`: must be at least 1",
    );
    refused(
        &["--set", "planner.walk_tries=0", "plan"],
        "key `planner.walk_tries`",
    );
    refused(&["--set", "field.world=[1.0, 2.0]", "plan"], "field.world");
}

#[test]
fn movingai_runs_the_remedy_variants_and_refuses_navigation_on_a_map() {
    let (map, scen) = arena();
    let modes = "ge-cui,conventional+random-walk,vortex-auto+guided,conventional+guided";
    let out = cli()
        .arg("movingai")
        .arg(&map)
        .arg(&scen)
        .args(["--limit", "6", "--json", "--modes", modes])
        .output()
        .unwrap();
    let json = common::success_json(&out);
    for label in modes.split(',') {
        assert!(
            json["modes"][label]["reached"].is_number(),
            "{label}: {json}"
        );
    }
    let out = cli()
        .arg("movingai")
        .arg(&map)
        .arg(&scen)
        .args(["--modes", "navigation"])
        .output()
        .unwrap();
    let (code, stderr) = exit_and_stderr(&out);
    assert_eq!(code, 2, "{stderr}");
    assert!(stderr.contains("arena.map: key `map`"), "{stderr}");
}

#[test]
fn sweep_takes_variants_and_names_a_bad_one() {
    let dir =
        std::env::temp_dir().join(format!("vortex-apf-remedies-sweep-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let out = cli()
        .args([
            "sweep",
            "--scenes",
            "2",
            "--obstacles",
            "3",
            "--shapes",
            "discs",
        ])
        .args([
            "--modes",
            "ge-cui,navigation,conventional+guided",
            "--out-dir",
        ])
        .arg(&dir)
        .output()
        .unwrap();
    common::assert_succeeded(&out);
    let summary = std::fs::read_to_string(dir.join("summary.md")).unwrap();
    for label in ["| ge-cui |", "| navigation |", "| conventional+guided |"] {
        assert!(summary.contains(label), "{label}: {summary}");
    }
    std::fs::remove_dir_all(&dir).unwrap();
    let never = dir.join("never-written").display().to_string();
    refused_flag(
        &["sweep", "--modes", "conventional-cw", "--out-dir", &never],
        "takes no direction",
    );
    assert!(!Path::new(&never).exists());
}

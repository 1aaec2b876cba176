//! `plan` on a swarm scene, and the commands that refuse one.

mod common;

use assert_cmd::Command;

fn cli() -> Command {
    Command::cargo_bin("vortex-apf").expect("the binary is built")
}

const SWARM: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/assets/swarms/swarm-100k.toml");

#[test]
fn plan_steps_a_swarm_and_reports_it() {
    let out = cli()
        .args(["--backend", "cpu", "--scene", SWARM])
        .args([
            "--set",
            "swarm.count=400",
            "--set",
            "planner.max_iterations=150",
        ])
        // A box small enough that the robots meet.
        .args(["--set", "swarm.start=[950.0,950.0,1050.0,1050.0]"])
        .args(["plan", "--json"])
        .output()
        .unwrap();
    common::assert_succeeded(&out);
    let run: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(run["robots"], 400);
    assert_eq!(run["steps"], 150);
    assert_eq!(run["checked_every"], 100);
    assert!(run["arrived"].as_u64().unwrap() <= 400);
    assert!((run["seconds"].as_f64().unwrap() - 150.0 * 0.5 / 10.0).abs() < 1e-9);
    assert!(run["least_separation"].as_f64().unwrap().is_finite());
    assert!(run["evaluated_on"].as_str().unwrap().contains("CPU"));
}

#[test]
fn commands_that_do_not_step_a_swarm_refuse_it_in_one_line() {
    for args in [
        vec!["render", "--out", "/tmp/vortex-apf-swarm.png"],
        vec!["basins", "--out", "/tmp/vortex-apf-swarm-basins.png"],
        vec!["figures", "--out-dir", "/tmp/vortex-apf-swarm-figures"],
    ] {
        let out = cli().args(["--scene", SWARM]).args(&args).output().unwrap();
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {stderr}");
        assert_eq!(stderr.lines().count(), 1, "{stderr}");
        assert!(stderr.contains("does not take a swarm"), "{stderr}");
    }
}

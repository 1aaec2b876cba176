//! The `harmonic` mode from the command line: `plan` reaches the goal on the TurtleBot3 world,
//! and the solve's keys are checked like every key (one line naming it, exit 2, no output).

mod common;

use assert_cmd::Command;

fn cli() -> Command {
    Command::cargo_bin("vortex-apf").unwrap()
}

#[test]
fn plan_in_harmonic_mode_reaches_the_goal_on_the_turtlebot3_world() {
    let out = cli()
        .args([
            "--scene",
            "tb3-world",
            "plan",
            "--mode",
            "harmonic",
            "--json",
        ])
        .output()
        .unwrap();
    let json = common::success_json(&out);
    assert_eq!(json["outcome"], "reached", "{json}");
    assert_eq!(json["mode"], "harmonic");
}

#[test]
fn bad_harmonic_keys_are_one_line_and_exit_2() {
    for (set, key) in [
        ("field.harmonic_tolerance=0", "field.harmonic_tolerance"),
        ("field.harmonic_tolerance=-1e-3", "field.harmonic_tolerance"),
        ("field.harmonic_max_sweeps=0", "field.harmonic_max_sweeps"),
        ("field.harmonic_cells=1", "field.harmonic_cells"),
        ("field.harmonic_cells=100000", "field.harmonic_cells"),
    ] {
        let out = cli()
            .args(["--set", set, "plan", "--mode", "harmonic"])
            .output()
            .unwrap();
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{set}: {stderr}");
        assert!(out.stdout.is_empty(), "{set}: no partial output");
        assert_eq!(stderr.trim().lines().count(), 1, "{set}: {stderr}");
        assert!(stderr.contains(key), "{set}: {stderr}");
    }
}

#[test]
fn an_exhausted_sweep_budget_warns_once_and_still_plans() {
    let out = cli()
        .args([
            "--set",
            "field.harmonic_max_sweeps=2",
            "plan",
            "--mode",
            "harmonic",
            "--json",
        ])
        .output()
        .unwrap();
    common::assert_succeeded(&out);
    let stderr = String::from_utf8_lossy(&out.stderr);
    let warnings: Vec<&str> = stderr
        .lines()
        .filter(|l| l.contains("harmonic solve"))
        .collect();
    assert_eq!(warnings.len(), 1, "{stderr}");
    assert!(
        warnings[0].contains("field.harmonic_max_sweeps = 2"),
        "{stderr}"
    );
    let json: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert!(json["outcome"].is_string());
}

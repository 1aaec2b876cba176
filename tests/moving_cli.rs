//! Scenes in time on the command line: `--time`, the timed JSON of `plan`, a field drawn at an
//! instant, still scenes unchanged, and motion's bad input refused.

mod common;

use std::path::{Path, PathBuf};

use assert_cmd::Command;

fn cli() -> Command {
    Command::cargo_bin("vortex-apf").expect("the binary is built")
}

fn run(args: &[&str]) -> std::process::Output {
    cli().args(args).output().unwrap()
}

fn json(args: &[&str]) -> serde_json::Value {
    common::success_json(&run(args))
}

fn temp_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("vortex-apf-moving-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

#[test]
fn a_moving_plan_reports_its_clock_and_closest_approach() {
    let v = json(&["--scene", "head-on", "plan", "--json"]);
    assert_eq!(v["outcome"], "reached");
    let arrival = v["arrival_time"].as_f64().expect("arrival_time");
    let iterations = v["iterations"].as_f64().unwrap();
    assert!((arrival - iterations * v["step_time"].as_f64().unwrap()).abs() < 1e-9);
    assert!(v["clearance"].as_f64().unwrap() > 0.0);
    assert!(v["min_clearance_time"].as_f64().unwrap() < arrival);
    let times = v["times"].as_array().unwrap();
    assert_eq!(times.len(), v["path"].as_array().unwrap().len());
    assert_eq!(v["min_clearance"].as_array().unwrap().len(), 1);

    // Plain repulsion is pushed back along the line by the disc that keeps coming.
    let c = json(&[
        "--scene",
        "head-on",
        "plan",
        "--mode",
        "conventional",
        "--json",
    ]);
    assert_eq!(c["outcome"], "trapped");
    assert!(c["arrival_time"].is_null());
}

#[test]
fn time_moves_the_start_of_a_plan() {
    let at = |t: &str| json(&["--scene", "crossing", "--time", t, "plan", "--json"]);
    let late = at("20");
    assert_eq!(late["times"][0], 20.0);
    // By 20 s the disc has long crossed: the robot goes straight, 300 steps of 1.
    assert_eq!(late["outcome"], "reached");
    assert_eq!(late["iterations"], 299);
}

#[test]
fn render_at_a_time_draws_the_bodies_where_they_are_then() {
    let dir = temp_dir("render");
    let layers = [
        "--layers",
        "heatmap,obstacles,endpoints,axes,title,colorbar",
    ];
    let common = ["--size", "200x160", "--grid", "64x64"];
    let moving = dir.join("moving.png");
    let mut args = vec!["--scene", "crossing", "--time", "2.5", "render", "--out"];
    args.push(moving.to_str().unwrap());
    args.extend(layers.iter().chain(&common));
    common::assert_succeeded(&run(&args));
    // The same instant as a still scene: the disc set where it is at 2.5 s (200, 100).
    let still = dir.join("still.png");
    let mut args = vec![
        "--scene",
        "crossing",
        "--set",
        "obstacles.0.velocity=[0.0, 0.0]",
        "--set",
        "obstacles.0.center=[200.0, 100.0]",
        "render",
        "--out",
    ];
    args.push(still.to_str().unwrap());
    args.extend(layers.iter().chain(&common));
    common::assert_succeeded(&run(&args));
    let start = dir.join("start.png");
    let mut args = vec!["--scene", "crossing", "render", "--out"];
    args.push(start.to_str().unwrap());
    args.extend(layers.iter().chain(&common));
    common::assert_succeeded(&run(&args));
    let bytes = |p: &Path| std::fs::read(p).unwrap();
    assert_eq!(
        bytes(&moving),
        bytes(&still),
        "the field at 2.5 s is the still scene's"
    );
    assert_ne!(bytes(&moving), bytes(&start), "and not the field at 0 s");
}

#[test]
fn zero_velocities_change_no_output() {
    let dir = temp_dir("zero");
    let still = ["plan", "--json"];
    let zero = [
        "--set",
        "obstacles.0.velocity=[0.0, 0.0]",
        "--set",
        "obstacles.1.velocity=[0.0, 0.0]",
        "--set",
        "obstacles.2.velocity=[0.0, 0.0]",
        "--set",
        "goal_velocity=[0.0, 0.0]",
    ];
    let plain = run(&still);
    let with_zero = run(&[&zero[..], &still[..]].concat());
    common::assert_succeeded(&with_zero);
    assert_eq!(plain.stdout, with_zero.stdout);
    let png = |name: &str, extra: &[&str]| {
        let out = dir.join(name);
        let mut args = extra.to_vec();
        args.extend(["render", "--size", "160x120", "--grid", "48x48", "--out"]);
        args.push(out.to_str().unwrap());
        common::assert_succeeded(&run(&args));
        std::fs::read(out).unwrap()
    };
    assert_eq!(png("plain.png", &[]), png("zero.png", &zero));
}

#[test]
fn bad_motion_is_refused_in_one_line_and_writes_nothing() {
    let dir = temp_dir("bad");
    let out = dir.join("never.png");
    let cases: [(&[&str], &str); 6] = [
        (&["--time", "-1"], "--time"),
        (&["--time", "nan"], "--time"),
        (&["--time", "inf"], "--time"),
        (
            &[
                "--scene",
                "chase",
                "--set",
                "obstacles.0.path=[[1.0, 1.0, 1.0], [0.5, 2.0, 2.0]]",
            ],
            "times must strictly increase",
        ),
        (&["--set", "planner.speed=0.0"], "planner.speed"),
        (
            &["--scene", "tb3-world", "--set", "map.velocity=[1.0, 0.0]"],
            "velocity",
        ),
    ];
    for (args, expected) in cases {
        let scene: &[&str] = if args.contains(&"--scene") {
            &[]
        } else {
            &["--scene", "crossing"]
        };
        let mut all = scene.to_vec();
        all.extend_from_slice(args);
        all.extend(["render", "--size", "64x64", "--out", out.to_str().unwrap()]);
        let (code, stderr) = common::exit_and_stderr(&run(&all));
        assert_eq!(code, 2, "{all:?}: {stderr}");
        assert!(stderr.contains(expected), "{all:?}: {stderr}");
        assert_eq!(stderr.trim().lines().count(), 1, "{all:?}: {stderr}");
        assert!(!out.exists(), "{all:?} wrote {}", out.display());
    }
}

#[test]
fn a_moving_scenes_basin_map_starts_every_robot_at_its_time() {
    let out = temp_dir("basins").join("basins.png");
    let v = json(&[
        "--scene",
        "crossing",
        "--time",
        "20",
        "basins",
        "--size",
        "16x16",
        "--modes",
        "vortex",
        "--json",
        "--out",
        out.to_str().unwrap(),
    ]);
    let text = v.to_string();
    assert!(text.contains("reached"), "{text}");
}

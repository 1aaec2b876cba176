//! The command line as users meet it: outputs, JSON keys, exit codes and error messages.

mod common;

use std::path::Path;

use assert_cmd::Command;

fn cli() -> Command {
    Command::cargo_bin("vortex-apf").expect("the binary is built")
}

fn plan_json(args: &[&str]) -> serde_json::Value {
    let out = cli().arg("plan").args(args).arg("--json").output().unwrap();
    common::assert_succeeded(&out);
    serde_json::from_slice(&out.stdout).expect("plan --json prints one JSON object")
}

#[test]
fn plan_prints_the_three_paper_outcomes() {
    let conventional = plan_json(&["--mode", "conventional"]);
    assert_eq!(conventional["outcome"], "trapped");
    assert_eq!(conventional["trap"]["kind"], "saddle");
    for direction in ["cw", "ccw"] {
        let v = plan_json(&["--mode", "vortex", "--direction", direction]);
        assert_eq!(v["outcome"], "reached", "vortex {direction}");
        assert_eq!(v["direction"], direction);
        assert_eq!(v["mode"], "vortex");
    }
}

#[test]
fn plan_json_has_the_documented_keys() {
    let v = plan_json(&["--mode", "conventional"]);
    for key in [
        "outcome",
        "iterations",
        "path_length",
        "distance_to_goal",
        "min_clearance",
        "trap",
        "path",
        "mode",
        "direction",
    ] {
        assert!(v.get(key).is_some(), "missing key {key}");
    }
    assert_eq!(v["min_clearance"].as_array().unwrap().len(), 3);
    let first = &v["path"][0];
    assert_eq!(first[0].as_f64(), Some(50.0));
    assert_eq!(first[1].as_f64(), Some(350.0));
    assert_eq!(v["trap"]["position"].as_array().unwrap().len(), 2);
}

#[test]
fn set_overrides_scene_keys() {
    let v = plan_json(&["--set", "field.mode=conventional", "--set", "gains.rho0=40"]);
    assert_eq!(v["mode"], "conventional");
    let readable = cli()
        .args(["plan", "--set", "field.direction=ccw"])
        .output()
        .unwrap();
    assert!(String::from_utf8_lossy(&readable.stdout).contains("direction ccw"));
}

#[test]
fn scenes_show_reads_back_unchanged() {
    let list = cli().arg("scenes").output().unwrap();
    let list = String::from_utf8(list.stdout).unwrap();
    let dir = tempdir();
    for line in list.lines() {
        let name = line.split_whitespace().next().unwrap();
        let shown = cli().args(["scenes", "--show", name]).output().unwrap();
        assert!(shown.status.success());
        let file = dir.join(format!("{name}.toml"));
        std::fs::write(&file, &shown.stdout).unwrap();
        let from_file = plan_json(&["--scene", file.to_str().unwrap()]);
        let builtin = plan_json(&["--scene", name]);
        assert_eq!(from_file, builtin, "scene {name} read back differently");
    }
    assert!(list.lines().count() >= 4);
}

#[test]
fn bad_scenes_fail_with_one_clear_line_and_exit_2() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/bad_scenes");
    assert!(common::check_refusal_corpus(&dir) >= 20);
}

#[test]
fn missing_file_and_unknown_names_exit_2() {
    for args in [
        vec!["--scene", "no/such/scene.toml", "plan"],
        vec!["--scene", "no-such-builtin", "plan"],
        vec!["scenes", "--show", "no-such-builtin"],
        vec!["plan", "--mode", "swirl"],
        vec!["plan", "--set", "gains.k_a"],
        vec!["plan", "--set", "gains.k_a=-3"],
    ] {
        let out = cli().args(&args).output().unwrap();
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {stderr}");
        assert!(stderr.starts_with("error"), "{args:?}: {stderr}");
    }
}

fn tempdir() -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("vortex-apf-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

#[test]
fn sweep_writes_its_results_and_refuses_bad_arguments() {
    let dir = tempdir().join("sweep");
    let out = cli()
        .args([
            "sweep",
            "--scenes",
            "3",
            "--obstacles",
            "5",
            "--seed",
            "9",
            "--out-dir",
            dir.to_str().unwrap(),
        ])
        .output()
        .unwrap();
    common::assert_succeeded(&out);
    let csv = std::fs::read_to_string(dir.join("runs.csv")).unwrap();
    assert_eq!(csv.lines().count(), 1 + 3 * 5);
    assert!(std::fs::read_to_string(dir.join("summary.md"))
        .unwrap()
        .contains("## 5 obstacles"));

    let file = dir.join("runs.csv");
    for args in [
        vec![
            "sweep",
            "--scenes",
            "0",
            "--out-dir",
            "/tmp/vortex-apf-never",
        ],
        vec![
            "sweep",
            "--scenes",
            "-4",
            "--out-dir",
            "/tmp/vortex-apf-never",
        ],
        vec![
            "sweep",
            "--obstacles",
            "5,-1",
            "--out-dir",
            "/tmp/vortex-apf-never",
        ],
        vec![
            "sweep",
            "--shapes",
            "stars",
            "--out-dir",
            "/tmp/vortex-apf-never",
        ],
        vec!["sweep", "--out-dir", file.to_str().unwrap()],
    ] {
        let out = cli().args(&args).output().unwrap();
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {stderr}");
        assert!(!stderr.contains("panicked"), "{args:?}: {stderr}");
    }
    assert!(!std::path::Path::new("/tmp/vortex-apf-never").exists());
}

#[test]
fn plan_lists_the_closest_approaches_and_counts_the_obstacles() {
    let text = cli().arg("plan").output().unwrap();
    let text = String::from_utf8(text.stdout).unwrap();
    let line = text
        .lines()
        .find(|l| l.starts_with("closest approaches"))
        .unwrap_or_else(|| panic!("no closest approaches in:\n{text}"));
    assert!(
        line.starts_with("closest approaches (all 3 obstacles): #"),
        "{line}"
    );
    assert_eq!(line.matches('#').count(), 3, "{line}");

    // Many obstacles: five listed, nearest first, with the count; JSON keeps every one.
    let mut spec = vortex_apf::random_scene::RandomSceneSpec::new(
        20_000,
        vec![vortex_apf::random_scene::ShapeKind::Points],
        false,
    );
    spec.world = 1300.0;
    let mut scene = spec.generate(&mut vortex_apf::rng::Rng::new(4));
    scene.gains.rho0 = 5.0;
    for o in &mut scene.obstacles {
        o.rho0 = 5.0;
    }
    let file = tempdir().join("points-20000.toml");
    std::fs::write(&file, scene.to_toml_string()).unwrap();
    let file = file.to_str().unwrap();
    let out = cli().args(["--scene", file, "plan"]).output().unwrap();
    common::assert_succeeded(&out);
    let text = String::from_utf8(out.stdout).unwrap();
    let line = text
        .lines()
        .find(|l| l.starts_with("closest approaches"))
        .unwrap_or_else(|| panic!("no closest approaches in:\n{text}"));
    let (head, list) = line.split_once(": ").unwrap();
    assert_eq!(
        head,
        "closest approaches (the 5 nearest of 20000 obstacles)"
    );
    let listed: Vec<(usize, f64)> = list
        .split(", ")
        .map(|item| {
            let (index, clearance) = item.strip_prefix('#').unwrap().split_once(' ').unwrap();
            (index.parse().unwrap(), clearance.parse().unwrap())
        })
        .collect();
    assert_eq!(listed.len(), 5, "{line}");
    assert!(listed.windows(2).all(|w| w[0].1 <= w[1].1), "{line}");
    assert!(text.len() < 1000, "the summary stays short:\n{text}");

    let v = plan_json(&["--scene", file]);
    let all: Vec<f64> = v["min_clearance"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| c.as_f64().unwrap())
        .collect();
    assert_eq!(all.len(), 20_000);
    let least = all.iter().copied().fold(f64::INFINITY, f64::min);
    assert_eq!(listed[0].0, all.iter().position(|&c| c == least).unwrap());
    for (i, c) in listed {
        assert!(
            (all[i] - c).abs() <= 0.005 + 1e-9,
            "#{i}: {c} vs {}",
            all[i]
        );
    }
}

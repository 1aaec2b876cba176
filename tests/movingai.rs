//! The Moving AI benchmark study on the real arena map (`tests/data/maps/movingai_arena/`; and
//! on den312d beside it for the harmonic field): our grid A* reproduces the file's optimal
//! lengths, the `movingai` command reports what it says it does, and bad input is one line and
//! exit status 2 with nothing written.

mod common;

use std::path::{Path, PathBuf};

use assert_cmd::Command;
use vortex_apf::benchmark::grid_cell;
use vortex_apf::map::astar::shortest_path;
use vortex_apf::map::movingai::{parse_map, parse_scen};

/// The study's default variants (`Variant::STUDY`): the paper's modes; the remedies and
/// `harmonic` run when `--modes` names them.
const VARIANTS: [&str; 5] = [
    "conventional",
    "vortex-cw",
    "vortex-ccw",
    "vortex-auto",
    "hybrid-auto",
];
const OUTCOMES: [&str; 5] = [
    "reached",
    "trapped",
    "collided",
    "iteration_limit",
    "unreachable",
];

/// `NAME.map` and its `NAME.map.scen` in `tests/data/maps/FOLDER`.
fn data_map(folder: &str, name: &str) -> (PathBuf, PathBuf) {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data/maps")
        .join(folder);
    (
        dir.join(format!("{name}.map")),
        dir.join(format!("{name}.map.scen")),
    )
}

fn arena() -> (PathBuf, PathBuf) {
    data_map("movingai_arena", "arena")
}

fn cli() -> Command {
    Command::cargo_bin("vortex-apf").unwrap()
}

fn scratch(name: &str) -> PathBuf {
    let dir =
        std::env::temp_dir().join(format!("vortex-apf-movingai-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn movingai(map: &Path, scen: &Path, extra: &[&str]) -> std::process::Output {
    cli()
        .arg("movingai")
        .arg(map)
        .arg(scen)
        .args(extra)
        .output()
        .unwrap()
}

fn json_of(output: &std::process::Output) -> serde_json::Value {
    common::assert_succeeded(output);
    serde_json::from_slice(&output.stdout).expect("--json prints one JSON object")
}

#[test]
fn our_astar_reproduces_every_optimal_length_of_the_arena() {
    let (map_path, scen_path) = arena();
    let map = parse_map(&std::fs::read_to_string(&map_path).unwrap(), "arena.map").unwrap();
    let scen = std::fs::read_to_string(&scen_path).unwrap();
    let scenarios = parse_scen(&scen, "arena.map.scen", &map).unwrap();
    assert_eq!(scenarios.len(), 160);
    for (k, s) in scenarios.iter().enumerate() {
        let path = shortest_path(&map, grid_cell(&map, s.start), grid_cell(&map, s.goal))
            .unwrap_or_else(|| panic!("scenario {k}: A* found no path"));
        let error = (path.length() - s.optimal_length).abs();
        // The file writes its lengths to 4 decimals.
        assert!(
            error <= 1e-3 * s.optimal_length && error < 1e-4,
            "scenario {k}: A* {} vs optimal {}",
            path.length(),
            s.optimal_length
        );
        // The path is a chain of legal moves between free cells.
        for pair in path.cells.windows(2) {
            let (a, b) = (pair[0], pair[1]);
            assert!(a.0.abs_diff(b.0) <= 1 && a.1.abs_diff(b.1) <= 1 && a != b);
        }
    }

    let all = json_of(&movingai(&map_path, &scen_path, &["--json"]));
    assert_eq!(all["scenarios"], 160);
    assert_eq!(all["astar_matched"], 160);
}

#[test]
fn json_has_every_variant_and_shares_that_sum_to_one() {
    let (map, scen) = arena();
    let out = movingai(&map, &scen, &["--limit", "20", "--json"]);
    let json = json_of(&out);
    // serde_json's Value sorts keys: read the printed order off the text.
    let text = String::from_utf8_lossy(&out.stdout);
    let at: Vec<usize> = VARIANTS
        .iter()
        .map(|v| text.find(&format!("\"{v}\": {{")).unwrap())
        .collect();
    assert!(at.windows(2).all(|w| w[0] < w[1]), "the study's order");
    assert!(json["map"].as_str().unwrap().ends_with("arena.map"));
    assert_eq!(json["scenarios"], 20);
    assert_eq!(json["astar_matched"], 20);
    let modes = json["modes"].as_object().unwrap();
    assert_eq!(modes.len(), VARIANTS.len());
    let mut reached = Vec::new();
    for (name, mode) in modes {
        let outcomes = mode["outcomes"].as_object().unwrap();
        assert_eq!(outcomes.len(), OUTCOMES.len(), "{name}");
        let total: f64 = OUTCOMES
            .iter()
            .map(|o| outcomes[*o].as_f64().unwrap())
            .sum();
        assert!((total - 1.0).abs() < 1e-9, "{name}: shares sum to {total}");
        assert_eq!(mode["reached"], outcomes["reached"], "{name}");
        let ratio = &mode["median_length_ratio"];
        assert!(ratio.is_null() || ratio.as_f64().unwrap() > 0.9, "{name}");
        let buckets = mode["buckets"].as_object().unwrap();
        let per_bucket: u64 = buckets
            .values()
            .map(|b| b["scenarios"].as_u64().unwrap())
            .sum();
        assert_eq!(per_bucket, 20, "{name}: buckets cover every scenario");
        reached.push(mode["reached"].as_f64().unwrap());
    }
    assert!(
        reached.iter().any(|&r| r != reached[0]),
        "the variants must actually differ: {reached:?}"
    );

    // `--modes` changes which variants run, not what they do.
    let mut five = json_of(&movingai(&map, &scen, &["--limit", "5", "--json"]));
    let mut some = json_of(&movingai(
        &map,
        &scen,
        &[
            "--limit",
            "5",
            "--modes",
            "vortex-auto,conventional",
            "--json",
        ],
    ));
    let mut names: Vec<String> = some["modes"].as_object().unwrap().keys().cloned().collect();
    names.sort();
    assert_eq!(names, ["conventional", "vortex-auto"]);
    for name in &names {
        // Times are the machine's, not the variant's: each is there, and left out of the match.
        for json in [&mut some, &mut five] {
            let mode = json["modes"][name.as_str()].as_object_mut().unwrap();
            let ms = mode.remove("mean_plan_ms").unwrap();
            assert!(ms.as_f64().unwrap() >= 0.0, "{name}");
        }
        assert_eq!(
            some["modes"][name.as_str()],
            five["modes"][name.as_str()],
            "{name}"
        );
    }
}

#[test]
fn out_dir_gets_runs_summary_and_chart_and_thread_count_does_not_matter() {
    let (map, scen) = arena();
    let mut csvs = Vec::new();
    for threads in ["1", "2"] {
        let dir = scratch(&format!("out-{threads}"));
        let out = cli()
            .env("RAYON_NUM_THREADS", threads)
            .arg("movingai")
            .arg(&map)
            .arg(&scen)
            .args(["--limit", "20", "--out-dir"])
            .arg(&dir)
            .output()
            .unwrap();
        common::assert_succeeded(&out);
        let csv = std::fs::read_to_string(dir.join("runs.csv")).unwrap();
        assert_eq!(csv.lines().count(), 1 + 20 * VARIANTS.len());
        let header: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
        let ratio_at = header.iter().position(|h| *h == "length_ratio").unwrap();
        for line in csv.lines().skip(1) {
            let ratio = line.split(',').nth(ratio_at).unwrap();
            // An APF path may cut the octile optimum's corners, by at most √2/(2·cos 22.5°) ≈ 1.082.
            assert!(
                ratio.is_empty() || ratio.parse::<f64>().unwrap() > 0.92,
                "{line}"
            );
        }
        let summary = std::fs::read_to_string(dir.join("summary.md")).unwrap();
        for v in VARIANTS {
            assert!(summary.contains(&format!("| {v} |")), "{summary}");
        }
        let png = std::fs::read(dir.join("success.png")).expect("success.png is written");
        assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n");
        let leftovers: Vec<_> = std::fs::read_dir(&dir)
            .unwrap()
            .map(|e| e.unwrap().file_name())
            .filter(|n| n.to_string_lossy().starts_with('.'))
            .collect();
        assert!(leftovers.is_empty(), "temporary files left: {leftovers:?}");
        csvs.push(csv);
        std::fs::remove_dir_all(&dir).unwrap();
    }
    assert_eq!(csvs[0], csvs[1]);
}

#[test]
fn bad_input_is_one_line_and_exit_2_with_nothing_written() {
    let (map, scen) = arena();
    let dir = scratch("bad");
    let write = |name: &str, text: &str| {
        let path = dir.join(name);
        std::fs::write(&path, text).unwrap();
        path
    };
    let bad_map = write("bad.map", "type octile\nheight 3\nwidth 3\nmap\n...\n...\n");
    let scen_text = std::fs::read_to_string(&scen).unwrap();
    let other_size = write("other.scen", &scen_text.replace("\t49\t49\t", "\t50\t49\t"));
    let bad_scen = write("bad.scen", "version 1\n0\tarena.map\t49\t49\t1\n");
    let empty_scen = write("empty.scen", "version 1\n");
    let missing = dir.join("missing.map");
    let cases: Vec<(PathBuf, PathBuf, Vec<&str>, &str)> = vec![
        (missing.clone(), scen.clone(), vec![], "missing.map"),
        (
            map.clone(),
            dir.join("missing.scen"),
            vec![],
            "missing.scen",
        ),
        (bad_map.clone(), scen.clone(), vec![], "bad.map"),
        (map.clone(), bad_scen.clone(), vec![], "bad.scen"),
        (map.clone(), other_size.clone(), vec![], "50x49 map"),
        (map.clone(), empty_scen.clone(), vec![], "empty.scen"),
        (
            scen.clone(),
            scen.clone(),
            vec![],
            "expected a Moving AI `.map`",
        ),
        (map.clone(), scen.clone(), vec!["--limit", "0"], "--limit"),
    ];
    for (map, scen, extra, expected) in cases {
        let out_dir = dir.join("out");
        let out = cli()
            .arg("movingai")
            .arg(&map)
            .arg(&scen)
            .args(&extra)
            .arg("--out-dir")
            .arg(&out_dir)
            .output()
            .unwrap();
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{expected}: {stderr}");
        assert_eq!(stderr.trim().lines().count(), 1, "{expected}: {stderr}");
        assert!(stderr.contains(expected), "{expected}: {stderr}");
        assert!(out.stdout.is_empty(), "{expected}");
        assert!(!out_dir.exists(), "{expected}: nothing may be written");
    }
    let unknown = movingai(&map, &scen, &["--modes", "vortex"]);
    assert_eq!(unknown.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&unknown.stderr);
    assert!(
        stderr.contains("variant `vortex`: mode vortex needs a direction"),
        "{stderr}"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

/// The global `--set robot.*` overrides reach the scene every scenario is planned on: a
/// unicycle's runs are not the point robot's, and a bad robot key is refused before any work.
#[test]
fn a_robot_set_on_the_command_line_plans_every_scenario() {
    let (map, scen) = arena();
    let dir = scratch("robot");
    let runs = |sets: &[&str], name: &str| {
        let out_dir = dir.join(name);
        let out = cli()
            .args(sets)
            .arg("movingai")
            .arg(&map)
            .arg(&scen)
            .args(["--limit", "20", "--out-dir"])
            .arg(&out_dir)
            .output()
            .unwrap();
        common::assert_succeeded(&out);
        std::fs::read_to_string(out_dir.join("runs.csv")).unwrap()
    };
    let unicycle = [
        "--set",
        "robot.model=unicycle",
        "--set",
        "robot.radius=0.4",
        "--set",
        "robot.w_max=2.84",
    ];
    let point = runs(&[], "point");
    let driven = runs(&unicycle, "unicycle");
    assert_eq!(point.lines().count(), driven.lines().count());
    // Field 12 is the iteration count: a turn-rate-limited robot takes other steps.
    let iterations = |csv: &str| -> Vec<String> {
        csv.lines()
            .skip(1)
            .map(|l| l.split(',').nth(12).unwrap().to_string())
            .collect()
    };
    assert_ne!(iterations(&point), iterations(&driven));

    for (set, expected) in [
        ("robot.bogus=1", "robot.bogus"),
        ("robot.radius=-1", "robot.radius"),
    ] {
        let out_dir = dir.join("bad");
        let out = cli()
            .args(["--set", set, "movingai"])
            .arg(&map)
            .arg(&scen)
            .arg("--out-dir")
            .arg(&out_dir)
            .output()
            .unwrap();
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{set}: {stderr}");
        assert_eq!(stderr.trim().lines().count(), 1, "{set}: {stderr}");
        assert!(stderr.contains(expected), "{set}: {stderr}");
        assert!(!out_dir.exists(), "{set}: nothing may be written");
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

/// The harmonic field has no minimum but the goal: every one of the arena's 160 scenarios is
/// reached, by a path close to the octile optimum.
#[test]
fn harmonic_reaches_every_arena_scenario() {
    let (map, scen) = arena();
    let json = json_of(&movingai(&map, &scen, &["--modes", "harmonic", "--json"]));
    let harmonic = &json["modes"]["harmonic"];
    assert_eq!(json["scenarios"], 160);
    assert_eq!(harmonic["reached"], 1.0, "{harmonic}");
    assert_eq!(harmonic["outcomes"]["unreachable"], 0.0);
    let ratio = harmonic["median_length_ratio"].as_f64().unwrap();
    assert!(ratio > 0.92 && ratio < 1.2, "median length ratio {ratio}");
}

/// On den312d, a dungeon of one- and two-cell passages, a step of a whole cell taken along the
/// force where it starts cut a wall's corner in 3 of the 320 scenarios. In sub-steps of a
/// fraction of a cell (`planner::sub_steps`) every scenario is reached, at the same one-cell step
/// length and iteration budget.
#[test]
fn harmonic_reaches_every_den312d_scenario() {
    let (map, scen) = data_map("movingai_den312d", "den312d");
    let json = json_of(&movingai(&map, &scen, &["--modes", "harmonic", "--json"]));
    let harmonic = &json["modes"]["harmonic"];
    assert_eq!(json["scenarios"], 320);
    assert_eq!(harmonic["outcomes"]["collided"], 0.0, "{harmonic}");
    assert_eq!(harmonic["reached"], 1.0, "{harmonic}");
}

/// A one-cell door of 16room_000 (`door.map`: its columns 488–511, rows 212–237, with the file's
/// scenario 11 moved onto the excerpt): the harmonic valley through the door is a cell wide, and
/// a step taken in half-cell parts zigzagged across it, advancing too little for the stall
/// window (`trapped`). In quarter-cell parts the robot goes through.
#[test]
fn harmonic_goes_through_a_one_cell_door_of_16room_000() {
    let (map, scen) = data_map("movingai_16room_000", "door");
    let json = json_of(&movingai(&map, &scen, &["--modes", "harmonic", "--json"]));
    let harmonic = &json["modes"]["harmonic"];
    assert_eq!(json["scenarios"], 1);
    assert_eq!(harmonic["reached"], 1.0, "{harmonic}");
}

/// A robot wider than the gap between den312d's first scenario's start and its wall still runs
/// the study: the map scene is loaded on a scenario with room for it, and each scenario whose
/// own start has none collides before its first step (its A* finds no path in the grown map,
/// so it is left out of the success shares).
#[test]
fn a_wide_robot_runs_every_scenario_of_a_map_it_fits_somewhere() {
    let (map, scen) = data_map("movingai_den312d", "den312d");
    let dir = scratch("wide-robot");
    let out = cli()
        .args(["--set", "robot.radius=1.2", "movingai"])
        .arg(&map)
        .arg(&scen)
        .args(["--limit", "40", "--out-dir"])
        .arg(&dir)
        .output()
        .unwrap();
    common::assert_succeeded(&out);
    let csv = std::fs::read_to_string(dir.join("runs.csv")).unwrap();
    let header: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
    let column = |name: &str| header.iter().position(|h| *h == name).unwrap();
    let (outcome, iterations) = (column("outcome"), column("iterations"));
    let stuck_at_start = csv
        .lines()
        .skip(1)
        .map(|l| l.split(',').collect::<Vec<_>>())
        .filter(|f| f[outcome] == "collided" && f[iterations] == "0")
        .count();
    assert!(stuck_at_start > 0, "the first start has no room: {csv}");
    assert_eq!(csv.lines().count(), 1 + 40 * VARIANTS.len());
    std::fs::remove_dir_all(&dir).unwrap();
}

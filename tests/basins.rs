//! Basin maps: which starts reach the goal, and how the others fail.

mod common;

use assert_cmd::Command;
use glam::DVec2;
use vortex_apf::basins::basins_cpu;
use vortex_apf::grid::GridSpec;
use vortex_apf::planner::{plan_from, Outcome};
use vortex_apf::{Direction, FieldMode, Scene};

fn scene(mode: FieldMode, direction: Direction) -> Scene {
    let mut s = Scene::default_scene();
    s.field.mode = mode;
    s.field.direction = direction;
    s
}

#[test]
fn conventional_fails_exactly_on_the_aligned_lines() {
    let s = scene(FieldMode::Conventional, Direction::Cw);
    // An even grid puts cell centres exactly on the diagonal x + y = 400 through obstacle 2.
    let spec = GridSpec::new(s.bounds, 80, 80).unwrap();
    let map = basins_cpu(&s, spec);
    let trapped: Vec<DVec2> = (0..spec.cells())
        .filter(|&k| map.outcomes[k] == Outcome::Trapped)
        .map(|k| spec.position(k as u32 % 80, k as u32 / 80))
        .collect();
    assert!(!trapped.is_empty());
    // Every trapped start lies on a line from the goal through an obstacle, behind the obstacle.
    for p in &trapped {
        let on_shadow_line = s.obstacles.iter().any(|o| {
            let (to_obstacle, to_start) = (o.centroid() - s.goal, *p - s.goal);
            to_obstacle.perp_dot(to_start).abs() < 1e-6 * to_obstacle.length() * to_start.length()
                && to_start.length() > to_obstacle.length()
        });
        assert!(
            on_shadow_line,
            "trapped start {p} is not behind an obstacle as seen from the goal"
        );
    }
    let [reached, ..] = map.shares();
    assert!(reached > 0.95);
}

#[test]
fn pure_vortex_lets_some_robots_orbit_obstacle_2() {
    let s = scene(FieldMode::Vortex, Direction::Cw);
    let spec = GridSpec::new(s.bounds, 64, 64).unwrap();
    let map = basins_cpu(&s, spec);
    let o2 = s.obstacles[1].centroid();
    let orbiting: Vec<usize> = (0..spec.cells())
        .filter(|&k| map.outcomes[k] == Outcome::IterationLimit)
        .collect();
    assert!(
        !orbiting.is_empty(),
        "the orbit band is part of what the map must show"
    );
    for &k in &orbiting {
        assert!(
            map.ends[k].distance(o2) < s.obstacles[1].rho0,
            "an endless run ends circling obstacle 2"
        );
        // The map is the planner's verdict, cell by cell.
        let r = plan_from(&s, spec.position(k as u32 % 64, k as u32 / 64));
        assert_eq!(r.outcome, Outcome::IterationLimit);
    }
    let hybrid = basins_cpu(&scene(FieldMode::Hybrid, Direction::Cw), spec);
    assert_eq!(
        hybrid.shares()[0],
        1.0,
        "repulsion plus vortex reaches the goal from every cell here"
    );
}

#[test]
fn basins_command_prints_shares_and_refuses_bad_input() {
    let dir = std::env::temp_dir().join(format!("vortex-apf-basins-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let png = dir.join("basins.png");
    let out = Command::cargo_bin("vortex-apf")
        .unwrap()
        .args([
            "basins",
            "--size",
            "48x48",
            "--panel",
            "320",
            "--json",
            "--out",
            png.to_str().unwrap(),
        ])
        .output()
        .unwrap();
    common::assert_succeeded(&out);
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    for mode in ["conventional", "vortex", "hybrid"] {
        let shares = v[mode].as_object().unwrap();
        let total: f64 = shares.values().map(|x| x.as_f64().unwrap()).sum();
        assert!((total - 1.0).abs() < 1e-9, "{mode}: {shares:?}");
        assert_eq!(shares.len(), vortex_apf::Outcome::ALL.len());
    }
    let image = image::open(&png).unwrap();
    assert_eq!((image.width(), image.height()), (960, 320));

    for args in [
        vec!["basins", "--modes", "swirl", "--out", png.to_str().unwrap()],
        vec!["basins", "--size", "0x4", "--out", png.to_str().unwrap()],
        vec!["basins", "--out", "/no/such/folder/b.png"],
    ] {
        let out = Command::cargo_bin("vortex-apf")
            .unwrap()
            .args(&args)
            .output()
            .unwrap();
        assert_eq!(
            out.status.code(),
            Some(2),
            "{args:?}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
    }
}

/// `count` point obstacles in a square world of side `world`, ρ0 = 5: the crowded scenes of
/// issue #18 (200,000 in 4000 × 4000 has the density of 50,000 in 2000 × 2000), as a file.
fn write_points_scene(dir: &std::path::Path, count: usize, world: f64) -> std::path::PathBuf {
    use vortex_apf::random_scene::{RandomSceneSpec, ShapeKind};
    let mut spec = RandomSceneSpec::new(count, vec![ShapeKind::Points], false);
    spec.world = world;
    let mut scene = spec.generate(&mut vortex_apf::rng::Rng::new(18));
    scene.gains.rho0 = 5.0;
    for o in &mut scene.obstacles {
        o.rho0 = 5.0;
    }
    let file = dir.join(format!("points-{count}.toml"));
    std::fs::write(&file, scene.to_toml_string()).unwrap();
    file
}

/// Runs the binary to its end, or fails the test once `deadline` has passed: a planner that
/// visited every obstacle at every step would take hours here, the indexed one seconds.
fn run_with_deadline(args: &[&str], deadline: std::time::Duration) -> std::process::Output {
    use std::process::{Command, Stdio};
    let mut child = Command::new(env!("CARGO_BIN_EXE_vortex-apf"))
        .args(args)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let started = std::time::Instant::now();
    while child.try_wait().unwrap().is_none() {
        if started.elapsed() > deadline {
            child.kill().unwrap();
            panic!(
                "`vortex-apf {}` still running after {deadline:?}",
                args.join(" ")
            );
        }
        std::thread::sleep(std::time::Duration::from_millis(100));
    }
    child.wait_with_output().unwrap()
}

#[test]
fn a_cpu_basin_map_of_fifty_thousand_obstacles_finishes() {
    let dir = std::env::temp_dir().join(format!("vortex-apf-many-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let scene = write_points_scene(&dir, 50_000, 2000.0);
    let png = dir.join("basins.png");
    let out = run_with_deadline(
        &[
            "--scene",
            scene.to_str().unwrap(),
            "--backend",
            "cpu",
            "basins",
            "--size",
            "64x64",
            "--modes",
            "vortex",
            "--panel",
            "128",
            "--json",
            "--out",
            png.to_str().unwrap(),
        ],
        std::time::Duration::from_secs(1200),
    );
    common::assert_succeeded(&out);
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let shares = v["vortex"].as_object().unwrap();
    assert_eq!(shares.len(), vortex_apf::Outcome::ALL.len());
    let total: f64 = shares.values().map(|x| x.as_f64().unwrap()).sum();
    assert!((total - 1.0).abs() < 1e-9, "{shares:?}");
    // Among so many obstacles some robots hit one and some get through.
    assert!(shares["collided"].as_f64().unwrap() > 0.0, "{shares:?}");
    assert!(shares["reached"].as_f64().unwrap() > 0.0, "{shares:?}");
    assert!(png.exists());
}

/// Issue #29: on a map, starts on blocked cells are a class of their own, and the outcome shares
/// are of the free starts. Before, the TurtleBot3 world's walls and unknown space counted as
/// about 45% "collided" for every planner.
#[test]
fn a_maps_blocked_starts_are_counted_apart_from_the_outcomes() {
    let s = Scene::builtin("tb3-world").unwrap();
    let bodies = &s.map.as_ref().unwrap().bodies;
    let spec = GridSpec::new(s.bounds, 40, 40).unwrap();
    let map = basins_cpu(&s, spec);
    for k in 0..spec.cells() {
        let p = spec.position(k as u32 % 40, k as u32 / 40);
        assert_eq!(map.blocked[k], bodies.component_at(p).is_some(), "{p}");
        if map.blocked[k] {
            // The planner's verdict is kept; it is only not counted as a planner's failure.
            assert_eq!(map.outcomes[k], Outcome::Collided);
        }
    }
    let blocked = map.blocked.iter().filter(|&&b| b).count();
    assert_eq!(map.blocked_share(), blocked as f64 / spec.cells() as f64);
    assert!(map.blocked_share() > 0.3, "{}", map.blocked_share());
    let shares = map.shares();
    assert!(
        (shares.iter().sum::<f64>() - 1.0).abs() < 1e-12,
        "{shares:?}"
    );
    let collided = shares[2];
    assert!(collided < 0.05, "collided {collided} of the free starts");
    // A scene without a map has no blocked starts, and its shares are of every start.
    let plain = basins_cpu(
        &Scene::default_scene(),
        GridSpec::new(s.bounds, 8, 8).unwrap(),
    );
    assert!(plain.blocked.iter().all(|&b| !b) && plain.blocked_share() == 0.0);
}

#[test]
fn basins_json_gives_the_blocked_share_once_beside_the_modes() {
    let dir = std::env::temp_dir().join(format!("vortex-apf-blocked-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let png = dir.join("basins.png");
    let run = |json: bool| {
        let mut args = vec!["--scene", "tb3-world", "basins", "--size", "32x32"];
        args.extend(["--modes", "conventional,vortex", "--panel", "200"]);
        args.extend(["--out", png.to_str().unwrap()]);
        if json {
            args.push("--json");
        }
        let out = Command::cargo_bin("vortex-apf")
            .unwrap()
            .args(&args)
            .output()
            .unwrap();
        common::assert_succeeded(&out);
        String::from_utf8(out.stdout).unwrap()
    };
    let v: serde_json::Value = serde_json::from_str(&run(true)).unwrap();
    let blocked = v["blocked"].as_f64().unwrap();
    assert!(blocked > 0.3 && blocked < 0.7, "{v}");
    for mode in ["conventional", "vortex"] {
        let shares = v[mode].as_object().unwrap();
        assert_eq!(shares.len(), vortex_apf::Outcome::ALL.len(), "{v}");
        let total: f64 = shares.values().map(|x| x.as_f64().unwrap()).sum();
        assert!((total - 1.0).abs() < 1e-9, "{mode}: {shares:?}");
        assert!(
            shares["collided"].as_f64().unwrap() < 0.1,
            "{mode}: {shares:?}"
        );
    }
    let text = run(false);
    let line = text.lines().find(|l| l.starts_with("blocked")).unwrap();
    assert!(line.contains(&format!("{:.1}%", 100.0 * blocked)), "{text}");
}

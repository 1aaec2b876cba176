//! Maps as scenes: map_server's occupancy rule on a real map, components, the field on a map
//! against the geometric scene it was rasterised from, map scenes in the commands, and one clear
//! line for each kind of broken map.

mod common;

use std::path::{Path, PathBuf};
use std::sync::Arc;

use assert_cmd::Command;
use glam::DVec2;
use vortex_apf::field;
use vortex_apf::geometry::signed_distance;
use vortex_apf::map::ros::MapYaml;
use vortex_apf::map::{MapBodies, Occupancy, OccupancyGrid, UnknownAs};
use vortex_apf::planner::{plan, Outcome};
use vortex_apf::scene::{Folder, Scene, SceneMap};
use vortex_apf::FieldMode;

fn cli() -> Command {
    Command::cargo_bin("vortex-apf").expect("the binary is built")
}

fn shared_map(path: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data/maps")
        .join(path)
}

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("vortex-apf-maps-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

#[test]
fn the_turtlebot_map_follows_map_servers_rule_pixel_by_pixel() {
    let yaml_path = shared_map("turtlebot3_world/map.yaml");
    let yaml = MapYaml::parse(&std::fs::read_to_string(&yaml_path).unwrap(), "map.yaml").unwrap();
    let pgm = std::fs::read(shared_map("turtlebot3_world/map.pgm")).unwrap();
    let grid = yaml.grid(&pgm, "map.pgm").unwrap();
    assert_eq!((grid.width, grid.height, grid.resolution), (384, 384, 0.05));
    assert_eq!(grid.origin, DVec2::new(-10.0, -10.0));
    // The pixels, read here without the image crate: a P5 header of three lines (one a comment).
    let pixels = &pgm[pgm.len() - 384 * 384..];
    for (k, &v) in pixels.iter().enumerate() {
        let p = (255.0 - v as f64) / 255.0;
        let expected = if p > 0.65 {
            Occupancy::Occupied
        } else if p < 0.196 {
            Occupancy::Free
        } else {
            Occupancy::Unknown
        };
        let (row, i) = (k / 384, k % 384);
        assert_eq!(
            grid.at(i as u32, 383 - row as u32),
            expected,
            "pixel {i},{row}"
        );
    }
}

#[test]
fn the_turtlebot_world_has_nine_pillars_inside_its_walls() {
    let scene = Scene::builtin("tb3-world").unwrap();
    let bodies = &scene.map.as_ref().unwrap().bodies;
    let arena = scene.bounds;
    let small: Vec<_> = bodies
        .components
        .iter()
        .filter(|c| arena.contains(c.centroid) && c.cells < 200)
        .collect();
    assert_eq!(small.len(), 9, "pillars: {small:?}");
    // With unknown cells free, the outside of the arena stops being one big obstacle.
    let free = MapBodies::new(bodies.grid.clone(), UnknownAs::Free);
    let blocked = |b: &MapBodies| b.components.iter().map(|c| c.cells).sum::<usize>();
    assert!(blocked(&free) * 10 < blocked(bodies));
}

#[test]
fn the_built_in_map_scene_traps_conventional_apf_and_not_the_vortex() {
    let scene = Scene::builtin("tb3-world").unwrap();
    let with_mode = |mode| {
        let mut s = scene.clone();
        s.field.mode = mode;
        s
    };
    let conventional = plan(&with_mode(FieldMode::Conventional));
    assert_eq!(conventional.outcome, Outcome::Trapped);
    for mode in [FieldMode::Vortex, FieldMode::Hybrid] {
        let r = plan(&with_mode(mode));
        assert_eq!(r.outcome, Outcome::Reached, "{mode}");
        assert!(r.map_clearance.is_some_and(|c| c > 0.0), "{mode}: {r:?}");
    }
}

/// A grid of `r`-sized cells over `bounds`, blocked where a cell's centre lies in one of the
/// scene's bodies.
fn rasterise(scene: &Scene, r: f64) -> OccupancyGrid {
    let size = scene.bounds.size() / r;
    let (width, height) = (size.x.round() as u32, size.y.round() as u32);
    let mut cells = Vec::with_capacity((width * height) as usize);
    for j in 0..height {
        for i in 0..width {
            let q = scene.bounds.min + r * DVec2::new(i as f64 + 0.5, j as f64 + 0.5);
            let inside = scene
                .obstacles
                .iter()
                .any(|o| signed_distance(&o.shape, q) <= 0.0);
            cells.push(if inside {
                Occupancy::Occupied
            } else {
                Occupancy::Free
            });
        }
    }
    OccupancyGrid {
        width,
        height,
        resolution: r,
        origin: scene.bounds.min,
        cells,
    }
}

#[test]
fn a_rasterised_scene_has_nearly_the_scenes_field() {
    let geometric = Scene::from_toml_str(
        r#"
        bounds = [0.0, 0.0, 100.0, 100.0]
        start = [5.0, 5.0]
        goal = [95.0, 90.0]
        [gains]
        k_a = 1.0
        k_r = 2.0e4
        rho0 = 20.0
        [[obstacles]]
        center = [40.0, 45.0]
        radius = 8.0
        [[obstacles]]
        center = [70.0, 30.0]
        radius = 5.0
        [[obstacles]]
        vertices = [[55.0, 60.0], [80.0, 65.0], [62.0, 82.0]]
        "#,
        "geometric",
        &[],
    )
    .unwrap();
    let r = 0.05;
    let mut rasterised = geometric.clone();
    rasterised.obstacles.clear();
    rasterised.map = Some(SceneMap {
        file: "rasterised".into(),
        bodies: Arc::new(MapBodies::new(
            rasterise(&geometric, r),
            UnknownAs::Obstacle,
        )),
    });
    assert_eq!(rasterised.body_count(), 3);
    let (mut worst_u, mut worst_f, mut compared) = (0.0f64, 0.0f64, 0);
    for j in 0..60 {
        for i in 0..60 {
            let q = DVec2::new(1.0 + i as f64 * 98.0 / 59.0, 1.0 + j as f64 * 98.0 / 59.0);
            // Away from the bodies (a raster's edge is off by up to half a cell's diagonal)
            // and from the influence rims, where the field has a kink.
            let clear = geometric.obstacles.iter().all(|o| {
                let d = signed_distance(&o.shape, q);
                d > 4.0 && (d - 20.0).abs() > 1.0
            });
            if !clear {
                continue;
            }
            let (a, b) = (
                field::evaluate(&geometric, q),
                field::evaluate(&rasterised, q),
            );
            worst_u = worst_u.max((a.u_t - b.u_t).abs() / a.u_t.abs().max(1e-9));
            // Relative to the forces' own sizes: F_t itself nearly vanishes where the pull and
            // the push balance, and any difference would look large there.
            let scale = a.f_a.length() + a.f_r.length() + a.f_v.length();
            worst_f = worst_f.max((a.f_t - b.f_t).length() / scale);
            compared += 1;
        }
    }
    assert!(compared > 2000, "{compared}");
    // A raster's edge is off the body's by at most ε = r·√2/2 = 0.035. At ρ ≥ 4 that moves
    // 1/ρ − 1/ρ0 by at most ε/(ρ(1 − ρ/ρ0)) = 1.1%, so U_r (its square) by 2.2% and F_r (it
    // over ρ²) by about 3%; the attraction is the same in both.
    eprintln!("largest relative differences: U_t {worst_u:.4}, F_t {worst_f:.4}");
    assert!(worst_u < 0.025, "U_t differs by {worst_u}");
    assert!(worst_f < 0.035, "F_t differs by {worst_f}");
}

#[test]
fn a_map_file_is_a_scene_with_its_start_and_goal_on_the_command_line() {
    let map = shared_map("movingai_arena/arena.map");
    let map = map.to_str().unwrap();
    let out = cli().args(["--scene", map, "plan"]).output().unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{stderr}");
    assert!(stderr.contains("--set start=[x,y]"), "{stderr}");
    let out = cli()
        .args([
            "--scene",
            map,
            "--set",
            "start=[1.5,37.5]",
            "--set",
            "goal=[45.5,10.5]",
        ])
        .args(["plan", "--json", "--mode", "hybrid"])
        .output()
        .unwrap();
    common::assert_succeeded(&out);
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["scene"], "arena");
    assert!(v["map_clearance"].as_f64().is_some(), "{v}");
}

#[test]
fn every_field_command_takes_a_map_scene() {
    let dir = scratch("commands");
    let depot = shared_map("nav2_depot/depot.yaml");
    let scene = [
        "--scene",
        depot.to_str().unwrap(),
        "--set",
        "start=[2.0,2.0]",
    ];
    let scene = [&scene[..], &["--set", "goal=[25.0,12.0]"]].concat();
    let png = dir.join("depot.png");
    let npz = dir.join("depot.npz");
    let basins = dir.join("basins.png");
    let runs: [Vec<&str>; 4] = [
        vec![
            "render",
            "--size",
            "640x360",
            "--out",
            png.to_str().unwrap(),
        ],
        vec!["export", "--size", "96x48", "--out", npz.to_str().unwrap()],
        vec!["critical", "--size", "96x48", "--json"],
        vec![
            "basins",
            "--size",
            "40x20",
            "--panel",
            "200",
            "--out",
            basins.to_str().unwrap(),
        ],
    ];
    for args in runs {
        let out = cli().args(&scene).args(&args).output().unwrap();
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert!(out.status.success(), "{args:?}: {stderr}");
    }
    // The map layer draws the walls dark; without it the figure has no such pixels.
    let dark = |path: &Path| {
        let image = image::open(path).unwrap().to_rgba8();
        image
            .pixels()
            .filter(|p| p.0[..3].iter().all(|&c| c < 40))
            .count()
    };
    let with_map = dark(&png);
    let plain = dir.join("plain.png");
    let out = cli()
        .args(&scene)
        .args(["render", "--size", "640x360", "--layers", "-map", "--out"])
        .arg(&plain)
        .output()
        .unwrap();
    assert!(out.status.success());
    assert!(
        with_map > 2 * dark(&plain) + 500,
        "{with_map} vs {}",
        dark(&plain)
    );
    std::fs::remove_dir_all(dir).unwrap();
}

#[test]
fn broken_maps_fail_with_one_clear_line_and_exit_2() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/bad_maps");
    let checked = common::check_refusal_corpus(&dir);
    assert!(checked >= 14, "{checked}");
    // The same maps given as --scene by themselves.
    for (file, expected) in [
        ("zero-resolution.yaml", "must be greater than 0"),
        ("short.map", "the header says 4"),
        ("missing-image.yaml", "no-such-image.pgm"),
    ] {
        let path = dir.join(file);
        let out = cli()
            .args(["--scene", path.to_str().unwrap(), "plan"])
            .output()
            .unwrap();
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{file}: {stderr}");
        assert!(
            stderr.contains(file) && stderr.contains(expected),
            "{file}: {stderr}"
        );
        assert_eq!(stderr.trim_end().lines().count(), 1, "{file}: {stderr}");
    }
}

#[test]
fn a_scene_file_reads_its_map_beside_it() {
    let dir = scratch("beside");
    let maps = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/bad_maps");
    for file in ["good.yaml", "good.pgm"] {
        std::fs::copy(maps.join(file), dir.join(file)).unwrap();
    }
    let text =
        "start = [0.5, 0.5]\ngoal = [3.5, 3.5]\n[gains]\nk_a = 1.0\nk_r = 0.01\nrho0 = 0.5\n\
                [map]\nfile = \"good.yaml\"\n";
    let scene = Scene::from_toml_with(text, "beside.toml", &[], &Folder(dir.clone())).unwrap();
    assert_eq!(
        scene.bounds.size(),
        DVec2::splat(4.0),
        "bounds default to the map"
    );
    assert_eq!(scene.body_count(), 1);
    // Without a folder, the same text cannot name a map on disk.
    let e = Scene::from_toml_str(text, "beside.toml", &[])
        .unwrap_err()
        .to_string();
    assert!(e.contains("map.file") && e.contains("no folder"), "{e}");
    // Written back, the scene reads the same.
    let again = Scene::from_toml_with(
        &scene.to_toml_string(),
        "again.toml",
        &[],
        &Folder(dir.clone()),
    );
    assert_eq!(again.unwrap(), scene);
    std::fs::remove_dir_all(dir).unwrap();
}

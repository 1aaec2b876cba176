//! The viewer end to end, in a real window: on the display CI starts (Xvfb), or on one these
//! tests start themselves when none is set. No Xvfb and no display is a failure, not a skip.

mod common;

use std::path::{Path, PathBuf};
use std::process::{Child, Command as Process, Stdio};
use std::sync::{Mutex, OnceLock};

use assert_cmd::Command;
use vortex_apf::planner::{plan, Outcome};
use vortex_apf::render::compare_images;
use vortex_apf::render::png::read_image;
use vortex_apf::Scene;

/// A display for the whole test binary: `$DISPLAY`, or an Xvfb started here. A small shell
/// watchdog stops that Xvfb once this process is gone, since statics are never dropped.
fn display() -> &'static str {
    // The watchdog's handle is kept with the display so the shell stays ours to reap.
    static DISPLAY: OnceLock<(String, Option<Mutex<Child>>)> = OnceLock::new();
    &DISPLAY.get_or_init(|| {
        if let Ok(d) = std::env::var("DISPLAY") {
            return (d, None);
        }
        let number = 90 + std::process::id() % 500;
        let watchdog = format!(
            "Xvfb :{number} -screen 0 1600x1200x24 -nolisten tcp >/dev/null 2>&1 & x=$!; \
             while kill -0 {} 2>/dev/null && kill -0 $x 2>/dev/null; do sleep 1; done; kill $x 2>/dev/null",
            std::process::id()
        );
        assert!(
            Process::new("sh")
                .args(["-c", "command -v Xvfb"])
                .stdout(Stdio::null())
                .status()
                .is_ok_and(|s| s.success()),
            "the viewer tests need Xvfb (apt-get install xvfb) or a DISPLAY"
        );
        let child = Process::new("sh")
            .arg("-c")
            .arg(watchdog)
            .stdin(Stdio::null())
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .spawn()
            .expect("sh starts");
        let socket = format!("/tmp/.X11-unix/X{number}");
        for _ in 0..100 {
            if Path::new(&socket).exists() {
                break;
            }
            std::thread::sleep(std::time::Duration::from_millis(50));
        }
        assert!(Path::new(&socket).exists(), "Xvfb did not start on :{number}");
        (format!(":{number}"), Some(Mutex::new(child)))
    })
    .0
}

fn viewer() -> Command {
    let mut cmd = Command::cargo_bin("vortex-apf").unwrap();
    cmd.env("DISPLAY", display());
    cmd
}

fn workdir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("vortex-apf-viewer-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

#[test]
fn the_window_shows_what_render_draws() {
    let dir = workdir("match");
    let shot = dir.join("window.png");
    let script = dir.join("hide-status.txt");
    std::fs::write(&script, "0 key t\n").unwrap();
    let out = viewer()
        .args(["view", "--size", "800x600", "--frames", "3"])
        .args([
            "--screenshot",
            shot.to_str().unwrap(),
            "--script",
            script.to_str().unwrap(),
        ])
        .output()
        .unwrap();
    common::assert_succeeded(&out);

    // The viewer's grid is half the window's resolution over the scene's bounds.
    let rendered = dir.join("render.png");
    let out = Command::cargo_bin("vortex-apf")
        .unwrap()
        .args([
            "render",
            "--size",
            "800x600",
            "--grid",
            "400x300",
            "--out",
            rendered.to_str().unwrap(),
        ])
        .output()
        .unwrap();
    common::assert_succeeded(&out);

    let comparison =
        compare_images(&read_image(&rendered).unwrap(), &read_image(&shot).unwrap()).unwrap();
    assert!(
        comparison.mean <= 0.003 && comparison.visible_fraction <= 0.001,
        "window and render differ: FLIP mean {}, {} of pixels",
        comparison.mean,
        comparison.visible_fraction
    );
}

#[test]
fn a_scripted_drag_frees_the_conventional_robot() {
    let dir = workdir("drag");
    let script = dir.join("drag.txt");
    let saved = dir.join("edited.toml");
    // Obstacle 2 sits on the start–goal line; drag it off, then save the scene.
    std::fs::write(&script, "0 drag 200 200 235 245\n50 key w\n").unwrap();
    let out = viewer()
        .args([
            "--set",
            "field.mode=conventional",
            "view",
            "--size",
            "640x480",
        ])
        .args([
            "--screenshot",
            dir.join("after.png").to_str().unwrap(),
            "--frames",
            "2",
        ])
        .args([
            "--script",
            script.to_str().unwrap(),
            "--scene-out",
            saved.to_str().unwrap(),
        ])
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    common::assert_succeeded(&out);

    let mut before = Scene::default_scene();
    before.field.mode = vortex_apf::FieldMode::Conventional;
    assert_eq!(plan(&before).outcome, Outcome::Trapped);

    let edited = Scene::load(Some(saved.to_str().unwrap()), &[]).unwrap();
    let moved = edited.obstacles[1].centroid();
    assert!(
        moved.distance(glam::DVec2::new(235.0, 245.0)) < 1.0,
        "obstacle 2 is at {moved}"
    );
    let after = plan(&edited);
    assert_eq!(
        after.outcome,
        Outcome::Reached,
        "the planner frees the robot once obstacle 2 is off the line"
    );
    assert!(
        stdout.contains("conventional: reached"),
        "the viewer's last plan: {stdout}"
    );
}

#[test]
fn in_a_crowd_a_robots_goal_drags_and_the_saved_scene_loads() {
    let dir = workdir("crowd");
    let script = dir.join("drag.txt");
    let saved = dir.join("edited.toml");
    // Robot 2's goal, where robot 6 starts: the pointer takes the goal.
    std::fs::write(&script, "0 drag 200 50 200 80\n50 key w\n").unwrap();
    let out = viewer()
        .args(["--scene", "circle-8", "view", "--size", "640x480"])
        .args([
            "--screenshot",
            dir.join("after.png").to_str().unwrap(),
            "--frames",
            "2",
        ])
        .args([
            "--script",
            script.to_str().unwrap(),
            "--scene-out",
            saved.to_str().unwrap(),
        ])
        .output()
        .unwrap();
    common::assert_succeeded(&out);
    let edited = Scene::load(Some(saved.to_str().unwrap()), &[]).unwrap();
    let robots = &edited.crowd.as_ref().expect("the robots are saved").robots;
    assert!(
        robots[2].goal.distance(glam::DVec2::new(200.0, 80.0)) < 1.0,
        "robot 2's goal is at {}",
        robots[2].goal
    );
    assert_eq!(robots[6].start, glam::DVec2::new(200.0, 50.0));
}

#[test]
fn a_swarm_plays_in_the_window() {
    let dir = workdir("swarm");
    let shot = dir.join("swarm.png");
    let swarm = concat!(env!("CARGO_MANIFEST_DIR"), "/assets/swarms/swarm-100k.toml");
    let out = viewer()
        .args(["--scene", swarm, "--set", "swarm.count=400"])
        .args(["view", "--size", "640x480", "--frames", "6"])
        .args(["--screenshot", shot.to_str().unwrap()])
        .output()
        .unwrap();
    common::assert_succeeded(&out);
    // The session ends with where the swarm got to: it was stepped while the frames played.
    let stdout = String::from_utf8_lossy(&out.stdout);
    let steps: usize = stdout
        .trim()
        .strip_prefix("400 robots: arrived ")
        .and_then(|rest| rest.split_whitespace().nth(1))
        .and_then(|n| n.parse().ok())
        .unwrap_or_else(|| panic!("no swarm line in {stdout:?}"));
    assert!(steps >= 1, "the swarm never stepped: {stdout}");
    // Its robots are drawn: the plot is not one flat colour.
    let image = read_image(&shot).unwrap();
    let first = image.get_pixel(320, 240);
    let differing = image.pixels().filter(|p| *p != first).count();
    assert!(
        differing > 1000,
        "only {differing} pixels differ from the centre's"
    );
}

#[test]
fn on_a_map_the_start_drags_and_the_path_follows() {
    let dir = workdir("map");
    let script = dir.join("drag.txt");
    let saved = dir.join("edited.toml");
    // The start sits in front of a pillar; drag it between the goal's two pillars.
    std::fs::write(&script, "0 drag -2.0 0.0 0.3 0.02\n50 key w\n").unwrap();
    let out = viewer()
        .args(["--scene", "tb3-world", "--set", "field.mode=conventional"])
        .args(["view", "--size", "640x480", "--frames", "2"])
        .args(["--screenshot", dir.join("map.png").to_str().unwrap()])
        .args(["--script", script.to_str().unwrap()])
        .args(["--scene-out", saved.to_str().unwrap()])
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    common::assert_succeeded(&out);
    let edited = Scene::load(Some(saved.to_str().unwrap()), &[]).unwrap();
    assert!(edited.map.is_some(), "the saved scene keeps its map");
    assert!(
        edited.start.distance(glam::DVec2::new(0.3, 0.02)) < 0.05,
        "{}",
        edited.start
    );
    assert_eq!(plan(&edited).outcome, Outcome::Reached);
    assert!(
        stdout.contains("conventional: reached"),
        "the viewer's last plan: {stdout}"
    );
}

#[test]
fn no_display_is_a_clear_error() {
    let out = Command::cargo_bin("vortex-apf")
        .unwrap()
        .env_remove("DISPLAY")
        .env_remove("WAYLAND_DISPLAY")
        .arg("view")
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{stderr}");
    assert!(
        stderr.contains("no display") && stderr.contains("render"),
        "{stderr}"
    );
    assert_eq!(stderr.trim().lines().count(), 1, "{stderr}");
}

#[test]
fn bad_scripts_are_refused_before_a_window_opens() {
    let dir = workdir("bad-script");
    let script = dir.join("bad.txt");
    std::fs::write(&script, "0 move 10 10\n5 fly 3\n").unwrap();
    let out = viewer()
        .args(["view", "--script", script.to_str().unwrap()])
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{stderr}");
    assert!(
        stderr.contains("bad.txt:2: unknown event `fly`"),
        "{stderr}"
    );
}

/// Reads the viewer's stderr on a thread, so the test can wait for a line without blocking.
fn stderr_lines(child: &mut Child) -> std::sync::mpsc::Receiver<String> {
    use std::io::BufRead;
    let stderr = child.stderr.take().expect("stderr is piped");
    let (send, receive) = std::sync::mpsc::channel();
    std::thread::spawn(move || {
        for line in std::io::BufReader::new(stderr)
            .lines()
            .map_while(Result::ok)
        {
            if send.send(line).is_err() {
                break;
            }
        }
    });
    receive
}

/// Waits (bounded) for a stderr line containing `text`; returns the line.
fn wait_for(lines: &std::sync::mpsc::Receiver<String>, text: &str) -> String {
    let deadline = std::time::Instant::now() + std::time::Duration::from_secs(60);
    loop {
        let left = deadline.saturating_duration_since(std::time::Instant::now());
        match lines.recv_timeout(left) {
            Ok(line) if line.contains(text) => return line,
            Ok(_) => continue,
            Err(_) => panic!("the viewer never printed a line with `{text}`"),
        }
    }
}

#[test]
fn a_watched_scene_file_reloads_and_a_broken_one_keeps_the_last_good_scene() {
    let dir = workdir("watch");
    let file = dir.join("watched.toml");
    let saved = dir.join("saved.toml");
    let script = dir.join("late-save.txt");
    let mut scene = Scene::default_scene();
    scene.field.mode = vortex_apf::FieldMode::Conventional;
    std::fs::write(&file, scene.to_toml_string()).unwrap();
    // Save and quit well after the edits below, which each take a poll (a fifth of a second).
    std::fs::write(&script, "10000 key w\n10100 key q\n").unwrap();
    let mut child = Process::new(assert_cmd::cargo::cargo_bin("vortex-apf"))
        .env("DISPLAY", display())
        .args(["--scene", file.to_str().unwrap(), "view", "--watch"])
        .args(["--size", "640x480", "--script", script.to_str().unwrap()])
        .args(["--scene-out", saved.to_str().unwrap()])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let lines = stderr_lines(&mut child);
    wait_for(&lines, "watching");

    std::fs::write(&file, "[gains]\nk_a = \"strong\"\n").unwrap();
    let error = wait_for(&lines, "watched.toml");
    assert!(error.contains("k_a"), "the error names the key: {error}");

    scene.field.mode = vortex_apf::FieldMode::Vortex;
    std::fs::write(&file, scene.to_toml_string()).unwrap();
    wait_for(&lines, "reloaded");

    let out = child.wait_with_output().unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success(), "the viewer failed: {stdout}");
    let edited = Scene::load(Some(saved.to_str().unwrap()), &[]).unwrap();
    assert_eq!(edited.field.mode, vortex_apf::FieldMode::Vortex);
    assert!(
        stdout.contains("vortex") && stdout.contains("reached"),
        "the viewer's last plan follows the file: {stdout}"
    );
}

#[test]
fn watching_a_built_in_scene_is_refused() {
    let out = viewer()
        .args(["--scene", "sarog", "view", "--watch"])
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{stderr}");
    assert!(
        stderr.contains("--watch") && stderr.contains("scenes --show sarog"),
        "{stderr}"
    );
}

//! `vortex-apf animate` as a user meets it: the file's frames and size, the robots where their
//! paths put them, the same bytes from the same command, and bad values refused with nothing
//! written. The GIFs are decoded with the `gif` crate and composed frame by frame, as a viewer
//! shows them. Runs on whatever adapter wgpu finds (lavapipe, or llvmpipe with WGPU_BACKEND=gl).

mod common;

use std::fs;
use std::path::{Path, PathBuf};

use assert_cmd::Command;
use glam::DVec2;
use vortex_apf::animate::timeline::ARRIVAL_SHARE;
use vortex_apf::overlays::{plan_color, plan_modes};
use vortex_apf::planner::Outcome;
use vortex_apf::{FieldMode, Scene};

fn scratch(name: &str) -> PathBuf {
    let dir =
        std::env::temp_dir().join(format!("vortex-apf-animate-{}-{name}", std::process::id()));
    let _ = fs::remove_dir_all(&dir);
    fs::create_dir_all(&dir).unwrap();
    dir
}

/// Runs `animate --out out ARGS` (field from the CPU, so only the drawing needs the adapter);
/// returns the exit code and stderr.
fn animate(out: &Path, args: &[&str]) -> (i32, String) {
    let output = Command::cargo_bin("vortex-apf")
        .unwrap()
        .args(["--backend", "cpu", "animate", "--out"])
        .arg(out)
        .args(args)
        .output()
        .unwrap();
    common::exit_and_stderr(&output)
}

/// A GIF's size and its frames as shown, each an RGB canvas.
fn decode_gif(path: &Path) -> ((usize, usize), Vec<Vec<[u8; 3]>>) {
    let mut options = gif::DecodeOptions::new();
    options.set_color_output(gif::ColorOutput::Indexed);
    let mut decoder = options.read_info(fs::File::open(path).unwrap()).unwrap();
    let palette: Vec<[u8; 3]> = decoder
        .global_palette()
        .expect("one global palette")
        .chunks(3)
        .map(|c| [c[0], c[1], c[2]])
        .collect();
    let (w, h) = (decoder.width() as usize, decoder.height() as usize);
    let mut canvas = vec![[0u8; 3]; w * h];
    let mut frames = Vec::new();
    while let Some(frame) = decoder.read_next_frame().unwrap() {
        let (left, top, fw) = (
            frame.left as usize,
            frame.top as usize,
            frame.width as usize,
        );
        for (i, &index) in frame.buffer.iter().enumerate() {
            if Some(index) != frame.transparent {
                canvas[(top + i / fw) * w + left + i % fw] = palette[index as usize];
            }
        }
        frames.push(canvas.clone());
    }
    ((w, h), frames)
}

/// The mean pixel of the colour `rgb` in a canvas `w` wide, if it shows: a robot's disc (its
/// trail is a lighter colour; a trap's cross, when it is the same red, is centred on it too).
fn centroid(canvas: &[[u8; 3]], w: usize, rgb: [u8; 3]) -> Option<DVec2> {
    let hits: Vec<DVec2> = canvas
        .iter()
        .enumerate()
        .filter(|(_, &c)| c == rgb)
        .map(|(i, _)| DVec2::new((i % w) as f64 + 0.5, (i / w) as f64 + 0.5))
        .collect();
    (hits.len() >= 20).then(|| hits.iter().sum::<DVec2>() / hits.len() as f64)
}

/// The point `s` along a polyline.
fn along(path: &[DVec2], mut s: f64) -> DVec2 {
    for w in path.windows(2) {
        let d = w[0].distance(w[1]);
        if s <= d && d > 0.0 {
            return w[0].lerp(w[1], s / d);
        }
        s -= d;
    }
    *path.last().unwrap()
}

fn length(path: &[DVec2]) -> f64 {
    path.windows(2).map(|w| w[0].distance(w[1])).sum()
}

#[test]
fn frames_and_size_come_from_the_flags_in_both_formats() {
    let dir = scratch("formats");
    let flags = ["--fps", "10", "--seconds", "1.5", "--size", "320x240"];
    let gif = dir.join("a.gif");
    let (code, err) = animate(&gif, &[&flags[..], &["--particles", "30"]].concat());
    assert_eq!(code, 0, "{err}");
    let ((w, h), frames) = decode_gif(&gif);
    assert_eq!(((w, h), frames.len()), ((320, 240), 15));
    // Frames differ: something moves.
    assert_ne!(frames[0], frames[7]);

    let apng = dir.join("a.png");
    let (code, err) = animate(&apng, &flags);
    assert_eq!(code, 0, "{err}");
    let decoder = png::Decoder::new(std::io::BufReader::new(fs::File::open(&apng).unwrap()));
    let mut reader = decoder.read_info().unwrap();
    let info = reader.info();
    assert_eq!((info.width, info.height), (320, 240));
    let control = info.animation_control.expect("an animated PNG");
    assert_eq!(control.num_frames, 15);
    let mut buffer = vec![0; reader.output_buffer_size().unwrap()];
    let mut read = 0;
    while reader.next_frame(&mut buffer).is_ok() {
        read += 1;
    }
    assert_eq!(read, 15);
    fs::remove_dir_all(dir).unwrap();
}

/// Robots found by their colour sit where their paths are at each frame's time, moving at one
/// speed set by the longest path that ends (done at ARRIVAL_SHARE of the animation). The world
/// to pixel map comes from the file itself: every robot starts on the start, and the vortex
/// robot ends on the goal.
#[test]
fn each_robot_sits_where_its_path_is_at_that_time() {
    let dir = scratch("positions");
    let out = dir.join("robots.gif");
    let (fps, seconds) = (10.0, 3.0);
    let (code, err) = animate(
        &out,
        &[
            "--fps",
            "10",
            "--seconds",
            "3",
            "--size",
            "480x360",
            "--layers",
            "-legend",
        ],
    );
    assert_eq!(code, 0, "{err}");
    let ((w, _), frames) = decode_gif(&out);
    assert_eq!(frames.len(), 30);

    let scene = Scene::default_scene();
    let plans = plan_modes(&scene, &[FieldMode::Conventional, FieldMode::Vortex]);
    assert_eq!(plans[0].outcome, Outcome::Trapped);
    assert_eq!(plans[1].outcome, Outcome::Reached);
    let color =
        |i: usize| plan_color(plans[i].mode, plans[i].direction).map(|v| (v * 255.0).round() as u8);
    let rgb = |i: usize| [color(i)[0], color(i)[1], color(i)[2]];
    // The vortex robot is drawn last: on the start at first, on the goal at the end.
    let start_px = centroid(&frames[0], w, rgb(1)).expect("the robots on the start");
    let goal_px = centroid(frames.last().unwrap(), w, rgb(1)).expect("the vortex robot");
    let scale = (goal_px - start_px) / (scene.goal - scene.start);
    let to_px = |p: DVec2| start_px + (p - scene.start) * scale;
    // Equal-aspect plot, y up in the world and down in the image.
    assert!(scale.x > 0.0 && scale.y < 0.0 && (scale.x + scale.y).abs() < 0.05 * scale.x);

    let longest = plans.iter().map(|p| length(&p.path)).fold(0.0, f64::max);
    let speed = longest / (ARRIVAL_SHARE * seconds);
    let mut checked = 0;
    for k in [5, 10, 15, 20, 25, 29] {
        let t = k as f64 / fps;
        let at: Vec<DVec2> = plans
            .iter()
            .map(|p| to_px(along(&p.path, speed * t)))
            .collect();
        for (i, &expected) in at.iter().enumerate() {
            // Where the paths still run together the vortex robot, drawn last, hides the other.
            let hidden = i == 0 && expected.distance(at[1]) < 16.0;
            if hidden {
                continue;
            }
            checked += 1;
            let found = centroid(&frames[k], w, rgb(i))
                .unwrap_or_else(|| panic!("robot {i} not found in frame {k}"));
            assert!(
                found.distance(expected) < 2.0,
                "frame {k} robot {i}: found at {found}, its path is at {expected}"
            );
        }
    }
    assert!(checked >= 9, "{checked}");
    fs::remove_dir_all(dir).unwrap();
}

#[test]
fn the_same_command_writes_the_same_bytes() {
    let dir = scratch("same");
    let args = [
        "--fps",
        "8",
        "--seconds",
        "1",
        "--size",
        "320x240",
        "--particles",
        "40",
    ];
    let (a, b) = (dir.join("a.gif"), dir.join("b.gif"));
    assert_eq!(animate(&a, &args).0, 0);
    assert_eq!(animate(&b, &args).0, 0);
    assert!(
        fs::read(&a).unwrap() == fs::read(&b).unwrap(),
        "the GIFs differ"
    );
    fs::remove_dir_all(dir).unwrap();
}

#[test]
fn bad_values_are_refused_with_exit_2_and_no_file() {
    let dir = scratch("refused");
    let cases: [(&str, &[&str], &str); 7] = [
        ("a.gif", &["--fps", "0"], "--fps 0"),
        ("a.gif", &["--fps", "-5"], "--fps -5"),
        ("a.gif", &["--fps", "120"], "--fps 120"),
        ("a.gif", &["--seconds", "0"], "--seconds 0"),
        ("a.gif", &["--seconds", "-2"], "--seconds -2"),
        ("a.mp4", &[], "a.mp4"),
        ("a.gif", &["--lic-length", "0"], "--lic-length 0"),
    ];
    for (name, args, says) in cases {
        let out = dir.join(name);
        let (code, err) = animate(&out, args);
        assert_eq!(code, 2, "{args:?}: {err}");
        assert!(
            err.contains(says) && err.lines().count() == 1,
            "{args:?}: {err}"
        );
        assert!(
            fs::read_dir(&dir).unwrap().next().is_none(),
            "{args:?} left a file"
        );
    }
    fs::remove_dir_all(dir).unwrap();
}

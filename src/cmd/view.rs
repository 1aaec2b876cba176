//! `view`: the interactive window.

use std::path::{Path, PathBuf};

use anyhow::Result;
use clap::Args;
use vortex_apf::window::ViewOptions;
use vortex_apf::{overlays, render};
use vortex_apf_model::scene::{self, Scene};
use vortex_apf_viewer::watch::SceneWatch;

use super::size::{parse_size, Unit};
use super::{load_scene, GlobalArgs, UsageError};

#[derive(Args)]
pub struct ViewArgs {
    /// Window size in pixels.
    #[arg(
        long,
        value_name = "WxH",
        default_value = "1280x800",
        allow_hyphen_values = true
    )]
    size: String,
    /// Save what the window shows to this PNG after `--frames` frames (and the script), then exit.
    #[arg(long, value_name = "FILE")]
    screenshot: Option<PathBuf>,
    /// Frames to draw before `--screenshot` is taken.
    #[arg(long, value_name = "N", default_value_t = 1, requires = "screenshot")]
    frames: u32,
    /// Replay timed input events from this file (see README), then go on as usual.
    #[arg(long, value_name = "FILE")]
    script: Option<PathBuf>,
    /// Drive N frames of a scripted obstacle drag (of a swarm playing, in a `[swarm]` scene),
    /// print frame-time percentiles, exit.
    #[arg(long, value_name = "N", conflicts_with = "screenshot")]
    bench_frames: Option<u32>,
    /// Where the `w` key saves the edited scene (default: SCENE-edited.toml).
    #[arg(long, value_name = "FILE")]
    scene_out: Option<PathBuf>,
    /// Follow the `--scene` file: reload and replan whenever it changes on disk. A file that
    /// does not load leaves the last good scene on screen, with the error in the outcome box.
    #[arg(long)]
    watch: bool,
}

pub fn run(global: &GlobalArgs, args: ViewArgs) -> Result<()> {
    let scene = load_scene(global)?;
    let (width, height) = parse_size("--size", &args.size, Unit::Pixels)?;
    let script = match &args.script {
        Some(path) => {
            let text = std::fs::read_to_string(path).map_err(|e| {
                UsageError(format!("{}: cannot read the script: {e}", path.display()))
            })?;
            vortex_apf_viewer::script::parse(&text, &path.display().to_string())?
        }
        None => Vec::new(),
    };
    if let Some(path) = &args.screenshot {
        render::png::check_output_path(path)?;
    }
    let watch = args
        .watch
        .then(|| watch_scene(global, &scene))
        .transpose()?;
    let options = ViewOptions {
        size: (width, height),
        screenshot: args.screenshot,
        frames: Some(args.frames),
        script,
        bench_frames: args.bench_frames,
        scene_out: args
            .scene_out
            .unwrap_or_else(|| PathBuf::from(format!("{}-edited.toml", scene.name))),
        backend: global.backend,
        watch,
    };
    let bench = options.bench_frames;
    let style = render::Style::from_look(&scene.render);
    let state = vortex_apf_viewer::state::ViewerState::new(scene, style);
    let session = vortex_apf::window::run(state, options)?;
    let times = &session.frame_times;
    if let Some(n) = bench {
        let mean = times.0.iter().sum::<f64>() / times.0.len().max(1) as f64;
        println!(
            "{n} frames at {width}x{height}: p50 {:.2} ms, p90 {:.2} ms, p99 {:.2} ms, max {:.2} ms ({:.1} frames/s mean)",
            times.percentile(50.0),
            times.percentile(90.0),
            times.percentile(99.0),
            times.percentile(100.0),
            1e3 / mean
        );
    }
    // Where the swarm got to, or the last plan, so scripted sessions can be checked from their
    // output.
    if let Some(swarm) = &session.swarm {
        println!("{swarm}");
        return Ok(());
    }
    let r = &session.plan;
    println!(
        "{} after {} iterations, path length {:.2}",
        overlays::plan_label(r),
        r.iterations,
        r.path_length
    );
    Ok(())
}

/// The watch on `--scene`'s file; a built-in scene has no file to follow.
fn watch_scene(global: &GlobalArgs, scene: &Scene) -> Result<SceneWatch, UsageError> {
    if scene::names_builtin(&global.scene) {
        return Err(UsageError(format!(
            "--watch follows a scene file, and `{}` is a built-in scene: save it with `vortex-apf scenes --show {} > {}.toml` and watch that",
            global.scene, global.scene, global.scene
        )));
    }
    Ok(SceneWatch::new(
        Path::new(&global.scene),
        &global.overrides,
        scene,
    ))
}

//! `animate`: the robots (and tracers) moving over the field, as an animated GIF or APNG.

use std::path::PathBuf;
use std::time::Instant;

use anyhow::Result;
use clap::Args;
use vortex_apf::animate::{default_layers, write_animation, AnimationRequest};
use vortex_apf_model::scene::{parse_mode_list, FieldMode};
use vortex_apf_render::{Layers, RenderError, Style};

use super::size::{parse_size, Unit};
use super::{check_lic_length, load_scene, placement_suffix, GlobalArgs};

#[derive(Debug, Clone, Args)]
pub struct AnimateArgs {
    /// The animation to write: `.gif` or `.png` (APNG), chosen by the extension (replaced
    /// atomically; its folder must exist).
    #[arg(long, value_name = "FILE")]
    pub out: PathBuf,
    /// One robot per mode, each in the scene's direction. The field drawn behind them (and
    /// carrying the tracers) is the scene's own mode's.
    #[arg(long, value_name = "LIST", default_value = "conventional,vortex")]
    pub modes: String,
    /// Frames per second (1 to 50).
    #[arg(
        long,
        value_name = "N",
        default_value_t = 30,
        allow_negative_numbers = true
    )]
    pub fps: i64,
    /// Length of the animation in seconds (more than 0, at most 120).
    #[arg(
        long,
        value_name = "S",
        default_value_t = 6.0,
        allow_negative_numbers = true
    )]
    pub seconds: f64,
    /// Frame size in pixels.
    #[arg(
        long,
        value_name = "WxH",
        default_value = "800x600",
        allow_hyphen_values = true
    )]
    pub size: String,
    /// Tracers carried along the field's direction (seeded; they start again when they reach
    /// the goal, leave the bounds or have lived 2 to 4 s).
    #[arg(long, value_name = "N", default_value_t = 0)]
    pub particles: usize,
    /// Layers, as for `render` (a list, or `+x,-y` changes to this command's default:
    /// heatmap, lic, obstacles, endpoints, paths (the trails), markers (the traps), axes,
    /// colorbar, title, legend).
    #[arg(long, value_name = "LIST", allow_hyphen_values = true)]
    pub layers: Option<String>,
    /// The `lic` layer's streak length in world units (default: a twelfth of the scene's
    /// longer side).
    #[arg(long, value_name = "LENGTH", allow_negative_numbers = true)]
    pub lic_length: Option<f64>,
}

pub fn run(global: &GlobalArgs, args: AnimateArgs) -> Result<()> {
    let started = Instant::now();
    let (width, height) = parse_size("--size", &args.size, Unit::Pixels)?;
    let lic_length = check_lic_length(args.lic_length)?;
    let fps = u32::try_from(args.fps).map_err(|_| {
        RenderError::BadInput(format!(
            "--fps {}: expected 1 to 50 frames per second",
            args.fps
        ))
    })?;
    let modes: Vec<FieldMode> = parse_mode_list(&args.modes).map_err(RenderError::BadInput)?;
    let scene = load_scene(global)?;
    super::refuse_swarm(global, &scene, "animate")?;
    super::check_modes(global, &scene, &modes)?;
    let mut style = Style::from_look(&scene.render);
    style.layers = match &args.layers {
        Some(text) => Layers::parse_over(text, default_layers())?,
        None => default_layers(),
    };
    style.lic_length = lic_length;
    let request = AnimationRequest {
        out: args.out,
        width,
        height,
        fps,
        seconds: args.seconds,
        modes,
        particles: args.particles,
        style,
        backend: global.backend,
    };
    let (_, frames) = vortex_apf::animate::check_request(&request)?;
    let bar = indicatif::ProgressBar::new(frames as u64).with_style(
        indicatif::ProgressStyle::with_template("{elapsed_precise} [{bar:30}] {pos}/{len} frames")
            .expect("the progress template is valid")
            .progress_chars("=> "),
    );
    let written = write_animation(&scene, &request, &mut |done| bar.set_position(done as u64))?;
    bar.finish_and_clear();
    let total = started.elapsed().as_secs_f64();
    let frame_ms = |d: std::time::Duration| 1e3 * d.as_secs_f64() / written.frames as f64;
    eprintln!(
        "wrote {} ({} frames, {width}x{height}, {:.2} MB) in {total:.1} s on {}{}: backdrop {:.2} s, \
         {:.1} ms a frame drawing and {:.1} ms encoding ({:.0}% of the time)",
        request.out.display(),
        written.frames,
        written.bytes as f64 / 1e6,
        written.adapter,
        placement_suffix(written.placement),
        written.backdrop.as_secs_f64(),
        frame_ms(written.drawing),
        frame_ms(written.encoding),
        100.0 * written.encoding.as_secs_f64() / total
    );
    Ok(())
}

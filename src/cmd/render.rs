//! `render`: one field figure as a PNG, at any size.

use std::path::PathBuf;
use std::time::Instant;

use anyhow::Result;
use clap::Args;
use vortex_apf::figure_file::{write_field_figure, FigureRequest};
use vortex_apf_model::look::{Look, LookText};
use vortex_apf_model::scene::parse_mode_list;
use vortex_apf_render::{RenderError, Style, DEFAULT_TILE};

use super::size::{parse_size, Unit};
use super::{check_lic_length, load_scene, placement_suffix, GlobalArgs};

#[derive(Debug, Clone, Args)]
pub struct RenderArgs {
    /// The PNG to write (replaced atomically; its folder must exist).
    #[arg(long, value_name = "FILE")]
    pub out: PathBuf,
    /// Figure size in pixels (at most 32768 a side; written a band at a time).
    #[arg(
        long,
        value_name = "WxH",
        default_value = "1600x1200",
        allow_hyphen_values = true
    )]
    pub size: String,
    /// Layers to draw: a list (`heatmap,contours,paths`) or changes to the default set
    /// (`+streamlines,-arrows`). Layers: heatmap, map, contours, arrows, streamlines, obstacles,
    /// endpoints, paths, markers, axes, colorbar, title, legend, lic (line integral
    /// convolution of F_t, off by default); also `all`, `none`.
    #[arg(long, value_name = "LIST", allow_hyphen_values = true)]
    pub layers: Option<String>,
    /// viridis (default), magma, inferno, plasma, cividis, or bluered (diverging).
    #[arg(long)]
    pub colormap: Option<String>,
    /// How potential maps to colour: linear, log (default) or asinh.
    #[arg(long)]
    pub scale: Option<String>,
    /// Colour limits: percentiles `p1,p99` (the default) or values `0,5000`.
    #[arg(long, value_name = "LO,HI")]
    pub limits: Option<String>,
    /// Overlay the planner's path for each of these modes (default: the scene's mode).
    #[arg(long, value_name = "LIST")]
    pub modes: Option<String>,
    /// Field grid size in cells (default: about one cell per plot pixel, at most 1024 a side).
    /// Finer grids are computed a tile at a time, never whole.
    #[arg(long, value_name = "WxH", allow_hyphen_values = true)]
    pub grid: Option<String>,
    /// Title (default: names the scene and the field).
    #[arg(long)]
    pub title: Option<String>,
    /// The `lic` layer's streak length in world units (default: a twelfth of the scene's
    /// longer side).
    #[arg(long, value_name = "LENGTH", allow_negative_numbers = true)]
    pub lic_length: Option<f64>,
    /// Largest tile drawn at once, in pixels; bigger figures are drawn in tiles.
    #[arg(long, value_name = "PX", default_value_t = DEFAULT_TILE)]
    pub tile: u32,
    /// In a scene with several robots (`[[robots]]`), draw the field robot N sees (counted from
    /// 0; the other robots as discs where they start) instead of the world's field toward the
    /// first robot's goal. Every robot's path is drawn either way.
    #[arg(long, value_name = "N")]
    pub robot: Option<usize>,
}

pub fn run(global: &GlobalArgs, args: RenderArgs) -> Result<()> {
    let started = Instant::now();
    let (width, height) = parse_size("--size", &args.size, Unit::Pixels)?;
    let grid = match &args.grid {
        Some(text) => Some(parse_size("--grid", text, Unit::Cells)?),
        None => None,
    };
    let scene = load_scene(global)?;
    super::refuse_swarm(global, &scene, "render")?;
    // The command line wins over the scene file's [render] section, key by key.
    let lic_length = check_lic_length(args.lic_length)?;
    let flags = Look::parse(&LookText {
        layers: args.layers.clone(),
        colormap: args.colormap.clone(),
        scale: args.scale.clone(),
        limits: args.limits.clone(),
    })
    .map_err(|e| RenderError::from(e.error))?;
    let mut style = Style::from_look(&flags.or(&scene.render));
    style.lic_length = lic_length;
    let modes = match &args.modes {
        None => vec![scene.field.mode],
        Some(list) => parse_mode_list(list).map_err(RenderError::BadInput)?,
    };
    super::check_modes(global, &scene, &modes)?;
    let request = FigureRequest {
        out: args.out,
        width,
        height,
        style,
        modes,
        grid,
        title: args.title,
        tile: args.tile,
        backend: global.backend,
        robot: args.robot,
    };
    let written = write_field_figure(&scene, &request)?;
    let peak = vortex_apf_model::memory::peak_resident()
        .map(|b| format!(", peak memory {} MiB", b >> 20))
        .unwrap_or_default();
    eprintln!(
        "wrote {} ({width}x{height}, field {}x{}) in {:.2} s on {} ({}){}{peak}",
        request.out.display(),
        written.grid.width,
        written.grid.height,
        started.elapsed().as_secs_f64(),
        written.adapter,
        written.backend,
        placement_suffix(written.placement)
    );
    Ok(())
}

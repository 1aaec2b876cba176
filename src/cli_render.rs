//! The `render` and `compare` commands: argument parsing (clap) and execution, kept in the
//! library so `main.rs` only wires them in and tests can call them directly.

use std::path::PathBuf;
use std::time::Instant;

use clap::Args;

use crate::gpu::{FieldPipeline, GpuContext, Kernel};
use crate::grid::{Backend, FieldGrid, GridSpec};
use crate::overlays::{plan_modes, scene_figure};
use crate::render::draw_list::CellWindow;
use crate::render::figure::{color_range, field_draw_list_in_range};
use crate::render::png::{check_output_path, read_image};
use crate::render::streamed::{write_png_streamed, TileCells};
use crate::render::{
    check_sides, compare_images, offscreen, write_png_atomic, FigureRenderer, Layer, RenderError,
    Style,
};
use crate::scene::{parse_mode_list, FieldMode, RenderSettings, Scene};

/// Grid cells along the plot's longer side by default: about one per pixel, capped.
const MAX_DEFAULT_GRID: u32 = 1024;
/// Largest grid held whole, a side; finer grids are made a tile at a time.
pub const OVERVIEW_SIDE: u32 = 1024;

#[derive(Debug, Clone, Args)]
pub struct RenderArgs {
    /// The PNG to write (replaced atomically; its folder must exist).
    #[arg(long, value_name = "FILE")]
    pub out: PathBuf,
    /// Figure size in pixels (at most 32768 a side; written a band at a time).
    #[arg(long, value_name = "WxH", default_value = "1600x1200")]
    pub size: String,
    /// Layers to draw: a list (`heatmap,contours,paths`) or changes to the default set
    /// (`+streamlines,-arrows`). Layers: heatmap, contours, arrows, streamlines, obstacles,
    /// endpoints, paths, markers, axes, colorbar, title, legend; also `all`, `none`.
    #[arg(long, value_name = "LIST")]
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
    /// Field grid size (default: about one cell per plot pixel, at most 1024 a side). Finer
    /// grids are computed a tile at a time, never whole.
    #[arg(long, value_name = "WxH")]
    pub grid: Option<String>,
    /// Title (default: names the scene and the field).
    #[arg(long)]
    pub title: Option<String>,
    /// Largest tile drawn at once, in pixels; bigger figures are drawn in tiles.
    #[arg(long, value_name = "PX", default_value_t = crate::render::DEFAULT_TILE)]
    pub tile: u32,
}

/// Everything `render` was asked for, checked.
struct RenderRequest {
    width: u32,
    height: u32,
    style: Style,
    modes: Vec<FieldMode>,
}

fn parse_request(scene: &Scene, args: &RenderArgs) -> Result<RenderRequest, RenderError> {
    let (width, height) = parse_size(&args.size, "figure size")?;
    check_sides(width, height)?;
    check_output_path(&args.out)?;
    if args.tile == 0 {
        return Err(RenderError::BadInput(
            "--tile must be at least 1 pixel".into(),
        ));
    }
    // The command line wins over the scene file's [render] section, key by key.
    let style = scene.render.style(&RenderSettings {
        layers: args.layers.clone(),
        colormap: args.colormap.clone(),
        scale: args.scale.clone(),
        limits: args.limits.clone(),
    })?;
    let modes = match &args.modes {
        None => vec![scene.field.mode],
        Some(list) => parse_mode_list(list).map_err(RenderError::BadInput)?,
    };
    Ok(RenderRequest {
        width,
        height,
        style,
        modes,
    })
}

/// `WxH` (also `W×H`) with both sides positive.
fn parse_size(text: &str, what: &str) -> Result<(u32, u32), RenderError> {
    let bad = || {
        RenderError::BadInput(format!(
            "{what} `{text}`: expected WIDTHxHEIGHT in pixels, e.g. 1600x1200"
        ))
    };
    let (w, h) = text.split_once(['x', 'X', '×']).ok_or_else(bad)?;
    let side = |s: &str| s.trim().parse::<u32>().map_err(|_| bad());
    Ok((side(w)?, side(h)?))
}

/// Renders the scene's field with the requested layers and paths, and writes the PNG. The field
/// grid comes from `backend` (the command line's global `--backend`).
///
/// The figure is written a band at a time ([`crate::render::streamed`]), so its size is bounded
/// by the disk, not by memory. A grid larger than [`OVERVIEW_SIDE`] a side is never held whole:
/// its overview sets the colour limits and places the arrows, streamlines and markers, and each
/// tile's heatmap is computed from just the cells it shows.
pub fn run_render(scene: &Scene, backend: Backend, args: &RenderArgs) -> anyhow::Result<()> {
    let started = Instant::now();
    let request = parse_request(scene, args)?;
    let ctx = GpuContext::headless().map_err(RenderError::from)?;
    let spec = grid_spec(scene, args, &request)?;
    let overview_spec = spec.at_most(OVERVIEW_SIDE);
    overview_spec
        .check_memory()
        .map_err(|e| RenderError::BadInput(e.to_string()))?;
    let (evaluator, overview) = Evaluator::choose(&ctx, backend, scene, overview_spec)?;

    let shows_paths = [Layer::Paths, Layer::Markers]
        .iter()
        .any(|&l| request.style.layers.contains(l));
    let plans = if shows_paths {
        plan_modes(scene, &request.modes)
    } else {
        Vec::new()
    };
    let mut figure = scene_figure(&overview, scene, &plans, &request.style);
    if let Some(title) = &args.title {
        figure.title = title.clone();
    }
    let range = color_range(&overview.potential, &request.style);
    let list = field_draw_list_in_range(
        &figure,
        &request.style,
        &range,
        request.width,
        request.height,
    )?;
    let renderer = FigureRenderer::new(&ctx.device, offscreen::FORMAT);
    let tile_cells = (spec != overview_spec).then(|| TileCells {
        grid: [spec.width, spec.height],
        cells: Box::new(|window: CellWindow| {
            let cells = spec.sub_grid(window.origin, window.size);
            Ok(range.scaled(&evaluator.grid(&ctx, scene, cells)?.potential))
        }),
    });
    write_png_streamed(&ctx, &renderer, &list, args.tile, &args.out, tile_cells)?;
    let peak = crate::memory::peak_resident()
        .map(|b| format!(", peak memory {} MiB", b >> 20))
        .unwrap_or_default();
    eprintln!(
        "wrote {} ({}x{}, field {}x{}) in {:.2} s on {} ({}){peak}",
        args.out.display(),
        request.width,
        request.height,
        spec.width,
        spec.height,
        started.elapsed().as_secs_f64(),
        ctx.info.name,
        ctx.info.backend
    );
    Ok(())
}

/// The field grid the heatmap shows: `--grid`, or about one cell per pixel of the plot.
fn grid_spec(
    scene: &Scene,
    args: &RenderArgs,
    request: &RenderRequest,
) -> Result<GridSpec, RenderError> {
    let (gw, gh) = match &args.grid {
        Some(text) => parse_size(text, "grid size")?,
        None => {
            // The plot is a little smaller than the figure.
            let size = scene.bounds.size();
            let long =
                (request.width.max(request.height) as f64 * 0.8).min(MAX_DEFAULT_GRID as f64);
            let scale = long / size.max_element();
            (
                ((size.x * scale).round() as u32).max(2),
                ((size.y * scale).round() as u32).max(2),
            )
        }
    };
    GridSpec::new(scene.bounds, gw, gh).map_err(|e| RenderError::BadInput(e.to_string()))
}

/// Where `render` computes the field, settled once by the overview so every tile agrees.
enum Evaluator {
    Gpu(FieldPipeline),
    Cpu,
}

impl Evaluator {
    /// Computes the overview with `backend`; under `auto`, a GPU failure falls back to the CPU
    /// (one warning line) for the overview and for every tile after it.
    fn choose(
        ctx: &GpuContext,
        backend: Backend,
        scene: &Scene,
        overview: GridSpec,
    ) -> Result<(Evaluator, FieldGrid), RenderError> {
        if backend == Backend::Cpu {
            return Ok((Evaluator::Cpu, FieldGrid::cpu(scene, overview)));
        }
        let gpu = Evaluator::Gpu(FieldPipeline::new(ctx));
        match gpu.grid(ctx, scene, overview) {
            Ok(grid) => Ok((gpu, grid)),
            Err(e) if backend == Backend::Auto => {
                eprintln!("warning: {e}; computing the field on the CPU instead");
                Ok((Evaluator::Cpu, FieldGrid::cpu(scene, overview)))
            }
            Err(e) => Err(e),
        }
    }

    fn grid(
        &self,
        ctx: &GpuContext,
        scene: &Scene,
        spec: GridSpec,
    ) -> Result<FieldGrid, RenderError> {
        match self {
            Evaluator::Gpu(pipeline) => Ok(pipeline.compute(ctx, scene, spec, Kernel::Binned)?),
            Evaluator::Cpu => Ok(FieldGrid::cpu(scene, spec)),
        }
    }
}

#[derive(Debug, Clone, Args)]
pub struct CompareArgs {
    /// The reference image.
    pub reference: PathBuf,
    /// The image to check against it.
    pub test: PathBuf,
    /// Largest mean FLIP error (0..1) still counted as a match.
    #[arg(long, default_value_t = 0.01)]
    pub threshold: f32,
    /// Also write the error map (FLIP's magma colours) to this PNG.
    #[arg(long, value_name = "FILE")]
    pub diff: Option<PathBuf>,
}

/// Outcome of `compare`, for the exit status: 0 within tolerance, 1 not.
pub fn run_compare(args: &CompareArgs) -> anyhow::Result<bool> {
    if !(0.0..=1.0).contains(&args.threshold) {
        return Err(RenderError::BadInput(format!(
            "--threshold {} must be between 0 and 1",
            args.threshold
        ))
        .into());
    }
    if let Some(diff) = &args.diff {
        check_output_path(diff)?;
    }
    let reference = read_image(&args.reference)?;
    let test = read_image(&args.test)?;
    let comparison = compare_images(&reference, &test)?;
    if let Some(diff) = &args.diff {
        write_png_atomic(&comparison.diff, diff)?;
    }
    let within = comparison.mean <= args.threshold;
    println!(
        "FLIP mean {:.5} (threshold {}), {:.3}% of pixels visibly different: {}",
        comparison.mean,
        args.threshold,
        100.0 * comparison.visible_fraction,
        if within { "match" } else { "differ" }
    );
    Ok(within)
}

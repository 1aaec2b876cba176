//! One field figure written to a PNG at any size: what `render` does, as a library call.
//!
//! The figure is written a band at a time ([`vortex_apf_render::streamed`]), so its size is bounded
//! by the disk, not by memory. A grid larger than [`OVERVIEW_SIDE`] a side is never held whole:
//! its overview sets the colour limits and places the arrows, streamlines and markers, and each
//! tile's heatmap is computed from just the cells it shows.

use std::path::PathBuf;

use vortex_apf_gpu::evaluator::{Backend, Evaluator};
use vortex_apf_gpu::GpuContext;
use vortex_apf_model::grid::GridSpec;
use vortex_apf_model::planner;
use vortex_apf_model::scene::{FieldMode, Scene};
use vortex_apf_render::draw_list::CellWindow;
use vortex_apf_render::figure::{color_range, field_draw_list_in_range};
use vortex_apf_render::png::check_output_path;
use vortex_apf_render::streamed::{write_png_streamed, TileCells};
use vortex_apf_render::{check_sides, offscreen, FigureRenderer, Layer, RenderError, Style};
use vortex_apf_viewer::overlays::{crowd_figure, plan_modes, scene_figure};

/// Grid cells along the plot's longer side by default: about one per pixel, capped.
const MAX_DEFAULT_GRID: u32 = 1024;
/// Largest grid held whole, a side; finer grids are made a tile at a time.
pub const OVERVIEW_SIDE: u32 = 1024;

/// Everything a field figure needs besides its scene.
#[derive(Debug, Clone)]
pub struct FigureRequest {
    pub out: PathBuf,
    pub width: u32,
    pub height: u32,
    pub style: Style,
    /// The modes whose paths are drawn.
    pub modes: Vec<FieldMode>,
    /// The field grid's cells; `None` for about one per plot pixel.
    pub grid: Option<(u32, u32)>,
    pub title: Option<String>,
    /// Largest tile drawn at once, in pixels.
    pub tile: u32,
    /// Who computes the field grid.
    pub backend: Backend,
    /// In a scene with several robots, the robot whose view of the field is drawn (the others
    /// as discs where they start); `None` for the world's field toward the first robot's goal.
    pub robot: Option<usize>,
}

/// What was written, for the command's closing line.
#[derive(Debug, Clone)]
pub struct Written {
    pub grid: GridSpec,
    pub adapter: String,
    pub backend: String,
    /// Where the field was computed when not on the adapter (see [`Evaluator::placement`]).
    pub placement: Option<String>,
}

/// Draws the scene's field with the requested layers and paths into `request.out`, on a
/// device of its own. A moving scene's field and bodies are drawn as they stand at its time,
/// and its paths are planned in time from there.
pub fn write_field_figure(scene: &Scene, request: &FigureRequest) -> Result<Written, RenderError> {
    write_field_figure_on(&GpuContext::headless()?, scene, request)
}

/// [`write_field_figure`] on a device already open (the Python module keeps one per process).
pub fn write_field_figure_on(
    ctx: &GpuContext,
    scene: &Scene,
    request: &FigureRequest,
) -> Result<Written, RenderError> {
    check_sides(request.width, request.height)?;
    check_output_path(&request.out)?;
    if request.tile == 0 {
        return Err(RenderError::BadInput(
            "--tile must be at least 1 pixel".into(),
        ));
    }
    let spec = match request.grid {
        Some((w, h)) => {
            GridSpec::new(scene.bounds, w, h).map_err(|e| RenderError::BadInput(e.to_string()))?
        }
        None => default_grid_spec(scene, request.width, request.height)?,
    };
    let overview_spec = spec.at_most(OVERVIEW_SIDE);
    overview_spec
        .check_memory()
        .map_err(|e| RenderError::BadInput(e.to_string()))?;
    // The overview settles where the field is computed: every tile after it agrees.
    let evaluator = Evaluator::on(ctx, request.backend);
    let crowd_plan = scene.crowd.as_ref().map(|crowd| {
        let shown = shows_paths(&request.style).then(|| planner::plan_crowd(scene));
        (crowd, shown)
    });
    let plans = match crowd_plan {
        None if shows_paths(&request.style) => plan_modes(scene, &request.modes),
        _ => Vec::new(),
    };
    let view = crowd_view(scene, request.robot)?;
    let scene = &*view.snapshot();
    let overview = evaluator.field(scene, overview_spec)?;

    let mut figure = match &crowd_plan {
        Some((crowd, Some(plan))) => crowd_figure(&overview, scene, (crowd, plan), &request.style),
        _ => scene_figure(&overview, scene, &plans, &request.style),
    };
    if let Some(title) = &request.title {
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
            Ok(range.scaled(&evaluator.field(scene, cells)?.potential))
        }),
    });
    write_png_streamed(
        ctx,
        &renderer,
        &list,
        request.tile,
        &request.out,
        tile_cells,
    )?;
    Ok(Written {
        grid: spec,
        adapter: ctx.info.name.clone(),
        backend: ctx.info.backend.clone(),
        placement: evaluator.placement(),
    })
}

/// The scene whose field is drawn: robot `robot`'s view of a crowd, the world toward the first
/// robot's goal for a crowd without `robot`, or the scene itself.
fn crowd_view(scene: &Scene, robot: Option<usize>) -> Result<Scene, RenderError> {
    let Some(crowd) = &scene.crowd else {
        return match robot {
            Some(_) => Err(RenderError::BadInput(format!(
                "--robot: scene {} has one robot (no [[robots]])",
                scene.name
            ))),
            None => Ok(scene.clone()),
        };
    };
    match robot {
        Some(n) if n >= crowd.robots.len() => Err(RenderError::BadInput(format!(
            "--robot {n}: scene {} has robots 0 to {}",
            scene.name,
            crowd.robots.len() - 1
        ))),
        Some(n) => Ok(planner::seen_by(scene, n)),
        None => Ok(planner::robot_scenes(scene).swap_remove(0)),
    }
}

/// Whether a figure in `style` draws the planners' paths (or their markers).
fn shows_paths(style: &Style) -> bool {
    [Layer::Paths, Layer::Markers]
        .iter()
        .any(|&l| style.layers.contains(l))
}

/// About one grid cell per pixel of a `width`×`height` figure's plot, capped at
/// `MAX_DEFAULT_GRID` along the longer side.
pub fn default_grid_spec(scene: &Scene, width: u32, height: u32) -> Result<GridSpec, RenderError> {
    // The plot is a little smaller than the figure.
    let size = scene.bounds.size();
    let long = (width.max(height) as f64 * 0.8).min(MAX_DEFAULT_GRID as f64);
    let scale = long / size.max_element();
    let (gw, gh) = (
        ((size.x * scale).round() as u32).max(2),
        ((size.y * scale).round() as u32).max(2),
    );
    GridSpec::new(scene.bounds, gw, gh).map_err(|e| RenderError::BadInput(e.to_string()))
}

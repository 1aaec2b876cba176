//! The `basins` command: a basin map per mode, drawn side by side, with each outcome's share.

use std::collections::BTreeMap;
use std::path::PathBuf;

use clap::Args;
use image::RgbaImage;

use crate::basins::{basins_cpu, BasinMap};
use crate::gpu::{BasinPipeline, GpuContext, GpuError};
use crate::grid::{Backend, FieldGrid, GridSpec};
use crate::overlays::basin_figure;
use crate::planner::Outcome;
use crate::render::panels::side_by_side;
use crate::render::png::check_output_path;
use crate::render::{render_field, write_png_atomic, Layer, Layers, RenderError, Scale, Style};
use crate::scene::{parse_mode_list, FieldMode, Scene};

#[derive(Debug, Clone, Args)]
pub struct BasinsArgs {
    /// Cells of the map (one robot starts at each cell centre).
    #[arg(long, value_name = "WxH", default_value = "256x256")]
    pub size: String,
    /// Modes to map, one panel each, in the scene's direction.
    #[arg(
        long,
        value_name = "LIST",
        default_value = "conventional,vortex,hybrid"
    )]
    pub modes: String,
    /// The PNG to write (replaced atomically; its folder must exist).
    #[arg(long, value_name = "FILE")]
    pub out: PathBuf,
    /// Print the shares as JSON: {mode: {outcome: share}}.
    #[arg(long)]
    pub json: bool,
    /// Side of each panel in pixels.
    #[arg(long, value_name = "PX", default_value_t = 640)]
    pub panel: u32,
}

/// The basin maps of `scene` for each mode: on the GPU, or with the CPU planner for
/// `--backend cpu` (and under `auto` when the GPU cannot be had or cannot take the scene).
pub fn basin_maps(
    scene: &Scene,
    spec: GridSpec,
    modes: &[FieldMode],
    backend: Backend,
) -> Result<Vec<(Scene, BasinMap)>, RenderError> {
    let with_mode = |mode: FieldMode| {
        let mut s = scene.clone();
        s.field.mode = mode;
        s
    };
    let on_cpu = || {
        modes
            .iter()
            .map(|&m| with_mode(m))
            .map(|s| {
                let map = basins_cpu(&s, spec);
                (s, map)
            })
            .collect()
    };
    let on_gpu = || -> Result<Vec<(Scene, BasinMap)>, GpuError> {
        let ctx = GpuContext::headless()?;
        let pipeline = BasinPipeline::new(&ctx);
        modes
            .iter()
            .map(|&m| {
                let s = with_mode(m);
                let map = pipeline.compute(&ctx, &s, spec)?;
                Ok((s, map))
            })
            .collect()
    };
    Ok(match backend {
        Backend::Cpu => on_cpu(),
        Backend::Gpu => on_gpu()?,
        Backend::Auto => on_gpu().unwrap_or_else(|e| {
            eprintln!("warning: {e}; tracing the basins on the CPU instead");
            on_cpu()
        }),
    })
}

/// The maps side by side, one square panel of `panel` pixels each.
pub fn basins_image(
    ctx: &GpuContext,
    maps: &[(Scene, BasinMap)],
    panel: u32,
) -> Result<RgbaImage, RenderError> {
    let bad = |m: String| RenderError::BadInput(m);
    let Some((first, _)) = maps.first() else {
        return Err(bad("no basin maps to draw".into()));
    };
    // The panels' axes span the scene; the grid's values are never drawn.
    let extent =
        FieldGrid::zeroed(GridSpec::new(first.bounds, 2, 2).map_err(|e| bad(e.to_string()))?);
    let style = Style {
        layers: Layers::NONE
            .with(Layer::Heatmap)
            .with(Layer::Obstacles)
            .with(Layer::Endpoints)
            .with(Layer::Axes)
            .with(Layer::Title)
            .with(Layer::Legend),
        scale: Scale::Linear,
        ..Style::default()
    };
    let panels = maps
        .iter()
        .map(|(s, map)| render_field(ctx, &basin_figure(&extent, s, map), &style, panel, panel))
        .collect::<Result<Vec<_>, _>>()?;
    Ok(side_by_side(&panels))
}

/// Basin map cells over `bounds`, `longer` along its longer side.
pub fn basin_spec(bounds: crate::scene::Bounds, longer: u32) -> Result<GridSpec, RenderError> {
    let size = bounds.size();
    let side = |v: f64| ((longer as f64 * v / size.max_element()).round() as u32).max(2);
    GridSpec::new(bounds, side(size.x), side(size.y))
        .map_err(|e| RenderError::BadInput(e.to_string()))
}

pub fn run_basins(scene: &Scene, backend: Backend, args: &BasinsArgs) -> anyhow::Result<()> {
    let bad = |m: String| RenderError::BadInput(m);
    let (w, h) = GridSpec::parse_size(&args.size).map_err(|e| bad(format!("--size: {e}")))?;
    let spec = GridSpec::new(scene.bounds, w, h).map_err(|e| bad(format!("--size: {e}")))?;
    let modes = parse_mode_list(&args.modes).map_err(bad)?;
    check_output_path(&args.out)?;
    crate::render::check_size(args.panel * modes.len() as u32, args.panel)?;

    let maps = basin_maps(scene, spec, &modes, backend)?;
    let image = basins_image(&GpuContext::headless()?, &maps, args.panel)?;
    write_png_atomic(&image, &args.out)?;

    if args.json {
        let shares: BTreeMap<&str, BTreeMap<&str, f64>> = maps
            .iter()
            .map(|(s, map)| {
                let by_outcome = Outcome::ALL
                    .iter()
                    .map(|o| o.name())
                    .zip(map.shares())
                    .collect();
                (s.field.mode.name(), by_outcome)
            })
            .collect();
        println!("{}", serde_json::to_string_pretty(&shares)?);
    } else {
        for (s, map) in &maps {
            let parts: Vec<String> = Outcome::ALL
                .iter()
                .zip(map.shares())
                .map(|(o, share)| format!("{} {:.1}%", o.name().replace('_', " "), 100.0 * share))
                .collect();
            println!("{:<12} {}", s.field.mode.name(), parts.join(", "));
        }
    }
    Ok(())
}

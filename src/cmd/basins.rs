//! `basins`: a basin map per mode, drawn side by side, with each outcome's share.

use std::collections::BTreeMap;
use std::path::PathBuf;
use std::sync::Arc;

use anyhow::Result;
use clap::Args;
use vortex_apf::figures::basins::{basin_maps, basins_image};
use vortex_apf_gpu::evaluator::Evaluator;
use vortex_apf_gpu::GpuContext;
use vortex_apf_model::basins::BasinMap;
use vortex_apf_model::grid::GridSpec;
use vortex_apf_model::planner::Outcome;
use vortex_apf_model::scene::{parse_mode_list, Scene};
use vortex_apf_render::png::check_output_path;
use vortex_apf_render::{check_size, write_png_atomic, RenderError};

use super::progress::RobotBar;
use super::size::{parse_size, Unit};
use super::{load_scene, GlobalArgs, UsageError};

#[derive(Debug, Clone, Args)]
pub struct BasinsArgs {
    /// Cells of the map (one robot starts at each cell centre).
    #[arg(
        long,
        value_name = "WxH",
        default_value = "256x256",
        allow_hyphen_values = true
    )]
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
    /// Print the shares as JSON: {mode: {outcome: share}, "blocked": share}. Each mode's
    /// outcome shares are fractions of the free starts and sum to 1; "blocked" is the fraction
    /// of all starts that lie on a map's blocked cells (0 without a map), counted apart.
    #[arg(long)]
    pub json: bool,
    /// Side of each panel in pixels.
    #[arg(long, value_name = "PX", default_value_t = 640)]
    pub panel: u32,
}

/// Bytes a basin map holds per cell while it is made and drawn: its outcome, iterations and end
/// point, and the CPU's or the GPU's copy of them on the way.
const BYTES_PER_CELL: u64 = 48;

/// Refuses maps that would not fit in memory (all of them are held at once), before any work.
fn check_memory(w: u32, h: u32, modes: usize) -> Result<(), UsageError> {
    let needed = w as u64 * h as u64 * BYTES_PER_CELL * modes as u64;
    vortex_apf_model::memory::check_share(needed).map_err(|s| {
        UsageError(format!(
            "--size {w}x{h}: {modes} basin maps need about {} MiB, more than half of the {} MiB free; use a smaller --size",
            s.needed >> 20,
            s.available >> 20
        ))
    })
}

/// The maps' shares as `basins --json` prints them: each mode's outcome shares (of the free
/// starts), and once beside them the share of all starts that are blocked.
fn shares_json(maps: &[(Scene, BasinMap)]) -> serde_json::Value {
    let mut by_key: serde_json::Map<String, serde_json::Value> = maps
        .iter()
        .map(|(s, map)| {
            let by_outcome: BTreeMap<&str, f64> = Outcome::ALL
                .iter()
                .zip(map.shares())
                .map(|(o, share)| (o.name(), share))
                .collect();
            (
                s.field.mode.name().to_string(),
                serde_json::json!(by_outcome),
            )
        })
        .collect();
    by_key.insert(
        "blocked".into(),
        serde_json::json!(blocked_share(maps).unwrap_or(0.0)),
    );
    serde_json::Value::Object(by_key)
}

/// The share of blocked starts, the same in every map of one scene and grid.
fn blocked_share(maps: &[(Scene, BasinMap)]) -> Option<f64> {
    maps.first().map(|(_, map)| map.blocked_share())
}

pub fn run(global: &GlobalArgs, args: BasinsArgs) -> Result<()> {
    let (w, h) = parse_size("--size", &args.size, Unit::Cells)?;
    let scene = load_scene(global)?;
    super::refuse_crowd(global, &scene, "basins")?;
    let spec = GridSpec::new(scene.bounds, w, h).map_err(|e| UsageError(e.to_string()))?;
    let modes = parse_mode_list(&args.modes).map_err(RenderError::BadInput)?;
    super::check_modes(global, &scene, &modes)?;
    check_output_path(&args.out)?;
    check_size(args.panel * modes.len() as u32, args.panel)?;
    check_memory(w, h, modes.len())?;

    // The panels are drawn on the GPU whatever `--backend` says; it picks who traces the robots.
    let ctx = GpuContext::headless()?;
    let evaluator = Evaluator::on(&ctx, global.backend).with_progress(Arc::new(RobotBar::new()));
    let maps = basin_maps(&evaluator, &scene, spec, &modes)?;
    let image = basins_image(&ctx, &maps, args.panel)?;
    write_png_atomic(&image, &args.out)?;

    if args.json {
        outln!("{}", serde_json::to_string_pretty(&shares_json(&maps))?)?;
    } else {
        for (s, map) in &maps {
            let parts: Vec<String> = Outcome::ALL
                .iter()
                .zip(map.shares())
                .map(|(o, share)| format!("{} {:.1}%", o.name().replace('_', " "), 100.0 * share))
                .collect();
            outln!("{:<12} {}", s.field.mode.name(), parts.join(", "))?;
        }
        if let Some(blocked) = blocked_share(&maps).filter(|&b| b > 0.0) {
            outln!(
                "{:<12} {:.1}% of the starts lie on the map's blocked cells; the shares above are of the others",
                "blocked",
                100.0 * blocked
            )?;
        }
    }
    Ok(())
}

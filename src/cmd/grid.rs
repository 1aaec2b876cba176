//! `--size` and `--all-pairs` for the commands that compute one field grid (`critical`,
//! `export`), and that grid held whole (`critical`; `export` streams it).

use anyhow::Result;
use clap::Args;
use vortex_apf_gpu::Kernel;
use vortex_apf_model::grid::{FieldGrid, GridSpec};
use vortex_apf_model::scene::Scene;

use super::size::{parse_size, Unit};
use super::{load_snapshot, open_evaluator, GlobalArgs, UsageError};

#[derive(Args)]
pub struct GridArgs {
    /// Grid size in cells, WxH (a single number for a square grid).
    #[arg(
        long,
        value_name = "WxH",
        default_value = "512x512",
        allow_hyphen_values = true
    )]
    size: String,
    /// Visit every obstacle from every cell instead of only the cell's bin (GPU only; for
    /// comparison).
    #[arg(long)]
    all_pairs: bool,
}

impl GridArgs {
    /// `--size` over the scene's bounds, its sides checked.
    pub fn spec(&self, scene: &Scene) -> Result<GridSpec> {
        let (width, height) = parse_size("--size", &self.size, Unit::Cells)?;
        Ok(GridSpec::new(scene.bounds, width, height).map_err(|e| UsageError(e.to_string()))?)
    }

    /// The GPU kernel `--all-pairs` asks for.
    pub fn kernel(&self) -> Kernel {
        if self.all_pairs {
            Kernel::AllPairs
        } else {
            Kernel::Binned
        }
    }
}

/// The scene's field over its bounds at `--size`, by `--backend`, held whole.
pub fn field_grid(global: &GlobalArgs, args: &GridArgs) -> Result<(Scene, FieldGrid)> {
    parse_size("--size", &args.size, Unit::Cells)?;
    let scene = load_snapshot(global)?;
    super::refuse_swarm(global, &scene, "grid")?;
    let spec = args.spec(&scene)?;
    spec.check_memory().map_err(|e| UsageError(e.to_string()))?;
    let grid = open_evaluator(global)?.field_by(&scene, spec, args.kernel())?;
    Ok((scene, grid))
}

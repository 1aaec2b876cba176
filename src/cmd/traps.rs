//! `traps`: the paper's claim that the vortex field leaves no trap beside convex obstacles,
//! counted over seeded random scenes and the built-in non-convex ones.

use std::io::Write;

use anyhow::Result;
use clap::Args;
use vortex_apf::traps::{self, TrapStudy};
use vortex_apf_model::scene::parse_mode_list;

use super::size::{parse_size, Unit};
use super::UsageError;

#[derive(Args)]
pub struct TrapsArgs {
    /// Random scenes in each convex family (points, discs, polygons; apart or overlapping).
    #[arg(long, default_value_t = 20)]
    scenes: usize,
    /// Seed of the random scenes: the same seed gives the same table.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Fields to compare, comma-separated (every mode `plan --mode` takes).
    #[arg(long, value_name = "LIST", default_value = "conventional,vortex")]
    modes: String,
    /// Grid that brackets the stationary points, cells a side (`N` or `NxN`).
    #[arg(long, value_name = "N", default_value = "192")]
    grid: String,
    /// Basin map behind the trapped shares, cells a side: one robot per cell.
    #[arg(long, value_name = "N", default_value = "40")]
    basin_grid: String,
    /// Print the rows as JSON instead of a Markdown table.
    #[arg(long)]
    json: bool,
}

/// One side of a square grid, refused unless square.
fn side(flag: &str, text: &str) -> Result<u32> {
    let (w, h) = parse_size(flag, text, Unit::Cells)?;
    if w != h {
        return Err(UsageError(format!("{flag} {text}: expected a square grid")).into());
    }
    Ok(w)
}

pub fn run(args: TrapsArgs) -> Result<()> {
    if args.scenes == 0 {
        return Err(UsageError("--scenes must be at least 1".into()).into());
    }
    let study = TrapStudy {
        scenes: args.scenes,
        seed: args.seed,
        grid: side("--grid", &args.grid)?,
        basin_grid: side("--basin-grid", &args.basin_grid)?,
        modes: parse_mode_list(&args.modes).map_err(UsageError)?,
    };
    let rows = traps::run(&study);
    let mut out = std::io::stdout().lock();
    if args.json {
        serde_json::to_writer_pretty(&mut out, &rows)?;
        writeln!(out)?;
    } else {
        write!(out, "{}", traps::markdown(&rows))?;
    }
    Ok(())
}

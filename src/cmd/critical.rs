//! `critical`: the stationary points of the field, found on a grid and refined on the model.

use std::io::Write;

use anyhow::Result;
use clap::Args;
use vortex_apf_model::critical;

use super::grid::{field_grid, GridArgs};
use super::GlobalArgs;

#[derive(Args)]
pub struct CriticalArgs {
    #[command(flatten)]
    grid: GridArgs,
    /// Print a JSON list of {position, kind, potential, spirals}.
    #[arg(long)]
    json: bool,
}

pub fn run(global: &GlobalArgs, args: CriticalArgs) -> Result<()> {
    let (scene, grid) = field_grid(global, &args.grid)?;
    let points = critical::find(&scene, &grid);
    let mut out = std::io::stdout().lock();
    if args.json {
        serde_json::to_writer_pretty(&mut out, &points)?;
        writeln!(out)?;
        return Ok(());
    }
    writeln!(
        out,
        "scene {}: mode {}, direction {}: {} stationary points",
        scene.name,
        scene.field.mode,
        scene.field.direction,
        points.len()
    )?;
    for p in &points {
        let turning = if p.spirals { ", spiralling" } else { "" };
        writeln!(
            out,
            "{:<8} at ({:.3}, {:.3}), potential {:.6e}{turning}",
            p.kind.name(),
            p.position[0],
            p.position[1],
            p.potential
        )?;
    }
    Ok(())
}

//! `info`, `critical`, `export` and `bench`: the field grid and its evaluators.

use std::io::Write;
use std::path::PathBuf;

use anyhow::Result;
use clap::Args;
use vortex_apf::export::ExportFormat;
use vortex_apf::grid::{self, GridSpec};
use vortex_apf::scene::Scene;
use vortex_apf::{bench, critical, export, gpu};

use super::{load_scene, GlobalArgs, UsageError};

#[derive(Args)]
pub struct InfoArgs {
    /// Print one JSON object.
    #[arg(long)]
    json: bool,
}

#[derive(Args)]
pub struct GridArgs {
    /// Grid size in cells, WxH (a single number for a square grid).
    #[arg(long, default_value = "512x512", value_parser = parse_size)]
    size: (u32, u32),
    /// Visit every obstacle from every cell instead of only the cell's bin (GPU only; for
    /// comparison).
    #[arg(long)]
    all_pairs: bool,
}

#[derive(Args)]
pub struct CriticalArgs {
    #[command(flatten)]
    grid: GridArgs,
    /// Print a JSON list of {position, kind, potential, spirals}.
    #[arg(long)]
    json: bool,
}

#[derive(Args)]
pub struct ExportArgs {
    #[command(flatten)]
    grid: GridArgs,
    /// File to write.
    #[arg(long, value_name = "FILE")]
    out: PathBuf,
    #[arg(long, value_enum, default_value_t = ExportFormat::Npz)]
    format: ExportFormat,
}

#[derive(Args)]
pub struct BenchArgs {
    /// Timed repetitions per measurement (after one warm-up); the median is reported.
    #[arg(long, default_value_t = 3)]
    repetitions: usize,
    /// Only these cases (comma-separated or repeated): paper-2048, random-1k-2048,
    /// random-10k-4096, basins-512. Default: all of them.
    #[arg(long = "case", value_name = "NAME", value_delimiter = ',', value_parser = parse_case)]
    cases: Vec<String>,
    /// Print a JSON list of records.
    #[arg(long)]
    json: bool,
}

fn parse_case(s: &str) -> Result<String, String> {
    if bench::CASE_NAMES.contains(&s) {
        Ok(s.to_string())
    } else {
        Err(format!(
            "unknown case `{s}` (expected one of {})",
            bench::CASE_NAMES.join(", ")
        ))
    }
}

fn parse_size(s: &str) -> Result<(u32, u32), String> {
    GridSpec::parse_size(s).map_err(|e| e.to_string())
}

pub fn run_info(args: InfoArgs) -> Result<()> {
    let ctx = gpu::GpuContext::headless()?;
    let mut out = std::io::stdout().lock();
    if args.json {
        serde_json::to_writer_pretty(&mut out, &ctx.info)?;
        writeln!(out)?;
    } else {
        writeln!(out, "{}", ctx.info)?;
    }
    Ok(())
}

/// The scene's field over its bounds at `--size`, by `--backend`.
fn field_grid(global: &GlobalArgs, args: &GridArgs) -> Result<(Scene, grid::FieldGrid)> {
    let scene = load_scene(global)?;
    let (width, height) = args.size;
    let spec = GridSpec::new(scene.bounds, width, height).map_err(|e| UsageError(e.to_string()))?;
    spec.check_memory().map_err(|e| UsageError(e.to_string()))?;
    let grid = grid::compute_grid(&scene, spec, global.backend, args.all_pairs)?;
    Ok((scene, grid))
}

pub fn run_critical(global: &GlobalArgs, args: CriticalArgs) -> Result<()> {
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

pub fn run_export(global: &GlobalArgs, args: ExportArgs) -> Result<()> {
    vortex_apf::output::check_output_file(&args.out)?;
    let (_, grid) = field_grid(global, &args.grid)?;
    export::export(&grid, &args.out, args.format)?;
    Ok(())
}

pub fn run_bench(global: &GlobalArgs, args: BenchArgs) -> Result<()> {
    let records = bench::run(global.backend, args.repetitions, &args.cases)?;
    let mut out = std::io::stdout().lock();
    if args.json {
        serde_json::to_writer_pretty(&mut out, &records)?;
        writeln!(out)?;
    } else {
        write!(out, "{}", bench::Table(&records))?;
    }
    Ok(())
}

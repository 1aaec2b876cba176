//! `sweep`: the planner study.

use std::path::PathBuf;

use anyhow::Result;
use clap::Args;
use vortex_apf::output::{prepare_output_dir, write_atomic};
use vortex_apf::random_scene::ShapeKind;
use vortex_apf::render;
use vortex_apf::sweep::{self, SweepConfig};

use super::UsageError;

#[derive(Args)]
pub struct SweepArgs {
    /// Random scenes generated for each obstacle count.
    #[arg(long, default_value_t = 100)]
    scenes: usize,
    /// Seed of the study: the same seed gives the same scenes and the same runs.csv.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Obstacle counts to study, comma-separated.
    #[arg(long, value_delimiter = ',', default_value = "5,10,20,40")]
    obstacles: Vec<usize>,
    /// Put one obstacle exactly on the start–goal line in every scene (the SAROG case).
    #[arg(long)]
    aligned: bool,
    /// Obstacle shapes to draw from: points, discs, polygons (comma-separated).
    #[arg(long, value_delimiter = ',', default_value = "points,discs,polygons", value_parser = parse_shape)]
    shapes: Vec<ShapeKind>,
    /// Folder for runs.csv, summary.md and success.png (created if missing).
    #[arg(long, value_name = "DIR")]
    out_dir: PathBuf,
}

fn parse_shape(s: &str) -> Result<ShapeKind, String> {
    ShapeKind::parse(s)
        .ok_or_else(|| format!("unknown shape `{s}` (expected points, discs or polygons)"))
}

pub fn run(args: SweepArgs) -> Result<()> {
    if args.scenes == 0 {
        return Err(UsageError("--scenes must be at least 1".into()).into());
    }
    if args.obstacles.is_empty() || args.shapes.is_empty() {
        return Err(
            UsageError("--obstacles and --shapes need at least one value each".into()).into(),
        );
    }
    prepare_output_dir(&args.out_dir)?;
    let cfg = SweepConfig {
        scenes: args.scenes,
        seed: args.seed,
        obstacle_counts: args.obstacles,
        aligned: args.aligned,
        shapes: args.shapes,
    };
    let total = (cfg.scenes * cfg.obstacle_counts.len()) as u64;
    let bar = indicatif::ProgressBar::new(total).with_style(
        indicatif::ProgressStyle::with_template(
            "{elapsed_precise} [{bar:40}] {pos}/{len} scenes, {eta} left",
        )
        .expect("the progress template is valid")
        .progress_chars("=> "),
    );
    let started = std::time::Instant::now();
    let runs = sweep::run_sweep(&cfg, || bar.inc(1));
    bar.finish_and_clear();
    let cells = sweep::summarise(&cfg, &runs);
    let summary = sweep::summary_markdown(&cfg, &cells);
    write_atomic(
        &args.out_dir.join("runs.csv"),
        sweep::runs_csv(&cfg, &runs).as_bytes(),
    )?;
    write_atomic(&args.out_dir.join("summary.md"), summary.as_bytes())?;
    // The plot needs a GPU adapter; without one the tables are still the study's result.
    match render::render_line_chart(&sweep::success_chart(&cfg, &cells), 1000, 640) {
        Ok(image) => render::write_png_atomic(&image, &args.out_dir.join("success.png"))?,
        Err(e) => eprintln!("warning: success.png not drawn: {e}"),
    }
    outln!(
        "{} scenes x {} variants in {:.1} s; wrote {}",
        total,
        sweep::Variant::ALL.len(),
        started.elapsed().as_secs_f64(),
        args.out_dir.display()
    )?;
    outln!("{:>9}  {:<14} {:>8}", "obstacles", "variant", "success")?;
    for c in &cells {
        outln!(
            "{:>9}  {:<14} {:>7.1}%",
            c.obstacles,
            c.variant.label(),
            100.0 * c.success_rate()
        )?;
    }
    Ok(())
}

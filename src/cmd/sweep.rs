//! `sweep`: the planner study.

use std::path::PathBuf;

use anyhow::Result;
use clap::Args;
use vortex_apf::figures::charts;
use vortex_apf::shard::Shard;
use vortex_apf::shard_file::ShardFile;
use vortex_apf::sweep::{self, SweepConfig, Variant};
use vortex_apf_model::random_scene::ShapeKind;
use vortex_apf_render::output::prepare_output_dir;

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
    /// Folder for runs.csv, summary.md and success.png (created if missing); with --shard, for
    /// the shard's file, shard-K-of-N.json.
    #[arg(long, value_name = "DIR")]
    out_dir: PathBuf,
    /// Run only shard K of N (K from 0; scene i is shard i mod N's) and write its results to
    /// DIR/shard-K-of-N.json, for `vortex-apf merge`. `auto`: the Slurm array task's shard
    /// (SLURM_ARRAY_TASK_ID of SLURM_ARRAY_TASK_COUNT).
    #[arg(long, value_name = "K/N|auto", value_parser = super::parse_shard)]
    shard: Option<Shard>,
    /// Planner variants, comma-separated, each MODE[-DIRECTION][+ESCAPE] (see `vortex-apf
    /// movingai --help`), e.g. conventional,ge-cui,navigation,vortex-auto+guided. Default: the
    /// paper's modes, conventional, vortex-cw, vortex-ccw, vortex-auto, hybrid-auto.
    #[arg(long, value_parser = parse_variant_list)]
    modes: Option<super::VariantList>,
}

fn parse_variant_list(list: &str) -> Result<super::VariantList, String> {
    vortex_apf_model::scene::parse_variant_list(list).map(super::VariantList)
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
        variants: args
            .modes
            .map_or_else(|| Variant::STUDY.to_vec(), |list| list.0),
    };
    let shard = args.shard.unwrap_or(Shard::WHOLE);
    let total = shard.items(sweep::scene_count(&cfg)).count() as u64;
    let bar = indicatif::ProgressBar::new(total).with_style(
        indicatif::ProgressStyle::with_template(
            "{elapsed_precise} [{bar:40}] {pos}/{len} scenes, {eta} left",
        )
        .expect("the progress template is valid")
        .progress_chars("=> "),
    );
    let started = std::time::Instant::now();
    let runs = sweep::run_sweep(&cfg, shard, || bar.inc(1));
    bar.finish_and_clear();
    let seconds = started.elapsed().as_secs_f64();
    if args.shard.is_some() {
        let file = ShardFile::sweep(&cfg, shard, &runs);
        let items = (total as usize, sweep::scene_count(&cfg), "scenes");
        return super::write_shard(
            &args.out_dir,
            shard,
            &file,
            items,
            cfg.variants.len(),
            seconds,
        );
    }
    super::write_study(&args.out_dir, &charts::sweep_files(&cfg, &runs))?;
    outln!(
        "{} scenes x {} variants in {seconds:.1} s; wrote {}",
        total,
        cfg.variants.len(),
        args.out_dir.display()
    )?;
    let cells = sweep::summarise(&cfg, &runs);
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

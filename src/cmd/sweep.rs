//! `sweep`: the planner study.

use std::path::PathBuf;

use anyhow::Result;
use clap::Args;
use vortex_apf::figures::charts;
use vortex_apf::moving::{self, MovingConfig};
use vortex_apf::shard::Shard;
use vortex_apf::shard_file::ShardFile;
use vortex_apf::sweep::{self, SweepConfig, Variant};
use vortex_apf_model::random_scene::ShapeKind;
use vortex_apf_render::output::{prepare_output_dir, write_atomic};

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
    /// Study moving obstacles instead: every obstacle of each scene moves in a random (seeded)
    /// heading at each of these speeds, as multiples of the robot's (comma-separated, e.g.
    /// 0,0.25,0.5,1,1.5). Writes moving.csv and moving.md: per speed and variant, how runs
    /// ended, the closest approach to any body (median, 5th percentile) and the arrival time
    /// over the straight-line time.
    #[arg(
        long,
        value_name = "SPEEDS",
        value_delimiter = ',',
        allow_negative_numbers = true
    )]
    moving: Option<Vec<f64>>,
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
    if let Some(speeds) = &args.moving {
        check_speeds(speeds, args.shard.is_some())?;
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
    if let Some(speeds) = args.moving {
        return run_moving(MovingConfig { sweep: cfg, speeds }, &args.out_dir);
    }
    let shard = args.shard.unwrap_or(Shard::WHOLE);
    let total = shard.items(sweep::scene_count(&cfg)).count() as u64;
    let bar = super::progress::study_bar(total, "scenes");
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

/// `--moving`'s speeds: at least one, each finite and 0 or more; the study runs whole.
fn check_speeds(speeds: &[f64], sharded: bool) -> Result<(), UsageError> {
    if speeds.is_empty() {
        return Err(UsageError("--moving needs at least one speed".into()));
    }
    if let Some(s) = speeds.iter().find(|s| !(s.is_finite() && **s >= 0.0)) {
        return Err(UsageError(format!(
            "--moving {s}: a speed is a finite multiple of the robot's, 0 or more"
        )));
    }
    if sharded {
        return Err(UsageError(
            "--moving runs whole: it does not take --shard".into(),
        ));
    }
    Ok(())
}

/// `sweep --moving`: the study, its two files and its table.
fn run_moving(cfg: MovingConfig, out_dir: &std::path::Path) -> Result<()> {
    let total = sweep::scene_count(&cfg.sweep) as u64;
    let bar = super::progress::study_bar(total, "scenes");
    let started = std::time::Instant::now();
    let runs = moving::run_moving(&cfg, || bar.inc(1));
    bar.finish_and_clear();
    let seconds = started.elapsed().as_secs_f64();
    let cells = moving::summarise_moving(&cfg, &runs);
    let table = moving::moving_markdown(&cfg, &cells);
    write_atomic(
        &out_dir.join("moving.csv"),
        moving::moving_csv(&cfg, &runs).as_bytes(),
    )?;
    write_atomic(&out_dir.join("moving.md"), table.as_bytes())?;
    outln!(
        "{total} scenes x {} speeds x {} variants in {seconds:.1} s; wrote {}",
        cfg.speeds.len(),
        cfg.sweep.variants.len(),
        out_dir.display()
    )?;
    out!("{table}")?;
    Ok(())
}

//! `sweep`: the planner study.

use std::path::{Path, PathBuf};
use std::time::Instant;

use anyhow::Result;
use clap::Args;
use vortex_apf::figures::charts::{self, StudyFiles};
use vortex_apf::moving::{self, MovingConfig};
use vortex_apf::shard::Shard;
use vortex_apf::shard_file::ShardFile;
use vortex_apf::study_robot::StudyRobot;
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
    /// Folder for runs.csv, summary.md and success.png (created if missing); with --moving, for
    /// moving.csv and moving.md; with --shard, for the shard's file, shard-K-of-N.json, alone.
    #[arg(long, value_name = "DIR")]
    out_dir: PathBuf,
    /// Run only shard K of N (K from 0; scene i is shard i mod N's, every speed of it with
    /// --moving) and write its results to DIR/shard-K-of-N.json, for `vortex-apf merge`, which
    /// writes what the unsharded run does. `auto`: the Slurm array task's shard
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
    /// over the straight-line time. With --shard it runs its part of the scenes, and `merge`
    /// of all the parts writes the same two files.
    #[arg(
        long,
        value_name = "SPEEDS",
        value_delimiter = ',',
        allow_negative_numbers = true
    )]
    moving: Option<Vec<f64>>,
    /// With --moving, also study the velocity-aware repulsion (gains.k_v, after Ge & Cui): K
    /// is its gain, a push of K·s·(1/ρ − 1/ρ0) away from a body that the robot closes on at
    /// speed s from ρ away. With K > 0 every variant is run twice on each scene and speed, as
    /// it is and with gains.k_v = K, the second labelled VARIANT+velocity in moving.csv and
    /// moving.md; 0 (the default) runs no twins. Suggested for the random scenes (k_r = 1e5,
    /// ρ0 = 25, robot speed 1): 2000, at which closing at the robot's own speed doubles the
    /// repulsion 7 from a body (the term is K·s·ρ²/k_r of it) and pushes further out than it;
    /// at 10000 the trapped share doubles or more.
    #[arg(long = "k-v", value_name = "K", allow_negative_numbers = true)]
    k_v: Option<f64>,
}

fn parse_variant_list(list: &str) -> Result<super::VariantList, String> {
    vortex_apf_model::scene::parse_variant_list(list).map(super::VariantList)
}

fn parse_shape(s: &str) -> Result<ShapeKind, String> {
    ShapeKind::parse(s)
        .ok_or_else(|| format!("unknown shape `{s}` (expected points, discs or polygons)"))
}

pub fn run(global: &super::GlobalArgs, args: SweepArgs) -> Result<()> {
    let robot = StudyRobot::from_keys(&global.overrides)?;
    if args.scenes == 0 {
        return Err(UsageError("--scenes must be at least 1".into()).into());
    }
    if args.obstacles.is_empty() || args.shapes.is_empty() {
        return Err(
            UsageError("--obstacles and --shapes need at least one value each".into()).into(),
        );
    }
    if let Some(speeds) = &args.moving {
        check_speeds(speeds)?;
    }
    if let Some(k_v) = args.k_v {
        check_k_v(k_v, args.moving.is_some())?;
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
        robot,
    };
    match args.moving {
        Some(speeds) => {
            let k_v = args.k_v.unwrap_or(0.0);
            let cfg = MovingConfig {
                sweep: cfg,
                speeds,
                k_v,
            };
            run_moving(&cfg, args.shard, &args.out_dir)
        }
        None => run_still(&cfg, args.shard, &args.out_dir),
    }
}

/// What one study's part ran: its scenes, of the study's, and how long it took.
struct Ran {
    scenes: usize,
    of: usize,
    seconds: f64,
}

/// Runs `work` on `shard`'s scenes of the sweep `cfg` under a progress bar (`work` ticks it once
/// a scene).
fn run_part<T>(
    cfg: &SweepConfig,
    shard: Shard,
    work: impl FnOnce(&(dyn Fn() + Sync)) -> T,
) -> (T, Ran) {
    let of = sweep::scene_count(cfg);
    let scenes = shard.items(of).count();
    let bar = super::progress::study_bar(scenes as u64, "scenes");
    let started = Instant::now();
    let result = work(&|| bar.inc(1));
    bar.finish_and_clear();
    let seconds = started.elapsed().as_secs_f64();
    (
        result,
        Ran {
            scenes,
            of,
            seconds,
        },
    )
}

/// Writes what a part of the study ran and says so: with `shard`, its shard file (`file`);
/// without, the study's files (`files`), which it returns for the caller's table.
fn write_results(
    out_dir: &Path,
    (shard, ran, each): (Option<Shard>, &Ran, &str),
    file: impl FnOnce(Shard) -> ShardFile,
    files: impl FnOnce() -> StudyFiles,
) -> Result<Option<StudyFiles>> {
    if let Some(shard) = shard {
        let items = (ran.scenes, ran.of, "scenes");
        super::write_shard(out_dir, shard, &file(shard), items, each, ran.seconds)?;
        return Ok(None);
    }
    let files = files();
    super::write_study(out_dir, &files)?;
    outln!(
        "{} scenes x {each} in {:.1} s; wrote {}",
        ran.scenes,
        ran.seconds,
        out_dir.display()
    )?;
    Ok(Some(files))
}

/// `sweep`: the study of still scenes, its files and its table, or with `shard` its shard file.
fn run_still(cfg: &SweepConfig, shard: Option<Shard>, out_dir: &Path) -> Result<()> {
    let part = shard.unwrap_or(Shard::WHOLE);
    let (runs, ran) = run_part(cfg, part, |tick| sweep::run_sweep(cfg, part, tick));
    let each = format!("{} variants", cfg.variants.len());
    let written = write_results(
        out_dir,
        (shard, &ran, &each),
        |shard| ShardFile::sweep(cfg, shard, &runs),
        || charts::sweep_files(cfg, &runs),
    )?;
    if written.is_none() {
        return Ok(());
    }
    let cells = sweep::summarise(cfg, &runs);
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

/// `--moving`'s speeds: at least one, each finite and 0 or more.
fn check_speeds(speeds: &[f64]) -> Result<(), UsageError> {
    if speeds.is_empty() {
        return Err(UsageError("--moving needs at least one speed".into()));
    }
    if let Some(s) = speeds.iter().find(|s| !(s.is_finite() && **s >= 0.0)) {
        return Err(UsageError(format!(
            "--moving {s}: a speed is a finite multiple of the robot's, 0 or more"
        )));
    }
    Ok(())
}

/// `--k-v`: with `--moving` only, finite and 0 or more.
fn check_k_v(k_v: f64, moving: bool) -> Result<(), UsageError> {
    if !moving {
        return Err(UsageError(
            "--k-v is the velocity-aware gain of the moving study: it needs --moving SPEEDS".into(),
        ));
    }
    if !(k_v.is_finite() && k_v >= 0.0) {
        return Err(UsageError(format!(
            "--k-v {k_v}: the velocity-aware gain is a finite number, 0 or more"
        )));
    }
    Ok(())
}

/// `sweep --moving`: the study, its two files and its table, or with `shard` its shard file
/// (which `merge` turns into the same two files).
fn run_moving(cfg: &MovingConfig, shard: Option<Shard>, out_dir: &Path) -> Result<()> {
    let part = shard.unwrap_or(Shard::WHOLE);
    let (runs, ran) = run_part(&cfg.sweep, part, |tick| moving::run_moving(cfg, part, tick));
    let mut each = format!(
        "{} speeds x {} variants",
        cfg.speeds.len(),
        cfg.sweep.variants.len()
    );
    if cfg.k_v > 0.0 {
        each += &format!(" x 2 (plain, +velocity with k_v = {})", cfg.k_v);
    }
    let written = write_results(
        out_dir,
        (shard, &ran, &each),
        |shard| ShardFile::moving(cfg, shard, &runs),
        || charts::moving_files(cfg, &runs),
    )?;
    if let Some(files) = written {
        out!("{}", files.text("moving.md").unwrap_or_default())?;
    }
    Ok(())
}

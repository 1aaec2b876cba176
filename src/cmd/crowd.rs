//! `crowd`: several robots in one scene, the potential field's variants beside ORCA.

use std::path::PathBuf;
use std::time::Instant;

use anyhow::Result;
use clap::Args;
use vortex_apf::crowd::{self, CrowdConfig, CrowdVariant, Kind};
use vortex_apf::figures::charts;
use vortex_apf::shard::Shard;
use vortex_apf::shard_file::ShardFile;
use vortex_apf_render::output::prepare_output_dir;

use super::UsageError;

#[derive(Args)]
pub struct CrowdArgs {
    /// Robot counts, comma-separated (at least 2 each, even for the swaps). A circle's radius
    /// grows with the count so neighbouring starts stay three robot radii apart (150 at least);
    /// a swap's box side is 80·√N (300 at least).
    #[arg(long, value_delimiter = ',', default_value = "2,4,8,16,32,64,128")]
    counts: Vec<usize>,
    /// Scenes per kind and count: seeded random swaps, or the circle turned by a seeded angle.
    #[arg(long, default_value_t = 3)]
    seeds: usize,
    /// Seed of the study: the same seed gives the same scenes and the same crowd.csv.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Scene kinds, comma-separated: circle (antipodal: each robot bound for the point
    /// opposite), swap (random points in a box, in pairs that exchange places),
    /// swap-obstacles (a swap with a few static discs clear of every start and goal).
    #[arg(long, value_delimiter = ',', default_value = "circle,swap,swap-obstacles", value_parser = Kind::parse)]
    kinds: Vec<Kind>,
    /// Variants, comma-separated: MODE[-DIRECTION] of the planner's grammar (conventional,
    /// vortex-cw, vortex-auto, hybrid-auto, ge-cui, …; no escape), `velocity-aware`
    /// (vortex-auto with the velocity-aware repulsion, gains.k_v = 250) and `orca` (optimal
    /// reciprocal collision avoidance through dodgy_2d, RVO2's Circle settings scaled to the
    /// robots: neighbour distance 100, 10 neighbours, time horizon 6.67 s).
    #[arg(
        long,
        default_value = "conventional,vortex-cw,vortex-auto,hybrid-auto,velocity-aware,orca",
        value_parser = parse_variants
    )]
    variants: Variants,
    /// Folder for crowd.csv, crowd-summary.json, crowd.md and crowd.png (created if missing);
    /// with --shard, for the shard's file, shard-K-of-N.json, alone.
    #[arg(long, visible_alias = "out", value_name = "DIR")]
    out_dir: PathBuf,
    /// Run only shard K of N (K from 0; scene i is shard i mod N's) and write its results to
    /// DIR/shard-K-of-N.json, for `vortex-apf merge`, which writes what the unsharded run
    /// does. `auto`: the Slurm array task's shard.
    #[arg(long, value_name = "K/N|auto", value_parser = super::parse_shard)]
    shard: Option<Shard>,
}

/// `--variants`, one value (clap would read a bare `Vec` as a list of values of its own).
#[derive(Debug, Clone)]
struct Variants(Vec<CrowdVariant>);

fn parse_variants(list: &str) -> Result<Variants, String> {
    crowd::parse_variants(list).map(Variants)
}

pub fn run(global: &super::GlobalArgs, args: CrowdArgs) -> Result<()> {
    super::refuse_scene_keys(global, "crowd")?;
    let cfg = CrowdConfig {
        kinds: args.kinds,
        counts: args.counts,
        seeds: args.seeds,
        seed: args.seed,
        variants: args.variants.0,
    };
    cfg.check().map_err(UsageError)?;
    prepare_output_dir(&args.out_dir)?;
    let part = args.shard.unwrap_or(Shard::WHOLE);
    let total = cfg.scene_count();
    let scenes = part.items(total).count();
    let bar = super::progress::study_bar(scenes as u64, "scenes");
    let started = Instant::now();
    let runs = crowd::run_crowd(&cfg, part, || bar.inc(1));
    bar.finish_and_clear();
    let seconds = started.elapsed().as_secs_f64();
    let each = format!("{} variants", cfg.variants.len());
    if let Some(shard) = args.shard {
        let file = ShardFile::crowd(&cfg, shard, &runs);
        let items = (scenes, total, "scenes");
        return super::write_shard(&args.out_dir, shard, &file, items, &each, seconds);
    }
    let files = charts::crowd_files(&cfg, &runs);
    super::write_study(&args.out_dir, &files)?;
    out!("{}", files.text("crowd.md").unwrap_or_default())?;
    outln!(
        "\n{scenes} scenes x {each} in {seconds:.1} s; wrote {}",
        args.out_dir.display()
    )?;
    Ok(())
}

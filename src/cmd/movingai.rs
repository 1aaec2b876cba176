//! `movingai`: the planner variants on a Moving AI benchmark map and its scenarios.

use std::num::NonZeroUsize;
use std::path::PathBuf;
use std::time::Instant;

use anyhow::Result;
use clap::Args;
use vortex_apf::benchmark::{self, MovingaiInputs, Summary};
use vortex_apf::figures::charts;
use vortex_apf::shard::Shard;
use vortex_apf::shard_file::{ShardFile, Study};
use vortex_apf::sweep::Variant;
use vortex_apf_model::Outcome;
use vortex_apf_render::output::prepare_output_dir;

use super::{GlobalArgs, UsageError};

#[derive(Args)]
pub struct MovingaiArgs {
    /// The benchmark map (`.map`).
    map: PathBuf,
    /// Its scenarios (`.scen`), planned in file order.
    scen: PathBuf,
    /// Planner variants to run, comma-separated, each MODE[-DIRECTION][+ESCAPE]: MODE one of
    /// conventional, vortex, hybrid, ge-cui, navigation, harmonic; DIRECTION cw, ccw or auto, which vortex
    /// and hybrid need and the others refuse; ESCAPE random-walk or guided. E.g.
    /// conventional,vortex-cw,ge-cui,conventional+random-walk,vortex-auto+guided. Default: the
    /// paper's modes, conventional, vortex-cw, vortex-ccw, vortex-auto, hybrid-auto.
    /// `navigation` is refused: it is defined on sphere worlds, not maps.
    #[arg(long, value_parser = parse_variant_list)]
    modes: Option<super::VariantList>,
    /// Run only the first N scenarios of the file.
    #[arg(long, value_name = "N")]
    limit: Option<usize>,
    /// Print the summary as one JSON object instead of tables.
    #[arg(long)]
    json: bool,
    /// Folder for runs.csv, summary.md and success.png (created if missing); with --shard, for
    /// the shard's file, shard-K-of-N.json.
    #[arg(long, value_name = "DIR")]
    out_dir: Option<PathBuf>,
    /// Run only shard K of N (K from 0; scenario i is shard i mod N's) and write its results to
    /// DIR/shard-K-of-N.json, for `vortex-apf merge` (needs --out-dir). `auto`: the Slurm array
    /// task's shard (SLURM_ARRAY_TASK_ID of SLURM_ARRAY_TASK_COUNT).
    #[arg(long, value_name = "K/N|auto", value_parser = super::parse_shard, conflicts_with = "json")]
    shard: Option<Shard>,
}

fn parse_variant_list(list: &str) -> Result<super::VariantList, String> {
    vortex_apf_model::scene::parse_variant_list(list).map(super::VariantList)
}

/// The study's inputs, everything checked before any work starts or any file is written.
fn inputs(
    global: &GlobalArgs,
    args: &MovingaiArgs,
    variants: &[Variant],
) -> Result<MovingaiInputs> {
    let limit = match args.limit {
        Some(0) => return Err(UsageError("--limit must be at least 1".into()).into()),
        n => n.and_then(NonZeroUsize::new),
    };
    if args.shard.is_some() && args.out_dir.is_none() {
        return Err(UsageError(
            "--shard needs --out-dir DIR, the folder its shard-K-of-N.json goes to".into(),
        )
        .into());
    }
    let overrides = &global.overrides;
    Ok(MovingaiInputs::load(
        &args.map, &args.scen, limit, overrides, variants,
    )?)
}

pub fn run(global: &GlobalArgs, args: MovingaiArgs) -> Result<()> {
    let variants = args
        .modes
        .clone()
        .map_or_else(|| Variant::STUDY.to_vec(), |list| list.0);
    let inputs = inputs(global, &args, &variants)?;
    if let Some(dir) = &args.out_dir {
        prepare_output_dir(dir)?;
    }
    let shard = args.shard.unwrap_or(Shard::WHOLE);
    let count = shard.items(inputs.scenarios.len()).count();
    let bar = super::progress::study_bar(count as u64, "scenarios");
    let started = Instant::now();
    let results =
        benchmark::run_benchmark(&inputs.scene, &inputs.scenarios, &variants, shard, || {
            bar.inc(1)
        })?;
    bar.finish_and_clear();
    let seconds = started.elapsed().as_secs_f64();
    let (map, scen) = (
        args.map.display().to_string(),
        args.scen.display().to_string(),
    );
    if let (Some(dir), Some(shard)) = (&args.out_dir, args.shard) {
        let study = Study::movingai(
            (&map, &inputs.map_text),
            (&scen, &inputs.scen_text),
            inputs.scenarios.len(),
            &variants,
            &inputs.scene,
        );
        let file = ShardFile::movingai(study, shard, &results);
        let items = (count, inputs.scenarios.len(), "scenarios");
        let each = format!("{} variants", variants.len());
        return super::write_shard(dir, shard, &file, items, &each, seconds);
    }
    let summary = benchmark::summarise(&map, &scen, &results, &variants);
    if let Some(dir) = &args.out_dir {
        super::write_study(dir, &charts::movingai_files(&summary, &results))?;
    }
    let times = benchmark::mean_plan_ms(&results, variants.len());
    if args.json {
        outln!("{}", benchmark::summary_json(&summary, Some(&times)))?;
    } else {
        print_tables(&summary, variants.len(), seconds)?;
        let listed: Vec<String> = variants
            .iter()
            .zip(&times)
            .map(|(v, ms)| format!("{} {ms:.2}", v.label()))
            .collect();
        outln!("mean time per plan (ms): {}", listed.join(", "))?;
        if let Some(dir) = &args.out_dir {
            outln!("wrote {}", dir.display())?;
        }
    }
    Ok(())
}

fn print_tables(summary: &Summary, variants: usize, seconds: f64) -> std::io::Result<()> {
    outln!(
        "{}: {} scenarios x {} variants in {seconds:.1} s; A* matches {} of {} optimal lengths",
        summary.map,
        summary.scenarios,
        variants,
        summary.astar.matched,
        summary.scenarios
    )?;
    outln!(
        "{:<14} {:>8} {:>8} {:>9} {:>10} {:>11} {:>13}",
        "variant",
        "reached",
        "trapped",
        "collided",
        "iter limit",
        "unreachable",
        "median ratio"
    )?;
    let ratio = |v: Option<f64>| v.map_or("–".to_string(), |x| format!("{x:.3}"));
    for v in &summary.variants {
        let pct = |o: Outcome| format!("{:.1}%", 100.0 * v.all.share(o));
        outln!(
            "{:<14} {:>8} {:>8} {:>9} {:>10} {:>11} {:>13}",
            v.variant.label(),
            pct(Outcome::Reached),
            pct(Outcome::Trapped),
            pct(Outcome::Collided),
            pct(Outcome::IterationLimit),
            pct(Outcome::Unreachable),
            ratio(v.all.median_length_ratio)
        )?;
    }
    outln!("\nreached per bucket:")?;
    out!("{:>6}", "bucket")?;
    for v in &summary.variants {
        out!(" {:>13}", v.variant.label())?;
    }
    outln!()?;
    for (k, bucket) in summary.buckets().into_iter().enumerate() {
        out!("{bucket:>6}")?;
        for v in &summary.variants {
            out!(" {:>12.0}%", 100.0 * v.buckets[k].1.reached())?;
        }
        outln!()?;
    }
    Ok(())
}

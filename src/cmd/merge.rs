//! `merge`: the shards of one `sweep`, `sweep --moving`, `movingai` or `crowd` study, put back
//! together.

use std::path::PathBuf;
use std::time::Instant;

use anyhow::Result;
use clap::Args;
use vortex_apf::figures::charts;
use vortex_apf::shard_file;
use vortex_apf_render::output::prepare_output_dir;

#[derive(Args)]
pub struct MergeArgs {
    /// The folder the shards wrote to (`--shard K/N --out-dir DIR`): every shard-K-of-N.json in
    /// it is read, and all of them must be the shards of one study.
    dir: PathBuf,
    /// Folder for what the study writes when it runs unsharded (created if missing): runs.csv,
    /// summary.md and success.png, for `sweep --moving` moving.csv and moving.md, for `crowd`
    /// crowd.csv, crowd-summary.json, crowd.md and crowd.png.
    #[arg(long, value_name = "OUT")]
    out_dir: PathBuf,
}

pub fn run(args: MergeArgs) -> Result<()> {
    let started = Instant::now();
    // Every shard is read and checked before the output folder is touched.
    let shards = shard_file::read_shards(&args.dir)?;
    let merged = shard_file::merge(&args.dir, &shards)?;
    prepare_output_dir(&args.out_dir)?;
    super::write_study(&args.out_dir, &charts::merged_files(&merged))?;
    let (command, items, what) = merged.describe();
    let parts = match shards.len() {
        1 => "the one shard".to_string(),
        n => format!("{n} shards"),
    };
    outln!(
        "merged {parts} of a {command} study ({items} {what}) in {:.1} s; wrote {}",
        started.elapsed().as_secs_f64(),
        args.out_dir.display()
    )?;
    Ok(())
}

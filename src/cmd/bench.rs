//! `bench`: the field evaluators timed side by side.

use std::io::Write;

use anyhow::Result;
use clap::Args;
use vortex_apf::bench;

use super::{open_evaluator, GlobalArgs};

#[derive(Args)]
pub struct BenchArgs {
    /// Timed repetitions per measurement (after one warm-up); the median is reported.
    #[arg(long, default_value_t = 3)]
    repetitions: usize,
    /// Only these cases (comma-separated or repeated): paper-2048, random-1k-2048,
    /// random-10k-4096, tb3-map-1536, map-4096, basins-512. Default: all of them.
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

pub fn run(global: &GlobalArgs, args: BenchArgs) -> Result<()> {
    let records = bench::run(&open_evaluator(global)?, args.repetitions, &args.cases)?;
    let mut out = std::io::stdout().lock();
    if args.json {
        serde_json::to_writer_pretty(&mut out, &records)?;
        writeln!(out)?;
    } else {
        write!(out, "{}", bench::Table(&records))?;
    }
    Ok(())
}

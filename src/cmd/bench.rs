//! `bench`: the field evaluators, basin maps and swarms timed side by side.

use std::io::Write;

use anyhow::Result;
use clap::Args;
use vortex_apf::bench;
use vortex_apf::bench::harmonic as bench_harmonic;

use super::{open_evaluator, GlobalArgs};

#[derive(Args)]
pub struct BenchArgs {
    /// Timed repetitions per measurement (after one warm-up); the median is reported.
    #[arg(long, default_value_t = 3)]
    repetitions: usize,
    /// Only these cases (comma-separated or repeated): paper-2048, random-1k-2048,
    /// random-10k-4096, tb3-map-1536, map-4096, basins-512, swarm-1000, swarm-10000,
    /// swarm-100000, swarm-1000000. Default: all of them.
    #[arg(long = "case", value_name = "NAME", value_delimiter = ',', value_parser = parse_case)]
    cases: Vec<String>,
    /// Print a JSON list of records.
    #[arg(long)]
    json: bool,
    /// Time the harmonic solve instead: a maze-like map at 256², 512², 1024² and 2048² (or the
    /// sides of --sides), by the f64 CPU reference, the GPU kernel (with `--backend gpu`, or
    /// `auto` on a hardware adapter) and the NumPy solver tests/bench/harmonic_numpy.py.
    #[arg(long)]
    harmonic: bool,
    /// With --harmonic: the sides to solve at (comma-separated).
    #[arg(long, value_delimiter = ',', requires = "harmonic")]
    sides: Vec<u32>,
    /// With --harmonic: the NumPy solver script, or `none` to leave it out.
    #[arg(
        long,
        default_value = "tests/bench/harmonic_numpy.py",
        requires = "harmonic"
    )]
    numpy: String,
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
    if args.harmonic {
        return run_harmonic(global, &args);
    }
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

fn run_harmonic(global: &GlobalArgs, args: &BenchArgs) -> Result<()> {
    let evaluator = open_evaluator(global)?;
    let sides = if args.sides.is_empty() {
        bench_harmonic::SIDES.to_vec()
    } else {
        args.sides.clone()
    };
    let numpy = (args.numpy != "none").then(|| std::path::Path::new(&args.numpy));
    let records =
        bench_harmonic::run(evaluator.gpu(), &sides, numpy).map_err(anyhow::Error::msg)?;
    let mut out = std::io::stdout().lock();
    if args.json {
        serde_json::to_writer_pretty(&mut out, &records)?;
        writeln!(out)?;
    } else {
        write!(out, "{}", bench_harmonic::table(&records))?;
    }
    Ok(())
}

//! `info`: the GPU adapter, backend, driver and the limits that matter.

use std::io::Write;

use anyhow::Result;
use clap::Args;
use vortex_apf::gpu;

#[derive(Args)]
pub struct InfoArgs {
    /// Print one JSON object.
    #[arg(long)]
    json: bool,
}

pub fn run(args: InfoArgs) -> Result<()> {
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

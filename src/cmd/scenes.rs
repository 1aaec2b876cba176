//! `scenes`: list the built-in scenes, or print one as TOML.

use std::io::Write;

use anyhow::Result;
use clap::Args;
use vortex_apf_model::scene;

#[derive(Args)]
pub struct ScenesArgs {
    /// Print this built-in scene as TOML (readable back with `--scene FILE`).
    #[arg(long, value_name = "NAME")]
    show: Option<String>,
}

pub fn run(args: ScenesArgs) -> Result<()> {
    let mut out = std::io::stdout().lock();
    match args.show {
        Some(name) => write!(out, "{}", scene::builtin_text(&name)?)?,
        None => {
            for (name, text) in scene::BUILTIN_SCENES {
                let summary = text
                    .lines()
                    .next()
                    .and_then(|l| l.strip_prefix('#'))
                    .unwrap_or("")
                    .trim();
                writeln!(out, "{name:<12} {summary}")?;
            }
        }
    }
    Ok(())
}

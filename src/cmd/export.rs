//! `export`: the field grid to .npz (NumPy) or CSV.

use std::path::PathBuf;

use anyhow::Result;
use clap::builder::{PossibleValuesParser, TypedValueParser};
use clap::Args;
use vortex_apf::export::{self, ExportFormat};

use super::grid::{field_grid, GridArgs};
use super::GlobalArgs;

#[derive(Args)]
pub struct ExportArgs {
    #[command(flatten)]
    grid: GridArgs,
    /// File to write.
    #[arg(long, value_name = "FILE")]
    out: PathBuf,
    /// npz (NumPy) or csv.
    #[arg(long, default_value = "npz", value_parser = format_parser())]
    format: ExportFormat,
}

fn format_parser() -> impl TypedValueParser<Value = ExportFormat> {
    PossibleValuesParser::new(ExportFormat::ALL.map(ExportFormat::name)).map(|name| {
        ExportFormat::ALL
            .into_iter()
            .find(|f| f.name() == name)
            .expect("clap checked the name")
    })
}

pub fn run(global: &GlobalArgs, args: ExportArgs) -> Result<()> {
    vortex_apf::output::check_output_file(&args.out)?;
    let (_, grid) = field_grid(global, &args.grid)?;
    export::export(&grid, &args.out, args.format)?;
    Ok(())
}

//! `export`: the field grid to .npz (NumPy) or CSV, streamed a band of rows at a time.

use std::path::PathBuf;
use std::time::Instant;

use anyhow::Result;
use clap::builder::{PossibleValuesParser, TypedValueParser};
use clap::Args;
use vortex_apf::export::{Export, ExportFormat};
use vortex_apf_render::output;

use super::grid::GridArgs;
use super::{load_snapshot, open_evaluator, GlobalArgs};

#[derive(Args)]
pub struct ExportArgs {
    #[command(flatten)]
    grid: GridArgs,
    /// File to write (replaced atomically; its folder must exist).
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
    let started = Instant::now();
    // Every limit before any work: the size, the scene, the folder, the file's size on disk.
    let scene = load_snapshot(global)?;
    super::refuse_swarm(global, &scene, "export")?;
    let spec = args.grid.spec(&scene)?;
    output::check_output_file(&args.out)?;
    let export = Export::new(&scene, spec, args.format, &args.out)?;

    let evaluator = open_evaluator(global)?;
    remove_temporaries_on_interrupt();
    let kernel = args.grid.kernel();
    export.write(&mut |band| evaluator.field_by(&scene, band, kernel))?;

    let on = match evaluator.gpu() {
        Some(gpu) => format!("{} ({})", gpu.ctx.info.name, gpu.ctx.info.backend),
        None => "the CPU".to_string(),
    };
    let peak = vortex_apf_model::memory::peak_resident()
        .map(|b| format!(", peak memory {} MiB", b >> 20))
        .unwrap_or_default();
    eprintln!(
        "wrote {} ({}x{} cells, {}) in {:.2} s on {on}{peak}",
        args.out.display(),
        spec.width,
        spec.height,
        size_text(std::fs::metadata(&args.out).map_or(0, |m| m.len())),
        started.elapsed().as_secs_f64(),
    );
    Ok(())
}

/// `1234 bytes`, `56 KiB`, `789 MiB`: whole units, rounded down.
fn size_text(bytes: u64) -> String {
    match bytes {
        0..1024 => format!("{bytes} bytes"),
        1024..0x10_0000 => format!("{} KiB", bytes >> 10),
        _ => format!("{} MiB", bytes >> 20),
    }
}

/// Ctrl-C (or SIGTERM, SIGHUP) while the file is written removes its temporary and exits with
/// 130, as a shell reports an interrupted command: an interrupted export leaves nothing behind.
fn remove_temporaries_on_interrupt() {
    // Fails only if a handler is already set, which then does the same.
    let _ = ctrlc::set_handler(|| {
        output::remove_temporaries();
        std::process::exit(130);
    });
}

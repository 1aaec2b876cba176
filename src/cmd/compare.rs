//! `compare`: two images compared perceptually (NVIDIA FLIP).

use std::path::PathBuf;

use anyhow::Result;
use clap::Args;
use vortex_apf_render::png::{check_output_path, read_image};
use vortex_apf_render::{compare_images, write_png_atomic, RenderError};

#[derive(Debug, Clone, Args)]
pub struct CompareArgs {
    /// The reference image.
    pub reference: PathBuf,
    /// The image to check against it.
    pub test: PathBuf,
    /// Largest mean FLIP error (0..1) still counted as a match.
    #[arg(long, default_value_t = 0.01)]
    pub threshold: f32,
    /// Also write the error map (FLIP's magma colours) to this PNG.
    #[arg(long, value_name = "FILE")]
    pub diff: Option<PathBuf>,
}

/// Exit 0 within the threshold; an error (exit 1) when the images differ by more.
pub fn run(args: CompareArgs) -> Result<()> {
    if !(0.0..=1.0).contains(&args.threshold) {
        return Err(RenderError::BadInput(format!(
            "--threshold {} must be between 0 and 1",
            args.threshold
        ))
        .into());
    }
    if let Some(diff) = &args.diff {
        check_output_path(diff)?;
    }
    let reference = read_image(&args.reference)?;
    let test = read_image(&args.test)?;
    let comparison = compare_images(&reference, &test)?;
    if let Some(diff) = &args.diff {
        write_png_atomic(&comparison.diff, diff)?;
    }
    let within = comparison.mean <= args.threshold;
    outln!(
        "FLIP mean {:.5} (threshold {}), {:.3}% of pixels visibly different: {}",
        comparison.mean,
        args.threshold,
        100.0 * comparison.visible_fraction,
        if within { "match" } else { "differ" }
    )?;
    if !within {
        anyhow::bail!("the images differ by more than the threshold");
    }
    Ok(())
}

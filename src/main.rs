//! The `vortex-apf` command line: parse arguments, dispatch to [`cmd`], map errors to exit
//! statuses.

mod cmd;

use std::process::ExitCode;

use anyhow::Result;
use clap::{Parser, Subcommand};

use cmd::{field, plan, sweep, view, GlobalArgs, UsageError};
use vortex_apf::output::OutputError;
use vortex_apf::render::RenderError;
use vortex_apf::scene::SceneError;
use vortex_apf::viewer::app::ViewerError;
use vortex_apf::viewer::script::ScriptError;
use vortex_apf::{cli_basins, cli_render};

#[derive(Parser)]
#[command(
    name = "vortex-apf",
    version,
    about = "Plan robot paths with artificial potential fields (conventional and vortex) and look at the fields",
    after_help = "Exit status: 0 success, 1 runtime failure, 2 bad usage or bad input."
)]
struct Cli {
    #[command(flatten)]
    global: GlobalArgs,
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Trace a path from start to goal and report how it ended.
    Plan(plan::PlanArgs),
    /// List the built-in scenes, or print one as TOML.
    Scenes(plan::ScenesArgs),
    /// Plan seeded random scenes with every mode and direction and compare them with A*.
    Sweep(sweep::SweepArgs),
    /// Print the GPU adapter, backend, driver and the limits that matter.
    Info(field::InfoArgs),
    /// List the stationary points of the field (minima, saddles, maxima).
    Critical(field::CriticalArgs),
    /// Write the field grid to .npz (NumPy) or CSV.
    Export(field::ExportArgs),
    /// Time the field evaluators (GPU binned, GPU all-pairs, CPU) on three fixed cases.
    Bench(field::BenchArgs),
    /// Draw the field, the obstacles and the planner's paths as a PNG figure (on the GPU).
    Render(cli_render::RenderArgs),
    /// Draw the paper's figures 1–8 and a comparison of every planner as PNGs (and, with
    /// `--report`, a self-contained report.html).
    Figures(vortex_apf::figures::FiguresArgs),
    /// Compare two images perceptually (NVIDIA FLIP): exit 0 within the threshold, 1 if not.
    Compare(cli_render::CompareArgs),
    /// Open an interactive window on the field; drag start, goal and obstacles to replan live.
    View(view::ViewArgs),
    /// Start a robot in every cell and map where each mode reaches the goal, gets trapped,
    /// orbits or collides.
    Basins(cli_basins::BasinsArgs),
}

fn main() -> ExitCode {
    quiet_mesa_runtime_dir_warning();
    let cli = Cli::parse();
    match run(cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(err) => {
            eprintln!("error: {err:#}");
            ExitCode::from(exit_code(&err))
        }
    }
}

/// Mesa prints "error: XDG_RUNTIME_DIR is invalid or not set" on every device it opens when the
/// variable is missing (containers, CI, ssh). That line reads like one of ours, so give Mesa a
/// private folder of its own before any GPU work starts.
#[cfg(unix)]
fn quiet_mesa_runtime_dir_warning() {
    if std::env::var_os("XDG_RUNTIME_DIR").is_some() {
        return;
    }
    let dir = std::env::temp_dir().join(format!("vortex-apf-runtime-{}", whoami_uid()));
    let private = std::fs::create_dir_all(&dir).is_ok() && {
        use std::os::unix::fs::PermissionsExt;
        std::fs::set_permissions(&dir, std::fs::Permissions::from_mode(0o700)).is_ok()
    };
    if private {
        // Still single-threaded: nothing else reads the environment yet.
        std::env::set_var("XDG_RUNTIME_DIR", dir);
    }
}

#[cfg(not(unix))]
fn quiet_mesa_runtime_dir_warning() {}

/// The real user id, from /proc (no libc dependency for one number).
#[cfg(unix)]
fn whoami_uid() -> String {
    std::fs::read_to_string("/proc/self/status")
        .ok()
        .and_then(|s| {
            s.lines()
                .find(|l| l.starts_with("Uid:"))
                .and_then(|l| l.split_whitespace().nth(1))
                .map(str::to_string)
        })
        .unwrap_or_else(|| "user".into())
}

/// 2 for anything the user can fix in their input, 1 for failures at run time.
fn exit_code(err: &anyhow::Error) -> u8 {
    if err.is::<SceneError>()
        || err.is::<UsageError>()
        || err.is::<ScriptError>()
        || err
            .downcast_ref::<ViewerError>()
            .is_some_and(ViewerError::is_bad_input)
        || err.is::<OutputError>()
        || err
            .downcast_ref::<RenderError>()
            .is_some_and(RenderError::is_bad_input)
    {
        2
    } else {
        1
    }
}

fn run(cli: Cli) -> Result<()> {
    match cli.command {
        Command::Plan(args) => plan::run_plan(&cli.global, args),
        Command::Scenes(args) => plan::run_scenes(args),
        Command::Sweep(args) => sweep::run_sweep(args),
        Command::View(args) => view::run_view(&cli.global, args),
        Command::Basins(args) => {
            cli_basins::run_basins(&cmd::load_scene(&cli.global)?, cli.global.backend, &args)
        }
        Command::Info(args) => field::run_info(args),
        Command::Critical(args) => field::run_critical(&cli.global, args),
        Command::Export(args) => field::run_export(&cli.global, args),
        Command::Bench(args) => field::run_bench(&cli.global, args),
        Command::Render(args) => {
            cli_render::run_render(&cmd::load_scene(&cli.global)?, cli.global.backend, &args)
        }
        Command::Figures(args) => vortex_apf::figures::run_figures(
            &cmd::load_scene(&cli.global)?,
            cli.global.backend,
            &args,
        ),
        Command::Compare(args) => match cli_render::run_compare(&args)? {
            true => Ok(()),
            false => Err(anyhow::anyhow!(
                "the images differ by more than the threshold"
            )),
        },
    }
}

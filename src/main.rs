//! The `vortex-apf` command line: parse arguments, dispatch to [`cmd`], map errors to exit
//! statuses.

mod cmd;

use std::process::ExitCode;

use anyhow::Result;
use clap::{Parser, Subcommand};

use cmd::{
    animate, basins, bench, compare, critical, crowd, export, figures, info, merge, movingai, plan,
    render, scenes, sweep, traps, view, GlobalArgs, UsageError,
};
use vortex_apf::benchmark::InputError;
use vortex_apf::export::ExportError;
use vortex_apf::shard_file::MergeError;
use vortex_apf::window::ViewerError;
use vortex_apf_model::map::MapError;
use vortex_apf_model::scene::SceneError;
use vortex_apf_render::output::OutputError;
use vortex_apf_render::RenderError;
use vortex_apf_viewer::script::ScriptError;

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
    /// Trace a path from start to goal and report how it ended. A scene with several robots
    /// ([[robots]]) plans them all together, as written and with plain repulsion for every robot
    /// (or once, every robot in --mode).
    Plan(plan::PlanArgs),
    /// List the built-in scenes, or print one as TOML.
    Scenes(scenes::ScenesArgs),
    /// Plan seeded random scenes with every mode and direction and compare them with A*.
    ///
    /// `--set robot.KEY=VALUE` (only robot keys) puts that robot in every scene generated, e.g.
    /// `--set robot.model=unicycle --set robot.radius=2`.
    Sweep(sweep::SweepArgs),
    /// Print the GPU adapter, backend, driver and the limits that matter.
    Info(info::InfoArgs),
    /// List the stationary points of the field (minima, saddles, maxima).
    Critical(critical::CriticalArgs),
    /// Write the field grid to .npz (NumPy) or CSV.
    Export(export::ExportArgs),
    /// Time the field evaluators (GPU binned, GPU all-pairs, CPU) on fixed scenes (the paper's,
    /// random points, two maps), and the basin map and swarms of robots on the GPU and the CPU.
    Bench(bench::BenchArgs),
    /// Draw the field, the obstacles and the planner's paths as a PNG figure (on the GPU).
    Render(render::RenderArgs),
    /// Animate every mode's robot moving along its path (and tracers carried by the field) over
    /// the field, as an animated GIF or PNG.
    Animate(animate::AnimateArgs),
    /// Draw the paper's figures 1–8, a comparison of every planner, basin maps, a real map and
    /// the remedies side by side as PNGs (and, with `--report`, a self-contained report.html).
    Figures(figures::FiguresArgs),
    /// Compare two images perceptually (NVIDIA FLIP): exit 0 within the threshold, 1 if not.
    Compare(compare::CompareArgs),
    /// Open an interactive window on the field; drag start, goal and obstacles to replan live.
    View(view::ViewArgs),
    /// Start a robot in every cell and map where each mode reaches the goal, gets trapped,
    /// orbits or collides.
    ///
    /// On a map, cells whose centre lies on a blocked cell (occupied, and unknown unless
    /// `unknown = "free"`) are no start at all: they are drawn as the map draws them, and the
    /// outcome shares are fractions of the free starts, with the blocked share given apart.
    Basins(basins::BasinsArgs),
    /// Run every planner variant on a Moving AI benchmark map's scenarios and compare the paths
    /// with the optimal lengths (checked by our own grid A*).
    Movingai(movingai::MovingaiArgs),
    /// Several robots in one scene: antipodal circles and seeded swaps (with and without static
    /// discs) of 2 to 128 robots, each planned by the potential field's crowd planner in every
    /// variant asked and, beside them, by ORCA, under the same outcome rules.
    ///
    /// Always over its own scenes: `--scene` and `--set` do not apply.
    Crowd(crowd::CrowdArgs),
    /// Put the shards of a `sweep`, `sweep --moving`, `movingai` or `crowd` study (run with
    /// `--shard K/N`) back together into what the unsharded run writes.
    Merge(merge::MergeArgs),
    /// Count the stationary points that attract a robot, and the share of starts trapped, for
    /// each mode over seeded random convex scenes (apart and overlapping) and the non-convex
    /// built-ins: the paper's claim that the vortex field leaves no trap, checked.
    ///
    /// Always on the CPU's f64 model, over its own scenes: `--scene`, `--set` and `--backend`
    /// do not apply.
    Traps(traps::TrapsArgs),
}

fn main() -> ExitCode {
    quiet_mesa_runtime_dir_warning();
    let cli = Cli::parse();
    let result = run(cli);
    // A harmonic solve that ran out of sweeps was still used; say so once per solve.
    for warning in vortex_apf::harmonic::take_warnings() {
        eprintln!("{warning}");
    }
    match result {
        Ok(()) => ExitCode::SUCCESS,
        // The reader of our output went away (`vortex-apf plan | head -2`): nothing is wrong,
        // there is only no one left to tell, as ripgrep and cargo behave.
        Err(err) if is_closed_pipe(&err) => ExitCode::SUCCESS,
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

fn is_closed_pipe(err: &anyhow::Error) -> bool {
    let broken = Some(std::io::ErrorKind::BrokenPipe);
    err.chain().any(|cause| {
        let io = cause.downcast_ref::<std::io::Error>().map(|e| e.kind());
        let json = cause
            .downcast_ref::<serde_json::Error>()
            .and_then(|e| e.io_error_kind());
        io == broken || json == broken
    })
}

/// 2 for anything the user can fix in their input, 1 for failures at run time.
fn exit_code(err: &anyhow::Error) -> u8 {
    if err.is::<SceneError>()
        || err.is::<UsageError>()
        || err.is::<MapError>()
        || err.is::<InputError>()
        || err.is::<MergeError>()
        || err.is::<ScriptError>()
        || err
            .downcast_ref::<ViewerError>()
            .is_some_and(ViewerError::is_bad_input)
        || err.is::<OutputError>()
        || err
            .downcast_ref::<RenderError>()
            .is_some_and(RenderError::is_bad_input)
        || err
            .downcast_ref::<ExportError>()
            .is_some_and(ExportError::is_bad_input)
    {
        2
    } else {
        1
    }
}

fn run(cli: Cli) -> Result<()> {
    let global = &cli.global;
    match cli.command {
        Command::Plan(args) => plan::run(global, args),
        Command::Scenes(args) => scenes::run(args),
        Command::Sweep(args) => sweep::run(global, args),
        Command::View(args) => view::run(global, args),
        Command::Basins(args) => basins::run(global, args),
        Command::Info(args) => info::run(args),
        Command::Critical(args) => critical::run(global, args),
        Command::Export(args) => export::run(global, args),
        Command::Bench(args) => bench::run(global, args),
        Command::Render(args) => render::run(global, args),
        Command::Animate(args) => animate::run(global, args),
        Command::Figures(args) => figures::run(global, args),
        Command::Compare(args) => compare::run(args),
        Command::Movingai(args) => movingai::run(global, args),
        Command::Crowd(args) => crowd::run(global, args),
        Command::Merge(args) => merge::run(args),
        Command::Traps(args) => {
            cmd::refuse_scene_keys(global, "traps")?;
            traps::run(args)
        }
    }
}

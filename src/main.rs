//! The `vortex-apf` command line: parse arguments, call the library, map errors to exit codes.

use std::io::Write;
use std::process::ExitCode;

use anyhow::Result;
use clap::{Args, Parser, Subcommand};
use std::path::PathBuf;

use vortex_apf::export::ExportFormat;
use vortex_apf::grid::{Backend, GridSpec};
use vortex_apf::output::{prepare_output_dir, write_atomic, OutputError};
use vortex_apf::planner::{self, PlanResult};
use vortex_apf::random_scene::ShapeKind;
use vortex_apf::render::{self, RenderError};
use vortex_apf::scene::{self, Direction, FieldMode, Scene, SceneError};
use vortex_apf::sweep::{self, SweepConfig};
use vortex_apf::viewer::app::{ViewOptions, ViewerError};
use vortex_apf::viewer::script::ScriptError;
use vortex_apf::{bench, critical, export, gpu, grid, overlays};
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

#[derive(Args)]
struct GlobalArgs {
    /// Scene file (TOML), or the name of a built-in scene (see `vortex-apf scenes`).
    #[arg(long, global = true, value_name = "FILE|NAME", default_value = scene::DEFAULT_SCENE)]
    scene: String,
    /// Override a scene key, e.g. `--set gains.rho0=40 --set field.mode=conventional`
    /// (repeatable; `obstacles.N.key` addresses obstacle N, counting from 0).
    #[arg(long = "set", global = true, value_name = "SECTION.KEY=VALUE")]
    overrides: Vec<String>,
    /// Field grid evaluator: `auto` uses the GPU and falls back to the CPU (with a warning) when
    /// no adapter can be had; `gpu` fails instead; `cpu` uses the f64 reference.
    #[arg(long, global = true, value_enum, default_value_t = Backend::Auto)]
    backend: Backend,
}

#[derive(Subcommand)]
enum Command {
    /// Trace a path from start to goal and report how it ended.
    Plan(PlanArgs),
    /// List the built-in scenes, or print one as TOML.
    Scenes(ScenesArgs),
    /// Plan seeded random scenes with every mode and direction and compare them with A*.
    Sweep(SweepArgs),
    /// Print the GPU adapter, backend, driver and the limits that matter.
    Info(InfoArgs),
    /// List the stationary points of the field (minima, saddles, maxima).
    Critical(CriticalArgs),
    /// Write the field grid to .npz (NumPy) or CSV.
    Export(ExportArgs),
    /// Time the field evaluators (GPU binned, GPU all-pairs, CPU) on three fixed cases.
    Bench(BenchArgs),
    /// Draw the field, the obstacles and the planner's paths as a PNG figure (on the GPU).
    Render(cli_render::RenderArgs),
    /// Draw the paper's figures 1–8 and a comparison of every planner as PNGs (and, with
    /// `--report`, a self-contained report.html).
    Figures(vortex_apf::figures::FiguresArgs),
    /// Compare two images perceptually (NVIDIA FLIP): exit 0 within the threshold, 1 if not.
    Compare(cli_render::CompareArgs),
    /// Open an interactive window on the field; drag start, goal and obstacles to replan live.
    View(ViewArgs),
    /// Start a robot in every cell and map where each mode reaches the goal, gets trapped,
    /// orbits or collides.
    Basins(cli_basins::BasinsArgs),
}

#[derive(Args)]
struct PlanArgs {
    /// Field mode (default: the scene's `field.mode`).
    #[arg(long, value_parser = parse_mode)]
    mode: Option<FieldMode>,
    /// Vortex direction (default: the scene's `field.direction`).
    #[arg(long, value_parser = parse_direction)]
    direction: Option<Direction>,
    /// Print one JSON object instead of the readable summary.
    #[arg(long)]
    json: bool,
}

#[derive(Args)]
struct ScenesArgs {
    /// Print this built-in scene as TOML (readable back with `--scene FILE`).
    #[arg(long, value_name = "NAME")]
    show: Option<String>,
}

#[derive(Args)]
struct SweepArgs {
    /// Random scenes generated for each obstacle count.
    #[arg(long, default_value_t = 100)]
    scenes: usize,
    /// Seed of the study: the same seed gives the same scenes and the same runs.csv.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Obstacle counts to study, comma-separated.
    #[arg(long, value_delimiter = ',', default_value = "5,10,20,40")]
    obstacles: Vec<usize>,
    /// Put one obstacle exactly on the start–goal line in every scene (the SAROG case).
    #[arg(long)]
    aligned: bool,
    /// Obstacle shapes to draw from: points, discs, polygons (comma-separated).
    #[arg(long, value_delimiter = ',', default_value = "points,discs,polygons", value_parser = parse_shape)]
    shapes: Vec<ShapeKind>,
    /// Folder for runs.csv, summary.md and success.png (created if missing).
    #[arg(long, value_name = "DIR")]
    out_dir: PathBuf,
}

#[derive(Args)]
struct ViewArgs {
    /// Window size in pixels.
    #[arg(long, value_name = "WxH", default_value = "1280x800")]
    size: String,
    /// Save what the window shows to this PNG after `--frames` frames (and the script), then exit.
    #[arg(long, value_name = "FILE")]
    screenshot: Option<PathBuf>,
    /// Frames to draw before `--screenshot` is taken.
    #[arg(long, value_name = "N", default_value_t = 1, requires = "screenshot")]
    frames: u32,
    /// Replay timed input events from this file (see README), then go on as usual.
    #[arg(long, value_name = "FILE")]
    script: Option<PathBuf>,
    /// Drive N frames of a scripted obstacle drag, print frame-time percentiles, exit.
    #[arg(long, value_name = "N", conflicts_with = "screenshot")]
    bench_frames: Option<u32>,
    /// Where the `w` key saves the edited scene (default: SCENE-edited.toml).
    #[arg(long, value_name = "FILE")]
    scene_out: Option<PathBuf>,
}

fn parse_shape(s: &str) -> Result<ShapeKind, String> {
    ShapeKind::parse(s)
        .ok_or_else(|| format!("unknown shape `{s}` (expected points, discs or polygons)"))
}

fn parse_mode(s: &str) -> Result<FieldMode, String> {
    FieldMode::parse(s)
        .ok_or_else(|| format!("unknown mode `{s}` (expected conventional, vortex or hybrid)"))
}

fn parse_direction(s: &str) -> Result<Direction, String> {
    [Direction::Cw, Direction::Ccw, Direction::Auto]
        .into_iter()
        .find(|d| d.name() == s)
        .ok_or_else(|| format!("unknown direction `{s}` (expected cw, ccw or auto)"))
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

/// A command-line value that parses but makes no sense (clap handles the rest).
#[derive(Debug, thiserror::Error)]
#[error("{0}")]
struct UsageError(String);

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
        Command::Plan(args) => run_plan(&cli.global, args),
        Command::Scenes(args) => run_scenes(args),
        Command::Sweep(args) => run_sweep(args),
        Command::View(args) => run_view(&cli.global, args),
        Command::Basins(args) => {
            cli_basins::run_basins(&load_scene(&cli.global)?, cli.global.backend, &args)
        }
        Command::Info(args) => run_info(args),
        Command::Critical(args) => run_critical(&cli.global, args),
        Command::Export(args) => run_export(&cli.global, args),
        Command::Bench(args) => run_bench(&cli.global, args),
        Command::Render(args) => {
            cli_render::run_render(&load_scene(&cli.global)?, cli.global.backend, &args)
        }
        Command::Figures(args) => {
            vortex_apf::figures::run_figures(&load_scene(&cli.global)?, cli.global.backend, &args)
        }
        Command::Compare(args) => match cli_render::run_compare(&args)? {
            true => Ok(()),
            false => Err(anyhow::anyhow!(
                "the images differ by more than the threshold"
            )),
        },
    }
}

fn load_scene(global: &GlobalArgs) -> Result<Scene> {
    Ok(Scene::load(Some(&global.scene), &global.overrides)?)
}

fn run_plan(global: &GlobalArgs, args: PlanArgs) -> Result<()> {
    let mut scene = load_scene(global)?;
    if let Some(mode) = args.mode {
        scene.field.mode = mode;
    }
    if let Some(direction) = args.direction {
        scene.field.direction = direction;
    }
    let result = planner::plan(&scene);
    let mut out = std::io::stdout().lock();
    if args.json {
        let mut value = serde_json::to_value(&result)?;
        value["scene"] = serde_json::Value::String(scene.name.clone());
        serde_json::to_writer_pretty(&mut out, &value)?;
        writeln!(out)?;
    } else {
        write_summary(&mut out, &scene, &result)?;
    }
    Ok(())
}

fn write_summary(out: &mut impl Write, scene: &Scene, r: &PlanResult) -> std::io::Result<()> {
    writeln!(
        out,
        "scene {}: mode {}, direction {}",
        scene.name, r.mode, r.direction
    )?;
    write!(
        out,
        "outcome: {} after {} iterations",
        r.outcome.name(),
        r.iterations
    )?;
    if let Some(trap) = &r.trap {
        let turning = if trap.spirals { ", spiralling" } else { "" };
        write!(
            out,
            " ({}{turning} at ({:.2}, {:.2}))",
            trap.kind.name(),
            trap.position.x,
            trap.position.y
        )?;
    }
    if let Some(i) = r.collided_with {
        write!(out, " (hit obstacle {i})")?;
    }
    writeln!(out)?;
    writeln!(
        out,
        "path length {:.2}, distance to goal {:.2}, turning {:.2} rad",
        r.path_length, r.distance_to_goal, r.turning
    )?;
    let clearances: Vec<String> = r
        .min_clearance
        .iter()
        .enumerate()
        .map(|(i, c)| format!("#{i} {c:.2}"))
        .collect();
    writeln!(out, "minimum clearance: {}", clearances.join(", "))
}

fn run_scenes(args: ScenesArgs) -> Result<()> {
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

fn run_sweep(args: SweepArgs) -> Result<()> {
    if args.scenes == 0 {
        return Err(UsageError("--scenes must be at least 1".into()).into());
    }
    if args.obstacles.is_empty() || args.shapes.is_empty() {
        return Err(
            UsageError("--obstacles and --shapes need at least one value each".into()).into(),
        );
    }
    prepare_output_dir(&args.out_dir)?;
    let cfg = SweepConfig {
        scenes: args.scenes,
        seed: args.seed,
        obstacle_counts: args.obstacles,
        aligned: args.aligned,
        shapes: args.shapes,
    };
    let total = (cfg.scenes * cfg.obstacle_counts.len()) as u64;
    let bar = indicatif::ProgressBar::new(total).with_style(
        indicatif::ProgressStyle::with_template(
            "{elapsed_precise} [{bar:40}] {pos}/{len} scenes, {eta} left",
        )
        .expect("the progress template is valid")
        .progress_chars("=> "),
    );
    let started = std::time::Instant::now();
    let runs = sweep::run_sweep(&cfg, || bar.inc(1));
    bar.finish_and_clear();
    let cells = sweep::summarise(&cfg, &runs);
    let summary = sweep::summary_markdown(&cfg, &cells);
    write_atomic(
        &args.out_dir.join("runs.csv"),
        sweep::runs_csv(&cfg, &runs).as_bytes(),
    )?;
    write_atomic(&args.out_dir.join("summary.md"), summary.as_bytes())?;
    // The plot needs a GPU adapter; without one the tables are still the study's result.
    match render::render_line_chart(&sweep::success_chart(&cfg, &cells), 1000, 640) {
        Ok(image) => render::write_png_atomic(&image, &args.out_dir.join("success.png"))?,
        Err(e) => eprintln!("warning: success.png not drawn: {e}"),
    }
    println!(
        "{} scenes x {} variants in {:.1} s; wrote {}",
        total,
        sweep::Variant::ALL.len(),
        started.elapsed().as_secs_f64(),
        args.out_dir.display()
    );
    println!("{:>9}  {:<14} {:>8}", "obstacles", "variant", "success");
    for c in &cells {
        println!(
            "{:>9}  {:<14} {:>7.1}%",
            c.obstacles,
            c.variant.label(),
            100.0 * c.success_rate()
        );
    }
    Ok(())
}

#[derive(Args)]
struct InfoArgs {
    /// Print one JSON object.
    #[arg(long)]
    json: bool,
}

#[derive(Args)]
struct GridArgs {
    /// Grid size in cells, WxH (a single number for a square grid).
    #[arg(long, default_value = "512x512", value_parser = parse_size)]
    size: (u32, u32),
    /// Visit every obstacle from every cell instead of only the cell's bin (GPU only; for
    /// comparison).
    #[arg(long)]
    all_pairs: bool,
}

#[derive(Args)]
struct CriticalArgs {
    #[command(flatten)]
    grid: GridArgs,
    /// Print a JSON list of {position, kind, potential, spirals}.
    #[arg(long)]
    json: bool,
}

#[derive(Args)]
struct ExportArgs {
    #[command(flatten)]
    grid: GridArgs,
    /// File to write.
    #[arg(long, value_name = "FILE")]
    out: PathBuf,
    #[arg(long, value_enum, default_value_t = ExportFormat::Npz)]
    format: ExportFormat,
}

#[derive(Args)]
struct BenchArgs {
    /// Timed repetitions per measurement (after one warm-up); the median is reported.
    #[arg(long, default_value_t = 3)]
    repetitions: usize,
    /// Only these cases (comma-separated or repeated): paper-2048, random-1k-2048,
    /// random-10k-4096, basins-512. Default: all of them.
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

fn parse_size(s: &str) -> Result<(u32, u32), String> {
    GridSpec::parse_size(s).map_err(|e| e.to_string())
}

fn run_info(args: InfoArgs) -> Result<()> {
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

/// The scene's field over its bounds at `--size`, by `--backend`.
fn field_grid(global: &GlobalArgs, args: &GridArgs) -> Result<(Scene, grid::FieldGrid)> {
    let scene = load_scene(global)?;
    let (width, height) = args.size;
    let spec = GridSpec::new(scene.bounds, width, height).map_err(|e| UsageError(e.to_string()))?;
    spec.check_memory().map_err(|e| UsageError(e.to_string()))?;
    let grid = grid::compute_grid(&scene, spec, global.backend, args.all_pairs)?;
    Ok((scene, grid))
}

fn run_critical(global: &GlobalArgs, args: CriticalArgs) -> Result<()> {
    let (scene, grid) = field_grid(global, &args.grid)?;
    let points = critical::find(&scene, &grid);
    let mut out = std::io::stdout().lock();
    if args.json {
        serde_json::to_writer_pretty(&mut out, &points)?;
        writeln!(out)?;
        return Ok(());
    }
    writeln!(
        out,
        "scene {}: mode {}, direction {}: {} stationary points",
        scene.name,
        scene.field.mode,
        scene.field.direction,
        points.len()
    )?;
    for p in &points {
        let turning = if p.spirals { ", spiralling" } else { "" };
        writeln!(
            out,
            "{:<8} at ({:.3}, {:.3}), potential {:.6e}{turning}",
            p.kind.name(),
            p.position[0],
            p.position[1],
            p.potential
        )?;
    }
    Ok(())
}

fn run_export(global: &GlobalArgs, args: ExportArgs) -> Result<()> {
    vortex_apf::output::check_output_file(&args.out)?;
    let (_, grid) = field_grid(global, &args.grid)?;
    export::export(&grid, &args.out, args.format)?;
    Ok(())
}

fn run_bench(global: &GlobalArgs, args: BenchArgs) -> Result<()> {
    let records = bench::run(global.backend, args.repetitions, &args.cases)?;
    let mut out = std::io::stdout().lock();
    if args.json {
        serde_json::to_writer_pretty(&mut out, &records)?;
        writeln!(out)?;
    } else {
        write!(out, "{}", bench::Table(&records))?;
    }
    Ok(())
}

fn run_view(global: &GlobalArgs, args: ViewArgs) -> Result<()> {
    let scene = load_scene(global)?;
    let (width, height) =
        GridSpec::parse_size(&args.size).map_err(|e| UsageError(format!("--size: {e}")))?;
    let script = match &args.script {
        Some(path) => {
            let text = std::fs::read_to_string(path).map_err(|e| {
                UsageError(format!("{}: cannot read the script: {e}", path.display()))
            })?;
            vortex_apf::viewer::script::parse(&text, &path.display().to_string())?
        }
        None => Vec::new(),
    };
    if let Some(path) = &args.screenshot {
        render::png::check_output_path(path)?;
    }
    let options = ViewOptions {
        size: (width, height),
        screenshot: args.screenshot,
        frames: Some(args.frames),
        script,
        bench_frames: args.bench_frames,
        scene_out: args
            .scene_out
            .unwrap_or_else(|| PathBuf::from(format!("{}-edited.toml", scene.name))),
        backend: global.backend,
    };
    let bench = options.bench_frames;
    let style = scene.render.style(&scene::RenderSettings::default())?;
    let state = vortex_apf::viewer::state::ViewerState::new(scene, style);
    let session = vortex_apf::viewer::app::run(state, options)?;
    let times = &session.frame_times;
    if let Some(n) = bench {
        let mean = times.0.iter().sum::<f64>() / times.0.len().max(1) as f64;
        println!(
            "{n} frames at {width}x{height}: p50 {:.2} ms, p90 {:.2} ms, p99 {:.2} ms, max {:.2} ms ({:.1} frames/s mean)",
            times.percentile(50.0),
            times.percentile(90.0),
            times.percentile(99.0),
            times.percentile(100.0),
            1e3 / mean
        );
    }
    // The last plan, so scripted sessions can be checked from their output.
    let r = &session.plan;
    println!(
        "{} after {} iterations, path length {:.2}",
        overlays::plan_label(r),
        r.iterations,
        r.path_length
    );
    Ok(())
}

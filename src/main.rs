//! The `vortex-apf` command line: parse arguments, call the library, map errors to exit codes.

use std::io::Write;
use std::process::ExitCode;

use anyhow::Result;
use clap::{Args, Parser, Subcommand};
use std::path::PathBuf;

use vortex_apf::output::{prepare_output_dir, write_atomic, OutputError};
use vortex_apf::planner::{self, PlanResult};
use vortex_apf::random_scene::ShapeKind;
use vortex_apf::scene::{self, Direction, FieldMode, Scene, SceneError};
use vortex_apf::sweep::{self, SweepConfig};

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
}

#[derive(Subcommand)]
enum Command {
    /// Trace a path from start to goal and report how it ended.
    Plan(PlanArgs),
    /// List the built-in scenes, or print one as TOML.
    Scenes(ScenesArgs),
    /// Plan seeded random scenes with every mode and direction and compare them with A*.
    Sweep(SweepArgs),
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

fn parse_shape(s: &str) -> Result<ShapeKind, String> {
    ShapeKind::parse(s)
        .ok_or_else(|| format!("unknown shape `{s}` (expected points, discs or polygons)"))
}

fn parse_mode(s: &str) -> Result<FieldMode, String> {
    FieldMode::ALL
        .into_iter()
        .find(|m| m.name() == s)
        .ok_or_else(|| format!("unknown mode `{s}` (expected conventional, vortex or hybrid)"))
}

fn parse_direction(s: &str) -> Result<Direction, String> {
    [Direction::Cw, Direction::Ccw, Direction::Auto]
        .into_iter()
        .find(|d| d.name() == s)
        .ok_or_else(|| format!("unknown direction `{s}` (expected cw, ccw or auto)"))
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    match run(cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(err) => {
            eprintln!("error: {err:#}");
            ExitCode::from(exit_code(&err))
        }
    }
}

/// A command-line value that parses but makes no sense (clap handles the rest).
#[derive(Debug, thiserror::Error)]
#[error("{0}")]
struct UsageError(String);

/// 2 for anything the user can fix in their input, 1 for failures at run time.
fn exit_code(err: &anyhow::Error) -> u8 {
    if err.is::<SceneError>() || err.is::<UsageError>() || err.is::<OutputError>() {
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

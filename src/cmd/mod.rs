//! The commands, one file each: its arguments (clap) and a short run calling the library.
//! `main.rs` only dispatches and maps errors to exit statuses. Every command reads the global
//! options in [`GlobalArgs`].

/// `println!` that returns the write's error instead of panicking, so output piped into a
/// program that stops reading (`| head`) ends the command quietly (see `main.rs`).
macro_rules! outln {
    ($($arg:tt)*) => {{
        use std::io::Write as _;
        writeln!(std::io::stdout().lock(), $($arg)*)
    }};
}

/// `print!` as [`outln`] is `println!`.
macro_rules! out {
    ($($arg:tt)*) => {{
        use std::io::Write as _;
        write!(std::io::stdout().lock(), $($arg)*)
    }};
}

pub mod animate;
pub mod basins;
pub mod bench;
pub mod compare;
pub mod critical;
pub mod crowd;
pub mod export;
pub mod figures;
pub mod grid;
pub mod info;
pub mod merge;
pub mod movingai;
pub mod plan;
mod plan_crowd;
mod plan_swarm;
pub mod progress;
pub mod render;
pub mod scenes;
pub mod size;
pub mod sweep;
pub mod traps;
pub mod view;

use std::path::Path;

use anyhow::Result;
use clap::builder::{PossibleValuesParser, TypedValueParser};
use clap::Args;
use vortex_apf_gpu::evaluator::{Backend, Evaluator};
use vortex_apf_render::output::write_atomic;

use vortex_apf::figures::charts::StudyFiles;
use vortex_apf::shard::Shard;
use vortex_apf::shard_file::ShardFile;
use vortex_apf_model::scene::{self, FieldMode, Scene};

#[derive(Args)]
pub struct GlobalArgs {
    /// Scene file (TOML), or the name of a built-in scene (see `vortex-apf scenes`).
    #[arg(long, global = true, value_name = "FILE|NAME", default_value = scene::DEFAULT_SCENE)]
    pub scene: String,
    /// Override a scene key, e.g. `--set gains.rho0=40 --set field.mode=conventional`
    /// (repeatable; `obstacles.N.key` addresses obstacle N, counting from 0).
    #[arg(long = "set", global = true, value_name = "SECTION.KEY=VALUE")]
    pub overrides: Vec<String>,
    /// Who computes field grids and basin maps: `auto` uses the GPU kernels on a hardware
    /// adapter and the CPU beside a software one (lavapipe, llvmpipe, SwiftShader, WARP: slower
    /// than the CPU at this work), and falls back to the CPU (with a warning) when no adapter can
    /// be had or it cannot take the scene; `gpu` forces the kernels and fails instead; `cpu` uses
    /// the f64 reference. Figures are drawn on the adapter whichever it is.
    #[arg(long, global = true, default_value = "auto", value_parser = backend_parser())]
    pub backend: Backend,
    /// The scene's time in seconds (its `time` key): where `plan`, `basins` and `view` start, and
    /// the instant `render`, `export` and `critical` show when bodies or the goal move.
    #[arg(
        long,
        global = true,
        value_name = "SECONDS",
        allow_negative_numbers = true
    )]
    pub time: Option<String>,
}

/// `--time`'s value: a finite number of seconds, 0 or more.
fn parse_time(text: &str) -> Result<f64, UsageError> {
    match text.parse::<f64>() {
        Ok(t) if t.is_finite() && t >= 0.0 => Ok(t),
        _ => Err(UsageError(format!(
            "--time {text}: expected a finite number of seconds, 0 or more"
        ))),
    }
}

fn backend_parser() -> impl TypedValueParser<Value = Backend> {
    PossibleValuesParser::new(Backend::ALL.map(Backend::name))
        .map(|name| name.parse().expect("clap checked the name"))
}

/// A command-line value that parses but makes no sense (clap handles the rest).
#[derive(Debug, thiserror::Error)]
#[error("{0}")]
pub struct UsageError(pub String);

/// `--lic-length` as given, refused unless a positive, finite length in world units.
pub fn check_lic_length(length: Option<f64>) -> Result<Option<f64>, UsageError> {
    match length {
        Some(v) if !(v.is_finite() && v > 0.0) => Err(UsageError(format!(
            "--lic-length {v}: expected a positive length in world units"
        ))),
        other => Ok(other),
    }
}

/// Refuses a scene with `[[robots]]` for a command that plans or maps one robot (`basins`,
/// `figures`): it would show the first robot alone, as if the others were not there.
pub fn refuse_crowd(global: &GlobalArgs, scene: &Scene, command: &str) -> Result<(), UsageError> {
    if let Some(crowd) = &scene.crowd {
        return Err(UsageError(format!(
            "--scene {}: `{command}` plans one robot, and this scene has {} ([[robots]]); plan, \
             render, animate and view take several",
            global.scene,
            crowd.robots.len()
        )));
    }
    refuse_swarm(global, scene, command)
}

/// Refuses a scene with `[swarm]` for a command that does not step one: `plan` and `view` do.
pub fn refuse_swarm(global: &GlobalArgs, scene: &Scene, command: &str) -> Result<(), UsageError> {
    match &scene.swarm {
        Some(swarm) => Err(UsageError(format!(
            "--scene {}: `{command}` does not take a swarm ([swarm], {} robots); `plan` steps it and `view` plays it",
            global.scene, swarm.spec.count
        ))),
        None => Ok(()),
    }
}

/// Refuses `--set` for a command that plans scenes it generates itself (`traps`): the keys
/// would reach none of them, and a study run without them would look like one run with them.
pub fn refuse_scene_keys(global: &GlobalArgs, command: &str) -> Result<(), UsageError> {
    match global.overrides.first() {
        Some(first) => Err(UsageError(format!(
            "--set {first}: `{command}` plans the scenes it generates, and --set reaches none \
             of them"
        ))),
        None => Ok(()),
    }
}

/// The scene `--scene`, `--set` and `--time` describe, checked whole (its `[render]` table
/// included).
pub fn load_scene(global: &GlobalArgs) -> Result<Scene> {
    let mut overrides = global.overrides.clone();
    if let Some(text) = &global.time {
        overrides.push(format!("time={:?}", parse_time(text)?));
    }
    Ok(Scene::load(Some(&global.scene), &overrides)?)
}

/// [`load_scene`] at its time, still: every body and the goal where they are then. What a
/// figure, an export or a search of one instant shows.
pub fn load_snapshot(global: &GlobalArgs) -> Result<Scene> {
    Ok(load_scene(global)?.snapshot().into_owned())
}

/// `--modes` of `sweep` and `movingai`: variants in the grammar `MODE[-DIRECTION][+ESCAPE]`,
/// one value (clap would read a bare `Vec` as a list of values of its own).
#[derive(Debug, Clone)]
pub struct VariantList(pub Vec<vortex_apf_model::scene::Variant>);

/// Every mode of `modes` can be evaluated on `scene`, or the scene error (exit 2) naming the
/// first obstacle one of them cannot take (the navigation function's discs and points).
pub fn check_modes(global: &GlobalArgs, scene: &Scene, modes: &[FieldMode]) -> Result<()> {
    for &mode in modes {
        scene.check_mode(mode, &global.scene)?;
    }
    Ok(())
}

/// The evaluator `--backend` asks for, on a device of its own.
pub fn open_evaluator(global: &GlobalArgs) -> Result<Evaluator> {
    Ok(Evaluator::open(global.backend)?)
}

/// `--shard`'s value: `K/N`, or `auto` for the Slurm array task this process runs as.
/// `; fields and basin maps on the CPU: software adapter` for a summary line, or nothing.
pub fn placement_suffix(placement: Option<String>) -> String {
    placement.map(|p| format!("; {p}")).unwrap_or_default()
}

pub fn parse_shard(text: &str) -> Result<Shard, String> {
    let shard = if text == "auto" {
        Shard::from_slurm(|name| std::env::var(name).ok())
    } else {
        Shard::parse(text)
    };
    shard.map_err(|e| e.to_string())
}

/// Writes a study's files into `dir`, each atomically: its tables (`runs.csv` and `summary.md`,
/// `moving.csv` and `moving.md`, or the crowd study's) and, where it has a chart, its picture
/// (`success.png`, `crowd.png`).
pub fn write_study(dir: &Path, files: &StudyFiles) -> Result<()> {
    for (name, text) in &files.texts {
        write_atomic(&dir.join(name), text.as_bytes())?;
    }
    let Some(chart) = &files.chart else {
        return Ok(());
    };
    // The plot needs a GPU adapter; without one the tables are still the study's result.
    match chart.draw() {
        Ok(image) => vortex_apf_render::write_png_atomic(&image, &dir.join(chart.file))?,
        Err(e) => eprintln!("warning: {} not drawn: {e}", chart.file),
    }
    Ok(())
}

/// Writes shard `shard`'s file into `dir` and says what it ran: `done` of the study's `total`
/// items (scenes, scenarios), each planned `each` way (`5 variants`, `2 speeds x 5 variants`),
/// in `seconds`.
pub fn write_shard(
    dir: &Path,
    shard: Shard,
    file: &ShardFile,
    (done, total, items): (usize, usize, &str),
    each: &str,
    seconds: f64,
) -> Result<()> {
    let path = dir.join(shard.file_name());
    write_atomic(&path, file.to_json().as_bytes())?;
    outln!(
        "shard {shard}: {done} of {total} {items} x {each} in {seconds:.1} s; wrote {}",
        path.display()
    )?;
    Ok(())
}

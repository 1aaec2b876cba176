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
pub mod export;
pub mod figures;
pub mod grid;
pub mod info;
pub mod movingai;
pub mod plan;
pub mod render;
pub mod scenes;
pub mod size;
pub mod sweep;
pub mod view;

use anyhow::Result;
use clap::builder::{PossibleValuesParser, TypedValueParser};
use clap::Args;
use vortex_apf::evaluator::{Backend, Evaluator};
use vortex_apf::render_settings;
use vortex_apf::scene::{self, Scene};

#[derive(Args)]
pub struct GlobalArgs {
    /// Scene file (TOML), or the name of a built-in scene (see `vortex-apf scenes`).
    #[arg(long, global = true, value_name = "FILE|NAME", default_value = scene::DEFAULT_SCENE)]
    pub scene: String,
    /// Override a scene key, e.g. `--set gains.rho0=40 --set field.mode=conventional`
    /// (repeatable; `obstacles.N.key` addresses obstacle N, counting from 0).
    #[arg(long = "set", global = true, value_name = "SECTION.KEY=VALUE")]
    pub overrides: Vec<String>,
    /// Field grid evaluator: `auto` uses the GPU and falls back to the CPU (with a warning) when
    /// no adapter can be had or it cannot take the scene; `gpu` fails instead; `cpu` uses the
    /// f64 reference.
    #[arg(long, global = true, default_value = "auto", value_parser = backend_parser())]
    pub backend: Backend,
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

/// The scene `--scene` and `--set` describe, its `[render]` section checked.
pub fn load_scene(global: &GlobalArgs) -> Result<Scene> {
    Ok(render_settings::load(
        Some(&global.scene),
        &global.overrides,
    )?)
}

/// The evaluator `--backend` asks for, on a device of its own.
pub fn open_evaluator(global: &GlobalArgs) -> Result<Evaluator> {
    Ok(Evaluator::open(global.backend)?)
}

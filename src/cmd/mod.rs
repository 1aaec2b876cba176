//! The commands' arguments and how each is run; `main.rs` only dispatches and maps errors to
//! exit statuses. Every command reads the global options in [`GlobalArgs`].

pub mod field;
pub mod plan;
pub mod sweep;
pub mod view;

use anyhow::Result;
use clap::Args;
use vortex_apf::grid::Backend;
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
    /// no adapter can be had; `gpu` fails instead; `cpu` uses the f64 reference.
    #[arg(long, global = true, value_enum, default_value_t = Backend::Auto)]
    pub backend: Backend,
}

/// A command-line value that parses but makes no sense (clap handles the rest).
#[derive(Debug, thiserror::Error)]
#[error("{0}")]
pub struct UsageError(pub String);

pub fn load_scene(global: &GlobalArgs) -> Result<Scene> {
    Ok(Scene::load(Some(&global.scene), &global.overrides)?)
}

//! The figures of vortex-apf: everything that turns scenes, plans and studies into pictures and
//! files a user keeps.
//!
//! - The figure set ([`set`]: [`catalog`], [`select`], [`draw_figure`]) — the paper's figures
//!   1–8, the comparison of every planner, the flow, basin maps, a real map, the remedies and a
//!   moving obstacle ([`moving_figure`]) —
//!   drawn from one [`study::Study`] of the scene with a [`Painter`], and the self-contained
//!   page that shows them ([`report`]).
//! - One field figure at any size, tiled and streamed to PNG ([`figure_file`]).
//! - Basin maps as pictures ([`basins`]); the remedies compared ([`remedies`]).
//! - Animations of robots over the field ([`animate`]).
//! - A field's grids exported for NumPy or a spreadsheet ([`export`]: `.npz`, CSV).
//! - The studies' output files with their charts of success ([`charts`]).
//!
//! It depends on the model, GPU, render and viewer crates (for overlays) and on the study crate
//! (whose summaries the charts draw); no clap, winit or terminal. With the `native` feature (the
//! default) grids and basin maps on the CPU use every core; without it the crate builds for
//! wasm32-unknown-unknown.

pub mod animate;
pub mod basins;
pub mod charts;
pub mod export;
pub mod figure_file;
pub mod options;
pub mod painter;
pub mod remedies;
pub mod report;
pub mod set;
pub mod study;

mod basin_figure;
mod flow;
mod maps;
pub mod moving_figure;
mod paper;
mod remedy_figures;

pub use options::FigureOptions;
pub use painter::Painter;
pub use set::{catalog, draw_figure, select, DrawnFigure, FigureSpec, Section, WrittenFigure};

//! The studies of vortex-apf: many planner runs, counted and summarised.
//!
//! - [`sweep`]: seeded random scenes, every variant on each, against an A* reference
//!   ([`sweep::SweepConfig`], [`sweep::run_sweep`]).
//! - [`benchmark`]: the Moving AI benchmark over a `.map` and its `.scen` scenarios
//!   ([`benchmark::MovingaiInputs`], [`benchmark::run_benchmark`], [`benchmark::Summary`]).
//! - [`moving`]: the sweep's scenes with their obstacles moving at multiples of the robot's
//!   speed ([`moving::MovingConfig`], [`moving::run_moving`]).
//! - [`crowd`]: several robots in one scene, the potential field's variants side by side with
//!   ORCA ([`crowd::CrowdConfig`], [`crowd::run_crowd`]).
//! - [`traps`]: the census of stationary points and trapped starts that checks the paper's claim
//!   ([`traps::TrapStudy`]).
//! - [`shard`] and [`shard_file`]: a study split N ways, each part written as a file, and the
//!   parts merged back into the files one run writes ([`shard::Shard`], [`shard_file::ShardFile`],
//!   [`shard_file::merge`]).
//! - [`stats`]: the medians and intervals the studies report.
//! - [`study_robot`]: the robot (`--set robot.*`) a study puts in every scene it generates.
//!
//! It depends on the model crate and on serde alone: no GPU, no renderer, no terminal. Progress
//! is reported through a callback the caller passes (the CLI draws a bar with it, Python ignores
//! it), and the studies' charts are drawn by the figures crate from the summaries here. With the
//! `native` feature (the default) the runs use every core through the model's `par`.

pub mod benchmark;
pub mod crowd;
pub mod moving;
pub mod shard;
pub mod shard_file;
pub mod stats;
pub mod study_robot;
pub mod sweep;
pub mod traps;

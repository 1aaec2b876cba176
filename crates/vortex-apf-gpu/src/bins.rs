//! The obstacle bins the kernels read. The builder is `src/bins.rs` in the model layer, where
//! the CPU's spatial index (`src/obstacle_index.rs`) shares it; re-exported here so the kernels
//! name it as before.

pub use vortex_apf_model::bins::{obstacle_supports, BinGrid};

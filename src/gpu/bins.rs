//! The obstacle bins the kernels read. The builder is [`crate::bins`] in the model layer, where
//! the CPU's spatial index ([`crate::obstacle_index`]) shares it; re-exported here so the kernels
//! name it as before.

pub use crate::bins::BinGrid;

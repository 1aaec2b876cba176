//! The shader model every kernel starts with (`shaders/model.wgsl`) and how a kernel's own WGSL
//! is put behind it. Both the pipelines and the naga checks of the tests read it.

/// The model's WGSL, prepended to every kernel.
pub const MODEL_SHADER: &str = include_str!("../../../shaders/model.wgsl");

/// An entry file with the model in front of it: the WGSL that is compiled.
pub fn compose(entry: &str) -> String {
    format!("{MODEL_SHADER}\n{entry}")
}

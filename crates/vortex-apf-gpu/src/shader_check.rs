//! Reading a WGSL kernel back with naga: validation, struct layouts and constants. The tests
//! that tie each Rust mirror to its shader (here and in the renderer) are built on these; a
//! mismatch panics with naga's own report, as a test failure should.

use wgpu::naga;

use crate::shaders::compose;

/// Parses and validates a composed shader, panicking with naga's report on failure.
pub fn validated_module(entry: &str) -> naga::Module {
    validated(&compose(entry))
}

/// Parses and validates a whole WGSL source (any prefix already in front of it), panicking with
/// naga's report on failure.
pub fn validated(source: &str) -> naga::Module {
    let module = naga::front::wgsl::parse_str(source)
        .unwrap_or_else(|e| panic!("{}", e.emit_to_string(source)));
    naga::valid::Validator::new(
        naga::valid::ValidationFlags::all(),
        naga::valid::Capabilities::empty(),
    )
    .validate(&module)
    .unwrap_or_else(|e| panic!("{}", e.emit_to_string(source)));
    module
}

/// Every member's offset and the struct's size, from naga's layout of the shader.
pub fn shader_layout(module: &naga::Module, name: &str) -> (Vec<(String, u32)>, u32) {
    let (_, ty) = module
        .types
        .iter()
        .find(|(_, t)| t.name.as_deref() == Some(name))
        .unwrap_or_else(|| panic!("no struct {name} in the shader"));
    match &ty.inner {
        naga::TypeInner::Struct { members, span } => (
            members
                .iter()
                .map(|m| (m.name.clone().unwrap_or_default(), m.offset))
                .collect(),
            *span,
        ),
        other => panic!("{name} is not a struct: {other:?}"),
    }
}

/// The value of the shader's constant `name` (a u32, i32 or f32 literal), as f64.
pub fn wgsl_constant(module: &naga::Module, name: &str) -> f64 {
    let (_, constant) = module
        .constants
        .iter()
        .find(|(_, c)| c.name.as_deref() == Some(name))
        .unwrap_or_else(|| panic!("no constant {name} in the shader"));
    match module.global_expressions[constant.init] {
        naga::Expression::Literal(naga::Literal::U32(v)) => v as f64,
        naga::Expression::Literal(naga::Literal::I32(v)) => v as f64,
        naga::Expression::Literal(naga::Literal::F32(v)) => v as f64,
        ref other => panic!("{name} is not a literal: {other:?}"),
    }
}

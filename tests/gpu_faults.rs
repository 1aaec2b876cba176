//! GPU faults end in errors, not panics or hangs: a fault wgpu reports outside any error scope is
//! recorded by the context and returned by the next wait.

use vortex_apf::gpu::{GpuContext, GpuError};

#[test]
fn a_validation_error_becomes_an_error_not_a_panic() {
    let ctx =
        GpuContext::headless().unwrap_or_else(|e| panic!("this test needs a GPU adapter: {e}"));
    assert!(ctx.wait().is_ok(), "a fresh device has no fault");
    // Mappable storage buffers need a feature the device was not opened with.
    let _invalid = ctx.device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("invalid on purpose"),
        size: 16,
        usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::STORAGE,
        mapped_at_creation: false,
    });
    match ctx.wait() {
        Err(GpuError::Device { message, .. }) => {
            assert!(!message.is_empty());
            assert_eq!(message.lines().count(), 1, "one line: {message}");
        }
        other => panic!("expected a device error, got {other:?}"),
    }
}

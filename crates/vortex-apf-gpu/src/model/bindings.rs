//! The bind group layout every kernel shares: the scene's bindings 0–3, a per-run uniform
//! selected by dynamic offset at 4, and the kernel's outputs from 5 on.

use std::num::NonZeroU64;

use bytemuck::Pod;

use super::GpuModel;

/// The bind group layout every kernel uses: the scene's bindings 0–3, the kernel's per-run
/// uniform (one per band or tile, dynamic offset) at 4 and its `outputs` read-write storage
/// buffers from 5 on.
pub fn kernel_layout(
    device: &wgpu::Device,
    label: &str,
    run_size: usize,
    outputs: u32,
) -> wgpu::BindGroupLayout {
    kernel_layout_reading(device, label, run_size, outputs, 0)
}

/// [`kernel_layout`] with `inputs` read-only storage buffers of the kernel's own after the
/// outputs (the basin kernel's solved grid).
pub fn kernel_layout_reading(
    device: &wgpu::Device,
    label: &str,
    run_size: usize,
    outputs: u32,
    inputs: u32,
) -> wgpu::BindGroupLayout {
    let mut entries = scene_layout_entries().to_vec();
    entries.push(uniform_entry(4, true, run_size));
    entries.extend((5..5 + outputs).map(|binding| storage_entry(binding, false)));
    let first_input = 5 + outputs;
    entries.extend((first_input..first_input + inputs).map(|binding| storage_entry(binding, true)));
    device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
        label: Some(label),
        entries: &entries,
    })
}

/// Storage buffers a kernel with `outputs` outputs (and inputs of its own, counted among them)
/// binds in one shader stage.
pub fn storage_buffers(outputs: u32) -> u32 {
    3 + outputs
}

/// Layout entries of the scene's bindings (0–3), for a kernel's bind group layout.
pub fn scene_layout_entries() -> [wgpu::BindGroupLayoutEntry; 4] {
    [
        uniform_entry(0, false, size_of::<GpuModel>()),
        storage_entry(1, true),
        storage_entry(2, true),
        storage_entry(3, true),
    ]
}

/// Bind group entries for the scene's buffers, as
/// [`SceneData::upload`](super::SceneData::upload) returns them.
pub fn scene_bind_entries(buffers: &[wgpu::Buffer; 4]) -> [wgpu::BindGroupEntry<'_>; 4] {
    [0, 1, 2, 3].map(|i| wgpu::BindGroupEntry {
        binding: i as u32,
        resource: buffers[i].as_entire_binding(),
    })
}

pub fn uniform_entry(binding: u32, dynamic: bool, size: usize) -> wgpu::BindGroupLayoutEntry {
    wgpu::BindGroupLayoutEntry {
        binding,
        visibility: wgpu::ShaderStages::COMPUTE,
        ty: wgpu::BindingType::Buffer {
            ty: wgpu::BufferBindingType::Uniform,
            has_dynamic_offset: dynamic,
            min_binding_size: NonZeroU64::new(size as u64),
        },
        count: None,
    }
}

pub fn storage_entry(binding: u32, read_only: bool) -> wgpu::BindGroupLayoutEntry {
    wgpu::BindGroupLayoutEntry {
        binding,
        visibility: wgpu::ShaderStages::COMPUTE,
        ty: wgpu::BindingType::Buffer {
            ty: wgpu::BufferBindingType::Storage { read_only },
            has_dynamic_offset: false,
            min_binding_size: None,
        },
        count: None,
    }
}

/// A uniform buffer holding one `T` per part (a band, a tile) at the uniform offset alignment,
/// for a binding selected by dynamic offset. Returns the buffer and the stride between parts.
pub fn dynamic_uniforms<T: Pod>(
    device: &wgpu::Device,
    label: &str,
    parts: &[T],
) -> (wgpu::Buffer, u64) {
    let stride = (size_of::<T>() as u64)
        .next_multiple_of(device.limits().min_uniform_buffer_offset_alignment as u64);
    let mut bytes = vec![0u8; (stride * parts.len().max(1) as u64) as usize];
    for (i, part) in parts.iter().enumerate() {
        let at = i * stride as usize;
        bytes[at..at + size_of::<T>()].copy_from_slice(bytemuck::bytes_of(part));
    }
    let buffer = wgpu::util::DeviceExt::create_buffer_init(
        device,
        &wgpu::util::BufferInitDescriptor {
            label: Some(label),
            contents: &bytes,
            usage: wgpu::BufferUsages::UNIFORM,
        },
    );
    (buffer, stride)
}

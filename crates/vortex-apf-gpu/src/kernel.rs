//! The host side every compute kernel shares: the dispatch limit, the loop budget of one
//! invocation, its buffers, its one bind group (the scene's four bindings, a per-band uniform at
//! a dynamic offset, its outputs), and the encoding of one band of rows. The field and the basin
//! map differ only in their uniform, their outputs and how they read them back.

use super::model::scene_bind_entries;
use super::GpuError;

/// `@workgroup_size(8, 8)` in every kernel.
pub const WORKGROUP: u32 = 8;

/// Loop iterations one invocation may run, all of its loops together. Mesa's llvmpipe (the
/// lavapipe Vulkan driver, and llvmpipe under GL) ends every loop of an invocation, silently,
/// once they have run this many iterations between them (`LP_MAX_TGSI_LOOP_ITERATIONS` in
/// gallivm's lp_bld_limits.h): a robot of the basin map that walks a few thousand records per
/// step would stop, with a wrong outcome, after a few dozen steps. Every kernel keeps under it
/// on every adapter, so that no result depends on the driver.
pub const MAX_LOOP_ITERATIONS: u64 = 65535;

/// Refuses a grid wider than one dispatch can cover.
pub fn check_columns(width: u32, limits: &wgpu::Limits) -> Result<(), GpuError> {
    let max_groups = limits.max_compute_workgroups_per_dimension;
    if width.div_ceil(WORKGROUP) > max_groups {
        return Err(GpuError::TooLarge(format!(
            "{width} columns need more than {max_groups} workgroups in one dispatch"
        )));
    }
    Ok(())
}

/// Bands of `rows_per_band` rows (the last one shorter) over `height` rows: (first row, rows).
pub fn row_bands(height: u32, rows_per_band: u32) -> impl Iterator<Item = (u32, u32)> {
    (0..height.div_ceil(rows_per_band)).map(move |b| {
        let row0 = b * rows_per_band;
        (row0, rows_per_band.min(height - row0))
    })
}

/// A buffer the kernel writes and the host copies out of.
pub fn output_buffer(device: &wgpu::Device, label: &str, bytes: u64) -> wgpu::Buffer {
    device.create_buffer(&wgpu::BufferDescriptor {
        label: Some(label),
        size: bytes,
        usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_SRC,
        mapped_at_creation: false,
    })
}

/// A buffer the host maps to read an output back.
pub fn staging_buffer(device: &wgpu::Device, label: &str, bytes: u64) -> wgpu::Buffer {
    device.create_buffer(&wgpu::BufferDescriptor {
        label: Some(label),
        size: bytes,
        usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
        mapped_at_creation: false,
    })
}

/// What a kernel's bind group holds besides the scene: the bands' uniforms (one `band_size`
/// window of them bound at a time) and the outputs.
pub struct KernelBindings<'a> {
    pub scene: &'a [wgpu::Buffer; 4],
    pub bands: &'a wgpu::Buffer,
    pub band_size: usize,
    pub outputs: &'a [&'a wgpu::Buffer],
    /// Read-only buffers of the kernel's own, bound after the outputs.
    pub inputs: &'a [&'a wgpu::Buffer],
}

/// The bind group of [`super::model::kernel_layout`]: bindings 0–3 the scene, 4 the band's
/// uniform, 5 on the outputs, then the inputs.
pub fn bind_group(
    device: &wgpu::Device,
    layout: &wgpu::BindGroupLayout,
    label: &str,
    b: &KernelBindings<'_>,
) -> wgpu::BindGroup {
    let mut entries = scene_bind_entries(b.scene).to_vec();
    entries.push(wgpu::BindGroupEntry {
        binding: 4,
        resource: wgpu::BindingResource::Buffer(wgpu::BufferBinding {
            buffer: b.bands,
            offset: 0,
            size: wgpu::BufferSize::new(b.band_size as u64),
        }),
    });
    entries.extend(
        (5..)
            .zip(b.outputs.iter().chain(b.inputs))
            .map(|(binding, output)| wgpu::BindGroupEntry {
                binding,
                resource: output.as_entire_binding(),
            }),
    );
    device.create_bind_group(&wgpu::BindGroupDescriptor {
        label: Some(label),
        layout,
        entries: &entries,
    })
}

/// One band's dispatch: the band's uniform at `offset` bytes, `width` × `rows` invocations.
pub struct Band<'a> {
    pub label: &'a str,
    pub pipeline: &'a wgpu::ComputePipeline,
    pub bind_group: &'a wgpu::BindGroup,
    pub offset: u64,
    pub width: u32,
    pub rows: u32,
}

/// An encoder holding the band's compute pass; the caller adds copies and submits it.
pub fn encode_band(device: &wgpu::Device, band: &Band<'_>) -> wgpu::CommandEncoder {
    let mut encoder = device.create_command_encoder(&wgpu::CommandEncoderDescriptor {
        label: Some(band.label),
    });
    {
        let mut pass = encoder.begin_compute_pass(&wgpu::ComputePassDescriptor {
            label: Some(band.label),
            timestamp_writes: None,
        });
        pass.set_pipeline(band.pipeline);
        pass.set_bind_group(0, band.bind_group, &[band.offset as u32]);
        pass.dispatch_workgroups(
            band.width.div_ceil(WORKGROUP),
            band.rows.div_ceil(WORKGROUP),
            1,
        );
    }
    encoder
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bands_cover_every_row_once() {
        let bands: Vec<_> = row_bands(10, 4).collect();
        assert_eq!(bands, [(0, 4), (4, 4), (8, 2)]);
        assert_eq!(row_bands(8, 8).count(), 1);
    }

    #[test]
    fn grids_wider_than_a_dispatch_are_refused() {
        let limits = wgpu::Limits::default();
        let widest = limits.max_compute_workgroups_per_dimension * WORKGROUP;
        assert!(check_columns(widest, &limits).is_ok());
        let e = check_columns(widest + 1, &limits).unwrap_err().to_string();
        assert!(e.contains("workgroups"), "{e}");
    }
}

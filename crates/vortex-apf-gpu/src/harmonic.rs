//! The harmonic solve on the GPU: each level of the model's coarse-to-fine pyramid relaxed by the
//! red-black over-relaxation kernel of `shaders/harmonic.wgsl`, in f32, which log space makes enough
//! (`vortex_apf_model::harmonic`). Each cell holds v as a pair of f32s, hi + lo (`split`), so
//! that v hundreds below zero still moves by less than the tolerance.
//!
//! The pyramid, the starting values and the prolongation between levels are the model's
//! ([`solve_levels`]), so the GPU and the f64 reference start every level from the same values
//! and stop on the same rule; only the sweeps differ, and only by f32 rounding. Sweeps go out in
//! batches of [`BATCH`] (two dispatches each); the kernel skips every sweep after the first quiet
//! one, and the host reads the batch's changes to learn where that was.

use bytemuck::{Pod, Zeroable};
use vortex_apf_model::harmonic::{
    solve::{omega, padded_kinds},
    solve_levels, HarmonicGrid, HarmonicSettings, Relaxed, Solution, UNREACHED_LOG,
};

use crate::context::GpuContext;
use crate::GpuError;

/// The kernel, composed of nothing else: the solve reads cells, not the field model.
pub const HARMONIC_SHADER: &str = include_str!("../../../shaders/harmonic.wgsl");

/// `@workgroup_size(16, 16)` of the kernel (mirrored in the shader).
pub const HARMONIC_WORKGROUP: u32 = 16;

/// Sweeps per submission: each batch ends with one small read-back of its changes.
pub const BATCH: u32 = 32;

/// Bytes between two sweeps' uniforms: the dynamic-offset alignment every adapter accepts.
const PARAMS_STRIDE: u64 = 256;

/// One half-sweep's uniform (mirrors `SweepParams` in the shader, tied by the naga test).
#[repr(C)]
#[derive(Debug, Clone, Copy, Pod, Zeroable)]
pub struct SweepParams {
    pub width: u32,
    pub height: u32,
    pub parity: u32,
    pub sweep: u32,
    pub tolerance: f32,
    pub omega: f32,
    pub _pad: [u32; 2],
}

/// The compiled kernel and its bind group layout.
pub struct HarmonicPipeline {
    pipeline: wgpu::ComputePipeline,
    layout: wgpu::BindGroupLayout,
}

impl HarmonicPipeline {
    pub fn new(ctx: &GpuContext) -> HarmonicPipeline {
        let device = &ctx.device;
        let storage = |binding, read_only| wgpu::BindGroupLayoutEntry {
            binding,
            visibility: wgpu::ShaderStages::COMPUTE,
            ty: wgpu::BindingType::Buffer {
                ty: wgpu::BufferBindingType::Storage { read_only },
                has_dynamic_offset: false,
                min_binding_size: None,
            },
            count: None,
        };
        let uniform = wgpu::BindGroupLayoutEntry {
            binding: 0,
            visibility: wgpu::ShaderStages::COMPUTE,
            ty: wgpu::BindingType::Buffer {
                ty: wgpu::BufferBindingType::Uniform,
                has_dynamic_offset: true,
                min_binding_size: wgpu::BufferSize::new(size_of::<SweepParams>() as u64),
            },
            count: None,
        };
        let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("harmonic"),
            entries: &[
                uniform,
                storage(1, true),
                storage(2, false),
                storage(3, false),
            ],
        });
        let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("harmonic.wgsl"),
            source: wgpu::ShaderSource::Wgsl(HARMONIC_SHADER.into()),
        });
        let pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("harmonic"),
            bind_group_layouts: &[Some(&layout)],
            immediate_size: 0,
        });
        let pipeline = device.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
            label: Some("harmonic half-sweep"),
            layout: Some(&pipeline_layout),
            module: &module,
            entry_point: Some("half_sweep"),
            compilation_options: Default::default(),
            cache: None,
        });
        HarmonicPipeline { pipeline, layout }
    }

    /// Solves `grid` as `vortex_apf_model::harmonic::solve` does, each level on the GPU.
    /// A grid beyond the adapter's limits is refused before any work.
    pub fn solve(
        &self,
        ctx: &GpuContext,
        grid: &HarmonicGrid,
        settings: &HarmonicSettings,
    ) -> Result<Solution, GpuError> {
        check_limits(grid, &ctx.device.limits())?;
        solve_levels(grid, settings, |level, v, s| self.relax(ctx, level, v, s))
    }

    /// Relaxes one level's padded `v` in place until the stopping rule holds.
    fn relax(
        &self,
        ctx: &GpuContext,
        level: &HarmonicGrid,
        v: &mut [f64],
        settings: &HarmonicSettings,
    ) -> Result<Relaxed, GpuError> {
        let buffers = LevelBuffers::new(ctx, &self.layout, level, v, settings);
        let mut relaxed = Relaxed {
            sweeps: 0,
            change: f64::INFINITY,
            converged: false,
        };
        while relaxed.sweeps < settings.max_sweeps {
            let batch = BATCH.min(settings.max_sweeps - relaxed.sweeps);
            let changes = self.run_batch(ctx, &buffers, batch)?;
            match changes
                .iter()
                .position(|&c| (c as f64) < settings.tolerance)
            {
                Some(s) => {
                    relaxed.sweeps += s as u32 + 1;
                    relaxed.change = changes[s] as f64;
                    relaxed.converged = true;
                    break;
                }
                None => {
                    relaxed.sweeps += batch;
                    relaxed.change = changes[batch as usize - 1] as f64;
                }
            }
        }
        let solved: Vec<[f32; 2]> = ctx.read_mapped(&buffers.read_v(ctx), |bytes| {
            bytemuck::cast_slice(bytes).to_vec()
        })?;
        for (out, &[hi, lo]) in v.iter_mut().zip(&solved) {
            *out = hi as f64 + lo as f64;
        }
        Ok(relaxed)
    }

    /// `batch` sweeps in one submission; the largest change of each.
    fn run_batch(
        &self,
        ctx: &GpuContext,
        b: &LevelBuffers,
        batch: u32,
    ) -> Result<Vec<f32>, GpuError> {
        let mut encoder = ctx
            .device
            .create_command_encoder(&wgpu::CommandEncoderDescriptor {
                label: Some("harmonic batch"),
            });
        encoder.clear_buffer(&b.changes, 0, None);
        {
            let mut pass = encoder.begin_compute_pass(&wgpu::ComputePassDescriptor {
                label: Some("harmonic sweeps"),
                timestamp_writes: None,
            });
            pass.set_pipeline(&self.pipeline);
            for half in 0..2 * batch as u64 {
                pass.set_bind_group(0, &b.bind_group, &[(half * PARAMS_STRIDE) as u32]);
                pass.dispatch_workgroups(b.groups.0, b.groups.1, 1);
            }
        }
        encoder.copy_buffer_to_buffer(&b.changes, 0, &b.changes_read, 0, None);
        ctx.queue.submit([encoder.finish()]);
        ctx.read_mapped(&b.changes_read, |bytes| {
            let bits: &[u32] = bytemuck::cast_slice(bytes);
            bits[..batch as usize]
                .iter()
                .map(|&c| f32::from_bits(c))
                .collect()
        })
    }
}

/// Refuses a grid whose padded plane does not fit one storage binding, or whose dispatch is
/// wider than the adapter allows, naming the limit.
pub fn check_limits(grid: &HarmonicGrid, limits: &wgpu::Limits) -> Result<(), GpuError> {
    let (pw, ph) = (grid.width as u64 + 2, grid.height as u64 + 2);
    let bytes = pw * ph * size_of::<[f32; 2]>() as u64;
    let binding = limits
        .max_storage_buffer_binding_size
        .min(limits.max_buffer_size);
    if bytes > binding {
        return Err(GpuError::TooLarge(format!(
            "a harmonic grid of {}x{} cells needs {} MiB in one storage buffer, above the \
             adapter's max_storage_buffer_binding_size of {} MiB",
            grid.width,
            grid.height,
            bytes >> 20,
            binding >> 20
        )));
    }
    let groups = (pw.div_ceil(2))
        .div_ceil(HARMONIC_WORKGROUP as u64)
        .max(ph.div_ceil(HARMONIC_WORKGROUP as u64));
    let max_groups = limits.max_compute_workgroups_per_dimension as u64;
    if groups > max_groups {
        return Err(GpuError::TooLarge(format!(
            "a harmonic grid of {}x{} cells needs {groups} workgroups along one axis, above the \
             adapter's max_compute_workgroups_per_dimension of {max_groups}",
            grid.width, grid.height
        )));
    }
    Ok(())
}

/// v as the kernel's (hi, lo) pair: hi the nearest f32, lo the rest of a reached value (an
/// unreached one, about `OBSTACLE_LOG`, needs no more than hi).
fn split(v: f64) -> [f32; 2] {
    let hi = v as f32;
    if v > UNREACHED_LOG {
        [hi, (v - hi as f64) as f32]
    } else {
        [hi, 0.0]
    }
}

/// Every half-sweep's uniform of a batch, [`PARAMS_STRIDE`] bytes apart: red then black of
/// sweep 0, then of sweep 1, …
fn sweep_uniforms(level: &HarmonicGrid, settings: &HarmonicSettings) -> Vec<u8> {
    let (width, height) = (level.width + 2, level.height + 2);
    (0..2 * BATCH)
        .flat_map(|half| {
            let p = SweepParams {
                width,
                height,
                parity: half % 2,
                sweep: half / 2,
                tolerance: settings.tolerance as f32,
                omega: omega(level) as f32,
                _pad: [0; 2],
            };
            let mut bytes = bytemuck::bytes_of(&p).to_vec();
            bytes.resize(PARAMS_STRIDE as usize, 0);
            bytes
        })
        .collect()
}

/// The kernel's bind group: one uniform window (moved by the dynamic offset), the kinds, v and
/// the changes.
fn bind_group(
    device: &wgpu::Device,
    layout: &wgpu::BindGroupLayout,
    [params, kinds, v, changes]: [&wgpu::Buffer; 4],
) -> wgpu::BindGroup {
    fn whole(binding: u32, buffer: &wgpu::Buffer) -> wgpu::BindGroupEntry<'_> {
        wgpu::BindGroupEntry {
            binding,
            resource: buffer.as_entire_binding(),
        }
    }
    device.create_bind_group(&wgpu::BindGroupDescriptor {
        label: Some("harmonic"),
        layout,
        entries: &[
            wgpu::BindGroupEntry {
                binding: 0,
                resource: wgpu::BindingResource::Buffer(wgpu::BufferBinding {
                    buffer: params,
                    offset: 0,
                    size: wgpu::BufferSize::new(size_of::<SweepParams>() as u64),
                }),
            },
            whole(1, kinds),
            whole(2, v),
            whole(3, changes),
        ],
    })
}

/// One level's buffers and bind group.
struct LevelBuffers {
    v: wgpu::Buffer,
    changes: wgpu::Buffer,
    changes_read: wgpu::Buffer,
    bind_group: wgpu::BindGroup,
    groups: (u32, u32),
    bytes: u64,
}

impl LevelBuffers {
    fn new(
        ctx: &GpuContext,
        layout: &wgpu::BindGroupLayout,
        level: &HarmonicGrid,
        v: &[f64],
        settings: &HarmonicSettings,
    ) -> LevelBuffers {
        use wgpu::util::DeviceExt;
        let device = &ctx.device;
        let (pw, ph) = (level.width + 2, level.height + 2);
        let init = |label, contents: &[u8], usage| {
            device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some(label),
                contents,
                usage,
            })
        };
        let kinds: Vec<u32> = padded_kinds(level).iter().map(|&c| c as u32).collect();
        let values: Vec<[f32; 2]> = v.iter().map(|&x| split(x)).collect();
        use wgpu::BufferUsages as U;
        let params = init(
            "harmonic params",
            &sweep_uniforms(level, settings),
            U::UNIFORM,
        );
        let kinds = init("harmonic kinds", bytemuck::cast_slice(&kinds), U::STORAGE);
        let v = init(
            "harmonic v",
            bytemuck::cast_slice(&values),
            U::STORAGE | U::COPY_SRC,
        );
        let changes_bytes = BATCH as u64 * 4;
        // Cleared by each batch, so COPY_DST besides the kernel's output usages.
        let changes = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("harmonic changes"),
            size: changes_bytes,
            usage: U::STORAGE | U::COPY_SRC | U::COPY_DST,
            mapped_at_creation: false,
        });
        let changes_read =
            crate::kernel::staging_buffer(device, "harmonic changes read", changes_bytes);
        let bind_group = bind_group(device, layout, [&params, &kinds, &v, &changes]);
        LevelBuffers {
            groups: (
                pw.div_ceil(2).div_ceil(HARMONIC_WORKGROUP),
                ph.div_ceil(HARMONIC_WORKGROUP),
            ),
            bytes: size_of_val(values.as_slice()) as u64,
            v,
            changes,
            changes_read,
            bind_group,
        }
    }

    /// A staging copy of the level's v, after everything submitted so far.
    fn read_v(&self, ctx: &GpuContext) -> wgpu::Buffer {
        let staging = crate::kernel::staging_buffer(&ctx.device, "harmonic v read", self.bytes);
        let mut encoder = ctx
            .device
            .create_command_encoder(&wgpu::CommandEncoderDescriptor {
                label: Some("harmonic read"),
            });
        encoder.copy_buffer_to_buffer(&self.v, 0, &staging, 0, None);
        ctx.queue.submit([encoder.finish()]);
        staging
    }
}

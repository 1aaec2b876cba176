//! The LIC pipeline: one quad over the plot whose fragment shader (shaders/lic.wgsl) integrates
//! each pixel's streamline. Over the heatmap it multiplies the colours below (a blend by the
//! destination colour); alone it draws grey. An animation may instead keep the texture from
//! frame to frame and composite it (`lic_kept`), with the same blends.

use bytemuck::{Pod, Zeroable};
use half::slice::HalfFloatSliceExt;
use wgpu::util::DeviceExt;

use super::instances::InstanceChunks;
use super::lic::LicLayer;
use super::pipelines::{
    blended_quad_pipelines, linear_sampler, sampler_entry, texture_entry, texture_with_data,
    uniform_entry,
};
use super::RenderError;

const SHADER: &str = include_str!("../../../shaders/lic.wgsl");

/// Mirrors `Lic` in shaders/lic.wgsl.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Pod, Zeroable)]
pub struct LicUniform {
    pub rect_min: [f32; 2],
    pub rect_size: [f32; 2],
    pub px_per_world: [f32; 2],
    pub step: f32,
    pub steps: u32,
    pub grain: f32,
    pub contrast: f32,
    pub seed: u32,
    pub _pad: u32,
}

/// Mirrors `Quad` in shaders/lic.wgsl: the plot's corners.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Pod, Zeroable)]
struct LicQuad {
    min: [f32; 2],
    max: [f32; 2],
}

const ATTRIBUTES: [wgpu::VertexAttribute; 2] =
    wgpu::vertex_attr_array![0 => Float32x2, 1 => Float32x2];

/// Multiplies the target's colour by the shader's output and keeps its alpha.
const MULTIPLY: wgpu::BlendState = wgpu::BlendState {
    color: wgpu::BlendComponent {
        src_factor: wgpu::BlendFactor::Dst,
        dst_factor: wgpu::BlendFactor::Zero,
        operation: wgpu::BlendOperation::Add,
    },
    alpha: wgpu::BlendComponent {
        src_factor: wgpu::BlendFactor::Zero,
        dst_factor: wgpu::BlendFactor::One,
        operation: wgpu::BlendOperation::Add,
    },
};

/// How a tinting layer's texture is blended into the figure, then a grey one's.
pub(crate) const BLENDS: [wgpu::BlendState; 2] =
    [MULTIPLY, wgpu::BlendState::PREMULTIPLIED_ALPHA_BLENDING];

pub struct LicPass {
    /// Tinting, then grey.
    pipelines: Vec<wgpu::RenderPipeline>,
    layout: wgpu::BindGroupLayout,
    sampler: wgpu::Sampler,
}

/// A LIC layer ready to draw: the pipeline, its bind group and the plot's quad.
pub struct LicFrame {
    pipeline: wgpu::RenderPipeline,
    group: wgpu::BindGroup,
    quad: InstanceChunks,
}

/// Pipelines drawing the plot's quad with shaders/lic.wgsl's fragment entry points `entries`,
/// each with its blend, into targets of `format`, with the bind groups `group` lays out.
pub(crate) fn lic_pipelines(
    device: &wgpu::Device,
    viewport: &wgpu::BindGroupLayout,
    group: &wgpu::BindGroupLayout,
    format: wgpu::TextureFormat,
    entries: &[(&str, Option<wgpu::BlendState>)],
) -> Vec<wgpu::RenderPipeline> {
    let instance = wgpu::VertexBufferLayout {
        array_stride: size_of::<LicQuad>() as u64,
        step_mode: wgpu::VertexStepMode::Instance,
        attributes: &ATTRIBUTES,
    };
    blended_quad_pipelines(
        device,
        "lic",
        SHADER,
        &[Some(viewport), Some(group)],
        instance,
        format,
        entries,
    )
}

/// The index of a layer's pipeline in a tinting-then-grey pair.
pub(crate) fn look_index(layer: &LicLayer) -> usize {
    usize::from(!layer.tint)
}

impl LicPass {
    pub fn new(
        device: &wgpu::Device,
        viewport: &wgpu::BindGroupLayout,
        format: wgpu::TextureFormat,
    ) -> LicPass {
        let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("lic"),
            entries: &[
                uniform_entry(0, wgpu::ShaderStages::FRAGMENT),
                texture_entry(1),
                sampler_entry(2),
            ],
        });
        let [tint, grey] = BLENDS.map(Some);
        let entries = [("fs_tint", tint), ("fs_grey", grey)];
        LicPass {
            pipelines: lic_pipelines(device, viewport, &layout, format, &entries),
            layout,
            sampler: linear_sampler(device, "lic"),
        }
    }

    /// The layout of the bind group [`LicPass::prepare`] makes, for pipelines of another target.
    pub(crate) fn layout(&self) -> &wgpu::BindGroupLayout {
        &self.layout
    }

    /// Uploads the layer's directions, weights and coverage (half floats, which every adapter
    /// filters) and its constants.
    pub fn prepare(
        &self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        layer: &LicLayer,
        chunk_bytes: u64,
    ) -> Result<LicFrame, RenderError> {
        let pipeline = &self.pipelines[look_index(layer)];
        self.prepare_for(device, queue, layer, pipeline, chunk_bytes)
    }

    /// [`LicPass::prepare`] for drawing with `pipeline`, which binds what this pass binds.
    pub(crate) fn prepare_for(
        &self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        layer: &LicLayer,
        pipeline: &wgpu::RenderPipeline,
        chunk_bytes: u64,
    ) -> Result<LicFrame, RenderError> {
        let cells = layer.width as usize * layer.height as usize;
        if layer.texels.len() != cells || cells == 0 {
            return Err(RenderError::BadInput(format!(
                "a {}x{} LIC layer must hold {cells} directions, not {}",
                layer.width,
                layer.height,
                layer.texels.len()
            )));
        }
        // A whole slice at once: the conversion runs four values to an instruction.
        let mut halves = vec![half::f16::ZERO; 4 * cells];
        halves.convert_from_f32_slice(bytemuck::cast_slice(&layer.texels));
        let texture = texture_with_data(
            device,
            queue,
            "lic field",
            wgpu::TextureFormat::Rgba16Float,
            [layer.width, layer.height],
            8,
            bytemuck::cast_slice(halves.reinterpret_cast()),
        )?;
        let uniform = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("lic"),
            contents: bytemuck::bytes_of(&LicUniform::of(layer)),
            usage: wgpu::BufferUsages::UNIFORM,
        });
        let view = texture.create_view(&wgpu::TextureViewDescriptor::default());
        let group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("lic"),
            layout: &self.layout,
            entries: &[
                wgpu::BindGroupEntry {
                    binding: 0,
                    resource: uniform.as_entire_binding(),
                },
                wgpu::BindGroupEntry {
                    binding: 1,
                    resource: wgpu::BindingResource::TextureView(&view),
                },
                wgpu::BindGroupEntry {
                    binding: 2,
                    resource: wgpu::BindingResource::Sampler(&self.sampler),
                },
            ],
        });
        LicFrame::new(device, pipeline.clone(), group, layer, chunk_bytes)
    }
}

impl LicFrame {
    /// `layer`'s plot drawn by `pipeline` with `group` as its second bind group.
    pub(crate) fn new(
        device: &wgpu::Device,
        pipeline: wgpu::RenderPipeline,
        group: wgpu::BindGroup,
        layer: &LicLayer,
        chunk_bytes: u64,
    ) -> Result<LicFrame, RenderError> {
        let r = layer.to_px.rect;
        let corners = [LicQuad {
            min: [r.x, r.y],
            max: [r.right(), r.bottom()],
        }];
        let quad = InstanceChunks::upload(device, "lic quad", &corners, chunk_bytes)
            .ok_or_else(|| RenderError::BadInput("a LIC layer with no plot".into()))?;
        Ok(LicFrame {
            pipeline,
            group,
            quad,
        })
    }

    pub fn draw(&self, pass: &mut wgpu::RenderPass<'_>) {
        pass.set_pipeline(&self.pipeline);
        pass.set_bind_group(1, &self.group, &[]);
        self.quad.draw(pass, self.quad.all());
    }
}

impl LicUniform {
    /// The shader's constants for a layer. The averaged noise's spread shrinks with the square
    /// root of the independent noise cells a streak crosses; `contrast` stretches it back so
    /// every streak length gives a texture of about the same contrast.
    fn of(layer: &LicLayer) -> LicUniform {
        let (step, steps) = layer.steps();
        let r = layer.to_px.rect;
        let crossed = (layer.length_px / layer.grain).max(1.0);
        LicUniform {
            rect_min: [r.x, r.y],
            rect_size: [r.w, r.h],
            px_per_world: [layer.to_px.scale_x(), layer.to_px.scale_y()],
            step,
            steps,
            grain: layer.grain,
            contrast: 0.9 * crossed.sqrt().min(12.0),
            seed: layer.seed,
            _pad: 0,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shader_validates_and_structs_match() {
        let sizes = super::super::pipelines::tests::check_shader(SHADER, &["Lic"]);
        assert_eq!(sizes, [size_of::<LicUniform>()]);
        assert_eq!(ATTRIBUTES[1].offset + 8, size_of::<LicQuad>() as u64);
    }
}

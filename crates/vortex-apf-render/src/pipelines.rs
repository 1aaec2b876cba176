//! The wgpu pieces every figure pass is built from: the common shader prefix and its viewport
//! uniform, bind-group layout entries, samplers, textures and the instanced-quad pipelines. The
//! renderer and each of its passes use them; this module uses neither.

use bytemuck::{Pod, Zeroable};

use super::RenderError;

/// Prepended to every figure shader: the viewport uniform and the colour output convention.
pub const COMMON_SHADER: &str = include_str!("../../../shaders/figure_common.wgsl");

/// The part of the figure a draw covers, in figure pixels. Mirrors `Viewport` in
/// shaders/figure_common.wgsl.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Pod, Zeroable)]
pub struct Viewport {
    pub origin: [f32; 2],
    pub size: [f32; 2],
    pub linear_output: u32,
    pub _pad: [u32; 3],
}

/// A plain (not dynamically offset) uniform buffer at `binding`, as every figure pass binds one.
pub(crate) fn uniform_entry(
    binding: u32,
    visibility: wgpu::ShaderStages,
) -> wgpu::BindGroupLayoutEntry {
    wgpu::BindGroupLayoutEntry {
        binding,
        visibility,
        ty: wgpu::BindingType::Buffer {
            ty: wgpu::BufferBindingType::Uniform,
            has_dynamic_offset: false,
            min_binding_size: None,
        },
        count: None,
    }
}

/// A filterable 2-D float texture at `binding`, read by the fragment stage.
pub(crate) fn texture_entry(binding: u32) -> wgpu::BindGroupLayoutEntry {
    wgpu::BindGroupLayoutEntry {
        binding,
        visibility: wgpu::ShaderStages::FRAGMENT,
        ty: wgpu::BindingType::Texture {
            sample_type: wgpu::TextureSampleType::Float { filterable: true },
            view_dimension: wgpu::TextureViewDimension::D2,
            multisampled: false,
        },
        count: None,
    }
}

/// A filtering sampler at `binding`, for the fragment stage.
pub(crate) fn sampler_entry(binding: u32) -> wgpu::BindGroupLayoutEntry {
    wgpu::BindGroupLayoutEntry {
        binding,
        visibility: wgpu::ShaderStages::FRAGMENT,
        ty: wgpu::BindingType::Sampler(wgpu::SamplerBindingType::Filtering),
        count: None,
    }
}

/// A sampler with bilinear filtering, clamped to the edge.
pub(crate) fn linear_sampler(device: &wgpu::Device, label: &str) -> wgpu::Sampler {
    device.create_sampler(&wgpu::SamplerDescriptor {
        label: Some(label),
        mag_filter: wgpu::FilterMode::Linear,
        min_filter: wgpu::FilterMode::Linear,
        ..Default::default()
    })
}

/// A pipeline drawing instanced quads (6 vertices per instance) with premultiplied blending.
pub(crate) fn quad_pipeline(
    device: &wgpu::Device,
    label: &str,
    shader_body: &str,
    layouts: &[Option<&wgpu::BindGroupLayout>],
    instance: wgpu::VertexBufferLayout,
    format: wgpu::TextureFormat,
) -> wgpu::RenderPipeline {
    let mut pipelines = quad_pipelines(
        device,
        label,
        shader_body,
        layouts,
        instance,
        format,
        &["fs_main"],
    );
    pipelines.remove(0)
}

/// [`quad_pipeline`] once per fragment entry point of one shader, in the order given.
pub(crate) fn quad_pipelines(
    device: &wgpu::Device,
    label: &str,
    shader_body: &str,
    layouts: &[Option<&wgpu::BindGroupLayout>],
    instance: wgpu::VertexBufferLayout,
    format: wgpu::TextureFormat,
    fragment_entries: &[&str],
) -> Vec<wgpu::RenderPipeline> {
    let premultiplied: Vec<(&str, Option<wgpu::BlendState>)> = fragment_entries
        .iter()
        .map(|&e| (e, Some(wgpu::BlendState::PREMULTIPLIED_ALPHA_BLENDING)))
        .collect();
    blended_quad_pipelines(
        device,
        label,
        shader_body,
        layouts,
        instance,
        format,
        &premultiplied,
    )
}

/// [`quad_pipelines`] with a blend of each entry point's own (`None`: the output replaces the
/// target's texel).
pub(crate) fn blended_quad_pipelines(
    device: &wgpu::Device,
    label: &str,
    shader_body: &str,
    layouts: &[Option<&wgpu::BindGroupLayout>],
    instance: wgpu::VertexBufferLayout,
    format: wgpu::TextureFormat,
    fragment_entries: &[(&str, Option<wgpu::BlendState>)],
) -> Vec<wgpu::RenderPipeline> {
    let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
        label: Some(label),
        source: wgpu::ShaderSource::Wgsl(compose(shader_body).into()),
    });
    let layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
        label: Some(label),
        bind_group_layouts: layouts,
        immediate_size: 0,
    });
    let buffers = [Some(instance)];
    fragment_entries
        .iter()
        .map(|&(entry, blend)| {
            device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
                label: Some(label),
                layout: Some(&layout),
                vertex: wgpu::VertexState {
                    module: &module,
                    entry_point: Some("vs_main"),
                    compilation_options: Default::default(),
                    buffers: &buffers,
                },
                primitive: wgpu::PrimitiveState::default(),
                depth_stencil: None,
                multisample: wgpu::MultisampleState::default(),
                fragment: Some(wgpu::FragmentState {
                    module: &module,
                    entry_point: Some(entry),
                    compilation_options: Default::default(),
                    targets: &[Some(wgpu::ColorTargetState {
                        format,
                        blend,
                        write_mask: wgpu::ColorWrites::ALL,
                    })],
                }),
                multiview_mask: None,
                cache: None,
            })
        })
        .collect()
}

/// A figure shader as compiled: the common part, then the pass' own.
pub fn compose(shader_body: &str) -> String {
    format!("{COMMON_SHADER}\n{shader_body}")
}

/// A 2-D texture filled from `data` (rows of `width × bytes_per_texel`, tightly packed).
pub(crate) fn texture_with_data(
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    label: &str,
    format: wgpu::TextureFormat,
    size: [u32; 2],
    bytes_per_texel: u32,
    data: &[u8],
) -> Result<wgpu::Texture, RenderError> {
    let max = device.limits().max_texture_dimension_2d;
    if size[0] > max || size[1] > max {
        return Err(RenderError::TooLarge(format!(
            "the {label} texture is {}x{}, beyond the adapter's largest texture side {max}",
            size[0], size[1]
        )));
    }
    let extent = wgpu::Extent3d {
        width: size[0],
        height: size[1],
        depth_or_array_layers: 1,
    };
    let texture = device.create_texture(&wgpu::TextureDescriptor {
        label: Some(label),
        size: extent,
        mip_level_count: 1,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format,
        usage: wgpu::TextureUsages::TEXTURE_BINDING | wgpu::TextureUsages::COPY_DST,
        view_formats: &[],
    });
    queue.write_texture(
        wgpu::TexelCopyTextureInfo {
            texture: &texture,
            mip_level: 0,
            origin: wgpu::Origin3d::ZERO,
            aspect: wgpu::TextureAspect::All,
        },
        data,
        wgpu::TexelCopyBufferLayout {
            offset: 0,
            bytes_per_row: Some(size[0] * bytes_per_texel),
            rows_per_image: None,
        },
        extent,
    );
    Ok(texture)
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use wgpu::naga;

    /// Parses and validates a figure shader, and returns the byte size of each named struct.
    pub(crate) fn check_shader(body: &str, structs: &[&str]) -> Vec<usize> {
        let module = vortex_apf_gpu::shader_check::validated(&compose(body));
        let mut layouter = naga::proc::Layouter::default();
        layouter.update(module.to_ctx()).unwrap();
        structs
            .iter()
            .map(|name| {
                let (handle, _) = module
                    .types
                    .iter()
                    .find(|(_, t)| t.name.as_deref() == Some(*name))
                    .unwrap_or_else(|| panic!("no struct {name}"));
                layouter[handle].size as usize
            })
            .collect()
    }

    #[test]
    fn viewport_matches_the_shader() {
        let sizes = check_shader("", &["Viewport"]);
        assert_eq!(sizes, [size_of::<Viewport>()]);
    }
}

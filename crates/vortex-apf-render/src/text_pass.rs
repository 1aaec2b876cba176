//! The text pipeline: glyph quads sampling the frame's coverage atlas.

use super::instances::InstanceChunks;
use super::pipelines::{
    linear_sampler, quad_pipeline, sampler_entry, texture_entry, texture_with_data,
};
use super::text::{GlyphAtlas, GlyphInstance, TextItem};
use super::RenderError;

const SHADER: &str = include_str!("../../../shaders/text.wgsl");

pub struct TextPass {
    pipeline: wgpu::RenderPipeline,
    atlas_layout: wgpu::BindGroupLayout,
    sampler: wgpu::Sampler,
}

pub struct TextFrame {
    atlas: wgpu::BindGroup,
    glyphs: InstanceChunks,
}

const ATTRIBUTES: [wgpu::VertexAttribute; 6] = wgpu::vertex_attr_array![
    0 => Float32x2, 1 => Float32x2, 2 => Float32x2, 3 => Float32x2, 4 => Float32x2, 5 => Float32x4,
];

impl TextPass {
    pub fn new(
        device: &wgpu::Device,
        viewport: &wgpu::BindGroupLayout,
        format: wgpu::TextureFormat,
    ) -> TextPass {
        let atlas_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("glyph atlas"),
            entries: &[texture_entry(0), sampler_entry(1)],
        });
        // Glyphs sit on whole pixels, so linear filtering reads texels exactly; it only blends
        // for text turned by anything but a multiple of 90°.
        let sampler = linear_sampler(device, "glyph atlas");
        let instance = wgpu::VertexBufferLayout {
            array_stride: size_of::<GlyphInstance>() as u64,
            step_mode: wgpu::VertexStepMode::Instance,
            attributes: &ATTRIBUTES,
        };
        let pipeline = quad_pipeline(
            device,
            "text",
            SHADER,
            &[Some(viewport), Some(&atlas_layout)],
            instance,
            format,
        );
        TextPass {
            pipeline,
            atlas_layout,
            sampler,
        }
    }

    /// Rasterises the frame's glyphs into an atlas and uploads it with the quads.
    pub fn prepare(
        &self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        texts: &[TextItem],
        chunk_bytes: u64,
    ) -> Result<Option<TextFrame>, RenderError> {
        let atlas = GlyphAtlas::build(texts);
        let Some(glyphs) = InstanceChunks::upload(device, "glyphs", &atlas.glyphs, chunk_bytes)
        else {
            return Ok(None);
        };
        let texture = texture_with_data(
            device,
            queue,
            "glyph atlas",
            wgpu::TextureFormat::R8Unorm,
            [atlas.width, atlas.height],
            1,
            &atlas.coverage,
        )?;
        let view = texture.create_view(&wgpu::TextureViewDescriptor::default());
        let group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("glyph atlas"),
            layout: &self.atlas_layout,
            entries: &[
                wgpu::BindGroupEntry {
                    binding: 0,
                    resource: wgpu::BindingResource::TextureView(&view),
                },
                wgpu::BindGroupEntry {
                    binding: 1,
                    resource: wgpu::BindingResource::Sampler(&self.sampler),
                },
            ],
        });
        Ok(Some(TextFrame {
            atlas: group,
            glyphs,
        }))
    }

    pub fn draw(&self, pass: &mut wgpu::RenderPass<'_>, frame: &TextFrame) {
        pass.set_pipeline(&self.pipeline);
        pass.set_bind_group(1, &frame.atlas, &[]);
        frame.glyphs.draw(pass, frame.glyphs.all());
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shader_validates_and_attributes_cover_the_instance() {
        super::super::pipelines::tests::check_shader(SHADER, &[]);
        assert_eq!(ATTRIBUTES[5].offset + 16, size_of::<GlyphInstance>() as u64);
    }
}

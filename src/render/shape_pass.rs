//! The shape pipeline: every segment, disc, ring, triangle and box of a frame in one instanced
//! draw, in list order (later shapes over earlier ones).

use super::draw_list::ShapeInstance;
use super::renderer::{instance_buffer, quad_pipeline};

const SHADER: &str = include_str!("../../shaders/shapes.wgsl");

pub struct ShapePass {
    pipeline: wgpu::RenderPipeline,
}

pub struct ShapeFrame {
    instances: wgpu::Buffer,
    count: u32,
}

const ATTRIBUTES: [wgpu::VertexAttribute; 8] = wgpu::vertex_attr_array![
    0 => Float32x2, 1 => Float32x2, 2 => Float32x2, 3 => Float32x2,
    4 => Uint32, 5 => Uint32, 6 => Float32x4, 7 => Float32x4,
];

impl ShapePass {
    pub fn new(
        device: &wgpu::Device,
        viewport: &wgpu::BindGroupLayout,
        format: wgpu::TextureFormat,
    ) -> ShapePass {
        let instance = wgpu::VertexBufferLayout {
            array_stride: size_of::<ShapeInstance>() as u64,
            step_mode: wgpu::VertexStepMode::Instance,
            attributes: &ATTRIBUTES,
        };
        ShapePass {
            pipeline: quad_pipeline(
                device,
                "shapes",
                SHADER,
                &[Some(viewport)],
                instance,
                format,
            ),
        }
    }

    pub fn prepare(&self, device: &wgpu::Device, shapes: &[ShapeInstance]) -> Option<ShapeFrame> {
        instance_buffer(device, "shapes", shapes)
            .map(|(instances, count)| ShapeFrame { instances, count })
    }

    pub fn draw(&self, pass: &mut wgpu::RenderPass<'_>, frame: &ShapeFrame) {
        pass.set_pipeline(&self.pipeline);
        pass.set_vertex_buffer(0, frame.instances.slice(..));
        pass.draw(0..6, 0..frame.count);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shader_validates_and_attributes_cover_the_instance() {
        super::super::renderer::tests::check_shader(SHADER, &[]);
        let last = ATTRIBUTES[7];
        assert_eq!(last.offset + 16, size_of::<ShapeInstance>() as u64);
    }
}

//! The image pipeline: each [`ImageLayer`] of a frame as one quad over its rectangle (clipped to
//! its plot), its texels looked up without filtering (shaders/image.wgsl).

use bytemuck::{Pod, Zeroable};

use super::draw_list::ImageLayer;
use super::instances::InstanceChunks;
use super::pipelines::{quad_pipeline, texture_entry, texture_with_data};
use super::RenderError;

const SHADER: &str = include_str!("../../../shaders/image.wgsl");

/// Mirrors `Quad` in shaders/image.wgsl.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Pod, Zeroable)]
struct ImageQuad {
    min: [f32; 2],
    max: [f32; 2],
    image_min: [f32; 2],
    image_size: [f32; 2],
}

const ATTRIBUTES: [wgpu::VertexAttribute; 4] = wgpu::vertex_attr_array![
    0 => Float32x2, 1 => Float32x2, 2 => Float32x2, 3 => Float32x2,
];

pub struct ImagePass {
    pipeline: wgpu::RenderPipeline,
    layout: wgpu::BindGroupLayout,
}

/// A frame's images on the GPU: one bind group (its texture) per quad, in list order.
pub struct ImageFrame {
    groups: Vec<wgpu::BindGroup>,
    quads: InstanceChunks,
}

impl ImagePass {
    pub fn new(
        device: &wgpu::Device,
        viewport: &wgpu::BindGroupLayout,
        format: wgpu::TextureFormat,
    ) -> ImagePass {
        let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("image"),
            entries: &[texture_entry(0)],
        });
        let instance = wgpu::VertexBufferLayout {
            array_stride: size_of::<ImageQuad>() as u64,
            step_mode: wgpu::VertexStepMode::Instance,
            attributes: &ATTRIBUTES,
        };
        let pipeline = quad_pipeline(
            device,
            "image",
            SHADER,
            &[Some(viewport), Some(&layout)],
            instance,
            format,
        );
        ImagePass { pipeline, layout }
    }

    /// Uploads the images that show (any part inside their clip); `None` when none does.
    pub fn prepare(
        &self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        images: &[ImageLayer],
        chunk_bytes: u64,
    ) -> Result<Option<ImageFrame>, RenderError> {
        let mut groups = Vec::new();
        let mut quads = Vec::new();
        for image in images {
            check_image(image)?;
            let Some(quad) = clipped_quad(image) else {
                continue;
            };
            let texture = texture_with_data(
                device,
                queue,
                "image",
                wgpu::TextureFormat::Rgba8Unorm,
                [image.width, image.height],
                4,
                bytemuck::cast_slice(&image.texels),
            )?;
            let view = texture.create_view(&wgpu::TextureViewDescriptor::default());
            groups.push(device.create_bind_group(&wgpu::BindGroupDescriptor {
                label: Some("image"),
                layout: &self.layout,
                entries: &[wgpu::BindGroupEntry {
                    binding: 0,
                    resource: wgpu::BindingResource::TextureView(&view),
                }],
            }));
            quads.push(quad);
        }
        Ok(
            InstanceChunks::upload(device, "image quads", &quads, chunk_bytes)
                .map(|quads| ImageFrame { groups, quads }),
        )
    }

    pub fn draw(&self, pass: &mut wgpu::RenderPass<'_>, frame: &ImageFrame) {
        pass.set_pipeline(&self.pipeline);
        for (i, group) in frame.groups.iter().enumerate() {
            pass.set_bind_group(1, group, &[]);
            frame.quads.draw(pass, i as u32..i as u32 + 1);
        }
    }
}

/// Refuses an image whose texels do not fill its size, or with no size.
fn check_image(image: &ImageLayer) -> Result<(), RenderError> {
    let texels = image.width as usize * image.height as usize;
    if texels == 0 || image.texels.len() != texels {
        return Err(RenderError::BadInput(format!(
            "a {}x{} image must hold {texels} texels, not {}",
            image.width,
            image.height,
            image.texels.len()
        )));
    }
    Ok(())
}

/// The image's rectangle within its clip, with where the whole image lies; `None` when they do
/// not overlap.
fn clipped_quad(image: &ImageLayer) -> Option<ImageQuad> {
    let (r, c) = (image.rect, image.clip);
    let min = [r.x.max(c.x), r.y.max(c.y)];
    let max = [r.right().min(c.right()), r.bottom().min(c.bottom())];
    let shows = min[0] < max[0] && min[1] < max[1] && r.w > 0.0 && r.h > 0.0;
    shows.then_some(ImageQuad {
        min,
        max,
        image_min: [r.x, r.y],
        image_size: [r.w, r.h],
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::layout::Rect;

    #[test]
    fn shader_validates_and_the_quad_matches() {
        let sizes = super::super::pipelines::tests::check_shader(SHADER, &["Quad"]);
        assert_eq!(sizes, [size_of::<ImageQuad>()]);
        assert_eq!(ATTRIBUTES[3].offset + 8, size_of::<ImageQuad>() as u64);
    }

    #[test]
    fn quads_are_clipped_to_the_plot_and_keep_the_whole_image() {
        let rect = |x, y, w, h| Rect { x, y, w, h };
        let image = |r: Rect| ImageLayer {
            width: 2,
            height: 1,
            texels: vec![[0; 4]; 2],
            rect: r,
            clip: rect(10.0, 10.0, 100.0, 50.0),
        };
        let quad = clipped_quad(&image(rect(0.0, 20.0, 50.0, 100.0))).unwrap();
        assert_eq!((quad.min, quad.max), ([10.0, 20.0], [50.0, 60.0]));
        assert_eq!(
            (quad.image_min, quad.image_size),
            ([0.0, 20.0], [50.0, 100.0])
        );
        assert_eq!(clipped_quad(&image(rect(200.0, 0.0, 5.0, 5.0))), None);
        let empty = ImageLayer {
            texels: vec![],
            ..image(rect(0.0, 0.0, 1.0, 1.0))
        };
        assert!(check_image(&empty).is_err());
    }
}

//! The heatmap pipeline: the field's scaled values through a colormap, with contours, in the
//! plot rectangle; and the same colormap as the colorbar's gradient.

use bytemuck::{Pod, Zeroable};
use wgpu::util::DeviceExt;

use super::draw_list::{HeatQuad, HeatmapLayer};
use super::renderer::{instance_buffer, quad_pipeline, texture_with_data, uniform_entry};
use super::RenderError;

const SHADER: &str = include_str!("../../shaders/heatmap.wgsl");
/// Entries in the colormap lookup table the shader interpolates.
const COLORMAP_ENTRIES: usize = 256;

/// Mirrors `Heatmap` in shaders/heatmap.wgsl.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Pod, Zeroable)]
pub struct HeatmapUniform {
    pub grid_size: [f32; 2],
    pub low: f32,
    pub high: f32,
    pub contour_first: f32,
    pub contour_spacing: f32,
    pub contour_width: f32,
    pub flags: u32,
    pub contour_color: [f32; 4],
    pub window_origin: [i32; 2],
    pub _pad: [u32; 2],
}

const FILL: u32 = 1;
const CONTOURS: u32 = 2;
/// Values are packed colours, shown cell by cell (see `HeatmapLayer::raster`).
const RASTER: u32 = 4;

pub struct HeatmapPass {
    pipeline: wgpu::RenderPipeline,
    layout: wgpu::BindGroupLayout,
}

pub struct HeatmapFrame {
    group: wgpu::BindGroup,
    quads: wgpu::Buffer,
    count: u32,
}

const ATTRIBUTES: [wgpu::VertexAttribute; 3] =
    wgpu::vertex_attr_array![0 => Float32x2, 1 => Float32x2, 2 => Uint32];

impl HeatmapPass {
    pub fn new(
        device: &wgpu::Device,
        viewport: &wgpu::BindGroupLayout,
        format: wgpu::TextureFormat,
    ) -> HeatmapPass {
        let texture = |binding| wgpu::BindGroupLayoutEntry {
            binding,
            visibility: wgpu::ShaderStages::FRAGMENT,
            // Read with textureLoad and interpolated by hand: R32Float is not filterable everywhere.
            ty: wgpu::BindingType::Texture {
                sample_type: wgpu::TextureSampleType::Float { filterable: false },
                view_dimension: wgpu::TextureViewDimension::D2,
                multisampled: false,
            },
            count: None,
        };
        let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("heatmap"),
            entries: &[
                uniform_entry(0, wgpu::ShaderStages::FRAGMENT),
                texture(1),
                texture(2),
            ],
        });
        let instance = wgpu::VertexBufferLayout {
            array_stride: size_of::<HeatQuad>() as u64,
            step_mode: wgpu::VertexStepMode::Instance,
            attributes: &ATTRIBUTES,
        };
        let pipeline = quad_pipeline(
            device,
            "heatmap",
            SHADER,
            &[Some(viewport), Some(&layout)],
            instance,
            format,
        );
        HeatmapPass { pipeline, layout }
    }

    pub fn prepare(
        &self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        layer: &HeatmapLayer,
        quads: &[HeatQuad],
    ) -> Result<HeatmapFrame, RenderError> {
        let window = layer.window;
        let [wx, wy] = window.size;
        let fits = window.origin[0] + wx <= layer.width && window.origin[1] + wy <= layer.height;
        if wx == 0 || wy == 0 || !fits || layer.values.len() != window.cells() {
            return Err(RenderError::BadInput(format!(
                "heatmap window of {wx}x{wy} cells at {:?} in a {}x{} grid has {} values",
                window.origin,
                layer.width,
                layer.height,
                layer.values.len()
            )));
        }
        let values = texture_with_data(
            device,
            queue,
            "heatmap values",
            wgpu::TextureFormat::R32Float,
            window.size,
            4,
            bytemuck::cast_slice(&layer.values),
        )?;
        let table = layer.colormap.table(COLORMAP_ENTRIES);
        let colormap = texture_with_data(
            device,
            queue,
            "colormap",
            wgpu::TextureFormat::Rgba8Unorm,
            [COLORMAP_ENTRIES as u32, 1],
            4,
            bytemuck::cast_slice(&table),
        )?;
        let contours = layer.contours;
        let uniform = HeatmapUniform {
            grid_size: [layer.width as f32, layer.height as f32],
            low: layer.low,
            high: layer.high,
            contour_first: contours.map_or(0.0, |c| c.first),
            contour_spacing: contours.map_or(1.0, |c| c.spacing),
            contour_width: contours.map_or(0.0, |c| c.width),
            flags: if layer.fill { FILL } else { 0 }
                | if layer.raster { RASTER } else { 0 }
                | if contours.is_some() { CONTOURS } else { 0 },
            contour_color: contours.map_or([0.0; 4], |c| c.color),
            window_origin: window.origin.map(|v| v as i32),
            _pad: [0; 2],
        };
        let uniform = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("heatmap"),
            contents: bytemuck::bytes_of(&uniform),
            usage: wgpu::BufferUsages::UNIFORM,
        });
        let values_view = values.create_view(&wgpu::TextureViewDescriptor::default());
        let colormap_view = colormap.create_view(&wgpu::TextureViewDescriptor::default());
        let group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("heatmap"),
            layout: &self.layout,
            entries: &[
                wgpu::BindGroupEntry {
                    binding: 0,
                    resource: uniform.as_entire_binding(),
                },
                wgpu::BindGroupEntry {
                    binding: 1,
                    resource: wgpu::BindingResource::TextureView(&values_view),
                },
                wgpu::BindGroupEntry {
                    binding: 2,
                    resource: wgpu::BindingResource::TextureView(&colormap_view),
                },
            ],
        });
        let (quads, count) = instance_buffer(device, "heat quads", quads)
            .ok_or_else(|| RenderError::BadInput("a heatmap with no rectangle to fill".into()))?;
        Ok(HeatmapFrame {
            group,
            quads,
            count,
        })
    }

    pub fn draw(&self, pass: &mut wgpu::RenderPass<'_>, frame: &HeatmapFrame) {
        pass.set_pipeline(&self.pipeline);
        pass.set_bind_group(1, &frame.group, &[]);
        pass.set_vertex_buffer(0, frame.quads.slice(..));
        pass.draw(0..6, 0..frame.count);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shader_validates_and_structs_match() {
        let sizes = super::super::renderer::tests::check_shader(SHADER, &["Heatmap"]);
        assert_eq!(sizes, [size_of::<HeatmapUniform>()]);
        assert_eq!(ATTRIBUTES[2].offset + 8, size_of::<HeatQuad>() as u64);
    }
}

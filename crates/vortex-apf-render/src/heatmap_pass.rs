//! The heatmap pipeline: the field's scaled values through a colormap, with contours, in the
//! plot rectangle; and the same colormap as the colorbar's gradient.

use bytemuck::{Pod, Zeroable};
use wgpu::util::DeviceExt;

use super::draw_list::{HeatCells, HeatQuad, HeatmapLayer};
use super::instances::InstanceChunks;
use super::pipelines::{
    linear_sampler, quad_pipelines, sampler_entry, texture_entry, texture_with_data, uniform_entry,
};
use super::style::ColormapColors;
use super::RenderError;

const SHADER: &str = include_str!("../../../shaders/heatmap.wgsl");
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
    pub _pad0: u32,
    pub contour_color: [f32; 4],
    pub window_origin: [i32; 2],
    pub _pad: [u32; 2],
}

/// The shader's fragment entry points, one per combination of layers, indexed by [`Variant`].
const ENTRY_POINTS: [&str; 4] = ["fs_fill", "fs_fill_contours", "fs_contours", "fs_raster"];

/// Which entry point draws a layer.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Variant {
    Fill = 0,
    FillContours = 1,
    Contours = 2,
    Raster = 3,
}

impl Variant {
    /// The entry point for the layer's cells (raster or values) and the layers it shows.
    fn of(layer: &HeatmapLayer) -> Variant {
        let raster = matches!(layer.cells, HeatCells::Colors(_));
        match (raster, layer.fill, layer.contours.is_some()) {
            (true, _, _) => Variant::Raster,
            (false, true, false) => Variant::Fill,
            (false, true, true) => Variant::FillContours,
            // Neither colours nor contours draws nothing: contours with no ink.
            (false, false, _) => Variant::Contours,
        }
    }
}

pub struct HeatmapPass {
    pipelines: Vec<wgpu::RenderPipeline>,
    layout: wgpu::BindGroupLayout,
    sampler: wgpu::Sampler,
}

pub struct HeatmapFrame {
    variant: Variant,
    group: wgpu::BindGroup,
    quads: InstanceChunks,
}

const ATTRIBUTES: [wgpu::VertexAttribute; 3] =
    wgpu::vertex_attr_array![0 => Float32x2, 1 => Float32x2, 2 => Uint32];

impl HeatmapPass {
    /// The pipelines (one per [`Variant`]), the bind group layout and the sampler, made once
    /// per renderer and shared by every frame.
    pub fn new(
        device: &wgpu::Device,
        viewport: &wgpu::BindGroupLayout,
        format: wgpu::TextureFormat,
    ) -> HeatmapPass {
        let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("heatmap"),
            entries: &[
                uniform_entry(0, wgpu::ShaderStages::FRAGMENT),
                texture_entry(1),
                texture_entry(2),
                sampler_entry(3),
            ],
        });
        // The sampler's bilinear filter does the interpolation: on software drivers one filtered
        // sample costs much less than four loads and two mixes in the shader.
        let sampler = linear_sampler(device, "heatmap");
        let instance = wgpu::VertexBufferLayout {
            array_stride: size_of::<HeatQuad>() as u64,
            step_mode: wgpu::VertexStepMode::Instance,
            attributes: &ATTRIBUTES,
        };
        let pipelines = quad_pipelines(
            device,
            "heatmap",
            SHADER,
            &[Some(viewport), Some(&layout)],
            instance,
            format,
            &ENTRY_POINTS,
        );
        HeatmapPass {
            pipelines,
            layout,
            sampler,
        }
    }

    /// Uploads a heatmap layer (its cells, the colormap's table and the uniform) and the quads
    /// that show it, ready to draw in any number of tiles.
    pub fn prepare(
        &self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        layer: &HeatmapLayer,
        quads: &[HeatQuad],
        chunk_bytes: u64,
    ) -> Result<HeatmapFrame, RenderError> {
        check_window(layer)?;
        let values = cell_texture(device, queue, layer)?;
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
        let uniform = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("heatmap"),
            contents: bytemuck::bytes_of(&HeatmapUniform::of(layer)),
            usage: wgpu::BufferUsages::UNIFORM,
        });
        let values_view = values.create_view(&wgpu::TextureViewDescriptor::default());
        let colormap_view = colormap.create_view(&wgpu::TextureViewDescriptor::default());
        let group = self.bind_group(device, &uniform, &values_view, &colormap_view);
        let quads = InstanceChunks::upload(device, "heat quads", quads, chunk_bytes)
            .ok_or_else(|| RenderError::BadInput("a heatmap with no rectangle to fill".into()))?;
        Ok(HeatmapFrame {
            variant: Variant::of(layer),
            group,
            quads,
        })
    }

    /// The layer's bind group: its uniform, cell and colormap textures, and the shared sampler,
    /// in the order of the layout [`HeatmapPass::new`] made.
    fn bind_group(
        &self,
        device: &wgpu::Device,
        uniform: &wgpu::Buffer,
        values: &wgpu::TextureView,
        colormap: &wgpu::TextureView,
    ) -> wgpu::BindGroup {
        device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("heatmap"),
            layout: &self.layout,
            entries: &[
                wgpu::BindGroupEntry {
                    binding: 0,
                    resource: uniform.as_entire_binding(),
                },
                wgpu::BindGroupEntry {
                    binding: 1,
                    resource: wgpu::BindingResource::TextureView(values),
                },
                wgpu::BindGroupEntry {
                    binding: 2,
                    resource: wgpu::BindingResource::TextureView(colormap),
                },
                wgpu::BindGroupEntry {
                    binding: 3,
                    resource: wgpu::BindingResource::Sampler(&self.sampler),
                },
            ],
        })
    }

    /// Records the prepared layer's quads into `pass`, with the variant's pipeline.
    pub fn draw(&self, pass: &mut wgpu::RenderPass<'_>, frame: &HeatmapFrame) {
        pass.set_pipeline(&self.pipelines[frame.variant as usize]);
        pass.set_bind_group(1, &frame.group, &[]);
        frame.quads.draw(pass, frame.quads.all());
    }
}

/// Refuses a layer whose window of cells is empty, reaches outside its grid, or does not hold
/// one value per cell: the texture upload would fail, or show the wrong cells.
fn check_window(layer: &HeatmapLayer) -> Result<(), RenderError> {
    let window = layer.window;
    let [wx, wy] = window.size;
    let fits = window.origin[0] + wx <= layer.width && window.origin[1] + wy <= layer.height;
    if wx == 0 || wy == 0 || !fits || layer.cells.len() != window.cells() {
        return Err(RenderError::BadInput(format!(
            "heatmap window of {wx}x{wy} cells at {:?} in a {}x{} grid has {} values",
            window.origin,
            layer.width,
            layer.height,
            layer.cells.len()
        )));
    }
    Ok(())
}

/// The layer's window of cells as a texture: raster colours as RGBA8, scaled values as
/// normalised half floats (which the sampler can filter on every adapter).
fn cell_texture(
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    layer: &HeatmapLayer,
) -> Result<wgpu::Texture, RenderError> {
    let (label, format, texel_bytes, texels) = match &layer.cells {
        HeatCells::Colors(colors) => {
            let bytes = bytemuck::cast_slice(&opaque_texels(colors)).to_vec();
            ("heatmap colours", wgpu::TextureFormat::Rgba8Unorm, 4, bytes)
        }
        HeatCells::Values(values) => {
            let halves = normalized_half_floats(values, layer.low, layer.high);
            let bytes = bytemuck::cast_slice(&halves).to_vec();
            ("heatmap values", wgpu::TextureFormat::R16Float, 2, bytes)
        }
    };
    texture_with_data(
        device,
        queue,
        label,
        format,
        layer.window.size,
        texel_bytes,
        &texels,
    )
}

impl HeatmapUniform {
    /// The shader's constants for a layer: its grid, colour limits, contours (none drawn when
    /// it has none) and where its window of cells starts.
    fn of(layer: &HeatmapLayer) -> HeatmapUniform {
        let contours = layer.contours;
        HeatmapUniform {
            grid_size: [layer.width as f32, layer.height as f32],
            low: layer.low,
            high: layer.high,
            contour_first: contours.map_or(0.0, |c| c.first),
            contour_spacing: contours.map_or(1.0, |c| c.spacing),
            contour_width: contours.map_or(0.0, |c| c.width),
            _pad0: 0,
            contour_color: contours.map_or([0.0; 4], |c| c.color),
            window_origin: layer.window.origin.map(|v| v as i32),
            _pad: [0; 2],
        }
    }
}

/// Raster colours as opaque RGBA8 texels.
fn opaque_texels(colors: &[[u8; 3]]) -> Vec<[u8; 4]> {
    colors.iter().map(|&[r, g, b]| [r, g, b, 255]).collect()
}

/// Scaled values as half floats, 0 at `low` and 1 at `high`. Half precision is ample there (steps
/// of 1/2048 of the colorbar at most); far beyond it, where colours saturate and no contour is
/// drawn, values are only kept finite.
fn normalized_half_floats(values: &[f32], low: f32, high: f32) -> Vec<u16> {
    let span = high - low;
    values
        .iter()
        .map(|&v| {
            let t = ((v - low) / span).clamp(-HALF_LIMIT, HALF_LIMIT);
            half::f16::from_f32(t).to_bits()
        })
        .collect()
}

/// Largest normalised value kept, within half float's range (65504).
const HALF_LIMIT: f32 = 60000.0;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn values_are_normalised_to_the_colorbar_and_kept_finite() {
        let halves = normalized_half_floats(&[10.0, 20.0, 15.0, 1e30, -1e30], 10.0, 20.0);
        let back: Vec<f32> = halves
            .iter()
            .map(|&h| half::f16::from_bits(h).to_f32())
            .collect();
        assert_eq!(&back[..3], &[0.0, 1.0, 0.5]);
        assert!(back[3..]
            .iter()
            .all(|v| v.is_finite() && v.abs() >= 50000.0));
        assert_eq!(
            opaque_texels(&[[0x12, 0x34, 0x56]]),
            [[0x12, 0x34, 0x56, 255]]
        );
    }

    #[test]
    fn shader_validates_and_structs_match() {
        let sizes = super::super::pipelines::tests::check_shader(SHADER, &["Heatmap"]);
        assert_eq!(sizes, [size_of::<HeatmapUniform>()]);
        assert_eq!(ATTRIBUTES[2].offset + 8, size_of::<HeatQuad>() as u64);
    }
}

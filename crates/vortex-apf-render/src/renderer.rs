//! The figure renderer: five pipelines (heatmap, LIC, images, shapes, text) drawing a [`DrawList`] into any
//! colour target — an offscreen texture ([`super::offscreen`]) or, for a viewer, a window's
//! surface texture. Pipelines are made once per target format; each frame is uploaded with
//! [`FigureRenderer::prepare`] (or, in an animation, [`FigureRenderer::prepare_kept`]) and
//! drawn, a tile at a time, with [`FigureRenderer::draw`].

use super::draw_list::{DrawList, HeatQuad, HeatmapLayer};
use super::heatmap_pass::{HeatmapFrame, HeatmapPass};
use super::image_pass::{ImageFrame, ImagePass};
use super::instances::device_chunk_bytes;
use super::lic::LicLayer;
use super::lic_kept::KeptLic;
use super::lic_pass::{LicFrame, LicPass};
use super::pipelines::{uniform_entry, Viewport};
use super::shape_pass::{ShapeFrame, ShapePass};
use super::text_pass::{TextFrame, TextPass};
use super::RenderError;

pub struct FigureRenderer {
    format: wgpu::TextureFormat,
    /// Largest instance buffer uploaded at once; longer lists go in several.
    chunk_bytes: u64,
    viewport_layout: wgpu::BindGroupLayout,
    viewport_buffer: wgpu::Buffer,
    viewport_group: wgpu::BindGroup,
    heatmap: HeatmapPass,
    lic: LicPass,
    images: ImagePass,
    shapes: ShapePass,
    text: TextPass,
}

/// A frame's data on the GPU, ready to draw any number of times and tiles.
pub struct PreparedFrame {
    pub width: u32,
    pub height: u32,
    background: wgpu::Color,
    heatmap: Option<HeatmapFrame>,
    lic: Option<LicFrame>,
    images: Option<ImageFrame>,
    shapes: Option<ShapeFrame>,
    text: Option<TextFrame>,
}

impl FigureRenderer {
    /// Pipelines for targets of `format`. With an `*Srgb` format colours are decoded to linear
    /// before output, so the stored pixels are the same as with a plain `Rgba8Unorm` target.
    pub fn new(device: &wgpu::Device, format: wgpu::TextureFormat) -> FigureRenderer {
        let viewport_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("figure viewport"),
            entries: &[uniform_entry(0, wgpu::ShaderStages::VERTEX_FRAGMENT)],
        });
        let viewport_buffer = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("figure viewport"),
            size: size_of::<Viewport>() as u64,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let viewport_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("figure viewport"),
            layout: &viewport_layout,
            entries: &[wgpu::BindGroupEntry {
                binding: 0,
                resource: viewport_buffer.as_entire_binding(),
            }],
        });
        FigureRenderer {
            format,
            chunk_bytes: device_chunk_bytes(device),
            heatmap: HeatmapPass::new(device, &viewport_layout, format),
            lic: LicPass::new(device, &viewport_layout, format),
            images: ImagePass::new(device, &viewport_layout, format),
            shapes: ShapePass::new(device, &viewport_layout, format),
            text: TextPass::new(device, &viewport_layout, format),
            viewport_layout,
            viewport_buffer,
            viewport_group,
        }
    }

    /// This renderer with instance buffers of at most `bytes`: smaller chunks than the device
    /// needs, to check that drawing in chunks gives the same picture as drawing at once.
    pub fn with_chunk_bytes(mut self, bytes: u64) -> FigureRenderer {
        self.chunk_bytes = bytes;
        self
    }

    /// Uploads a frame: the heatmap's values and colormap, the LIC layer's directions, the
    /// images, the shapes, and the glyph atlas.
    pub fn prepare(
        &self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        list: &DrawList,
    ) -> Result<PreparedFrame, RenderError> {
        self.prepare_with(device, queue, list, |layer| {
            self.lic.prepare(device, queue, layer, self.chunk_bytes)
        })
    }

    /// A texture in which an animation's frames of `width`×`height` keep their LIC layer, for
    /// [`FigureRenderer::prepare_kept`]; `None` for a figure too large to keep one for.
    pub fn keep_lic(&self, device: &wgpu::Device, width: u32, height: u32) -> Option<KeptLic> {
        let size = [width, height];
        KeptLic::new(device, &self.lic, &self.viewport_layout, self.format, size)
    }

    /// [`FigureRenderer::prepare`] for the next frame of an animation: its LIC layer is drawn
    /// into `kept` only where it differs from the frame before's, and composited from there.
    /// The frame's pixels are those `prepare` gives.
    pub fn prepare_kept(
        &self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        list: &DrawList,
        kept: &mut KeptLic,
    ) -> Result<PreparedFrame, RenderError> {
        let [w, h] = kept.size();
        if [w, h] != [list.width, list.height] {
            return Err(RenderError::BadInput(format!(
                "a LIC texture kept for {w}x{h} figures cannot draw a {}x{} one",
                list.width, list.height
            )));
        }
        self.prepare_with(device, queue, list, |layer| {
            kept.update(device, queue, &self.lic, layer, self.chunk_bytes)
        })
    }

    /// Uploads a frame, its LIC layer (if any) through `lic`.
    fn prepare_with(
        &self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        list: &DrawList,
        lic: impl FnOnce(&LicLayer) -> Result<LicFrame, RenderError>,
    ) -> Result<PreparedFrame, RenderError> {
        let heatmap = match &list.heatmap {
            Some(layer) if !list.heat_quads.is_empty() => Some(self.heatmap.prepare(
                device,
                queue,
                layer,
                &list.heat_quads,
                self.chunk_bytes,
            )?),
            _ => None,
        };
        Ok(PreparedFrame {
            width: list.width,
            height: list.height,
            background: self.background(list),
            heatmap,
            lic: list.lic.as_ref().map(lic).transpose()?,
            images: self
                .images
                .prepare(device, queue, &list.images, self.chunk_bytes)?,
            shapes: self.shapes.prepare(device, &list.shapes, self.chunk_bytes),
            text: self
                .text
                .prepare(device, queue, &list.texts, self.chunk_bytes)?,
        })
    }

    /// The list's background as the target stores it: decoded to linear for an sRGB target.
    fn background(&self, list: &DrawList) -> wgpu::Color {
        let [r, g, b, a] = list.background.map(f64::from);
        if !self.format.is_srgb() {
            return wgpu::Color { r, g, b, a };
        }
        let lin = |c: f64| {
            if c <= 0.04045 {
                c / 12.92
            } else {
                ((c + 0.055) / 1.055).powf(2.4)
            }
        };
        wgpu::Color {
            r: lin(r),
            g: lin(g),
            b: lin(b),
            a,
        }
    }

    /// Swaps the frame's heatmap values for `layer`'s (same figure, another window of cells), so
    /// a tile can be drawn from just the cells it shows.
    pub(crate) fn replace_heatmap(
        &self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        frame: &mut PreparedFrame,
        layer: &HeatmapLayer,
        quads: &[HeatQuad],
    ) -> Result<(), RenderError> {
        frame.heatmap =
            Some(
                self.heatmap
                    .prepare(device, queue, layer, quads, self.chunk_bytes)?,
            );
        Ok(())
    }

    /// Records the frame's passes into `encoder`, drawing the part of the figure at `origin`
    /// (figure pixels) into `target`, which is that part's size. The viewport is written through
    /// the queue, so submit `encoder` before drawing another tile.
    pub fn draw(
        &self,
        queue: &wgpu::Queue,
        encoder: &mut wgpu::CommandEncoder,
        target: &wgpu::TextureView,
        target_size: [u32; 2],
        origin: [u32; 2],
        frame: &PreparedFrame,
    ) {
        let clear = wgpu::LoadOp::Clear(frame.background);
        self.record(queue, encoder, target, target_size, origin, frame, clear);
    }

    /// [`FigureRenderer::draw`] over what the target already holds (its background is not
    /// drawn): for labels and overlays on a picture another pass drew, such as a 3-D surface.
    pub(crate) fn draw_over(
        &self,
        queue: &wgpu::Queue,
        encoder: &mut wgpu::CommandEncoder,
        target: &wgpu::TextureView,
        target_size: [u32; 2],
        origin: [u32; 2],
        frame: &PreparedFrame,
    ) {
        let keep = wgpu::LoadOp::Load;
        self.record(queue, encoder, target, target_size, origin, frame, keep);
    }

    #[allow(clippy::too_many_arguments)]
    fn record(
        &self,
        queue: &wgpu::Queue,
        encoder: &mut wgpu::CommandEncoder,
        target: &wgpu::TextureView,
        target_size: [u32; 2],
        origin: [u32; 2],
        frame: &PreparedFrame,
        load: wgpu::LoadOp<wgpu::Color>,
    ) {
        let viewport = Viewport {
            origin: origin.map(|v| v as f32),
            size: target_size.map(|v| v as f32),
            linear_output: self.format.is_srgb() as u32,
            _pad: [0; 3],
        };
        queue.write_buffer(&self.viewport_buffer, 0, bytemuck::bytes_of(&viewport));
        let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("figure"),
            color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                view: target,
                depth_slice: None,
                resolve_target: None,
                ops: wgpu::Operations {
                    load,
                    store: wgpu::StoreOp::Store,
                },
            })],
            depth_stencil_attachment: None,
            timestamp_writes: None,
            occlusion_query_set: None,
            multiview_mask: None,
        });
        pass.set_bind_group(0, &self.viewport_group, &[]);
        if let Some(h) = &frame.heatmap {
            self.heatmap.draw(&mut pass, h);
        }
        if let Some(l) = &frame.lic {
            l.draw(&mut pass);
        }
        if let Some(i) = &frame.images {
            self.images.draw(&mut pass, i);
        }
        if let Some(s) = &frame.shapes {
            self.shapes.draw(&mut pass, s);
        }
        if let Some(t) = &frame.text {
            self.text.draw(&mut pass, t);
        }
    }
}

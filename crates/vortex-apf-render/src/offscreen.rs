//! Drawing a frame into offscreen textures, a tile at a time, and reading the pixels back.

use image::RgbaImage;

use super::renderer::{FigureRenderer, PreparedFrame};
use super::RenderError;
use vortex_apf_gpu::GpuContext;

/// Offscreen targets are plain RGBA8: the PNG's bytes are the texture's bytes.
pub const FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8Unorm;
/// Largest tile side, whatever the adapter allows: bounds the target and staging memory.
const MAX_TILE: u32 = 4096;

/// Draws `frame` to an image, in tiles of at most `tile` pixels a side (clamped to the adapter's
/// texture limit), so the figure may be larger than any texture.
pub fn render_tiled(
    ctx: &GpuContext,
    renderer: &FigureRenderer,
    frame: &PreparedFrame,
    tile: u32,
) -> Result<RgbaImage, RenderError> {
    pollster::block_on(render_tiled_async(ctx, renderer, frame, tile))
}

/// [`render_tiled`] for a browser, which awaits the read-back instead of blocking.
pub async fn render_tiled_async(
    ctx: &GpuContext,
    renderer: &FigureRenderer,
    frame: &PreparedFrame,
    tile: u32,
) -> Result<RgbaImage, RenderError> {
    render_tiles_async(
        ctx,
        [frame.width, frame.height],
        tile,
        |encoder, view, size, origin| renderer.draw(&ctx.queue, encoder, view, size, origin, frame),
    )
    .await
}

/// Reads back a `size` image drawn a tile at a time by `draw(encoder, target, tile_size,
/// tile_origin)`, which records passes into a [`FORMAT`] target of `tile_size` showing the part
/// of the figure at `tile_origin`. Any renderer that can draw a tile shares this readback.
pub fn render_tiles(
    ctx: &GpuContext,
    size: [u32; 2],
    tile: u32,
    draw: impl FnMut(&mut wgpu::CommandEncoder, &wgpu::TextureView, [u32; 2], [u32; 2]),
) -> Result<RgbaImage, RenderError> {
    pollster::block_on(render_tiles_async(ctx, size, tile, draw))
}

async fn render_tiles_async(
    ctx: &GpuContext,
    size: [u32; 2],
    tile: u32,
    mut draw: impl FnMut(&mut wgpu::CommandEncoder, &wgpu::TextureView, [u32; 2], [u32; 2]),
) -> Result<RgbaImage, RenderError> {
    let mut image = RgbaImage::new(size[0], size[1]);
    let row_bytes = size[0] as usize * 4;
    render_bands_async(
        ctx,
        size,
        tile,
        |encoder, view, tile_size, origin| {
            draw(encoder, view, tile_size, origin);
            Ok(())
        },
        |y0, rows| {
            let start = y0 as usize * row_bytes;
            let pixels: &mut [u8] = &mut image;
            pixels[start..start + rows.len()].copy_from_slice(rows);
            Ok(())
        },
    )
    .await?;
    Ok(image)
}

/// Draws a `size` figure a tile at a time, as [`render_tiles`] does, but holds only one band of
/// tiles: each finished band (the image's full width, one tile high, the last one shorter) goes
/// to `band(first_row, rows)` as tightly packed RGBA8 rows, top band first. A figure of any size
/// can so be written out while it is drawn. `draw` may fail, which stops the drawing.
pub fn render_bands(
    ctx: &GpuContext,
    size: [u32; 2],
    tile: u32,
    draw: impl FnMut(
        &mut wgpu::CommandEncoder,
        &wgpu::TextureView,
        [u32; 2],
        [u32; 2],
    ) -> Result<(), RenderError>,
    band: impl FnMut(u32, &[u8]) -> Result<(), RenderError>,
) -> Result<(), RenderError> {
    pollster::block_on(render_bands_async(ctx, size, tile, draw, band))
}

async fn render_bands_async(
    ctx: &GpuContext,
    size: [u32; 2],
    tile: u32,
    mut draw: impl FnMut(
        &mut wgpu::CommandEncoder,
        &wgpu::TextureView,
        [u32; 2],
        [u32; 2],
    ) -> Result<(), RenderError>,
    mut band: impl FnMut(u32, &[u8]) -> Result<(), RenderError>,
) -> Result<(), RenderError> {
    let [width, height] = size;
    let target = TileTarget::new(ctx, size, tile);
    let [tw, th] = target.size;
    let mut rows = vec![0u8; width as usize * th as usize * 4];
    for y0 in (0..height).step_by(th as usize) {
        let band_height = th.min(height - y0);
        for x0 in (0..width).step_by(tw as usize) {
            let mut encoder = ctx
                .device
                .create_command_encoder(&wgpu::CommandEncoderDescriptor {
                    label: Some("figure tile"),
                });
            draw(&mut encoder, &target.view, [tw, th], [x0, y0])?;
            target.copy_to_staging(&mut encoder);
            ctx.queue.submit([encoder.finish()]);
            let tile_width = tw.min(width - x0);
            read_tile(
                ctx,
                &target.staging,
                target.padded_row,
                x0,
                [tile_width, band_height],
                width,
                &mut rows,
            )
            .await?;
        }
        band(y0, &rows[..width as usize * band_height as usize * 4])?;
    }
    Ok(())
}

/// The one tile-sized render target every tile of a figure is drawn into, and the staging
/// buffer it is copied to for reading back. Made once per figure, so drawing many tiles
/// allocates nothing more.
struct TileTarget {
    texture: wgpu::Texture,
    view: wgpu::TextureView,
    staging: wgpu::Buffer,
    /// The tile's side lengths: `tile` clamped to the adapter's limit and to the figure.
    size: [u32; 2],
    /// A staging row's bytes, padded to wgpu's copy alignment.
    padded_row: u32,
}

impl TileTarget {
    /// A target for tiles of at most `tile` pixels a side (clamped to the adapter's texture
    /// limit and [`MAX_TILE`]) of a `size` figure.
    fn new(ctx: &GpuContext, size: [u32; 2], tile: u32) -> TileTarget {
        let [width, height] = size;
        let tile = tile.clamp(
            1,
            ctx.device.limits().max_texture_dimension_2d.min(MAX_TILE),
        );
        let (tw, th) = (tile.min(width), tile.min(height));
        let texture = ctx.device.create_texture(&wgpu::TextureDescriptor {
            label: Some("figure tile"),
            size: wgpu::Extent3d {
                width: tw,
                height: th,
                depth_or_array_layers: 1,
            },
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format: FORMAT,
            usage: wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC,
            view_formats: &[],
        });
        let view = texture.create_view(&wgpu::TextureViewDescriptor::default());
        let padded_row = (tw * 4).next_multiple_of(wgpu::COPY_BYTES_PER_ROW_ALIGNMENT);
        let staging = ctx.device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("figure readback"),
            size: padded_row as u64 * th as u64,
            usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        TileTarget {
            texture,
            view,
            staging,
            size: [tw, th],
            padded_row,
        }
    }

    /// Records the copy of the whole drawn tile into the staging buffer, to be read back once
    /// the encoder is submitted.
    fn copy_to_staging(&self, encoder: &mut wgpu::CommandEncoder) {
        let [tw, th] = self.size;
        encoder.copy_texture_to_buffer(
            wgpu::TexelCopyTextureInfo {
                texture: &self.texture,
                mip_level: 0,
                origin: wgpu::Origin3d::ZERO,
                aspect: wgpu::TextureAspect::All,
            },
            wgpu::TexelCopyBufferInfo {
                buffer: &self.staging,
                layout: wgpu::TexelCopyBufferLayout {
                    offset: 0,
                    bytes_per_row: Some(self.padded_row),
                    rows_per_image: None,
                },
            },
            wgpu::Extent3d {
                width: tw,
                height: th,
                depth_or_array_layers: 1,
            },
        );
    }
}

/// Maps the staging buffer and copies the `size` part of the tile that lies inside the image
/// into the band of rows at column `x0`.
async fn read_tile(
    ctx: &GpuContext,
    staging: &wgpu::Buffer,
    padded_row: u32,
    x0: u32,
    size: [u32; 2],
    image_width: u32,
    band: &mut [u8],
) -> Result<(), RenderError> {
    let w = size[0] as usize * 4;
    ctx.read_mapped_async(staging, |data| {
        for row in 0..size[1] as usize {
            let src = &data[row * padded_row as usize..][..w];
            let start = (row * image_width as usize + x0 as usize) * 4;
            band[start..start + w].copy_from_slice(src);
        }
    })
    .await?;
    Ok(())
}

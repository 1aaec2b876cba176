//! The renderer: figures drawn on the GPU into images.
//!
//! It only draws. A figure is described by plain data — a [`FieldGrid`](vortex_apf_model::grid::FieldGrid),
//! obstacle geometry, paths and markers in world coordinates (y-up), and a [`Style`] — and
//! becomes a [`DrawList`] in figure pixels ([`figure`]), which five pipelines draw: the heatmap
//! with contours, the LIC texture, images of cells (a map's occupancy), anti-aliased shapes, and
//! text from a glyph atlas ([`FigureRenderer`]). The same renderer draws into an offscreen
//! texture ([`render_field`], [`render_line_chart`]) or into any other colour target, such as a
//! window's surface.
//!
//! It depends on the model crate (for the grids and geometry it is handed, and the names of a
//! look, [`vortex_apf_model::look`], which [`Style::from_look`] turns into a style) and the GPU
//! crate (for the device); it knows nothing of the app. [`output`] writes result files atomically.
//! Main types: [`FigureRenderer`], [`FieldFigure`], [`DrawList`], [`Style`], [`RenderError`].
//!
//! ```
//! use vortex_apf_model::grid::{FieldGrid, GridSpec};
//! use vortex_apf_gpu::GpuContext;
//! use vortex_apf_render::{render_field, FieldFigure, Style};
//! use vortex_apf_model::Scene;
//!
//! let scene = Scene::default_scene();
//! let grid = FieldGrid::cpu(&scene, GridSpec::new(scene.bounds, 128, 128)?);
//! let mut figure = FieldFigure::new(&grid);
//! figure.obstacles = &scene.obstacles;
//! figure.start = Some(scene.start);
//! figure.goal = Some(scene.goal);
//! figure.title = "Total potential".into();
//!
//! let ctx = GpuContext::headless()?;
//! let image = render_field(&ctx, &figure, &Style::default(), 320, 240)?;
//! assert_eq!(image.dimensions(), (320, 240));
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

pub mod animation;
pub mod cells;
#[cfg(feature = "native")]
pub mod compare;
pub mod draw_list;
pub mod figure;
pub mod flow;
mod heatmap_pass;
mod image_pass;
mod instances;
pub mod layout;
pub mod lic;
mod lic_kept;
mod lic_pass;
pub mod motion;
pub mod offscreen;
pub mod output;
pub mod panels;
mod pipelines;
pub mod png;
pub mod renderer;
mod shape_pass;
pub mod streamed;
pub mod style;
pub mod surface;
pub mod text;
mod text_pass;

use image::RgbaImage;

#[cfg(feature = "native")]
pub use compare::{compare_images, Comparison};
pub use draw_list::DrawList;
pub use figure::{
    chart_draw_list, field_draw_list, FieldFigure, LineChart, Marker, MarkerKind, OrientedBody,
    PathOverlay,
};
pub use lic_kept::KeptLic;
pub use png::write_png_atomic;
pub use renderer::FigureRenderer;
pub use style::{Colormap, Layer, Layers, Limits, Rgba, Scale, Style, SERIES_COLORS};

use vortex_apf_gpu::{GpuContext, GpuError};

/// Largest figure side accepted: the same as a grid's.
pub const MAX_SIDE: u32 = vortex_apf_model::grid::MAX_SIDE;
/// Largest figure accepted, in bytes of RGBA8 pixels (8192 × 8192).
pub const MAX_IMAGE_BYTES: u64 = 256 << 20;
/// Tile side used by [`render_draw_list`]; larger figures are drawn in several tiles.
pub const DEFAULT_TILE: u32 = 2048;

#[derive(Debug, thiserror::Error)]
pub enum RenderError {
    /// Something the caller asked for that cannot be drawn: a name, a size, a range.
    #[error("{0}")]
    BadInput(String),
    #[error(transparent)]
    Gpu(#[from] GpuError),
    #[error("the figure does not fit the adapter: {0}")]
    TooLarge(String),
    #[error("reading the figure back from the GPU failed: {0}")]
    Readback(String),
    #[error("{path}: {message}")]
    Io { path: String, message: String },
}

impl RenderError {
    /// Whether the user can fix this in their input (exit status 2 at the command line).
    pub fn is_bad_input(&self) -> bool {
        matches!(self, RenderError::BadInput(_))
    }
}

/// Refuses a zero or absurd figure size, saying how much memory it would take.
pub fn check_size(width: u32, height: u32) -> Result<(), RenderError> {
    check_sides(width, height)?;
    let bytes = width as u64 * height as u64 * 4;
    if bytes > MAX_IMAGE_BYTES {
        return Err(RenderError::BadInput(format!(
            "figure size {width}x{height} would need {} of image memory; the limit is {} (e.g. 8192x8192)",
            human_bytes(bytes),
            human_bytes(MAX_IMAGE_BYTES)
        )));
    }
    Ok(())
}

/// Refuses a figure side of zero or beyond [`MAX_SIDE`]: the limit for figures written a band at
/// a time ([`streamed`]), which never hold the whole image.
pub fn check_sides(width: u32, height: u32) -> Result<(), RenderError> {
    if width == 0 || height == 0 {
        return Err(RenderError::BadInput(format!(
            "figure size {width}x{height}: both sides must be at least 1 pixel"
        )));
    }
    if width > MAX_SIDE || height > MAX_SIDE {
        return Err(RenderError::BadInput(format!(
            "figure size {width}x{height}: each side must be at most {MAX_SIDE} pixels"
        )));
    }
    Ok(())
}

fn human_bytes(bytes: u64) -> String {
    let b = bytes as f64;
    if b >= (1u64 << 30) as f64 {
        format!("{:.1} GiB", b / (1u64 << 30) as f64)
    } else {
        format!("{:.0} MiB", (b / (1u64 << 20) as f64).ceil())
    }
}

/// Draws a draw list offscreen and returns its pixels.
pub fn render_draw_list(ctx: &GpuContext, list: &DrawList) -> Result<RgbaImage, RenderError> {
    render_draw_list_tiled(ctx, list, DEFAULT_TILE)
}

/// [`render_draw_list`] for a browser, which awaits the read-back instead of blocking.
pub async fn render_draw_list_async(
    ctx: &GpuContext,
    list: &DrawList,
) -> Result<RgbaImage, RenderError> {
    draw_list_in_tiles(ctx, list, DEFAULT_TILE).await
}

/// [`render_draw_list`] with tiles of at most `tile` pixels a side.
pub fn render_draw_list_tiled(
    ctx: &GpuContext,
    list: &DrawList,
    tile: u32,
) -> Result<RgbaImage, RenderError> {
    pollster::block_on(draw_list_in_tiles(ctx, list, tile))
}

async fn draw_list_in_tiles(
    ctx: &GpuContext,
    list: &DrawList,
    tile: u32,
) -> Result<RgbaImage, RenderError> {
    check_size(list.width, list.height)?;
    let renderer = FigureRenderer::new(&ctx.device, offscreen::FORMAT);
    let frame = renderer.prepare(&ctx.device, &ctx.queue, list)?;
    offscreen::render_tiled_async(ctx, &renderer, &frame, tile).await
}

/// A field figure, `width`×`height` pixels.
pub fn render_field(
    ctx: &GpuContext,
    figure: &FieldFigure,
    style: &Style,
    width: u32,
    height: u32,
) -> Result<RgbaImage, RenderError> {
    let renderer = FigureRenderer::new(&ctx.device, offscreen::FORMAT);
    render_field_on(ctx, &renderer, figure, style, width, height)
}

/// [`render_field`] on a renderer already built: building one compiles every pipeline, the
/// slow part of a small figure on a software adapter, so figures drawn in numbers share one.
pub fn render_field_on(
    ctx: &GpuContext,
    renderer: &FigureRenderer,
    figure: &FieldFigure,
    style: &Style,
    width: u32,
    height: u32,
) -> Result<RgbaImage, RenderError> {
    check_size(width, height)?;
    let list = field_draw_list(figure, style, width, height)?;
    let frame = renderer.prepare(&ctx.device, &ctx.queue, &list)?;
    offscreen::render_tiled(ctx, renderer, &frame, DEFAULT_TILE)
}

/// A line chart, `width`×`height` pixels, on a device of its own.
pub fn render_line_chart(
    chart: &LineChart,
    width: u32,
    height: u32,
) -> Result<RgbaImage, RenderError> {
    check_size(width, height)?;
    let list = chart_draw_list(chart, width, height)?;
    let ctx = GpuContext::headless()?;
    render_draw_list(&ctx, &list)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sizes_are_checked_with_the_memory_they_need() {
        assert!(check_size(1600, 1200).is_ok());
        let zero = check_size(0, 10).unwrap_err();
        assert!(zero.is_bad_input());
        let huge = check_size(20_000, 20_000).unwrap_err().to_string();
        assert!(huge.contains("1.5 GiB"), "{huge}");
        // Written a band at a time, only the sides are limited.
        assert!(check_sides(20_000, 20_000).is_ok());
        let wide = check_sides(100_000, 10).unwrap_err().to_string();
        assert!(wide.contains("at most 32768"), "{wide}");
    }
}

//! Field figures of any size, written without holding the image or the full field. The draw list
//! is laid out once (colour limits, arrows, streamlines and markers may come from a coarse
//! overview of the field); the heatmap's full-resolution cells are made for each tile just before
//! it is drawn, and the pixels go to the PNG encoder a band of tiles at a time. Peak memory is one
//! band of pixels plus one tile's cells, whatever the figure's size.

use std::path::Path;

use super::draw_list::{CellWindow, DrawList, HeatCells, HeatmapLayer};
use super::layout::Rect;
use super::png::write_png_streamed_atomic;
use super::renderer::FigureRenderer;
use super::{offscreen, RenderError};
use vortex_apf_gpu::GpuContext;

/// Largest window of cells one tile takes, a side: bounds the memory of making them.
const MAX_WINDOW_SIDE: u32 = 1024;

/// The heatmap's cells at full resolution, made a window at a time.
pub struct TileCells<'a> {
    /// The full grid's size in cells; the draw list's heatmap layer may be coarser.
    pub grid: [u32; 2],
    /// Makes the scaled values of a window of the grid (row 0 at world ymin), as
    /// [`super::figure::ColorRange::scaled`] gives them.
    pub cells: Box<dyn FnMut(CellWindow) -> Result<Vec<f32>, RenderError> + 'a>,
}

/// Draws `list` into the PNG at `path` a band at a time. With `tile_cells`, each tile's heatmap
/// comes from the cells it shows; without, from the list's own heatmap layer.
pub fn write_png_streamed(
    ctx: &GpuContext,
    renderer: &FigureRenderer,
    list: &DrawList,
    tile: u32,
    path: &Path,
    tile_cells: Option<TileCells>,
) -> Result<(), RenderError> {
    let mut frame = renderer.prepare(&ctx.device, &ctx.queue, list)?;
    // Only a figure with a heatmap in a plot has cells to make. Each tile's layer is the list's,
    // over the full grid, with the tile's window of cells.
    let mut per_tile = match (tile_cells, &list.heatmap, list.plot) {
        (Some(cells), Some(layer), Some(plot)) => {
            let blank = HeatmapLayer {
                width: cells.grid[0],
                height: cells.grid[1],
                cells: HeatCells::Values(Vec::new()),
                ..layer.clone()
            };
            Some((cells, blank, plot))
        }
        _ => None,
    };
    let tile = match &per_tile {
        Some((cells, _, plot)) => tile.min(tile_limit(*plot, cells.grid)),
        None => tile,
    };
    write_png_streamed_atomic(path, list.width, list.height, |write_rows| {
        offscreen::render_bands(
            ctx,
            [list.width, list.height],
            tile,
            |encoder, view, size, origin| {
                if let Some((cells, blank, plot)) = per_tile.as_mut() {
                    let window = tile_window(*plot, cells.grid, origin, size);
                    let layer = HeatmapLayer {
                        window,
                        cells: HeatCells::Values((cells.cells)(window)?),
                        ..blank.clone()
                    };
                    renderer.replace_heatmap(
                        &ctx.device,
                        &ctx.queue,
                        &mut frame,
                        &layer,
                        &list.heat_quads,
                    )?;
                }
                renderer.draw(&ctx.queue, encoder, view, size, origin, &frame);
                Ok(())
            },
            |_, rows| write_rows(rows),
        )
    })
}

/// Cells beyond a tile's own on each side: the bilinear neighbour, and the neighbouring pixel
/// whose value the contours' screen-space derivative reads.
fn margin(cells_per_pixel: f32) -> u32 {
    2 + cells_per_pixel.ceil() as u32
}

fn cells_per_pixel(plot: Rect, grid: [u32; 2]) -> f32 {
    (grid[0] as f32 / plot.w).max(grid[1] as f32 / plot.h)
}

/// The largest tile whose window of cells stays within [`MAX_WINDOW_SIDE`].
fn tile_limit(plot: Rect, grid: [u32; 2]) -> u32 {
    let density = cells_per_pixel(plot, grid);
    let room = MAX_WINDOW_SIDE.saturating_sub(2 * margin(density) + 2) as f32;
    ((room / density).floor() as u32).max(1)
}

/// The cells of a `grid` heatmap filling `plot` that the tile of `size` pixels at `origin` samples,
/// never empty (a tile beside the plot gets one cell it does not show).
pub(crate) fn tile_window(
    plot: Rect,
    grid: [u32; 2],
    origin: [u32; 2],
    size: [u32; 2],
) -> CellWindow {
    let m = margin(cells_per_pixel(plot, grid)) as f32;
    // Along one axis: the grid coordinates (cell centres at integers) of the tile's two pixel
    // edges, then the cells between them and the margin, inside the grid.
    let span = |axis: usize, start: f32, extent: f32, flip: bool| {
        let cells = grid[axis];
        let to_grid = |px: u32| {
            let t = (px as f32 - start) / extent;
            let t = if flip { 1.0 - t } else { t };
            t * cells as f32 - 0.5
        };
        let (a, b) = (to_grid(origin[axis]), to_grid(origin[axis] + size[axis]));
        let first = (a.min(b).floor() - m).clamp(0.0, cells as f32 - 1.0) as u32;
        let end = (a.max(b).floor() + 1.0 + m).clamp(first as f32 + 1.0, cells as f32) as u32;
        (first, end - first)
    };
    let (x, w) = span(0, plot.x, plot.w, false);
    // Pixel rows run down, grid rows up.
    let (y, h) = span(1, plot.y, plot.h, true);
    CellWindow {
        origin: [x, y],
        size: [w, h],
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const PLOT: Rect = Rect {
        x: 100.0,
        y: 50.0,
        w: 800.0,
        h: 400.0,
    };

    #[test]
    fn a_tile_window_covers_the_cells_under_its_pixels() {
        // 2 cells per pixel across, 1 down; the tile shows plot pixels 100..300 × 50..150.
        let grid = [1600, 400];
        let w = tile_window(PLOT, grid, [200, 100], [200, 100]);
        let (x_end, y_end) = (w.origin[0] + w.size[0], w.origin[1] + w.size[1]);
        // Columns 200..600 and rows (from the bottom) 250..350, plus the margin.
        assert!(w.origin[0] <= 199 && (601..=612).contains(&x_end), "{w:?}");
        assert!(w.origin[1] <= 249 && (351..=360).contains(&y_end), "{w:?}");
    }

    #[test]
    fn windows_stay_inside_the_grid_and_are_never_empty() {
        let grid = [64, 32];
        for origin in [[0, 0], [950, 0], [0, 440], [4000, 4000]] {
            let w = tile_window(PLOT, grid, origin, [128, 128]);
            assert!(w.size[0] >= 1 && w.size[1] >= 1, "{w:?}");
            assert!(w.origin[0] + w.size[0] <= grid[0], "{w:?}");
            assert!(w.origin[1] + w.size[1] <= grid[1], "{w:?}");
        }
    }

    #[test]
    fn tiles_shrink_until_their_window_fits() {
        // 40 cells per pixel: a 2048-pixel tile would need 80k cells a side.
        let grid = [32000, 16000];
        let tile = tile_limit(PLOT, grid);
        let w = tile_window(PLOT, grid, [300, 100], [tile, tile]);
        assert!(
            w.size[0] <= MAX_WINDOW_SIDE && w.size[1] <= MAX_WINDOW_SIDE,
            "{w:?}"
        );
        // ...and no smaller than it must be.
        assert!(tile as f32 * 40.0 > 0.8 * MAX_WINDOW_SIDE as f32, "{tile}");
    }
}

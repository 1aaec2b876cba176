//! A grid of categorical cells laid over the plot (an occupancy grid, for one), drawn as one
//! image with a texel per cell ([`ImageLayer`]), so cells meet without seams at any size or
//! zoom. Only the cells the plot shows go into the image, and grids finer than the plot's pixels
//! are first coarsened to them, a block taking its highest class, so a thin wall never vanishes
//! and the image's size follows the figure, not the grid.

use glam::DVec2;

use super::draw_list::{DrawList, ImageLayer};
use super::layout::{Rect, WorldToPixel};
use super::style::Rgba;

/// Cells over a world rectangle, row-major with row 0 at the bottom. Class 0 is not drawn;
/// class k > 0 is filled with `colors[k - 1]`.
#[derive(Debug, Clone, PartialEq)]
pub struct CellOverlay {
    pub min: DVec2,
    pub max: DVec2,
    pub width: u32,
    pub height: u32,
    pub classes: Vec<u8>,
    pub colors: Vec<Rgba>,
}

/// Most texels an image takes along a side: within every adapter's texture limit (WebGPU's
/// default is 8192), whatever the figure's size.
const MAX_TEXELS_SIDE: u32 = 8192;

/// A rectangle of blocks of `k`×`k` cells: columns `i0..i0 + k·columns`, rows likewise, with
/// `i0` and `j0` multiples of `k` so that a block holds the same cells wherever the view is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
struct Blocks {
    i0: u32,
    j0: u32,
    k: u32,
    columns: u32,
    rows: u32,
}

impl CellOverlay {
    /// World size of one cell.
    fn cell(&self) -> DVec2 {
        (self.max - self.min) / DVec2::new(self.width as f64, self.height as f64)
    }

    /// The blocks that cover the part of the grid inside the world rectangle `lo`..`hi`, each
    /// `k` cells a side; `None` when the grid lies outside it.
    fn blocks_within(&self, lo: DVec2, hi: DVec2, k: u32) -> Option<Blocks> {
        let cell = self.cell();
        let first = |v: f64, n: u32| (v.floor().max(0.0) as u32).min(n);
        let last = |v: f64, n: u32| (v.ceil().max(0.0) as u32).min(n);
        let (a, b) = ((lo - self.min) / cell, (hi - self.min) / cell);
        let (i0, i1) = (first(a.x, self.width), last(b.x, self.width));
        let (j0, j1) = (first(a.y, self.height), last(b.y, self.height));
        if i0 >= i1 || j0 >= j1 {
            return None;
        }
        let (i0, j0) = (i0 / k * k, j0 / k * k);
        Some(Blocks {
            i0,
            j0,
            k,
            columns: (i1 - i0).div_ceil(k),
            rows: (j1 - j0).div_ceil(k),
        })
    }

    /// Each block's highest class, rows from the top (as an image's), cells beyond the grid not
    /// counted.
    fn block_classes(&self, b: &Blocks) -> Vec<u8> {
        let mut classes = vec![0u8; (b.columns * b.rows) as usize];
        let i1 = (b.i0 + b.k * b.columns).min(self.width);
        let j1 = (b.j0 + b.k * b.rows).min(self.height);
        for j in b.j0..j1 {
            let row = b.rows - 1 - (j - b.j0) / b.k;
            for i in b.i0..i1 {
                let c = self.classes[(j * self.width + i) as usize];
                let block = &mut classes[(row * b.columns + (i - b.i0) / b.k) as usize];
                *block = (*block).max(c);
            }
        }
        classes
    }

    /// The texel of a class: its colour, or clear for class 0 and classes with no colour.
    fn texel(&self, class: u8) -> [u8; 4] {
        let color = (class as usize)
            .checked_sub(1)
            .and_then(|k| self.colors.get(k));
        color.map_or([0; 4], |c| {
            c.map(|v| (v.clamp(0.0, 1.0) * 255.0).round() as u8)
        })
    }
}

/// Draws `overlay` into `list` as one image, clipped to the plot and to the grid's own extent.
pub fn draw_cells(list: &mut DrawList, overlay: &CellOverlay, to_px: &WorldToPixel) {
    if let Some(image) = cells_image(overlay, to_px) {
        list.images.push(image);
    }
}

/// The image of the cells `to_px` shows, a texel per cell, or per block of cells where they
/// are finer than the pixels; `None` when no cell shows.
fn cells_image(overlay: &CellOverlay, to_px: &WorldToPixel) -> Option<ImageLayer> {
    if overlay.width == 0 || overlay.height == 0 {
        return None;
    }
    let (lo, hi) = (to_px.world_min, to_px.world_max);
    let cells_per_px = 1.0 / (to_px.scale_x() as f64 * overlay.cell().x);
    let k = cells_per_px.ceil().max(1.0) as u32;
    let mut blocks = overlay.blocks_within(lo, hi, k)?;
    let longest = blocks.columns.max(blocks.rows);
    if longest > MAX_TEXELS_SIDE {
        blocks = overlay.blocks_within(lo, hi, k * longest.div_ceil(MAX_TEXELS_SIDE))?;
    }
    let texels = overlay
        .block_classes(&blocks)
        .into_iter()
        .map(|c| overlay.texel(c))
        .collect();
    let side = overlay.cell() * blocks.k as f64;
    let a = overlay.min + side * DVec2::new(blocks.i0 as f64, blocks.j0 as f64) / blocks.k as f64;
    let b = a + side * DVec2::new(blocks.columns as f64, blocks.rows as f64);
    let rect = pixel_rect(to_px, a, b);
    let extent = pixel_rect(to_px, overlay.min, overlay.max);
    Some(ImageLayer {
        width: blocks.columns,
        height: blocks.rows,
        texels,
        rect,
        clip: intersection(to_px.rect, extent),
    })
}

/// The pixels of the world rectangle `a`..`b` (lower-left, upper-right).
fn pixel_rect(to_px: &WorldToPixel, a: DVec2, b: DVec2) -> Rect {
    let (p, q) = (
        to_px.map(DVec2::new(a.x, b.y)),
        to_px.map(DVec2::new(b.x, a.y)),
    );
    Rect {
        x: p[0],
        y: p[1],
        w: q[0] - p[0],
        h: q[1] - p[1],
    }
}

/// Where two rectangles overlap (of no size when they do not).
fn intersection(a: Rect, b: Rect) -> Rect {
    let (x, y) = (a.x.max(b.x), a.y.max(b.y));
    Rect {
        x,
        y,
        w: (a.right().min(b.right()) - x).max(0.0),
        h: (a.bottom().min(b.bottom()) - y).max(0.0),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn overlay(width: u32, height: u32, classes: Vec<u8>) -> CellOverlay {
        CellOverlay {
            min: DVec2::ZERO,
            max: DVec2::new(width as f64, height as f64),
            width,
            height,
            classes,
            colors: vec![[0.0, 0.0, 0.0, 1.0], [0.5, 0.5, 0.5, 0.5]],
        }
    }

    /// A view of the world rectangle `lo`..`hi` at `px` pixels per world unit, its plot at (10, 20).
    fn view(lo: DVec2, hi: DVec2, px: f32) -> WorldToPixel {
        let size = (hi - lo).as_vec2() * px;
        WorldToPixel {
            world_min: lo,
            world_max: hi,
            rect: Rect {
                x: 10.0,
                y: 20.0,
                w: size.x,
                h: size.y,
            },
        }
    }

    #[test]
    fn each_cell_is_one_texel_rows_from_the_top() {
        // Row 0 (the bottom) holds class 1 then 2; row 1 is free.
        let cells = overlay(2, 2, vec![1, 2, 0, 0]);
        let image = cells_image(&cells, &view(DVec2::ZERO, DVec2::new(2.0, 2.0), 7.5)).unwrap();
        assert_eq!((image.width, image.height), (2, 2));
        assert_eq!(
            image.texels,
            [[0; 4], [0; 4], [0, 0, 0, 255], [128, 128, 128, 128]]
        );
        let whole = Rect {
            x: 10.0,
            y: 20.0,
            w: 15.0,
            h: 15.0,
        };
        assert_eq!((image.rect, image.clip), (whole, whole));
    }

    #[test]
    fn cells_finer_than_pixels_keep_the_highest_class() {
        let fine = overlay(4, 2, vec![0, 0, 0, 2, 0, 1, 0, 0]);
        let image = cells_image(&fine, &view(DVec2::ZERO, DVec2::new(4.0, 2.0), 0.5)).unwrap();
        assert_eq!((image.width, image.height), (2, 1));
        let (one, two) = (fine.texel(1), fine.texel(2));
        assert_eq!(image.texels, [one, two]);
    }

    #[test]
    fn only_the_cells_in_view_are_drawn_in_blocks_that_stay_put() {
        let cells = overlay(10, 10, vec![1; 100]);
        // Cells 3.2..6.7 across show; at a third of a pixel per cell, blocks of 3 from column 3.
        let lo = DVec2::new(3.2, 0.0);
        let image = cells_image(&cells, &view(lo, DVec2::new(6.7, 10.0), 1.0 / 3.0)).unwrap();
        assert_eq!((image.width, image.height), (2, 4));
        // The image starts at cell 3, left of the plot, and is clipped to it.
        assert!(image.rect.x < image.clip.x && image.clip.x == 10.0);
        // Outside the grid nothing is drawn.
        let away = view(DVec2::new(20.0, 20.0), DVec2::new(30.0, 30.0), 1.0);
        assert_eq!(cells_image(&cells, &away), None);
    }
}

//! The LIC layer's data: line integral convolution (Cabral and Leedom, 1993) streaks noise along
//! a vector field, so the texture shows the flow's direction everywhere at once. The GPU pass
//! (`lic_pass`, shaders/lic.wgsl) integrates each pixel's streamline through the field's unit
//! directions and averages a seeded noise along it; this module makes those directions from a
//! field grid, with a weight per cell that fades the texture to flat where the direction is not
//! defined (the goal, the clamped cores around point obstacles, stagnation points), which would
//! otherwise show as speckle, and a coverage per cell that leaves the bodies and a map's blocked
//! cells untouched, as arrows and streamlines are kept off them. An animation of a moving scene
//! makes a layer every frame, so each step runs over the cores (rows or cells at a time, each
//! with the arithmetic it has alone: the same bits on any number of threads).

use glam::DVec2;

use super::layout::{Rect, WorldToPixel};
use vortex_apf_model::grid::FieldGrid;
use vortex_apf_model::par::{for_each_row, map_indices};

/// The noise's seed: fixed, so the same figure is the same picture every time.
pub(crate) const LIC_SEED: u32 = 0x5eed_1c0d;
/// Most integration steps each way from a pixel; longer streaks take longer steps.
pub(crate) const MAX_STEPS: u32 = 32;

/// What the LIC pass draws over a field figure's plot.
#[derive(Debug, Clone, PartialEq)]
pub struct LicLayer {
    /// The field's grid size in cells.
    pub width: u32,
    pub height: u32,
    /// Per cell, row-major with row 0 at world ymin: the unit direction (world, y up), the
    /// weight (1 for full contrast down to 0 for flat grey) and the coverage (1 where the
    /// texture is drawn, 0 where nothing is: inside bodies).
    pub texels: Vec<[f32; 4]>,
    /// The plot, where the grid's bounds lie in figure pixels.
    pub to_px: WorldToPixel,
    /// Streak length in pixels, end to end.
    pub length_px: f32,
    /// Noise cell side in pixels.
    pub grain: f32,
    pub seed: u32,
    /// Whether the texture tints the colours under it (the heatmap's) or stands alone in grey.
    pub tint: bool,
}

impl LicLayer {
    /// The layer for `grid`'s force over the plot `to_px`, with streaks `length` world units long,
    /// faded within about half a streak of `goal`.
    pub fn new(
        grid: &FieldGrid,
        goal: Option<DVec2>,
        to_px: WorldToPixel,
        length: f64,
        tint: bool,
    ) -> LicLayer {
        let spec = grid.spec;
        let (w, h) = (spec.width as usize, spec.height as usize);
        let directions = unit_directions(grid);
        let cell = spec.cell_size().max_element();
        // A quarter streak around each undefined direction fades, so no streak runs into one.
        let radius = ((0.25 * length / cell).ceil() as usize).clamp(1, 32);
        let mut weights = coherence(&directions, w, h);
        min_filter(&mut weights, w, h, radius);
        box_blur(&mut weights, w, h, radius);
        if let Some(goal) = goal {
            for_each_row(w, &mut weights, |y, row| {
                for (x, weight) in row.iter_mut().enumerate() {
                    let d = spec.position(x as u32, y as u32).distance(goal);
                    *weight *= smoothstep(0.15 * length, 0.5 * length, d) as f32;
                }
            });
        }
        let texels = directions
            .iter()
            .zip(&weights)
            .map(|(d, &wt)| [d[0], d[1], wt, 1.0])
            .collect();
        let length_px = (length as f32 * to_px.scale_x()).max(1.0);
        // Noise about a pixel across on small figures, coarser on large ones so the streaks
        // keep their look (and a GIF its size) whatever the resolution.
        let grain = (to_px.rect.w.max(to_px.rect.h) / 700.0).max(1.0);
        LicLayer {
            width: spec.width,
            height: spec.height,
            texels,
            to_px,
            length_px,
            grain,
            seed: LIC_SEED,
            tint,
        }
    }

    /// The layer with no texture where `outside` refuses a cell's centre: inside a body, where
    /// the flow means nothing to a robot.
    pub(crate) fn kept_to(
        mut self,
        grid: &FieldGrid,
        outside: impl Fn(DVec2) -> bool + Sync + Send,
    ) -> LicLayer {
        let spec = grid.spec;
        for_each_row(spec.width as usize, &mut self.texels, |y, row| {
            for (x, texel) in row.iter_mut().enumerate() {
                texel[3] = if outside(spec.position(x as u32, y as u32)) {
                    1.0
                } else {
                    0.0
                };
            }
        });
        self
    }

    /// The integration step (pixels) and the number of steps each way for this streak length.
    pub fn steps(&self) -> (f32, u32) {
        let half = 0.5 * self.length_px;
        let step = (half / MAX_STEPS as f32).max(1.0);
        (step, ((half / step).round() as u32).clamp(1, MAX_STEPS))
    }

    /// Where in the figure (pixels, within the plot) this layer's texture may differ from
    /// `before`'s: the whole plot when anything but the cells differs, nothing (`None`) when the
    /// cells are the same to the bit, else the cells that changed grown by what reads them. A
    /// pixel's streak samples the field within a half streak of it, and a bilinear sample reads
    /// the cells whose centres lie within a cell of it; a cell and a pixel more each way are
    /// left for rounding.
    pub fn changed_since(&self, before: &LicLayer) -> Option<Rect> {
        let plot = self.to_px.rect;
        if !self.same_but_cells(before) {
            return Some(plot);
        }
        let ([x0, y0], [x1, y1]) = changed_cells(&self.texels, &before.texels, self.width)?;
        let (step, steps) = self.steps();
        let reach = step * steps as f32 + 1.0;
        let (cell_w, cell_h) = (plot.w / self.width as f32, plot.h / self.height as f32);
        // Cell row 0 is the plot's bottom edge.
        let left = plot.x + (x0 as f32 - 2.0) * cell_w - reach;
        let right = plot.x + (x1 as f32 + 3.0) * cell_w + reach;
        let top = plot.bottom() - (y1 as f32 + 3.0) * cell_h - reach;
        let bottom = plot.bottom() - (y0 as f32 - 2.0) * cell_h + reach;
        let (x, y) = (left.max(plot.x), top.max(plot.y));
        Some(Rect {
            x,
            y,
            w: right.min(plot.right()) - x,
            h: bottom.min(plot.bottom()) - y,
        })
    }

    /// Whether the layers differ at most in their cells' values.
    fn same_but_cells(&self, other: &LicLayer) -> bool {
        // Named field by field, so a field added to the layer must be added here.
        let LicLayer {
            width,
            height,
            texels: _,
            to_px,
            length_px,
            grain,
            seed,
            tint,
        } = other;
        (
            self.width,
            self.height,
            self.to_px,
            self.length_px,
            self.grain,
        ) == (*width, *height, *to_px, *length_px, *grain)
            && (self.seed, self.tint) == (*seed, *tint)
    }
}

/// The first and last column and row (inclusive) of the cells whose bits differ between two
/// grids `width` cells wide; `None` when none do.
fn changed_cells(a: &[[f32; 4]], b: &[[f32; 4]], width: u32) -> Option<([usize; 2], [usize; 2])> {
    let w = width as usize;
    let bits = |t: &[f32; 4]| t.map(f32::to_bits);
    let mut changed = a
        .iter()
        .zip(b)
        .enumerate()
        .filter(|(_, (a, b))| bits(a) != bits(b))
        .map(|(i, _)| [i % w, i / w]);
    let first = changed.next()?;
    Some(changed.fold((first, first), |(lo, hi), [x, y]| {
        ([lo[0].min(x), lo[1].min(y)], [hi[0].max(x), hi[1].max(y)])
    }))
}

/// The force's unit direction per cell; zero where it has none (zero or not finite).
fn unit_directions(grid: &FieldGrid) -> Vec<[f32; 2]> {
    map_indices(grid.force_x.len(), |i| {
        let (x, y) = (grid.force_x[i] as f64, grid.force_y[i] as f64);
        let n = x.hypot(y);
        if n > 0.0 && n.is_finite() {
            [(x / n) as f32, (y / n) as f32]
        } else {
            [0.0, 0.0]
        }
    })
}

/// 1 where a cell's direction agrees with its four neighbours', falling to 0 where it turns by
/// more than about 60° from one cell to the next (or has none): a direction changing that fast
/// is a singularity at the grid's scale.
fn coherence(directions: &[[f32; 2]], w: usize, h: usize) -> Vec<f32> {
    let dot = |a: [f32; 2], b: [f32; 2]| a[0] * b[0] + a[1] * b[1];
    let mut weights = vec![0.0; w * h];
    for_each_row(w, &mut weights, |y, row| {
        for (x, weight) in row.iter_mut().enumerate() {
            let i = y * w + x;
            let here = directions[i];
            let neighbours = [
                (x > 0).then(|| i - 1),
                (x + 1 < w).then(|| i + 1),
                (y > 0).then(|| i - w),
                (y + 1 < h).then(|| i + w),
            ];
            let least = neighbours
                .iter()
                .flatten()
                .map(|&j| dot(here, directions[j]))
                .fold(dot(here, here), f32::min);
            *weight = smoothstep(0.5, 0.95, least as f64) as f32;
        }
    });
    weights
}

/// Each value becomes the least within `radius` cells (a square), so a fade spreads around its
/// cause. Separable: rows, then columns.
fn min_filter(values: &mut [f32], w: usize, h: usize, radius: usize) {
    separable(values, w, h, |line| sliding_min(line, radius));
}

/// Each value of `line` becomes the least within `radius` of it, in time independent of the
/// radius (van Herk, Gil and Werman): with the line cut into blocks of one window's length,
/// every window is the end of one block and the start of the next, so its least is the lesser
/// of that block's suffix minimum and the next one's prefix minimum. Beyond the ends counts as
/// +∞, so windows shrink there.
fn sliding_min(line: &mut [f32], radius: usize) {
    let window = 2 * radius + 1;
    let mut prefix = vec![f32::INFINITY; line.len() + 2 * radius];
    prefix[radius..radius + line.len()].copy_from_slice(line);
    let mut suffix = prefix.clone();
    for block in prefix.chunks_mut(window) {
        for p in 1..block.len() {
            block[p] = block[p].min(block[p - 1]);
        }
    }
    for block in suffix.chunks_mut(window) {
        for p in (1..block.len()).rev() {
            block[p - 1] = block[p - 1].min(block[p]);
        }
    }
    for (i, v) in line.iter_mut().enumerate() {
        *v = suffix[i].min(prefix[i + 2 * radius]);
    }
}

/// Each value becomes the mean within `radius` cells (a square, shrunk at the edges), which
/// turns the square fades of [`min_filter`] into soft ones.
fn box_blur(values: &mut [f32], w: usize, h: usize, radius: usize) {
    separable(values, w, h, |line| {
        let mut prefix = vec![0.0f64; line.len() + 1];
        for (i, &v) in line.iter().enumerate() {
            prefix[i + 1] = prefix[i] + v as f64;
        }
        for (i, v) in line.iter_mut().enumerate() {
            let (a, b) = (
                i.saturating_sub(radius),
                (i + radius + 1).min(prefix.len() - 1),
            );
            *v = ((prefix[b] - prefix[a]) / (b - a) as f64) as f32;
        }
    });
}

/// Runs `pass` on every row of the `w`×`h` array, then on every column (as rows of its
/// transpose, so the columns too run over the cores).
fn separable(values: &mut [f32], w: usize, h: usize, pass: impl Fn(&mut [f32]) + Sync + Send) {
    for_each_row(w, values, |_, row| pass(row));
    let mut columns = transposed(values, w, h);
    for_each_row(h, &mut columns, |_, column| pass(column));
    values.copy_from_slice(&transposed(&columns, h, w));
}

/// The `w`×`h` row-major array as an `h`×`w` one: its columns as rows.
fn transposed(values: &[f32], w: usize, h: usize) -> Vec<f32> {
    let mut columns = vec![0.0; w * h];
    for_each_row(h, &mut columns, |x, column| {
        for (y, v) in column.iter_mut().enumerate() {
            *v = values[y * w + x];
        }
    });
    columns
}

/// 0 below `a`, 1 above `b`, smooth between.
fn smoothstep(a: f64, b: f64, x: f64) -> f64 {
    let t = ((x - a) / (b - a)).clamp(0.0, 1.0);
    t * t * (3.0 - 2.0 * t)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::layout::Rect;
    use vortex_apf_model::grid::GridSpec;
    use vortex_apf_model::scene::Scene;

    fn layer_of(scene: &Scene, cells: u32) -> (LicLayer, GridSpec) {
        let spec = GridSpec::new(scene.bounds, cells, cells).unwrap();
        let grid = FieldGrid::cpu(scene, spec);
        let to_px = WorldToPixel {
            world_min: scene.bounds.min,
            world_max: scene.bounds.max,
            rect: Rect {
                x: 0.0,
                y: 0.0,
                w: 400.0,
                h: 400.0,
            },
        };
        let length = super::super::style::default_lic_length(scene.bounds.size());
        (
            LicLayer::new(&grid, Some(scene.goal), to_px, length, true),
            spec,
        )
    }

    #[test]
    fn the_texture_fades_at_the_goal_and_keeps_full_contrast_in_open_flow() {
        let scene = Scene::default_scene();
        let (layer, spec) = layer_of(&scene, 100);
        let weight_at = |p: DVec2| {
            let c = spec.cell_size();
            let i = ((p - scene.bounds.min) / c).floor();
            layer.texels[i.y as usize * 100 + i.x as usize][2]
        };
        assert!(weight_at(scene.goal) < 0.05);
        // Halfway between the start and the goal, away from every obstacle, the flow is smooth.
        let open = scene.bounds.min + 0.05 * scene.bounds.size();
        assert!(weight_at(open) > 0.95, "{}", weight_at(open));
        for t in &layer.texels {
            assert!(t.iter().all(|v| v.is_finite()));
            let n = t[0].hypot(t[1]);
            assert!(n == 0.0 || (n - 1.0).abs() < 1e-4);
        }
    }

    #[test]
    fn filters_spread_and_soften_a_dip() {
        let (w, h) = (9, 9);
        let mut v = vec![1.0f32; w * h];
        v[4 * w + 4] = 0.0;
        min_filter(&mut v, w, h, 2);
        assert_eq!(v.iter().filter(|&&x| x == 0.0).count(), 25);
        box_blur(&mut v, w, h, 1);
        assert!(v[4 * w + 4] == 0.0 && v[4 * w + 7] > 0.0 && v[4 * w + 7] < 1.0);
        assert_eq!(v[0], 1.0);
    }

    #[test]
    fn the_sliding_minimum_is_the_least_of_each_window() {
        let mut rng = 0x2545_f491u32;
        for (n, radius) in [(1, 0), (1, 3), (7, 1), (9, 4), (40, 3), (41, 13), (100, 60)] {
            let line: Vec<f32> = (0..n)
                .map(|_| {
                    rng ^= rng << 13;
                    rng ^= rng >> 17;
                    rng ^= rng << 5;
                    (rng % 1000) as f32 / 999.0
                })
                .collect();
            let mut fast = line.clone();
            sliding_min(&mut fast, radius);
            for (i, &v) in fast.iter().enumerate() {
                let window = &line[i.saturating_sub(radius)..(i + radius + 1).min(n)];
                let least = window.iter().copied().fold(f32::INFINITY, f32::min);
                assert_eq!(v, least, "n {n} radius {radius} at {i}");
            }
        }
    }

    #[test]
    fn a_changed_cell_marks_what_reads_it_and_nothing_else() {
        let scene = Scene::default_scene();
        let (layer, _) = layer_of(&scene, 100);
        assert_eq!(layer.changed_since(&layer), None);
        let mut moved = layer.clone();
        moved.texels[30 * 100 + 60][0] += 0.01;
        let area = moved.changed_since(&layer).unwrap();
        // The cell's centre in the plot's pixels (400 pixels for 100 cells, row 0 at the bottom).
        let (x, y) = (60.5 * 4.0, 400.0 - 30.5 * 4.0);
        let (step, steps) = layer.steps();
        let reach = step * steps as f32;
        assert!(area.x <= x - reach && area.right() >= x + reach, "{area:?}");
        assert!(
            area.y <= y - reach && area.bottom() >= y + reach,
            "{area:?}"
        );
        assert!(area.w < 0.5 * 400.0 && area.h < 0.5 * 400.0, "{area:?}");
        moved.texels = layer.texels.clone();
        moved.length_px += 1.0;
        assert_eq!(moved.changed_since(&layer), Some(layer.to_px.rect));
    }

    #[test]
    fn long_streaks_take_longer_steps_not_more() {
        let scene = Scene::default_scene();
        let (mut layer, _) = layer_of(&scene, 32);
        layer.length_px = 20.0;
        assert_eq!(layer.steps(), (1.0, 10));
        layer.length_px = 640.0;
        assert_eq!(layer.steps(), (10.0, MAX_STEPS));
    }
}

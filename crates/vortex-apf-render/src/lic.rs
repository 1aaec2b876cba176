//! The LIC layer's data: line integral convolution (Cabral and Leedom, 1993) streaks noise along
//! a vector field, so the texture shows the flow's direction everywhere at once. The GPU pass
//! (`lic_pass`, shaders/lic.wgsl) integrates each pixel's streamline through the field's unit
//! directions and averages a seeded noise along it; this module makes those directions from a
//! field grid, with a weight per cell that fades the texture to flat where the direction is not
//! defined (the goal, the clamped cores around point obstacles, stagnation points), which would
//! otherwise show as speckle, and a coverage per cell that leaves the bodies and a map's blocked
//! cells untouched, as arrows and streamlines are kept off them.

use glam::DVec2;

use super::layout::WorldToPixel;
use vortex_apf_model::grid::FieldGrid;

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
            for (i, weight) in weights.iter_mut().enumerate() {
                let d = spec.position((i % w) as u32, (i / w) as u32).distance(goal);
                *weight *= smoothstep(0.15 * length, 0.5 * length, d) as f32;
            }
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
    pub(crate) fn kept_to(mut self, grid: &FieldGrid, outside: impl Fn(DVec2) -> bool) -> LicLayer {
        let spec = grid.spec;
        for (i, texel) in self.texels.iter_mut().enumerate() {
            let (x, y) = (i as u32 % spec.width, i as u32 / spec.width);
            texel[3] = if outside(spec.position(x, y)) {
                1.0
            } else {
                0.0
            };
        }
        self
    }

    /// The integration step (pixels) and the number of steps each way for this streak length.
    pub fn steps(&self) -> (f32, u32) {
        let half = 0.5 * self.length_px;
        let step = (half / MAX_STEPS as f32).max(1.0);
        (step, ((half / step).round() as u32).clamp(1, MAX_STEPS))
    }
}

/// The force's unit direction per cell; zero where it has none (zero or not finite).
fn unit_directions(grid: &FieldGrid) -> Vec<[f32; 2]> {
    grid.force_x
        .iter()
        .zip(&grid.force_y)
        .map(|(&x, &y)| {
            let n = (x as f64).hypot(y as f64);
            if n > 0.0 && n.is_finite() {
                [(x as f64 / n) as f32, (y as f64 / n) as f32]
            } else {
                [0.0, 0.0]
            }
        })
        .collect()
}

/// 1 where a cell's direction agrees with its four neighbours', falling to 0 where it turns by
/// more than about 60° from one cell to the next (or has none): a direction changing that fast
/// is a singularity at the grid's scale.
fn coherence(directions: &[[f32; 2]], w: usize, h: usize) -> Vec<f32> {
    let dot = |a: [f32; 2], b: [f32; 2]| a[0] * b[0] + a[1] * b[1];
    (0..w * h)
        .map(|i| {
            let (x, y) = (i % w, i / w);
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
            smoothstep(0.5, 0.95, least as f64) as f32
        })
        .collect()
}

/// Each value becomes the least within `radius` cells (a square), so a fade spreads around its
/// cause. Separable: rows, then columns.
fn min_filter(values: &mut [f32], w: usize, h: usize, radius: usize) {
    separable(values, w, h, |line| {
        let copy = line.to_vec();
        for (i, v) in line.iter_mut().enumerate() {
            let (a, b) = (i.saturating_sub(radius), (i + radius + 1).min(copy.len()));
            *v = copy[a..b].iter().copied().fold(f32::INFINITY, f32::min);
        }
    });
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

/// Runs `pass` on every row of the `w`×`h` array, then on every column.
fn separable(values: &mut [f32], w: usize, h: usize, mut pass: impl FnMut(&mut [f32])) {
    for row in values.chunks_mut(w) {
        pass(row);
    }
    let mut column = vec![0.0f32; h];
    for x in 0..w {
        for (y, c) in column.iter_mut().enumerate() {
            *c = values[y * w + x];
        }
        pass(&mut column);
        for (y, c) in column.iter().enumerate() {
            values[y * w + x] = *c;
        }
    }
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
    fn long_streaks_take_longer_steps_not_more() {
        let scene = Scene::default_scene();
        let (mut layer, _) = layer_of(&scene, 32);
        layer.length_px = 20.0;
        assert_eq!(layer.steps(), (1.0, 10));
        layer.length_px = 640.0;
        assert_eq!(layer.steps(), (10.0, MAX_STEPS));
    }
}

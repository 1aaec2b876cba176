//! A uniform grid of bins over the field's bounds, each listing the obstacles whose support
//! (ρ0 plus the body's extent about its centroid) reaches into it. The binned kernel visits only
//! its cell's bin, and the CPU's spatial index (`obstacle_index`) only the bin of the
//! position it evaluates, so their cost follows the local obstacle density instead of the total
//! count. Each bin lists its obstacles in ascending index order: a sum over a bin adds the same
//! terms in the same order as a sum over all obstacles that skips those out of reach.
//!
//! The grid covers every support as well as the bounds, so a position outside it (a robot that
//! left the bounds) feels nothing and visits nothing: no position ever visits every obstacle,
//! which keeps each shader invocation's loops within the kernels' loop limit. On a map scene the
//! GPU kernels register the map's boundary cells likewise.

use glam::DVec2;

use crate::scene::{Bounds, Obstacle};

/// Bins per obstacle support radius along each axis for the GPU kernels: smaller bins hug the
/// support discs more tightly (fewer wasted visits per cell) at the price of registering each
/// obstacle in more bins.
pub(crate) const BINS_PER_SUPPORT: f64 = 16.0;
/// Caps that keep the table small whatever the scene: the bins are coarsened until both hold.
const MAX_BINS: usize = 1 << 20;
const MAX_ENTRIES: usize = 1 << 24;
/// Bins per obstacle, at most (but never fewer than `MIN_BINS` in all): past that the bins are
/// mostly empty, and a table rebuilt for every frame of the viewer costs more to fill and
/// upload than its finer bins save.
const BINS_PER_OBSTACLE: usize = 16;
const MIN_BINS: usize = 4096;

#[derive(Debug, Clone, PartialEq)]
pub struct BinGrid {
    /// World position of the lower-left corner of bin (0, 0).
    pub min: DVec2,
    /// Size of one bin.
    pub bin_size: DVec2,
    /// Bins along x and y.
    pub count: [u32; 2],
    /// `table[b] .. table[b + 1]` are the positions in `table` of bin b's obstacle indices:
    /// the offsets come first (one per bin, plus the end), then the indices, so the shader reads
    /// one buffer.
    pub table: Vec<u32>,
}

impl BinGrid {
    /// Bins over `bounds` for `obstacles`. Supports are padded by `margin`, so a cell whose
    /// position rounds (in f32) into the neighbouring bin still finds every obstacle it feels.
    pub fn build(bounds: &Bounds, obstacles: &[Obstacle], margin: f64) -> BinGrid {
        BinGrid::over(bounds, &obstacle_supports(obstacles, margin))
    }

    /// Bins over `bounds` and every support, for any bodies, each given as the disc (centre,
    /// radius) that holds every position it feels; index k of the table is `supports[k]`.
    pub fn over(bounds: &Bounds, supports: &[(DVec2, f64)]) -> BinGrid {
        BinGrid::over_with(bounds, supports, BINS_PER_SUPPORT)
    }

    /// [`BinGrid::over`] with `bins_per_support` bins to a typical support radius.
    pub fn over_with(bounds: &Bounds, supports: &[(DVec2, f64)], bins_per_support: f64) -> BinGrid {
        BinGrid::from_supports(&covering(bounds, supports), supports, bins_per_support)
    }

    /// Bins over `bounds` for support discs `(centre, radius)`, one per obstacle in index order,
    /// with bins about `bins_per_support` to a typical radius (coarser where the caps on bins and
    /// registrations demand). Bin b lists every disc that meets it, in ascending order.
    pub(crate) fn from_supports(
        bounds: &Bounds,
        supports: &[(DVec2, f64)],
        bins_per_support: f64,
    ) -> BinGrid {
        let size = bounds.size();
        let mut bin_side =
            typical_radius(supports).unwrap_or(size.max_element()) / bins_per_support;
        let max_bins = MAX_BINS.min((BINS_PER_OBSTACLE * supports.len()).max(MIN_BINS));
        loop {
            let count = [bins_along(size.x, bin_side), bins_along(size.y, bin_side)];
            let bins = count[0] as usize * count[1] as usize;
            let entries: usize = supports
                .iter()
                .map(|&(_, r)| ((2.0 * r / bin_side).ceil() as usize + 1).pow(2))
                .sum();
            // One bin is as coarse as it gets: past a few million obstacles the estimate (at
            // least 4 registrations each) never fits the cap, and the loop would never end.
            if (bins <= max_bins && entries <= MAX_ENTRIES) || bins == 1 {
                return BinGrid::fill(bounds, count, supports);
            }
            bin_side *= 2.0;
        }
    }

    fn fill(bounds: &Bounds, count: [u32; 2], supports: &[(DVec2, f64)]) -> BinGrid {
        let bin_size = bounds.size() / DVec2::new(count[0] as f64, count[1] as f64);
        let bins = count[0] as usize * count[1] as usize;
        // Two passes over the (bin, obstacle) pairs, counting then placing, instead of a list
        // per bin: a million small vectors cost more than the pairs themselves.
        let mut sizes = vec![0u32; bins];
        for_each_pair(bounds, count, bin_size, supports, |b, _| sizes[b] += 1);
        let mut table = Vec::with_capacity(bins + 1);
        let mut next = bins as u32 + 1;
        for size in &sizes {
            table.push(next);
            next += size;
        }
        table.push(next);
        let mut cursor = table[..bins].to_vec();
        table.resize(next as usize, 0);
        // Obstacles are visited in index order, so each bin's list comes out ascending.
        for_each_pair(bounds, count, bin_size, supports, |b, index| {
            table[cursor[b] as usize] = index;
            cursor[b] += 1;
        });
        BinGrid {
            min: bounds.min,
            bin_size,
            count,
            table,
        }
    }

    /// The obstacle indices registered in bin (bx, by).
    pub fn bin(&self, bx: u32, by: u32) -> &[u32] {
        let b = (by * self.count[0] + bx) as usize;
        &self.table[self.table[b] as usize..self.table[b + 1] as usize]
    }

    /// The bin holding `q`, or `None` outside the grid (or for a NaN position).
    pub(crate) fn locate(&self, q: DVec2) -> Option<(u32, u32)> {
        // Without floor: for a whole n, 0 <= floor(c) < n exactly when 0 <= c < n, and then the
        // cast truncates to floor(c). floor is a library call on the baseline x86-64 target,
        // and every planner step locates its position.
        let cell = (q - self.min) / self.bin_size;
        let inside = |c: f64, n: u32| c >= 0.0 && c < n as f64;
        (inside(cell.x, self.count[0]) && inside(cell.y, self.count[1]))
            .then_some((cell.x as u32, cell.y as u32))
    }

    /// The obstacle indices registered in the bin holding `q`, ascending; none outside the grid.
    pub fn near(&self, q: DVec2) -> &[u32] {
        self.locate(q).map_or(&[], |(bx, by)| self.bin(bx, by))
    }

    /// How many (bin, obstacle) registrations the table holds.
    pub fn entries(&self) -> usize {
        self.table.len() - self.count[0] as usize * self.count[1] as usize - 1
    }
}

/// Each obstacle's support: its centroid, and ρ0 plus its extent about the centroid plus `margin`.
pub fn obstacle_supports(obstacles: &[Obstacle], margin: f64) -> Vec<(DVec2, f64)> {
    obstacles
        .iter()
        .map(|o| (o.centroid(), o.rho0 + o.extent() + margin))
        .collect()
}

/// `bounds` grown to hold every support's box, and then by 1e-5 of its size on every side, so a
/// position that f32 rounds out of the grid is beyond every support.
fn covering(bounds: &Bounds, supports: &[(DVec2, f64)]) -> Bounds {
    let (min, max) = supports
        .iter()
        .fold((bounds.min, bounds.max), |(min, max), &(c, r)| {
            (min.min(c - r), max.max(c + r))
        });
    let pad = 1e-5 * (max - min).max_element();
    Bounds {
        min: min - pad,
        max: max + pad,
    }
}

/// The median support radius: one huge obstacle should not coarsen the bins for all the others.
fn typical_radius(supports: &[(DVec2, f64)]) -> Option<f64> {
    let mut radii: Vec<f64> = supports.iter().map(|&(_, r)| r).collect();
    radii.sort_by(f64::total_cmp);
    radii.get(radii.len() / 2).copied()
}

fn bins_along(length: f64, bin_side: f64) -> u32 {
    (length / bin_side).ceil().clamp(1.0, 4096.0) as u32
}

/// Calls `visit(bin, obstacle)` for every bin each support disc meets, obstacle by obstacle in
/// index order.
fn for_each_pair(
    bounds: &Bounds,
    count: [u32; 2],
    bin_size: DVec2,
    supports: &[(DVec2, f64)],
    mut visit: impl FnMut(usize, u32),
) {
    let last = |n: u32| n as i64 - 1;
    for (index, &(center, radius)) in supports.iter().enumerate() {
        let lo = ((center - radius - bounds.min) / bin_size).floor();
        let hi = ((center + radius - bounds.min) / bin_size).floor();
        let (x0, x1) = ((lo.x as i64).max(0), (hi.x as i64).min(last(count[0])));
        let (y0, y1) = ((lo.y as i64).max(0), (hi.y as i64).min(last(count[1])));
        for by in y0..=y1 {
            for bx in x0..=x1 {
                let corner = bounds.min + DVec2::new(bx as f64, by as f64) * bin_size;
                let nearest = center.clamp(corner, corner + bin_size);
                if nearest.distance_squared(center) <= radius * radius {
                    visit(by as usize * count[0] as usize + bx as usize, index as u32);
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::Shape;

    fn point(x: f64, y: f64, rho0: f64) -> Obstacle {
        Obstacle {
            shape: Shape::Point {
                center: DVec2::new(x, y),
            },
            rho0,
            rho0_overridden: false,
            motion: Default::default(),
        }
    }

    #[test]
    fn every_bin_lists_exactly_the_supports_that_reach_it() {
        let bounds = Bounds {
            min: DVec2::new(-50.0, 0.0),
            max: DVec2::new(150.0, 100.0),
        };
        let obstacles = vec![
            point(0.0, 0.0, 10.0),
            point(100.0, 50.0, 30.0),
            point(300.0, 50.0, 10.0),
            point(160.0, 50.0, 15.0),
        ];
        let bins = BinGrid::build(&bounds, &obstacles, 0.0);
        assert!(bins.count[0] > 1 && bins.count[1] > 1);
        for by in 0..bins.count[1] {
            for bx in 0..bins.count[0] {
                let corner = bins.min + DVec2::new(bx as f64, by as f64) * bins.bin_size;
                let listed = bins.bin(bx, by);
                for (i, o) in obstacles.iter().enumerate() {
                    let c = o.centroid();
                    let near = c.clamp(corner, corner + bins.bin_size).distance(c) <= o.rho0;
                    assert_eq!(
                        listed.contains(&(i as u32)),
                        near,
                        "bin ({bx}, {by}), obstacle {i}"
                    );
                }
            }
        }
        assert!(bins.entries() > 0);
        // The grid covers the bounds and every support, the one at x = 300 too.
        let end = bins.min + bins.bin_size * DVec2::new(bins.count[0] as f64, bins.count[1] as f64);
        assert!(
            bins.min.cmple(DVec2::new(-50.0, -10.0)).all(),
            "{:?}",
            bins.min
        );
        assert!(end.cmpge(DVec2::new(310.0, 100.0)).all(), "{end:?}");
        assert!(bins.table[bins.table.len() - bins.entries()..].contains(&2));
    }

    #[test]
    fn a_position_finds_its_bin_and_bins_list_ascending() {
        let bounds = Bounds {
            min: DVec2::new(-50.0, 0.0),
            max: DVec2::new(150.0, 100.0),
        };
        let obstacles: Vec<Obstacle> = (0..40)
            .map(|k| point(-60.0 + 5.3 * k as f64, (7.1 * k as f64) % 100.0, 12.0))
            .collect();
        let bins = BinGrid::build(&bounds, &obstacles, 0.0);
        for by in 0..bins.count[1] {
            for bx in 0..bins.count[0] {
                assert!(bins.bin(bx, by).windows(2).all(|w| w[0] < w[1]));
                let centre = bins.min + (DVec2::new(bx as f64, by as f64) + 0.5) * bins.bin_size;
                assert_eq!(bins.locate(centre), Some((bx, by)));
                assert_eq!(bins.near(centre), bins.bin(bx, by));
            }
        }
        // The grid covers the bounds and every support; beyond it nothing is listed.
        let end = bins.min + bins.bin_size * DVec2::new(bins.count[0] as f64, bins.count[1] as f64);
        let below = DVec2::new(0.0, bins.min.y - 1e-9);
        for outside in [bins.min - 1.0, end + 1.0, below] {
            assert_eq!(bins.locate(outside), None);
            assert!(bins.near(outside).is_empty());
        }
        assert_eq!(bins.locate(DVec2::NAN), None);
    }

    #[test]
    fn more_obstacles_than_the_caps_allow_end_in_one_bin() {
        let bounds = Bounds {
            min: DVec2::ZERO,
            max: DVec2::ONE,
        };
        let supports = vec![(DVec2::splat(0.5), 0.1); (MAX_ENTRIES / 4) + 1];
        let bins = BinGrid::from_supports(&bounds, &supports, 1.0);
        assert_eq!(bins.count, [1, 1]);
        assert_eq!(bins.entries(), supports.len());
    }

    #[test]
    fn no_obstacles_gives_one_empty_table() {
        let bounds = Bounds {
            min: DVec2::ZERO,
            max: DVec2::ONE,
        };
        let bins = BinGrid::build(&bounds, &[], 0.0);
        assert_eq!(bins.entries(), 0);
        assert!(bins.bin(0, 0).is_empty());
    }
}

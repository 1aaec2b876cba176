//! Dense grids of the field: where the cells are ([`GridSpec`]) and what each holds
//! ([`FieldGrid`]). Who fills them is the evaluator's business (`src/evaluator.rs`).
//!
//! A grid of W×H samples the bounds at cell centres, x_i = xmin + (i + 0.5)·(xmax − xmin)/W;
//! arrays are row-major with row index = y index (row 0 = ymin).

use glam::DVec2;

use crate::obstacle_index::ObstacleIndex;
use crate::scene::{Bounds, Scene};

/// Largest grid side accepted: 3 arrays of 32768² f32 are already 12 GiB of host memory.
pub const MAX_SIDE: u32 = 32768;

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GridSpec {
    pub bounds: Bounds,
    pub width: u32,
    pub height: u32,
}

#[derive(Debug, thiserror::Error)]
pub enum GridError {
    #[error("grid size {width}x{height}: each side must be between 1 and {MAX_SIDE}")]
    SizeOutOfRange { width: u32, height: u32 },
    #[error("grid size {width}x{height} needs {needed_mib} MiB for its three f32 arrays, more than the {available_mib} MiB this machine has free; use a smaller --size")]
    TooMuchMemory {
        width: u32,
        height: u32,
        needed_mib: u64,
        available_mib: u64,
    },
}

/// Bytes a field grid holds per cell: potential, force x, force y.
const BYTES_PER_CELL: u64 = 12;
/// Share of the free memory a grid may take: the GPU's staging copies and the caller's own work
/// need the rest.
const MEMORY_SHARE: f64 = 0.5;

/// What a size counts, for its messages.
#[derive(Debug, Clone, Copy)]
pub enum SizeUnit {
    Pixels,
    Cells,
}

impl SizeUnit {
    fn one(self) -> &'static str {
        match self {
            SizeUnit::Pixels => "pixel",
            SizeUnit::Cells => "cell",
        }
    }
}

/// The one parser for every size a user types (`--size`, `--grid`, a link's `size=`): `WxH`,
/// `W×H`, or one number for a square, each side from 1 to [`MAX_SIDE`]. `what` names the flag or
/// key in the one-line message that says what is wrong.
pub fn parse_size(what: &str, text: &str, unit: SizeUnit) -> Result<(u32, u32), String> {
    let bad = || {
        format!(
            "{what} `{text}`: expected WIDTHxHEIGHT in {}s (or one number for a square), e.g. 1600x1200",
            unit.one()
        )
    };
    let side = |s: &str| s.trim().parse::<u32>().map_err(|_| bad());
    let (width, height) = match text.split_once(['x', 'X', '×']) {
        Some((w, h)) => (side(w)?, side(h)?),
        None => {
            let n = side(text)?;
            (n, n)
        }
    };
    let one = unit.one();
    if width == 0 || height == 0 {
        return Err(format!(
            "{what} {width}x{height}: both sides must be at least 1 {one}"
        ));
    }
    if width > MAX_SIDE || height > MAX_SIDE {
        return Err(format!(
            "{what} {width}x{height}: each side must be at most {MAX_SIDE} {one}s"
        ));
    }
    Ok((width, height))
}

impl GridSpec {
    pub fn new(bounds: Bounds, width: u32, height: u32) -> Result<GridSpec, GridError> {
        if !(1..=MAX_SIDE).contains(&width) || !(1..=MAX_SIDE).contains(&height) {
            return Err(GridError::SizeOutOfRange { width, height });
        }
        Ok(GridSpec {
            bounds,
            width,
            height,
        })
    }

    /// Refuses, before any work, a grid whose arrays would not fit in the free memory.
    pub fn check_memory(&self) -> Result<(), GridError> {
        let needed = self.cells() as u64 * BYTES_PER_CELL;
        match crate::memory::available() {
            Some(free) if needed as f64 > MEMORY_SHARE * free as f64 => {
                Err(GridError::TooMuchMemory {
                    width: self.width,
                    height: self.height,
                    needed_mib: needed >> 20,
                    available_mib: free >> 20,
                })
            }
            _ => Ok(()),
        }
    }

    /// The `size` cells from column `origin[0]`, row `origin[1]` on, as a grid of their own: its
    /// cell centres are this grid's.
    pub fn sub_grid(&self, origin: [u32; 2], size: [u32; 2]) -> GridSpec {
        let cell = self.cell_size();
        let min = self.bounds.min + cell * DVec2::new(origin[0] as f64, origin[1] as f64);
        GridSpec {
            bounds: Bounds {
                min,
                max: min + cell * DVec2::new(size[0] as f64, size[1] as f64),
            },
            width: size[0],
            height: size[1],
        }
    }

    /// The same bounds with at most `side` cells along either side, keeping the cells' shape:
    /// this grid itself when it is no larger.
    pub fn at_most(&self, side: u32) -> GridSpec {
        let long = self.width.max(self.height);
        if long <= side {
            return *self;
        }
        let shrink = |n: u32| ((n as u64 * side as u64).div_ceil(long as u64) as u32).max(1);
        GridSpec {
            bounds: self.bounds,
            width: shrink(self.width),
            height: shrink(self.height),
        }
    }

    pub fn cells(&self) -> usize {
        self.width as usize * self.height as usize
    }

    pub fn cell_size(&self) -> DVec2 {
        self.bounds.size() / DVec2::new(self.width as f64, self.height as f64)
    }

    /// x of column `i`'s cell centre.
    pub fn x(&self, i: u32) -> f64 {
        self.bounds.min.x + (i as f64 + 0.5) * self.cell_size().x
    }

    /// y of row `j`'s cell centre.
    pub fn y(&self, j: u32) -> f64 {
        self.bounds.min.y + (j as f64 + 0.5) * self.cell_size().y
    }

    pub fn position(&self, i: u32, j: u32) -> DVec2 {
        DVec2::new(self.x(i), self.y(j))
    }

    /// Index of cell (i, j) in the row-major arrays.
    pub fn index(&self, i: u32, j: u32) -> usize {
        j as usize * self.width as usize + i as usize
    }
}

/// U_t and F_t at every cell centre, in f32 whichever evaluator filled it.
#[derive(Debug, Clone, PartialEq)]
pub struct FieldGrid {
    pub spec: GridSpec,
    pub potential: Vec<f32>,
    pub force_x: Vec<f32>,
    pub force_y: Vec<f32>,
}

impl FieldGrid {
    /// A grid of zeros, for an evaluator to fill.
    pub fn zeroed(spec: GridSpec) -> FieldGrid {
        let n = spec.cells();
        FieldGrid {
            spec,
            potential: vec![0.0; n],
            force_x: vec![0.0; n],
            force_y: vec![0.0; n],
        }
    }

    /// The f64 reference model at every cell, rows in parallel (`auto` by the static side rule).
    /// Each cell asks only the obstacles near it ([`ObstacleIndex`], built once for the grid),
    /// which gives the sample [`crate::field::evaluate`] gives from all of them.
    pub fn cpu(scene: &Scene, spec: GridSpec) -> FieldGrid {
        let index = ObstacleIndex::new(scene);
        let mut grid = FieldGrid::zeroed(spec);
        let w = spec.width as usize;
        let planes = [&mut grid.potential, &mut grid.force_x, &mut grid.force_y];
        crate::par::for_each_row3(w, planes.map(|p| p.as_mut_slice()), |j, u, fx, fy| {
            let y = spec.y(j as u32);
            for i in 0..w {
                let s = index.evaluate(DVec2::new(spec.x(i as u32), y));
                u[i] = s.u_t as f32;
                fx[i] = s.f_t.x as f32;
                fy[i] = s.f_t.y as f32;
            }
        });
        grid
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cell_centres_and_row_order() {
        let bounds = Bounds {
            min: DVec2::new(10.0, -4.0),
            max: DVec2::new(14.0, 4.0),
        };
        let spec = GridSpec::new(bounds, 4, 2).unwrap();
        assert_eq!(spec.x(0), 10.5);
        assert_eq!(spec.x(3), 13.5);
        assert_eq!(spec.y(0), -2.0);
        assert_eq!(spec.y(1), 2.0);
        assert_eq!(spec.index(3, 1), 7);
    }

    #[test]
    fn sub_grids_share_the_cell_centres_and_overviews_keep_the_shape() {
        let bounds = Bounds {
            min: DVec2::new(-3.0, 1.0),
            max: DVec2::new(5.0, 7.0),
        };
        let spec = GridSpec::new(bounds, 80, 30).unwrap();
        let sub = spec.sub_grid([10, 4], [7, 9]);
        for (i, j) in [(0, 0), (6, 8), (3, 5)] {
            let d = sub.position(i, j) - spec.position(i + 10, j + 4);
            assert!(d.length() < 1e-12, "{d:?}");
        }
        assert_eq!(spec.at_most(100), spec);
        let small = spec.at_most(40);
        assert_eq!((small.width, small.height), (40, 15));
        assert_eq!(small.bounds, bounds);
    }

    #[test]
    fn cpu_grid_matches_the_model_cell_by_cell() {
        let scene = Scene::default_scene();
        let spec = GridSpec::new(scene.bounds, 37, 23).unwrap();
        let grid = FieldGrid::cpu(&scene, spec);
        for (i, j) in [(0, 0), (36, 0), (0, 22), (18, 11)] {
            let s = crate::field::evaluate(&scene, spec.position(i, j));
            let k = spec.index(i, j);
            assert_eq!(grid.potential[k], s.u_t as f32);
            assert_eq!(
                (grid.force_x[k], grid.force_y[k]),
                (s.f_t.x as f32, s.f_t.y as f32)
            );
        }
    }
}

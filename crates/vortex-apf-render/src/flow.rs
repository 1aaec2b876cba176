//! The force's direction as geometry, traced on the CPU from a grid: arrows on a lattice and
//! evenly spaced streamlines (after Jobard & Lefer, 1997). Everything here is in world units.

use glam::DVec2;

use vortex_apf_model::bins::BinGrid;
use vortex_apf_model::geometry::{signed_distance, Bounds};
use vortex_apf_model::grid::FieldGrid;
use vortex_apf_model::map::MapBodies;
use vortex_apf_model::scene::Obstacle;

/// Whether positions lie outside every obstacle's body, where arrows, streamlines and the LIC
/// texture may go: outside the geometric bodies and off a map's blocked cells (occupied, and
/// unknown unless the scene counts unknown as free). The bodies are binned, so a dense scene
/// costs the bodies near a position, not all of them.
pub struct OutsideBodies<'a> {
    obstacles: &'a [Obstacle],
    bins: BinGrid,
    map: Option<&'a MapBodies>,
}

impl<'a> OutsideBodies<'a> {
    /// Bins over `bounds` about `spacing` across (the lattice's spacing is about right).
    pub fn new(obstacles: &'a [Obstacle], bounds: &Bounds, spacing: f64) -> Self {
        // Each body's disc about its centroid, padded against round-off and never smaller than
        // half a bin: a point obstacle has no body but still gets a bin, and registering a disc
        // too large only adds candidates, which the exact test below turns away.
        let pad = 1e-9 * (1.0 + bounds.size().max_element());
        let supports: Vec<(DVec2, f64)> = obstacles
            .iter()
            .map(|o| (o.centroid(), (o.extent() + pad).max(0.5 * spacing)))
            .collect();
        OutsideBodies {
            obstacles,
            bins: BinGrid::over_with(bounds, &supports, 1.0),
            map: None,
        }
    }

    /// The same, with a map's blocked cells as bodies too.
    pub fn with_map(self, map: Option<&'a MapBodies>) -> Self {
        OutsideBodies { map, ..self }
    }

    /// Whether there is any body to be inside of.
    pub fn is_empty(&self) -> bool {
        self.obstacles.is_empty() && self.map.is_none()
    }

    /// Outside every body (the same answer as testing each obstacle in turn) and off the map's
    /// blocked cells.
    pub fn contains(&self, p: DVec2) -> bool {
        let off_map = self.map.is_none_or(|m| m.component_at(p).is_none());
        off_map
            && self
                .bins
                .near(p)
                .iter()
                .all(|&i| signed_distance(&self.obstacles[i as usize].shape, p) > 0.0)
    }
}

/// The force at `p`, bilinear between cell centres (clamped at the border).
pub fn sample_force(grid: &FieldGrid, p: DVec2) -> DVec2 {
    let spec = &grid.spec;
    let g = (p - spec.bounds.min) / spec.cell_size() - DVec2::splat(0.5);
    let (w, h) = (spec.width as i64, spec.height as i64);
    let i0 = (g.x.floor() as i64).clamp(0, w - 1);
    let j0 = (g.y.floor() as i64).clamp(0, h - 1);
    let (i1, j1) = ((i0 + 1).min(w - 1), (j0 + 1).min(h - 1));
    let (fx, fy) = (
        (g.x - g.x.floor()).clamp(0.0, 1.0),
        (g.y - g.y.floor()).clamp(0.0, 1.0),
    );
    let at = |i: i64, j: i64| {
        let k = (j * w + i) as usize;
        DVec2::new(grid.force_x[k] as f64, grid.force_y[k] as f64)
    };
    let bottom = at(i0, j0).lerp(at(i1, j0), fx);
    let top = at(i0, j1).lerp(at(i1, j1), fx);
    bottom.lerp(top, fy)
}

/// Unit direction of the force at `p`, if it has one.
fn direction(grid: &FieldGrid, p: DVec2) -> Option<DVec2> {
    let f = sample_force(grid, p);
    let n = f.length();
    (n.is_finite() && n > 1e-12).then(|| f / n)
}

/// Lattice points `spacing` apart (centred in the bounds) where the force has a direction and
/// `keep` agrees, each with that direction.
pub fn arrow_lattice(
    grid: &FieldGrid,
    spacing: f64,
    keep: impl Fn(DVec2) -> bool,
) -> Vec<(DVec2, DVec2)> {
    let b = grid.spec.bounds;
    let size = b.size();
    let (nx, ny) = (
        (size.x / spacing).floor().max(1.0) as u32,
        (size.y / spacing).floor().max(1.0) as u32,
    );
    let margin = (size - DVec2::new(nx as f64, ny as f64) * spacing) * 0.5;
    let mut arrows = Vec::new();
    for j in 0..ny {
        for i in 0..nx {
            let p = b.min + margin + (DVec2::new(i as f64, j as f64) + 0.5) * spacing;
            if let Some(d) = direction(grid, p).filter(|_| keep(p)) {
                arrows.push((p, d));
            }
        }
    }
    arrows
}

/// Streamlines about `separation` apart: seeded on a lattice, traced both ways with midpoint
/// steps, and stopped where they come within half the separation of a line already drawn,
/// leave the bounds, reach a point where the force vanishes or turns back, or `keep` refuses.
pub fn streamlines(
    grid: &FieldGrid,
    separation: f64,
    keep: impl Fn(DVec2) -> bool,
) -> Vec<Vec<DVec2>> {
    let bounds = grid.spec.bounds;
    let step = separation / 6.0;
    let max_steps = (4.0 * bounds.size().max_element() / step) as usize;
    let mut occupied = Occupancy::new(bounds.min, bounds.size(), separation * 0.5);
    let mut lines = Vec::new();
    let seed_spacing = separation;
    let (nx, ny) = (
        (bounds.size().x / seed_spacing) as u32,
        (bounds.size().y / seed_spacing) as u32,
    );
    for j in 0..ny {
        for i in 0..nx {
            let seed = bounds.min + (DVec2::new(i as f64, j as f64) + 0.5) * seed_spacing;
            if !keep(seed) || occupied.near(seed, separation * 0.9) {
                continue;
            }
            let trace = |sign: f64, occupied: &Occupancy| {
                let mut points = vec![seed];
                let mut p = seed;
                for _ in 0..max_steps {
                    let Some(d1) = direction(grid, p) else { break };
                    let mid = p + d1 * (0.5 * step * sign);
                    let Some(d2) = direction(grid, mid) else {
                        break;
                    };
                    // A sink or a turn back within one step: a stationary point is here.
                    if d1.dot(d2) < 0.0 {
                        break;
                    }
                    let next = p + d2 * (step * sign);
                    if !bounds.contains(next)
                        || !keep(next)
                        || occupied.near(next, separation * 0.5)
                    {
                        break;
                    }
                    points.push(next);
                    p = next;
                }
                points
            };
            let backward = trace(-1.0, &occupied);
            let forward = trace(1.0, &occupied);
            let mut line: Vec<DVec2> = backward.into_iter().rev().collect();
            line.extend(forward.into_iter().skip(1));
            // Stubs read as noise.
            if line.len() as f64 * step >= 1.5 * separation {
                for &p in &line {
                    occupied.insert(p);
                }
                lines.push(line);
            }
        }
    }
    lines
}

/// Points already on a streamline, bucketed for "is anything within r" queries.
struct Occupancy {
    origin: DVec2,
    cell: f64,
    nx: usize,
    ny: usize,
    buckets: Vec<Vec<DVec2>>,
}

impl Occupancy {
    fn new(origin: DVec2, size: DVec2, cell: f64) -> Occupancy {
        let nx = (size.x / cell).ceil().max(1.0) as usize;
        let ny = (size.y / cell).ceil().max(1.0) as usize;
        Occupancy {
            origin,
            cell,
            nx,
            ny,
            buckets: vec![Vec::new(); nx * ny],
        }
    }

    fn bucket(&self, p: DVec2) -> (usize, usize) {
        let g = ((p - self.origin) / self.cell).floor();
        (
            (g.x.max(0.0) as usize).min(self.nx - 1),
            (g.y.max(0.0) as usize).min(self.ny - 1),
        )
    }

    fn insert(&mut self, p: DVec2) {
        let (i, j) = self.bucket(p);
        self.buckets[j * self.nx + i].push(p);
    }

    fn near(&self, p: DVec2, r: f64) -> bool {
        let reach = (r / self.cell).ceil() as usize;
        let (i, j) = self.bucket(p);
        let (i0, j0) = (i.saturating_sub(reach), j.saturating_sub(reach));
        let (i1, j1) = ((i + reach).min(self.nx - 1), (j + reach).min(self.ny - 1));
        (j0..=j1).any(|jj| {
            (i0..=i1).any(|ii| {
                self.buckets[jj * self.nx + ii]
                    .iter()
                    .any(|q| q.distance_squared(p) < r * r)
            })
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use vortex_apf_model::grid::GridSpec;
    use vortex_apf_model::scene::Bounds;

    /// A uniform rotation about the centre: streamlines are circles.
    fn swirl() -> FieldGrid {
        let bounds = Bounds {
            min: DVec2::splat(-1.0),
            max: DVec2::splat(1.0),
        };
        let spec = GridSpec::new(bounds, 64, 64).unwrap();
        let mut grid = FieldGrid::zeroed(spec);
        for j in 0..64 {
            for i in 0..64 {
                let p = spec.position(i, j);
                let k = spec.index(i, j);
                grid.force_x[k] = -p.y as f32;
                grid.force_y[k] = p.x as f32;
            }
        }
        grid
    }

    #[test]
    fn bilinear_sampling_reproduces_a_linear_field() {
        let grid = swirl();
        let f = sample_force(&grid, DVec2::new(0.3, -0.2));
        assert!((f - DVec2::new(0.2, 0.3)).length() < 1e-6, "{f}");
    }

    #[test]
    fn streamlines_of_a_swirl_keep_their_radius_and_spacing() {
        let grid = swirl();
        let lines = streamlines(&grid, 0.2, |_| true);
        assert!(lines.len() >= 3, "{}", lines.len());
        for line in &lines {
            let r0 = line[0].length();
            assert!(
                line.iter().all(|p| (p.length() - r0).abs() < 0.05),
                "a streamline drifted off its circle"
            );
        }
    }

    #[test]
    fn arrows_follow_the_field() {
        let grid = swirl();
        let arrows = arrow_lattice(&grid, 0.5, |p| p.x > 0.0);
        assert_eq!(arrows.len(), 8);
        for (p, d) in arrows {
            assert!(p.x > 0.0 && (d.dot(p)).abs() < 1e-6);
        }
    }
}

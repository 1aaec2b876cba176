//! The CPU's spatial index: which geometric obstacles can matter at a position, so the planner,
//! the CPU grid and the CPU basin map pay for the obstacles near a point instead of all of them.
//!
//! [`ObstacleIndex`] bins the obstacles with the GPU kernels' builder ([`BinGrid`]): each bin
//! lists, in ascending order, every obstacle whose support — ρ0 (or its body margin, if larger)
//! plus the body's extent about its centroid — meets the bin. Nothing outside its support can
//! repel, latch a vortex sign or hold a position inside its body, so a sum over a bin adds the
//! same non-zero terms in the same order as the sum over every obstacle ([`field`] skips the zero
//! ones): indexed results equal the unindexed ones bit for bit, not just to round-off.
//!
//! The index borrows the scene it was built from. While it lives the scene cannot change, so an
//! edited scene (the viewer mutates `scene.obstacles`) can never be evaluated through a stale
//! index; building one costs one pass over the obstacles, done once per plan, grid or basin map.
//! Map components are not binned here: [`crate::map::MapBodies::near`] indexes them already.
//!
//! `closest_approaches` answers the other per-obstacle question a plan asks — how close the
//! path came to each obstacle — with a 2-d tree over the path instead of every obstacle at
//! every step.

use std::sync::Arc;

use glam::DVec2;

use crate::bins::BinGrid;
use crate::field::{self, Measured, Sample};
use crate::geometry::{signed_distance, Bounds, PreparedShape};
use crate::harmonic::{self, HarmonicField};
use crate::scene::{Obstacle, Scene};

/// Bins per typical support radius along each axis. The CPU visits a bin's list once per
/// evaluation, so moderately fine bins pay (about twice the obstacles that really reach a
/// point are visited) without registering each obstacle in too many bins.
const BINS_PER_SUPPORT: f64 = 2.0;

/// Up to this many obstacles are not binned: every one is a candidate everywhere. Finding a
/// position's bin costs more than ruling out a handful of discs by their squared distances
/// ([`PreparedShape::beyond`]), and the results are the same either way.
const FEW_OBSTACLES: usize = 4;

/// A scene with its obstacles binned: evaluate, test containment and list candidates by the
/// obstacles near a position.
#[derive(Debug, Clone)]
pub struct ObstacleIndex<'a> {
    scene: &'a Scene,
    /// `None` for [`ObstacleIndex::exhaustive`].
    bins: Option<BinGrid>,
    /// Every obstacle index, ascending: the candidates of an exhaustive index.
    all: Vec<u32>,
    /// The solved field of a `harmonic` scene (from the solve cache), which every evaluation
    /// samples instead of summing obstacles.
    harmonic: Option<Arc<HarmonicField>>,
    /// Each obstacle's shape prepared for distances, its centroid, and how far it can matter
    /// beyond its body (ρ0, or its body margin if larger), in scene order.
    shapes: Vec<PreparedShape>,
    centroids: Vec<DVec2>,
    reaches: Vec<f64>,
}

impl<'a> ObstacleIndex<'a> {
    /// Bins `scene`'s geometric obstacles over the box that holds all their supports, so a
    /// position outside the box (outside the scene's bounds too) is correctly reached by none.
    pub fn new(scene: &'a Scene) -> ObstacleIndex<'a> {
        if scene.obstacles.len() <= FEW_OBSTACLES {
            return ObstacleIndex::exhaustive(scene);
        }
        let mut supports: Vec<(DVec2, f64)> = scene
            .obstacles
            .iter()
            .map(|o| (o.centroid(), reach(scene, o)))
            .collect();
        // Round-off can put a position in the bin next to the one it lies in, and a distance
        // computed one way a few ulps from the same distance computed another: pad every support
        // by far more than either.
        let scale = supports
            .iter()
            .map(|&(c, r)| c.abs().max_element() + r)
            .fold(1.0, f64::max);
        let margin = 1e-9 * scale;
        for support in &mut supports {
            support.1 += margin;
        }
        let bounds = supports
            .iter()
            .map(|&(c, r)| Bounds {
                min: c - r,
                max: c + r,
            })
            .reduce(|a, b| Bounds {
                min: a.min.min(b.min),
                max: a.max.max(b.max),
            })
            .unwrap_or(scene.bounds);
        let bins = BinGrid::from_supports(&bounds, &supports, BINS_PER_SUPPORT);
        ObstacleIndex {
            bins: Some(bins),
            all: Vec::new(),
            ..ObstacleIndex::exhaustive(scene)
        }
    }

    /// The reference the bins are tested against: every obstacle is a candidate everywhere,
    /// which is how the model was evaluated before the index (one pass over all obstacles per
    /// evaluation). Same results, at O(obstacles) per evaluation.
    pub fn exhaustive(scene: &'a Scene) -> ObstacleIndex<'a> {
        ObstacleIndex {
            scene,
            bins: None,
            all: (0..scene.obstacles.len() as u32).collect(),
            harmonic: solved(scene),
            shapes: scene
                .obstacles
                .iter()
                .map(|o| PreparedShape::new(&o.shape))
                .collect(),
            centroids: scene.obstacles.iter().map(Obstacle::centroid).collect(),
            reaches: scene
                .obstacles
                .iter()
                .map(|o| o.rho0.max(scene.body_margin(o)))
                .collect(),
        }
    }

    /// The scene this index was built from.
    pub fn scene(&self) -> &'a Scene {
        self.scene
    }

    /// The solved field of a `harmonic` scene, `None` in the closed-form modes.
    pub fn harmonic(&self) -> Option<&Arc<HarmonicField>> {
        self.harmonic.as_ref()
    }

    /// The bins, for tests and statistics (`None` for an exhaustive index, and for a scene of
    /// [`FEW_OBSTACLES`] or fewer).
    pub fn bins(&self) -> Option<&BinGrid> {
        self.bins.as_ref()
    }

    /// Indices of the geometric obstacles that may reach `q`, ascending: a superset of those
    /// within their ρ0 of `q` or holding `q` in their body.
    pub fn near(&self, q: DVec2) -> impl Iterator<Item = usize> + '_ {
        let candidates = match &self.bins {
            Some(bins) => bins.near(q),
            None => &self.all,
        };
        candidates.iter().map(|&i| i as usize)
    }

    /// [`field::evaluate`] through the index: the same sample, bit for bit.
    pub fn evaluate(&self, q: DVec2) -> Sample {
        let scene = self.scene;
        let direction = scene.field.direction;
        self.evaluate_with_signs(q, |_, centre| {
            field::direction_sign(direction, centre, scene.goal, q)
        })
    }

    /// [`field::evaluate_with_signs`] through the index: the same sample, bit for bit.
    pub(crate) fn evaluate_with_signs(
        &self,
        q: DVec2,
        sign: impl FnMut(usize, DVec2) -> f64,
    ) -> Sample {
        if let Some(solved) = &self.harmonic {
            return field::solved_sample(solved, q);
        }
        field::evaluate_among(self.scene, self.near(q), q, sign)
    }

    /// [`Scene::obstacle_containing`] through the index: the same body.
    pub fn obstacle_containing(&self, q: DVec2) -> Option<usize> {
        let scene = self.scene;
        self.near(q)
            .find(|&i| {
                self.shapes[i].distance_and_normal(q).0 < scene.body_margin(&scene.obstacles[i])
            })
            .or_else(|| self.map_component_containing(q))
    }

    /// The body number (after the geometric obstacles) of the map component holding `q`.
    pub(crate) fn map_component_containing(&self, q: DVec2) -> Option<usize> {
        let map = self.scene.map.as_ref()?;
        Some(self.scene.obstacles.len() + map.bodies.component_at(q)?)
    }

    /// The candidates of [`ObstacleIndex::near`] at `q` that can matter there, ascending,
    /// measured: each one's signed distance and normal (as
    /// [`crate::geometry::distance_and_normal`] gives them), centroid and ρ0, appended to `out`.
    /// A candidate surely beyond its reach ([`PreparedShape::beyond`]) is left out: it would add
    /// no term to the field, hold no position and latch no turn.
    pub(crate) fn measure(&self, q: DVec2, out: &mut Vec<Measured>) {
        for i in self.near(q) {
            if self.shapes[i].beyond(q, self.reaches[i]) {
                continue;
            }
            let (distance, away) = self.shapes[i].distance_and_normal(q);
            out.push(Measured {
                body: i,
                centre: self.centroids[i],
                distance,
                away,
                rho0: self.scene.obstacles[i].rho0,
            });
        }
    }
}

/// The scene's solved field when its mode needs one (solved now unless cached).
fn solved(scene: &Scene) -> Option<Arc<HarmonicField>> {
    scene
        .field
        .mode
        .is_solved()
        .then(|| harmonic::field_for(scene))
}

/// How far from its centroid an obstacle can matter: it repels within ρ0 of its body, holds a
/// position within its body margin (a point's ρ_min), and its body lies within its extent.
fn reach(scene: &Scene, o: &Obstacle) -> f64 {
    o.rho0.max(scene.body_margin(o)) + o.extent()
}

/// For each obstacle, the least signed distance from any of `path`'s points to its body (a
/// point obstacle's centre): the same numbers as taking the minimum over every point, found by
/// a branch-and-bound search of a 2-d tree over the path.
///
/// Exact because the body lies in the disc of its extent about its centroid, so a point at
/// distance d from the centroid is at least d − extent from the body, and at most d (the
/// centroid is in the body): points that cannot beat the best so far are skipped, never a point
/// that could. Obstacles are taken in Z order of their centroids, each search starting from the
/// path point nearest the one before, so most of the tree is skipped from the first step.
pub(crate) fn closest_approaches(obstacles: &[Obstacle], path: &[DVec2]) -> Vec<f64> {
    let mut clearances = vec![f64::INFINITY; obstacles.len()];
    if path.is_empty() {
        return clearances;
    }
    let tree = PointTree::new(path);
    let centres: Vec<DVec2> = obstacles.iter().map(Obstacle::centroid).collect();
    let mut order: Vec<usize> = (0..obstacles.len()).collect();
    let keys = z_order(&centres);
    order.sort_unstable_by_key(|&i| keys[i]);
    // Runs of the Z order on all cores: a run's first search starts from the path's start, and
    // the starting point only decides how much of the tree is skipped, never the answer.
    let runs: Vec<&[usize]> = order.chunks(OBSTACLES_PER_RUN).collect();
    let found = crate::par::map_slice(&runs, |run| {
        let mut stack = Vec::new();
        let mut guess = path[0];
        run.iter()
            .map(|&i| {
                let (o, centre) = (&obstacles[i], centres[i]);
                let extent = o.extent();
                // Below any rounding in the bound d − extent, far above none.
                let slack = 1e-9 * (1.0 + centre.abs().max_element() + extent);
                let (clearance, at) = tree.min_by(
                    |min, max| centre.clamp(min, max).distance(centre) - extent - slack,
                    |p| signed_distance(&o.shape, p),
                    guess,
                    &mut stack,
                );
                guess = at;
                (i, clearance)
            })
            .collect::<Vec<_>>()
    });
    for (i, clearance) in found.into_iter().flatten() {
        clearances[i] = clearance;
    }
    clearances
}

/// Obstacles whose closest approaches one core finds in a row.
const OBSTACLES_PER_RUN: usize = 512;

/// Each point's position along a Z-order (Morton) curve over the points' bounding box: sorting
/// by it keeps points that are close in the plane mostly close in the order.
fn z_order(points: &[DVec2]) -> Vec<u64> {
    let (min, max) = points.iter().fold(
        (DVec2::splat(f64::INFINITY), DVec2::splat(f64::NEG_INFINITY)),
        |(a, b), &p| (a.min(p), b.max(p)),
    );
    let scale = DVec2::splat(65535.0) / (max - min).max(DVec2::splat(f64::MIN_POSITIVE));
    let spread = |v: f64| {
        let mut x = v as u64 & 0xffff;
        x = (x | (x << 8)) & 0x00ff_00ff;
        x = (x | (x << 4)) & 0x0f0f_0f0f;
        x = (x | (x << 2)) & 0x3333_3333;
        (x | (x << 1)) & 0x5555_5555
    };
    points
        .iter()
        .map(|&p| {
            let cell = ((p - min) * scale).clamp(DVec2::ZERO, DVec2::splat(65535.0));
            spread(cell.x) | (spread(cell.y) << 1)
        })
        .collect()
}

/// Leaves hold at most this many points.
const LEAF: usize = 8;

/// A static 2-d tree over a point set: each node's box and its points' range in `points`, which
/// the build reorders.
struct PointTree {
    points: Vec<DVec2>,
    nodes: Vec<Node>,
}

struct Node {
    min: DVec2,
    max: DVec2,
    range: (usize, usize),
    /// The two halves, when the node is not a leaf.
    children: Option<(usize, usize)>,
}

impl PointTree {
    fn new(points: &[DVec2]) -> PointTree {
        let mut tree = PointTree {
            points: points.to_vec(),
            nodes: Vec::with_capacity(2 * points.len() / LEAF + 1),
        };
        tree.build(0, points.len());
        tree
    }

    /// Adds the node over `points[lo..hi]` (and its subtree); returns its index.
    fn build(&mut self, lo: usize, hi: usize) -> usize {
        let slice = &mut self.points[lo..hi];
        let (min, max) = slice.iter().fold(
            (DVec2::splat(f64::INFINITY), DVec2::splat(f64::NEG_INFINITY)),
            |(a, b), &p| (a.min(p), b.max(p)),
        );
        let index = self.nodes.len();
        self.nodes.push(Node {
            min,
            max,
            range: (lo, hi),
            children: None,
        });
        if hi - lo > LEAF {
            let axis = usize::from((max - min).y > (max - min).x);
            let mid = (hi - lo) / 2;
            slice.select_nth_unstable_by(mid, |a, b| a[axis].total_cmp(&b[axis]));
            let left = self.build(lo, lo + mid);
            let right = self.build(lo + mid, hi);
            self.nodes[index].children = Some((left, right));
        }
        index
    }

    /// The least `value(p)` over the points and a point that gives it, where `bound(min, max)`
    /// is at most `value` of any point in the box [min, max]: boxes whose bound exceeds the best
    /// so far are skipped. The search starts from `guess`, one of the points: the better the
    /// guess, the more is skipped. `stack` is scratch space, kept between searches.
    fn min_by(
        &self,
        bound: impl Fn(DVec2, DVec2) -> f64,
        value: impl Fn(DVec2) -> f64,
        guess: DVec2,
        stack: &mut Vec<(usize, f64)>,
    ) -> (f64, DVec2) {
        let (mut best, mut at) = (value(guess), guess);
        stack.clear();
        stack.push((0, f64::NEG_INFINITY));
        while let Some((index, lower)) = stack.pop() {
            if lower > best {
                continue;
            }
            let node = &self.nodes[index];
            match node.children {
                None => {
                    for &p in &self.points[node.range.0..node.range.1] {
                        let v = value(p);
                        if v < best {
                            (best, at) = (v, p);
                        }
                    }
                }
                Some((a, b)) => {
                    let bound_of = |i: usize| bound(self.nodes[i].min, self.nodes[i].max);
                    let (la, lb) = (bound_of(a), bound_of(b));
                    // The nearer half last, so it is searched first.
                    let (near, far) = if la <= lb {
                        ((a, la), (b, lb))
                    } else {
                        ((b, lb), (a, la))
                    };
                    if far.1 <= best {
                        stack.push(far);
                    }
                    if near.1 <= best {
                        stack.push(near);
                    }
                }
            }
        }
        (best, at)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::random_scene::{RandomSceneSpec, ShapeKind};
    use crate::rng::Rng;

    #[test]
    fn closest_approaches_equal_the_minimum_over_every_point() {
        let mut rng = Rng::new(7);
        // More obstacles than one run takes, so the runs' answers are put together too.
        let scene = RandomSceneSpec::new(1500, ShapeKind::ALL.to_vec(), false).generate(&mut rng);
        // A wandering path, with repeated points and a few inside bodies.
        let mut path = vec![scene.start];
        for k in 0..2000 {
            let last = *path.last().unwrap();
            let step = DVec2::from_angle(rng.range(0.0, std::f64::consts::TAU));
            path.push(if k % 97 == 0 { last } else { last + 3.0 * step });
        }
        path.extend(scene.obstacles.iter().take(5).map(Obstacle::centroid));
        let fast = closest_approaches(&scene.obstacles, &path);
        for (o, got) in scene.obstacles.iter().zip(&fast) {
            let want = path
                .iter()
                .map(|&p| signed_distance(&o.shape, p))
                .fold(f64::INFINITY, f64::min);
            assert_eq!(*got, want);
        }
        assert!(fast[..5].iter().all(|&c| c <= 0.0));
    }

    #[test]
    fn a_few_obstacles_are_candidates_everywhere() {
        let scene = Scene::default_scene();
        let index = ObstacleIndex::new(&scene);
        assert!(scene.obstacles.len() <= FEW_OBSTACLES && index.bins().is_none());
        let far = scene.bounds.max + DVec2::splat(1e6);
        assert_eq!(index.near(far).count(), scene.obstacles.len());
        assert_eq!(index.evaluate(far), field::evaluate(&scene, far));
    }

    #[test]
    fn a_single_point_path_and_no_obstacles() {
        let scene = Scene::default_scene();
        let got = closest_approaches(&scene.obstacles, &[scene.start]);
        for (o, c) in scene.obstacles.iter().zip(got) {
            assert_eq!(c, signed_distance(&o.shape, scene.start));
        }
        assert!(closest_approaches(&[], &[scene.start]).is_empty());
    }

    #[test]
    fn positions_off_the_bins_are_reached_by_nothing() {
        // More obstacles than are left unbinned.
        let spec = RandomSceneSpec::new(2 * FEW_OBSTACLES, vec![ShapeKind::Discs], false);
        let scene = spec.generate(&mut Rng::new(1));
        let index = ObstacleIndex::new(&scene);
        assert!(index.bins().is_some());
        let far = scene.bounds.max + DVec2::splat(1e6);
        assert_eq!(index.near(far).count(), 0);
        assert_eq!(index.evaluate(far), field::evaluate(&scene, far));
        assert_eq!(index.near(DVec2::NAN).count(), 0);
    }
}

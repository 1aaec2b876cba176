//! A swarm described by a few numbers, and the swarm generated from it: starts on a jittered
//! lattice (robots never overlap), goals by a rule, all drawn from one seed.

use glam::DVec2;

use super::Swarm;
use crate::rng::Rng;
use crate::scene::{Bounds, GoalRule, SceneSwarm, SwarmSpec};

/// Free space kept between two robots' surfaces on the lattice, as a share of their radius:
/// robots start apart, not touching, so the first step is not one of maximal repulsion.
pub const MIN_GAP: f64 = 0.5;

impl SwarmSpec {
    /// The swarm for robots of `radius`: starts at distinct sites of a jittered lattice in the
    /// start region, no two closer than 2·radius·(1 + [`MIN_GAP`]) between centres; the same
    /// swarm for the same spec on every platform. Fails, saying how many fit, when `count`
    /// robots do not fit the region (or a goal region) at that spacing.
    pub fn generate(&self, radius: f64) -> Result<Swarm, String> {
        if !(radius.is_finite() && radius >= 0.0) {
            return Err(format!(
                "the robots' radius must be a finite number of at least 0, got {radius}"
            ));
        }
        let mut rng = Rng::new(self.seed);
        let starts = lattice(&self.start, self.count, radius, &mut rng)
            .map_err(|e| format!("the start region {e}"))?;
        let centre = 0.5 * (self.start.min + self.start.max);
        let goals = match self.goal {
            GoalRule::Opposite => starts.iter().map(|&q| 2.0 * centre - q).collect(),
            GoalRule::MirrorX => starts
                .iter()
                .map(|&q| DVec2::new(2.0 * centre.x - q.x, q.y))
                .collect(),
            GoalRule::MirrorY => starts
                .iter()
                .map(|&q| DVec2::new(q.x, 2.0 * centre.y - q.y))
                .collect(),
            GoalRule::Region(region) => lattice(&region, self.count, radius, &mut rng)
                .map_err(|e| format!("the goal region {e}"))?,
        };
        Ok(Swarm::new(starts, goals))
    }
}

/// `count` distinct sites, in random order, of the coarsest square lattice over `region` that
/// has that many, each jittered within its cell so that no two are closer than the spacing
/// robots of `radius` keep.
fn lattice(
    region: &Bounds,
    count: usize,
    radius: f64,
    rng: &mut Rng,
) -> Result<Vec<DVec2>, String> {
    let size = region.size();
    let words = || {
        format!(
            "[{}, {}, {}, {}]",
            region.min.x, region.min.y, region.max.x, region.max.y
        )
    };
    if !(size.x > 0.0 && size.y > 0.0 && size.is_finite() && region.min.is_finite()) {
        return Err(format!("{} is not a box of positive size", words()));
    }
    if count == 0 {
        return Ok(Vec::new());
    }
    let spacing = 2.0 * radius * (1.0 + MIN_GAP);
    let mut pitch = lattice_pitch(size, count);
    if pitch < spacing && sites_at(size, spacing) >= count as f64 {
        // The shrinking search stepped past the tightest spacing that still fits.
        pitch = spacing;
    }
    if pitch < spacing || pitch <= 0.0 {
        let fit = |l: f64| {
            if spacing > 0.0 {
                (l / spacing).floor()
            } else {
                f64::INFINITY
            }
        };
        return Err(format!(
            "{} holds at most {} robots of radius {radius} (centres {spacing} apart), not {count}",
            words(),
            fit(size.x) * fit(size.y)
        ));
    }
    let columns = (size.x / pitch).floor() as usize;
    let sites = columns * (size.y / pitch).floor() as usize;
    // Each site moves at most this far along each axis: two neighbours then stay `spacing`
    // apart along the axis that separates them.
    let jitter = 0.45 * (pitch - spacing);
    let chosen = choose(sites, count, rng);
    Ok(chosen
        .into_iter()
        .map(|s| {
            let cell = DVec2::new((s % columns) as f64, (s / columns) as f64);
            let wiggle = DVec2::new(rng.range(-jitter, jitter), rng.range(-jitter, jitter));
            region.min + (cell + 0.5) * pitch + wiggle
        })
        .collect())
}

/// The largest square pitch at which a lattice over `size` has at least `count` sites.
fn lattice_pitch(size: DVec2, count: usize) -> f64 {
    let sites = |p: f64| sites_at(size, p);
    let mut pitch = (size.x * size.y / count as f64)
        .sqrt()
        .min(size.min_element());
    // The area's square root is an upper bound; shrink by a thousandth until the sites suffice
    // (a few thousand tries at most, and only for narrow regions).
    while sites(pitch) < count as f64 && pitch > 0.0 {
        pitch *= 0.999;
    }
    pitch
}

/// Sites of a square lattice of `pitch` over a box of `size`.
fn sites_at(size: DVec2, pitch: f64) -> f64 {
    (size.x / pitch).floor() * (size.y / pitch).floor()
}

/// `count` of the indices `0..n`, distinct, in random order (a partial Fisher–Yates shuffle).
fn choose(n: usize, count: usize, rng: &mut Rng) -> Vec<usize> {
    let mut all: Vec<usize> = (0..n).collect();
    for k in 0..count {
        let pick = k + rng.below(n - k);
        all.swap(k, pick);
    }
    all.truncate(count);
    all
}

impl SceneSwarm {
    /// The scene's swarm at its start: every robot on its lattice site, bound for its goal.
    pub fn generate(&self) -> Swarm {
        self.spec
            .generate(self.radius)
            .expect("a scene's swarm was generated when it was read")
    }
}

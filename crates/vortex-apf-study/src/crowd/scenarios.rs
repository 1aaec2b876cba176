//! The crowd study's scenes: antipodal circles, and seeded swaps in a box with or without static
//! discs. Every scene shares the gains of the built-in crowd scenes (`swap`, `circle-8`): k_a 1,
//! k_r 1e6, ρ0 50, the hybrid attraction with d* 100, robots of radius 10 at speed 20, one unit
//! a step. A scene is written as a scene file's text and read back, so it passes every check a
//! `[[robots]]` file does (robots apart, goals clear of bodies and of each other).

use std::fmt::Write as _;

use glam::DVec2;
use vortex_apf_model::rng::Rng;
use vortex_apf_model::scene::Scene;

use super::Kind;

/// Every robot's body radius.
pub const RADIUS: f64 = 10.0;
/// Every robot's speed (units per second); a step is one unit, so an iteration is 1/20 s.
pub const SPEED: f64 = 20.0;
/// A circle's least radius; it grows with the count so neighbouring starts are at least
/// [`CIRCLE_SPACING`] radii apart (centre to centre).
pub const CIRCLE_MIN_RADIUS: f64 = 150.0;
pub const CIRCLE_SPACING: f64 = 3.0;
/// A swap box's side: at least this, and [`SWAP_AREA_SIDE`] × √N, so the density stays the
/// same whatever the count.
pub const SWAP_MIN_SIDE: f64 = 300.0;
pub const SWAP_AREA_SIDE: f64 = 80.0;
/// The least surface gap between two robots' starts in a swap (their goals are the same points).
pub const SWAP_GAP: f64 = 20.0;
/// The least surface gap between a disc and any start or goal, and between two discs beyond
/// a robot's diameter (so a robot fits between any two).
pub const DISC_GAP: f64 = 20.0;

/// The scene of `kind` with `count` robots drawn from `seed`. A circle's only draw is its
/// rotation, so its seeds are the same circle turned.
pub fn scene(kind: Kind, count: usize, seed: u64) -> Scene {
    let mut rng = Rng::new(seed);
    let (side, pairs, discs) = match kind {
        Kind::Circle => {
            let (side, pairs) = circle(count, &mut rng);
            (side, pairs, Vec::new())
        }
        Kind::Swap | Kind::SwapObstacles => {
            let side = swap_side(count);
            let points = scatter(count, side, &mut rng);
            let discs = if kind == Kind::SwapObstacles {
                place_discs(disc_count(count), side, &points, &mut rng)
            } else {
                Vec::new()
            };
            (side, swap_pairs(&points), discs)
        }
    };
    let text = scene_text(kind, side, &pairs, &discs);
    Scene::from_toml_str(&text, "<a crowd study scene>", &[])
        .unwrap_or_else(|e| panic!("a generated crowd scene is valid: {e}\n{text}"))
}

/// The circle's radius for `count` robots: neighbouring starts [`CIRCLE_SPACING`] radii apart.
pub fn circle_radius(count: usize) -> f64 {
    let chord = CIRCLE_SPACING * RADIUS;
    let needed = chord / (2.0 * (std::f64::consts::PI / count as f64).sin());
    needed.max(CIRCLE_MIN_RADIUS)
}

/// `count` robots evenly on a circle turned by a random angle, each bound for the point
/// opposite; the square's side around it.
fn circle(count: usize, rng: &mut Rng) -> (f64, Vec<(DVec2, DVec2)>) {
    let r = circle_radius(count);
    let margin = 2.0 * RADIUS + 30.0;
    let centre = DVec2::splat(r + margin);
    let turn = rng.range(0.0, std::f64::consts::TAU);
    let pairs = (0..count)
        .map(|k| {
            let at = DVec2::from_angle(turn + std::f64::consts::TAU * k as f64 / count as f64);
            (centre + r * at, centre - r * at)
        })
        .collect();
    (2.0 * (r + margin), pairs)
}

/// A swap box's side for `count` robots.
pub fn swap_side(count: usize) -> f64 {
    (SWAP_AREA_SIDE * (count as f64).sqrt()).max(SWAP_MIN_SIDE)
}

/// Discs in a swap box for `count` robots: a few, more in a bigger box.
pub fn disc_count(count: usize) -> usize {
    (count / 8).max(2)
}

/// `count` points in the box, no two robots' bodies within [`SWAP_GAP`] of each other, drawn
/// by rejection (the box leaves room for far more).
fn scatter(count: usize, side: f64, rng: &mut Rng) -> Vec<DVec2> {
    let margin = 2.0 * RADIUS;
    let apart = 2.0 * RADIUS + SWAP_GAP;
    let mut points: Vec<DVec2> = Vec::with_capacity(count);
    while points.len() < count {
        let p = DVec2::new(
            rng.range(margin, side - margin),
            rng.range(margin, side - margin),
        );
        if points.iter().all(|q| q.distance(p) >= apart) {
            points.push(p);
        }
    }
    points
}

/// Robots 2k and 2k + 1 exchange places (the points are in random order already).
fn swap_pairs(points: &[DVec2]) -> Vec<(DVec2, DVec2)> {
    points
        .chunks(2)
        .flat_map(|pair| [(pair[0], pair[1]), (pair[1], pair[0])])
        .collect()
}

/// Up to `count` discs (radius 15 to 30) clear of every point and of each other; a disc that
/// finds no room in a few hundred draws is left out.
fn place_discs(count: usize, side: f64, points: &[DVec2], rng: &mut Rng) -> Vec<(DVec2, f64)> {
    let mut discs: Vec<(DVec2, f64)> = Vec::new();
    for _ in 0..count {
        for _attempt in 0..400 {
            let radius = rng.range(15.0, 30.0);
            let c = DVec2::new(
                rng.range(radius, side - radius),
                rng.range(radius, side - radius),
            );
            let clear_of_robots = points
                .iter()
                .all(|p| p.distance(c) >= radius + RADIUS + DISC_GAP);
            let clear_of_discs = discs
                .iter()
                .all(|(d, s)| d.distance(c) >= radius + s + 2.0 * RADIUS + DISC_GAP);
            if clear_of_robots && clear_of_discs {
                discs.push((c, radius));
                break;
            }
        }
    }
    discs
}

/// The scene file's text.
fn scene_text(kind: Kind, side: f64, pairs: &[(DVec2, DVec2)], discs: &[(DVec2, f64)]) -> String {
    let robots = pairs.len();
    let mut text = format!(
        "name = \"crowd-{}-{robots}\"\nbounds = [0.0, 0.0, {side:?}, {side:?}]\n\n\
         [gains]\nk_a = 1.0\nk_r = 1.0e6\nrho0 = 50.0\nattractive = \"hybrid\"\nd_star = 100.0\n\n\
         [field]\nmode = \"vortex\"\ndirection = \"cw\"\n\n\
         [planner]\nstep = 1.0\nspeed = {SPEED:?}\nmax_iterations = {}\ngoal_tolerance = 1.0\n\n\
         [robot]\nradius = {RADIUS:?}\n",
        kind.name(),
        max_iterations(pairs),
    );
    for (start, goal) in pairs {
        let _ = write!(
            text,
            "\n[[robots]]\nstart = [{:?}, {:?}]\ngoal = [{:?}, {:?}]\n",
            start.x, start.y, goal.x, goal.y
        );
    }
    for (centre, radius) in discs {
        let _ = write!(
            text,
            "\n[[obstacles]]\ncenter = [{:?}, {:?}]\nradius = {radius:?}\n",
            centre.x, centre.y
        );
    }
    text
}

/// Three times the longest straight run in steps, and 500 more: room for detours and waits,
/// while a robot circling for ever still ends.
fn max_iterations(pairs: &[(DVec2, DVec2)]) -> usize {
    let longest = pairs
        .iter()
        .map(|(s, g)| s.distance(*g))
        .fold(0.0, f64::max);
    3 * longest.ceil() as usize + 500
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn circles_grow_so_neighbouring_starts_stay_three_radii_apart() {
        assert_eq!(circle_radius(2), CIRCLE_MIN_RADIUS);
        for count in [2, 8, 32, 64, 128] {
            let scene = scene(Kind::Circle, count, 5);
            let crowd = scene.crowd.as_ref().unwrap();
            assert_eq!(crowd.robots.len(), count);
            let least = (1..count)
                .map(|j| crowd.robots[0].start.distance(crowd.robots[j].start))
                .fold(f64::INFINITY, f64::min);
            assert!(least >= CIRCLE_SPACING * RADIUS - 1e-9, "{count}: {least}");
            let centre = 0.5 * (scene.bounds.min + scene.bounds.max);
            for r in &crowd.robots {
                assert!((r.start + r.goal - 2.0 * centre).length() < 1e-9);
            }
        }
    }

    #[test]
    fn swaps_exchange_places_in_pairs_and_discs_keep_clear() {
        let scene = scene(Kind::SwapObstacles, 16, 9);
        let robots = &scene.crowd.as_ref().unwrap().robots;
        for pair in robots.chunks(2) {
            assert_eq!((pair[0].start, pair[0].goal), (pair[1].goal, pair[1].start));
        }
        assert_eq!(scene.obstacles.len(), disc_count(16));
        let again = super::scene(Kind::SwapObstacles, 16, 9);
        assert_eq!(again.to_toml_string(), scene.to_toml_string());
    }
}

//! Solved harmonic fields kept for reuse, keyed by everything the solve depends on.
//!
//! The key is a hash of the bounds, the obstacles' shapes, the map's blocked cells, the goal,
//! the grid and the stopping rule — not the start, the gains or the planner — so moving the
//! start, planning from every cell of a basin map, or a study's scenarios that share a goal all
//! find the solve already done. A few recent fields are kept (each is a few arrays of the grid's
//! size); concurrent requests for one key solve once, the others waiting for it.

use std::collections::hash_map::DefaultHasher;
use std::hash::{Hash, Hasher};
use std::sync::{Arc, Mutex, OnceLock};

use super::grid::HarmonicGrid;
use super::sample::{HarmonicField, SharedField};
use super::{solve, HarmonicSettings, Solution};
use crate::scene::{Scene, Shape};

/// Solved fields kept at once: more than a figure set's four scenes, whose figures and study
/// now ask for them in no fixed order (each field is a few arrays of its grid).
const KEPT: usize = 8;

type Slot = Arc<OnceLock<SharedField>>;

static CACHE: Mutex<Vec<(u64, Slot)>> = Mutex::new(Vec::new());
static WARNINGS: Mutex<Vec<String>> = Mutex::new(Vec::new());

/// The solved field of `scene` (its `[field]` harmonic settings), from the cache or solved now by
/// the f64 reference.
pub fn field_for(scene: &Scene) -> SharedField {
    field_with(scene, solve)
}

/// [`field_for`] with another solver for a field not yet cached (the GPU's kernel).
pub fn field_with(
    scene: &Scene,
    solver: impl FnOnce(&HarmonicGrid, &HarmonicSettings) -> Solution,
) -> SharedField {
    let settings = scene.field.harmonic;
    let slot = slot(key(scene, &settings));
    slot.get_or_init(|| {
        let grid = HarmonicGrid::of_scene(scene, &settings);
        let solution = solver(&grid, &settings);
        if !solution.converged {
            WARNINGS.lock().expect("warnings lock").push(format!(
                "warning: the harmonic solve of `{}` stopped at field.harmonic_max_sweeps = {} \
                 with a last change of {:.3e} (field.harmonic_tolerance = {:.3e}); using it as is",
                scene.name, settings.max_sweeps, solution.last_change, settings.tolerance
            ));
        }
        Arc::new(HarmonicField::new(grid, solution, scene.goal))
    })
    .clone()
}

/// Drops `scene`'s solve from the cache (a solve that must not be reused).
pub fn forget(scene: &Scene) {
    let key = key(scene, &scene.field.harmonic);
    CACHE
        .lock()
        .expect("harmonic cache lock")
        .retain(|(k, _)| *k != key);
}

/// The lines to show the user about solves that ran out of sweeps since the last call.
pub fn take_warnings() -> Vec<String> {
    std::mem::take(&mut *WARNINGS.lock().expect("warnings lock"))
}

/// The cache entry for `key`, made (and the oldest dropped) if there is none.
fn slot(key: u64) -> Slot {
    let mut cache = CACHE.lock().expect("harmonic cache lock");
    if let Some(at) = cache.iter().position(|(k, _)| *k == key) {
        let entry = cache.remove(at);
        let slot = entry.1.clone();
        cache.push(entry);
        return slot;
    }
    if cache.len() >= KEPT {
        cache.remove(0);
    }
    let slot: Slot = Arc::default();
    cache.push((key, slot.clone()));
    slot
}

/// A hash of what the solve depends on.
fn key(scene: &Scene, settings: &HarmonicSettings) -> u64 {
    let mut h = DefaultHasher::new();
    let bits = |h: &mut DefaultHasher, p: glam::DVec2| (p.x.to_bits(), p.y.to_bits()).hash(h);
    bits(&mut h, scene.bounds.min);
    bits(&mut h, scene.bounds.max);
    (
        settings.cells,
        settings.tolerance.to_bits(),
        settings.max_sweeps,
    )
        .hash(&mut h);
    for o in &scene.obstacles {
        match &o.shape {
            Shape::Point { center } => bits(&mut h, *center),
            Shape::Circle { center, radius } => {
                bits(&mut h, *center);
                radius.to_bits().hash(&mut h);
            }
            Shape::Polygon { vertices, rounding } => {
                vertices.iter().for_each(|&v| bits(&mut h, v));
                rounding.to_bits().hash(&mut h);
            }
        }
        0xffu8.hash(&mut h);
    }
    if let Some(map) = &scene.map {
        let g = &map.bodies.grid;
        (g.width, g.height, g.resolution.to_bits()).hash(&mut h);
        bits(&mut h, g.origin);
        map.bodies.labels().hash(&mut h);
    }
    // The exact goal, not only its cell: the field points at the goal itself near it.
    bits(&mut h, scene.goal);
    h.finish()
}

//! What the Moving AI study reads, read and checked in one place for every front end (the CLI's
//! `movingai`, Python's `movingai`): the map scene the scenarios are planned on, the scenarios,
//! and the two files' texts (a shard records their digests).

use std::num::NonZeroUsize;
use std::path::Path;

use super::endpoint_overrides;
use crate::sweep::Variant;
use vortex_apf_model::map::movingai::{parse_map, parse_scen, Scenario};
use vortex_apf_model::map::{MapError, Occupancy, OccupancyGrid};
use vortex_apf_model::scene::{Scene, SceneError};

/// Why the study's inputs were refused; each message names the file and the problem. Both are
/// bad input, which the CLI answers with exit status 2 and Python with `ValueError` (`OSError`
/// for a scene file that cannot be read).
#[derive(Debug, thiserror::Error)]
pub enum InputError {
    #[error(transparent)]
    Map(#[from] MapError),
    #[error(transparent)]
    Scene(#[from] SceneError),
}

/// The study's inputs, checked before any work starts or any file is written.
#[derive(Debug, Clone)]
pub struct MovingaiInputs {
    /// The map scene: the map's default gains, the caller's `--set` overrides on top, and one
    /// scenario's endpoints (each run puts its own in their place).
    pub scene: Scene,
    /// The scenarios in file order, the first `limit` of them when a limit is given.
    pub scenarios: Vec<Scenario>,
    pub map_text: String,
    pub scen_text: String,
}

impl MovingaiInputs {
    /// Reads `map` (a `.map` file) and `scen`, keeps the first `limit` scenarios, loads the map
    /// scene with `overrides` and checks that every variant applies to it.
    pub fn load(
        map: &Path,
        scen: &Path,
        limit: Option<NonZeroUsize>,
        overrides: &[String],
        variants: &[Variant],
    ) -> Result<MovingaiInputs, InputError> {
        let map_name = map.display().to_string();
        let scen_name = scen.display().to_string();
        if !map_name.ends_with(".map") {
            return Err(MapError::new(&map_name, "expected a Moving AI `.map` file").into());
        }
        let map_text = read(map)?;
        let scen_text = read(scen)?;
        let grid = parse_map(&map_text, &map_name)?;
        let mut scenarios = parse_scen(&scen_text, &scen_name, &grid)?;
        if scenarios.is_empty() {
            return Err(MapError::new(&scen_name, "the file holds no scenarios").into());
        }
        scenarios.truncate(limit.map_or(usize::MAX, NonZeroUsize::get));
        let mut all = endpoint_overrides(&grid, loading_scenario(&grid, &scenarios));
        all.extend(overrides.iter().cloned());
        let scene = Scene::load(Some(&map_name), &all)?;
        for v in variants {
            scene.check_mode(v.mode, &map_name)?;
        }
        Ok(MovingaiInputs {
            scene,
            scenarios,
            map_text,
            scen_text,
        })
    }
}

/// Cells of room around an endpoint beyond which [`loading_scenario`] looks no further.
const ENOUGH_ROOM: u32 = 4;

/// The scenario whose endpoints the map scene is loaded with (a scene needs a start and a goal;
/// each run puts its own in their place): the first of those that go somewhere with the most
/// free cells around both ends, so that a robot with a radius (refused where its endpoints do
/// not fit) loads wherever some scenario has room for it.
fn loading_scenario<'a>(grid: &OccupancyGrid, scenarios: &'a [Scenario]) -> &'a Scenario {
    let room = |s: &Scenario| room_around(grid, s.start).min(room_around(grid, s.goal));
    let mut best: Option<(&Scenario, u32)> = None;
    for s in scenarios.iter().filter(|s| s.start != s.goal) {
        let r = room(s);
        if best.is_none_or(|(_, most)| r > most) {
            best = Some((s, r));
        }
        if r >= ENOUGH_ROOM {
            break;
        }
    }
    best.map_or(&scenarios[0], |(s, _)| s)
}

/// The largest k (at most [`ENOUGH_ROOM`]) for which every cell within k cells of `cell` (x, y
/// from the top) is free: off the map counts as blocked.
fn room_around(grid: &OccupancyGrid, (x, y): (u32, u32)) -> u32 {
    let free = |i: i64, j: i64| {
        (0..grid.width as i64).contains(&i)
            && (0..grid.height as i64).contains(&j)
            && grid.at(i as u32, grid.height - 1 - j as u32) == Occupancy::Free
    };
    let (x, y) = (x as i64, y as i64);
    (1..=ENOUGH_ROOM)
        .take_while(|&k| {
            let k = k as i64;
            (-k..=k).all(|d| free(x + d, y - k) && free(x + d, y + k))
                && (-k..=k).all(|d| free(x - k, y + d) && free(x + k, y + d))
        })
        .last()
        .unwrap_or(0)
}

fn read(path: &Path) -> Result<String, MapError> {
    std::fs::read_to_string(path)
        .map_err(|e| MapError::new(&path.display().to_string(), format!("cannot read: {e}")))
}

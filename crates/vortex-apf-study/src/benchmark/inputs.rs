//! What the Moving AI study reads, read and checked in one place for every front end (the CLI's
//! `movingai`, Python's `movingai`): the map scene the scenarios are planned on, the scenarios,
//! and the two files' texts (a shard records their digests).

use std::num::NonZeroUsize;
use std::path::Path;

use super::endpoint_overrides;
use crate::sweep::Variant;
use vortex_apf_model::map::movingai::{parse_map, parse_scen, Scenario};
use vortex_apf_model::map::MapError;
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
    /// The map scene: the map's default gains, the caller's `--set` overrides on top, and the
    /// first scenario's endpoints (each run puts its own in their place).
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
        // The scene needs a start and a goal to load; a scenario that goes somewhere is best.
        let first = scenarios
            .iter()
            .find(|s| s.start != s.goal)
            .unwrap_or(&scenarios[0]);
        let mut all = endpoint_overrides(&grid, first);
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

fn read(path: &Path) -> Result<String, MapError> {
    std::fs::read_to_string(path)
        .map_err(|e| MapError::new(&path.display().to_string(), format!("cannot read: {e}")))
}

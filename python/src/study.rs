//! `movingai`: the Moving AI study as `movingai --json` runs it, from Python.

use pyo3::prelude::*;
use vortex_apf::benchmark::{self, run_benchmark, summarise, summary_json};
use vortex_apf::shard::Shard;
use vortex_apf_model::map::movingai::{parse_map, parse_scen, Scenario};
use vortex_apf_model::map::MapError;
use vortex_apf_model::scene::{parse_variant_list, Scene, Variant};

use crate::errors::{bad_input, detached, map_error, runtime, scene_error};

fn read(path: &str) -> Result<String, MapError> {
    std::fs::read_to_string(path).map_err(|e| MapError::new(path, format!("cannot read: {e}")))
}

/// The variants named (`MODE[-DIRECTION][+ESCAPE]` each), in order without repeats; the
/// paper's study variants when `names` is `None`. Refused with the CLI's message.
fn variants(names: Option<Vec<String>>) -> PyResult<Vec<Variant>> {
    match names {
        None => Ok(Variant::STUDY.to_vec()),
        Some(names) => parse_variant_list(&names.join(",")).map_err(bad_input),
    }
}

/// The map scene the scenarios are planned on and the scenarios, checked as the CLI checks them
/// (the map's default gains, `overrides` on top).
fn inputs(
    map: &str,
    scen: &str,
    limit: Option<usize>,
    overrides: &[String],
) -> PyResult<(Scene, Vec<Scenario>)> {
    if limit == Some(0) {
        return Err(bad_input("limit must be at least 1"));
    }
    if !map.ends_with(".map") {
        return Err(map_error(MapError::new(
            map,
            "expected a Moving AI `.map` file",
        )));
    }
    let grid = parse_map(&read(map).map_err(map_error)?, map).map_err(map_error)?;
    let mut scenarios =
        parse_scen(&read(scen).map_err(map_error)?, scen, &grid).map_err(map_error)?;
    if scenarios.is_empty() {
        return Err(map_error(MapError::new(
            scen,
            "the file holds no scenarios",
        )));
    }
    scenarios.truncate(limit.unwrap_or(usize::MAX));
    // The scene needs a start and a goal to load; each run puts its own in their place.
    let first = scenarios
        .iter()
        .find(|s| s.start != s.goal)
        .unwrap_or(&scenarios[0]);
    let mut all = benchmark::endpoint_overrides(&grid, first);
    all.extend(overrides.iter().cloned());
    let scene = Scene::load(Some(map), &all).map_err(scene_error)?;
    Ok((scene, scenarios))
}

/// Every scenario of `scen` on `map` with each variant, against A*: `movingai --json`'s object.
#[pyfunction]
#[pyo3(signature = (map, scen, modes=None, limit=None, overrides=Vec::new()))]
pub fn movingai(
    py: Python<'_>,
    map: String,
    scen: String,
    modes: Option<Vec<String>>,
    limit: Option<usize>,
    overrides: Vec<String>,
) -> PyResult<String> {
    let variants = variants(modes)?;
    detached(py, || {
        let (scene, scenarios) = inputs(&map, &scen, limit, &overrides)?;
        for v in &variants {
            scene.check_mode(v.mode, &map).map_err(scene_error)?;
        }
        let results =
            run_benchmark(&scene, &scenarios, &variants, Shard::WHOLE, || {}).map_err(runtime)?;
        let times = benchmark::mean_plan_ms(&results, variants.len());
        let summary = summarise(&map, &scen, &results, &variants);
        Ok(summary_json(&summary, Some(&times)))
    })
}

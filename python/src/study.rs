//! `movingai`: the Moving AI study as `movingai --json` runs it, from Python.

use pyo3::prelude::*;
use std::num::NonZeroUsize;
use std::path::Path;

use vortex_apf_model::scene::{parse_variant_list, Variant};
use vortex_apf_study::benchmark::{self, run_benchmark, summarise, summary_json};
use vortex_apf_study::benchmark::{InputError, MovingaiInputs};
use vortex_apf_study::shard::Shard;

use crate::errors::{bad_input, detached, map_error, runtime, scene_error};

/// The variants named (`MODE[-DIRECTION][+ESCAPE]` each), in order without repeats; the
/// paper's study variants when `names` is `None`. Refused with the CLI's message.
fn variants(names: Option<Vec<String>>) -> PyResult<Vec<Variant>> {
    match names {
        None => Ok(Variant::STUDY.to_vec()),
        Some(names) => parse_variant_list(&names.join(",")).map_err(bad_input),
    }
}

/// The study's inputs, read and checked as the CLI reads them.
fn inputs(
    map: &str,
    scen: &str,
    limit: Option<usize>,
    overrides: &[String],
    variants: &[Variant],
) -> PyResult<MovingaiInputs> {
    let limit = match limit {
        Some(0) => return Err(bad_input("limit must be at least 1")),
        n => n.and_then(NonZeroUsize::new),
    };
    MovingaiInputs::load(Path::new(map), Path::new(scen), limit, overrides, variants).map_err(|e| {
        match e {
            InputError::Map(e) => map_error(e),
            InputError::Scene(e) => scene_error(e),
        }
    })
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
        let inputs = inputs(&map, &scen, limit, &overrides, &variants)?;
        let results = run_benchmark(
            &inputs.scene,
            &inputs.scenarios,
            &variants,
            Shard::WHOLE,
            || {},
        )
        .map_err(runtime)?;
        let times = benchmark::mean_plan_ms(&results, variants.len());
        let summary = summarise(&map, &scen, &results, &variants);
        Ok(summary_json(&summary, Some(&times)))
    })
}

//! `merge`: the shard files of one study checked to be all there, once each and from the same
//! study, and their records put back into what the unsharded run writes.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use serde_json::Value;

use super::crowd::CrowdRecord;
use super::moving::MovingRecord;
use super::{fail, MergeError, Results, ScenarioRecord, ShardFile, Study, SweepRecord, SweepStudy};
use crate::benchmark::{self, ScenarioResult};
use crate::crowd::{CrowdConfig, CrowdRun};
use crate::moving::{MovingConfig, MovingRun};
use crate::shard::Shard;
use crate::study_robot::StudyRobot;
use crate::sweep::{self, SweepConfig, Variant};
use vortex_apf_model::map::movingai::Scenario;
use vortex_apf_model::random_scene::ShapeKind;

/// The first key (in sorted order, dotted from the top) at which two identities differ, as
/// `KEY is A here, B there`.
fn first_difference(here: &Value, there: &Value, key: &str) -> Option<String> {
    match (here, there) {
        (Value::Object(a), Value::Object(b)) => {
            let keys: std::collections::BTreeSet<&String> = a.keys().chain(b.keys()).collect();
            keys.into_iter().find_map(|k| {
                let sub = if key.is_empty() {
                    k.clone()
                } else {
                    format!("{key}.{k}")
                };
                first_difference(
                    a.get(k).unwrap_or(&Value::Null),
                    b.get(k).unwrap_or(&Value::Null),
                    &sub,
                )
            })
        }
        (a, b) if a == b => None,
        (a, b) => Some(format!("{key} is {a} here, {b} there")),
    }
}

/// A whole study put back together from its shards.
#[derive(Debug, Clone, PartialEq)]
pub enum Merged {
    Sweep {
        cfg: SweepConfig,
        runs: Vec<sweep::Run>,
    },
    Movingai {
        summary: benchmark::Summary,
        results: Vec<ScenarioResult>,
    },
    Moving {
        cfg: MovingConfig,
        runs: Vec<MovingRun>,
    },
    Crowd {
        cfg: CrowdConfig,
        runs: Vec<CrowdRun>,
    },
}

impl Merged {
    /// "sweep", "movingai", "moving" or "crowd", how many items the study holds, and what they are
    /// ("scenes", "scenarios").
    pub fn describe(&self) -> (&'static str, usize, &'static str) {
        match self {
            Merged::Sweep { cfg, .. } => ("sweep", sweep::scene_count(cfg), "scenes"),
            Merged::Movingai { results, .. } => ("movingai", results.len(), "scenarios"),
            Merged::Moving { cfg, .. } => ("moving", sweep::scene_count(&cfg.sweep), "scenes"),
            Merged::Crowd { cfg, .. } => ("crowd", cfg.scene_count(), "scenes"),
        }
    }
}

/// Checks that `shards` (as [`read_shards`](super::read_shards) gives them, for the folder
/// `dir`) are every shard of one study, once each, and merges them.
pub fn merge(dir: &Path, shards: &[(PathBuf, ShardFile)]) -> Result<Merged, MergeError> {
    check_complete(dir, shards)?;
    let (first_path, first) = &shards[0];
    match &first.study {
        Study::Sweep(study) => merge_sweep(sweep_config(first_path, study)?, shards),
        Study::Moving { sweep, speeds, k_v } => {
            let cfg = MovingConfig {
                sweep: sweep_config(first_path, sweep)?,
                speeds: speeds.clone(),
                k_v: *k_v,
            };
            merge_moving(cfg, shards)
        }
        Study::Movingai {
            map,
            scen,
            variants,
            ..
        } => merge_movingai(map, scen, &variant_list(first_path, variants)?, shards),
        Study::Crowd(study) => merge_crowd(study.config(first_path)?, shards),
    }
}

/// The sweep `study` describes (as the shard `path` records it).
fn sweep_config(path: &Path, study: &SweepStudy) -> Result<SweepConfig, MergeError> {
    let shape =
        |s: &String| ShapeKind::parse(s).ok_or_else(|| fail(path, format!("unknown shape `{s}`")));
    Ok(SweepConfig {
        variants: variant_list(path, &study.variants)?,
        scenes: study.scenes,
        seed: study.seed,
        obstacle_counts: study.obstacles.clone(),
        aligned: study.aligned,
        shapes: study.shapes.iter().map(shape).collect::<Result<_, _>>()?,
        robot: StudyRobot::from_keys(&study.robot).map_err(|e| fail(path, e.to_string()))?,
    })
}

/// Every shard of one study is here, once: the same identity as the first file, no shard twice,
/// each holding its own items, none missing.
fn check_complete(dir: &Path, shards: &[(PathBuf, ShardFile)]) -> Result<(), MergeError> {
    let (first_path, first) = shards
        .first()
        .ok_or_else(|| fail(dir, "no shard files in this folder"))?;
    let mut by_index: BTreeMap<usize, &PathBuf> = BTreeMap::new();
    for (path, file) in shards {
        if let Some(diff) = first_difference(&file.identity(), &first.identity(), "") {
            return Err(fail(
                path,
                format!(
                    "from a different study than {}: {diff}",
                    first_path.display()
                ),
            ));
        }
        if let Some(other) = by_index.insert(file.shard, path) {
            return Err(fail(
                path,
                format!(
                    "shard {} twice: here and in {}",
                    file.shard(),
                    other.display()
                ),
            ));
        }
        let expected: Vec<usize> = file.shard().items(file.study.items()).collect();
        if file.item_indices() != expected {
            return Err(fail(
                path,
                format!("does not hold shard {}'s items of the study", file.shard()),
            ));
        }
    }
    let missing: Vec<String> = (0..first.shards)
        .filter(|k| !by_index.contains_key(k))
        .map(|k| Shard::new(k, first.shards).expect("k < N").file_name())
        .collect();
    if !missing.is_empty() {
        return Err(fail(
            dir,
            format!(
                "{} of {} shards missing: {}",
                missing.len(),
                first.shards,
                missing.join(", ")
            ),
        ));
    }
    Ok(())
}

fn variant(path: &Path, name: &str) -> Result<Variant, MergeError> {
    Variant::parse(name).map_err(|e| fail(path, e))
}

fn variant_list(path: &Path, names: &[String]) -> Result<Vec<Variant>, MergeError> {
    names.iter().map(|name| variant(path, name)).collect()
}

/// Every shard's records of one kind (`pick` finds them; a shard holding another kind is
/// refused as `wrong`), each read back by `read`, in the study's order of `item`. The sort is
/// stable, so a scene's runs keep their order (variant within speed) as one process wrote them.
fn read_back<R, T>(
    shards: &[(PathBuf, ShardFile)],
    pick: fn(&Results) -> Option<&Vec<R>>,
    wrong: &str,
    read: impl Fn(&Path, &R) -> Result<T, MergeError>,
    item: impl Fn(&T) -> usize,
) -> Result<Vec<T>, MergeError> {
    let mut all = Vec::new();
    for (path, file) in shards {
        let records = pick(&file.results).ok_or_else(|| fail(path, wrong))?;
        for r in records {
            all.push(read(path, r)?);
        }
    }
    all.sort_by_key(item);
    Ok(all)
}

fn merge_sweep(cfg: SweepConfig, shards: &[(PathBuf, ShardFile)]) -> Result<Merged, MergeError> {
    let read = |path: &Path, r: &SweepRecord| {
        Ok(sweep::Run {
            scene: r.scene,
            scene_seed: r.scene_seed,
            obstacles: r.obstacles,
            variant: variant(path, &r.plan.variant)?,
            outcome: r.plan.outcome,
            iterations: r.plan.iterations,
            path_length: r.plan.path_length,
            distance_to_goal: r.plan.distance_to_goal,
            astar_length: r.astar_length,
            min_clearance: r.min_clearance,
            turning: r.turning,
        })
    };
    let runs = read_back(
        shards,
        Results::sweep,
        "holds benchmark results in a sweep study",
        read,
        |r| r.scene,
    )?;
    Ok(Merged::Sweep { cfg, runs })
}

fn merge_moving(cfg: MovingConfig, shards: &[(PathBuf, ShardFile)]) -> Result<Merged, MergeError> {
    let read = |path: &Path, r: &MovingRecord| Ok(r.run(variant(path, &r.variant)?));
    let runs = read_back(
        shards,
        Results::moving,
        "holds other results in a moving-obstacle study",
        read,
        |r| r.scene,
    )?;
    Ok(Merged::Moving { cfg, runs })
}

fn merge_crowd(cfg: CrowdConfig, shards: &[(PathBuf, ShardFile)]) -> Result<Merged, MergeError> {
    let runs = read_back(
        shards,
        Results::crowd,
        "holds other results in a crowd study",
        |path: &Path, r: &CrowdRecord| r.run(path),
        |r| r.item,
    )?;
    Ok(Merged::Crowd { cfg, runs })
}

fn merge_movingai(
    map: &str,
    scen: &str,
    variants: &[Variant],
    shards: &[(PathBuf, ShardFile)],
) -> Result<Merged, MergeError> {
    let read = |path: &Path, r: &ScenarioRecord| scenario_result(path, r, variants);
    let results = read_back(
        shards,
        Results::movingai,
        "holds sweep results in a benchmark study",
        read,
        |r| r.index,
    )?;
    let summary = benchmark::summarise(map, scen, &results, variants);
    Ok(Merged::Movingai { summary, results })
}

fn scenario_result(
    path: &Path,
    r: &ScenarioRecord,
    variants: &[Variant],
) -> Result<ScenarioResult, MergeError> {
    let runs = r
        .runs
        .iter()
        .map(|run| {
            Ok(benchmark::Run {
                variant: variant(path, &run.plan.variant)?,
                outcome: run.plan.outcome,
                iterations: run.plan.iterations,
                path_length: run.plan.path_length,
                distance_to_goal: run.plan.distance_to_goal,
                map_clearance: run.map_clearance,
                seconds: 0.0,
            })
        })
        .collect::<Result<Vec<_>, MergeError>>()?;
    if runs
        .iter()
        .map(|run| run.variant)
        .ne(variants.iter().copied())
    {
        return Err(fail(
            path,
            format!(
                "scenario {}: its runs are not the study's variants",
                r.index
            ),
        ));
    }
    Ok(ScenarioResult {
        index: r.index,
        scenario: Scenario {
            bucket: r.bucket,
            start: r.start,
            goal: r.goal,
            optimal_length: r.optimal_length,
        },
        astar_length: r.astar_length,
        runs,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn differences_name_their_key() {
        let a = serde_json::json!({"study": {"seed": 1, "scenes": 4}, "version": "1"});
        let b = serde_json::json!({"study": {"seed": 2, "scenes": 4}, "version": "1"});
        assert_eq!(
            first_difference(&a, &b, "").as_deref(),
            Some("study.seed is 1 here, 2 there")
        );
        assert_eq!(first_difference(&a, &a, ""), None);
    }
}

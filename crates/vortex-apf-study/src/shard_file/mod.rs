//! A shard's results, as `sweep --shard`, `sweep --moving --shard`, `movingai --shard` and
//! `crowd --shard` write
//! them (one JSON file per shard, [`Shard::file_name`]), and `merge`, which puts the shards of one
//! study back together into exactly what the unsharded run writes.
//!
//! Each file records the study it belongs to (the program's version and every input that changes
//! a result: seed, scenes, map and scenario files by name and content, gains and planner
//! settings, variants) beside the shard's own runs, kept at full precision so that the merged
//! summary's medians are the unsharded run's to the last bit. `merge` refuses, by file name,
//! shards that are missing, that appear twice, or that come from a different study.

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};
use serde_json::Value;

mod crowd;
mod merge;
mod moving;

pub use crowd::CrowdStudy;

pub use merge::{merge, Merged};

use crate::benchmark::ScenarioResult;
use crate::moving::MovingConfig;
use crate::shard::Shard;
use crate::sweep::{self, SweepConfig, Variant};
use vortex_apf_model::planner::Outcome;
use vortex_apf_model::scene::Scene;

/// The first field of every shard file, so a file of some other kind is told apart at once.
pub const FORMAT: &str = "vortex-apf shard 1";

/// A shard file that cannot be read or merged: the file (or folder) and the problem.
#[derive(Debug, thiserror::Error)]
#[error("{}: {message}", path.display())]
pub struct MergeError {
    pub path: PathBuf,
    pub message: String,
}

fn fail(path: &Path, message: impl Into<String>) -> MergeError {
    MergeError {
        path: path.to_path_buf(),
        message: message.into(),
    }
}

/// The inputs that make a sweep's scenes and its runs on them: shared by the still sweep and the
/// moving-obstacle study, which plans the same scenes set moving.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SweepStudy {
    pub scenes: usize,
    pub seed: u64,
    pub obstacles: Vec<usize>,
    pub aligned: bool,
    pub shapes: Vec<String>,
    /// The variants' labels; a shard from before `--modes` planned the default study's.
    #[serde(default = "study_variant_labels")]
    pub variants: Vec<String>,
    /// The robot's `--set robot.*` keys; none (the point robot) is left out of the file, as
    /// before a study took a robot.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub robot: Vec<String>,
}

impl SweepStudy {
    pub fn new(cfg: &SweepConfig) -> SweepStudy {
        SweepStudy {
            scenes: cfg.scenes,
            seed: cfg.seed,
            obstacles: cfg.obstacle_counts.clone(),
            aligned: cfg.aligned,
            shapes: cfg.shapes.iter().map(|s| s.name().to_string()).collect(),
            variants: cfg.variants.iter().map(|v| v.label()).collect(),
            robot: cfg.robot.keys.clone(),
        }
    }
}

/// The inputs that make a study what it is: two shards merge only when these are equal.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "command", rename_all = "lowercase")]
pub enum Study {
    /// Its fields sit beside `command`, as they did before the moving study shared them.
    Sweep(SweepStudy),
    Movingai {
        /// The files as the user named them (the summary prints these names).
        map: String,
        scen: String,
        /// FNV-1a 64 of each file's bytes: the same name on another machine may hold another map.
        map_digest: String,
        scen_digest: String,
        /// Scenarios in the study (after `--limit`).
        scenarios: usize,
        variants: Vec<String>,
        /// The map scene the scenarios are planned on (gains, field, planner), as its TOML reads.
        scene: Value,
    },
    /// `sweep --moving`: the sweep's scenes, flattened so that a difference names `study.seed`
    /// as a sweep's does, the speeds they are set moving at, and the gain of the variants'
    /// velocity-aware twins (`--k-v`; 0, none, is left out of the file, as before there was one).
    Moving {
        #[serde(flatten)]
        sweep: SweepStudy,
        speeds: Vec<f64>,
        #[serde(default, skip_serializing_if = "is_zero")]
        k_v: f64,
    },
    /// `crowd`: its kinds, robot counts, seeds and variants.
    Crowd(CrowdStudy),
}

impl Study {
    pub fn sweep(cfg: &SweepConfig) -> Study {
        Study::Sweep(SweepStudy::new(cfg))
    }

    pub fn moving(cfg: &MovingConfig) -> Study {
        Study::Moving {
            sweep: SweepStudy::new(&cfg.sweep),
            speeds: cfg.speeds.clone(),
            k_v: cfg.k_v,
        }
    }

    /// A `movingai` study of the files named `map` and `scen` holding `map_text` and
    /// `scen_text`, its first `scenarios` scenarios planned on `scene` with `variants`.
    pub fn movingai(
        (map, map_text): (&str, &str),
        (scen, scen_text): (&str, &str),
        scenarios: usize,
        variants: &[Variant],
        scene: &Scene,
    ) -> Study {
        let table: toml::Value =
            toml::from_str(&scene.to_toml_string()).expect("a scene's TOML reads back");
        Study::Movingai {
            map: map.to_string(),
            scen: scen.to_string(),
            map_digest: digest(map_text.as_bytes()),
            scen_digest: digest(scen_text.as_bytes()),
            scenarios,
            variants: variants.iter().map(|v| v.label()).collect(),
            scene: serde_json::to_value(table).expect("TOML values are JSON values"),
        }
    }

    /// Items in the whole study: scenes of a sweep or a moving study, scenarios of a benchmark.
    fn items(&self) -> usize {
        match self {
            Study::Sweep(s) | Study::Moving { sweep: s, .. } => s.scenes * s.obstacles.len(),
            Study::Movingai { scenarios, .. } => *scenarios,
            Study::Crowd(c) => c.kinds.len() * c.counts.len() * c.seeds,
        }
    }
}

fn is_zero(x: &f64) -> bool {
    *x == 0.0
}

/// FNV-1a, 64 bits, in hex: enough to tell two versions of a file apart, with no dependency.
fn digest(bytes: &[u8]) -> String {
    let hash = bytes.iter().fold(0xcbf2_9ce4_8422_2325_u64, |h, &b| {
        (h ^ u64::from(b)).wrapping_mul(0x0000_0100_0000_01b3)
    });
    format!("{hash:016x}")
}

/// An f64 in JSON: a number when finite, else `"inf"`, `"-inf"` or `"nan"` (JSON has no such
/// numbers, and a sweep without obstacles has an infinite clearance).
mod float {
    use serde::{Deserialize, Deserializer, Serializer};

    pub fn serialize<S: Serializer>(x: &f64, s: S) -> Result<S::Ok, S::Error> {
        match *x {
            x if x.is_finite() => s.serialize_f64(x),
            x if x.is_nan() => s.serialize_str("nan"),
            x if x > 0.0 => s.serialize_str("inf"),
            _ => s.serialize_str("-inf"),
        }
    }

    #[derive(Deserialize)]
    #[serde(untagged)]
    enum Text {
        Number(f64),
        Word(String),
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
        Text::deserialize(d)?.value()
    }

    impl Text {
        fn value<E: serde::de::Error>(self) -> Result<f64, E> {
            match self {
                Text::Number(x) => Ok(x),
                Text::Word(w) => match w.as_str() {
                    "inf" => Ok(f64::INFINITY),
                    "-inf" => Ok(f64::NEG_INFINITY),
                    "nan" => Ok(f64::NAN),
                    _ => Err(E::custom(format!("`{w}` is not a number"))),
                },
            }
        }
    }

    /// An `Option<f64>` the same way, `null` for `None`: serde_json alone writes an infinite
    /// `Some` as `null`, which would read back as `None`.
    pub mod option {
        use serde::{Deserialize, Deserializer, Serializer};

        pub fn serialize<S: Serializer>(x: &Option<f64>, s: S) -> Result<S::Ok, S::Error> {
            match x {
                Some(x) => super::serialize(x, s),
                None => s.serialize_none(),
            }
        }

        pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Option<f64>, D::Error> {
            Option::<super::Text>::deserialize(d)?
                .map(super::Text::value)
                .transpose()
        }
    }
}

/// What every run records, in a sweep and in a benchmark alike.
#[derive(Debug, Clone, Serialize, Deserialize)]
struct PlanRecord {
    variant: String,
    outcome: Outcome,
    iterations: usize,
    #[serde(with = "float")]
    path_length: f64,
    #[serde(with = "float")]
    distance_to_goal: f64,
}

impl PlanRecord {
    fn new(variant: Variant, outcome: Outcome, iterations: usize, path: (f64, f64)) -> Self {
        PlanRecord {
            variant: variant.label(),
            outcome,
            iterations,
            path_length: path.0,
            distance_to_goal: path.1,
        }
    }
}

/// A sweep's run of one scene with one variant.
#[derive(Debug, Clone, Serialize, Deserialize)]
struct SweepRecord {
    scene: usize,
    scene_seed: u64,
    obstacles: usize,
    #[serde(flatten)]
    plan: PlanRecord,
    astar_length: Option<f64>,
    #[serde(with = "float")]
    min_clearance: f64,
    #[serde(with = "float")]
    turning: f64,
}

/// A benchmark scenario with each variant's run.
#[derive(Debug, Clone, Serialize, Deserialize)]
struct ScenarioRecord {
    index: usize,
    bucket: u32,
    start: (u32, u32),
    goal: (u32, u32),
    optimal_length: f64,
    astar_length: Option<f64>,
    runs: Vec<BenchmarkRecord>,
}

#[derive(Debug, Clone, Serialize, Deserialize)]
struct BenchmarkRecord {
    #[serde(flatten)]
    plan: PlanRecord,
    map_clearance: Option<f64>,
}

#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
enum Results {
    Sweep(Vec<SweepRecord>),
    Movingai(Vec<ScenarioRecord>),
    Moving(Vec<moving::MovingRecord>),
    Crowd(Vec<crowd::CrowdRecord>),
}

impl Results {
    fn sweep(&self) -> Option<&Vec<SweepRecord>> {
        match self {
            Results::Sweep(runs) => Some(runs),
            _ => None,
        }
    }

    fn movingai(&self) -> Option<&Vec<ScenarioRecord>> {
        match self {
            Results::Movingai(scenarios) => Some(scenarios),
            _ => None,
        }
    }

    fn moving(&self) -> Option<&Vec<moving::MovingRecord>> {
        match self {
            Results::Moving(runs) => Some(runs),
            _ => None,
        }
    }

    fn crowd(&self) -> Option<&Vec<crowd::CrowdRecord>> {
        match self {
            Results::Crowd(runs) => Some(runs),
            _ => None,
        }
    }
}

/// One shard's file: the study, which shard, and its runs.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct ShardFile {
    format: String,
    version: String,
    study: Study,
    shard: usize,
    shards: usize,
    results: Results,
}

impl ShardFile {
    /// Shard `shard` of the sweep `cfg`, with its runs from [`sweep::run_sweep`].
    pub fn sweep(cfg: &SweepConfig, shard: Shard, runs: &[sweep::Run]) -> ShardFile {
        let records = runs
            .iter()
            .map(|r| SweepRecord {
                scene: r.scene,
                scene_seed: r.scene_seed,
                obstacles: r.obstacles,
                plan: PlanRecord::new(
                    r.variant,
                    r.outcome,
                    r.iterations,
                    (r.path_length, r.distance_to_goal),
                ),
                astar_length: r.astar_length,
                min_clearance: r.min_clearance,
                turning: r.turning,
            })
            .collect();
        ShardFile::new(Study::sweep(cfg), shard, Results::Sweep(records))
    }

    /// Shard `shard` of the benchmark `study`, with its results from
    /// [`benchmark::run_benchmark`](crate::benchmark::run_benchmark).
    pub fn movingai(study: Study, shard: Shard, results: &[ScenarioResult]) -> ShardFile {
        let records = results
            .iter()
            .map(|r| ScenarioRecord {
                index: r.index,
                bucket: r.scenario.bucket,
                start: r.scenario.start,
                goal: r.scenario.goal,
                optimal_length: r.scenario.optimal_length,
                astar_length: r.astar_length,
                runs: r
                    .runs
                    .iter()
                    .map(|run| BenchmarkRecord {
                        plan: PlanRecord::new(
                            run.variant,
                            run.outcome,
                            run.iterations,
                            (run.path_length, run.distance_to_goal),
                        ),
                        map_clearance: run.map_clearance,
                    })
                    .collect(),
            })
            .collect();
        ShardFile::new(study, shard, Results::Movingai(records))
    }

    fn new(study: Study, shard: Shard, results: Results) -> ShardFile {
        ShardFile {
            format: FORMAT.into(),
            version: env!("CARGO_PKG_VERSION").into(),
            study,
            shard: shard.index,
            shards: shard.count,
            results,
        }
    }

    /// The file's text: one line of JSON (a study of thousands of scenarios stays small).
    pub fn to_json(&self) -> String {
        serde_json::to_string(self).expect("a shard file always serialises")
    }

    /// The file `path` holds, checked to be a shard file of this format whose shard exists.
    pub fn parse(path: &Path, text: &str) -> Result<ShardFile, MergeError> {
        let format = serde_json::from_str::<Value>(text)
            .map_err(|e| fail(path, format!("not JSON: {e}")))?
            .get("format")
            .and_then(Value::as_str)
            .map(str::to_string);
        if format.as_deref() != Some(FORMAT) {
            return Err(fail(
                path,
                format!("not a shard file (its `format` is not \"{FORMAT}\")"),
            ));
        }
        let file: ShardFile = serde_json::from_str(text)
            .map_err(|e| fail(path, format!("a damaged shard file: {e}")))?;
        Shard::new(file.shard, file.shards).map_err(|e| fail(path, e.to_string()))?;
        Ok(file)
    }

    fn shard(&self) -> Shard {
        Shard {
            index: self.shard,
            count: self.shards,
        }
    }

    /// What two shards must share to be merged. A moving study's `k_v` is there even when the
    /// file leaves it out (0), so that a difference reads `study.k_v is 0.0 here, 300.0 there`.
    fn identity(&self) -> Value {
        let mut study = serde_json::to_value(&self.study).expect("a study always serialises");
        if let Study::Moving { k_v, .. } = self.study {
            study["k_v"] = k_v.into();
        }
        serde_json::json!({
            "version": self.version,
            "shards": self.shards,
            "study": study,
        })
    }

    /// The study's item (scene or scenario) index of each of this shard's records, in order.
    fn item_indices(&self) -> Vec<usize> {
        // A scene's runs lie together, one per variant (and speed): each scene once.
        fn scenes(runs: impl Iterator<Item = usize>) -> Vec<usize> {
            let mut scenes: Vec<usize> = runs.collect();
            scenes.dedup();
            scenes
        }
        match &self.results {
            Results::Sweep(runs) => scenes(runs.iter().map(|r| r.scene)),
            Results::Moving(runs) => scenes(runs.iter().map(|r| r.scene)),
            Results::Crowd(runs) => scenes(runs.iter().map(|r| r.scene)),
            Results::Movingai(scenarios) => scenarios.iter().map(|s| s.index).collect(),
        }
    }
}

/// The shard files of `dir` (`shard-*.json`), by name, read and parsed.
pub fn read_shards(dir: &Path) -> Result<Vec<(PathBuf, ShardFile)>, MergeError> {
    let entries = std::fs::read_dir(dir).map_err(|e| fail(dir, format!("cannot read: {e}")))?;
    let mut paths: Vec<PathBuf> = entries
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| {
            let name = p.file_name().map(|n| n.to_string_lossy().into_owned());
            name.is_some_and(|n| n.starts_with("shard-") && n.ends_with(".json")) && p.is_file()
        })
        .collect();
    paths.sort();
    if paths.is_empty() {
        return Err(fail(
            dir,
            "no shard files (shard-K-of-N.json) in this folder",
        ));
    }
    paths
        .into_iter()
        .map(|path| {
            let text = std::fs::read_to_string(&path)
                .map_err(|e| fail(&path, format!("cannot read: {e}")))?;
            let file = ShardFile::parse(&path, &text)?;
            Ok((path, file))
        })
        .collect()
}

/// The labels of the default study's variants: what a sweep shard from before `--modes` ran.
fn study_variant_labels() -> Vec<String> {
    Variant::STUDY.iter().map(|v| v.label()).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_studys_inputs_sit_beside_its_command_as_before_the_moving_study() {
        // A sweep shard as written before `--modes` and before the moving study.
        let old = r#"{"command":"sweep","scenes":4,"seed":1,"obstacles":[5],"aligned":false,"shapes":["discs"]}"#;
        let study: Study = serde_json::from_str(old).unwrap();
        let Study::Sweep(sweep) = &study else {
            panic!("{study:?}")
        };
        assert_eq!(sweep.variants, study_variant_labels());
        let moving = Study::Moving {
            sweep: sweep.clone(),
            speeds: vec![0.0, 1.5],
            k_v: 0.0,
        };
        let value = serde_json::to_value(&moving).unwrap();
        assert_eq!(value["command"], "moving");
        assert!(value.get("k_v").is_none(), "no gain, no key: {value}");
        assert_eq!(value["seed"], 1);
        assert_eq!(value["speeds"][1], 1.5);
        assert_eq!(serde_json::from_value::<Study>(value).unwrap(), moving);
        assert_eq!(moving.items(), 4);
    }

    #[test]
    fn an_infinite_clearance_survives_the_file() {
        let record = SweepRecord {
            scene: 0,
            scene_seed: 1,
            obstacles: 0,
            plan: PlanRecord::new(Variant::STUDY[0], Outcome::Reached, 3, (0.1 + 0.2, 1e-300)),
            astar_length: Some(std::f64::consts::PI),
            min_clearance: f64::INFINITY,
            turning: -0.0,
        };
        let text = serde_json::to_string(&record).unwrap();
        let back: SweepRecord = serde_json::from_str(&text).unwrap();
        assert_eq!(back.min_clearance, f64::INFINITY);
        assert_eq!(back.plan.path_length.to_bits(), (0.1f64 + 0.2).to_bits());
        assert_eq!(back.plan.distance_to_goal, 1e-300);
        assert_eq!(back.astar_length, Some(std::f64::consts::PI));
    }
}

//! The crowd study (`vortex-apf crowd`): several robots in one scene, planned by the potential
//! field's crowd planner in each asked variant and, side by side, by ORCA (optimal reciprocal
//! collision avoidance, through the `dodgy_2d` crate).
//!
//! - [`scenarios`]: the scenes, antipodal circles and seeded swaps in a box, with or without
//!   static discs;
//! - [`apf`]: a scene planned by [`plan_crowd`](vortex_apf_model::planner::plan_crowd);
//! - [`orca`] (native builds): the same scene run by ORCA under the planner's outcome rules;
//! - [`summary`]: per kind, robot count and variant, and the study's files.
//!
//! The study's items are its scenes, kind major, then robot count, then seed; item i belongs to
//! shard i mod N. Each scene is drawn from a generator seeded by its index, and every variant
//! is planned on it in the order asked, so the result depends neither on the thread count nor
//! on how the study is split.

pub mod apf;
#[cfg(feature = "native")]
pub mod orca;
pub mod scenarios;
pub mod summary;

use vortex_apf_model::planner::RobotOutcome;
use vortex_apf_model::rng::Rng;
use vortex_apf_model::scene::{Direction, Escape, FieldMode, Scene, Variant};

use crate::shard::Shard;

/// The velocity-aware variant's gain (`gains.k_v`). At a closing speed of one robot's speed
/// (20) its push equals the static repulsion (k_r 1e6) at a gap of 14, and outweighs it
/// further out (the term is k_v·s·ρ²/k_r of the repulsion).
pub const VELOCITY_K_V: f64 = 250.0;

/// What a scene of the study looks like.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum Kind {
    /// Robots evenly on a circle, each bound for the point opposite.
    Circle,
    /// Robots at seeded random points in a box, in pairs that exchange places.
    Swap,
    /// [`Kind::Swap`] with a few static discs, clear of every start and goal.
    SwapObstacles,
}

impl Kind {
    pub const ALL: [Kind; 3] = [Kind::Circle, Kind::Swap, Kind::SwapObstacles];

    pub fn name(self) -> &'static str {
        match self {
            Kind::Circle => "circle",
            Kind::Swap => "swap",
            Kind::SwapObstacles => "swap-obstacles",
        }
    }

    pub fn parse(text: &str) -> Result<Kind, String> {
        Kind::ALL
            .into_iter()
            .find(|k| k.name() == text)
            .ok_or_else(|| {
                format!("unknown kind `{text}` (expected circle, swap or swap-obstacles)")
            })
    }
}

/// One way of moving the crowd.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CrowdVariant {
    /// The potential field's crowd planner in a variant of the model's grammar (no escape).
    Field(Variant),
    /// `vortex-auto` with the velocity-aware repulsion, `gains.k_v` = [`VELOCITY_K_V`].
    VelocityAware,
    /// ORCA (`dodgy_2d`), a baseline from outside the potential field.
    Orca,
}

impl CrowdVariant {
    /// The study's variants when none are asked for.
    pub const DEFAULT: [CrowdVariant; 6] = [
        CrowdVariant::Field(Variant::plain(FieldMode::Conventional, Direction::Auto)),
        CrowdVariant::Field(Variant::plain(FieldMode::Vortex, Direction::Cw)),
        CrowdVariant::Field(Variant::plain(FieldMode::Vortex, Direction::Auto)),
        CrowdVariant::Field(Variant::plain(FieldMode::Hybrid, Direction::Auto)),
        CrowdVariant::VelocityAware,
        CrowdVariant::Orca,
    ];

    /// `orca`, `velocity-aware`, or a variant `MODE[-DIRECTION]` of the model's grammar whose
    /// mode the crowd planner takes (not a whole-field potential) and without an escape.
    pub fn parse(text: &str) -> Result<CrowdVariant, String> {
        match text {
            "orca" if cfg!(feature = "native") => return Ok(CrowdVariant::Orca),
            "orca" => return Err("variant `orca` needs the native build (dodgy_2d)".into()),
            "velocity-aware" => return Ok(CrowdVariant::VelocityAware),
            _ => {}
        }
        let variant = Variant::parse(text)?;
        if matches!(variant.mode, FieldMode::Harmonic | FieldMode::Navigation) {
            return Err(format!(
                "variant `{text}`: a whole-field potential cannot take the other robots as \
                 moving bodies (use conventional, vortex, hybrid, ge-cui, velocity-aware or orca)"
            ));
        }
        if variant.escape != Escape::None {
            return Err(format!(
                "variant `{text}`: the crowd study plans without an escape"
            ));
        }
        Ok(CrowdVariant::Field(variant))
    }

    /// The name [`CrowdVariant::parse`] reads back.
    pub fn label(self) -> String {
        match self {
            CrowdVariant::Field(v) => v.label(),
            CrowdVariant::VelocityAware => "velocity-aware".into(),
            CrowdVariant::Orca => "orca".into(),
        }
    }
}

/// A comma-separated list of crowd variants, each once, in the order given.
pub fn parse_variants(list: &str) -> Result<Vec<CrowdVariant>, String> {
    let mut variants = Vec::new();
    for text in list.split(',').map(str::trim).filter(|s| !s.is_empty()) {
        let v = CrowdVariant::parse(text)?;
        if !variants.contains(&v) {
            variants.push(v);
        }
    }
    if variants.is_empty() {
        return Err("--variants needs at least one variant".into());
    }
    Ok(variants)
}

/// The study: which scenes and which variants.
#[derive(Debug, Clone, PartialEq)]
pub struct CrowdConfig {
    pub kinds: Vec<Kind>,
    /// Robot counts, each at least 2 (and even for the swaps, which pair robots).
    pub counts: Vec<usize>,
    /// Scenes per kind and count (a circle's seeds turn it).
    pub seeds: usize,
    pub seed: u64,
    pub variants: Vec<CrowdVariant>,
}

impl CrowdConfig {
    /// Why the study cannot run as asked, if it cannot.
    pub fn check(&self) -> Result<(), String> {
        if self.kinds.is_empty() || self.counts.is_empty() || self.variants.is_empty() {
            return Err("--kinds, --counts and --variants need at least one value each".into());
        }
        if self.seeds == 0 {
            return Err("--seeds must be at least 1".into());
        }
        if let Some(n) = self.counts.iter().find(|&&n| n < 2) {
            return Err(format!("--counts {n}: a crowd has at least 2 robots"));
        }
        let swaps = self.kinds.iter().any(|&k| k != Kind::Circle);
        if let Some(n) = self.counts.iter().find(|&&n| swaps && n % 2 == 1) {
            return Err(format!(
                "--counts {n}: a swap pairs its robots, so its counts are even"
            ));
        }
        Ok(())
    }

    /// The study's scenes in order: (kind, robot count).
    pub fn items(&self) -> Vec<(Kind, usize)> {
        let mut items = Vec::new();
        for &kind in &self.kinds {
            for &count in &self.counts {
                items.extend(std::iter::repeat_n((kind, count), self.seeds));
            }
        }
        items
    }

    /// How many scenes the study plans: its items, as [`Shard`] splits them.
    pub fn scene_count(&self) -> usize {
        self.kinds.len() * self.counts.len() * self.seeds
    }
}

/// How one robot's run ended, whoever moved it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RobotEnd {
    pub outcome: RobotOutcome,
    /// Seconds from the start to its arrival; `None` unless it arrived.
    pub arrival: Option<f64>,
    pub path_length: f64,
    pub distance_to_goal: f64,
}

/// One scene moved by one variant.
#[derive(Debug, Clone, PartialEq)]
pub struct CrowdRun {
    /// The scene's index in the study.
    pub item: usize,
    pub kind: Kind,
    pub robots: usize,
    pub scene_seed: u64,
    pub variant: CrowdVariant,
    /// Robots per outcome, in the order of [`RobotOutcome::ALL`].
    pub outcomes: [usize; 5],
    /// Iterations until the last robot stopped.
    pub iterations: usize,
    /// The last arrival over the straight-line time (the longest |goal − start| / speed);
    /// `None` unless every robot arrived.
    pub makespan_ratio: Option<f64>,
    /// Path length over the straight line, the mean over the robots that arrived.
    pub length_ratio: Option<f64>,
    /// The least surface distance between two robots at any instant.
    pub least_separation: Option<f64>,
}

impl CrowdRun {
    pub fn count(&self, outcome: RobotOutcome) -> usize {
        let k = RobotOutcome::ALL.iter().position(|&o| o == outcome);
        self.outcomes[k.expect("ALL lists every outcome")]
    }

    /// The share of its robots that arrived.
    pub fn success(&self) -> f64 {
        self.count(RobotOutcome::Reached) as f64 / self.robots as f64
    }
}

/// A run's figures before they are labelled with their scene and variant.
#[derive(Debug, Clone, PartialEq)]
pub struct Measured {
    pub outcomes: [usize; 5],
    pub iterations: usize,
    pub makespan_ratio: Option<f64>,
    pub length_ratio: Option<f64>,
    pub least_separation: Option<f64>,
}

impl Measured {
    /// The run's figures from how each robot ended.
    pub fn of(
        scene: &Scene,
        ends: &[RobotEnd],
        iterations: usize,
        least_separation: Option<f64>,
    ) -> Measured {
        let robots = &scene.crowd.as_ref().expect("a crowd scene").robots;
        let straight = |i: usize| robots[i].start.distance(robots[i].goal);
        let straight_time = (0..robots.len())
            .map(|i| straight(i) / robots[i].speed)
            .fold(0.0, f64::max);
        let makespan = ends
            .iter()
            .try_fold(0.0_f64, |m, e| Some(m.max(e.arrival?)));
        let ratios: Vec<f64> = (0..ends.len())
            .filter(|&i| ends[i].outcome == RobotOutcome::Reached)
            .map(|i| (ends[i].path_length + ends[i].distance_to_goal) / straight(i))
            .collect();
        let mut outcomes = [0; 5];
        for e in ends {
            let k = RobotOutcome::ALL.iter().position(|&o| o == e.outcome);
            outcomes[k.expect("ALL lists every outcome")] += 1;
        }
        Measured {
            outcomes,
            iterations,
            makespan_ratio: makespan.map(|m| m / straight_time),
            length_ratio: (!ratios.is_empty())
                .then(|| ratios.iter().sum::<f64>() / ratios.len() as f64),
            least_separation,
        }
    }
}

/// `scene` moved by `variant`, its ORCA perturbations drawn from `seed`.
pub fn run_variant(scene: &Scene, variant: CrowdVariant, seed: u64) -> Measured {
    match variant {
        CrowdVariant::Field(v) => apf::run(scene, v, 0.0),
        CrowdVariant::VelocityAware => apf::run(
            scene,
            Variant::plain(FieldMode::Vortex, Direction::Auto),
            VELOCITY_K_V,
        ),
        #[cfg(feature = "native")]
        CrowdVariant::Orca => orca::run(scene, seed),
        #[cfg(not(feature = "native"))]
        CrowdVariant::Orca => {
            let _ = seed;
            unreachable!("`orca` parses only in the native build")
        }
    }
}

/// Plans every scene of `shard` ([`Shard::WHOLE`] for the whole study) with every variant, in
/// order; `progress` is called once per finished scene.
pub fn run_crowd(cfg: &CrowdConfig, shard: Shard, progress: impl Fn() + Sync) -> Vec<CrowdRun> {
    let items = cfg.items();
    let mine: Vec<usize> = shard.items(items.len()).collect();
    vortex_apf_model::par::map_slice(&mine, |&item| {
        let (kind, robots) = items[item];
        let scene_seed = Rng::for_item(cfg.seed, item as u64).next_u64();
        let scene = scenarios::scene(kind, robots, scene_seed);
        let runs = cfg
            .variants
            .iter()
            .map(|&variant| {
                let m = run_variant(&scene, variant, scene_seed);
                CrowdRun {
                    item,
                    kind,
                    robots,
                    scene_seed,
                    variant,
                    outcomes: m.outcomes,
                    iterations: m.iterations,
                    makespan_ratio: m.makespan_ratio,
                    length_ratio: m.length_ratio,
                    least_separation: m.least_separation,
                }
            })
            .collect::<Vec<_>>();
        progress();
        runs
    })
    .into_iter()
    .flatten()
    .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_variant_reads_back_from_its_label() {
        for v in CrowdVariant::DEFAULT {
            assert_eq!(CrowdVariant::parse(&v.label()), Ok(v));
        }
        assert!(CrowdVariant::parse("harmonic").is_err());
        assert!(CrowdVariant::parse("vortex-auto+guided").is_err());
        assert!(parse_variants("orca,orca").unwrap().len() == 1);
    }
}

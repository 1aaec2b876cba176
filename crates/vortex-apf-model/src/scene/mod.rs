//! Scenes: the world, the robot's start and goal, the obstacles and every gain.
//!
//! A scene is read from TOML in two steps: serde fills the `raw` structs (which reject unknown
//! keys and wrong types), then [`Scene::validate`] checks what serde cannot (finite numbers,
//! positive gains, convex polygons, start and goal in free space) and builds the typed model.

use std::fmt;
use std::path::Path;

use glam::DVec2;
use serde::{Deserialize, Serialize};

mod check;
mod maps;

use crate::geometry;
pub use crate::geometry::{Bounds, Shape};
use crate::map::UnknownAs;
pub use maps::{is_map_file, load_grid, Folder, MapFiles, NoFiles, SceneMap};

/// The built-in scenes, embedded in the binary. The first one is the default.
pub const BUILTIN_SCENES: &[(&str, &str)] = &[
    (
        "sarog",
        include_str!("../../../../assets/scenes/sarog.toml"),
    ),
    (
        "near-goal",
        include_str!("../../../../assets/scenes/near-goal.toml"),
    ),
    (
        "narrow-gap",
        include_str!("../../../../assets/scenes/narrow-gap.toml"),
    ),
    (
        "u-trap",
        include_str!("../../../../assets/scenes/u-trap.toml"),
    ),
    (
        "tb3-world",
        include_str!("../../../../assets/scenes/tb3-world.toml"),
    ),
];

pub const DEFAULT_SCENE: &str = "sarog";

/// Smallest distance the repulsive law ever sees. Every evaluator clamps ρ to this, so the field is
/// finite at a point obstacle's centre and inside bodies. A point obstacle's body is the disc of
/// this radius.
pub const DEFAULT_RHO_MIN: f64 = 0.01;

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum AttractiveLaw {
    /// U_a = ½ k_a d² (the paper's eq. 1).
    Quadratic,
    /// U_a = k_a d: constant pull, whatever the distance.
    Conic,
    /// Quadratic within `d_star` of the goal, conic (with matching slope) beyond.
    Hybrid,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum FieldMode {
    /// F_t = F_a + Σ F_r.
    Conventional,
    /// F_t = F_a + Σ F_v (eq. 10): repulsion replaced by its 90° rotation.
    Vortex,
    /// F_t = F_a + Σ (F_r + F_v).
    Hybrid,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Direction {
    /// F_r turned by −90°: clockwise about the obstacle (y-up).
    Cw,
    /// F_r turned by +90° (eq. 10's "+" sign): counter-clockwise about the obstacle.
    Ccw,
    /// Per obstacle, toward the side of the obstacle–goal line the robot is on.
    Auto,
}

impl FieldMode {
    pub const ALL: [FieldMode; 3] = [
        FieldMode::Conventional,
        FieldMode::Vortex,
        FieldMode::Hybrid,
    ];

    pub fn parse(name: &str) -> Option<FieldMode> {
        FieldMode::ALL.into_iter().find(|m| m.name() == name)
    }

    pub fn name(self) -> &'static str {
        match self {
            FieldMode::Conventional => "conventional",
            FieldMode::Vortex => "vortex",
            FieldMode::Hybrid => "hybrid",
        }
    }

    /// Whether the mode uses the rotated (vortex) part of the repulsion.
    pub fn has_vortex(self) -> bool {
        self != FieldMode::Conventional
    }

    /// Whether the mode uses the plain repulsive part.
    pub fn has_repulsion(self) -> bool {
        self != FieldMode::Vortex
    }
}

/// A comma-separated list of modes, as `--modes` takes it; the error is a sentence.
pub fn parse_mode_list(list: &str) -> Result<Vec<FieldMode>, String> {
    let modes = list
        .split(',')
        .map(str::trim)
        .filter(|s| !s.is_empty())
        .map(|name| {
            FieldMode::parse(name).ok_or_else(|| {
                format!("unknown mode `{name}` (expected conventional, vortex or hybrid)")
            })
        })
        .collect::<Result<Vec<_>, _>>()?;
    if modes.is_empty() {
        return Err("--modes needs at least one mode".into());
    }
    Ok(modes)
}

impl Direction {
    pub fn name(self) -> &'static str {
        match self {
            Direction::Cw => "cw",
            Direction::Ccw => "ccw",
            Direction::Auto => "auto",
        }
    }
}

impl AttractiveLaw {
    pub fn name(self) -> &'static str {
        match self {
            AttractiveLaw::Quadratic => "quadratic",
            AttractiveLaw::Conic => "conic",
            AttractiveLaw::Hybrid => "hybrid",
        }
    }
}

impl fmt::Display for FieldMode {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl fmt::Display for Direction {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

#[derive(Debug, Clone, PartialEq)]
pub struct Obstacle {
    pub shape: Shape,
    /// Influence distance ρ0 of this obstacle (the scene's unless overridden).
    pub rho0: f64,
    /// Whether ρ0 was set on the obstacle itself (kept so a scene writes back as it was read).
    pub rho0_overridden: bool,
}

impl Obstacle {
    /// A point that is representative of the obstacle: its centre or its vertices' mean.
    pub fn centroid(&self) -> DVec2 {
        match &self.shape {
            Shape::Point { center } | Shape::Circle { center, .. } => *center,
            Shape::Polygon { vertices } => {
                vertices.iter().copied().sum::<DVec2>() / vertices.len() as f64
            }
        }
    }

    /// Radius of the smallest disc about [`Obstacle::centroid`] that holds the body.
    pub fn extent(&self) -> f64 {
        match &self.shape {
            Shape::Point { .. } => 0.0,
            Shape::Circle { radius, .. } => *radius,
            Shape::Polygon { vertices } => {
                let c = self.centroid();
                vertices.iter().map(|v| v.distance(c)).fold(0.0, f64::max)
            }
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Gains {
    pub k_a: f64,
    pub k_r: f64,
    pub rho0: f64,
    pub attractive: AttractiveLaw,
    /// Where the hybrid attractive law switches from quadratic to conic.
    pub d_star: f64,
    pub rho_min: f64,
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FieldConfig {
    pub mode: FieldMode,
    pub direction: Direction,
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlannerConfig {
    pub step: f64,
    pub max_iterations: usize,
    pub goal_tolerance: f64,
    /// Steps over which the planner looks for net progress before it calls the robot stalled.
    pub stall_window: usize,
}

/// A validated scene: every number finite, every constraint of the model met.
#[derive(Debug, Clone, PartialEq)]
pub struct Scene {
    pub name: String,
    pub bounds: Bounds,
    pub start: DVec2,
    pub goal: DVec2,
    pub gains: Gains,
    pub field: FieldConfig,
    pub planner: PlannerConfig,
    pub obstacles: Vec<Obstacle>,
    /// How figures of this scene look unless the command line says otherwise.
    pub render: RenderSettings,
    /// An occupancy grid whose blocked components are obstacles too, after `obstacles`.
    pub map: Option<SceneMap>,
}

/// The scene file's `[render]` section: text in the command line's own syntax. The model keeps it
/// as written; the app layer (`render_settings.rs`) checks it when the scene is loaded, so `render`, `figures`
/// and `view` start from the same look.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RenderSettings {
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub layers: Option<String>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub colormap: Option<String>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub scale: Option<String>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub limits: Option<String>,
}

/// What went wrong while reading a scene. `Display` gives the one-line message users see.
#[derive(Debug, thiserror::Error)]
pub enum SceneError {
    #[error("{source_name}: cannot read the scene file: {message}")]
    Io {
        source_name: String,
        message: String,
    },
    #[error("{source_name}:{line}:{column}: {message}")]
    Syntax {
        source_name: String,
        line: usize,
        column: usize,
        message: String,
    },
    #[error("{source_name}: key `{key}`: {message}")]
    Invalid {
        source_name: String,
        key: String,
        message: String,
    },
    #[error("unknown scene `{name}`: not a file, and not a built-in scene (built-in: {known})")]
    UnknownBuiltin { name: String, known: String },
    #[error("--set {assignment}: {message}")]
    Override { assignment: String, message: String },
    /// A map given as `--scene` by itself that cannot be read.
    #[error(transparent)]
    Map(#[from] crate::map::MapError),
}

mod raw {
    //! The file format exactly as written: what serde reads and writes.
    use super::*;

    #[derive(Debug, Clone, Serialize, Deserialize)]
    #[serde(deny_unknown_fields)]
    pub struct Scene {
        #[serde(default = "default_name")]
        pub name: String,
        #[serde(default, skip_serializing_if = "Option::is_none")]
        pub bounds: Option<[f64; 4]>,
        #[serde(default, skip_serializing_if = "Option::is_none")]
        pub start: Option<[f64; 2]>,
        #[serde(default, skip_serializing_if = "Option::is_none")]
        pub goal: Option<[f64; 2]>,
        pub gains: Gains,
        #[serde(default)]
        pub field: Field,
        #[serde(default)]
        pub planner: Planner,
        #[serde(default)]
        pub obstacles: Vec<Obstacle>,
        #[serde(default, skip_serializing_if = "is_default")]
        pub render: RenderSettings,
        #[serde(default, skip_serializing_if = "Option::is_none")]
        pub map: Option<Map>,
    }

    #[derive(Debug, Clone, Serialize, Deserialize)]
    #[serde(deny_unknown_fields)]
    pub struct Map {
        pub file: String,
        #[serde(default, skip_serializing_if = "Option::is_none")]
        pub unknown: Option<String>,
    }

    fn is_default(r: &RenderSettings) -> bool {
        *r == RenderSettings::default()
    }

    #[derive(Debug, Clone, Serialize, Deserialize)]
    #[serde(deny_unknown_fields)]
    pub struct Gains {
        pub k_a: f64,
        pub k_r: f64,
        pub rho0: f64,
        #[serde(default = "default_attractive")]
        pub attractive: AttractiveLaw,
        #[serde(default, skip_serializing_if = "Option::is_none")]
        pub d_star: Option<f64>,
        #[serde(default, skip_serializing_if = "Option::is_none")]
        pub rho_min: Option<f64>,
    }

    #[derive(Debug, Clone, Serialize, Deserialize)]
    #[serde(deny_unknown_fields)]
    pub struct Field {
        #[serde(default = "default_mode")]
        pub mode: FieldMode,
        #[serde(default = "default_direction")]
        pub direction: Direction,
    }

    #[derive(Debug, Clone, Serialize, Deserialize)]
    #[serde(deny_unknown_fields)]
    pub struct Planner {
        #[serde(default = "default_step")]
        pub step: f64,
        #[serde(default = "default_max_iterations")]
        pub max_iterations: i64,
        #[serde(default = "default_goal_tolerance")]
        pub goal_tolerance: f64,
        #[serde(default = "default_stall_window")]
        pub stall_window: i64,
    }

    #[derive(Debug, Clone, Default, Serialize, Deserialize)]
    #[serde(deny_unknown_fields)]
    pub struct Obstacle {
        #[serde(default, skip_serializing_if = "Option::is_none")]
        pub center: Option<[f64; 2]>,
        #[serde(default, skip_serializing_if = "Option::is_none")]
        pub radius: Option<f64>,
        #[serde(default, skip_serializing_if = "Option::is_none")]
        pub vertices: Option<Vec<[f64; 2]>>,
        #[serde(default, skip_serializing_if = "Option::is_none")]
        pub rho0: Option<f64>,
    }

    impl Default for Field {
        fn default() -> Self {
            Field {
                mode: default_mode(),
                direction: default_direction(),
            }
        }
    }

    impl Default for Planner {
        fn default() -> Self {
            Planner {
                step: default_step(),
                max_iterations: default_max_iterations(),
                goal_tolerance: default_goal_tolerance(),
                stall_window: default_stall_window(),
            }
        }
    }

    fn default_name() -> String {
        "unnamed".to_string()
    }
    fn default_attractive() -> AttractiveLaw {
        AttractiveLaw::Quadratic
    }
    fn default_mode() -> FieldMode {
        FieldMode::Vortex
    }
    fn default_direction() -> Direction {
        Direction::Auto
    }
    fn default_step() -> f64 {
        1.0
    }
    fn default_max_iterations() -> i64 {
        1000
    }
    fn default_goal_tolerance() -> f64 {
        1.0
    }
    pub fn default_stall_window() -> i64 {
        12
    }
}

/// Default switch distance of the hybrid attractive law, as a multiple of ρ0.
const D_STAR_PER_RHO0: f64 = 2.0;

impl Scene {
    /// The built-in default scene (the paper's SAROG configuration).
    pub fn default_scene() -> Scene {
        Scene::builtin(DEFAULT_SCENE).expect("the built-in default scene is valid")
    }

    /// A built-in scene by name.
    pub fn builtin(name: &str) -> Result<Scene, SceneError> {
        let text = builtin_text(name)?;
        Scene::from_toml_with(text, &builtin_source_name(name), &[], &NoFiles)
    }

    /// Reads `--scene` as the user gave it: a path when such a file exists (or the argument looks
    /// like one), otherwise the name of a built-in scene.
    pub fn load(arg: Option<&str>, overrides: &[String]) -> Result<Scene, SceneError> {
        let arg = arg.unwrap_or(DEFAULT_SCENE);
        if names_builtin(arg) {
            let text = builtin_text(arg)?;
            return Scene::from_toml_with(text, &builtin_source_name(arg), overrides, &NoFiles);
        }
        let path = Path::new(arg);
        let folder = Folder(path.parent().map(Path::to_path_buf).unwrap_or_default());
        let file_name = path.file_name().map_or(arg.into(), |n| n.to_string_lossy());
        if is_map_file(arg) {
            // Errors about the map itself name it as the user did.
            let grid = load_grid(&file_name, &folder).map_err(|mut e| {
                if e.file == file_name {
                    e.file = arg.to_string();
                }
                SceneError::Map(e)
            })?;
            let text = maps::map_scene_text(&file_name, &grid);
            return Scene::from_toml_with(&text, arg, overrides, &folder);
        }
        let text = std::fs::read_to_string(arg).map_err(|e| SceneError::Io {
            source_name: arg.to_string(),
            message: e.to_string(),
        })?;
        Scene::from_toml_with(&text, arg, overrides, &folder)
    }

    /// Parses and validates a scene. `source_name` is what error messages call the input;
    /// `overrides` are `section.key=value` assignments applied before validation. A `[map]`
    /// may name only built-in maps: there is no folder to read others from.
    pub fn from_toml_str(
        text: &str,
        source_name: &str,
        overrides: &[String],
    ) -> Result<Scene, SceneError> {
        Scene::from_toml_with(text, source_name, overrides, &NoFiles)
    }

    /// [`Scene::from_toml_str`] with the scene's map files read through `files`.
    pub fn from_toml_with(
        text: &str,
        source_name: &str,
        overrides: &[String],
        files: &dyn MapFiles,
    ) -> Result<Scene, SceneError> {
        // Without overrides the text goes straight into the scene's types: a generic table of
        // a dense scene costs several KiB an obstacle (600 MiB for 200,000 points).
        let raw: raw::Scene = if overrides.is_empty() {
            toml::from_str(text).map_err(|e| syntax_error(&e, text, source_name))?
        } else {
            let mut table: toml::Table =
                toml::from_str(text).map_err(|e| syntax_error(&e, text, source_name))?;
            for assignment in overrides {
                apply_override(&mut table, assignment)?;
            }
            // The text the user wrote no longer matches the table, so errors are reported from
            // re-serialised text, which still names the key.
            let merged = toml::to_string(&table).map_err(|e| SceneError::Override {
                assignment: overrides.join(" "),
                message: e.to_string(),
            })?;
            let name = format!("{source_name} (after --set)");
            toml::from_str(&merged).map_err(|e| syntax_error(&e, &merged, &name))?
        };
        Scene::validate(raw, source_name, files)
    }

    /// Writes the scene in the file format; reading the text back gives an equal scene.
    pub fn to_toml_string(&self) -> String {
        let raw = self.to_raw();
        toml::to_string(&raw).expect("a validated scene always serialises")
    }

    fn to_raw(&self) -> raw::Scene {
        let obstacles = self
            .obstacles
            .iter()
            .map(|o| {
                let mut r = raw::Obstacle {
                    rho0: o.rho0_overridden.then_some(o.rho0),
                    ..Default::default()
                };
                match &o.shape {
                    Shape::Point { center } => r.center = Some(center.to_array()),
                    Shape::Circle { center, radius } => {
                        r.center = Some(center.to_array());
                        r.radius = Some(*radius);
                    }
                    Shape::Polygon { vertices } => {
                        r.vertices = Some(vertices.iter().map(|v| v.to_array()).collect())
                    }
                }
                r
            })
            .collect();
        raw::Scene {
            name: self.name.clone(),
            bounds: Some([
                self.bounds.min.x,
                self.bounds.min.y,
                self.bounds.max.x,
                self.bounds.max.y,
            ]),
            start: Some(self.start.to_array()),
            goal: Some(self.goal.to_array()),
            gains: raw::Gains {
                k_a: self.gains.k_a,
                k_r: self.gains.k_r,
                rho0: self.gains.rho0,
                attractive: self.gains.attractive,
                d_star: Some(self.gains.d_star),
                rho_min: Some(self.gains.rho_min),
            },
            field: raw::Field {
                mode: self.field.mode,
                direction: self.field.direction,
            },
            planner: raw::Planner {
                step: self.planner.step,
                max_iterations: self.planner.max_iterations as i64,
                goal_tolerance: self.planner.goal_tolerance,
                stall_window: self.planner.stall_window as i64,
            },
            obstacles,
            render: self.render.clone(),
            map: self.map.as_ref().map(|m| raw::Map {
                file: m.file.clone(),
                unknown: (m.bodies.unknown != UnknownAs::default())
                    .then(|| m.bodies.unknown.name().to_string()),
            }),
        }
    }

    /// Checks every section of the file as read and builds the scene, or names the first key
    /// that breaks a rule of the model.
    fn validate(
        raw: raw::Scene,
        source_name: &str,
        files: &dyn MapFiles,
    ) -> Result<Scene, SceneError> {
        let check = check::Check {
            source: source_name,
        };
        let map = match &raw.map {
            Some(section) => Some(maps::load_section(section, &check, files)?),
            None => None,
        };
        let bodies = map.as_ref().map(|m| m.bodies.as_ref());
        let bounds = check.bounds(raw.bounds, bodies)?;
        let (start, goal) = check.endpoints(&raw, &bounds, bodies)?;
        let gains = check.gains(&raw.gains)?;
        let planner = check.planner(&raw.planner)?;
        let obstacles = raw
            .obstacles
            .iter()
            .enumerate()
            .map(|(i, o)| check.obstacle(i, o, gains.rho0))
            .collect::<Result<Vec<_>, _>>()?;
        let scene = Scene {
            name: raw.name,
            bounds,
            start,
            goal,
            gains,
            field: FieldConfig {
                mode: raw.field.mode,
                direction: raw.field.direction,
            },
            planner,
            obstacles,
            render: raw.render,
            map,
        };
        for (key, p) in [("start", start), ("goal", goal)] {
            if let Some(i) = scene.obstacle_containing(p) {
                let body = match i.checked_sub(scene.obstacles.len()) {
                    None => format!("inside the body of obstacles[{i}]"),
                    Some(c) => format!("on a blocked cell of the map (its obstacle {c})"),
                };
                return Err(check.invalid(key, format!("{:?} lies {body}", p.to_array())));
            }
        }
        Ok(scene)
    }

    /// The index of the first obstacle whose body holds `p` (a point obstacle's body being the
    /// disc of radius ρ_min).
    /// Map obstacles count after the geometric ones: obstacle `obstacles.len() + c` is the
    /// map's component c, whose body is its blocked cells' squares.
    pub fn obstacle_containing(&self, p: DVec2) -> Option<usize> {
        self.obstacles
            .iter()
            .position(|o| geometry::signed_distance(&o.shape, p) < self.body_margin(o))
            .or_else(|| {
                let map = self.map.as_ref()?;
                Some(self.obstacles.len() + map.bodies.component_at(p)?)
            })
    }

    /// Geometric obstacles and map components together: the bodies the field sums over.
    pub fn body_count(&self) -> usize {
        self.obstacles.len() + self.map.as_ref().map_or(0, |m| m.bodies.components.len())
    }

    /// Distance from an obstacle's boundary below which a position counts as inside its body.
    pub fn body_margin(&self, o: &Obstacle) -> f64 {
        match o.shape {
            Shape::Point { .. } => self.gains.rho_min,
            _ => 0.0,
        }
    }

    /// The same scene moved rigidly: rotated by `angle` (radians, about the origin), then shifted.
    /// Bounds become the axis-aligned box around the moved corners.
    pub fn transformed(&self, angle: f64, shift: DVec2) -> Scene {
        let rot = DVec2::from_angle(angle);
        let map = |p: DVec2| rot.rotate(p) + shift;
        let corners = [
            self.bounds.min,
            self.bounds.max,
            DVec2::new(self.bounds.min.x, self.bounds.max.y),
            DVec2::new(self.bounds.max.x, self.bounds.min.y),
        ]
        .map(map);
        let min = corners
            .iter()
            .copied()
            .fold(DVec2::splat(f64::INFINITY), DVec2::min);
        let max = corners
            .iter()
            .copied()
            .fold(DVec2::splat(f64::NEG_INFINITY), DVec2::max);
        let obstacles = self
            .obstacles
            .iter()
            .map(|o| Obstacle {
                shape: match &o.shape {
                    Shape::Point { center } => Shape::Point {
                        center: map(*center),
                    },
                    Shape::Circle { center, radius } => Shape::Circle {
                        center: map(*center),
                        radius: *radius,
                    },
                    Shape::Polygon { vertices } => Shape::Polygon {
                        vertices: vertices.iter().copied().map(map).collect(),
                    },
                },
                ..o.clone()
            })
            .collect();
        Scene {
            bounds: Bounds { min, max },
            start: map(self.start),
            goal: map(self.goal),
            obstacles,
            ..self.clone()
        }
    }
}

/// Whether `--scene ARG` names a built-in scene rather than a file: no file of that name, and
/// nothing about it that looks like a path.
pub fn names_builtin(arg: &str) -> bool {
    let looks_like_path = arg.contains('/') || arg.contains('\\') || arg.ends_with(".toml");
    !looks_like_path && !Path::new(arg).exists()
}

fn builtin_source_name(name: &str) -> String {
    format!("<built-in {name}>")
}

/// What error messages call the scene `--scene ARG` loads: the file, or `<built-in NAME>`.
pub fn source_name(arg: &str) -> String {
    if names_builtin(arg) {
        builtin_source_name(arg)
    } else {
        arg.to_string()
    }
}

pub fn builtin_text(name: &str) -> Result<&'static str, SceneError> {
    BUILTIN_SCENES
        .iter()
        .find(|(n, _)| *n == name)
        .map(|(_, text)| *text)
        .ok_or_else(|| SceneError::UnknownBuiltin {
            name: name.to_string(),
            known: BUILTIN_SCENES
                .iter()
                .map(|(n, _)| *n)
                .collect::<Vec<_>>()
                .join(", "),
        })
}

/// Turns toml's multi-line report into `file:line:column: key `k`: message`.
fn syntax_error(e: &toml::de::Error, text: &str, source_name: &str) -> SceneError {
    let offset = e.span().map_or(0, |span| span.start);
    let (mut line, mut column) = line_column(text, offset);
    let mut message = e.message().trim().replace('\n', " ");
    // The parser stops where it can no longer go on, which for a value left open (an array or
    // an inline table not closed, a multi-line string not ended) is lines past its key: report
    // the key's line, and say where the parser stopped.
    if let Some(start) = open_value_at(text, offset) {
        let (key_line, key_column) = line_column(text, start);
        if key_line < line {
            message =
                format!("{message} (found at {line}:{column}, inside the value that starts here)");
            (line, column) = (key_line, key_column);
        }
    }
    let message = match key_at_line(text, line) {
        Some(key) if !message.contains(&format!("`{key}`")) => format!("key `{key}`: {message}"),
        _ => message,
    };
    SceneError::Syntax {
        source_name: source_name.to_string(),
        line,
        column,
        message,
    }
}

/// Where the value still open at `offset` starts (its first character after `key =`), if
/// `offset` lies inside an assignment's value that has not ended: within brackets or braces it
/// opened, or within a string. Comments and strings are followed as TOML reads them, so
/// brackets inside them do not count.
fn open_value_at(text: &str, offset: usize) -> Option<usize> {
    #[derive(Clone, Copy)]
    enum Str {
        Basic,
        Literal,
        MultiBasic,
        MultiLiteral,
    }
    let bytes = &text.as_bytes()[..offset.min(text.len())];
    // The value being read: where it starts, and how deep in brackets it is.
    let mut value: Option<(usize, usize)> = None;
    let mut string: Option<Str> = None;
    let mut comment = false;
    let mut i = 0;
    while i < bytes.len() {
        let (c, rest) = (bytes[i], &bytes[i..]);
        if comment {
            comment = c != b'\n';
        } else if let Some(kind) = string {
            match (kind, c) {
                (Str::Basic | Str::MultiBasic, b'\\') => i += 1,
                (Str::Basic, b'"') | (Str::Literal, b'\'') | (Str::Basic | Str::Literal, b'\n') => {
                    string = None
                }
                (Str::MultiBasic, _) if rest.starts_with(b"\"\"\"") => {
                    string = None;
                    i += 2;
                }
                (Str::MultiLiteral, _) if rest.starts_with(b"'''") => {
                    string = None;
                    i += 2;
                }
                _ => {}
            }
        } else {
            match (c, &mut value) {
                (b'#', _) => comment = true,
                (b'"', _) if rest.starts_with(b"\"\"\"") => {
                    string = Some(Str::MultiBasic);
                    i += 2;
                }
                (b'\'', _) if rest.starts_with(b"'''") => {
                    string = Some(Str::MultiLiteral);
                    i += 2;
                }
                (b'"', _) => string = Some(Str::Basic),
                (b'\'', _) => string = Some(Str::Literal),
                (b'=', None) => {
                    let blanks = rest[1..].iter().take_while(|b| matches!(b, b' ' | b'\t'));
                    value = Some((i + 1 + blanks.count(), 0));
                }
                (b'[' | b'{', Some((_, depth))) => *depth += 1,
                (b']' | b'}', Some((_, depth))) => *depth = depth.saturating_sub(1),
                _ => {}
            }
        }
        // A line's end ends a value that is not inside brackets or a multi-line string.
        if c == b'\n' && string.is_none() && !comment && matches!(value, Some((_, 0))) {
            value = None;
        }
        i += 1;
    }
    match value {
        Some((start, depth)) if depth > 0 || string.is_some() => Some(start),
        _ => None,
    }
}

fn line_column(text: &str, offset: usize) -> (usize, usize) {
    let before = &text[..offset.min(text.len())];
    let line = before.matches('\n').count() + 1;
    let column = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
    (line, column)
}

/// The dotted key assigned on `line` (1-based), prefixed with its `[section]`, if the line is an
/// assignment. Lets type errors name the key even though toml reports only a position.
fn key_at_line(text: &str, line: usize) -> Option<String> {
    let lines: Vec<&str> = text.lines().collect();
    let here = lines.get(line.checked_sub(1)?)?;
    let (key, _) = here.split_once('=')?;
    let key = key.trim();
    if key.is_empty() || key.starts_with('[') {
        return None;
    }
    let section = lines[..line - 1]
        .iter()
        .rev()
        .map(|l| l.trim())
        .find(|l| l.starts_with('['))
        .map(|l| l.trim_matches(|c| c == '[' || c == ']').trim().to_string());
    Some(match section {
        Some(s) => format!("{s}.{key}"),
        None => key.to_string(),
    })
}

/// Applies one `section.key=value` (or `key=value` at the top level; `obstacles.N.key` indexes
/// an array) to the parsed table. The value is read as TOML, and as a plain string if that fails,
/// so `field.mode=vortex` needs no quotes.
fn apply_override(table: &mut toml::Table, assignment: &str) -> Result<(), SceneError> {
    let fail = |message: String| SceneError::Override {
        assignment: assignment.to_string(),
        message,
    };
    let (path, value_text) = assignment
        .split_once('=')
        .ok_or_else(|| fail("expected section.key=value".into()))?;
    let value = parse_override_value(value_text.trim());
    let parts: Vec<&str> = path.trim().split('.').collect();
    if parts.iter().any(|p| p.is_empty()) {
        return Err(fail("empty key".into()));
    }
    let (last, parents) = parts.split_last().expect("split yields at least one part");
    let mut node = toml::Value::Table(std::mem::take(table));
    let result = (|| {
        let mut cursor = &mut node;
        for part in parents {
            cursor = match cursor {
                toml::Value::Table(t) => t
                    .entry(part.to_string())
                    .or_insert_with(|| toml::Value::Table(toml::Table::new())),
                toml::Value::Array(a) => {
                    let i: usize = part
                        .parse()
                        .map_err(|_| fail(format!("`{part}` is not an array index")))?;
                    let len = a.len();
                    a.get_mut(i)
                        .ok_or_else(|| fail(format!("index {i} is out of range (length {len})")))?
                }
                _ => return Err(fail(format!("`{part}` is not a section"))),
            };
        }
        match cursor {
            toml::Value::Table(t) => {
                t.insert(last.to_string(), value);
                Ok(())
            }
            _ => Err(fail(format!(
                "cannot set `{last}` inside a value that is not a section"
            ))),
        }
    })();
    if let toml::Value::Table(t) = node {
        *table = t;
    }
    result
}

fn parse_override_value(text: &str) -> toml::Value {
    let wrapped = format!("v = {text}");
    match toml::from_str::<toml::Table>(&wrapped) {
        Ok(mut t) => t
            .remove("v")
            .unwrap_or(toml::Value::String(text.to_string())),
        Err(_) => toml::Value::String(text.to_string()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn builtin_scenes_are_valid_and_round_trip() {
        for (name, _) in BUILTIN_SCENES {
            let scene = Scene::builtin(name).unwrap();
            let text = scene.to_toml_string();
            let again = Scene::from_toml_str(&text, "round-trip", &[]).unwrap();
            assert_eq!(scene, again, "scene {name} changed on a round trip");
        }
    }

    #[test]
    fn overrides_change_keys() {
        let s = Scene::from_toml_str(
            builtin_text("sarog").unwrap(),
            "t",
            &[
                "gains.rho0=40".into(),
                "field.mode=conventional".into(),
                "obstacles.1.radius=5".into(),
            ],
        )
        .unwrap();
        assert_eq!(s.gains.rho0, 40.0);
        assert_eq!(s.field.mode, FieldMode::Conventional);
        assert!(matches!(s.obstacles[1].shape, Shape::Circle { radius, .. } if radius == 5.0));
    }

    #[test]
    fn syntax_errors_name_line_and_key() {
        let text = "name = \"x\"\nbounds = [0.0, 0.0, 1.0, 1.0]\nstart = [0.1, 0.1]\ngoal = [0.9, 0.9]\n[gains]\nk_a = \"one\"\nk_r = 1.0\nrho0 = 0.2\n";
        let e = Scene::from_toml_str(text, "bad.toml", &[])
            .unwrap_err()
            .to_string();
        assert!(e.starts_with("bad.toml:6:"), "{e}");
        assert!(e.contains("gains.k_a"), "{e}");
        assert_eq!(e.lines().count(), 1, "{e}");
    }
    /// A value left open is reported on its key's line, not where the parser gave up.
    #[test]
    fn an_open_value_is_reported_at_its_key() {
        let error = |text: &str| {
            Scene::from_toml_str(text, "bad.toml", &[])
                .unwrap_err()
                .to_string()
        };
        let head = "name = \"x # not a comment [\"\nbounds = [0.0, 0.0, 1.0, 1.0] # [\n";
        let array = format!("{head}start = [0.1, 0.1]\ngoal = [0.9, 0.9\n\n[gains]\nk_a = 1.0\n");
        let e = error(&array);
        assert!(e.starts_with("bad.toml:4:8: key `goal`: "), "{e}");
        assert!(e.contains("found at 6:1"), "{e}");
        let table = format!("{head}start = {{ x = 0.1,\n\ngoal = [0.9, 0.9]\n");
        let e = error(&table);
        assert!(e.starts_with("bad.toml:3:9: key `start`: "), "{e}");
        let multiline = "bounds = [0.0, 0.0,\n  1.0, 1.0\nstart = [0.1, 0.1]\n";
        let e = error(multiline);
        assert!(e.starts_with("bad.toml:1:10: key `bounds`: "), "{e}");
        let section = "[gains]\nk_a = [1.0,\n2.0\n";
        let e = error(section);
        assert!(e.starts_with("bad.toml:2:7: key `gains.k_a`: "), "{e}");
        let string = "name = '''x\n\nstart = [0.1, 0.1]\n";
        let e = error(string);
        assert!(e.starts_with("bad.toml:1:8: key `name`: "), "{e}");
        // Errors on the key's own line stay where they are.
        let e = error("name = \"x\"\nstart = [0.1 0.1]\n");
        assert!(e.starts_with("bad.toml:2:"), "{e}");
        assert!(!e.contains("found at"), "{e}");
    }
}

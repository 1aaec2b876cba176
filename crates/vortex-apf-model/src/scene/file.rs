//! Reading and writing the scene file: `--scene` resolved to a file, a map or a built-in name,
//! the TOML parsed with any `--set` overrides applied and then validated, and a scene written
//! back as TOML.

use std::path::Path;

use super::builtin::builtin_source_name;
use super::check_motion::{raw_motion, MotionKeys};
use super::overrides::apply_override;
use super::syntax::syntax_error;
use super::{
    builtin_text, check, is_map_file, load_grid, maps, names_builtin, raw, FieldConfig, Folder,
    MapFiles, NoFiles, Scene, SceneError, Shape, DEFAULT_SCENE, DEFAULT_SPEED,
};
use super::{check_crowd, check_robot};
use crate::look::Look;
use crate::map::UnknownAs;

impl Scene {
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
                let (velocity, path, repeat) = raw_motion(&o.motion);
                let mut r = raw::Obstacle {
                    rho0: o.rho0_overridden.then_some(o.rho0),
                    velocity,
                    path,
                    repeat,
                    ..Default::default()
                };
                match &o.shape.as_written(self.robot.radius) {
                    Shape::Point { center } => r.center = Some(center.to_array()),
                    Shape::Circle { center, radius } => {
                        r.center = Some(center.to_array());
                        r.radius = Some(*radius);
                    }
                    Shape::Polygon { vertices, .. } => {
                        r.vertices = Some(vertices.iter().map(|v| v.to_array()).collect())
                    }
                }
                r
            })
            .collect();
        let (goal_velocity, goal_path, goal_repeat) = raw_motion(&self.goal_motion);
        raw::Scene {
            name: self.name.clone(),
            bounds: Some([
                self.bounds.min.x,
                self.bounds.min.y,
                self.bounds.max.x,
                self.bounds.max.y,
            ]),
            start: self.has_one_robot().then(|| self.start.to_array()),
            goal: self.has_one_robot().then(|| self.goal.to_array()),
            goal_velocity,
            goal_path,
            goal_repeat,
            time: (self.time != 0.0).then_some(self.time),
            gains: raw::Gains {
                k_a: self.gains.k_a,
                k_r: self.gains.k_r,
                rho0: self.gains.rho0,
                attractive: self.gains.attractive,
                d_star: Some(self.gains.d_star),
                rho_min: Some(self.gains.rho_min),
                ge_cui_n: Some(self.gains.ge_cui_n),
                nav_k: Some(self.gains.nav_k),
                k_v: (self.gains.k_v != 0.0).then_some(self.gains.k_v),
                k_av: (self.gains.k_av != 0.0).then_some(self.gains.k_av),
            },
            field: check::raw_field(&self.field),
            planner: raw::Planner {
                step: self.planner.step,
                max_iterations: self.planner.max_iterations as i64,
                goal_tolerance: self.planner.goal_tolerance,
                stall_window: self.planner.stall_window as i64,
                escape: self.planner.escape,
                walk_steps: self.planner.walk_steps as i64,
                walk_tries: self.planner.walk_tries as i64,
                seed: self.planner.seed,
                lookahead: Some(self.planner.lookahead),
                speed: (self.planner.speed != DEFAULT_SPEED).then_some(self.planner.speed),
            },
            obstacles,
            render: self.render.to_text(),
            map: self.map.as_ref().map(|m| raw::Map {
                file: m.file.clone(),
                unknown: (m.bodies.unknown != UnknownAs::default())
                    .then(|| m.bodies.unknown.name().to_string()),
            }),
            robot: check_robot::raw_robot(&self.robot, &self.planner),
            robots: check_crowd::raw_robots(self),
            swarm: self.swarm.as_ref().map(|s| s.table.clone()),
        }
    }

    /// Checks every section of the file as read and builds the scene, or names the first key
    /// that breaks a rule of the model.
    fn validate(
        mut raw: raw::Scene,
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
        check.crowd_endpoints(&mut raw, &bounds)?;
        let swarm = check.swarm(&mut raw, &bounds)?;
        let (start, goal) = check.endpoints(&raw, &bounds, bodies)?;
        let goal_motion = check.motion(MotionKeys {
            velocity: ("goal_velocity", raw.goal_velocity),
            path: ("goal_path", raw.goal_path.as_deref()),
            repeat: ("goal_repeat", raw.goal_repeat),
        })?;
        let time = check.start_time(raw.time)?;
        let gains = check.gains(&raw.gains)?;
        let harmonic = check.harmonic(&raw.field)?;
        let planner = check.planner(&raw.planner, gains.rho0)?;
        let world = check.world(raw.field.world)?;
        let robot = check.robot(raw.robot.as_ref(), &planner)?;
        let obstacles = raw
            .obstacles
            .iter()
            .enumerate()
            .map(|(i, o)| check.obstacle(i, o, gains.rho0))
            .collect::<Result<Vec<_>, _>>()?;
        let mut scene = Scene {
            name: raw.name,
            bounds,
            start,
            goal,
            goal_motion,
            time,
            gains,
            field: FieldConfig {
                mode: raw.field.mode,
                direction: raw.field.direction,
                harmonic,
                world,
            },
            planner,
            obstacles,
            render: Look::default(),
            map,
            robot,
            crowd: None,
            swarm,
        };
        scene.grow_bodies();
        scene.crowd = check.crowd(&raw.robots, &scene)?;
        if scene.has_one_robot() {
            check_endpoints_clear(&scene, &check)?;
        }
        // Checked last: a file with other faults too is still refused for those first.
        scene.render = Look::parse(&raw.render)
            .map_err(|e| check.invalid(&format!("render.{}", e.key), e.error.to_string()))?;
        scene.check_mode(scene.field.mode, source_name)?;
        if scene.swarm.is_some() {
            if let Some(problem) =
                super::swarm_field_problem(scene.field.mode, scene.field.direction)
            {
                return Err(check.invalid("field", problem));
            }
        }
        Ok(scene)
    }
}

/// Refuses a start or a goal (where it is at the scene's time) inside a body, or within the
/// robot's radius of one.
fn check_endpoints_clear(scene: &Scene, check: &check::Check<'_>) -> Result<(), SceneError> {
    let now = scene.snapshot();
    let radius = scene.robot.radius;
    for (key, p) in [("start", scene.start), ("goal", now.goal)] {
        let Some(i) = now.obstacle_containing(p) else {
            continue;
        };
        let body = match i.checked_sub(scene.obstacles.len()) {
            None if radius > 0.0 => {
                format!("within robot.radius ({radius}) of the body of obstacles[{i}]")
            }
            None => format!("inside the body of obstacles[{i}]"),
            Some(c) if radius > 0.0 => format!(
                "within robot.radius ({radius}) of a blocked cell of the map (its obstacle {c})"
            ),
            Some(c) => format!("on a blocked cell of the map (its obstacle {c})"),
        };
        let when = match scene.moves() {
            true => format!(" at time {}", scene.time),
            false => String::new(),
        };
        let message = format!("{:?} lies {body}{when}", p.to_array());
        return Err(check.invalid(key, message));
    }
    Ok(())
}

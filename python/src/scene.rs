//! `_core.Scene`: one validated scene, read as the CLI reads `--scene` and `--set`, with the
//! calls that compute on it. The pure-Python `vortex_apf.Scene` wraps it.

use pyo3::prelude::*;
use vortex_apf_gpu::Kernel;
use vortex_apf_model::scene::Scene as ModelScene;
use vortex_apf_model::{critical, planner};

use crate::device::{parse_backend, with_evaluator};
use crate::errors::{bad_input, detached, scene_error};
use crate::grid::grid_spec;
use crate::names::{parse_direction, parse_mode};

#[pyclass(frozen, module = "vortex_apf._core")]
pub struct Scene {
    pub scene: ModelScene,
}

impl Scene {
    /// The scene in `mode` and `direction` where given, else as its file says.
    pub fn with_field(&self, mode: Option<&str>, direction: Option<&str>) -> PyResult<ModelScene> {
        let mut scene = self.scene.clone();
        if let Some(m) = mode {
            scene.field.mode = parse_mode(m)?;
        }
        if let Some(d) = direction {
            scene.field.direction = parse_direction(d)?;
        }
        if scene.in_time() {
            // A scene in time takes the closed-form modes only, as the CLI's `--mode` checks.
            scene
                .check_mode(scene.field.mode, &scene.name)
                .map_err(scene_error)?;
        }
        Ok(scene)
    }

    /// One run of every robot of a crowd scene, in `mode` (and `direction`) when given.
    fn crowd_plan_json(
        &self,
        py: Python<'_>,
        mode: Option<&str>,
        direction: Option<&str>,
    ) -> PyResult<String> {
        let checked = self.with_field(mode, direction)?;
        let (variant, scene) = match mode {
            Some(m) => (
                m.to_string(),
                self.scene
                    .clone()
                    .with_every_robot_in(checked.field.mode, Some(checked.field.direction)),
            ),
            None => ("scene".to_string(), self.scene.clone()),
        };
        let scene = match (mode, direction) {
            (None, Some(_)) => scene.with_every_robot_turning(checked.field.direction),
            _ => scene,
        };
        detached(py, || {
            let report = planner::plan_crowd(&scene).report(&scene, &variant);
            serde_json::to_string(&report).map_err(crate::errors::runtime)
        })
    }
}

#[pymethods]
impl Scene {
    /// A scene file (TOML), a map (`.yaml`, `.map`) or a built-in scene's name, with `--set`
    /// assignments applied, exactly as `--scene ARG --set ...` reads it.
    #[staticmethod]
    fn load(py: Python<'_>, arg: String, overrides: Vec<String>) -> PyResult<Scene> {
        detached(py, || {
            let scene = ModelScene::load(Some(&arg), &overrides).map_err(scene_error)?;
            Ok(Scene { scene })
        })
    }

    /// A scene from TOML text; `source_name` is what error messages call it. (A large scene
    /// or a built-in map takes a while to read: the GIL is released meanwhile.)
    #[staticmethod]
    fn from_toml(
        py: Python<'_>,
        text: &str,
        source_name: &str,
        overrides: Vec<String>,
    ) -> PyResult<Scene> {
        detached(py, || {
            let scene =
                ModelScene::from_toml_str(text, source_name, &overrides).map_err(scene_error)?;
            Ok(Scene { scene })
        })
    }

    /// The scene as a scene file; reading it back gives an equal scene.
    fn to_toml(&self) -> String {
        self.scene.to_toml_string()
    }

    /// What `repr` shows: name, bounds, start, goal, field, obstacle and map counts, as JSON.
    fn summary_json(&self) -> String {
        let s = &self.scene;
        serde_json::json!({
            "name": s.name,
            "bounds": [s.bounds.min.x, s.bounds.min.y, s.bounds.max.x, s.bounds.max.y],
            "start": s.start.to_array(),
            "goal": s.goal.to_array(),
            "mode": s.field.mode.name(),
            "direction": s.field.direction.name(),
            "obstacles": s.obstacles.len(),
            "bodies": s.body_count(),
            "map": s.map.as_ref().map(|m| m.file.clone()),
        })
        .to_string()
    }

    /// The planner's run, as `plan --json` prints it; for a scene with `[[robots]]`, one run of
    /// them all (every robot in `mode` when given), as one of `plan --json`'s `runs`.
    #[pyo3(signature = (mode=None, direction=None))]
    fn plan_json(
        &self,
        py: Python<'_>,
        mode: Option<&str>,
        direction: Option<&str>,
    ) -> PyResult<String> {
        if self.scene.crowd.is_some() {
            return self.crowd_plan_json(py, mode, direction);
        }
        if self.scene.swarm.is_some() {
            return Err(crate::errors::bad_input(format!(
                "{}: a swarm scene ([swarm]) is stepped by the command line's `plan`, not planned \
                 one robot at a time",
                self.scene.name
            )));
        }
        let scene = self.with_field(mode, direction)?;
        detached(py, || {
            let result = planner::plan(&scene);
            let mut value = serde_json::to_value(&result).map_err(crate::errors::runtime)?;
            value["scene"] = serde_json::Value::String(scene.name.clone());
            Ok(value.to_string())
        })
    }

    /// The stationary points on a `width`×`height` grid, as `critical --json` prints them.
    #[pyo3(signature = (width, height, mode=None, direction=None, backend="auto"))]
    fn critical_json(
        &self,
        py: Python<'_>,
        width: u32,
        height: u32,
        mode: Option<&str>,
        direction: Option<&str>,
        backend: &str,
    ) -> PyResult<String> {
        // The points of the field as it stands at the scene's time.
        let scene = self.with_field(mode, direction)?.snapshot().into_owned();
        let backend = parse_backend(backend)?;
        let spec = grid_spec(&scene, width, height)?;
        detached(py, || {
            let grid = with_evaluator(backend, |e| {
                e.field_by(&scene, spec, Kernel::Binned)
                    .map_err(crate::errors::gpu_error)
            })?;
            serde_json::to_string(&critical::find(&scene, &grid)).map_err(crate::errors::runtime)
        })
    }

    #[pyo3(signature = (width, height, mode=None, direction=None, backend="auto"))]
    fn field<'py>(
        &self,
        py: Python<'py>,
        width: u32,
        height: u32,
        mode: Option<&str>,
        direction: Option<&str>,
        backend: &str,
    ) -> PyResult<crate::field::FieldArrays<'py>> {
        crate::field::compute(
            py,
            self.with_field(mode, direction)?,
            width,
            height,
            backend,
        )
    }

    #[pyo3(signature = (xs, ys))]
    fn attractive_potential<'py>(
        &self,
        py: Python<'py>,
        xs: Vec<f64>,
        ys: Vec<f64>,
    ) -> PyResult<Bound<'py, numpy::PyArray2<f32>>> {
        crate::field::attractive_potential(py, &self.scene, xs, ys)
    }

    #[pyo3(signature = (width, height, modes, backend="auto"))]
    fn basins(
        &self,
        py: Python<'_>,
        width: u32,
        height: u32,
        modes: &str,
        backend: &str,
    ) -> PyResult<crate::basins::BasinSet> {
        crate::basins::compute(py, &self.scene, (width, height), modes, backend)
    }

    #[pyo3(signature = (path, width, height, style, modes=None, grid=None, title=None, backend="auto"))]
    #[allow(clippy::too_many_arguments)]
    fn render_png(
        &self,
        py: Python<'_>,
        path: std::path::PathBuf,
        width: u32,
        height: u32,
        style: crate::figure::StyleText,
        modes: Option<String>,
        grid: Option<(u32, u32)>,
        title: Option<String>,
        backend: &str,
    ) -> PyResult<String> {
        let args = crate::figure::FigureArgs {
            path,
            size: (width, height),
            style,
            modes,
            grid,
            title,
            backend: parse_backend(backend)?,
        };
        crate::figure::render(py, &self.scene, args)
    }
}

/// A scene given as JSON (a dict from Python) written as TOML, for [`Scene::from_toml`] to read
/// with every rule of the file format. JSON's `null` has no TOML form: refused by name.
#[pyfunction]
pub fn toml_from_json(json: &str, source_name: &str) -> PyResult<String> {
    let bad = |m: String| bad_input(format!("{source_name}: {m}"));
    let value: toml::Value = serde_json::from_str(json).map_err(|e| bad(e.to_string()))?;
    if !value.is_table() {
        return Err(bad("a scene is a table of keys".into()));
    }
    toml::to_string(&value).map_err(|e| bad(e.to_string()))
}

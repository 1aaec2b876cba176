//! The `[map]` section of a scene, and a map file given as `--scene` by itself.
//!
//! Map files are fetched through [`MapFiles`], so the model itself never opens a file: the
//! loader reads them relative to the scene file's folder, and `builtin:NAME` names a map shipped
//! in the binary (as the built-in `tb3-world` scene does), which reads the same from anywhere.

use std::path::PathBuf;
use std::sync::Arc;

use super::check::Check;
use super::{raw, SceneError};
use crate::map::movingai::parse_map;
use crate::map::ros::MapYaml;
use crate::map::{MapBodies, MapError, OccupancyGrid, UnknownAs};

/// Prefix of a map shipped in the binary.
const BUILTIN_PREFIX: &str = "builtin:";

/// Maps shipped in the binary, by the name after `builtin:`.
const BUILTIN_MAPS: &[(&str, &[u8])] = &[
    (
        "turtlebot3_world/map.yaml",
        include_bytes!("../../../../assets/maps/turtlebot3_world/map.yaml"),
    ),
    (
        "turtlebot3_world/map.pgm",
        include_bytes!("../../../../assets/maps/turtlebot3_world/map.pgm"),
    ),
];

/// A scene's map: the file as the scene names it, and the bodies read from it.
#[derive(Debug, Clone, PartialEq)]
pub struct SceneMap {
    pub file: String,
    pub bodies: Arc<MapBodies>,
}

/// Where a scene's map files come from.
pub trait MapFiles {
    /// The bytes of `path`, a path relative to the scene's folder.
    fn read(&self, path: &str) -> Result<Vec<u8>, String>;
}

/// No files at all: a scene read from text alone cannot name a map on disk.
pub struct NoFiles;

impl MapFiles for NoFiles {
    fn read(&self, path: &str) -> Result<Vec<u8>, String> {
        Err(format!(
            "cannot read `{path}`: this scene was given as text, with no folder to read maps from"
        ))
    }
}

/// Files relative to a folder on disk.
pub struct Folder(pub PathBuf);

impl MapFiles for Folder {
    fn read(&self, path: &str) -> Result<Vec<u8>, String> {
        std::fs::read(self.0.join(path)).map_err(|e| format!("cannot read `{path}`: {e}"))
    }
}

struct BuiltinMaps;

impl MapFiles for BuiltinMaps {
    fn read(&self, path: &str) -> Result<Vec<u8>, String> {
        BUILTIN_MAPS
            .iter()
            .find(|(name, _)| *name == path)
            .map(|(_, bytes)| bytes.to_vec())
            .ok_or_else(|| {
                let known: Vec<String> = BUILTIN_MAPS
                    .iter()
                    .filter(|(n, _)| !n.ends_with(".pgm"))
                    .map(|(n, _)| format!("{BUILTIN_PREFIX}{n}"))
                    .collect();
                format!("no built-in map `{path}` (built-in: {})", known.join(", "))
            })
    }
}

/// Whether `--scene ARG` is a map file rather than a scene file.
pub fn is_map_file(arg: &str) -> bool {
    [".yaml", ".yml", ".map"]
        .iter()
        .any(|ext| arg.ends_with(ext))
}

/// The cells of map `file` (ROS map_server `.yaml` with its image, or Moving AI `.map`).
pub fn load_grid(file: &str, files: &dyn MapFiles) -> Result<OccupancyGrid, MapError> {
    let (files, path): (&dyn MapFiles, &str) = match file.strip_prefix(BUILTIN_PREFIX) {
        Some(name) => (&BuiltinMaps, name),
        None => (files, file),
    };
    let bytes = files.read(path).map_err(|m| MapError::new(file, m))?;
    let text = |bytes: Vec<u8>| {
        String::from_utf8(bytes).map_err(|_| MapError::new(file, "not a text file"))
    };
    if file.ends_with(".map") {
        return parse_map(&text(bytes)?, file);
    }
    if !(file.ends_with(".yaml") || file.ends_with(".yml")) {
        return Err(MapError::new(
            file,
            "expected a ROS map_server .yaml or a Moving AI .map file",
        ));
    }
    let yaml = MapYaml::parse(&text(bytes)?, file)?;
    // The image is named relative to the YAML file.
    let image = match path.rfind('/') {
        Some(slash) => format!("{}/{}", &path[..slash], yaml.image),
        None => yaml.image.clone(),
    };
    let image_bytes = files
        .read(&image)
        .map_err(|m| MapError::new(file, format!("its image: {m}")))?;
    yaml.grid(&image_bytes, &image)
}

/// The `[map]` section, read and checked: errors name the key `map.file` or `map.unknown`.
pub(super) fn load_section(
    section: &raw::Map,
    check: &Check<'_>,
    files: &dyn MapFiles,
) -> Result<SceneMap, SceneError> {
    let unknown = match section.unknown.as_deref() {
        None => UnknownAs::default(),
        Some(name) => UnknownAs::parse(name).ok_or_else(|| {
            check.invalid(
                "map.unknown",
                format!("unknown `{name}` (expected obstacle or free)"),
            )
        })?,
    };
    let grid =
        load_grid(&section.file, files).map_err(|e| check.invalid("map.file", e.to_string()))?;
    Ok(SceneMap {
        file: section.file.clone(),
        bodies: Arc::new(MapBodies::new(grid, unknown)),
    })
}

/// Cells of influence distance for a map given by itself: about a robot's width at 0.05 m.
const MAP_RHO0_CELLS: f64 = 10.0;

/// The scene of a map given as `--scene FILE` by itself, as TOML, with gains for its size:
/// k_a = 1; ρ0 = 10 cells; k_r = k_a·D·ρ0³/12 with D the map's diagonal, so that a quarter of
/// ρ0 from a wall the push is four times the strongest pull anywhere on the map; steps of one
/// cell, a goal tolerance of two, and 4·(W + H) iterations.
pub(super) fn map_scene_text(file_name: &str, grid: &OccupancyGrid) -> String {
    let r = grid.resolution;
    let rho0 = MAP_RHO0_CELLS * r;
    let size = grid.extent().size();
    let k_r = size.length() * rho0.powi(3) / 12.0;
    let stem = file_name
        .rsplit('/')
        .next()
        .unwrap_or(file_name)
        .split('.')
        .next()
        .unwrap_or(file_name);
    let name = toml::Value::String(stem.to_string());
    let file = toml::Value::String(file_name.to_string());
    format!(
        "name = {name}\n\n[gains]\nk_a = 1.0\nk_r = {k_r:e}\nrho0 = {rho0}\n\n\
         [planner]\nstep = {r}\ngoal_tolerance = {}\nmax_iterations = {}\n\n[map]\nfile = {file}\n",
        2.0 * r,
        4 * (grid.width + grid.height)
    )
}

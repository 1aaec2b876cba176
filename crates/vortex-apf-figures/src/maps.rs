//! The report's map section: the built-in TurtleBot3 world (a ROS SLAM map) with every planner's
//! path, and its basin map, drawn as the paper scene's comparison and basin figures are.

use std::sync::OnceLock;

use image::RgbaImage;

use crate::basin_figure;
use crate::options::FigureOptions;
use crate::painter::Painter;
use crate::paper::{comparison, comparison_caption};
use crate::study::Study;
use vortex_apf_model::scene::Scene;
use vortex_apf_render::RenderError;

/// The built-in map scene the section shows, whatever scene the rest of the set is drawn for.
pub const MAP_SCENE: &str = "tb3-world";

/// The map scene's study, made once for the section's two figures and their captions (reading
/// the map and planning its eight set-ups is a good part of a second on one core).
fn map_study() -> &'static Study {
    static STUDY: OnceLock<Study> = OnceLock::new();
    STUDY.get_or_init(|| {
        Study::new(&Scene::builtin(MAP_SCENE).expect("the built-in map scene is valid"))
    })
}

pub(super) fn map_paths(
    p: &Painter,
    _: &Study,
    o: &FigureOptions,
) -> Result<RgbaImage, RenderError> {
    comparison(p, map_study(), o)
}

pub(super) fn map_paths_caption(_: &Study) -> String {
    format!(
        "The TurtleBot3 world, a ROS map_server map saved by a SLAM run (0.05 m cells; occupied \
         cells dark, unknown cells grey). Each 8-connected group of blocked cells is one obstacle, \
         with the scene's ρ0 = {} m. {}",
        Scene::builtin(MAP_SCENE).map_or(f64::NAN, |s| s.gains.rho0),
        comparison_caption(map_study())
    )
}

pub(super) fn map_basins(
    p: &Painter,
    _: &Study,
    o: &FigureOptions,
) -> Result<RgbaImage, RenderError> {
    basin_figure::basins(p, map_study(), o)
}

pub(super) fn map_basins_caption(_: &Study) -> String {
    format!(
        "Basin maps of the TurtleBot3 world. {} Starts on blocked cells (occupied, or unknown, \
         which this scene counts as blocked) are no start at all: the map is drawn there, the \
         legend gives their share of all cells apart, and the outcome shares are of the free \
         starts.",
        basin_figure::basins_caption(map_study())
    )
}

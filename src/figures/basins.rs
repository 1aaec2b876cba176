//! The report's extra figure: basin maps of the scene, one panel per mode.

use image::RgbaImage;

use super::painter::Painter;
use super::study::Study;
use super::FigureOptions;
use crate::cli_basins::{basin_maps, basin_spec, basins_image};
use crate::render::RenderError;
use crate::scene::FieldMode;

/// Starts along the scene's longer side: enough to show the thin failure lines, quick on a CPU.
const BASIN_CELLS: u32 = 160;

pub(super) fn basins(p: &Painter, s: &Study, o: &FigureOptions) -> Result<RgbaImage, RenderError> {
    let spec = basin_spec(s.scene.bounds, BASIN_CELLS)?;
    let maps = basin_maps(&s.scene, spec, &FieldMode::ALL, p.backend())?;
    basins_image(&p.ctx, &maps, o.size.1 * 2 / 3)
}

pub(super) fn basins_caption(s: &Study) -> String {
    format!(
        "Where each planner works from: a robot started at each of {BASIN_CELLS} starts along the \
         longer side of the world, run with the scene's planner settings, coloured by how it \
         ended (lighter: fewer steps). Vortex and hybrid modes turn {}; each legend gives the \
         share of starts per outcome. Thin lines of failure are starts aligned with an obstacle \
         and the goal; a band that ends at the iteration limit is robots circling an obstacle.",
        s.scene.field.direction
    )
}

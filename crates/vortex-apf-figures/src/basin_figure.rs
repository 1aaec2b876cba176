//! The figure set's basin figure: the basin map of the study's scene in every mode of the paper.

use image::RgbaImage;

use crate::basins::{basin_maps, basin_spec, basins_image_on};
use crate::options::FigureOptions;
use crate::painter::Painter;
use crate::study::Study;
use vortex_apf_model::scene::FieldMode;
use vortex_apf_render::RenderError;

/// Starts along the scene's longer side: enough to show the thin failure lines, quick on a CPU.
const BASIN_CELLS: u32 = 160;

/// The paper's modes, which the report's basin figure compares (the remedies have figures of
/// their own).
const PAPER_MODES: [FieldMode; 3] = [
    FieldMode::Conventional,
    FieldMode::Vortex,
    FieldMode::Hybrid,
];

/// The report's basin figure: every mode of the paper on the scene.
pub(crate) fn basins(p: &Painter, s: &Study, o: &FigureOptions) -> Result<RgbaImage, RenderError> {
    let spec = basin_spec(s.scene.bounds, BASIN_CELLS)?;
    let maps = basin_maps(&p.evaluator, &s.scene, spec, &PAPER_MODES)?;
    basins_image_on(&p.ctx, p.renderer(), &maps, o.size.1 * 2 / 3)
}

pub(crate) fn basins_caption(s: &Study) -> String {
    format!(
        "Where each planner works from: a robot started at each of {BASIN_CELLS} starts along the \
         longer side of the world, run with the scene's planner settings, coloured by how it \
         ended (lighter: fewer steps). Vortex and hybrid modes turn {}; each legend gives the \
         share of starts per outcome. Thin lines of failure are starts aligned with an obstacle \
         and the goal; a band that ends at the iteration limit is robots circling an obstacle.",
        s.scene.field.direction
    )
}

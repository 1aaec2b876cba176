//! The `flow` figure: conventional APF against the vortex field (clockwise), each panel's force
//! shown as a LIC texture over the potential, with that planner's path on top. The texture shows
//! what arrows cannot: where the conventional flow runs into the obstacles and where the
//! vortex's turns it aside.

use image::RgbaImage;

use crate::options::FigureOptions;
use crate::painter::Painter;
use crate::paper::{outcome_title, outcome_words, panel_of_two};
use crate::study::{SceneVariants, Study};
use vortex_apf_model::scene::{Direction, FieldMode};
use vortex_apf_render::panels::side_by_side;
use vortex_apf_render::RenderError;
use vortex_apf_viewer::overlays::scene_figure;

/// The two set-ups compared, with their panel titles.
const PANELS: [(FieldMode, Direction, &str); 2] = [
    (FieldMode::Conventional, Direction::Cw, "Conventional APF"),
    (FieldMode::Vortex, Direction::Cw, "Vortex APF, clockwise"),
];

pub(super) fn flow(p: &Painter, s: &Study, o: &FigureOptions) -> Result<RgbaImage, RenderError> {
    let size = panel_of_two(o.size);
    let style = o.lic_style();
    let panels = PANELS
        .iter()
        .map(|&(mode, direction, title)| {
            let scene = s.scene.with_setup(mode, direction);
            let grid = p.grid(&scene, o.grid)?;
            let plan = s.plan(mode, direction).clone();
            let mut fig = scene_figure(&grid, &scene, std::slice::from_ref(&plan), &style);
            fig.title = format!("{title}: {}", outcome_title(&plan));
            p.field(&fig, &style, size)
        })
        .collect::<Result<Vec<_>, _>>()?;
    Ok(side_by_side(&panels))
}

pub(super) fn flow_caption(s: &Study) -> String {
    let [conventional, vortex] = PANELS.map(|(mode, direction, _)| s.plan(mode, direction));
    format!(
        "The force's direction as a line-integral-convolution texture (noise streaked along \
         F_t) over the total potential. Left, conventional APF: the flow converges on the \
         obstacles' lee and the robot {}. Right, the vortex field turning clockwise: the flow \
         circulates around each obstacle and the robot {}.",
        outcome_words(conventional),
        outcome_words(vortex)
    )
}

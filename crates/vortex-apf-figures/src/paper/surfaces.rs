//! Figures 1–3: the attractive, repulsive and total potentials as surfaces, and the surface
//! settings and clipping that figure 4 shares.

use glam::DVec2;
use image::RgbaImage;

use super::point;
use crate::options::FigureOptions;
use crate::painter::Painter;
use crate::study::{SceneVariants, Study};
use vortex_apf_model::field;
use vortex_apf_model::scene::{AttractiveLaw, Scene};
use vortex_apf_render::surface::{Clip, Heights, SurfaceFigure};
use vortex_apf_render::RenderError;

/// Surfaces with obstacles are clipped here unless `--clip` says otherwise: the top percent of
/// cells are the spikes' narrow tips.
const SPIKE_CLIP: Clip = Clip::Percentile(99.0);

pub(crate) fn attractive(
    p: &Painter,
    s: &Study,
    o: &FigureOptions,
) -> Result<RgbaImage, RenderError> {
    let grid = p.grid(&s.scene.attraction_only(), o.mesh)?;
    let mut fig = surface(&grid, o, Clip::None);
    fig.title = "Attractive potential Uₐ".into();
    fig.z_label = "Uₐ".into();
    fig.goal = Some(s.scene.goal);
    p.surface(&fig, o.size)
}

pub(crate) fn attractive_caption(s: &Study) -> String {
    let g = &s.scene.gains;
    let shape = match g.attractive {
        AttractiveLaw::Quadratic => "a paraboloid, Uₐ = ½ kₐ d²",
        AttractiveLaw::Conic => "a cone, Uₐ = kₐ d",
        AttractiveLaw::Hybrid => "a paraboloid near the goal that opens into a cone",
    };
    format!(
        "The attractive potential over the whole scene is {shape} in the distance d to the goal \
         (kₐ = {}); its lowest point is the goal at {}. The robot follows its downhill slope, \
         the attractive force, which points straight at the goal from everywhere.",
        g.k_a,
        point(s.scene.goal)
    )
}

pub(crate) fn repulsive(
    p: &Painter,
    s: &Study,
    o: &FigureOptions,
) -> Result<RgbaImage, RenderError> {
    let grid = p.grid(&s.scene.repulsion_only(), o.mesh)?;
    let mut fig = surface(&grid, o, SPIKE_CLIP);
    fig.title = format!("Repulsive potential Uᵣ of the {}", obstacles_word(&s.scene));
    fig.z_label = "Uᵣ".into();
    p.surface(&fig, o.size)
}

pub(crate) fn repulsive_caption(s: &Study) -> String {
    let g = &s.scene.gains;
    format!(
        "The repulsive potential of the {} (kᵣ = {}, influence distance ρ₀ = {}). Each obstacle \
         raises a spike that is exactly zero beyond ρ₀ and grows without bound towards the \
         obstacle; the heights are clipped at {} (unless the --clip option says otherwise) so the spikes \
         do not flatten everything else.",
        obstacles_word(&s.scene),
        g.k_r,
        g.rho0,
        clip_words(SPIKE_CLIP)
    )
}

pub(crate) fn total(p: &Painter, s: &Study, o: &FigureOptions) -> Result<RgbaImage, RenderError> {
    let grid = p.grid(&s.scene, o.mesh)?;
    let mut fig = surface(&grid, o, bowl_clip(&s.scene));
    fig.title = "Total potential Uₜ = Uₐ + ΣUᵣ".into();
    fig.z_label = "Uₜ".into();
    fig.start = Some(s.scene.start);
    fig.goal = Some(s.scene.goal);
    p.surface(&fig, o.size)
}

pub(crate) fn total_caption(s: &Study) -> String {
    format!(
        "The total potential is the sum of the two: the attractive bowl with the obstacles' \
         spikes standing on it. The spikes are cut off at the bowl's highest point ({}) unless \
         the --clip option says otherwise. Start (green) and goal (blue) are marked. Conventional APF \
         slides down this surface; the vortex field leaves the surface as it is and changes \
         only the direction in which the robot crosses it.",
        clip_words(bowl_clip(&s.scene))
    )
}

fn clip_words(clip: Clip) -> String {
    match clip {
        Clip::None => "no clipping".into(),
        Clip::Percentile(p) => format!("the {p}th percentile of the grid's values"),
        Clip::Value(v) => format!("Uₜ = {v:.0}"),
    }
}

/// Spikes of the total potential stop at the attractive bowl's highest point (a corner of the
/// bounds, since U_a grows with the distance to the goal), so the bowl is never cut.
pub(super) fn bowl_clip(scene: &Scene) -> Clip {
    let b = scene.bounds;
    let corners = [
        b.min,
        b.max,
        DVec2::new(b.min.x, b.max.y),
        DVec2::new(b.max.x, b.min.y),
    ];
    let top = corners
        .iter()
        .map(|&c| field::attractive(&scene.gains, scene.goal, c).0)
        .fold(0.0, f64::max);
    if top > 0.0 {
        Clip::Value(top)
    } else {
        SPIKE_CLIP
    }
}

/// A surface figure of `grid` with the command line's view and height settings.
pub(super) fn surface<'a>(
    grid: &'a vortex_apf_model::grid::FieldGrid,
    o: &FigureOptions,
    clip: Clip,
) -> SurfaceFigure<'a> {
    let mut fig = SurfaceFigure::new(grid);
    fig.view = o.view;
    fig.heights = Heights {
        scale: o.heights,
        clip: o.clip.unwrap_or(clip),
    };
    fig
}

fn obstacles_word(scene: &Scene) -> String {
    match scene.obstacles.len() {
        1 => "obstacle".to_string(),
        n => format!("{n} obstacles"),
    }
}

//! The bridge from planning to pictures: a scene and its planner results become the renderer's
//! figure (obstacles, start, goal, paths, trap markers), the same way for `render`, the figures
//! and the viewer, so all three draw a scene identically.

use crate::grid::FieldGrid;
use crate::planner::PlanResult;
use crate::render::figure::{FieldFigure, Marker, MarkerKind, PathOverlay};
use crate::render::style::{Rgba, Scale, SERIES_COLORS};
use crate::scene::{Direction, FieldMode, Scene};

/// Each planner set-up keeps its colour in every figure, whichever others are shown with it.
pub fn plan_color(mode: FieldMode, direction: Direction) -> Rgba {
    let index = match (mode, direction) {
        (FieldMode::Conventional, _) => 0,
        (FieldMode::Vortex, Direction::Cw) => 1,
        (FieldMode::Vortex, Direction::Ccw) => 3,
        (FieldMode::Vortex, Direction::Auto) => 4,
        (FieldMode::Hybrid, _) => 2,
    };
    SERIES_COLORS[index]
}

/// "vortex (cw): reached" — the legend text of one planned path.
pub fn plan_label(result: &PlanResult) -> String {
    let name = if result.mode.has_vortex() {
        format!("{} ({})", result.mode, result.direction)
    } else {
        result.mode.to_string()
    };
    format!("{name}: {}", result.outcome.name().replace('_', " "))
}

/// The colorbar's label for a potential shown on `scale`.
pub fn potential_label(scale: Scale) -> String {
    match scale {
        Scale::Linear => "Uₜ".to_string(),
        other => format!("Uₜ ({} scale)", other.name()),
    }
}

/// A figure of `grid` with the scene drawn over it and one path (plus its trap, if any) per
/// planner result, coloured by set-up.
pub fn scene_figure<'a>(
    grid: &'a FieldGrid,
    scene: &'a Scene,
    plans: &[PlanResult],
    scale: Scale,
) -> FieldFigure<'a> {
    let mut figure = FieldFigure::new(grid);
    figure.obstacles = &scene.obstacles;
    figure.start = Some(scene.start);
    figure.goal = Some(scene.goal);
    figure.title = format!("Total potential Uₜ — scene {}", scene.name);
    figure.colorbar_label = potential_label(scale);
    for result in plans {
        figure.paths.push(PathOverlay {
            label: plan_label(result),
            points: result.path.clone(),
            color: plan_color(result.mode, result.direction),
        });
        if let Some(trap) = result.trap {
            figure.markers.push(Marker {
                position: trap.position,
                kind: MarkerKind::Trap,
                label: "trap".into(),
            });
        }
    }
    figure
}

//! The bridge from planning to pictures: a scene and its planner results become the renderer's
//! figure (obstacles, start, goal, paths, trap markers), the same way for `render`, the figures
//! and the viewer, so all three draw a scene identically.

use glam::DVec2;

use vortex_apf_model::basins::BasinMap;
use vortex_apf_model::critical;
use vortex_apf_model::field::StationaryKind;
use vortex_apf_model::grid::FieldGrid;
use vortex_apf_model::map::{Occupancy, OccupancyGrid};
use vortex_apf_model::planner::Outcome;
use vortex_apf_model::planner::{self, PlanResult};
use vortex_apf_model::scene::{Direction, FieldMode, Scene};
use vortex_apf_render::cells::CellOverlay;
use vortex_apf_render::figure::{FieldFigure, Marker, MarkerKind, PathOverlay, Raster};
use vortex_apf_render::style::{Layer, Rgba, Scale, Style, SERIES_COLORS};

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

/// The scene planned once per mode, each in the scene's direction.
pub fn plan_modes(scene: &Scene, modes: &[FieldMode]) -> Vec<PlanResult> {
    modes
        .iter()
        .map(|&mode| {
            let mut s = scene.clone();
            s.field.mode = mode;
            planner::plan(&s)
        })
        .collect()
}

/// A figure of `grid` with the scene drawn over it, one path (plus its trap, if any) per
/// planner result coloured by set-up, and — when the style shows markers — the field's saddles
/// and its minima other than the goal.
pub fn scene_figure<'a>(
    grid: &'a FieldGrid,
    scene: &'a Scene,
    plans: &[PlanResult],
    style: &Style,
) -> FieldFigure<'a> {
    let mut figure = FieldFigure::new(grid);
    figure.obstacles = &scene.obstacles;
    figure.start = Some(scene.start);
    figure.goal = Some(scene.goal);
    figure.title = format!("Total potential Uₜ — scene {}", scene.name);
    figure.colorbar_label = potential_label(style.scale);
    figure.cells = scene.map.as_ref().map(|m| map_cells(&m.bodies.grid));
    figure.map = scene.map.as_ref().map(|m| &*m.bodies);
    if style.layers.contains(Layer::Markers) {
        figure.markers.extend(critical_markers(scene, grid));
    }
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

/// Saddles and non-goal minima of the drawn field (maxima sit on point obstacles, which are
/// drawn already).
fn critical_markers(scene: &Scene, grid: &FieldGrid) -> Vec<Marker> {
    let near_goal = grid.spec.cell_size().max_element();
    critical::find(scene, grid)
        .into_iter()
        .filter_map(|p| {
            let position = DVec2::from(p.position);
            let (kind, label) = match p.kind {
                StationaryKind::Saddle => (MarkerKind::Saddle, "saddle"),
                StationaryKind::Minimum if position.distance(scene.goal) > near_goal => {
                    (MarkerKind::Minimum, "local minimum")
                }
                _ => return None,
            };
            Some(Marker {
                position,
                kind,
                label: label.into(),
            })
        })
        .collect()
}

/// A basin map of `scene` as a figure: cells coloured by outcome over the scene's bodies, start
/// and goal. `extent` gives the figure its axes (its values are not drawn).
pub fn basin_figure<'a>(
    extent: &'a FieldGrid,
    scene: &'a Scene,
    map: &BasinMap,
) -> FieldFigure<'a> {
    let mut figure = FieldFigure::new(extent);
    figure.obstacles = &scene.obstacles;
    figure.goal = Some(scene.goal);
    figure.cells = scene.map.as_ref().map(|m| map_cells(&m.bodies.grid));
    let setup = if scene.field.mode.has_vortex() {
        format!("{} ({})", scene.field.mode, scene.field.direction)
    } else {
        scene.field.mode.to_string()
    };
    figure.title = format!("Basins — {setup}");
    add_basins(&mut figure, map, scene.planner.max_iterations);
    figure
}

/// Shows `map` in place of the heatmap, with each outcome's share in the legend.
pub fn add_basins(figure: &mut FieldFigure, map: &BasinMap, max_iterations: usize) {
    figure.raster = Some(Raster {
        width: map.spec.width,
        height: map.spec.height,
        colors: basin_colors(map, max_iterations),
    });
    figure.swatches = Outcome::ALL
        .iter()
        .zip(map.shares())
        .map(|(&o, share)| {
            let [r, g, b] = outcome_color(o);
            let label = format!("{} {:.1}%", o.name().replace('_', " "), 100.0 * share);
            (
                label,
                [r as f32 / 255.0, g as f32 / 255.0, b as f32 / 255.0, 1.0],
            )
        })
        .collect();
}

/// Each outcome's colour in basin maps: colour-blind-safe hues, collisions nearly black.
pub fn outcome_color(o: Outcome) -> [u8; 3] {
    match o {
        Outcome::Reached => [0x1b, 0x9e, 0x77],
        Outcome::Trapped => [0xd9, 0x5f, 0x02],
        Outcome::Collided => [0x26, 0x26, 0x26],
        Outcome::IterationLimit => [0x75, 0x70, 0xb3],
    }
}

/// One colour per cell of `map`: the outcome's, lighter the fewer iterations the run took, so
/// the map also shows how far each start is from its end.
pub fn basin_colors(map: &BasinMap, max_iterations: usize) -> Vec<[u8; 3]> {
    map.outcomes
        .iter()
        .zip(&map.iterations)
        .map(|(&o, &n)| {
            let quick = 1.0 - (n as f64 / max_iterations.max(1) as f64).min(1.0);
            outcome_color(o).map(|c| (c as f64 + 0.45 * quick * (255.0 - c as f64)).round() as u8)
        })
        .collect()
}

/// A map's occupancy as RViz shows it: occupied cells dark, unknown grey and a little see-through,
/// free cells clear, so the field shows through everywhere a robot may go.
pub fn map_cells(grid: &OccupancyGrid) -> CellOverlay {
    let classes = grid
        .cells
        .iter()
        .map(|c| match c {
            Occupancy::Free => 0,
            Occupancy::Unknown => 1,
            Occupancy::Occupied => 2,
        })
        .collect();
    let extent = grid.extent();
    CellOverlay {
        min: extent.min,
        max: extent.max,
        width: grid.width,
        height: grid.height,
        classes,
        colors: vec![[0.55, 0.55, 0.55, 0.8], [0.08, 0.08, 0.08, 0.92]],
    }
}

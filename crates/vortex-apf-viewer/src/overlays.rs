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
use vortex_apf_model::planner::{self, CrowdPlan, PlanResult};
use vortex_apf_model::scene::{Crowd, Direction, FieldMode, Scene};
use vortex_apf_render::cells::CellOverlay;
use vortex_apf_render::figure::{
    FieldFigure, Marker, MarkerKind, OrientedBody, PathOverlay, Raster,
};
use vortex_apf_render::style::{Layer, Rgba, Scale, Style, SERIES_COLORS};

/// Each planner set-up keeps its colour in every figure, whichever others are shown with it.
pub fn plan_color(mode: FieldMode, direction: Direction) -> Rgba {
    let index = match (mode, direction) {
        (FieldMode::Conventional, _) => 0,
        (FieldMode::Vortex, Direction::Cw) => 1,
        (FieldMode::Vortex, Direction::Ccw) => 3,
        (FieldMode::Vortex, Direction::Auto) => 4,
        (FieldMode::Hybrid, _) => 2,
        (FieldMode::Harmonic, _) => 5,
        (FieldMode::GeCui, _) => 5,
        // Navigation is never drawn beside the vortex's auto direction in one figure.
        (FieldMode::Navigation, _) => 4,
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
    figure.robot_radius = scene.robot.radius;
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
            // The body is drawn a few pixels across until the robot has a radius.
            body: oriented_body(
                result,
                (scene.robot.radius > 0.0).then_some(scene.robot.radius),
            ),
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

/// A figure of `grid` (the field `view` shows: one robot's, or the world's) with every robot's
/// path of a crowd's run, each in its own colour with its body to scale, and its trap if any.
pub fn crowd_figure<'a>(
    grid: &'a FieldGrid,
    view: &'a Scene,
    (crowd, plan): (&Crowd, &CrowdPlan),
    style: &Style,
) -> FieldFigure<'a> {
    let mut figure = scene_figure(grid, view, &[], style);
    figure.title = format!(
        "Total potential Uₜ — scene {}, {} robots",
        view.name,
        plan.robots.len()
    );
    for (i, robot) in plan.robots.iter().enumerate() {
        let radius = Some(crowd.robots[i].radius);
        figure.paths.push(PathOverlay {
            label: format!("robot {i}: {}", robot.outcome.name().replace('_', " ")),
            points: robot.plan.path.clone(),
            color: SERIES_COLORS[i % SERIES_COLORS.len()],
            body: oriented_body(&robot.plan, radius),
        });
        if let Some(trap) = robot.plan.trap {
            figure.markers.push(Marker {
                position: trap.position,
                kind: MarkerKind::Trap,
                label: robot.outcome.name().replace('_', " "),
            });
        }
    }
    figure
}

/// A robot's body of `radius` (world units; `None` leaves the size to the figure) and its
/// heading at every path point, for its chevrons: a unicycle's own headings, or for a point
/// robot with a radius the way it steps. `None` for a point robot without one.
pub fn oriented_body(result: &PlanResult, radius: Option<f64>) -> Option<OrientedBody> {
    let headings = match result.timing.as_ref().and_then(|t| t.drive.as_ref()) {
        Some(drive) => drive.headings.clone(),
        None if radius.is_some() => travel_headings(&result.path),
        None => return None,
    };
    Some(OrientedBody { headings, radius })
}

/// The direction of the step out of every path point (into it, at the end); a point that does
/// not move keeps the heading before it.
fn travel_headings(path: &[DVec2]) -> Vec<f64> {
    let mut heading = 0.0;
    let mut headings: Vec<f64> = path
        .windows(2)
        .map(|w| {
            if w[1] != w[0] {
                heading = (w[1] - w[0]).to_angle();
            }
            heading
        })
        .collect();
    headings.push(heading);
    headings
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
    figure.robot_radius = scene.robot.radius;
    figure.goal = Some(scene.goal);
    figure.cells = scene.map.as_ref().map(|m| map_cells(&m.bodies.grid));
    let setup = if scene.field.mode.has_vortex() {
        format!("{} ({})", scene.field.mode, scene.field.direction)
    } else {
        scene.field.mode.to_string()
    };
    figure.title = format!("Basins — {setup}");
    add_basins(&mut figure, scene, map);
    figure
}

/// Shows `map` in place of the heatmap, with each outcome's share of the free starts in the
/// legend and, listed apart, the share of starts on blocked cells. Those are drawn in the map
/// layer's colours (over white, as the figure's background), so they read as walls, not as
/// collisions; the raster then carries the map, and the figure's map layer is taken away rather
/// than drawn over it a second time.
pub(crate) fn add_basins(figure: &mut FieldFigure, scene: &Scene, map: &BasinMap) {
    let cells = figure.cells.take();
    let blocked_colors: Vec<[u8; 3]> = match &cells {
        Some(cells) => cells.colors.iter().map(|&c| over_white(c)).collect(),
        None => Vec::new(),
    };
    // The map's class under each blocked start, found as the start was found blocked.
    let blocked_class = |k: usize| -> u8 {
        let p = map
            .spec
            .position(k as u32 % map.spec.width, k as u32 / map.spec.width);
        let grid = scene.map.as_ref().map(|m| &m.bodies.grid);
        grid.and_then(|g| g.cell_of(p).map(|(i, j)| occupancy_class(g.at(i, j))))
            .unwrap_or(0)
    };
    figure.raster = Some(Raster {
        width: map.spec.width,
        height: map.spec.height,
        colors: basin_colors(map, scene.planner.max_iterations, |k| {
            let class = (blocked_class(k) as usize).checked_sub(1);
            class
                .and_then(|c| blocked_colors.get(c).copied())
                .unwrap_or([255; 3])
        }),
    });
    // Only a solved field knows a start cannot reach the goal: the other modes' legends keep
    // their four rows.
    let solved = scene.field.mode.is_solved();
    figure.swatches = Outcome::ALL
        .iter()
        .zip(map.shares())
        .filter(|(&o, _)| solved || o != Outcome::Unreachable)
        .map(|(&o, share)| {
            let label = format!("{} {:.1}%", o.name().replace('_', " "), 100.0 * share);
            (label, opaque(outcome_color(o)))
        })
        .collect();
    figure.swatches_apart = blocked_legend(map, &blocked_colors, blocked_class);
}

/// The legend's row for the blocked starts, in the colour of the class most of them lie on
/// (unknown or occupied); none when no start is blocked.
fn blocked_legend(
    map: &BasinMap,
    colors: &[[u8; 3]],
    class_of: impl Fn(usize) -> u8,
) -> Vec<(String, Rgba)> {
    let share = map.blocked_share();
    let mut counts = vec![0usize; colors.len() + 1];
    for k in (0..map.blocked.len()).filter(|&k| map.blocked[k]) {
        counts[(class_of(k) as usize).min(colors.len())] += 1;
    }
    match (1..counts.len()).max_by_key(|&c| counts[c]) {
        Some(most) if share > 0.0 => {
            let label = format!("blocked: {:.1}% of cells", 100.0 * share);
            vec![(label, opaque(colors[most - 1]))]
        }
        _ => Vec::new(),
    }
}

/// A translucent colour as it shows over white.
fn over_white([r, g, b, a]: Rgba) -> [u8; 3] {
    [r, g, b].map(|c| ((c * a + 1.0 - a).clamp(0.0, 1.0) * 255.0).round() as u8)
}

fn opaque([r, g, b]: [u8; 3]) -> Rgba {
    [r as f32 / 255.0, g as f32 / 255.0, b as f32 / 255.0, 1.0]
}

/// Each outcome's colour in basin maps: colour-blind-safe hues, collisions nearly black.
pub(crate) fn outcome_color(o: Outcome) -> [u8; 3] {
    match o {
        Outcome::Reached => [0x1b, 0x9e, 0x77],
        Outcome::Trapped => [0xd9, 0x5f, 0x02],
        Outcome::Collided => [0x26, 0x26, 0x26],
        Outcome::IterationLimit => [0x75, 0x70, 0xb3],
        // The next hue of the same colour-blind-safe set (ColorBrewer Dark2).
        Outcome::Unreachable => [0xe7, 0x29, 0x8a],
    }
}

/// One colour per cell of `map`: the outcome's, lighter the fewer iterations the run took, so
/// the map also shows how far each start is from its end; `blocked(k)` for a blocked cell k.
pub(crate) fn basin_colors(
    map: &BasinMap,
    max_iterations: usize,
    blocked: impl Fn(usize) -> [u8; 3],
) -> Vec<[u8; 3]> {
    map.outcomes
        .iter()
        .zip(&map.iterations)
        .enumerate()
        .map(|(k, (&o, &n))| {
            if map.blocked[k] {
                return blocked(k);
            }
            let quick = 1.0 - (n as f64 / max_iterations.max(1) as f64).min(1.0);
            outcome_color(o).map(|c| (c as f64 + 0.45 * quick * (255.0 - c as f64)).round() as u8)
        })
        .collect()
}

/// A map cell's class in [`map_cells`]: 0 free (not drawn), 1 unknown, 2 occupied.
fn occupancy_class(o: Occupancy) -> u8 {
    match o {
        Occupancy::Free => 0,
        Occupancy::Unknown => 1,
        Occupancy::Occupied => 2,
    }
}

/// A map's occupancy as RViz shows it: occupied cells dark, unknown grey and a little see-through,
/// free cells clear, so the field shows through everywhere a robot may go.
pub fn map_cells(grid: &OccupancyGrid) -> CellOverlay {
    let classes = grid.cells.iter().map(|&c| occupancy_class(c)).collect();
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

#[cfg(test)]
mod tests {
    use super::*;
    use vortex_apf_model::basins::basins_cpu;

    #[test]
    fn a_point_robot_with_a_body_heads_the_way_it_steps() {
        let mut scene = Scene::load(Some("narrow-gap"), &["robot.radius=10".into()]).unwrap();
        let result = planner::plan(&scene);
        let body = oriented_body(&result, Some(10.0)).unwrap();
        assert_eq!(body.headings.len(), result.path.len());
        // narrow-gap runs along +x through its gap.
        assert!(body.headings[0].abs() < 1e-9, "{}", body.headings[0]);
        scene.robot.radius = 0.0;
        assert!(oriented_body(&planner::plan(&scene), None).is_none());
    }
    use vortex_apf_model::grid::GridSpec;

    #[test]
    fn blocked_starts_take_the_maps_colours_and_a_legend_row_of_their_own() {
        let scene = Scene::builtin("tb3-world").unwrap();
        let spec = GridSpec::new(scene.bounds, 30, 30).unwrap();
        let map = basins_cpu(&scene, spec);
        let extent = FieldGrid::zeroed(GridSpec::new(scene.bounds, 2, 2).unwrap());
        let figure = basin_figure(&extent, &scene, &map);
        let grid = &scene.map.as_ref().unwrap().bodies.grid;
        let cells = map_cells(grid);
        let raster = figure.raster.as_ref().unwrap();
        let outcomes = basin_colors(&map, scene.planner.max_iterations, |_| [255; 3]);
        let mut classes_seen = [false; 2];
        for (k, &outcome) in outcomes.iter().enumerate() {
            if !map.blocked[k] {
                assert_eq!(raster.colors[k], outcome);
                continue;
            }
            let (i, j) = grid
                .cell_of(spec.position(k as u32 % 30, k as u32 / 30))
                .unwrap();
            let class = occupancy_class(grid.at(i, j));
            assert!(class > 0, "a blocked start on a cell the map draws clear");
            classes_seen[class as usize - 1] = true;
            assert_eq!(
                raster.colors[k],
                over_white(cells.colors[class as usize - 1])
            );
        }
        assert_eq!(classes_seen, [true, true], "unknown and occupied starts");
        // The raster carries the map; the map layer is not drawn over it again.
        assert!(figure.cells.is_none());
        assert_eq!(figure.swatches.len(), 4);
        let percent = |label: &str| -> f64 {
            let number = label.rsplit(' ').find(|w| w.ends_with('%')).unwrap();
            number.trim_end_matches('%').parse().unwrap()
        };
        let total: f64 = figure.swatches.iter().map(|(l, _)| percent(l)).sum();
        assert!((total - 100.0).abs() < 0.3, "{:?}", figure.swatches);
        let [(label, _)] = &figure.swatches_apart[..] else {
            panic!("{:?}", figure.swatches_apart);
        };
        let expected = format!("{:.1}%", 100.0 * map.blocked_share());
        assert!(
            label.starts_with("blocked") && label.contains(&expected),
            "{label}"
        );
    }
}

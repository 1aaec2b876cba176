//! What one frame of the viewer shows, whoever draws it (the desktop window or the web page):
//! the grids the frame needs, and its draw list — the field figure, the outcome box and the help.

use super::input::KEYMAP;
use super::state::{animated, ViewerState};
use crate::overlays::{add_basins, plan_label, scene_figure};
use vortex_apf_model::basins::BasinMap;
use vortex_apf_model::grid::{FieldGrid, GridError, GridSpec};
use vortex_apf_model::scene::Bounds;
use vortex_apf_render::draw_list::{DrawList, MarkerShape};
use vortex_apf_render::figure::field_draw_list;
use vortex_apf_render::layout::Rect;
use vortex_apf_render::text::{Fonts, HAlign, TextItem, VAlign};
use vortex_apf_render::{RenderError, SERIES_COLORS};

/// Grid cells per window pixel: the heatmap is smooth at half resolution and costs a quarter;
/// while something is being dragged a coarser grid keeps the frame rate up, and the fine one
/// comes back on release.
const GRID_PER_PIXEL: f64 = 0.5;
const DRAG_GRID_PER_PIXEL: f64 = 0.25;
/// Basin map cells along the view's longer side: one planner run each.
const BASIN_CELLS: u32 = 160;
/// The colour of the watched file's error in the outcome box.
const NOTICE_COLOR: [f32; 4] = [0.75, 0.05, 0.05, 1.0];

/// The field grid over `view` for a window of `size` pixels (coarser while `dragging`).
pub fn field_spec(view: Bounds, size: (u32, u32), dragging: bool) -> Result<GridSpec, GridError> {
    let per_pixel = if dragging {
        DRAG_GRID_PER_PIXEL
    } else {
        GRID_PER_PIXEL
    };
    let cells = |px: u32| ((px as f64 * per_pixel) as u32).clamp(16, 1024);
    GridSpec::new(view, cells(size.0), cells(size.1))
}

/// A basin grid over the field grid's bounds with the same aspect and BASIN_CELLS on its longer side.
pub fn basin_spec(field: GridSpec) -> Result<GridSpec, GridError> {
    let longer = field.width.max(field.height) as f64;
    let side = |n: u32| ((BASIN_CELLS as f64 * n as f64 / longer).round() as u32).max(8);
    GridSpec::new(field.bounds, side(field.width), side(field.height))
}

/// The frame's draw list: the same figure as `render`, with the outcome box and the help when
/// they are shown.
pub fn draw_list(
    state: &ViewerState,
    grid: &FieldGrid,
    basins: Option<&BasinMap>,
    width: u32,
    height: u32,
) -> Result<DrawList, RenderError> {
    // A moving scene as it stands at the time shown, with its robot (or every robot of a
    // crowd) as far as it has got.
    let now = state.now();
    let scene = &*now;
    let plans = [state.plan_now()];
    let shown = state.crowd_now();
    let mut figure = match (&state.scene.crowd, &state.crowd, &shown) {
        (Some(crowd), Some(run), Some(shown)) => {
            crate::crowd::figure_now(grid, scene, (crowd, run, shown), &state.style)
        }
        _ => match &state.swarm {
            Some(swarm) => swarm.figure(grid, scene),
            None => scene_figure(grid, scene, &plans, &state.style),
        },
    };
    if let Some(map) = basins {
        add_basins(&mut figure, scene, map);
    }
    let mut list = field_draw_list(&figure, &state.style, width, height)?;
    add_crowd_goals(&mut list, state);
    if state.show_status || state.notice.is_some() {
        add_status(&mut list, state);
    }
    if state.show_help {
        add_help(&mut list);
    }
    Ok(list)
}

/// Every robot's goal but the first's (the figure draws that one), in the robot's colour,
/// where the view shows it: a goal to aim for while the robot is on its way, and to drag.
fn add_crowd_goals(list: &mut DrawList, state: &ViewerState) {
    let (Some(plot), Some(crowd)) = (list.plot, &state.scene.crowd) else {
        return;
    };
    let to_px = state.camera.transform(plot);
    let view = state.camera.view;
    for (i, robot) in crowd.robots.iter().enumerate().skip(1) {
        if view.contains(robot.goal) {
            let color = SERIES_COLORS[i % SERIES_COLORS.len()];
            list.marker(
                MarkerShape::Disc,
                to_px.map(robot.goal),
                11.0,
                color,
                [1.0; 4],
            );
        }
    }
}

/// The lines of the outcome box: the plan's outcome and metrics, or a crowd's or a swarm's
/// figures; the clock where there is one.
fn status_lines(state: &ViewerState) -> Vec<String> {
    let r = &state.plan;
    let clearance = r.clearance().map_or("–".into(), |c| format!("{c:.1}"));
    let mut lines = match (&state.crowd, &state.swarm) {
        (Some(run), _) => crate::crowd::describe(run).to_vec(),
        (None, Some(swarm)) => vec![swarm.describe()],
        (None, None) => vec![
            format!("{} in {} steps", plan_label(r), r.iterations),
            format!(
                "length {:.1}   to goal {:.1}   clearance {}   turning {:.2} rad",
                r.path_length, r.distance_to_goal, clearance, r.turning
            ),
        ],
    };
    if animated(&state.scene) {
        lines.push(state.clock.describe());
    }
    lines.push("? keys   t hide this box".to_string());
    lines
}

/// The planner's outcome and metrics, in the plot's top-left corner.
fn add_status(list: &mut DrawList, state: &ViewerState) {
    let Some(plot) = list.plot else { return };
    let mut lines = status_lines(state);
    // The watched file's error stays on screen, over the last scene that loaded, until the
    // file is fixed.
    let notice_line = lines.len();
    let notice = state.notice.as_ref();
    lines.extend(notice.map(|n| format!("not reloaded: {n}")));
    let size = 13.0;
    let fonts = Fonts::get();
    let widest = lines
        .iter()
        .map(|l| fonts.width(l, size, false))
        .fold(0.0, f32::max);
    let box_rect = Rect {
        x: plot.x + 6.0,
        y: plot.y + 6.0,
        // As wide as the longest line, within the plot, and never narrower than it was.
        w: (widest + 16.0).min(plot.w - 12.0).max(430.0),
        h: lines.len() as f32 * size * 1.35 + 10.0,
    };
    list.rect(
        box_rect,
        [1.0, 1.0, 1.0, 0.82],
        1.0,
        [0.2, 0.2, 0.2, 0.6],
        4.0,
    );
    for (i, line) in lines.iter().enumerate() {
        let mut text = TextItem::new(
            line.clone(),
            [box_rect.x + 8.0, box_rect.y + 6.0 + i as f32 * size * 1.35],
            size,
            HAlign::Left,
            VAlign::Top,
        );
        if i == notice_line {
            text.color = NOTICE_COLOR;
        }
        list.texts.push(text);
    }
}

/// The key map, in a panel over the plot.
fn add_help(list: &mut DrawList) {
    let Some(plot) = list.plot else { return };
    let size = 13.0;
    let line = size * 1.4;
    let panel = Rect {
        x: plot.x + 0.5 * plot.w - 260.0,
        y: plot.y + 0.5 * plot.h - 0.5 * line * (KEYMAP.len() as f32 + 1.0),
        w: 520.0,
        h: line * (KEYMAP.len() as f32 + 1.0),
    };
    list.rect(panel, [1.0, 1.0, 1.0, 0.92], 1.0, [0.1, 0.1, 0.1, 0.8], 6.0);
    for (i, (keys, what)) in KEYMAP.iter().enumerate() {
        let y = panel.y + 0.5 * line + i as f32 * line;
        let mut key = TextItem::new(
            *keys,
            [panel.x + 150.0, y],
            size,
            HAlign::Right,
            VAlign::Top,
        );
        key.bold = true;
        list.texts.push(key);
        list.texts.push(TextItem::new(
            *what,
            [panel.x + 165.0, y],
            size,
            HAlign::Left,
            VAlign::Top,
        ));
    }
}

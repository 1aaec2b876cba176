//! Figures 5 and 6, the scene seen from above: the vortex field's direction about one obstacle,
//! and the configuration space with the start–goal line.

use glam::DVec2;
use image::RgbaImage;

use super::{aligned_obstacle, number_obstacles, panel_of_two, plot_transform, point};
use crate::options::FigureOptions;
use crate::painter::Painter;
use crate::study::{SceneVariants, Study};
use vortex_apf_model::scene::Direction;
use vortex_apf_render::figure::FieldFigure;
use vortex_apf_render::layout::Metrics;
use vortex_apf_render::panels::side_by_side;
use vortex_apf_render::{DrawList, Layers, RenderError, Style};

pub(crate) fn vortex_direction(
    p: &Painter,
    s: &Study,
    o: &FigureOptions,
) -> Result<RgbaImage, RenderError> {
    let index = s.blocking_obstacle().ok_or_else(|| {
        RenderError::BadInput("the scene has no obstacle to show the vortex field around".into())
    })?;
    let style = Style {
        layers: Layers::parse("heatmap,arrows,obstacles,axes,colorbar,title")?,
        arrow_count: 15,
        ..Style::default()
    };
    let mut panels = Vec::new();
    for (direction, words) in [
        (Direction::Cw, "clockwise (cw)"),
        (Direction::Ccw, "counter-clockwise (ccw)"),
    ] {
        let scene = s.scene.vortex_of(index, direction);
        let grid = p.grid(&scene, o.grid)?;
        let mut fig = FieldFigure::new(&grid);
        fig.obstacles = &scene.obstacles;
        fig.robot_radius = scene.robot.radius;
        fig.title = format!("Vortex field around obstacle {}, {words}", index + 1);
        fig.colorbar_label = "Uᵣ (log scale)".into();
        panels.push(p.field(&fig, &style, panel_of_two(o.size))?);
    }
    Ok(side_by_side(&panels))
}

pub(crate) fn vortex_direction_caption(s: &Study) -> String {
    let k = s.blocking_obstacle().map_or(1, |i| i + 1);
    format!(
        "Direction of the vortex field of obstacle {k} alone: its repulsive force turned by a \
         right angle, clockwise (left) or counter-clockwise (right). The colours show the \
         repulsive potential, whose strength the vortex field keeps; only the direction changes, \
         so within ρ₀ (dashed) the field circles the obstacle instead of pushing away from it, \
         and beyond ρ₀ it is zero."
    )
}

pub(crate) fn configuration(
    p: &Painter,
    s: &Study,
    o: &FigureOptions,
) -> Result<RgbaImage, RenderError> {
    let scene = &s.scene;
    let grid = p.grid(scene, 16)?;
    let mut fig = FieldFigure::new(&grid);
    fig.obstacles = &scene.obstacles;
    fig.robot_radius = scene.robot.radius;
    fig.start = Some(scene.start);
    fig.goal = Some(scene.goal);
    fig.title = format!("Configuration space — scene {}", scene.name);
    let style = Style {
        layers: Layers::parse("obstacles,endpoints,axes,title,legend")?,
        ..Style::default()
    };
    let bounds = scene.bounds;
    p.field_with(&fig, &style, o.size, |list| {
        // Under everything else: the guide that shows the alignment.
        let to_px = plot_transform(list, bounds);
        let m = Metrics::for_size(list.width, list.height);
        let mut guide = DrawList::new(list.width, list.height);
        guide.dashed_polyline(
            &[to_px.map(scene.start), to_px.map(scene.goal)],
            m.line,
            [0.55, 0.55, 0.55, 1.0],
            4.0 * m.line + 3.0,
            3.0 * m.line + 2.0,
        );
        list.shapes.splice(0..0, guide.shapes);
        let on_guide: Vec<DVec2> = (0..=32)
            .map(|k| scene.start.lerp(scene.goal, k as f64 / 32.0))
            .collect();
        number_obstacles(list, scene, bounds, &on_guide);
    })
}

pub(crate) fn configuration_caption(s: &Study) -> String {
    let scene = &s.scene;
    let obstacles: Vec<String> = scene
        .obstacles
        .iter()
        .enumerate()
        .map(|(i, o)| format!("{} at {}", i + 1, point(o.centroid())))
        .collect();
    let aligned = match aligned_obstacle(s) {
        Some(k) => format!(" The start, obstacle {k} and the goal are aligned (grey dashes)."),
        None => String::new(),
    };
    format!(
        "The configuration space: start {} (green), goal {} (blue), obstacles {} (black) with \
         their influence distance ρ₀ dashed.{aligned}",
        point(scene.start),
        point(scene.goal),
        if obstacles.is_empty() {
            "— none".to_string()
        } else {
            obstacles.join(", ")
        }
    )
}

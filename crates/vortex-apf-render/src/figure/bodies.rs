//! What sits on a field figure's plot: the obstacles (bodies and influence rings, thinned where
//! they would be too small to read), the planned paths, and the start, goal and markers.

use super::*;

/// The paths, each in its colour over a dark halo that keeps it visible on any colormap.
/// Stacked paths are each wider than the ones after it and share one outline under them all.
pub(super) fn draw_paths(list: &mut DrawList, fig: &FieldFigure, frame: &FieldFrame) {
    let (m, to_px) = (&frame.m, &frame.to_px);
    let count = fig.paths.len();
    let drawn: Vec<(Vec<[f32; 2]>, f32, Rgba)> = fig
        .paths
        .iter()
        .enumerate()
        .map(|(i, path)| {
            let points = path.points.iter().map(|&p| to_px.map(p)).collect();
            let widen = if fig.stacked_paths {
                1.0 + 0.75 * (count - 1 - i) as f32
            } else {
                1.0
            };
            (points, 2.6 * m.line * widen, path.color)
        })
        .collect();
    // Stacked paths share one dark outline underneath, so no halo covers the bands.
    if fig.stacked_paths {
        for (points, width, _) in &drawn {
            list.polyline(points, width + 2.0 * m.line, HALO);
        }
    }
    for (points, width, color) in &drawn {
        if !fig.stacked_paths {
            list.polyline(points, width + 2.0 * m.line, HALO);
        }
        list.polyline(points, *width, *color);
    }
}

/// The markers, then the start and goal, where their layers show; after the paths, so they
/// sit on top of them.
pub(super) fn draw_points(
    list: &mut DrawList,
    fig: &FieldFigure,
    layers: Layers,
    frame: &FieldFrame,
) {
    let to_px = &frame.to_px;
    let marker_size = frame.m.font * 0.9;
    if layers.contains(Layer::Markers) {
        for marker in &fig.markers {
            let (shape, color) = marker.kind.look();
            list.marker(shape, to_px.map(marker.position), marker_size, color, INK);
        }
    }
    if layers.contains(Layer::Endpoints) {
        for (at, color) in [(fig.start, START), (fig.goal, GOAL)] {
            if let Some(p) = at {
                list.marker(
                    MarkerShape::Disc,
                    to_px.map(p),
                    marker_size * 1.15,
                    color,
                    [1.0; 4],
                );
            }
        }
    }
}

/// Each obstacle's influence boundary (ρ0) as a dashed ring, then every body over the rings:
/// points as dots, circles and polygons filled. The obstacles are a scene's, grown by the
/// robot's radius (`robot_radius`): the rings are where the robot's centre starts to feel them,
/// and the bodies are drawn as written.
pub(super) fn draw_obstacles(
    list: &mut DrawList,
    (obstacles, robot_radius): (&[Obstacle], f64),
    to_px: &WorldToPixel,
    m: &Metrics,
    ring_ink: Rgba,
) {
    let ring = [ring_ink[0], ring_ink[1], ring_ink[2], 0.85];
    let (dash, gap) = (3.0 * m.line + 3.0, 2.0 * m.line + 2.0);
    // A ring too small to hold a few dashes reads as a smudge, not a dashed circle, and
    // thousands of them are most of a dense figure's shapes: leave those out.
    let min_reach_px = MIN_RING_DASHES * (dash + gap) / std::f32::consts::TAU;
    for o in obstacles {
        let reach_px = (o.rho0 + o.extent()) as f32 * to_px.scale_x();
        if reach_px < min_reach_px {
            continue;
        }
        let outline = influence_outline(&o.shape, o.rho0);
        let points = thinned(outline.iter().map(|&p| to_px.map(p)), RING_VERTEX_PX);
        list.dashed_polyline(&points, m.line, ring, dash, gap);
    }
    let dot = point_dot_radius(obstacles.len(), &to_px.rect, m);
    // A white rim sets a dot off the heatmap; round dots a pixel or two wide it would bury.
    let rim = if dot < 2.0 { 0.0 } else { m.line };
    for o in obstacles {
        match &o.shape.as_written(robot_radius) {
            // A point has no body: a dot big enough to see.
            Shape::Point { center } => {
                list.circle(to_px.map(*center), dot, BODY, rim, [1.0, 1.0, 1.0, 0.9])
            }
            Shape::Circle { center, radius } => list.circle(
                to_px.map(*center),
                (*radius as f32 * to_px.scale_x()).max(1.0),
                BODY,
                m.line,
                [1.0, 1.0, 1.0, 0.9],
            ),
            Shape::Polygon { vertices, .. } => {
                let points: Vec<[f32; 2]> = vertices.iter().map(|&v| to_px.map(v)).collect();
                list.convex_polygon(&points, BODY);
            }
        }
    }
}

/// Influence rings whose circumference holds fewer dashes (and gaps) than this are not drawn.
pub(super) const MIN_RING_DASHES: f32 = 3.0;
/// A ring's outline keeps a vertex only this many pixels past the last one kept: a dash is
/// drawn as one segment per outline edge, and a small ring's edges are fractions of a pixel.
pub(super) const RING_VERTEX_PX: f32 = 0.75;

/// `points` without those closer than `min_px` to the last one kept; the last point always
/// stays, so a closed outline stays closed.
pub(super) fn thinned(points: impl Iterator<Item = [f32; 2]>, min_px: f32) -> Vec<[f32; 2]> {
    let mut kept: Vec<[f32; 2]> = Vec::new();
    let mut last_skipped = None;
    for p in points {
        let far = kept.last().is_none_or(|q: &[f32; 2]| {
            (p[0] - q[0]).powi(2) + (p[1] - q[1]).powi(2) >= min_px * min_px
        });
        if far {
            kept.push(p);
            last_skipped = None;
        } else {
            last_skipped = Some(p);
        }
    }
    kept.extend(last_skipped);
    kept
}

/// A point obstacle's dot: a third of the font's size, shrunk (to one pixel at least) when
/// there are so many that dots of that size would cover the plot.
pub(super) fn point_dot_radius(count: usize, plot: &Rect, m: &Metrics) -> f32 {
    let share = (plot.w * plot.h / (count.max(1) as f32 * std::f32::consts::PI)).sqrt();
    (0.5 * share).clamp(1.0, 0.3 * m.font)
}

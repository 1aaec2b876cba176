//! The force's direction over a field figure: streamlines and a lattice of arrows, kept off the
//! obstacles' bodies and a map's blocked cells.

use super::*;

/// The test every flow layer (arrows, streamlines, LIC) keeps to: outside the figure's
/// geometric bodies and off its map's blocked cells, binned at the arrows' spacing.
pub(super) fn outside_bodies<'a>(fig: &FieldFigure<'a>, style: &Style) -> flow::OutsideBodies<'a> {
    let bounds = fig.grid.spec.bounds;
    let long_side = (bounds.max - bounds.min).max_element();
    let spacing = long_side / style.arrow_count.max(2) as f64;
    flow::OutsideBodies::new(fig.obstacles, &bounds, spacing).with_map(fig.map)
}

/// The force's direction, as streamlines and as arrows where those layers show, both spaced
/// by `arrow_count` along the longer side and kept outside the bodies.
pub(super) fn draw_flow(list: &mut DrawList, fig: &FieldFigure, style: &Style, frame: &FieldFrame) {
    let bounds = fig.grid.spec.bounds;
    let long_side = (bounds.max - bounds.min).max_element();
    let bodies = outside_bodies(fig, style);
    let outside_bodies = |p: DVec2| bodies.contains(p);
    if style.layers.contains(Layer::Streamlines) {
        // Sparser than the arrows: a streamline carries more ink than an arrow.
        let separation = long_side / (0.6 * style.arrow_count.max(2) as f64);
        let lines = flow::streamlines(fig.grid, separation, outside_bodies);
        draw_streamlines(list, &lines, frame);
    }
    if style.layers.contains(Layer::Arrows) {
        let spacing = long_side / style.arrow_count.max(2) as f64;
        let lattice = flow::arrow_lattice(fig.grid, spacing, outside_bodies);
        draw_arrows(list, &lattice, spacing, frame);
    }
}

/// Streamlines (world points) as thin lines in the plot's ink, each with an arrowhead halfway
/// along.
pub(super) fn draw_streamlines(list: &mut DrawList, lines: &[Vec<DVec2>], frame: &FieldFrame) {
    let (m, to_px, ink) = (&frame.m, &frame.to_px, frame.ink_on_plot);
    let color = [ink[0], ink[1], ink[2], 0.6];
    let head = 3.0 * m.line + 4.0;
    for line in lines {
        let points: Vec<[f32; 2]> = line.iter().map(|&p| to_px.map(p)).collect();
        list.thin_polyline(&points, m.line, color);
        // An arrowhead halfway along says which way the force points.
        let mid = points.len() / 2;
        if mid >= 1 && mid + 1 < points.len() {
            let (a, b) = (points[mid - 1], points[mid + 1]);
            let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
            let len = (dx * dx + dy * dy).sqrt().max(1e-6);
            let u = [dx / len, dy / len];
            let tip = [
                points[mid][0] + u[0] * 0.5 * head,
                points[mid][1] + u[1] * 0.5 * head,
            ];
            list.arrowhead(tip, u, head, color);
        }
    }
}

/// An arrow centred on each lattice point (world position, unit direction), 0.7 of the
/// lattice's `spacing` long, in the plot's ink.
pub(super) fn draw_arrows(
    list: &mut DrawList,
    lattice: &[(DVec2, DVec2)],
    spacing: f64,
    frame: &FieldFrame,
) {
    let (m, to_px, ink) = (&frame.m, &frame.to_px, frame.ink_on_plot);
    let length = 0.7 * spacing as f32 * to_px.scale_x();
    let color = [ink[0], ink[1], ink[2], 0.7];
    let arrows: Vec<([f32; 2], [f32; 2])> = lattice
        .iter()
        .map(|&(p, d)| {
            let c = to_px.map(p);
            // World y-up to pixel y-down.
            let (dx, dy) = (d.x as f32 * 0.5 * length, -d.y as f32 * 0.5 * length);
            ([c[0] - dx, c[1] - dy], [c[0] + dx, c[1] + dy])
        })
        .collect();
    list.arrows(&arrows, m.line, 0.35 * length, color);
}

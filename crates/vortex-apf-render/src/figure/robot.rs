//! A robot that faces one way at every point of its path (a unicycle): small chevrons along the
//! path pointing where it faced, and its body at the start and the end, a ring with a line from
//! its centre along the heading. Point robots have no heading and none of this is drawn.

use super::*;

/// Heading chevrons sit about this many pixels apart along a path.
pub const TICK_SPACING_PX: f32 = 30.0;
/// A body drawn to scale is never smaller than this radius, in pixels, so it stays readable.
const MIN_BODY_PX: f32 = 4.0;

/// A robot's heading at every point of its path, and its body's size.
#[derive(Debug, Clone, PartialEq)]
pub struct OrientedBody {
    /// Radians from +x (world), one per path point.
    pub headings: Vec<f64>,
    /// The body's radius in world units; `None` draws it a few pixels across.
    pub radius: Option<f64>,
}

/// The unit pixel direction of world heading `heading` (pixel y runs down).
pub(crate) fn pixel_direction(to_px: &WorldToPixel, heading: f64) -> [f32; 2] {
    let (sx, sy) = (to_px.scale_x(), to_px.scale_y());
    let (x, y) = (heading.cos() as f32 * sx, -(heading.sin() as f32) * sy);
    let len = (x * x + y * y).sqrt().max(1e-6);
    [x / len, y / len]
}

/// How a body is drawn: its disc's fill, its rim and the heading line's colours, and the rim's
/// and the line's widths.
pub(crate) struct BodyLook {
    pub fill: Rgba,
    pub rim: Rgba,
    pub rim_width: f32,
    pub heading: Rgba,
    pub heading_width: f32,
}

/// A body of `radius` pixels centred on `at`, facing the unit pixel direction `u`: a disc with
/// a rim, and a line from the centre to the rim.
pub(crate) fn draw_body(
    list: &mut DrawList,
    at: [f32; 2],
    u: [f32; 2],
    radius: f32,
    look: &BodyLook,
) {
    list.circle(at, radius, look.fill, look.rim_width, look.rim);
    let tip = [at[0] + u[0] * radius, at[1] + u[1] * radius];
    list.segment(at, tip, look.heading_width, look.heading, true);
}

/// Every oriented path's chevrons, then its bodies at both ends, over the paths and the start
/// and goal markers.
pub(super) fn draw_robots(list: &mut DrawList, fig: &FieldFigure, frame: &FieldFrame) {
    for path in &fig.paths {
        let Some(body) = &path.body else { continue };
        let radius = body_radius_px(body, &frame.to_px, &frame.m);
        draw_heading_ticks(list, path, body, radius, frame);
        let n = path.points.len().min(body.headings.len());
        if n == 0 {
            continue;
        }
        for i in [0, n - 1] {
            let at = frame.to_px.map(path.points[i]);
            let u = pixel_direction(&frame.to_px, body.headings[i]);
            draw_outlined_body(list, at, u, radius, path.color, &frame.m);
        }
    }
}

/// The body's radius in pixels: to scale (at least [`MIN_BODY_PX`]), or three quarters of the
/// font's size when it has none.
fn body_radius_px(body: &OrientedBody, to_px: &WorldToPixel, m: &Metrics) -> f32 {
    match body.radius {
        Some(r) => (r as f32 * to_px.scale_x()).max(MIN_BODY_PX),
        None => 0.75 * m.font,
    }
}

/// A body as a ring in the path's colour and a white heading line, both over a dark halo, so
/// it reads over the start and goal markers it rings and the path under its line.
fn draw_outlined_body(
    list: &mut DrawList,
    at: [f32; 2],
    u: [f32; 2],
    radius: f32,
    color: Rgba,
    m: &Metrics,
) {
    let width = 1.8 * m.line;
    let halo = BodyLook {
        fill: [0.0; 4],
        rim: HALO,
        rim_width: width + 2.0 * m.line,
        heading: HALO,
        heading_width: width + 2.0 * m.line,
    };
    draw_body(list, at, u, radius, &halo);
    let look = BodyLook {
        rim: color,
        rim_width: width,
        heading: [1.0; 4],
        heading_width: width,
        ..halo
    };
    draw_body(list, at, u, radius, &look);
}

/// White chevrons over a dark halo, about [`TICK_SPACING_PX`] apart along the path, each at a
/// path point and pointing along the heading there; none within a body of either end.
fn draw_heading_ticks(
    list: &mut DrawList,
    path: &PathOverlay,
    body: &OrientedBody,
    radius: f32,
    frame: &FieldFrame,
) {
    let (m, to_px) = (&frame.m, &frame.to_px);
    let size = 3.0 * m.line + 4.0;
    let points: Vec<[f32; 2]> = path.points.iter().map(|&p| to_px.map(p)).collect();
    let (Some(&first), Some(&last)) = (points.first(), points.last()) else {
        return;
    };
    let clear = radius + size;
    let mut chevrons = Vec::new();
    let mut along = 0.0;
    for (i, pair) in points.windows(2).enumerate() {
        along += distance(pair[0], pair[1]);
        let p = pair[1];
        if along < TICK_SPACING_PX || distance(p, first) < clear || distance(p, last) < clear {
            continue;
        }
        let Some(&heading) = body.headings.get(i + 1) else {
            break;
        };
        chevrons.push(chevron(p, pixel_direction(to_px, heading), size));
        along = 0.0;
    }
    let width = 1.2 * m.line;
    for (color, w) in [(HALO, width + 2.0 * m.line), ([1.0; 4], width)] {
        for [left, tip, right] in &chevrons {
            list.segment(*left, *tip, w, color, true);
            list.segment(*tip, *right, w, color, true);
        }
    }
}

/// A chevron `size` pixels long centred on `at`, pointing along `u`: its left arm's end, its
/// tip and its right arm's end.
fn chevron(at: [f32; 2], u: [f32; 2], size: f32) -> [[f32; 2]; 3] {
    let half = 0.5 * size;
    let tip = [at[0] + u[0] * half, at[1] + u[1] * half];
    let back = [at[0] - u[0] * half, at[1] - u[1] * half];
    let n = [-u[1] * 0.6 * size, u[0] * 0.6 * size];
    [
        [back[0] + n[0], back[1] + n[1]],
        tip,
        [back[0] - n[0], back[1] - n[1]],
    ]
}

fn distance(a: [f32; 2], b: [f32; 2]) -> f32 {
    ((b[0] - a[0]).powi(2) + (b[1] - a[1]).powi(2)).sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::draw_list::{ShapeInstance, CIRCLE, SEGMENT};
    use vortex_apf_model::grid::GridSpec;
    use vortex_apf_model::scene::Bounds;

    /// A path straight along +x across a 100-unit square, one point a unit, facing `heading`,
    /// drawn with the paths layer alone: its shapes and the plot's pixels per unit.
    fn drawn(body: Option<OrientedBody>) -> (Vec<ShapeInstance>, f32) {
        let bounds = Bounds {
            min: DVec2::ZERO,
            max: DVec2::splat(100.0),
        };
        let grid = FieldGrid::zeroed(GridSpec::new(bounds, 4, 4).unwrap());
        let mut fig = FieldFigure::new(&grid);
        fig.paths.push(PathOverlay {
            label: "p".into(),
            points: (0..=80)
                .map(|i| DVec2::new(10.0 + i as f64, 50.0))
                .collect(),
            color: [1.0, 0.0, 0.0, 1.0],
            body,
        });
        let style = Style {
            layers: Layers::NONE.with(Layer::Paths),
            ..Style::default()
        };
        let list = field_draw_list(&fig, &style, 600, 600).unwrap();
        let scale = list.plot.unwrap().w / 100.0;
        (list.shapes, scale)
    }

    #[test]
    fn a_point_robot_is_its_line_and_a_unicycle_adds_chevrons_and_two_bodies() {
        let (line, _) = drawn(None);
        // One halo and one coloured segment per step.
        assert_eq!(line.len(), 2 * 80);
        let up = std::f64::consts::FRAC_PI_2;
        let body = OrientedBody {
            headings: vec![up; 81],
            radius: Some(3.0),
        };
        let (shapes, scale) = drawn(Some(body));
        assert_eq!(
            shapes[..line.len()],
            line[..],
            "the line is drawn as before"
        );
        let extra = &shapes[line.len()..];
        let rings: Vec<&ShapeInstance> = extra.iter().filter(|s| s.kind == CIRCLE).collect();
        assert_eq!(rings.len(), 4, "a halo and a ring at each end");
        assert!((rings[1].size[0] - 3.0 * scale).abs() < 1e-3);
        let white = |s: &&ShapeInstance| s.kind == SEGMENT && s.fill == [1.0; 4];
        let arms: Vec<&ShapeInstance> = extra.iter().filter(white).collect();
        // Two arms a chevron, then each body's heading line; every one points up (pixel y
        // falls toward the tip), whichever way the path runs.
        let (chevrons, lines) = arms.split_at(arms.len() - 2);
        assert!(chevrons.len() >= 2 * 5, "{}", chevrons.len());
        for arm in chevrons.chunks(2) {
            assert!(arm[0].p1[1] < arm[0].p0[1] && arm[1].p0[1] < arm[1].p1[1]);
        }
        for line in lines {
            assert!(line.p1[1] < line.p0[1] && (line.p1[0] - line.p0[0]).abs() < 1e-3);
        }
        let tips: Vec<f32> = chevrons.chunks(2).map(|arm| arm[0].p1[0]).collect();
        for gap in tips.windows(2).map(|w| w[1] - w[0]) {
            let spacing = TICK_SPACING_PX - 1e-3..TICK_SPACING_PX + scale + 1e-3;
            assert!(spacing.contains(&gap), "{gap}");
        }
    }
}

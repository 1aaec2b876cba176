//! Frames of an animation as draw lists: a still backdrop (a field figure drawn once, shown as a
//! raster of its own pixels) with what moves drawn over it each frame — markers with fading
//! trails, tracer dots, and a legend of the markers' current text. Drawing only the moving parts
//! per frame keeps a LIC backdrop's cost to one pass for the whole animation.

use glam::DVec2;
use image::RgbaImage;

use super::draw_list::{CellWindow, DrawList, HeatCells, HeatQuad, HeatmapLayer, MarkerShape};
use super::figure::{
    draw_body, draw_legend, pixel_direction, BodyLook, LegendEntry, MarkerKind, INK,
};
use super::layout::{Metrics, Rect, WorldToPixel};
use super::style::{Colormap, Rgba};

/// The still part of every frame.
pub struct Backdrop {
    /// Its pixels, as a raster with row 0 at the bottom (the heatmap pass's order).
    cells: Vec<[u8; 3]>,
    width: u32,
    height: u32,
    /// Where the world lies on it.
    pub to_px: WorldToPixel,
    /// Pixels the legend should not cover (the whole paths, so it does not jump about).
    pub occupied: Vec<[f32; 2]>,
    /// Whether frames carry a legend.
    pub legend: bool,
}

impl Backdrop {
    /// `image` (a figure drawn without what moves) as every frame's background.
    pub fn new(image: &RgbaImage, to_px: WorldToPixel, legend: bool) -> Backdrop {
        let (width, height) = image.dimensions();
        let cells = image
            .rows()
            .rev()
            .flat_map(|row| row.map(|p| [p.0[0], p.0[1], p.0[2]]))
            .collect();
        Backdrop {
            cells,
            width,
            height,
            to_px,
            occupied: Vec::new(),
            legend,
        }
    }
}

/// A moving marker: a robot.
#[derive(Debug, Clone, PartialEq)]
pub struct Mover {
    /// Its legend text for this frame.
    pub label: String,
    pub color: Rgba,
    pub position: DVec2,
    /// Where it has been lately, oldest first, ending at `position`; drawn fading out.
    pub trail: Vec<DVec2>,
    /// Stuck for good: a trap marker is drawn on it.
    pub trapped: bool,
    /// Where it faces (radians from +x), for a robot with a heading (a unicycle): drawn as a
    /// body with a line along the heading instead of a dot.
    pub heading: Option<f64>,
    /// Its body's radius in world units, drawn to scale when larger than the dot.
    pub radius: Option<f64>,
}

/// What moves in one frame.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Motion {
    pub movers: Vec<Mover>,
    /// Each tracer's recent positions, oldest first.
    pub tracers: Vec<Vec<DVec2>>,
}

/// The draw list of one frame: the backdrop, then tracers, trails, markers and the legend.
pub fn motion_draw_list(backdrop: &Backdrop, motion: &Motion) -> DrawList {
    let (w, h) = (backdrop.width, backdrop.height);
    let mut list = DrawList::new(w, h);
    list.heatmap = Some(HeatmapLayer {
        width: w,
        height: h,
        window: CellWindow::whole(w, h),
        cells: HeatCells::Colors(backdrop.cells.clone()),
        colormap: Colormap::Viridis,
        low: 0.0,
        high: 1.0,
        fill: true,
        contours: None,
    });
    list.heat_quads.push(HeatQuad::field(Rect {
        x: 0.0,
        y: 0.0,
        w: w as f32,
        h: h as f32,
    }));
    list.plot = Some(backdrop.to_px.rect);
    let m = Metrics::for_size(w, h);
    let to_px = &backdrop.to_px;
    draw_tracers(&mut list, &motion.tracers, to_px, &m);
    for mover in &motion.movers {
        draw_mover(&mut list, mover, to_px, &m);
    }
    if backdrop.legend {
        let mut entries: Vec<LegendEntry> = motion
            .movers
            .iter()
            .map(|r| LegendEntry::marker(&r.label, MarkerShape::Disc, r.color, [1.0; 4]))
            .collect();
        if motion.movers.iter().any(|r| r.trapped) {
            let (shape, color) = MarkerKind::Trap.look();
            entries.push(LegendEntry::marker("trap", shape, color, INK));
        }
        draw_legend(&mut list, &entries, &to_px.rect, &m, &backdrop.occupied);
    }
    list
}

/// The robot's size: a little larger than a figure's start and goal markers.
pub(crate) fn mover_size(m: &Metrics) -> f32 {
    1.25 * m.font
}

/// A mover's trail colour: its own, lightened, so the trail reads as its wake and the mover
/// stays the one thing in its exact colour (which finds it in a frame).
pub fn trail_color(color: Rgba) -> Rgba {
    let light = |c: f32| ((c + 0.35 * (1.0 - c)) * 255.0).round() / 255.0;
    [light(color[0]), light(color[1]), light(color[2]), 1.0]
}

/// A trail tapering away behind the mover, the mover as a white-rimmed disc (with a line along
/// its heading when it has one), and a trap marker on it when it is stuck. The trail thins
/// rather than fades: opaque, its colour is one a GIF's palette can hold exactly.
fn draw_mover(list: &mut DrawList, mover: &Mover, to_px: &WorldToPixel, m: &Metrics) {
    let points: Vec<[f32; 2]> = mover.trail.iter().map(|&p| to_px.map(p)).collect();
    let n = points.len().saturating_sub(1).max(1) as f32;
    let wake = trail_color(mover.color);
    for (i, seg) in points.windows(2).enumerate() {
        let taper = (i + 1) as f32 / n;
        list.segment(seg[0], seg[1], 3.2 * m.line * taper, wake, true);
    }
    let at = to_px.map(mover.position);
    match mover.heading {
        Some(heading) => draw_oriented(list, mover, heading, to_px, m),
        None => list.marker(MarkerShape::Disc, at, mover_size(m), mover.color, [1.0; 4]),
    }
    if mover.trapped {
        let (shape, color) = MarkerKind::Trap.look();
        list.marker(shape, at, 0.9 * m.font, color, INK);
    }
}

/// A robot with a heading: a disc in its colour with a white rim, as the dot is drawn, at least
/// the dot's size, and a white line from its centre to the rim along the heading.
fn draw_oriented(
    list: &mut DrawList,
    mover: &Mover,
    heading: f64,
    to_px: &WorldToPixel,
    m: &Metrics,
) {
    let dot = 0.5 * mover_size(m);
    let radius = mover
        .radius
        .map_or(dot, |r| (r as f32 * to_px.scale_x()).max(dot));
    let look = BodyLook {
        fill: mover.color,
        rim: [1.0; 4],
        rim_width: (mover_size(m) / 9.0).max(1.0),
        heading: [1.0; 4],
        heading_width: 1.6 * m.line,
    };
    let u = pixel_direction(to_px, heading);
    draw_body(list, to_px.map(mover.position), u, radius, &look);
}

/// Each tracer as a small white dot with a short fading tail: every tail first, then every
/// dot, so the shape pass draws two runs of one kind instead of two per tracer.
fn draw_tracers(list: &mut DrawList, tracers: &[Vec<DVec2>], to_px: &WorldToPixel, m: &Metrics) {
    for tail in tracers {
        let points: Vec<[f32; 2]> = tail.iter().map(|&p| to_px.map(p)).collect();
        let n = points.len().saturating_sub(1).max(1) as f32;
        for (i, seg) in points.windows(2).enumerate() {
            let fade = (i + 1) as f32 / n;
            list.segment(
                seg[0],
                seg[1],
                1.4 * m.line,
                [1.0, 1.0, 1.0, 0.6 * fade],
                false,
            );
        }
    }
    for head in tracers.iter().filter_map(|tail| tail.last()) {
        list.circle(
            to_px.map(*head),
            1.3 * m.line + 0.6,
            [1.0; 4],
            0.0,
            [0.0; 4],
        );
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::draw_list::{CIRCLE, SEGMENT};

    fn frame(heading: Option<f64>) -> DrawList {
        let image = RgbaImage::new(200, 200);
        let to_px = WorldToPixel {
            world_min: DVec2::ZERO,
            world_max: DVec2::splat(10.0),
            rect: Rect {
                x: 0.0,
                y: 0.0,
                w: 200.0,
                h: 200.0,
            },
        };
        let mover = Mover {
            label: "r".into(),
            color: [1.0, 0.0, 0.0, 1.0],
            position: DVec2::splat(5.0),
            trail: Vec::new(),
            trapped: false,
            heading,
            radius: None,
        };
        let motion = Motion {
            movers: vec![mover],
            tracers: Vec::new(),
        };
        motion_draw_list(&Backdrop::new(&image, to_px, false), &motion)
    }

    #[test]
    fn a_robot_with_a_heading_is_a_disc_with_a_line_along_it() {
        let dot = frame(None).shapes;
        assert_eq!(dot.len(), 1);
        let body = frame(Some(std::f64::consts::PI)).shapes;
        let [disc, line] = &body[..] else {
            panic!("{body:?}")
        };
        assert_eq!((disc.kind, disc.fill), (CIRCLE, dot[0].fill));
        assert_eq!(disc.size[0], dot[0].size[0], "as large as the dot");
        // Facing −x: from the centre (100, 100) to the rim on the left.
        assert_eq!((line.kind, line.p0), (SEGMENT, [100.0, 100.0]));
        assert!(
            (line.p1[0] - (100.0 - disc.size[0])).abs() < 1e-3 && (line.p1[1] - 100.0).abs() < 1e-3
        );
    }
}

//! The box around a surface: three grey panes behind it (the floor and the two walls facing the
//! camera), grid lines at the ticks, and the tick labels and axis names along the edges nearest
//! the viewer.

use glam::{DVec2, Vec3};

use super::super::draw_list::DrawList;
use super::super::figure::INK;
use super::super::layout::{linear_ticks, scale_ticks, Metrics, Tick};
use super::super::style::Rgba;
use super::super::text::{Fonts, HAlign, TextItem, VAlign};
use super::camera::Projection;
use super::mesh::line;
use super::pass::{LineInstance, MeshVertex};
use super::SurfaceBox;

const FLOOR: Rgba = [0.925, 0.925, 0.925, 1.0];
const WALL: Rgba = [0.955, 0.955, 0.955, 1.0];
const GRID: Rgba = [0.80, 0.80, 0.80, 1.0];
const EDGE: Rgba = [0.50, 0.50, 0.50, 1.0];
/// The floor sits this far (box units) below the surface's lowest point, so they never fight.
const FLOOR_GAP: f32 = 0.012;
/// Depth pull of lines drawn on a pane.
const PANE_LINE_LIFT: f32 = 2e-4;
/// Ticks along each axis, roughly.
const TICKS: usize = 5;

pub(super) struct AxesBox {
    half: Vec3,
    /// The box's sides away from the camera (x = back_x and y = back_y are the walls).
    back_x: f32,
    back_y: f32,
    floor: f32,
    top: f32,
    /// Tick positions in box units, with their labels.
    x_ticks: Vec<(f32, String)>,
    y_ticks: Vec<(f32, String)>,
    z_ticks: Vec<(f32, String)>,
}

impl AxesBox {
    pub(super) fn new(sbox: &SurfaceBox, eye: Vec3) -> AxesBox {
        let half = sbox.half;
        let (min, max) = (sbox.world_min, sbox.world_min + sbox.world_size);
        let in_box = |ticks: Vec<Tick>, to_box: &dyn Fn(f64) -> f32| {
            ticks
                .into_iter()
                .map(|t| (to_box(t.at), t.label))
                .collect::<Vec<_>>()
        };
        let top = 2.0 * half.z;
        AxesBox {
            half,
            back_x: if eye.x > 0.0 { -half.x } else { half.x },
            back_y: if eye.y > 0.0 { -half.y } else { half.y },
            floor: -FLOOR_GAP,
            top,
            x_ticks: in_box(linear_ticks(min.x, max.x, TICKS), &|x| {
                sbox.point(DVec2::new(x, min.y), 0.0).x
            }),
            y_ticks: in_box(linear_ticks(min.y, max.y, TICKS), &|y| {
                sbox.point(DVec2::new(min.x, y), 0.0).y
            }),
            // A label at the floor would sit on the floor axis' first label.
            z_ticks: in_box(
                scale_ticks(&sbox.scale, sbox.low, sbox.high, TICKS + 1),
                &|s| sbox.fraction_of_scaled(s) * top,
            )
            .into_iter()
            .filter(|(z, _)| *z > 0.04 * top)
            .collect(),
        }
    }

    /// Adds the panes to the mesh and returns their grid lines and outlines.
    pub(super) fn panes(
        &self,
        vertices: &mut Vec<MeshVertex>,
        indices: &mut Vec<u32>,
        m: &Metrics,
    ) -> Vec<LineInstance> {
        let Vec3 { x: hx, y: hy, .. } = self.half;
        let (bx, by, z0, z1) = (self.back_x, self.back_y, self.floor, self.top);
        let floor = [
            Vec3::new(-hx, -hy, z0),
            Vec3::new(hx, -hy, z0),
            Vec3::new(hx, hy, z0),
            Vec3::new(-hx, hy, z0),
        ];
        let x_wall = [
            Vec3::new(bx, -hy, z0),
            Vec3::new(bx, hy, z0),
            Vec3::new(bx, hy, z1),
            Vec3::new(bx, -hy, z1),
        ];
        let y_wall = [
            Vec3::new(-hx, by, z0),
            Vec3::new(hx, by, z0),
            Vec3::new(hx, by, z1),
            Vec3::new(-hx, by, z1),
        ];
        let mut lines = Vec::new();
        for (corners, color) in [(floor, FLOOR), (x_wall, WALL), (y_wall, WALL)] {
            push_quad(vertices, indices, corners, color);
            for k in 0..4 {
                lines.push(line(
                    corners[k],
                    corners[(k + 1) % 4],
                    EDGE,
                    m.line,
                    PANE_LINE_LIFT,
                ));
            }
        }
        let grid = |a: Vec3, b: Vec3| line(a, b, GRID, m.line, PANE_LINE_LIFT);
        for &(x, _) in &self.x_ticks {
            lines.push(grid(Vec3::new(x, -hy, z0), Vec3::new(x, hy, z0)));
            lines.push(grid(Vec3::new(x, by, z0), Vec3::new(x, by, z1)));
        }
        for &(y, _) in &self.y_ticks {
            lines.push(grid(Vec3::new(-hx, y, z0), Vec3::new(hx, y, z0)));
            lines.push(grid(Vec3::new(bx, y, z0), Vec3::new(bx, y, z1)));
        }
        for &(z, _) in &self.z_ticks {
            lines.push(grid(Vec3::new(bx, -hy, z), Vec3::new(bx, hy, z)));
            lines.push(grid(Vec3::new(-hx, by, z), Vec3::new(hx, by, z)));
        }
        lines
    }

    /// Tick marks, tick labels and axis names: x and y along the floor's front edges, the
    /// potential up the vertical edge on the picture's left.
    pub(super) fn label(
        &self,
        list: &mut DrawList,
        projection: &Projection,
        m: &Metrics,
        z_label: &str,
    ) {
        let (front_x, front_y) = (-self.back_x, -self.back_y);
        let z0 = self.floor;
        // x along the front y edge, pointing away from the box in y; y likewise.
        let x_axis = EdgeAxis {
            at: &|x| Vec3::new(x, front_y, z0),
            outward: Vec3::new(0.0, front_y.signum(), 0.0),
            ticks: &self.x_ticks,
            name: "x",
        };
        let y_axis = EdgeAxis {
            at: &|y| Vec3::new(front_x, y, z0),
            outward: Vec3::new(front_x.signum(), 0.0, 0.0),
            ticks: &self.y_ticks,
            name: "y",
        };
        for axis in [x_axis, y_axis] {
            axis.draw(list, projection, m);
        }

        // Of the two vertical edges on the box's outline, the one further left.
        let candidates = [
            Vec3::new(front_x, self.back_y, z0),
            Vec3::new(self.back_x, front_y, z0),
        ];
        let edge = if projection.to_px(candidates[0])[0] <= projection.to_px(candidates[1])[0] {
            candidates[0]
        } else {
            candidates[1]
        };
        let fonts = Fonts::get();
        let gap = m.tick_length + 0.6 * m.pad;
        let mut widest = 0.0f32;
        for (z, label) in &self.z_ticks {
            let p = projection.to_px(Vec3::new(edge.x, edge.y, *z));
            list.segment(p, [p[0] - m.tick_length, p[1]], m.line, INK, false);
            list.texts.push(TextItem::new(
                label,
                [p[0] - gap, p[1]],
                m.font,
                HAlign::Right,
                VAlign::Middle,
            ));
            widest = widest.max(fonts.width(label, m.font, false));
        }
        let mid = projection.to_px(Vec3::new(edge.x, edge.y, 0.5 * (z0 + self.top)));
        let mut name = TextItem::new(
            z_label,
            [mid[0] - gap - widest - 0.6 * m.font, mid[1]],
            m.font,
            HAlign::Center,
            VAlign::Baseline,
        );
        name.vertical = true;
        list.texts.push(name);
    }
}

/// An axis along one floor edge: where a tick sits, which way is out of the box.
struct EdgeAxis<'a> {
    at: &'a dyn Fn(f32) -> Vec3,
    outward: Vec3,
    ticks: &'a [(f32, String)],
    name: &'a str,
}

impl EdgeAxis<'_> {
    fn draw(&self, list: &mut DrawList, projection: &Projection, m: &Metrics) {
        let fonts = Fonts::get();
        // The outward direction on the picture, from the middle of the edge.
        let base = (self.at)(0.0);
        let [ax, ay] = projection.to_px(base);
        let [bx, by] = projection.to_px(base + self.outward * 0.1);
        let (dx, dy) = (bx - ax, by - ay);
        let length = (dx * dx + dy * dy).sqrt().max(1e-6);
        let d = [dx / length, dy / length];
        let h_align = if d[0] > 0.35 {
            HAlign::Left
        } else if d[0] < -0.35 {
            HAlign::Right
        } else {
            HAlign::Center
        };
        let v_align = if d[1] > 0.35 {
            VAlign::Top
        } else if d[1] < -0.35 {
            VAlign::Baseline
        } else {
            VAlign::Middle
        };
        let gap = m.tick_length + 0.6 * m.pad;
        let mut extent = 0.0f32;
        for (t, label) in self.ticks {
            let p = projection.to_px((self.at)(*t));
            let tip = [p[0] + d[0] * m.tick_length, p[1] + d[1] * m.tick_length];
            list.segment(p, tip, m.line, INK, false);
            list.texts.push(TextItem::new(
                label,
                [p[0] + d[0] * gap, p[1] + d[1] * gap],
                m.font,
                h_align,
                v_align,
            ));
            let w = fonts.width(label, m.font, false);
            extent = extent.max(w * d[0].abs() + fonts.cap_height(m.font) * d[1].abs());
        }
        let out = gap + extent + 1.2 * m.font;
        list.texts.push(TextItem::new(
            self.name,
            [ax + d[0] * out, ay + d[1] * out],
            m.font,
            HAlign::Center,
            VAlign::Middle,
        ));
    }
}

fn push_quad(vertices: &mut Vec<MeshVertex>, indices: &mut Vec<u32>, c: [Vec3; 4], color: Rgba) {
    let k = vertices.len() as u32;
    for p in c {
        vertices.push(MeshVertex {
            position: p.to_array(),
            normal: Vec3::Z.to_array(),
            lit: 0.0,
            color,
        });
    }
    indices.extend_from_slice(&[k, k + 1, k + 2, k, k + 2, k + 3]);
}

//! A frame as plain data, in figure pixels (y down): the heatmap, images of cells, a list of
//! anti-aliased shapes and a list of strings. Figures build one; the GPU passes draw it, to a texture or a window.

use bytemuck::{Pod, Zeroable};

use super::layout::Rect;
use super::lic::LicLayer;
use super::style::{Colormap, Rgba};
use super::text::TextItem;

/// Shape kinds, as `kind` in shaders/shapes.wgsl.
pub const SEGMENT: u32 = 0;
pub const CIRCLE: u32 = 1;
pub const TRIANGLE: u32 = 2;
pub const RECT: u32 = 3;

/// Segment flag: round caps (opaque polylines join seamlessly); without it, butt ends (translucent
/// polylines do not darken where consecutive segments would overlap).
pub const ROUND_CAPS: u32 = 1;

/// One anti-aliased primitive. Mirrors `Shape` in shaders/shapes.wgsl.
/// - segment: `p0`→`p1`, half-width `size[0]`, colour `fill`;
/// - circle: centre `p0`, radius `size[0]`, outline width `size[1]` in `stroke`;
/// - triangle: `p0 p1 p2`; bit i of `flags` anti-aliases edge i (p_i→p_i+1), so the inner edges
///   of a fan stay seamless;
/// - rect: corners `p0` (min) and `p1` (max), outline width `size[0]`, corner radius `size[1]`.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Pod, Zeroable)]
pub struct ShapeInstance {
    pub p0: [f32; 2],
    pub p1: [f32; 2],
    pub p2: [f32; 2],
    pub size: [f32; 2],
    pub kind: u32,
    pub flags: u32,
    pub fill: Rgba,
    pub stroke: Rgba,
}

const CLEAR: Rgba = [0.0; 4];

impl ShapeInstance {
    fn new(kind: u32) -> ShapeInstance {
        ShapeInstance {
            p0: [0.0; 2],
            p1: [0.0; 2],
            p2: [0.0; 2],
            size: [0.0; 2],
            kind,
            flags: 0,
            fill: CLEAR,
            stroke: CLEAR,
        }
    }
}

/// A field to colour over a W×H grid of cells (row 0 at world ymin). `cells` hold the cells of
/// `window` only: all of them for a figure drawn at once, or just those a tile shows when the
/// grid is too large to hold (see `render::streamed`).
#[derive(Debug, Clone, PartialEq)]
pub struct HeatmapLayer {
    pub width: u32,
    pub height: u32,
    pub window: CellWindow,
    pub cells: HeatCells,
    pub colormap: Colormap,
    /// Scaled values at the colormap's two ends.
    pub low: f32,
    pub high: f32,
    /// Whether the colours are drawn (off: contours alone over the background).
    pub fill: bool,
    pub contours: Option<ContourStyle>,
}

/// What a heatmap's cells hold, row-major.
#[derive(Debug, Clone, PartialEq)]
pub enum HeatCells {
    /// Values on the figure's scale, interpolated between cell centres and coloured through the
    /// colormap.
    Values(Vec<f32>),
    /// Opaque colours drawn cell by cell without interpolation: categorical maps such as basins.
    Colors(Vec<[u8; 3]>),
}

impl HeatCells {
    pub fn len(&self) -> usize {
        match self {
            HeatCells::Values(v) => v.len(),
            HeatCells::Colors(c) => c.len(),
        }
    }

    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
}

/// A rectangle of grid cells: columns `origin[0]..origin[0] + size[0]`, rows likewise.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct CellWindow {
    pub origin: [u32; 2],
    pub size: [u32; 2],
}

impl CellWindow {
    /// Every cell of a `width`×`height` grid.
    pub fn whole(width: u32, height: u32) -> CellWindow {
        CellWindow {
            origin: [0, 0],
            size: [width, height],
        }
    }

    pub fn cells(&self) -> usize {
        self.size[0] as usize * self.size[1] as usize
    }
}

/// Iso-lines at `first + k·spacing` (scaled values).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContourStyle {
    pub first: f32,
    pub spacing: f32,
    pub width: f32,
    pub color: Rgba,
}

/// A rectangle the heatmap pass fills: with the field, or with the colorbar's gradient (low at
/// the bottom). Mirrors `HeatQuad` in shaders/heatmap.wgsl.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Pod, Zeroable)]
pub struct HeatQuad {
    pub min: [f32; 2],
    pub max: [f32; 2],
    pub is_colorbar: u32,
    pub _pad: u32,
}

impl HeatQuad {
    pub fn field(r: Rect) -> HeatQuad {
        HeatQuad {
            min: [r.x, r.y],
            max: [r.right(), r.bottom()],
            is_colorbar: 0,
            _pad: 0,
        }
    }
    pub fn colorbar(r: Rect) -> HeatQuad {
        HeatQuad {
            min: [r.x, r.y],
            max: [r.right(), r.bottom()],
            is_colorbar: 1,
            _pad: 0,
        }
    }
}

/// An RGBA8 picture laid over a pixel rectangle and drawn with nearest sampling, one texel per
/// cell: a map's occupancy. Drawn as one quad, so the cells meet without seams at any scale,
/// which anti-aliased rectangles side by side cannot do (their shared edges are blended twice).
#[derive(Debug, Clone, PartialEq)]
pub struct ImageLayer {
    pub width: u32,
    pub height: u32,
    /// Straight-alpha sRGB texels, row-major with row 0 at the top (as in an image file).
    pub texels: Vec<[u8; 4]>,
    /// Where the whole picture lies in figure pixels; it may reach past `clip`.
    pub rect: Rect,
    /// The part of the figure it may cover (a plot).
    pub clip: Rect,
}

/// Everything one frame draws, back to front: background, heatmap quads, the LIC texture,
/// images, shapes, text.
#[derive(Debug, Clone, PartialEq)]
pub struct DrawList {
    pub width: u32,
    pub height: u32,
    pub background: Rgba,
    pub heatmap: Option<HeatmapLayer>,
    pub heat_quads: Vec<HeatQuad>,
    pub lic: Option<LicLayer>,
    pub images: Vec<ImageLayer>,
    pub shapes: Vec<ShapeInstance>,
    pub texts: Vec<TextItem>,
    /// Where a field figure's plot sits, so a viewer can map pointer pixels back to the world.
    pub plot: Option<Rect>,
}

impl DrawList {
    pub fn new(width: u32, height: u32) -> DrawList {
        DrawList {
            width,
            height,
            background: [1.0; 4],
            heatmap: None,
            heat_quads: Vec::new(),
            lic: None,
            images: Vec::new(),
            shapes: Vec::new(),
            texts: Vec::new(),
            plot: None,
        }
    }

    pub fn segment(&mut self, a: [f32; 2], b: [f32; 2], width: f32, color: Rgba, round: bool) {
        let mut s = ShapeInstance::new(SEGMENT);
        s.p0 = a;
        s.p1 = b;
        s.size = [0.5 * width, 0.0];
        s.flags = if round { ROUND_CAPS } else { 0 };
        s.fill = color;
        self.shapes.push(s);
    }

    /// Round-capped segments through `points` (for opaque colours).
    pub fn polyline(&mut self, points: &[[f32; 2]], width: f32, color: Rgba) {
        for w in points.windows(2) {
            self.segment(w[0], w[1], width, color, true);
        }
    }

    /// Butt-ended segments (for translucent colours, which would darken at round joins).
    pub fn thin_polyline(&mut self, points: &[[f32; 2]], width: f32, color: Rgba) {
        for w in points.windows(2) {
            self.segment(w[0], w[1], width, color, false);
        }
    }

    /// A dashed polyline: `dash` pixels drawn, `gap` pixels skipped, measured along its length.
    pub fn dashed_polyline(
        &mut self,
        points: &[[f32; 2]],
        width: f32,
        color: Rgba,
        dash: f32,
        gap: f32,
    ) {
        let period = dash + gap;
        let mut along = 0.0f32;
        for w in points.windows(2) {
            let (a, b) = (w[0], w[1]);
            let length = ((b[0] - a[0]).powi(2) + (b[1] - a[1]).powi(2)).sqrt();
            let lerp = |t: f32| [a[0] + (b[0] - a[0]) * t, a[1] + (b[1] - a[1]) * t];
            let mut start = 0.0;
            while start < length {
                let phase = (along + start) % period;
                // Leftovers of a dash or gap thinner than rounding are skipped: in f32 they
                // may not move `start` at all, which would loop for ever.
                const HAIR: f32 = 1e-3;
                if phase < dash - HAIR {
                    let end = (start + dash - phase).min(length);
                    self.segment(
                        lerp(start / length),
                        lerp(end / length),
                        width,
                        color,
                        false,
                    );
                    start = end;
                } else {
                    start += (period - phase).max(HAIR);
                }
            }
            along += length;
        }
    }

    pub fn circle(
        &mut self,
        center: [f32; 2],
        radius: f32,
        fill: Rgba,
        outline: f32,
        stroke: Rgba,
    ) {
        let mut s = ShapeInstance::new(CIRCLE);
        s.p0 = center;
        s.size = [radius, outline];
        s.fill = fill;
        s.stroke = stroke;
        self.shapes.push(s);
    }

    pub fn triangle(&mut self, p: [[f32; 2]; 3], color: Rgba, aa_edges: u32) {
        let mut s = ShapeInstance::new(TRIANGLE);
        (s.p0, s.p1, s.p2) = (p[0], p[1], p[2]);
        s.flags = aa_edges;
        s.fill = color;
        self.shapes.push(s);
    }

    /// A filled convex polygon as a triangle fan, anti-aliased on its outline only.
    pub fn convex_polygon(&mut self, vertices: &[[f32; 2]], color: Rgba) {
        let n = vertices.len();
        for i in 1..n.saturating_sub(1) {
            let mut edges = 0b010;
            if i == 1 {
                edges |= 0b001;
            }
            if i + 1 == n - 1 {
                edges |= 0b100;
            }
            self.triangle([vertices[0], vertices[i], vertices[i + 1]], color, edges);
        }
    }

    pub fn rect(&mut self, r: Rect, fill: Rgba, outline: f32, stroke: Rgba, radius: f32) {
        let mut s = ShapeInstance::new(RECT);
        s.p0 = [r.x, r.y];
        s.p1 = [r.right(), r.bottom()];
        s.size = [outline, radius];
        s.fill = fill;
        s.stroke = stroke;
        self.shapes.push(s);
    }

    /// The outline of `r`, `width` wide inside its edges, in an opaque `color`: four bands, so
    /// that only the outline's pixels are shaded, not the whole rectangle (a plot's frame would
    /// otherwise cost a software rasteriser a full pass over the plot). The bands overlap at the
    /// corners, which an opaque colour hides.
    pub fn frame(&mut self, r: Rect, width: f32, color: Rgba) {
        let w = width.min(0.5 * r.w).min(0.5 * r.h);
        let bands = [
            Rect { h: w, ..r },
            Rect {
                y: r.bottom() - w,
                h: w,
                ..r
            },
            Rect { w, ..r },
            Rect {
                x: r.right() - w,
                w,
                ..r
            },
        ];
        for band in bands {
            self.rect(band, color, 0.0, CLEAR, 0.0);
        }
    }

    /// An arrow from `tail` to `head` with a triangular head `head_length` long.
    pub fn arrow(
        &mut self,
        tail: [f32; 2],
        head: [f32; 2],
        width: f32,
        head_length: f32,
        color: Rgba,
    ) {
        self.arrows(&[(tail, head)], width, head_length, color);
    }

    /// Arrows from each `tail` to its `head`, as [`DrawList::arrow`] draws one: every shaft, then
    /// every head, so the renderer draws each kind in one run (arrows do not overlap each other).
    pub fn arrows(
        &mut self,
        arrows: &[([f32; 2], [f32; 2])],
        width: f32,
        head_length: f32,
        color: Rgba,
    ) {
        let mut heads = Vec::with_capacity(arrows.len());
        for &(tail, head) in arrows {
            let (dx, dy) = (head[0] - tail[0], head[1] - tail[1]);
            let length = (dx * dx + dy * dy).sqrt();
            if length <= f32::EPSILON {
                continue;
            }
            let (ux, uy) = (dx / length, dy / length);
            let head_length = head_length.min(length);
            // The shaft runs half a pixel under the head so no gap opens between them.
            let base = [
                head[0] - ux * (head_length - 0.5),
                head[1] - uy * (head_length - 0.5),
            ];
            self.segment(tail, base, width, color, false);
            heads.push((head, [ux, uy], head_length));
        }
        for (tip, direction, length) in heads {
            self.arrowhead(tip, direction, length, color);
        }
    }

    /// A triangular head with its tip at `tip`, pointing along the unit vector `direction`.
    pub fn arrowhead(&mut self, tip: [f32; 2], direction: [f32; 2], length: f32, color: Rgba) {
        let [ux, uy] = direction;
        let base = [tip[0] - ux * length, tip[1] - uy * length];
        let half = 0.45 * length;
        let left = [base[0] - uy * half, base[1] + ux * half];
        let right = [base[0] + uy * half, base[1] - ux * half];
        self.triangle([tip, left, right], color, 0b111);
    }

    /// A marker of `kind` centred on `at`, `size` pixels across, outlined in `ink`.
    pub fn marker(&mut self, kind: MarkerShape, at: [f32; 2], size: f32, color: Rgba, ink: Rgba) {
        let r = 0.5 * size;
        let outline = (size / 9.0).max(1.0);
        match kind {
            MarkerShape::Disc => self.circle(at, r, color, outline, ink),
            MarkerShape::Square => {
                let side = Rect {
                    x: at[0] - r,
                    y: at[1] - r,
                    w: size,
                    h: size,
                };
                self.rect(side, color, outline, ink, 0.0);
            }
            MarkerShape::Cross => {
                for (dx, dy) in [(r, r), (r, -r)] {
                    let (a, b) = ([at[0] - dx, at[1] - dy], [at[0] + dx, at[1] + dy]);
                    self.segment(a, b, size / 3.5 + 2.0 * outline, ink, true);
                    self.segment(a, b, size / 3.5, color, true);
                }
            }
            MarkerShape::Diamond => {
                let v = |dx: f32, dy: f32| [at[0] + dx, at[1] + dy];
                let (o, i) = (r + outline * 1.4, r);
                self.convex_polygon(&[v(0.0, -o), v(-o, 0.0), v(0.0, o), v(o, 0.0)], ink);
                self.convex_polygon(&[v(0.0, -i), v(-i, 0.0), v(0.0, i), v(i, 0.0)], color);
            }
        }
    }
}

/// Marker outlines, chosen to tell apart without colour.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MarkerShape {
    Disc,
    /// A filled square: a colour swatch in a legend.
    Square,
    Cross,
    Diamond,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn dashes_follow_the_length_across_vertices() {
        let mut list = DrawList::new(10, 10);
        list.dashed_polyline(
            &[[0.0, 0.0], [5.0, 0.0], [5.0, 10.0]],
            1.0,
            [1.0; 4],
            4.0,
            2.0,
        );
        // Dashes at 0–4, 6–10 (split at the corner: 6–5+5, and 5–... ), 12–15: check total ink.
        let ink: f32 = list
            .shapes
            .iter()
            .map(|s| ((s.p1[0] - s.p0[0]).powi(2) + (s.p1[1] - s.p0[1]).powi(2)).sqrt())
            .sum();
        assert!((ink - 11.0).abs() < 1e-4, "{ink}");
    }

    #[test]
    fn dashes_end_when_rounding_leaves_a_sliver() {
        // Lengths and periods like a figure's guide line, where f32 rounding once left a dash
        // remainder too thin to move along and the loop never ended.
        let (dash, gap) = (8.844_f32, 6.922_f32);
        for k in 0..400 {
            let length = 250.0 + 0.731 * k as f32;
            let mut list = DrawList::new(10, 10);
            list.dashed_polyline(&[[0.0, 0.0], [length, 0.0]], 1.0, [1.0; 4], dash, gap);
            let dashes = (length / (dash + gap)).ceil() as usize;
            assert!(
                list.shapes.len() <= dashes + 1,
                "{length}: {}",
                list.shapes.len()
            );
        }
    }

    #[test]
    fn fans_antialias_only_the_outline() {
        let mut list = DrawList::new(10, 10);
        list.convex_polygon(&[[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]], [1.0; 4]);
        let flags: Vec<u32> = list.shapes.iter().map(|s| s.flags).collect();
        assert_eq!(flags, [0b011, 0b110]);
    }
}

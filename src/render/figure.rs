//! Figures as draw lists: a field figure (heatmap, contours, flow, obstacles, paths, markers,
//! axes, colorbar, legend) and a line chart, both laid out by [`super::layout`].

use glam::DVec2;

use super::cells::{draw_cells, CellOverlay};
use super::draw_list::{
    CellWindow, ContourStyle, DrawList, HeatCells, HeatQuad, HeatmapLayer, MarkerShape,
};
use super::flow;
use super::layout::{
    linear_ticks, nice_step, scale_ticks, Frame, Metrics, PlotLayout, Rect, Tick, WorldToPixel,
};
use super::lic::LicLayer;
use super::style::{default_lic_length, rgb8, Layer, Layers, Limits, Rgba, Scale, ScaleFn, Style};
use super::text::{Fonts, HAlign, TextItem, VAlign};
use super::RenderError;
use crate::geometry::influence_outline;
use crate::grid::FieldGrid;
use crate::scene::{Obstacle, Shape};

pub(super) const INK: Rgba = [0.12, 0.12, 0.12, 1.0];
const BODY: Rgba = rgb8(0x2b, 0x2b, 0x2b);
pub(super) const START: Rgba = rgb8(0x2c, 0xa0, 0x2c);
pub(super) const GOAL: Rgba = rgb8(0x1f, 0x60, 0xd0);
pub(super) const HALO: Rgba = [0.08, 0.08, 0.08, 0.9];

/// A polyline in world coordinates, drawn in `color` and listed in the legend as `label`.
#[derive(Debug, Clone, PartialEq)]
pub struct PathOverlay {
    pub label: String,
    pub points: Vec<DVec2>,
    pub color: Rgba,
}

/// What a point marker stands for, which picks its shape and colour.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MarkerKind {
    /// Where a path got stuck: a red cross.
    Trap,
    /// A local minimum of the field: a white disc.
    Minimum,
    /// A saddle of the field: an orange diamond.
    Saddle,
}

impl MarkerKind {
    /// The marker's shape and fill, shared by the figures and their legends so they agree.
    pub fn look(self) -> (MarkerShape, Rgba) {
        match self {
            MarkerKind::Trap => (MarkerShape::Cross, rgb8(0xe4, 0x1a, 0x1c)),
            MarkerKind::Minimum => (MarkerShape::Disc, rgb8(0xff, 0xff, 0xff)),
            MarkerKind::Saddle => (MarkerShape::Diamond, rgb8(0xff, 0x9f, 0x1c)),
        }
    }
}

#[derive(Debug, Clone, PartialEq)]
pub struct Marker {
    pub position: DVec2,
    pub kind: MarkerKind,
    /// Legend text; markers with the same label share one entry.
    pub label: String,
}

/// What a field figure shows. The world extent is the grid's bounds.
#[derive(Debug, Clone, PartialEq)]
pub struct FieldFigure<'a> {
    pub grid: &'a FieldGrid,
    pub obstacles: &'a [Obstacle],
    pub start: Option<DVec2>,
    pub goal: Option<DVec2>,
    pub paths: Vec<PathOverlay>,
    pub markers: Vec<Marker>,
    pub title: String,
    pub colorbar_label: String,
    /// Drawn instead of the potential's heatmap when set (a categorical map), without a colorbar.
    pub raster: Option<Raster>,
    /// Legend entries for the raster's colours.
    pub swatches: Vec<(String, Rgba)>,
    /// Categorical cells drawn over the heatmap (the `map` layer).
    pub cells: Option<CellOverlay>,
    /// Draw each path wider than the ones after it, so paths that run together (several
    /// planners from one start) all stay visible as nested bands.
    pub stacked_paths: bool,
}

/// Opaque colours over the grid's cells, row-major with row 0 at the bottom (world ymin).
#[derive(Debug, Clone, PartialEq)]
pub struct Raster {
    pub width: u32,
    pub height: u32,
    pub colors: Vec<[u8; 3]>,
}

impl<'a> FieldFigure<'a> {
    /// Just the field, untitled.
    pub fn new(grid: &'a FieldGrid) -> FieldFigure<'a> {
        FieldFigure {
            grid,
            obstacles: &[],
            start: None,
            goal: None,
            paths: Vec::new(),
            markers: Vec::new(),
            title: String::new(),
            colorbar_label: "potential".into(),
            raster: None,
            swatches: Vec::new(),
            cells: None,
            stacked_paths: false,
        }
    }
}

/// The colour mapping a figure settled on: limits and the scale's constants.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ColorRange {
    pub scale: ScaleFn,
    /// Scaled values at the colormap's ends.
    pub low: f64,
    pub high: f64,
}

/// Resolves the style's limits against the data: percentiles of the finite values (positive
/// ones for a log scale), centred on zero for a diverging map.
pub fn color_range(values: &[f32], style: &Style) -> ColorRange {
    let (mut lo, mut hi) = match style.limits {
        Limits::Values { min, max } => (min, max),
        Limits::Percentiles { low, high } => {
            let mut v: Vec<f64> = values
                .iter()
                .map(|&v| v as f64)
                .filter(|v| v.is_finite() && (style.scale != Scale::Log || *v > 0.0))
                .collect();
            (percentile(&mut v, low), percentile(&mut v, high))
        }
    };
    if style.colormap.is_diverging() && lo < 0.0 && hi > 0.0 {
        hi = hi.max(-lo);
        lo = -hi;
    }
    let knee = match style.scale {
        Scale::Linear => 1.0,
        Scale::Log if lo > 0.0 => lo,
        Scale::Log => (hi.abs() * 1e-6).max(f64::MIN_POSITIVE),
        Scale::Asinh => ((hi - lo).abs() * 0.01).max(f64::MIN_POSITIVE),
    };
    let scale = ScaleFn {
        scale: style.scale,
        knee,
    };
    let (mut low, mut high) = (scale.forward(lo), scale.forward(hi));
    if high <= low || !low.is_finite() || !high.is_finite() {
        // A constant (or empty) field: any non-empty range shows it as one colour.
        low = if low.is_finite() { low } else { 0.0 };
        high = low + 1.0;
    }
    ColorRange { scale, low, high }
}

impl ColorRange {
    /// Potentials on this range's scale, as the heatmap shader takes them.
    pub fn scaled(&self, potential: &[f32]) -> Vec<f32> {
        potential
            .iter()
            .map(|&v| {
                let s = self.scale.forward(v as f64);
                // NaN or ±∞ (a singular cell) shows as the top colour, like a clipped spike.
                if s.is_finite() {
                    s as f32
                } else {
                    self.high as f32
                }
            })
            .collect()
    }
}

/// The `p`-th percentile (0..=100) by nearest rank; 0 for no values.
fn percentile(values: &mut [f64], p: f64) -> f64 {
    if values.is_empty() {
        return 0.0;
    }
    let k = ((p / 100.0) * (values.len() - 1) as f64).round() as usize;
    *values
        .select_nth_unstable_by(k.min(values.len() - 1), f64::total_cmp)
        .1
}

/// Lays out and lists everything a field figure draws.
pub fn field_draw_list(
    fig: &FieldFigure,
    style: &Style,
    width: u32,
    height: u32,
) -> Result<DrawList, RenderError> {
    let range = color_range(&fig.grid.potential, style);
    field_draw_list_in_range(fig, style, &range, width, height)
}

/// [`field_draw_list`] with colour limits already resolved, for a caller that needs them too
/// (`render` scales each tile's finer cells by the same range).
///
/// Each layer has its own builder, called back to front; later layers draw over earlier ones
/// and the legend, last, avoids what they cover.
pub fn field_draw_list_in_range(
    fig: &FieldFigure,
    style: &Style,
    range: &ColorRange,
    width: u32,
    height: u32,
) -> Result<DrawList, RenderError> {
    check_field_grid(fig.grid)?;
    let layers = style.layers;
    let frame = FieldFrame::new(fig, style, range, width, height);
    let (m, plot) = (&frame.m, frame.layout.plot);
    let mut list = DrawList::new(width, height);
    list.plot = Some(plot);
    draw_field_colors(&mut list, fig, style, range, &frame);
    if layers.contains(Layer::Lic) {
        list.lic = Some(lic_layer(fig, style, &frame));
    }
    if let (Some(cells), true) = (&fig.cells, layers.contains(Layer::Map)) {
        draw_cells(&mut list, cells, &frame.to_px);
    }
    draw_flow(&mut list, fig, style, &frame);
    if layers.contains(Layer::Obstacles) {
        draw_obstacles(&mut list, fig.obstacles, &frame.to_px, m, frame.ink_on_plot);
    }
    if layers.contains(Layer::Paths) {
        draw_paths(&mut list, fig, &frame);
    }
    draw_points(&mut list, fig, layers, &frame);
    if frame.axes {
        let (x_ticks, y_ticks) = (&frame.x_ticks, &frame.y_ticks);
        draw_axes(
            &mut list,
            &plot,
            m,
            &frame.to_px,
            x_ticks,
            y_ticks,
            ("x", "y"),
        );
    }
    if let (true, Some(bar)) = (frame.colorbar, frame.layout.colorbar) {
        draw_colorbar(
            &mut list,
            &bar,
            m,
            range,
            &frame.bar_ticks,
            &fig.colorbar_label,
        );
    }
    if let Some(title) = frame.title {
        draw_title(&mut list, title, frame.layout.title_at, m);
    }
    if layers.contains(Layer::Legend) {
        let entries = field_legend_entries(fig, layers);
        let occupied = field_occupied(fig, &frame.to_px);
        draw_legend(&mut list, &entries, &plot, m, &occupied);
    }
    Ok(list)
}

/// Refuses a grid whose potential or force arrays do not hold one value per cell, which the
/// heatmap and the flow layers would read past or misplace.
fn check_field_grid(grid: &FieldGrid) -> Result<(), RenderError> {
    let spec = grid.spec;
    let n = spec.width as usize * spec.height as usize;
    if grid.potential.len() != n || grid.force_x.len() != n || grid.force_y.len() != n {
        return Err(RenderError::BadInput(format!(
            "a {}x{} grid must hold {n} values per array",
            spec.width, spec.height
        )));
    }
    Ok(())
}

/// What every layer of a field figure is drawn against, settled once before any layer is
/// drawn: the sizes, the ticks, the plot's place and world-to-pixel map, which parts of the
/// frame show, and the ink that reads on the plot.
struct FieldFrame<'f> {
    m: Metrics,
    x_ticks: Vec<Tick>,
    y_ticks: Vec<Tick>,
    /// The colorbar's ticks, on the colour range's scale.
    bar_ticks: Vec<Tick>,
    /// The potential's colours (or the raster) fill the plot.
    shows_colors: bool,
    axes: bool,
    colorbar: bool,
    title: Option<&'f str>,
    layout: PlotLayout,
    to_px: WorldToPixel,
    /// For lines over the plot: the colormap's overlay ink over colours, else the usual ink.
    ink_on_plot: Rgba,
}

impl<'f> FieldFrame<'f> {
    /// Ticks for the grid's bounds and the colour range, and the plot laid out around them
    /// with the world's aspect ratio kept.
    fn new(
        fig: &'f FieldFigure,
        style: &Style,
        range: &ColorRange,
        width: u32,
        height: u32,
    ) -> FieldFrame<'f> {
        let layers = style.layers;
        let m = Metrics::for_size(width, height);
        let (wmin, wmax) = (fig.grid.spec.bounds.min, fig.grid.spec.bounds.max);
        let shows_colors = layers.contains(Layer::Heatmap);
        let x_ticks = linear_ticks(wmin.x, wmax.x, tick_target(width, &m));
        let y_ticks = linear_ticks(wmin.y, wmax.y, tick_target(height, &m));
        let bar_target = tick_target(height, &m) + 2;
        let bar_ticks = scale_ticks(&range.scale, range.low, range.high, bar_target);
        let colorbar = shows_colors && fig.raster.is_none() && layers.contains(Layer::Colorbar);
        let axes = layers.contains(Layer::Axes);
        let title =
            (layers.contains(Layer::Title) && !fig.title.is_empty()).then_some(fig.title.as_str());
        let parts = Frame {
            title,
            x_label: axes.then_some("x"),
            y_label: axes.then_some("y"),
            x_ticks: if axes { &x_ticks } else { &[] },
            y_ticks: if axes { &y_ticks } else { &[] },
            colorbar: colorbar.then_some((bar_ticks.as_slice(), fig.colorbar_label.as_str())),
            aspect: Some((wmax.x - wmin.x) / (wmax.y - wmin.y)),
        };
        let layout = PlotLayout::compute(width, height, &m, &parts);
        let to_px = WorldToPixel {
            world_min: wmin,
            world_max: wmax,
            rect: layout.plot,
        };
        let ink_on_plot = if shows_colors {
            style.colormap.overlay_ink()
        } else {
            INK
        };
        FieldFrame {
            m,
            x_ticks,
            y_ticks,
            bar_ticks,
            shows_colors,
            axes,
            colorbar,
            title,
            layout,
            to_px,
            ink_on_plot,
        }
    }
}

/// The heatmap layer and the quads that show it: the potential through the colormap, with the
/// contours (which the same shader draws) and the colorbar's gradient; or the raster in their
/// place. Nothing when neither colours nor contours show.
fn draw_field_colors(
    list: &mut DrawList,
    fig: &FieldFigure,
    style: &Style,
    range: &ColorRange,
    frame: &FieldFrame,
) {
    let plot = frame.layout.plot;
    if let (Some(raster), true) = (&fig.raster, frame.shows_colors) {
        list.heatmap = Some(raster_layer(raster, style));
        list.heat_quads.push(HeatQuad::field(plot));
    } else if frame.shows_colors || style.layers.contains(Layer::Contours) {
        let spec = fig.grid.spec;
        list.heatmap = Some(HeatmapLayer {
            width: spec.width,
            height: spec.height,
            window: CellWindow::whole(spec.width, spec.height),
            cells: HeatCells::Values(range.scaled(&fig.grid.potential)),
            colormap: style.colormap,
            low: range.low as f32,
            high: range.high as f32,
            fill: frame.shows_colors,
            contours: contour_style(style, range, frame),
        });
        list.heat_quads.push(HeatQuad::field(plot));
        if let Some(bar) = frame.layout.colorbar {
            list.heat_quads.push(HeatQuad::colorbar(bar));
        }
    }
}

/// A raster's colours as a heatmap layer: drawn as they are, so the colormap and limits are
/// unused, and never with contours.
fn raster_layer(raster: &Raster, style: &Style) -> HeatmapLayer {
    HeatmapLayer {
        width: raster.width,
        height: raster.height,
        window: CellWindow::whole(raster.width, raster.height),
        cells: HeatCells::Colors(raster.colors.clone()),
        colormap: style.colormap,
        low: 0.0,
        high: 1.0,
        fill: true,
        contours: None,
    }
}

/// The contours' look where they show: about `contour_levels` levels a nice step apart across
/// the colour range, in the plot's ink made translucent so the colours stay readable.
fn contour_style(style: &Style, range: &ColorRange, frame: &FieldFrame) -> Option<ContourStyle> {
    let ink = frame.ink_on_plot;
    style
        .layers
        .contains(Layer::Contours)
        .then(|| ContourStyle {
            first: 0.0,
            spacing: nice_step(range.high - range.low, style.contour_levels as usize) as f32,
            width: frame.m.line,
            color: [ink[0], ink[1], ink[2], 0.45],
        })
}

/// The LIC texture of the force over the plot: tinting the potential's colours where they show
/// (not a raster's), grey alone otherwise.
fn lic_layer(fig: &FieldFigure, style: &Style, frame: &FieldFrame) -> LicLayer {
    let bounds = fig.grid.spec.bounds;
    let length = style
        .lic_length
        .unwrap_or_else(|| default_lic_length(bounds.size()));
    let tint = frame.shows_colors && fig.raster.is_none();
    LicLayer::new(fig.grid, fig.goal, frame.to_px, length, tint)
}

/// The force's direction, as streamlines and as arrows where those layers show, both spaced
/// by `arrow_count` along the longer side and kept outside the obstacles' bodies.
fn draw_flow(list: &mut DrawList, fig: &FieldFigure, style: &Style, frame: &FieldFrame) {
    let bounds = fig.grid.spec.bounds;
    let long_side = (bounds.max - bounds.min).max_element();
    let bodies = flow::OutsideBodies::new(
        fig.obstacles,
        &bounds,
        long_side / style.arrow_count.max(2) as f64,
    );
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
fn draw_streamlines(list: &mut DrawList, lines: &[Vec<DVec2>], frame: &FieldFrame) {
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
fn draw_arrows(list: &mut DrawList, lattice: &[(DVec2, DVec2)], spacing: f64, frame: &FieldFrame) {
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

/// The paths, each in its colour over a dark halo that keeps it visible on any colormap.
/// Stacked paths are each wider than the ones after it and share one outline under them all.
fn draw_paths(list: &mut DrawList, fig: &FieldFigure, frame: &FieldFrame) {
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
fn draw_points(list: &mut DrawList, fig: &FieldFigure, layers: Layers, frame: &FieldFrame) {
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

/// A figure's title, bold and centred at `at` (the top of its text).
fn draw_title(list: &mut DrawList, title: &str, at: [f32; 2], m: &Metrics) {
    let mut t = TextItem::new(title, at, m.title_font, HAlign::Center, VAlign::Top);
    t.bold = true;
    list.texts.push(t);
}

/// The field legend's rows, for the layers that show: paths, start and goal, the raster's
/// swatches, then one row per distinct marker label.
fn field_legend_entries(fig: &FieldFigure, layers: Layers) -> Vec<LegendEntry> {
    let mut entries: Vec<LegendEntry> = Vec::new();
    if layers.contains(Layer::Paths) {
        entries.extend(
            fig.paths
                .iter()
                .map(|p| LegendEntry::line(&p.label, p.color)),
        );
    }
    if layers.contains(Layer::Endpoints) {
        entries.extend(endpoint_entries(fig.start.is_some(), fig.goal.is_some()));
    }
    entries.extend(
        fig.swatches
            .iter()
            .map(|(label, color)| LegendEntry::marker(label, MarkerShape::Square, *color, INK)),
    );
    if layers.contains(Layer::Markers) {
        for marker in &fig.markers {
            if !entries.iter().any(|e| e.label == marker.label) {
                let (shape, color) = marker.kind.look();
                entries.push(LegendEntry::marker(&marker.label, shape, color, INK));
            }
        }
    }
    entries
}

/// The pixels of what the legend should not hide: the paths' points, the start and goal, the
/// obstacles' centroids and the markers (whether or not their layers show).
fn field_occupied(fig: &FieldFigure, to_px: &WorldToPixel) -> Vec<[f32; 2]> {
    let mut occupied: Vec<[f32; 2]> = fig
        .paths
        .iter()
        .flat_map(|p| p.points.iter().map(|&q| to_px.map(q)))
        .collect();
    occupied.extend(
        fig.start
            .iter()
            .chain(fig.goal.iter())
            .map(|&p| to_px.map(p)),
    );
    occupied.extend(fig.obstacles.iter().map(|o| to_px.map(o.centroid())));
    occupied.extend(fig.markers.iter().map(|mk| to_px.map(mk.position)));
    occupied
}

/// About one tick per five label heights of `side` pixels.
fn tick_target(side: u32, m: &Metrics) -> usize {
    ((side as f32 * 0.75) / (m.font * 5.0)).clamp(3.0, 10.0) as usize
}

/// Each obstacle's influence boundary (ρ0) as a dashed ring, then every body over the rings:
/// points as dots, circles and polygons filled.
fn draw_obstacles(
    list: &mut DrawList,
    obstacles: &[Obstacle],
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
        match &o.shape {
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
            Shape::Polygon { vertices } => {
                let points: Vec<[f32; 2]> = vertices.iter().map(|&v| to_px.map(v)).collect();
                list.convex_polygon(&points, BODY);
            }
        }
    }
}

/// Influence rings whose circumference holds fewer dashes (and gaps) than this are not drawn.
const MIN_RING_DASHES: f32 = 3.0;
/// A ring's outline keeps a vertex only this many pixels past the last one kept: a dash is
/// drawn as one segment per outline edge, and a small ring's edges are fractions of a pixel.
const RING_VERTEX_PX: f32 = 0.75;

/// `points` without those closer than `min_px` to the last one kept; the last point always
/// stays, so a closed outline stays closed.
fn thinned(points: impl Iterator<Item = [f32; 2]>, min_px: f32) -> Vec<[f32; 2]> {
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
fn point_dot_radius(count: usize, plot: &Rect, m: &Metrics) -> f32 {
    let share = (plot.w * plot.h / (count.max(1) as f32 * std::f32::consts::PI)).sqrt();
    (0.5 * share).clamp(1.0, 0.3 * m.font)
}

/// The legend's start and goal entries, for those a figure shows.
pub(super) fn endpoint_entries(start: bool, goal: bool) -> Vec<LegendEntry> {
    [("start", START, start), ("goal", GOAL, goal)]
        .into_iter()
        .filter(|&(_, _, shown)| shown)
        .map(|(label, color, _)| LegendEntry::marker(label, MarkerShape::Disc, color, [1.0; 4]))
        .collect()
}

/// The plot's frame, ticks and tick labels on the bottom and left, and the axis titles.
fn draw_axes(
    list: &mut DrawList,
    plot: &Rect,
    m: &Metrics,
    to_px: &WorldToPixel,
    x_ticks: &[Tick],
    y_ticks: &[Tick],
    labels: (&str, &str),
) {
    list.frame(*plot, m.line, INK);
    let gap = m.tick_length + 0.6 * m.pad;
    for t in x_ticks {
        let x = to_px.map(DVec2::new(t.at, to_px.world_min.y))[0];
        list.segment(
            [x, plot.bottom()],
            [x, plot.bottom() + m.tick_length],
            m.line,
            INK,
            false,
        );
        list.texts.push(TextItem::new(
            &t.label,
            [x, plot.bottom() + gap],
            m.font,
            HAlign::Center,
            VAlign::Top,
        ));
    }
    for t in y_ticks {
        let y = to_px.map(DVec2::new(to_px.world_min.x, t.at))[1];
        list.segment([plot.x - m.tick_length, y], [plot.x, y], m.line, INK, false);
        list.texts.push(TextItem::new(
            &t.label,
            [plot.x - gap, y],
            m.font,
            HAlign::Right,
            VAlign::Middle,
        ));
    }
    axis_labels(list, plot, m, labels.0, labels.1, y_ticks);
}

/// The axis titles: below the x tick labels, and left of the y tick labels reading upwards.
fn axis_labels(
    list: &mut DrawList,
    plot: &Rect,
    m: &Metrics,
    x_label: &str,
    y_label: &str,
    y_ticks: &[Tick],
) {
    let fonts = Fonts::get();
    let cap = fonts.cap_height(m.font);
    let x_at = [
        plot.x + 0.5 * plot.w,
        plot.bottom() + m.tick_length + 0.6 * m.pad + cap + 0.6 * m.font,
    ];
    list.texts.push(TextItem::new(
        x_label,
        x_at,
        m.font,
        HAlign::Center,
        VAlign::Top,
    ));
    let widest = y_ticks
        .iter()
        .map(|t| fonts.width(&t.label, m.font, false))
        .fold(0.0, f32::max);
    let mut y = TextItem::new(
        y_label,
        [
            plot.x - m.tick_length - 0.6 * m.pad - widest - 0.6 * m.font,
            plot.y + 0.5 * plot.h,
        ],
        m.font,
        HAlign::Center,
        VAlign::Baseline,
    );
    y.vertical = true;
    list.texts.push(y);
}

/// The colorbar's frame, ticks and labels on its right, and its title turned to read upwards
/// beside them (the gradient itself is a heatmap quad).
fn draw_colorbar(
    list: &mut DrawList,
    bar: &Rect,
    m: &Metrics,
    range: &ColorRange,
    ticks: &[Tick],
    label: &str,
) {
    list.frame(*bar, m.line, INK);
    let span = range.high - range.low;
    let fonts = Fonts::get();
    let mut widest = 0.0f32;
    for t in ticks {
        let y = bar.bottom() - ((t.at - range.low) / span) as f32 * bar.h;
        list.segment(
            [bar.right(), y],
            [bar.right() + m.tick_length, y],
            m.line,
            INK,
            false,
        );
        let at = [bar.right() + m.tick_length + 0.6 * m.pad, y];
        list.texts.push(TextItem::new(
            &t.label,
            at,
            m.font,
            HAlign::Left,
            VAlign::Middle,
        ));
        widest = widest.max(fonts.width(&t.label, m.font, false));
    }
    let x = bar.right() + m.tick_length + 0.6 * m.pad + widest + 0.5 * m.font;
    let mut text = TextItem::new(
        label,
        [x, bar.y + 0.5 * bar.h],
        m.font,
        HAlign::Center,
        VAlign::Top,
    );
    text.vertical = true;
    // Turned text's "top" faces left, towards the tick labels.
    list.texts.push(text);
}

/// One legend row: a line sample or a marker, and its text.
pub(super) struct LegendEntry {
    label: String,
    symbol: LegendSymbol,
}

enum LegendSymbol {
    Line(Rgba),
    Marker(MarkerShape, Rgba, Rgba),
}

impl LegendEntry {
    /// A row whose symbol is a line sample, as for a path or a series.
    pub(super) fn line(label: &str, color: Rgba) -> LegendEntry {
        LegendEntry {
            label: label.to_string(),
            symbol: LegendSymbol::Line(color),
        }
    }
    /// A row whose symbol is a marker (or a swatch) of `shape`, `color` and `outline`.
    pub(super) fn marker(
        label: &str,
        shape: MarkerShape,
        color: Rgba,
        outline: Rgba,
    ) -> LegendEntry {
        LegendEntry {
            label: label.to_string(),
            symbol: LegendSymbol::Marker(shape, color, outline),
        }
    }
}

/// A boxed legend in the plot's corner that covers the fewest of `occupied`'s points.
pub(super) fn draw_legend(
    list: &mut DrawList,
    entries: &[LegendEntry],
    plot: &Rect,
    m: &Metrics,
    occupied: &[[f32; 2]],
) {
    if entries.is_empty() {
        return;
    }
    let look = LegendLook::new(m);
    let frame = legend_frame(entries, plot, m, occupied, &look);
    list.rect(
        frame,
        [1.0, 1.0, 1.0, 0.88],
        m.line,
        [0.5, 0.5, 0.5, 1.0],
        0.4 * m.pad,
    );
    for (i, e) in entries.iter().enumerate() {
        let cy = frame.y + 0.7 * m.pad + (i as f32 + 0.5) * look.row;
        draw_legend_row(list, e, [frame.x + m.pad, cy], m, &look);
    }
}

/// A legend's sizes, all from the figure's font size: its text, the height of a row and the
/// length of a row's symbol sample.
struct LegendLook {
    size: f32,
    row: f32,
    sample: f32,
}

impl LegendLook {
    /// The sizes for a figure of metrics `m`: text at 0.9 of its font size, the rest from that.
    fn new(m: &Metrics) -> LegendLook {
        let size = 0.9 * m.font;
        LegendLook {
            size,
            row: 1.45 * size,
            sample: 2.2 * size,
        }
    }
}

/// The legend's box: as wide as a sample and the widest label, as tall as its rows, in the
/// plot corner (top right, top left, bottom right, bottom left, the first on a tie) holding
/// the fewest `occupied` points.
fn legend_frame(
    entries: &[LegendEntry],
    plot: &Rect,
    m: &Metrics,
    occupied: &[[f32; 2]],
    look: &LegendLook,
) -> Rect {
    let fonts = Fonts::get();
    let text_w = entries
        .iter()
        .map(|e| fonts.width(&e.label, look.size, false))
        .fold(0.0, f32::max);
    let (w, h) = (
        m.pad * 2.0 + look.sample + 0.6 * m.pad + text_w,
        m.pad * 1.4 + look.row * entries.len() as f32,
    );
    let inset = m.pad;
    let corners = [
        (plot.right() - inset - w, plot.y + inset),
        (plot.x + inset, plot.y + inset),
        (plot.right() - inset - w, plot.bottom() - inset - h),
        (plot.x + inset, plot.bottom() - inset - h),
    ];
    let covered = |&(x, y): &(f32, f32)| {
        occupied
            .iter()
            .filter(|p| p[0] >= x && p[0] <= x + w && p[1] >= y && p[1] <= y + h)
            .count()
    };
    let (x, y) = corners
        .iter()
        .copied()
        .min_by_key(covered)
        .unwrap_or(corners[0]);
    Rect { x, y, w, h }
}

/// One legend row with its left edge at `at[0]` and its middle at `at[1]`: the entry's line
/// sample (haloed like a path) or marker, then its label.
fn draw_legend_row(
    list: &mut DrawList,
    e: &LegendEntry,
    at: [f32; 2],
    m: &Metrics,
    look: &LegendLook,
) {
    let ([x0, cy], sample) = (at, look.sample);
    match e.symbol {
        LegendSymbol::Line(color) => {
            list.segment(
                [x0, cy],
                [x0 + sample, cy],
                2.6 * m.line + 2.0 * m.line,
                HALO,
                true,
            );
            list.segment([x0, cy], [x0 + sample, cy], 2.6 * m.line, color, true);
        }
        LegendSymbol::Marker(shape, color, outline) => list.marker(
            shape,
            [x0 + 0.5 * sample, cy],
            0.8 * look.size,
            color,
            outline,
        ),
    }
    list.texts.push(TextItem::new(
        &e.label,
        [x0 + sample + 0.6 * m.pad, cy],
        look.size,
        HAlign::Left,
        VAlign::Middle,
    ));
}

/// A chart of named polylines over x and y.
#[derive(Debug, Clone, PartialEq)]
pub struct LineChart {
    pub title: String,
    pub x_label: String,
    pub y_label: String,
    /// Each series: its legend name and its (x, y) points, drawn in order.
    pub series: Vec<(String, Vec<(f64, f64)>)>,
    /// The y axis' range; `None` fits the data.
    pub y_range: Option<(f64, f64)>,
}

/// Lays out and lists everything a line chart draws.
pub fn chart_draw_list(
    chart: &LineChart,
    width: u32,
    height: u32,
) -> Result<DrawList, RenderError> {
    let (min, max) = chart_extent(chart)?;
    let m = Metrics::for_size(width, height);
    let x_ticks = linear_ticks(min.x, max.x, tick_target(width, &m));
    let y_ticks = linear_ticks(min.y, max.y, tick_target(height, &m));
    let frame = Frame {
        title: (!chart.title.is_empty()).then_some(chart.title.as_str()),
        x_label: Some(&chart.x_label),
        y_label: Some(&chart.y_label),
        x_ticks: &x_ticks,
        y_ticks: &y_ticks,
        colorbar: None,
        aspect: None,
    };
    let layout = PlotLayout::compute(width, height, &m, &frame);
    let plot = layout.plot;
    let to_px = WorldToPixel {
        world_min: min,
        world_max: max,
        rect: plot,
    };
    let mut list = DrawList::new(width, height);
    draw_chart_grid(&mut list, &to_px, &x_ticks, &y_ticks, &m);
    let (entries, occupied) = draw_series(&mut list, chart, &to_px, &m);
    draw_axes(
        &mut list,
        &plot,
        &m,
        &to_px,
        &x_ticks,
        &y_ticks,
        (&chart.x_label, &chart.y_label),
    );
    if let Some(title) = frame.title {
        draw_title(&mut list, title, layout.title_at, &m);
    }
    draw_legend(&mut list, &entries, &plot, &m, &occupied);
    Ok(list)
}

/// The chart's world rectangle: x fitted to the points, y the chart's range or the points'
/// with 5% to spare above and below. An empty extent spans 0..1 and a single value one unit
/// about it, so every chart has a scale. Non-finite points and a bad y range are refused.
fn chart_extent(chart: &LineChart) -> Result<(DVec2, DVec2), RenderError> {
    let points = || chart.series.iter().flat_map(|(_, p)| p.iter().copied());
    if points().any(|(x, y)| !x.is_finite() || !y.is_finite()) {
        return Err(RenderError::BadInput(
            "a line chart's points must be finite".into(),
        ));
    }
    let extent = |values: &mut dyn Iterator<Item = f64>| {
        values.fold(None, |r: Option<(f64, f64)>, v| {
            Some(r.map_or((v, v), |(a, b)| (a.min(v), b.max(v))))
        })
    };
    let widen = |(a, b): (f64, f64)| if b > a { (a, b) } else { (a - 0.5, a + 0.5) };
    let (x0, x1) = widen(extent(&mut points().map(|p| p.0)).unwrap_or((0.0, 1.0)));
    let (y0, y1) = match chart.y_range {
        Some((a, b)) if a.is_finite() && b.is_finite() && b > a => (a, b),
        Some(r) => {
            return Err(RenderError::BadInput(format!(
                "y range {r:?} must be finite and increasing"
            )))
        }
        None => {
            let (a, b) = widen(extent(&mut points().map(|p| p.1)).unwrap_or((0.0, 1.0)));
            let pad = 0.05 * (b - a);
            (a - pad, b + pad)
        }
    };
    Ok((DVec2::new(x0, y0), DVec2::new(x1, y1)))
}

/// Faint grid lines across the plot at every tick, under the series.
fn draw_chart_grid(
    list: &mut DrawList,
    to_px: &WorldToPixel,
    x_ticks: &[Tick],
    y_ticks: &[Tick],
    m: &Metrics,
) {
    let plot = to_px.rect;
    let grid_ink = [0.0, 0.0, 0.0, 0.1];
    for t in x_ticks {
        let x = to_px.map(DVec2::new(t.at, to_px.world_min.y))[0];
        list.segment([x, plot.y], [x, plot.bottom()], m.line, grid_ink, false);
    }
    for t in y_ticks {
        let y = to_px.map(DVec2::new(to_px.world_min.x, t.at))[1];
        list.segment([plot.x, y], [plot.right(), y], m.line, grid_ink, false);
    }
}

/// Each series in its colour: its segments clipped to the plot, and a dot at each point inside
/// it. Returns the legend's entries and every point's pixel, for placing the legend.
fn draw_series(
    list: &mut DrawList,
    chart: &LineChart,
    to_px: &WorldToPixel,
    m: &Metrics,
) -> (Vec<LegendEntry>, Vec<[f32; 2]>) {
    let plot = to_px.rect;
    let mut occupied = Vec::new();
    let mut entries = Vec::new();
    for (i, (name, data)) in chart.series.iter().enumerate() {
        let color = super::style::SERIES_COLORS[i % super::style::SERIES_COLORS.len()];
        let pixels: Vec<[f32; 2]> = data
            .iter()
            .map(|&(x, y)| to_px.map(DVec2::new(x, y)))
            .collect();
        for w in pixels.windows(2) {
            if let Some((a, b)) = clip_segment(w[0], w[1], &plot) {
                list.segment(a, b, 2.0 * m.line, color, true);
            }
        }
        for &p in pixels.iter().filter(|p| inside(p, &plot)) {
            list.circle(p, 2.2 * m.line, color, m.line, [1.0; 4]);
        }
        occupied.extend(pixels);
        entries.push(LegendEntry::line(name, color));
    }
    (entries, occupied)
}

/// Whether pixel `p` lies in `r`, give or take half a pixel (so points on the frame count).
fn inside(p: &[f32; 2], r: &Rect) -> bool {
    p[0] >= r.x - 0.5 && p[0] <= r.right() + 0.5 && p[1] >= r.y - 0.5 && p[1] <= r.bottom() + 0.5
}

/// The part of a→b inside `r` (Liang–Barsky), if any.
fn clip_segment(a: [f32; 2], b: [f32; 2], r: &Rect) -> Option<([f32; 2], [f32; 2])> {
    let d = [b[0] - a[0], b[1] - a[1]];
    let (mut t0, mut t1) = (0.0f32, 1.0f32);
    for (p, q) in [
        (-d[0], a[0] - r.x),
        (d[0], r.right() - a[0]),
        (-d[1], a[1] - r.y),
        (d[1], r.bottom() - a[1]),
    ] {
        if p == 0.0 {
            if q < 0.0 {
                return None;
            }
        } else {
            let t = q / p;
            if p < 0.0 {
                t0 = t0.max(t);
            } else {
                t1 = t1.min(t);
            }
        }
    }
    (t0 <= t1).then(|| {
        (
            [a[0] + t0 * d[0], a[1] + t0 * d[1]],
            [a[0] + t1 * d[0], a[1] + t1 * d[1]],
        )
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::grid::GridSpec;
    use crate::scene::Scene;

    #[test]
    fn percentile_limits_ignore_the_spikes() {
        let mut values: Vec<f32> = (0..990).map(|i| i as f32 / 990.0).collect();
        values.extend(std::iter::repeat_n(1e9, 10));
        let style = Style {
            scale: Scale::Linear,
            ..Style::default()
        };
        let r = color_range(&values, &style);
        assert!(r.high < 1.0 && r.low > 0.0, "{r:?}");
        let style = Style {
            limits: Limits::Values {
                min: 0.0,
                max: 10.0,
            },
            scale: Scale::Linear,
            ..Style::default()
        };
        assert_eq!(
            (
                color_range(&values, &style).low,
                color_range(&values, &style).high
            ),
            (0.0, 10.0)
        );
    }

    #[test]
    fn log_limits_skip_zeros_and_constant_fields_get_a_range() {
        let values = [0.0f32, 10.0, 100.0, 1000.0];
        let style = Style {
            limits: Limits::Percentiles {
                low: 0.0,
                high: 100.0,
            },
            ..Style::default()
        };
        let r = color_range(&values, &style);
        assert!(
            (r.low - 1.0).abs() < 1e-9 && (r.high - 3.0).abs() < 1e-9,
            "{r:?}"
        );
        let r = color_range(
            &[5.0; 4],
            &Style {
                scale: Scale::Linear,
                ..Style::default()
            },
        );
        assert!(r.high > r.low);
    }

    #[test]
    fn field_figure_lists_every_layer() {
        let scene = Scene::default_scene();
        let grid = FieldGrid::cpu(&scene, GridSpec::new(scene.bounds, 40, 40).unwrap());
        let mut fig = FieldFigure::new(&grid);
        fig.obstacles = &scene.obstacles;
        fig.start = Some(scene.start);
        fig.goal = Some(scene.goal);
        fig.title = "t".into();
        let list = field_draw_list(&fig, &Style::default(), 400, 300).unwrap();
        assert!(list.heatmap.is_some() && list.heat_quads.len() == 2);
        assert!(list.texts.iter().any(|t| t.text == "t" && t.bold));
        assert!(list.texts.iter().any(|t| t.text == "goal"));
    }

    #[test]
    fn segments_are_clipped_to_the_plot() {
        let r = Rect {
            x: 0.0,
            y: 0.0,
            w: 10.0,
            h: 10.0,
        };
        assert_eq!(
            clip_segment([-5.0, 5.0], [5.0, 5.0], &r),
            Some(([0.0, 5.0], [5.0, 5.0]))
        );
        assert_eq!(clip_segment([-5.0, -5.0], [-1.0, 5.0], &r), None);
    }
}

//! Figures as draw lists: a field figure (heatmap, contours, flow, obstacles, paths, markers,
//! axes, colorbar, legend) and a line chart, both laid out by [`super::layout`].

mod arrows;
mod axes;
mod bodies;
mod chart;
mod legend;
mod robot;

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
use super::style::{
    default_lic_length, rgb8, ColormapColors, Layer, Layers, Limits, Rgba, Scale, ScaleFn, Style,
};
use super::text::{Fonts, HAlign, TextItem, VAlign};
use super::RenderError;
use vortex_apf_model::geometry::influence_outline;
use vortex_apf_model::grid::FieldGrid;
use vortex_apf_model::map::MapBodies;
use vortex_apf_model::scene::{Obstacle, Shape};

use arrows::draw_flow;
use axes::*;
use bodies::*;
pub use chart::{chart_draw_list, LineChart};
pub(crate) use legend::{draw_legend, endpoint_entries, LegendEntry};
use legend::{field_legend_entries, field_occupied};
pub(crate) use robot::{draw_body, pixel_direction, BodyLook};
pub use robot::{OrientedBody, TICK_SPACING_PX};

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
    /// A robot that faces one way at each point (a unicycle): heading chevrons along the path
    /// and its body at both ends. `None` for a point robot, which is drawn as a line alone.
    pub body: Option<OrientedBody>,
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
    /// A scene's obstacles, grown by the robot's radius as the scene holds them.
    pub obstacles: &'a [Obstacle],
    /// The robot's radius the obstacles are grown by (`robot.radius`): they are drawn as
    /// written.
    pub robot_radius: f64,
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
    /// Legend entries listed apart from `swatches`, below a rule: what the raster shows that is
    /// not one of its classes (a basin map's blocked starts).
    pub swatches_apart: Vec<(String, Rgba)>,
    /// Categorical cells drawn over the heatmap (the `map` layer).
    pub cells: Option<CellOverlay>,
    /// A map's bodies: arrows, streamlines and the LIC texture stay off its blocked cells as
    /// they stay off `obstacles`' bodies.
    pub map: Option<&'a MapBodies>,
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
            robot_radius: 0.0,
            start: None,
            goal: None,
            paths: Vec::new(),
            markers: Vec::new(),
            title: String::new(),
            colorbar_label: "potential".into(),
            raster: None,
            swatches: Vec::new(),
            swatches_apart: Vec::new(),
            cells: None,
            map: None,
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
        let bodies = (fig.obstacles, fig.robot_radius);
        draw_obstacles(&mut list, bodies, &frame.to_px, m, frame.ink_on_plot);
    }
    if layers.contains(Layer::Paths) {
        draw_paths(&mut list, fig, &frame);
    }
    draw_points(&mut list, fig, layers, &frame);
    if layers.contains(Layer::Paths) {
        robot::draw_robots(&mut list, fig, &frame);
    }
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
/// (not a raster's), grey alone otherwise; nothing inside the bodies.
fn lic_layer(fig: &FieldFigure, style: &Style, frame: &FieldFrame) -> LicLayer {
    let bounds = fig.grid.spec.bounds;
    let length = style
        .lic_length
        .unwrap_or_else(|| default_lic_length(bounds.size()));
    let tint = frame.shows_colors && fig.raster.is_none();
    let layer = LicLayer::new(fig.grid, fig.goal, frame.to_px, length, tint);
    let bodies = arrows::outside_bodies(fig, style);
    if bodies.is_empty() {
        return layer;
    }
    layer.kept_to(fig.grid, |p| bodies.contains(p))
}

#[cfg(test)]
mod tests;

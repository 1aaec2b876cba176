//! 3-D surface figures: a field grid's potential as a lit height-field mesh seen in perspective,
//! inside a box with grey back panes, grid lines and labelled axes, like the surface plots of
//! MATLAB or matplotlib.
//!
//! The mesh and every line that should hide behind it are drawn by the 3-D pass ([`pass`], with
//! a depth buffer and 4× multisampling). Text, markers and the legend are then drawn over it by
//! the ordinary [`FigureRenderer`], from a [`DrawList`] laid out with the same projection
//! ([`camera`]), so labels look exactly like those of the 2-D figures.
//!
//! ```
//! use vortex_apf_model::grid::{FieldGrid, GridSpec};
//! use vortex_apf_gpu::GpuContext;
//! use vortex_apf_render::surface::{render_surface, SurfaceFigure};
//! use vortex_apf_model::Scene;
//!
//! let scene = Scene::default_scene();
//! let grid = FieldGrid::cpu(&scene, GridSpec::new(scene.bounds, 64, 64)?);
//! let mut figure = SurfaceFigure::new(&grid);
//! figure.title = "Total potential".into();
//! let image = render_surface(&GpuContext::headless()?, &figure, 320, 240)?;
//! assert_eq!(image.dimensions(), (320, 240));
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

mod axes;
pub mod camera;
mod mesh;
pub mod pass;

use std::str::FromStr;

use glam::{DVec2, Vec3};
use image::RgbaImage;

use super::draw_list::{DrawList, MarkerShape};
use super::figure::{
    color_range, draw_legend, endpoint_entries, LegendEntry, Marker, PathOverlay, GOAL, HALO, INK,
    START,
};
use super::layout::{Metrics, Rect};
use super::style::{Colormap, Limits, Scale, ScaleFn, Style};
use super::text::{HAlign, TextItem, VAlign};
use super::{check_size, offscreen, FigureRenderer, RenderError, DEFAULT_TILE};
use camera::Projection;
pub use camera::View;
use pass::{LineInstance, MeshVertex, SurfaceGeometry, SurfacePass, SurfaceTargets};
use vortex_apf_gpu::GpuContext;
use vortex_apf_model::grid::{FieldGrid, GridSpec};

/// Where heights stop growing, so the potential's spikes at obstacles do not flatten the rest.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Clip {
    /// The highest value sets the top of the box.
    None,
    /// This percentile (0..=100) of the finite values.
    Percentile(f64),
    /// This value.
    Value(f64),
}

impl FromStr for Clip {
    type Err = RenderError;

    /// `none`, a percentile such as `p99`, or a value such as `5000`.
    fn from_str(s: &str) -> Result<Clip, RenderError> {
        let text = s.trim();
        let bad = |why: &str| {
            RenderError::BadInput(format!(
                "clip `{s}`: {why} (expected `none`, a percentile like `p99` or a value like `5000`)"
            ))
        };
        if text.eq_ignore_ascii_case("none") {
            return Ok(Clip::None);
        }
        if let Some(p) = text.strip_prefix('p') {
            let p: f64 = p.parse().map_err(|_| bad("not a number after `p`"))?;
            return if p > 0.0 && p <= 100.0 {
                Ok(Clip::Percentile(p))
            } else {
                Err(bad("a percentile must be above 0 and at most 100"))
            };
        }
        let v: f64 = text.parse().map_err(|_| bad("not a number"))?;
        if v.is_finite() {
            Ok(Clip::Value(v))
        } else {
            Err(bad("the value must be finite"))
        }
    }
}

/// How potential values become heights: a scale (linear or log), then the clip.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Heights {
    pub scale: Scale,
    pub clip: Clip,
}

impl Default for Heights {
    /// Linear and unclipped: the potential as it is.
    fn default() -> Heights {
        Heights {
            scale: Scale::Linear,
            clip: Clip::None,
        }
    }
}

/// What a surface figure shows. The world extent is the grid's bounds; the height is the grid's
/// potential.
#[derive(Debug, Clone, PartialEq)]
pub struct SurfaceFigure<'a> {
    pub grid: &'a FieldGrid,
    pub heights: Heights,
    pub view: View,
    pub colormap: Colormap,
    pub title: String,
    /// The vertical axis' name.
    pub z_label: String,
    /// Polylines laid on the surface (world x, y), listed in the legend.
    pub paths: Vec<PathOverlay>,
    /// Points marked on the surface, listed in the legend.
    pub markers: Vec<Marker>,
    pub start: Option<DVec2>,
    pub goal: Option<DVec2>,
}

impl<'a> SurfaceFigure<'a> {
    /// The grid's potential, linear, unclipped, from the default view.
    pub fn new(grid: &'a FieldGrid) -> SurfaceFigure<'a> {
        SurfaceFigure {
            grid,
            heights: Heights::default(),
            view: View::default(),
            colormap: Colormap::Viridis,
            title: String::new(),
            z_label: "potential".into(),
            paths: Vec::new(),
            markers: Vec::new(),
            start: None,
            goal: None,
        }
    }
}

/// Half the box's height, in units of half its longer horizontal side: a little flatter than a
/// cube, so slopes read as slopes.
const HALF_HEIGHT: f32 = 0.62;
/// Light from the upper left of the viewer, in the camera's frame (right, up, towards viewer).
const LIGHT_IN_VIEW: Vec3 = Vec3::new(-0.45, 0.55, 0.7);
const AMBIENT: f32 = 0.45;

/// The mapping between the world, heights and box space (x, y in about −1..1, z in
/// 0..2·[`HALF_HEIGHT`]).
#[derive(Debug, Clone, Copy, PartialEq)]
struct SurfaceBox {
    half: Vec3,
    world_min: DVec2,
    world_size: DVec2,
    /// The scale and the scaled heights at the floor and the top.
    scale: ScaleFn,
    low: f64,
    high: f64,
}

impl SurfaceBox {
    /// A world point at height `t` (0 at the floor, 1 at the top) in box space.
    fn point(&self, p: DVec2, t: f32) -> Vec3 {
        let u = (p - self.world_min) / self.world_size;
        Vec3::new(
            (2.0 * u.x as f32 - 1.0) * self.half.x,
            (2.0 * u.y as f32 - 1.0) * self.half.y,
            2.0 * self.half.z * t,
        )
    }

    /// Where a raw value sits between floor (0) and top (1), clipped.
    fn fraction(&self, value: f64) -> f32 {
        let s = self.scale.forward(value);
        if s.is_finite() {
            ((s - self.low) / (self.high - self.low)).clamp(0.0, 1.0) as f32
        } else {
            // A singular cell is a spike: as high as the clip allows.
            1.0
        }
    }

    /// The fraction of a scaled value, for ticks.
    fn fraction_of_scaled(&self, s: f64) -> f32 {
        ((s - self.low) / (self.high - self.low)) as f32
    }
}

/// The box for a figure's heights: its scaled floor and top from the clip (log heights start
/// at the 1st percentile), and its sides in proportion to the grid's bounds. Refuses a surface
/// with no finite value and a clip at or below its lowest value.
fn surface_box(fig: &SurfaceFigure) -> Result<SurfaceBox, RenderError> {
    let values = &fig.grid.potential;
    let finite = || values.iter().map(|&v| v as f64).filter(|v| v.is_finite());
    let lowest = finite().fold(f64::INFINITY, f64::min);
    if !lowest.is_finite() {
        return Err(RenderError::BadInput(
            "a surface needs at least one finite value".into(),
        ));
    }
    // Log heights start at the 1st percentile: the minimum (0 at the goal) is −∞ on a log scale.
    let low = if fig.heights.scale == Scale::Log {
        1.0
    } else {
        0.0
    };
    let limits = match fig.heights.clip {
        Clip::None => Limits::Percentiles { low, high: 100.0 },
        Clip::Percentile(p) => Limits::Percentiles { low, high: p },
        Clip::Value(v) if v > lowest => Limits::Values {
            min: lowest,
            max: v,
        },
        Clip::Value(v) => {
            return Err(RenderError::BadInput(format!(
                "clip {v} is at or below the surface's lowest value {lowest:.4e}"
            )))
        }
    };
    let range = color_range(
        values,
        &Style {
            scale: fig.heights.scale,
            limits,
            ..Style::default()
        },
    );
    let bounds = fig.grid.spec.bounds;
    let size = bounds.size();
    let longer = size.max_element();
    Ok(SurfaceBox {
        half: Vec3::new(
            (size.x / longer) as f32,
            (size.y / longer) as f32,
            HALF_HEIGHT,
        ),
        world_min: bounds.min,
        world_size: size,
        scale: range.scale,
        low: range.low,
        high: range.high,
    })
}

/// Lays out a surface figure: the 3-D pass' geometry and the labels drawn over it.
pub(crate) fn surface_layers(
    fig: &SurfaceFigure,
    width: u32,
    height: u32,
) -> Result<(SurfaceGeometry, DrawList), RenderError> {
    check_size(width, height)?;
    check_surface_grid(fig)?;
    let spec = fig.grid.spec;
    let sbox = surface_box(fig)?;
    let m = Metrics::for_size(width, height);
    let title_room = title_room(&fig.title, &m);
    let target = box_target(&m, title_room, width, height);
    let projection = Projection::fit(&fig.view, sbox.half, target, [width, height]);
    let fractions: Vec<f32> = fig
        .grid
        .potential
        .iter()
        .map(|&v| sbox.fraction(v as f64))
        .collect();

    let (mut vertices, mut indices) = mesh::height_field(&spec, &fractions, &sbox, fig.colormap);
    let frame = axes::AxesBox::new(&sbox, projection.eye);
    let mut lines = frame.panes(&mut vertices, &mut indices, &m);
    let mut list = DrawList::new(width, height);
    list.plot = Some(target);
    frame.label(&mut list, &projection, &m, &fig.z_label);

    let surface = Surface {
        spec: &spec,
        fractions: &fractions,
        sbox: &sbox,
        projection: &projection,
    };
    let mut occupied = drape_paths(fig, &surface, &m, &mut lines);
    mark_points(&mut list, fig, &surface, &m, &mut occupied);
    occupied.extend(mesh_samples(&vertices, &projection));
    let below_title = Rect {
        x: m.pad,
        y: title_room,
        w: width as f32 - 2.0 * m.pad,
        h: height as f32 - title_room - m.pad,
    };
    draw_legend(&mut list, &legend_entries(fig), &below_title, &m, &occupied);
    draw_title(&mut list, &fig.title, width, &m);

    let geometry = surface_geometry(&list, &projection, vertices, indices, lines);
    Ok((geometry, list))
}

/// Refuses a grid the mesh cannot be made of: fewer than 2×2 cells (no quad), or not one
/// potential per cell.
fn check_surface_grid(fig: &SurfaceFigure) -> Result<(), RenderError> {
    let spec = fig.grid.spec;
    if spec.width < 2 || spec.height < 2 || fig.grid.potential.len() != spec.cells() {
        return Err(RenderError::BadInput(format!(
            "a surface needs a grid of at least 2x2 cells with one value each (got {}x{}, {} values)",
            spec.width,
            spec.height,
            fig.grid.potential.len()
        )));
    }
    Ok(())
}

/// Pixels above the box kept for the title: just the padding for an untitled figure.
fn title_room(title: &str, m: &Metrics) -> f32 {
    if title.is_empty() {
        m.pad
    } else {
        m.title_font * 1.2 + 2.0 * m.pad
    }
}

/// The rectangle the projected box is fitted into: the figure below the title, less room
/// around the box for tick labels and axis names.
fn box_target(m: &Metrics, title_room: f32, width: u32, height: u32) -> Rect {
    let margin = 4.2 * m.font;
    Rect {
        x: margin + m.font,
        y: title_room + 0.6 * margin,
        w: width as f32 - 2.0 * margin - m.font,
        h: height as f32 - title_room - 1.6 * margin,
    }
}

/// The surface as laid out in the figure: the grid, its heights (as fractions of the box) and
/// the projection, which paths and markers need to sit on it.
struct Surface<'a> {
    spec: &'a GridSpec,
    fractions: &'a [f32],
    sbox: &'a SurfaceBox,
    projection: &'a Projection,
}

impl Surface<'_> {
    /// The figure pixel of the surface point above world point `p`.
    fn to_px(&self, p: DVec2) -> [f32; 2] {
        let t = mesh::sample(self.spec, self.fractions, p);
        self.projection.to_px(self.sbox.point(p, t))
    }
}

/// Adds each path to `lines`, draped over the surface with a dark halo under it, and returns
/// the pixels the paths cover (for placing the legend). Paths are drawn in 3-D so the surface
/// hides what lies behind it.
fn drape_paths(
    fig: &SurfaceFigure,
    surface: &Surface,
    m: &Metrics,
    lines: &mut Vec<LineInstance>,
) -> Vec<[f32; 2]> {
    let lift = 0.012 * surface.sbox.half.z;
    let mut occupied: Vec<[f32; 2]> = Vec::new();
    for path in &fig.paths {
        let points = mesh::drape(
            surface.spec,
            surface.fractions,
            surface.sbox,
            &path.points,
            lift,
        );
        occupied.extend(points.iter().map(|&p| surface.projection.to_px(p)));
        let width = 2.6 * m.line;
        for pair in points.windows(2) {
            lines.push(mesh::line(
                pair[0],
                pair[1],
                HALO,
                width + 2.0 * m.line,
                4e-4,
            ));
        }
        for pair in points.windows(2) {
            lines.push(mesh::line(pair[0], pair[1], path.color, width, 6e-4));
        }
    }
    occupied
}

/// Lists the markers, then the start and goal, where they sit on the surface, adding their
/// pixels to `occupied`. They are drawn over everything, like the 2-D figures' markers.
fn mark_points(
    list: &mut DrawList,
    fig: &SurfaceFigure,
    surface: &Surface,
    m: &Metrics,
    occupied: &mut Vec<[f32; 2]>,
) {
    let marker_size = m.font * 0.9;
    for marker in &fig.markers {
        let (shape, color) = marker.kind.look();
        let at = surface.to_px(marker.position);
        occupied.push(at);
        list.marker(shape, at, marker_size, color, INK);
    }
    for (at, color) in [(fig.start, START), (fig.goal, GOAL)] {
        if let Some(p) = at {
            let at = surface.to_px(p);
            occupied.push(at);
            list.marker(MarkerShape::Disc, at, marker_size * 1.15, color, [1.0; 4]);
        }
    }
}

/// About 2000 of the mesh's vertices (the box's panes included) in figure pixels. The legend
/// goes in a corner of the figure rather than of the box, which the surface fills: into
/// whichever corner the least of the surface and the box reaches.
fn mesh_samples<'a>(
    vertices: &'a [MeshVertex],
    projection: &'a Projection,
) -> impl Iterator<Item = [f32; 2]> + 'a {
    let stride = (vertices.len() / 2000).max(1);
    vertices
        .iter()
        .step_by(stride)
        .map(|v| projection.to_px(Vec3::from_array(v.position)))
}

/// The figure's title, bold and centred at the top; nothing for an untitled figure.
fn draw_title(list: &mut DrawList, title: &str, width: u32, m: &Metrics) {
    if !title.is_empty() {
        let mut t = TextItem::new(
            title,
            [0.5 * width as f32, m.pad],
            m.title_font,
            HAlign::Center,
            VAlign::Top,
        );
        t.bold = true;
        list.texts.push(t);
    }
}

/// What the 3-D pass draws: the mesh and lines, seen through `projection` and lit from a
/// light fixed to the camera, over the draw list's background.
fn surface_geometry(
    list: &DrawList,
    projection: &Projection,
    vertices: Vec<MeshVertex>,
    indices: Vec<u32>,
    lines: Vec<LineInstance>,
) -> SurfaceGeometry {
    let light = projection_light(projection);
    SurfaceGeometry {
        size: [list.width, list.height],
        background: list.background,
        to_clip: projection.to_clip,
        light: [light.x, light.y, light.z, AMBIENT],
        vertices,
        indices,
        lines,
    }
}

/// The legend's entries: each path, each marker label once, then the start and goal.
fn legend_entries(fig: &SurfaceFigure) -> Vec<LegendEntry> {
    let mut entries: Vec<LegendEntry> = fig
        .paths
        .iter()
        .map(|p| LegendEntry::line(&p.label, p.color))
        .collect();
    let mut labels: Vec<&str> = Vec::new();
    for marker in &fig.markers {
        if !labels.contains(&marker.label.as_str()) {
            labels.push(&marker.label);
            let (shape, color) = marker.kind.look();
            entries.push(LegendEntry::marker(&marker.label, shape, color, INK));
        }
    }
    entries.extend(endpoint_entries(fig.start.is_some(), fig.goal.is_some()));
    entries
}

/// The light's direction in box space, fixed relative to the camera so every view is lit alike.
fn projection_light(projection: &Projection) -> Vec3 {
    let back = projection.eye.normalize_or_zero();
    let right = Vec3::Z.cross(back).normalize_or_zero();
    let up = back.cross(right);
    (right * LIGHT_IN_VIEW.x + up * LIGHT_IN_VIEW.y + back * LIGHT_IN_VIEW.z).normalize()
}

/// Draws surface figures: the 3-D pass plus a [`FigureRenderer`] for the labels over it.
pub struct SurfaceRenderer {
    pass: SurfacePass,
}

impl SurfaceRenderer {
    /// The 3-D pass' pipelines, made once and shared by every surface figure drawn.
    pub fn new(device: &wgpu::Device) -> SurfaceRenderer {
        SurfaceRenderer {
            pass: SurfacePass::new(device),
        }
    }

    /// The figure, `width`×`height` pixels; `labels` must draw [`offscreen::FORMAT`] targets.
    pub fn render(
        &self,
        ctx: &GpuContext,
        labels: &FigureRenderer,
        fig: &SurfaceFigure,
        width: u32,
        height: u32,
    ) -> Result<RgbaImage, RenderError> {
        let (geometry, list) = surface_layers(fig, width, height)?;
        let surface = self.pass.prepare(&ctx.device, &geometry)?;
        let overlay = labels.prepare(&ctx.device, &ctx.queue, &list)?;
        let mut targets: Option<SurfaceTargets> = None;
        offscreen::render_tiles(
            ctx,
            [width, height],
            DEFAULT_TILE,
            |encoder, view, size, origin| {
                // Every tile but the last column and row has the same size: keep its targets.
                let t = targets
                    .take()
                    .filter(|t| t.size() == size)
                    .unwrap_or_else(|| SurfaceTargets::new(&ctx.device, size));
                self.pass
                    .draw(&ctx.queue, encoder, &t, view, size, origin, &surface);
                labels.draw_over(&ctx.queue, encoder, view, size, origin, &overlay);
                targets = Some(t);
            },
        )
    }
}

/// One surface figure on `ctx`, building the pipelines for it (for many figures, keep a
/// [`SurfaceRenderer`] and a [`FigureRenderer`]).
pub fn render_surface(
    ctx: &GpuContext,
    fig: &SurfaceFigure,
    width: u32,
    height: u32,
) -> Result<RgbaImage, RenderError> {
    let labels = FigureRenderer::new(&ctx.device, offscreen::FORMAT);
    SurfaceRenderer::new(&ctx.device).render(ctx, &labels, fig, width, height)
}

#[cfg(test)]
mod tests {
    use super::*;
    use vortex_apf_model::grid::GridSpec;
    use vortex_apf_model::scene::Scene;

    #[test]
    fn clips_parse() {
        assert_eq!("none".parse::<Clip>().unwrap(), Clip::None);
        assert_eq!("p99.5".parse::<Clip>().unwrap(), Clip::Percentile(99.5));
        assert_eq!("5e3".parse::<Clip>().unwrap(), Clip::Value(5000.0));
        for bad in ["p0", "p101", "lots", "inf", ""] {
            assert!(bad.parse::<Clip>().unwrap_err().is_bad_input(), "{bad}");
        }
    }

    #[test]
    fn clipped_heights_stop_at_the_top_and_low_clips_are_refused() {
        let scene = Scene::default_scene();
        let grid = FieldGrid::cpu(&scene, GridSpec::new(scene.bounds, 40, 40).unwrap());
        let mut fig = SurfaceFigure::new(&grid);
        fig.heights.clip = Clip::Value(10_000.0);
        let sbox = surface_box(&fig).unwrap();
        assert_eq!(sbox.fraction(1e12), 1.0);
        assert_eq!(sbox.fraction(f64::INFINITY), 1.0);
        assert!((sbox.fraction(5_000.0) - 0.5).abs() < 0.01);
        fig.heights.clip = Clip::Value(-1.0);
        assert!(surface_box(&fig).unwrap_err().is_bad_input());
    }

    #[test]
    fn layers_hold_the_mesh_the_panes_and_the_labels() {
        let scene = Scene::default_scene();
        let grid = FieldGrid::cpu(&scene, GridSpec::new(scene.bounds, 30, 20).unwrap());
        let mut fig = SurfaceFigure::new(&grid);
        fig.title = "t".into();
        fig.start = Some(scene.start);
        let (geometry, list) = surface_layers(&fig, 400, 300).unwrap();
        // 29×19 quads of two triangles, plus three panes of two.
        assert_eq!(geometry.indices.len(), (29 * 19 * 2 + 3 * 2) * 3);
        assert!(list.texts.iter().any(|t| t.text == "t" && t.bold));
        assert!(list.texts.iter().any(|t| t.text == "potential"));
        assert!(list.texts.iter().any(|t| t.text == "start"));
        assert!(surface_layers(&fig, 0, 300).is_err());
    }
}

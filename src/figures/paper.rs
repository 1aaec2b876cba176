//! The paper's figures 1–8 and the comparison of every planner, each as a drawing function and a
//! caption written from the study's own numbers (so both stay true on any scene).

use glam::DVec2;
use image::RgbaImage;

use super::painter::Painter;
use super::study::{SceneVariants, Study, COMPARED};
use super::FigureOptions;
use vortex_apf_model::field;
use vortex_apf_model::planner::{Outcome, PlanResult};
use vortex_apf_model::scene::{AttractiveLaw, Bounds, Direction, FieldMode, Obstacle, Scene};
use vortex_apf_render::figure::{FieldFigure, Marker, MarkerKind, PathOverlay};
use vortex_apf_render::layout::{Metrics, Rect, WorldToPixel};
use vortex_apf_render::panels::side_by_side;
use vortex_apf_render::surface::{Clip, Heights, SurfaceFigure};
use vortex_apf_render::text::{Fonts, HAlign, TextItem, VAlign};
use vortex_apf_render::{DrawList, Layer, Layers, RenderError, Rgba, Scale, Style};
use vortex_apf_viewer::overlays::{plan_color, plan_label, potential_label, scene_figure};

/// The start–goal line's colour: light, to stand out on the dark end of the colormap.
const GUIDE: Rgba = [0.96, 0.96, 0.96, 1.0];
/// Surfaces with obstacles are clipped here unless `--clip` says otherwise: the top percent of
/// cells are the spikes' narrow tips.
const SPIKE_CLIP: Clip = Clip::Percentile(99.0);

// ---- fig1–fig3: the three potentials as surfaces ----

pub(super) fn attractive(
    p: &Painter,
    s: &Study,
    o: &FigureOptions,
) -> Result<RgbaImage, RenderError> {
    let grid = p.grid(&s.scene.attraction_only(), o.mesh)?;
    let mut fig = surface(&grid, o, Clip::None);
    fig.title = "Attractive potential Uₐ".into();
    fig.z_label = "Uₐ".into();
    fig.goal = Some(s.scene.goal);
    p.surface(&fig, o.size)
}

pub(super) fn attractive_caption(s: &Study) -> String {
    let g = &s.scene.gains;
    let shape = match g.attractive {
        AttractiveLaw::Quadratic => "a paraboloid, Uₐ = ½ kₐ d²",
        AttractiveLaw::Conic => "a cone, Uₐ = kₐ d",
        AttractiveLaw::Hybrid => "a paraboloid near the goal that opens into a cone",
    };
    format!(
        "The attractive potential over the whole scene is {shape} in the distance d to the goal \
         (kₐ = {}); its lowest point is the goal at {}. The robot follows its downhill slope, \
         the attractive force, which points straight at the goal from everywhere.",
        g.k_a,
        point(s.scene.goal)
    )
}

pub(super) fn repulsive(
    p: &Painter,
    s: &Study,
    o: &FigureOptions,
) -> Result<RgbaImage, RenderError> {
    let grid = p.grid(&s.scene.repulsion_only(), o.mesh)?;
    let mut fig = surface(&grid, o, SPIKE_CLIP);
    fig.title = format!("Repulsive potential Uᵣ of the {}", obstacles_word(&s.scene));
    fig.z_label = "Uᵣ".into();
    p.surface(&fig, o.size)
}

pub(super) fn repulsive_caption(s: &Study) -> String {
    let g = &s.scene.gains;
    format!(
        "The repulsive potential of the {} (kᵣ = {}, influence distance ρ₀ = {}). Each obstacle \
         raises a spike that is exactly zero beyond ρ₀ and grows without bound towards the \
         obstacle; the heights are clipped at {} (unless the --clip option says otherwise) so the spikes \
         do not flatten everything else.",
        obstacles_word(&s.scene),
        g.k_r,
        g.rho0,
        clip_words(SPIKE_CLIP)
    )
}

pub(super) fn total(p: &Painter, s: &Study, o: &FigureOptions) -> Result<RgbaImage, RenderError> {
    let grid = p.grid(&s.scene, o.mesh)?;
    let mut fig = surface(&grid, o, bowl_clip(&s.scene));
    fig.title = "Total potential Uₜ = Uₐ + ΣUᵣ".into();
    fig.z_label = "Uₜ".into();
    fig.start = Some(s.scene.start);
    fig.goal = Some(s.scene.goal);
    p.surface(&fig, o.size)
}

pub(super) fn total_caption(s: &Study) -> String {
    format!(
        "The total potential is the sum of the two: the attractive bowl with the obstacles' \
         spikes standing on it. The spikes are cut off at the bowl's highest point ({}) unless \
         the --clip option says otherwise. Start (green) and goal (blue) are marked. Conventional APF \
         slides down this surface; the vortex field leaves the surface as it is and changes \
         only the direction in which the robot crosses it.",
        clip_words(bowl_clip(&s.scene))
    )
}

fn clip_words(clip: Clip) -> String {
    match clip {
        Clip::None => "no clipping".into(),
        Clip::Percentile(p) => format!("the {p}th percentile of the grid's values"),
        Clip::Value(v) => format!("Uₜ = {v:.0}"),
    }
}

/// Spikes of the total potential stop at the attractive bowl's highest point (a corner of the
/// bounds, since U_a grows with the distance to the goal), so the bowl is never cut.
fn bowl_clip(scene: &Scene) -> Clip {
    let b = scene.bounds;
    let corners = [
        b.min,
        b.max,
        DVec2::new(b.min.x, b.max.y),
        DVec2::new(b.max.x, b.min.y),
    ];
    let top = corners
        .iter()
        .map(|&c| field::attractive(&scene.gains, scene.goal, c).0)
        .fold(0.0, f64::max);
    if top > 0.0 {
        Clip::Value(top)
    } else {
        SPIKE_CLIP
    }
}

/// A surface figure of `grid` with the command line's view and height settings.
fn surface<'a>(
    grid: &'a vortex_apf_model::grid::FieldGrid,
    o: &FigureOptions,
    clip: Clip,
) -> SurfaceFigure<'a> {
    let mut fig = SurfaceFigure::new(grid);
    fig.view = o.view;
    fig.heights = Heights {
        scale: o.heights,
        clip: o.clip.unwrap_or(clip),
    };
    fig
}

// ---- fig4: the SAROG trap ----

pub(super) fn sarog(p: &Painter, s: &Study, o: &FigureOptions) -> Result<RgbaImage, RenderError> {
    let direction = s.scene.field.direction;
    let scene = s.scene.with_setup(FieldMode::Conventional, direction);
    let plan = s.plan(FieldMode::Conventional, direction);
    let trap = plan.trap.map(|t| Marker {
        position: t.position,
        kind: MarkerKind::Trap,
        label: "conventional APF stops".into(),
    });

    // Left: the path laid on the surface it descends, up to where it stops.
    let grid = p.grid(&scene, o.mesh)?;
    let mut left = surface(&grid, o, bowl_clip(&scene));
    left.title = "Conventional APF descending the total potential".into();
    left.z_label = "Uₜ".into();
    left.start = Some(scene.start);
    left.goal = Some(scene.goal);
    left.paths.push(PathOverlay {
        label: "conventional path".into(),
        points: plan.path.clone(),
        color: plan_color(FieldMode::Conventional, direction),
    });
    left.markers.extend(trap.clone());
    let left = p.surface(&left, o.size)?;

    // Right: a top view around the blocking obstacle with the conventional force's
    // streamlines, which run into the trap along the line and away from it across.
    let mut window = scene.clone();
    window.bounds = match s.blocking_obstacle() {
        Some(i) => {
            let o = &scene.obstacles[i];
            square_around(o.centroid(), 1.2 * (o.extent() + o.rho0))
        }
        None => square_around(
            scene.start.lerp(scene.goal, 0.5),
            0.2 * scene.bounds.size().max_element(),
        ),
    };
    // Obstacles are drawn only where their influence ring fits the window: the renderer does
    // not clip outlines to the plot.
    let inside: Vec<Obstacle> = scene
        .obstacles
        .iter()
        .filter(|o| {
            let reach = DVec2::splat(o.extent() + o.rho0);
            let (lo, hi) = (o.centroid() - reach, o.centroid() + reach);
            window.bounds.contains(lo) && window.bounds.contains(hi)
        })
        .cloned()
        .collect();
    let size = panel_of_two(o.size);
    let zoom = p.grid(&window, o.grid)?;
    let mut top = FieldFigure::new(&zoom);
    top.obstacles = &inside;
    top.title = "Seen from above, with the conventional force".into();
    top.colorbar_label = potential_label(Scale::Log);
    let guide = PathOverlay {
        label: "start–goal line".into(),
        points: vec![scene.start, scene.goal],
        color: GUIDE,
    };
    top.paths.extend(clip_line(&guide, &window.bounds));
    top.markers.extend(trap);
    let style = Style {
        layers: Layers::default()
            .with(Layer::Streamlines)
            .without(Layer::Arrows)
            .without(Layer::Endpoints),
        ..Style::default()
    };
    let right = p.field(&top, &style, size)?;
    Ok(side_by_side(&[left, right]))
}

pub(super) fn sarog_caption(s: &Study) -> String {
    let r = s.plan(FieldMode::Conventional, s.scene.field.direction);
    let line = match aligned_obstacle(s) {
        Some(k) => format!("Start, obstacle {k} and goal lie on one line."),
        None => "No obstacle lies on the start–goal line in this scene.".to_string(),
    };
    let stop = match r.trap {
        Some(t) => format!(
            "Left: descending the total potential from the start, conventional APF (red) stops \
             at {}, marked by the red cross, in front of the obstacle's spike, where attraction and repulsion \
             cancel. Right: the same place from above, with the conventional force's \
             streamlines and the start–goal line (white). Along the line the stopping point is \
             the lowest one; across it the potential falls away on both sides, so it is a \
             saddle of Uₜ, but a robot that starts on the line is pushed only along it and \
             never leaves it.",
            point(t.position)
        ),
        None => format!(
            "Conventional APF does not get trapped here: it {}.",
            outcome_words(r)
        ),
    };
    format!("{line} {stop}")
}

// ---- fig5: the vortex field's direction ----

pub(super) fn vortex_direction(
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
        fig.title = format!("Vortex field around obstacle {}, {words}", index + 1);
        fig.colorbar_label = "Uᵣ (log scale)".into();
        panels.push(p.field(&fig, &style, panel_of_two(o.size))?);
    }
    Ok(side_by_side(&panels))
}

pub(super) fn vortex_direction_caption(s: &Study) -> String {
    let k = s.blocking_obstacle().map_or(1, |i| i + 1);
    format!(
        "Direction of the vortex field of obstacle {k} alone: its repulsive force turned by a \
         right angle, clockwise (left) or counter-clockwise (right). The colours show the \
         repulsive potential, whose strength the vortex field keeps; only the direction changes, \
         so within ρ₀ (dashed) the field circles the obstacle instead of pushing away from it, \
         and beyond ρ₀ it is zero."
    )
}

// ---- fig6: the configuration space ----

pub(super) fn configuration(
    p: &Painter,
    s: &Study,
    o: &FigureOptions,
) -> Result<RgbaImage, RenderError> {
    let scene = &s.scene;
    let grid = p.grid(scene, 16)?;
    let mut fig = FieldFigure::new(&grid);
    fig.obstacles = &scene.obstacles;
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

pub(super) fn configuration_caption(s: &Study) -> String {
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

// ---- fig7, fig8 and the comparison: paths over the total potential ----

pub(super) fn conventional(
    p: &Painter,
    s: &Study,
    o: &FigureOptions,
) -> Result<RgbaImage, RenderError> {
    let direction = s.scene.field.direction;
    path_panel(
        p,
        s,
        o,
        o.size,
        FieldMode::Conventional,
        direction,
        "Conventional APF",
    )
}

pub(super) fn conventional_caption(s: &Study) -> String {
    let r = s.plan(FieldMode::Conventional, s.scene.field.direction);
    let near = nearest_obstacle(r)
        .map(|(k, c)| format!(", {c:.1} from obstacle {k}"))
        .unwrap_or_default();
    format!(
        "Path of conventional APF (red) over the total potential, with the conventional force's \
         directions as arrows: it {}{near}. Saddles of the field are orange diamonds.",
        outcome_words(r)
    )
}

pub(super) fn vortex(p: &Painter, s: &Study, o: &FigureOptions) -> Result<RgbaImage, RenderError> {
    let size = panel_of_two(o.size);
    let panel = |direction, title| path_panel(p, s, o, size, FieldMode::Vortex, direction, title);
    let cw = panel(Direction::Cw, "Vortex APF, clockwise")?;
    let ccw = panel(Direction::Ccw, "Vortex APF, counter-clockwise")?;
    Ok(side_by_side(&[cw, ccw]))
}

pub(super) fn vortex_caption(s: &Study) -> String {
    let describe = |direction: Direction, words: &str| {
        let r = s.plan(FieldMode::Vortex, direction);
        let passes = s
            .blocking_obstacle()
            .and_then(|blocking| {
                nearest_obstacle_except(r, blocking).map(|(k, _)| {
                    format!(", passing obstacle {} on obstacle {k}'s side", blocking + 1)
                })
            })
            .unwrap_or_default();
        format!(
            "turning {words} ({}) it {}{passes}",
            direction,
            outcome_words(r)
        )
    };
    format!(
        "Paths of APF with the vortex field in place of the repulsion, with the vortex-mode \
         force as arrows: {}; {}.",
        describe(Direction::Cw, "clockwise"),
        describe(Direction::Ccw, "counter-clockwise")
    )
}

pub(super) fn comparison(
    p: &Painter,
    s: &Study,
    o: &FigureOptions,
) -> Result<RgbaImage, RenderError> {
    let grid = p.grid(&s.scene, o.grid)?;
    let plans: Vec<PlanResult> = COMPARED
        .iter()
        .map(|&(mode, direction)| s.plan(mode, direction).clone())
        .collect();
    // No arrows: the force differs from mode to mode, the potential does not.
    let style = Style {
        layers: Layers::default().without(Layer::Arrows),
        ..Style::default()
    };
    let mut fig = scene_figure(&grid, &s.scene, &plans, &style);
    fig.title = format!("Every planner on scene {}", s.scene.name);
    // The field's critical points depend on the mode; only the traps belong to every path.
    fig.markers.retain(|m| m.kind == MarkerKind::Trap);
    // The paths share their first stretch: nested bands keep every one of them in sight.
    fig.stacked_paths = true;
    let avoid = occupied(&fig);
    let bounds = s.scene.bounds;
    p.field_with(&fig, &style, o.size, |list| {
        number_obstacles(list, &s.scene, bounds, &avoid)
    })
}

pub(super) fn comparison_caption(s: &Study) -> String {
    let lines: Vec<String> = COMPARED
        .iter()
        .map(|&(mode, direction)| {
            let r = s.plan(mode, direction);
            let name = plan_label(r);
            let name = name.split(':').next().unwrap_or_default().to_string();
            format!("{name} {}", outcome_words(r))
        })
        .collect();
    format!(
        "Every planner set-up on the same total potential: {}. The table below gives the \
         numbers.",
        lines.join("; ")
    )
}

/// One planner's path over the total potential, with that mode's force as arrows.
#[allow(clippy::too_many_arguments)]
fn path_panel(
    p: &Painter,
    s: &Study,
    o: &FigureOptions,
    size: (u32, u32),
    mode: FieldMode,
    direction: Direction,
    title: &str,
) -> Result<RgbaImage, RenderError> {
    let scene = s.scene.with_setup(mode, direction);
    let grid = p.grid(&scene, o.grid)?;
    let plan = s.plan(mode, direction).clone();
    let style = Style::default();
    let mut fig = scene_figure(&grid, &scene, std::slice::from_ref(&plan), &style);
    fig.title = format!("{title}: {}", outcome_title(&plan));
    let avoid = occupied(&fig);
    let bounds = scene.bounds;
    p.field_with(&fig, &style, size, |list| {
        number_obstacles(list, &scene, bounds, &avoid)
    })
}

// ---- shared helpers ----

/// The world→pixel map of a field figure's plot.
fn plot_transform(list: &DrawList, bounds: Bounds) -> WorldToPixel {
    WorldToPixel {
        world_min: bounds.min,
        world_max: bounds.max,
        rect: list.plot.unwrap_or(Rect {
            x: 0.0,
            y: 0.0,
            w: list.width as f32,
            h: list.height as f32,
        }),
    }
}

/// Numbers the obstacles from 1, as the paper's text does, beside each on the diagonal that
/// keeps the number farthest from `avoid` (world points: paths, markers).
fn number_obstacles(list: &mut DrawList, scene: &Scene, bounds: Bounds, avoid: &[DVec2]) {
    let to_px = plot_transform(list, bounds);
    let m = Metrics::for_size(list.width, list.height);
    let avoid: Vec<[f32; 2]> = avoid.iter().map(|&p| to_px.map(p)).collect();
    for (i, o) in scene.obstacles.iter().enumerate() {
        let [x, y] = to_px.map(o.centroid());
        let r = o.extent() as f32 * to_px.scale_x() + 0.45 * m.font;
        // Centre of the number for each diagonal, and its alignment there.
        let sides = [
            (1.0, 1.0, HAlign::Left, VAlign::Top),
            (-1.0, 1.0, HAlign::Right, VAlign::Top),
            (1.0, -1.0, HAlign::Left, VAlign::Baseline),
            (-1.0, -1.0, HAlign::Right, VAlign::Baseline),
        ];
        let clearance = |&(sx, sy, _, _): &(f32, f32, HAlign, VAlign)| {
            let c = [x + sx * (r + 0.3 * m.font), y + sy * (r + 0.4 * m.font)];
            avoid
                .iter()
                .map(|p| (p[0] - c[0]).powi(2) + (p[1] - c[1]).powi(2))
                .fold(f32::INFINITY, f32::min)
        };
        let (sx, sy, h, v) = sides
            .iter()
            .copied()
            .max_by(|a, b| clearance(a).total_cmp(&clearance(b)))
            .unwrap_or(sides[0]);
        let anchor = [x + sx * r, y + sy * r];
        let label = (i + 1).to_string();
        // A pale tab behind the number keeps it readable over paths and the heatmap.
        let fonts = Fonts::get();
        let (w, cap) = (fonts.width(&label, m.font, true), fonts.cap_height(m.font));
        let left = if sx > 0.0 { anchor[0] } else { anchor[0] - w };
        let top = if sy > 0.0 { anchor[1] } else { anchor[1] - cap };
        let pad = 0.25 * m.font;
        let tab = Rect {
            x: left - pad,
            y: top - pad,
            w: w + 2.0 * pad,
            h: cap + 2.0 * pad,
        };
        list.rect(tab, [1.0, 1.0, 1.0, 0.75], 0.0, [0.0; 4], pad);
        let mut t = TextItem::new(label, anchor, m.font, h, v);
        t.bold = true;
        list.texts.push(t);
    }
}

/// Everything drawn on a field figure's plot that a label should not cover.
fn occupied(fig: &FieldFigure) -> Vec<DVec2> {
    let mut points: Vec<DVec2> = fig
        .paths
        .iter()
        .flat_map(|p| p.points.iter().copied())
        .collect();
    points.extend(fig.markers.iter().map(|m| m.position));
    points.extend(fig.start.iter().chain(fig.goal.iter()));
    points
}

/// One panel of a two-panel figure: no wider than a square plot with its colorbar needs, so
/// the pair is not mostly margin.
pub(super) fn panel_of_two((w, h): (u32, u32)) -> (u32, u32) {
    (w.min(h + h / 5), h)
}

/// "trapped after 203 steps", for a panel's title.
pub(super) fn outcome_title(r: &PlanResult) -> String {
    match r.outcome {
        Outcome::Reached => format!("reached the goal in {} steps", r.iterations),
        other => format!(
            "{} after {} steps",
            other.name().replace('_', " "),
            r.iterations
        ),
    }
}

/// `line` (two points) cut to `bounds`, if any of it lies inside.
fn clip_line(line: &PathOverlay, bounds: &Bounds) -> Option<PathOverlay> {
    let (a, b) = (line.points[0], line.points[1]);
    let d = b - a;
    let (mut t0, mut t1) = (0.0f64, 1.0f64);
    for (p, q) in [
        (-d.x, a.x - bounds.min.x),
        (d.x, bounds.max.x - a.x),
        (-d.y, a.y - bounds.min.y),
        (d.y, bounds.max.y - a.y),
    ] {
        if p == 0.0 {
            if q < 0.0 {
                return None;
            }
        } else if p < 0.0 {
            t0 = t0.max(q / p);
        } else {
            t1 = t1.min(q / p);
        }
    }
    (t0 < t1).then(|| PathOverlay {
        points: vec![a + t0 * d, a + t1 * d],
        ..line.clone()
    })
}

fn square_around(centre: DVec2, half: f64) -> Bounds {
    Bounds {
        min: centre - DVec2::splat(half),
        max: centre + DVec2::splat(half),
    }
}

/// The obstacle (numbered from 1) whose body the start–goal segment crosses, if one does.
fn aligned_obstacle(s: &Study) -> Option<usize> {
    let i = s.blocking_obstacle()?;
    let o = &s.scene.obstacles[i];
    let (a, b) = (s.scene.start, s.scene.goal);
    let ab = b - a;
    let t = ((o.centroid() - a).dot(ab) / ab.length_squared()).clamp(0.0, 1.0);
    let miss = o.centroid().distance(a + t * ab);
    (miss <= o.extent() + s.scene.gains.rho_min).then_some(i + 1)
}

/// The obstacle (numbered from 1) the path came closest to, and how close.
fn nearest_obstacle(r: &PlanResult) -> Option<(usize, f64)> {
    r.min_clearance
        .iter()
        .enumerate()
        .min_by(|a, b| a.1.total_cmp(b.1))
        .map(|(i, &c)| (i + 1, c))
}

/// Like [`nearest_obstacle`], ignoring obstacle `skip` (counted from 0).
fn nearest_obstacle_except(r: &PlanResult, skip: usize) -> Option<(usize, f64)> {
    r.min_clearance
        .iter()
        .enumerate()
        .filter(|(i, _)| *i != skip)
        .min_by(|a, b| a.1.total_cmp(b.1))
        .map(|(i, &c)| (i + 1, c))
}

/// "reaches the goal in 312 steps", "is trapped after 203 steps, 89.8 from the goal", …
pub(super) fn outcome_words(r: &PlanResult) -> String {
    let far = format!("{:.1} from the goal", r.distance_to_goal);
    match r.outcome {
        Outcome::Reached => format!("reaches the goal in {} steps", r.iterations),
        Outcome::Trapped => format!("is trapped after {} steps, {far}", r.iterations),
        Outcome::Collided => format!("collides after {} steps, {far}", r.iterations),
        Outcome::IterationLimit => format!("runs out of its {} steps, {far}", r.iterations),
    }
}

/// "(250, 150)", with decimals only where the coordinates have them.
pub(super) fn point(p: DVec2) -> String {
    let num = |v: f64| {
        if (v - v.round()).abs() < 1e-9 {
            format!("{v:.0}")
        } else {
            format!("{v:.1}")
        }
    };
    format!("({}, {})", num(p.x), num(p.y))
}

fn obstacles_word(scene: &Scene) -> String {
    match scene.obstacles.len() {
        1 => "obstacle".to_string(),
        n => format!("{n} obstacles"),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lines_are_cut_to_the_window() {
        let line = PathOverlay {
            label: "l".into(),
            points: vec![DVec2::new(-10.0, 5.0), DVec2::new(20.0, 5.0)],
            color: GUIDE,
        };
        let window = square_around(DVec2::new(5.0, 5.0), 5.0);
        let cut = clip_line(&line, &window).unwrap();
        assert_eq!(cut.points, [DVec2::new(0.0, 5.0), DVec2::new(10.0, 5.0)]);
        let away = square_around(DVec2::new(5.0, 50.0), 5.0);
        assert!(clip_line(&line, &away).is_none());
    }

    #[test]
    fn captions_tell_the_paper_scene_as_it_is() {
        let study = Study::new(&Scene::default_scene());
        assert!(
            sarog_caption(&study).contains("obstacle 2"),
            "{}",
            sarog_caption(&study)
        );
        let conv = conventional_caption(&study);
        assert!(
            conv.contains("trapped") && conv.contains("obstacle 2"),
            "{conv}"
        );
        let vortex = vortex_caption(&study);
        assert!(
            vortex.contains("obstacle 3's side") && vortex.contains("obstacle 1's side"),
            "{vortex}"
        );
        assert_eq!(point(DVec2::new(250.0, 150.5)), "(250, 150.5)");
    }
}

//! Animations of a scene (`vortex-apf animate`): each planner's robot moving along its path at a
//! common speed ([`timeline`]), optionally with tracers carried by the field ([`tracers`]), over
//! the field figure `render` draws. The still part (heatmap, LIC, obstacles, axes, colorbar) is
//! drawn once, or for a moving scene once a frame, keeping the LIC texture where the field did
//! not change; each frame draws what moves over it on the GPU, reads it back and hands it to
//! the GIF or APNG encoder, which keeps only the frame before it.

pub mod timeline;
pub mod tracers;

use std::borrow::Cow;
use std::path::PathBuf;
use std::time::{Duration, Instant};

use crate::figure_file::default_grid_spec;
use timeline::Timeline;
use tracers::Tracers;
use vortex_apf_gpu::evaluator::{placement, Backend, Evaluator};
use vortex_apf_gpu::GpuContext;
use vortex_apf_model::obstacle_index::ObstacleIndex;
use vortex_apf_model::planner;
use vortex_apf_model::scene::{FieldMode, Scene};
use vortex_apf_render::animation::{
    write_animation_atomic, AnimationFormat, AnimationSpec, MAX_FPS,
};
use vortex_apf_render::figure::{field_draw_list, MarkerKind};
use vortex_apf_render::layout::WorldToPixel;
use vortex_apf_render::motion::{motion_draw_list, trail_color, Backdrop, Motion};
use vortex_apf_render::png::check_output_path;
use vortex_apf_render::{
    check_size, offscreen, FigureRenderer, KeptLic, Layer, Layers, RenderError, Rgba, Style,
    DEFAULT_TILE,
};
use vortex_apf_viewer::overlays::{plan_modes, scene_figure};

/// Longest animation accepted, in seconds.
pub const MAX_SECONDS: f64 = 120.0;
/// Most tracers accepted.
pub const MAX_PARTICLES: usize = 20_000;
/// Tracers move this many times faster than the robots: fast enough to read as flow.
const TRACER_SPEEDUP: f64 = 1.5;

/// What `animate` draws, besides the scene.
#[derive(Debug, Clone)]
pub struct AnimationRequest {
    /// A `.gif` or `.png` (APNG) file.
    pub out: PathBuf,
    pub width: u32,
    pub height: u32,
    pub fps: u32,
    pub seconds: f64,
    /// One robot per mode, each in the scene's direction.
    pub modes: Vec<FieldMode>,
    pub particles: usize,
    /// The backdrop's look; `paths` shows the trails, `markers` the traps, `legend` the legend.
    pub style: Style,
    pub backend: Backend,
}

impl AnimationRequest {
    /// A short, small animation of conventional against vortex with tracers, as the figure
    /// set's report shows: 5 s at 15 fps, at most 640 pixels wide.
    pub fn preview(out: PathBuf, (width, height): (u32, u32), backend: Backend) -> Self {
        let scale = (640.0 / width as f64).min(1.0);
        AnimationRequest {
            out,
            width: (width as f64 * scale).round() as u32,
            height: (height as f64 * scale).round().max(1.0) as u32,
            fps: 15,
            seconds: 5.0,
            modes: vec![FieldMode::Conventional, FieldMode::Vortex],
            particles: 150,
            style: Style {
                layers: default_layers(),
                ..Style::default()
            },
            backend,
        }
    }
}

/// The layers an animation shows unless told otherwise: the potential tinted by its LIC
/// texture, the obstacles, start and goal, the trails and traps, the frame and the legend.
pub fn default_layers() -> Layers {
    crate::options::lic_layers()
}

/// What was written, for the command's closing line.
#[derive(Debug, Clone)]
pub struct AnimationWritten {
    pub frames: u32,
    pub bytes: u64,
    /// Computing and drawing the backdrops (field, LIC): once for a still scene, every frame
    /// for a moving one.
    pub backdrop: Duration,
    /// Drawing and reading back the frames.
    pub drawing: Duration,
    /// Quantising, compressing and writing the frames.
    pub encoding: Duration,
    pub adapter: String,
    /// Where the backdrop's field was computed when not on the adapter.
    pub placement: Option<String>,
}

/// The number of frames `fps` and `seconds` make, refusing values out of range.
pub fn frame_count(fps: u32, seconds: f64) -> Result<u32, RenderError> {
    if fps == 0 || fps > MAX_FPS {
        return Err(RenderError::BadInput(format!(
            "--fps {fps}: expected 1 to {MAX_FPS} frames per second"
        )));
    }
    if !(seconds.is_finite() && seconds > 0.0 && seconds <= MAX_SECONDS) {
        return Err(RenderError::BadInput(format!(
            "--seconds {seconds}: expected more than 0 and at most {MAX_SECONDS}"
        )));
    }
    Ok(((fps as f64 * seconds).round() as u32).max(1))
}

/// Refuses a request that cannot be drawn, before any work: the file's extension and folder,
/// the size, the frame rate and length, the number of tracers.
pub fn check_request(request: &AnimationRequest) -> Result<(AnimationFormat, u32), RenderError> {
    let format = AnimationFormat::of_path(&request.out)?;
    check_output_path(&request.out)?;
    check_size(request.width, request.height)?;
    let frames = frame_count(request.fps, request.seconds)?;
    if request.particles > MAX_PARTICLES {
        return Err(RenderError::BadInput(format!(
            "--particles {}: at most {MAX_PARTICLES}",
            request.particles
        )));
    }
    if request.modes.is_empty() {
        return Err(RenderError::BadInput(
            "--modes: name at least one mode".into(),
        ));
    }
    Ok((format, frames))
}

/// Draws the animation into `request.out`, calling `progress(frames done)` after each frame. A
/// moving scene's field is computed and drawn anew for every frame, at the scene time the
/// frame shows ([`scene_time`]); a still scene's backdrop is drawn once.
pub fn write_animation(
    scene: &Scene,
    request: &AnimationRequest,
    progress: &mut dyn FnMut(u32),
) -> Result<AnimationWritten, RenderError> {
    check_request(request)?;
    let ctx = GpuContext::headless()?;
    let renderer = FigureRenderer::new(&ctx.device, offscreen::FORMAT);
    write_animation_on(&ctx, &renderer, scene, request, progress)
}

/// [`write_animation`] on a device and renderer already open (a figure set's): opening a device
/// and building the pipelines again would cost a software adapter a good part of a second.
pub fn write_animation_on(
    ctx: &GpuContext,
    renderer: &FigureRenderer,
    scene: &Scene,
    request: &AnimationRequest,
    progress: &mut dyn FnMut(u32),
) -> Result<AnimationWritten, RenderError> {
    let (format, frames) = check_request(request)?;
    let (timeline, view) = plan_timeline(scene, request);
    let scene = &view;
    let mut backdrops = Backdrops::new(ctx, renderer, scene, request, &timeline)?;
    // A still scene's tracers move in one index; a moving scene's in each frame's snapshot.
    let still_index = (!scene.moves()).then(|| ObstacleIndex::new(scene));
    let first = scene.snapshot();
    let mut tracers = Tracers::new(&ObstacleIndex::new(&first), request.particles);
    let spec = AnimationSpec {
        width: request.width,
        height: request.height,
        fps: request.fps,
        frames,
        exact_colors: exact_colors(&timeline),
    };
    let (mut drawing, mut encoding) = (Duration::ZERO, Duration::ZERO);
    write_animation_atomic(&request.out, format, &spec, |push| {
        let dt = 1.0 / request.fps as f64;
        for k in 0..frames {
            let t = k as f64 * dt;
            let (backdrop, now) = backdrops.at(t)?;
            let drawn = Instant::now();
            let motion = frame_motion(&timeline, request.style.layers, &tracers, t);
            let list = motion_draw_list(backdrop, &motion);
            let frame = renderer.prepare(&ctx.device, &ctx.queue, &list)?;
            let image = offscreen::render_tiled(ctx, renderer, &frame, DEFAULT_TILE)?;
            let encoded = Instant::now();
            drawing += encoded - drawn;
            push(&image)?;
            encoding += encoded.elapsed();
            let frame_index;
            let index = match &still_index {
                Some(index) => index,
                None => {
                    frame_index = ObstacleIndex::new(&now);
                    &frame_index
                }
            };
            tracers.advance(index, dt, TRACER_SPEEDUP * timeline.speed * dt);
            progress(k + 1);
        }
        Ok(())
    })?;
    let bytes = std::fs::metadata(&request.out).map_or(0, |m| m.len());
    Ok(AnimationWritten {
        frames,
        bytes,
        backdrop: backdrops.spent,
        drawing,
        encoding,
        adapter: format!("{} ({})", ctx.info.name, ctx.info.backend),
        placement: placement(&ctx.info, request.backend),
    })
}

/// The robots' timeline, and the scene whose field the frames show: the scene's own, or for a
/// crowd (every robot moving in time) the world toward the first robot's goal.
fn plan_timeline(scene: &Scene, request: &AnimationRequest) -> (Timeline, Scene) {
    if let Some(crowd) = &scene.crowd {
        let plan = planner::plan_crowd(scene);
        let speed = scene.planner.speed;
        let timeline = Timeline::crowd(&plan, crowd, request.seconds, speed);
        return (timeline, planner::robot_scenes(scene).swap_remove(0));
    }
    let plans = plan_modes(scene, &request.modes);
    let radius = scene.robot.radius;
    let timeline = Timeline::new(&plans, request.seconds, (radius > 0.0).then_some(radius));
    (timeline, scene.clone())
}

/// The scene time that animation time `t` shows. The robots follow their paths at the
/// timeline's common speed; in a moving scene every step is `planner.step` long and lasts
/// `step / speed` seconds, so a robot `s` along its path is `s / speed` seconds into its run.
pub fn scene_time(scene: &Scene, timeline: &Timeline, t: f64) -> f64 {
    scene.time + timeline.speed * t / scene.planner.speed
}

/// What moves in the frame at `t`: the robots with their trails (as the layers ask) and the
/// tracers.
fn frame_motion(timeline: &Timeline, layers: Layers, tracers: &Tracers, t: f64) -> Motion {
    let mut motion = Motion::default();
    if layers.contains(Layer::Paths) {
        motion.movers = (0..timeline.tracks.len())
            .map(|i| timeline.mover(i, t))
            .collect();
        if !layers.contains(Layer::Markers) {
            motion.movers.iter_mut().for_each(|m| m.trapped = false);
        }
    }
    motion.tracers = tracers.tails();
    motion
}

/// The frames' backdrops: a still scene's, drawn once; a moving scene's, drawn for each frame
/// from its snapshot then.
struct Backdrops<'a> {
    ctx: &'a GpuContext,
    renderer: &'a FigureRenderer,
    scene: &'a Scene,
    request: &'a AnimationRequest,
    timeline: &'a Timeline,
    current: Backdrop,
    /// A moving scene's LIC texture, redrawn each frame only where its field changed: a body
    /// moves the field near it alone, and the LIC pass is most of a frame's drawing.
    kept: Option<KeptLic>,
    /// Time spent computing and drawing backdrops.
    spent: Duration,
}

impl<'a> Backdrops<'a> {
    fn new(
        ctx: &'a GpuContext,
        renderer: &'a FigureRenderer,
        scene: &'a Scene,
        request: &'a AnimationRequest,
        timeline: &'a Timeline,
    ) -> Result<Self, RenderError> {
        let started = Instant::now();
        let mut kept = scene
            .moves()
            .then(|| renderer.keep_lic(&ctx.device, request.width, request.height))
            .flatten();
        let current = draw_backdrop(
            ctx,
            renderer,
            &scene.snapshot(),
            request,
            timeline,
            kept.as_mut(),
        )?;
        Ok(Backdrops {
            ctx,
            renderer,
            scene,
            request,
            timeline,
            current,
            kept,
            spent: started.elapsed(),
        })
    }

    /// The backdrop of the frame at animation time `t`, and the still scene it shows.
    fn at(&mut self, t: f64) -> Result<(&Backdrop, Cow<'a, Scene>), RenderError> {
        if !self.scene.moves() {
            return Ok((&self.current, Cow::Borrowed(self.scene)));
        }
        let started = Instant::now();
        let now = self.scene.at(scene_time(self.scene, self.timeline, t));
        self.current = draw_backdrop(
            self.ctx,
            self.renderer,
            &now,
            self.request,
            self.timeline,
            self.kept.as_mut(),
        )?;
        self.spent += started.elapsed();
        Ok((&self.current, Cow::Owned(now)))
    }
}

/// The still part of every frame: the scene's field figure with the request's layers, less
/// what moves (paths, traps) and the legend, which each frame draws itself. Its LIC layer is
/// drawn through `kept` where given.
fn draw_backdrop(
    ctx: &GpuContext,
    renderer: &FigureRenderer,
    scene: &Scene,
    request: &AnimationRequest,
    timeline: &Timeline,
    kept: Option<&mut KeptLic>,
) -> Result<Backdrop, RenderError> {
    let evaluator = Evaluator::on(ctx, request.backend);
    let grid = evaluator.field(
        scene,
        default_grid_spec(scene, request.width, request.height)?,
    )?;
    let style = Style {
        layers: request.style.layers.without(Layer::Legend),
        ..request.style.clone()
    };
    let mut figure = scene_figure(&grid, scene, &[], &style);
    let names: Vec<&str> = timeline.tracks.iter().map(|t| t.name.as_str()).collect();
    figure.title = format!("Scene {} — {}", scene.name, names.join(" vs "));
    figure.markers.retain(|m| m.kind != MarkerKind::Trap);
    let list = field_draw_list(&figure, &style, request.width, request.height)?;
    let prepared = match kept {
        Some(kept) => renderer.prepare_kept(&ctx.device, &ctx.queue, &list, kept)?,
        None => renderer.prepare(&ctx.device, &ctx.queue, &list)?,
    };
    let image = offscreen::render_tiled(ctx, renderer, &prepared, DEFAULT_TILE)?;
    let to_px = WorldToPixel {
        world_min: scene.bounds.min,
        world_max: scene.bounds.max,
        rect: list.plot.expect("a field figure has a plot"),
    };
    let mut backdrop = Backdrop::new(&image, to_px, request.style.layers.contains(Layer::Legend));
    backdrop.occupied = timeline
        .tracks
        .iter()
        .flat_map(|t| t.path.iter())
        .chain([scene.start, scene.goal].iter())
        .map(|&p| to_px.map(p))
        .collect();
    Ok(backdrop)
}

/// Colours a GIF keeps exact: the robots' (so a robot can be found by its colour), their
/// trails', the trap marker's and white.
fn exact_colors(timeline: &Timeline) -> Vec<[u8; 3]> {
    let bytes = |c: Rgba| [c[0], c[1], c[2]].map(|v| (v * 255.0).round() as u8);
    let mut colors: Vec<[u8; 3]> = timeline
        .tracks
        .iter()
        .flat_map(|t| [bytes(t.color), bytes(trail_color(t.color))])
        .collect();
    colors.push(bytes(MarkerKind::Trap.look().1));
    colors.push([255, 255, 255]);
    colors
}

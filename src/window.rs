//! The window: winit events in, [`ViewerState`] updated, the field recomputed on the GPU when the
//! scene or view changed, and the same figure as `render` drawn to the window's surface.

use std::path::PathBuf;
use std::sync::Arc;
use std::time::{Duration, Instant};

use glam::DVec2;
use winit::application::ApplicationHandler;
use winit::dpi::PhysicalSize;
use winit::event::{ElementState, KeyEvent, MouseButton, MouseScrollDelta, WindowEvent};
use winit::event_loop::{ActiveEventLoop, ControlFlow, EventLoop};
use winit::keyboard::{Key, ModifiersState, NamedKey};
use winit::window::{Window, WindowId};

use vortex_apf_gpu::evaluator::{Backend, Evaluator};
use vortex_apf_gpu::{GpuContext, GpuError};
use vortex_apf_model::basins::BasinMap;
use vortex_apf_model::grid::FieldGrid;
use vortex_apf_render::draw_list::DrawList;
use vortex_apf_render::layout::Rect;
use vortex_apf_render::output::write_atomic;
use vortex_apf_render::{render_draw_list, write_png_atomic, FigureRenderer, RenderError};
use vortex_apf_viewer::frame::{self, basin_spec, field_spec};
use vortex_apf_viewer::input::Input;
use vortex_apf_viewer::script::{Action, TimedAction};
use vortex_apf_viewer::state::{Request, ViewerState};
use vortex_apf_viewer::watch::{Change, SceneWatch};

/// How the window should run: interactively, or driven to a screenshot or a benchmark.
#[derive(Debug, Clone, Default)]
pub struct ViewOptions {
    pub size: (u32, u32),
    /// Save what the window shows here, then exit (after `frames` frames and the script).
    pub screenshot: Option<PathBuf>,
    pub frames: Option<u32>,
    pub script: Vec<TimedAction>,
    /// Drive this many frames of a scripted obstacle drag and report frame times.
    pub bench_frames: Option<u32>,
    /// Where `w` saves the edited scene.
    pub scene_out: PathBuf,
    /// Who computes the field grid (`--backend`): the window itself always needs the GPU.
    pub backend: Backend,
    /// The scene file to follow (`--watch`): reloaded and replanned when it changes on disk.
    pub watch: Option<SceneWatch>,
}

/// Frame times of a `--bench-frames` run, in milliseconds, sorted.
#[derive(Debug, Clone, Default)]
pub struct FrameTimes(pub Vec<f64>);

impl FrameTimes {
    pub fn percentile(&self, p: f64) -> f64 {
        let n = self.0.len();
        if n == 0 {
            return f64::NAN;
        }
        self.0[((p / 100.0) * (n - 1) as f64).round() as usize]
    }
}

#[derive(Debug, thiserror::Error)]
pub enum ViewerError {
    #[error("no display to open a window on ({0}); use `vortex-apf render --out FILE.png` for images, or run under Xvfb (`xvfb-run -a vortex-apf view`)")]
    NoDisplay(String),
    #[error(transparent)]
    Gpu(#[from] GpuError),
    #[error(transparent)]
    Render(#[from] RenderError),
    #[error("the window's surface failed: {0}")]
    Surface(String),
    #[error("{0}")]
    Io(String),
}

impl ViewerError {
    /// Whether the user can fix this (exit status 2): no display is a matter of where it ran.
    pub fn is_bad_input(&self) -> bool {
        match self {
            ViewerError::NoDisplay(_) => true,
            ViewerError::Render(e) => e.is_bad_input(),
            _ => false,
        }
    }
}

/// What a viewer session ended with: the scene as edited, its last plan, and (for
/// `--bench-frames`) the frame times.
pub struct Session {
    pub scene: vortex_apf_model::scene::Scene,
    pub plan: vortex_apf_model::planner::PlanResult,
    pub frame_times: FrameTimes,
}

/// Opens the window and runs until it is closed (or the screenshot / benchmark is done).
pub fn run(state: ViewerState, options: ViewOptions) -> Result<Session, ViewerError> {
    if cfg!(target_os = "linux")
        && std::env::var_os("DISPLAY").is_none()
        && std::env::var_os("WAYLAND_DISPLAY").is_none()
    {
        return Err(ViewerError::NoDisplay("DISPLAY is not set".into()));
    }
    let event_loop = EventLoop::new().map_err(|e| ViewerError::NoDisplay(e.to_string()))?;
    let mut app = App::new(state, options);
    event_loop
        .run_app(&mut app)
        .map_err(|e| ViewerError::Surface(e.to_string()))?;
    if let Some(e) = app.error {
        return Err(e);
    }
    let mut times = app.frame_times;
    times.sort_by(f64::total_cmp);
    Ok(Session {
        scene: app.state.scene,
        plan: app.state.plan,
        frame_times: FrameTimes(times),
    })
}

/// Everything that exists only once the window does.
struct Graphics {
    window: Arc<Window>,
    surface: wgpu::Surface<'static>,
    config: wgpu::SurfaceConfiguration,
    ctx: GpuContext,
    renderer: FigureRenderer,
    /// Who fills the field and the basin map, on the window's device.
    evaluator: Evaluator,
}

struct App {
    state: ViewerState,
    options: ViewOptions,
    gfx: Option<Graphics>,
    grid: Option<FieldGrid>,
    /// The basin map of the current scene and view, while that layer is on.
    basins: Option<BasinMap>,
    field_stale: bool,
    /// The plot rectangle of the last frame: how pointer pixels map to the world.
    plot: Rect,
    last_list: Option<DrawList>,
    modifiers: ModifiersState,
    started: Instant,
    script_next: usize,
    frames_drawn: u32,
    frame_times: Vec<f64>,
    /// Where the benchmark's dragged obstacle started.
    bench_home: Option<DVec2>,
    error: Option<ViewerError>,
}

/// Mouse moves a scripted drag is split into.
const DRAG_STEPS: usize = 8;

impl App {
    fn new(state: ViewerState, options: ViewOptions) -> App {
        App {
            state,
            options,
            gfx: None,
            grid: None,
            basins: None,
            field_stale: true,
            plot: Rect {
                x: 0.0,
                y: 0.0,
                w: 1.0,
                h: 1.0,
            },
            last_list: None,
            modifiers: ModifiersState::empty(),
            started: Instant::now(),
            script_next: 0,
            frames_drawn: 0,
            frame_times: Vec::new(),
            bench_home: None,
            error: None,
        }
    }

    fn fail(&mut self, event_loop: &ActiveEventLoop, error: ViewerError) {
        self.error.get_or_insert(error);
        event_loop.exit();
    }

    /// Whether frames are drawn back to back (a scripted run) instead of only on change.
    fn driven(&self) -> bool {
        self.options.screenshot.is_some() || self.options.bench_frames.is_some()
    }

    fn open(&mut self, event_loop: &ActiveEventLoop) -> Result<Graphics, ViewerError> {
        let (w, h) = self.options.size;
        let attributes = Window::default_attributes()
            .with_title(format!("vortex-apf — {}", self.state.scene.name))
            .with_inner_size(PhysicalSize::new(w, h));
        let window = Arc::new(
            event_loop
                .create_window(attributes)
                .map_err(|e| ViewerError::NoDisplay(e.to_string()))?,
        );
        let instance =
            wgpu::Instance::new(wgpu::InstanceDescriptor::new_with_display_handle_from_env(
                Box::new(event_loop.owned_display_handle()),
            ));
        let surface = instance
            .create_surface(window.clone())
            .map_err(|e| ViewerError::Surface(e.to_string()))?;
        let (ctx, adapter) = GpuContext::for_surface(&instance, &surface)?;
        let size = window.inner_size();
        let mut config = surface
            .get_default_config(&adapter, size.width.max(1), size.height.max(1))
            .ok_or_else(|| {
                ViewerError::Surface(format!("`{}` cannot present to this window", ctx.info.name))
            })?;
        // Frames are drawn only on change, so not waiting for vertical sync costs nothing at rest
        // and, on software drivers under X, saves about 10 ms a frame while dragging.
        config.present_mode = wgpu::PresentMode::AutoNoVsync;
        // The renderer writes sRGB-encoded colours itself; a plain UNORM target spares software
        // drivers a per-pixel encode and decode when blending, and looks the same.
        let formats = surface.get_capabilities(&adapter).formats;
        if let Some(plain) = formats.iter().find(|f| !f.is_srgb()) {
            config.format = *plain;
        }
        surface.configure(&ctx.device, &config);
        let renderer = FigureRenderer::new(&ctx.device, config.format);
        let evaluator = Evaluator::on(&ctx, self.options.backend);
        Ok(Graphics {
            window,
            surface,
            config,
            ctx,
            renderer,
            evaluator,
        })
    }

    fn apply(&mut self, input: Input, event_loop: &ActiveEventLoop) {
        let response = self.state.handle(input, self.plot);
        self.field_stale |= response.field_changed;
        if let Some(request) = response.request {
            if let Err(e) = self.serve(request, event_loop) {
                self.fail(event_loop, e);
                return;
            }
        }
        if response.redraw {
            if let Some(g) = &self.gfx {
                g.window.request_redraw();
            }
        }
    }

    fn serve(&mut self, request: Request, event_loop: &ActiveEventLoop) -> Result<(), ViewerError> {
        match request {
            Request::Quit => event_loop.exit(),
            Request::Screenshot => {
                let path = PathBuf::from(format!("vortex-apf-{}.png", self.state.scene.name));
                self.save_screenshot(&path)?;
                eprintln!("saved {}", path.display());
            }
            Request::SaveScene => {
                let path = &self.options.scene_out;
                write_atomic(path, self.state.scene.to_toml_string().as_bytes())
                    .map_err(|e| ViewerError::Io(format!("{}: {e}", path.display())))?;
                if let Some(watch) = &mut self.options.watch {
                    watch.wrote(path, &self.state.scene);
                }
                eprintln!("saved {}", path.display());
            }
        }
        Ok(())
    }

    /// Saves what the window shows: the last frame's draw list, drawn offscreen by the same
    /// renderer code, so it equals `render` of the same view.
    fn save_screenshot(&self, path: &std::path::Path) -> Result<(), ViewerError> {
        let (Some(g), Some(list)) = (&self.gfx, &self.last_list) else {
            return Err(ViewerError::Io("nothing has been drawn yet".into()));
        };
        let image = render_draw_list(&g.ctx, list)?;
        write_png_atomic(&image, path)?;
        Ok(())
    }

    /// Recomputes the field for the current view, and the basin map when it is shown and
    /// nothing is being dragged (a map per mouse move would stall the drag).
    fn refresh_field(&mut self) -> Result<(), ViewerError> {
        let g = self.gfx.as_ref().expect("the window is open");
        let size = g.window.inner_size();
        let dragging = self.state.is_dragging();
        let spec = field_spec(self.state.camera.view, (size.width, size.height), dragging)
            .map_err(|e| ViewerError::Io(e.to_string()))?;
        let scene = &self.state.scene;
        self.grid = Some(g.evaluator.field(scene, spec)?);
        self.basins = if self.state.show_basins && !self.state.is_dragging() {
            let basin_spec = basin_spec(spec).map_err(|e| ViewerError::Io(e.to_string()))?;
            Some(g.evaluator.basins(scene, basin_spec)?)
        } else {
            None
        };
        self.field_stale = false;
        Ok(())
    }

    fn draw_list(&self, width: u32, height: u32) -> Result<DrawList, ViewerError> {
        let grid = self
            .grid
            .as_ref()
            .expect("the field is computed before drawing");
        Ok(frame::draw_list(
            &self.state,
            grid,
            self.basins.as_ref(),
            width,
            height,
        )?)
    }

    fn frame(&mut self) -> Result<(), ViewerError> {
        let begun = Instant::now();
        if self.field_stale {
            self.refresh_field()?;
        }
        let g = self.gfx.as_ref().expect("the window is open");
        let (width, height) = (g.config.width, g.config.height);
        let list = self.draw_list(width, height)?;
        let g = self.gfx.as_mut().expect("the window is open");
        let texture = match g.surface.get_current_texture() {
            wgpu::CurrentSurfaceTexture::Success(t)
            | wgpu::CurrentSurfaceTexture::Suboptimal(t) => t,
            wgpu::CurrentSurfaceTexture::Timeout | wgpu::CurrentSurfaceTexture::Occluded => {
                return Ok(())
            }
            wgpu::CurrentSurfaceTexture::Outdated | wgpu::CurrentSurfaceTexture::Lost => {
                g.surface.configure(&g.ctx.device, &g.config);
                g.window.request_redraw();
                return Ok(());
            }
            wgpu::CurrentSurfaceTexture::Validation => {
                return Err(ViewerError::Surface(
                    "validation error while acquiring a frame".into(),
                ))
            }
        };
        let prepared = g.renderer.prepare(&g.ctx.device, &g.ctx.queue, &list)?;
        let view = texture
            .texture
            .create_view(&wgpu::TextureViewDescriptor::default());
        let mut encoder = g
            .ctx
            .device
            .create_command_encoder(&wgpu::CommandEncoderDescriptor {
                label: Some("viewer frame"),
            });
        g.renderer.draw(
            &g.ctx.queue,
            &mut encoder,
            &view,
            [width, height],
            [0, 0],
            &prepared,
        );
        g.ctx.queue.submit([encoder.finish()]);
        g.ctx.queue.present(texture);
        if self.options.bench_frames.is_some() {
            // Count the GPU's work in the frame time, not just its recording.
            g.ctx.wait()?;
            self.frame_times.push(begun.elapsed().as_secs_f64() * 1e3);
        }
        // A validation error or a lost device ends the session with its message.
        g.ctx.check()?;
        if let Some(plot) = list.plot {
            self.plot = plot;
        }
        self.last_list = Some(list);
        self.frames_drawn += 1;
        Ok(())
    }

    /// Reloads the watched scene file when it changed; a file that does not load leaves the
    /// last good scene on screen with the error in the outcome box.
    fn follow_file(&mut self) {
        let Some(watch) = &mut self.options.watch else {
            return;
        };
        let Some(change) = watch.poll() else { return };
        let path = watch.path().display().to_string();
        match change {
            Change::Reloaded { scene, style } => {
                self.state.replace_scene(*scene, style);
                self.field_stale = true;
                eprintln!("reloaded {path}");
            }
            Change::Failed(message) => {
                eprintln!("{message}");
                self.state.notice = Some(message);
            }
        }
        if let Some(g) = &self.gfx {
            g.window.request_redraw();
        }
    }

    /// When the event loop must wake next with nothing happening: for the next scripted event
    /// or the next look at the watched file.
    fn next_wake(&self) -> Option<Instant> {
        let script = self.options.script.get(self.script_next);
        let script = script.map(|next| self.started + Duration::from_millis(next.at_ms));
        let watch = self.options.watch.as_ref().map(SceneWatch::next_look);
        match (script, watch) {
            (Some(a), Some(b)) => Some(a.min(b)),
            (a, b) => a.or(b),
        }
    }

    /// Replays the script's actions that are due, through the same path as real input.
    fn replay_due(&mut self, event_loop: &ActiveEventLoop) {
        let elapsed = self.started.elapsed().as_millis() as u64;
        while let Some(next) = self.options.script.get(self.script_next) {
            if next.at_ms > elapsed || self.frames_drawn == 0 {
                break;
            }
            let action = next.action.clone();
            self.script_next += 1;
            for input in self.expand(&action) {
                self.apply(input, event_loop);
            }
        }
    }

    /// The window pixel showing world point `p` in the last frame.
    fn to_px(&self, p: DVec2) -> DVec2 {
        let [x, y] = self.state.camera.transform(self.plot).map(p);
        DVec2::new(x as f64, y as f64)
    }

    fn expand(&self, action: &Action) -> Vec<Input> {
        let to_px = |p: DVec2| self.to_px(p);
        match *action {
            Action::Move(p) => vec![Input::CursorMoved(to_px(p))],
            Action::Press { modifier } => vec![Input::Button {
                pressed: true,
                modifier,
            }],
            Action::Release => vec![Input::Button {
                pressed: false,
                modifier: false,
            }],
            Action::Drag { from, to } => {
                let mut inputs = vec![
                    Input::CursorMoved(to_px(from)),
                    Input::Button {
                        pressed: true,
                        modifier: false,
                    },
                ];
                inputs.extend((1..=DRAG_STEPS).map(|k| {
                    Input::CursorMoved(to_px(from.lerp(to, k as f64 / DRAG_STEPS as f64)))
                }));
                inputs.push(Input::Button {
                    pressed: false,
                    modifier: false,
                });
                inputs
            }
            Action::Key(c) => vec![Input::Key(c)],
            Action::Delete => vec![Input::Delete],
            Action::Escape => vec![Input::Escape],
            Action::Wheel(lines) => vec![Input::Wheel(lines)],
        }
    }

    /// One step of the benchmark's drag: obstacle 2 (or the first) circles its home position.
    fn bench_step(&mut self, event_loop: &ActiveEventLoop) {
        let obstacles = &self.state.scene.obstacles;
        let Some(home) = self
            .bench_home
            .or_else(|| obstacles.get(1).or(obstacles.first()).map(|o| o.centroid()))
        else {
            return;
        };
        self.bench_home = Some(home);
        let k = self.frames_drawn as f64;
        let radius = 0.04 * self.state.scene.bounds.size().max_element();
        if self.frames_drawn == 1 {
            self.apply(Input::CursorMoved(self.to_px(home)), event_loop);
            self.apply(
                Input::Button {
                    pressed: true,
                    modifier: false,
                },
                event_loop,
            );
        }
        let at = home + radius * DVec2::from_angle(0.15 * k) * (1.0 - (-0.2 * k).exp());
        self.apply(Input::CursorMoved(self.to_px(at)), event_loop);
    }

    /// In a driven run: whether everything asked for has been done.
    fn finished(&self) -> bool {
        let script_done = self.script_next >= self.options.script.len();
        let frames = self.options.frames.unwrap_or(1).max(1);
        match self.options.bench_frames {
            Some(n) => self.frames_drawn > n,
            None => script_done && self.frames_drawn >= frames,
        }
    }
}

impl ApplicationHandler for App {
    fn resumed(&mut self, event_loop: &ActiveEventLoop) {
        if self.gfx.is_some() {
            return;
        }
        match self.open(event_loop) {
            Ok(g) => {
                g.window.request_redraw();
                self.gfx = Some(g);
                self.started = Instant::now();
                if let Some(watch) = &self.options.watch {
                    eprintln!(
                        "watching {}: saving it reloads the scene",
                        watch.path().display()
                    );
                }
            }
            Err(e) => self.fail(event_loop, e),
        }
    }

    fn window_event(&mut self, event_loop: &ActiveEventLoop, _id: WindowId, event: WindowEvent) {
        let input = match event {
            WindowEvent::CloseRequested => {
                event_loop.exit();
                None
            }
            WindowEvent::Resized(size) => {
                if let Some(g) = &mut self.gfx {
                    g.config.width = size.width.max(1);
                    g.config.height = size.height.max(1);
                    g.surface.configure(&g.ctx.device, &g.config);
                    g.window.request_redraw();
                }
                self.field_stale = true;
                None
            }
            WindowEvent::ModifiersChanged(m) => {
                self.modifiers = m.state();
                None
            }
            WindowEvent::CursorMoved { position, .. } => {
                Some(Input::CursorMoved(DVec2::new(position.x, position.y)))
            }
            WindowEvent::MouseInput {
                state,
                button: MouseButton::Left,
                ..
            } => Some(Input::Button {
                pressed: state == ElementState::Pressed,
                modifier: self.modifiers.control_key() || self.modifiers.shift_key(),
            }),
            WindowEvent::MouseWheel { delta, .. } => Some(Input::Wheel(match delta {
                MouseScrollDelta::LineDelta(_, y) => y as f64,
                MouseScrollDelta::PixelDelta(p) => p.y / 40.0,
            })),
            WindowEvent::KeyboardInput {
                event:
                    KeyEvent {
                        logical_key,
                        state: ElementState::Pressed,
                        ..
                    },
                ..
            } => match logical_key {
                Key::Named(NamedKey::Delete | NamedKey::Backspace) => Some(Input::Delete),
                Key::Named(NamedKey::Escape) => Some(Input::Escape),
                Key::Character(s) => s.chars().next().map(Input::Key),
                _ => None,
            },
            WindowEvent::RedrawRequested => {
                if let Err(e) = self.frame() {
                    self.fail(event_loop, e);
                }
                None
            }
            _ => None,
        };
        if let Some(input) = input {
            self.apply(input, event_loop);
        }
    }

    fn about_to_wait(&mut self, event_loop: &ActiveEventLoop) {
        if self.gfx.is_none() || self.error.is_some() {
            return;
        }
        self.follow_file();
        self.replay_due(event_loop);
        if !self.driven() {
            // Redraw only on change; wake for the next scripted event or look at the file.
            event_loop.set_control_flow(match self.next_wake() {
                Some(at) => ControlFlow::WaitUntil(at),
                None => ControlFlow::Wait,
            });
            return;
        }
        if self.finished() {
            if let Some(path) = self.options.screenshot.clone() {
                if let Err(e) = self.save_screenshot(&path) {
                    self.fail(event_loop, e);
                    return;
                }
            }
            event_loop.exit();
            return;
        }
        if self.options.bench_frames.is_some() && self.frames_drawn > 0 {
            self.bench_step(event_loop);
        }
        event_loop.set_control_flow(ControlFlow::Poll);
        if let Some(g) = &self.gfx {
            g.window.request_redraw();
        }
    }
}

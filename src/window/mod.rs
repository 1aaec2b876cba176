//! The window: winit events in, [`ViewerState`] updated, the field recomputed on the GPU when the
//! scene or view changed, and the same figure as `render` drawn to the window's surface.

use std::path::PathBuf;
use std::sync::Arc;
use std::time::{Duration, Instant};

use glam::DVec2;
use winit::application::ApplicationHandler;
use winit::event::{ElementState, KeyEvent, MouseButton, MouseScrollDelta, WindowEvent};
use winit::event_loop::{ActiveEventLoop, ControlFlow, EventLoop};
use winit::keyboard::{Key, ModifiersState, NamedKey};
use winit::window::{Window, WindowId};

mod draw;
mod driven;

use vortex_apf_gpu::evaluator::{Backend, Evaluator};
use vortex_apf_gpu::{GpuContext, GpuError};
use vortex_apf_model::basins::BasinMap;
use vortex_apf_model::grid::FieldGrid;
use vortex_apf_render::draw_list::DrawList;
use vortex_apf_render::layout::Rect;
use vortex_apf_render::output::write_atomic;
use vortex_apf_render::{FigureRenderer, RenderError};
use vortex_apf_viewer::input::Input;
use vortex_apf_viewer::script::TimedAction;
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
    /// Where a swarm got to: robots, arrived and steps (of a scene with `[swarm]`).
    pub swarm: Option<String>,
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
        swarm: app.state.swarm.as_ref().map(|s| s.describe()),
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
    /// When a moving scene's clock last moved on.
    last_tick: Instant,
    /// Milliseconds the last tick took (a swarm's step): counted in the next frame's time.
    tick_ms: f64,
    error: Option<ViewerError>,
}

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
            last_tick: Instant::now(),
            tick_ms: 0.0,
            error: None,
        }
    }

    /// Moves a playing scene's clock on by the wall-clock time since the last frame; true when
    /// the field must be drawn again.
    fn tick(&mut self) -> bool {
        let now = Instant::now();
        let seconds = (now - self.last_tick).as_secs_f64();
        self.last_tick = now;
        let moved = self.state.tick(seconds);
        self.tick_ms = now.elapsed().as_secs_f64() * 1e3;
        // A crowd in a still world moves its robots, not the field.
        self.field_stale |= moved && self.state.scene.moves();
        moved
    }

    fn fail(&mut self, event_loop: &ActiveEventLoop, error: ViewerError) {
        self.error.get_or_insert(error);
        event_loop.exit();
    }

    /// Whether frames are drawn back to back (a scripted run) instead of only on change.
    fn driven(&self) -> bool {
        self.options.screenshot.is_some() || self.options.bench_frames.is_some()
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
                self.last_tick = self.started;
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
        if self.tick() && !self.driven() {
            // A playing scene is drawn frame after frame.
            event_loop.set_control_flow(ControlFlow::Poll);
            if let Some(g) = &self.gfx {
                g.window.request_redraw();
            }
            return;
        }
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

//! The viewer's state and how input changes it; no window, no GPU, so all of it is testable.

use glam::DVec2;

use std::borrow::Cow;

use super::camera::Camera;
use super::clock::Clock;
use super::crowd;
use super::edit::{self, Handle};
use super::input::Input;
use super::swarm::SwarmView;
use vortex_apf_model::planner::{plan, plan_crowd, robot_scenes, CrowdPlan, PlanResult};
use vortex_apf_model::scene::{Direction, Escape, FieldMode, RobotModel, Scene};
use vortex_apf_render::layout::Rect;
use vortex_apf_render::style::{Colormap, Layer, Scale, Style};

/// What the window should do after an input.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Response {
    /// The picture changed and must be drawn again.
    pub redraw: bool,
    /// The field itself changed (scene or view): recompute the grid before drawing.
    pub field_changed: bool,
    pub request: Option<Request>,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Request {
    Screenshot,
    SaveScene,
    Quit,
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum Drag {
    /// Dragging a handle; `offset` keeps the grab point under the pointer.
    Handle {
        handle: Handle,
        offset: DVec2,
    },
    Pan {
        last: DVec2,
    },
}

pub struct ViewerState {
    pub scene: Scene,
    pub camera: Camera,
    pub style: Style,
    pub show_help: bool,
    /// The box with the plan's outcome and metrics.
    pub show_status: bool,
    /// The basin map in place of the heatmap.
    pub show_basins: bool,
    /// The latest plan of the current scene, mode and direction (of the first robot, in a
    /// scene with several).
    pub plan: PlanResult,
    /// The latest run of every robot, in a scene with several.
    pub crowd: Option<CrowdPlan>,
    /// The swarm as it stands, in a scene with `[swarm]`: stepped once a frame while playing.
    pub swarm: Option<SwarmView>,
    /// A one-line message for the outcome box: why the watched scene file did not load.
    pub notice: Option<String>,
    /// The time shown of a scene that moves or has several robots.
    pub clock: Clock,
    cursor: DVec2,
    drag: Option<Drag>,
}

/// How close, in pixels, the pointer must be to grab something.
const GRAB_PIXELS: f64 = 8.0;
/// Zoom per wheel line.
const WHEEL_ZOOM: f64 = 1.15;

impl ViewerState {
    pub fn new(scene: Scene, style: Style) -> ViewerState {
        let (plan, crowd) = plans(&scene);
        let swarm = SwarmView::new(&scene);
        let style = match swarm {
            Some(_) => super::swarm::plain(style),
            None => style,
        };
        ViewerState {
            camera: Camera::fit(scene.bounds),
            clock: Clock::new(scene.time, animated(&scene)),
            scene,
            style,
            show_help: false,
            show_status: true,
            show_basins: false,
            plan,
            crowd,
            swarm,
            notice: None,
            cursor: DVec2::ZERO,
            drag: None,
        }
    }

    /// Plans the scene as it now stands: its robot, or every robot of a scene with several
    /// (the first one's run is then [`ViewerState::plan`]). A swarm stays where it stands and
    /// goes on by the scene's new rule.
    pub fn replan(&mut self) {
        (self.plan, self.crowd) = plans(&self.scene);
        if let Some(swarm) = &mut self.swarm {
            swarm.follow(&self.scene);
        }
    }

    /// Applies one input, given where the plot sits in the window this frame.
    pub fn handle(&mut self, input: Input, plot: Rect) -> Response {
        let mut response = Response::default();
        let scene_changed = match input {
            Input::CursorMoved(px) => {
                self.cursor = px;
                self.drag_to(px, plot, &mut response)
            }
            Input::Button {
                pressed: true,
                modifier,
            } => self.press(modifier, plot, &mut response),
            Input::Button { pressed: false, .. } => {
                // The drag drew a coarse field; the fine one is due now.
                response.field_changed = self.drag.take().is_some();
                false
            }
            Input::Wheel(lines) => {
                self.camera
                    .zoom_at(plot, self.cursor, WHEEL_ZOOM.powf(lines), self.scene.bounds);
                response.field_changed = true;
                false
            }
            Input::Delete => self.remove_under_cursor(plot),
            Input::Escape => {
                response.request = Some(Request::Quit);
                false
            }
            Input::Key(key) => self.key(key, plot, &mut response),
        };
        if scene_changed {
            self.replan();
            response.field_changed = true;
        }
        response.redraw |= response.field_changed || scene_changed;
        response
    }

    /// Puts a scene loaded from elsewhere (the watched file) in place of the current one and
    /// plans it; the view stays unless the scene's bounds moved, and a drag in progress ends.
    pub fn replace_scene(&mut self, scene: Scene, style: Option<Style>) {
        if scene.bounds != self.scene.bounds {
            self.camera = Camera::fit(scene.bounds);
        }
        if let Some(style) = style {
            self.style = style;
        }
        if animated(&scene) != animated(&self.scene) || scene.time != self.scene.time {
            self.clock = Clock::new(scene.time, animated(&scene));
        }
        self.scene = scene;
        self.swarm = SwarmView::new(&self.scene);
        self.replan();
        // A basin map starts one robot from every cell: it has nothing to say of a crowd.
        self.show_basins &= self.scene.has_one_robot();
        self.drag = None;
        self.notice = None;
    }

    /// The scene as it stands at the time shown: itself when nothing moves. Of a scene with
    /// several robots, the world as the first robot sees it (its bodies grown by that robot's
    /// radius, its goal), without the others.
    pub fn now(&self) -> Cow<'_, Scene> {
        let view = match self.scene.crowd {
            Some(_) => Cow::Owned(robot_scenes(&self.scene).swap_remove(0)),
            None => Cow::Borrowed(&self.scene),
        };
        if view.moves() {
            Cow::Owned(view.at(self.clock.time))
        } else {
            view
        }
    }

    /// Moves the clock of a scene that moves or has several robots on by `seconds` of
    /// wall-clock time, a crowd's run starting over after its end, a swarm one step further;
    /// true when the time shown changed and the frame must be drawn again. The field itself
    /// changes only where something in the scene moves ([`Scene::moves`]).
    pub fn tick(&mut self, seconds: f64) -> bool {
        if !animated(&self.scene) || !self.clock.tick(seconds) {
            return false;
        }
        if let Some(run) = &self.crowd {
            self.clock.wrap(crowd::duration(run) + crowd::HOLD_AT_END);
        }
        if let Some(swarm) = &mut self.swarm {
            swarm.step();
        }
        true
    }

    /// The plan as far as it has got at the time shown.
    pub fn plan_now(&self) -> PlanResult {
        // A still scene planned in time (a unicycle, a velocity term) has no clock to follow.
        if !animated(&self.scene) {
            return self.plan.clone();
        }
        self.plan.until(self.clock.time)
    }

    /// Every robot's run as far as it has got at the time shown, in a scene with several.
    pub fn crowd_now(&self) -> Option<CrowdPlan> {
        let run = self.crowd.as_ref()?;
        Some(crowd::until(run, self.clock.time))
    }

    /// Whether the pointer is dragging a handle or the view.
    pub fn is_dragging(&self) -> bool {
        self.drag.is_some()
    }

    fn world_cursor(&self, plot: Rect) -> DVec2 {
        self.camera.to_world(plot, self.cursor)
    }

    fn press(&mut self, modifier: bool, plot: Rect, response: &mut Response) -> bool {
        let at = self.world_cursor(plot);
        if modifier {
            return edit::add_point_obstacle(&mut self.scene, at);
        }
        let tolerance = GRAB_PIXELS * self.camera.units_per_pixel(plot);
        let now = self.now();
        let robot = self.scene.crowd.as_ref();
        let hit = robot.and_then(|crowd| edit::hit_robot(crowd, at, tolerance));
        let hit = hit.or_else(|| edit::hit(&now, at, tolerance));
        // A swarm has nothing to drag (robot 0's start and goal are not its own): it pans.
        let hit = hit.filter(|_| self.swarm.is_none());
        self.drag = Some(match hit {
            Some(handle @ (Handle::RobotStart(_) | Handle::RobotGoal(_))) => Drag::Handle {
                handle,
                offset: edit::position(&self.scene, handle) - at,
            },
            Some(handle) => Drag::Handle {
                handle,
                offset: edit::position(&now, handle) - at,
            },
            None => Drag::Pan { last: self.cursor },
        });
        response.redraw = true;
        false
    }

    fn drag_to(&mut self, px: DVec2, plot: Rect, response: &mut Response) -> bool {
        match self.drag {
            Some(Drag::Handle { handle, offset }) => {
                let to = self.camera.to_world(plot, px) + offset;
                edit::move_to(&mut self.scene, handle, to, self.clock.time)
            }
            Some(Drag::Pan { last }) => {
                self.camera.pan(plot, px - last);
                self.drag = Some(Drag::Pan { last: px });
                response.field_changed = true;
                false
            }
            None => false,
        }
    }

    fn remove_under_cursor(&mut self, plot: Rect) -> bool {
        let tolerance = GRAB_PIXELS * self.camera.units_per_pixel(plot);
        let hit = edit::hit(&self.now(), self.world_cursor(plot), tolerance);
        match hit {
            Some(Handle::Obstacle(i)) => {
                self.scene.obstacles.remove(i);
                true
            }
            _ => false,
        }
    }

    /// The next field mode the scene allows: navigation takes sphere worlds only, so the cycle
    /// skips it where the scene has a polygon or a map.
    fn next_mode(&mut self) {
        let scene = &self.scene;
        let modes: Vec<FieldMode> = FieldMode::ALL
            .into_iter()
            .filter(|&m| scene.check_mode(m, "").is_ok())
            .collect();
        let mode = next(&modes, self.scene.field.mode);
        choose_mode(&mut self.scene, mode);
    }

    /// The next robot model ([`choose_robot`]).
    fn next_robot(&mut self) {
        let model = next(&RobotModel::ALL, self.scene.robot.model);
        choose_robot(&mut self.scene, model);
    }

    /// Space plays or pauses a moving scene, `[` and `]` halve and double its speed, `r`
    /// rewinds it and fits the view; true when the key was one of these.
    fn clock_key(&mut self, key: char, response: &mut Response) -> bool {
        match key {
            ' ' => self.clock.toggle(),
            '[' => self.clock.slower(),
            ']' => self.clock.faster(),
            'r' => self.rewind(response),
            _ => return false,
        }
        response.redraw = true;
        true
    }

    /// The view fitted to the scene, its clock back at the start and a swarm generated afresh.
    fn rewind(&mut self, response: &mut Response) {
        self.camera = Camera::fit(self.scene.bounds);
        self.clock.rewind();
        if self.swarm.is_some() {
            self.swarm = SwarmView::new(&self.scene);
        }
        response.field_changed = true;
    }

    fn key(&mut self, key: char, plot: Rect, response: &mut Response) -> bool {
        let cursor = self.world_cursor(plot);
        if self.clock_key(key, response) {
            return false;
        }
        match key {
            'm' => self.next_mode(),
            'e' => self.scene.planner.escape = next(&Escape::ALL, self.scene.planner.escape),
            'u' => self.next_robot(),
            'd' => {
                let direction = next(&Direction::ALL, self.scene.field.direction);
                choose_direction(&mut self.scene, direction)
            }
            'n' => return edit::add_point_obstacle(&mut self.scene, cursor),
            'x' => return self.remove_under_cursor(plot),
            'c' => {
                self.style.colormap = next(&Colormap::ALL, self.style.colormap);
                response.redraw = true;
                return false;
            }
            's' => {
                self.style.scale = next(&Scale::ALL, self.style.scale);
                response.redraw = true;
                return false;
            }
            'h' | 'k' | 'a' | 'l' | 'o' | 'p' => {
                let layer = match key {
                    'h' => Layer::Heatmap,
                    'k' => Layer::Contours,
                    'a' => Layer::Arrows,
                    'l' => Layer::Streamlines,
                    'o' => Layer::Obstacles,
                    _ => Layer::Paths,
                };
                let layers = self.style.layers;
                self.style.layers = if layers.contains(layer) {
                    layers.without(layer)
                } else {
                    layers.with(layer)
                };
                response.redraw = true;
                return false;
            }
            'b' => {
                self.show_basins = !self.show_basins && self.scene.has_one_robot();
                response.field_changed = true;
                return false;
            }
            't' => {
                self.show_status = !self.show_status;
                response.redraw = true;
                return false;
            }
            '?' => {
                self.show_help = !self.show_help;
                response.redraw = true;
                return false;
            }
            'i' => {
                response.request = Some(Request::Screenshot);
                return false;
            }
            'w' => {
                response.request = Some(Request::SaveScene);
                return false;
            }
            'q' => {
                response.request = Some(Request::Quit);
                return false;
            }
            _ => return false,
        }
        true
    }
}

/// The scene's plan, and with several robots the run of them all (the plan is then the first
/// robot's part of it).
fn plans(scene: &Scene) -> (PlanResult, Option<CrowdPlan>) {
    match &scene.crowd {
        Some(_) => {
            let run = plan_crowd(scene);
            (run.robots[0].plan.clone(), Some(run))
        }
        None => (plan(scene), None),
    }
}

/// Whether the scene has a clock to play: something in it moves, or it has several robots
/// (a crowd or a swarm), whose run is in time even in a still world.
pub fn animated(scene: &Scene) -> bool {
    scene.moves() || scene.crowd.is_some() || scene.swarm.is_some()
}

/// The option after `current` in `options`, wrapping round.
fn next<T: Copy + PartialEq>(options: &[T], current: T) -> T {
    let i = options.iter().position(|&o| o == current).unwrap_or(0);
    options[(i + 1) % options.len()]
}

/// Puts the scene's field in `mode`, and every robot of a scene with several (the window's
/// `m`, the page's mode list). A scene with several robots keeps its mode where `mode` cannot
/// add the others as bodies (harmonic, navigation).
pub fn choose_mode(scene: &mut Scene, mode: FieldMode) {
    if scene.crowd.is_some() && scene.check_mode(mode, "").is_err() {
        return;
    }
    scene.field.mode = mode;
    for robot in scene.crowd.iter_mut().flat_map(|c| &mut c.robots) {
        robot.mode = mode;
    }
}

/// Turns the scene's vortex `direction`, and every robot's of a scene with several (the
/// window's `d`, the page's direction list).
pub fn choose_direction(scene: &mut Scene, direction: Direction) {
    scene.field.direction = direction;
    for robot in scene.crowd.iter_mut().flat_map(|c| &mut c.robots) {
        robot.direction = direction;
    }
}

/// Plans `scene`'s robot as `model`: the point, or a unicycle with the scene's `[robot]` limits
/// (the window's `u`, the page's robot list). A unicycle is driven in time, which takes no
/// escape and no solved field: those fall back to none and to the vortex.
pub fn choose_robot(scene: &mut Scene, model: RobotModel) {
    scene.robot.model = model;
    if scene.robot.is_unicycle() {
        scene.planner.escape = Escape::None;
        if scene.field.mode.is_solved() {
            scene.field.mode = FieldMode::Vortex;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_plot::plot;
    use vortex_apf_model::planner::Outcome;

    /// Pixel of a world point in the test plot (world 0..400, y up).
    fn px(x: f64, y: f64) -> DVec2 {
        DVec2::new(x, 400.0 - y)
    }

    #[test]
    fn dragging_obstacle_2_off_the_line_frees_the_conventional_robot() {
        let mut scene = Scene::default_scene();
        scene.field.mode = FieldMode::Conventional;
        let mut state = ViewerState::new(scene, Style::default());
        assert_eq!(state.plan.outcome, Outcome::Trapped);
        state.handle(Input::CursorMoved(px(200.0, 200.0)), plot());
        state.handle(
            Input::Button {
                pressed: true,
                modifier: false,
            },
            plot(),
        );
        let r = state.handle(Input::CursorMoved(px(230.0, 240.0)), plot());
        state.handle(
            Input::Button {
                pressed: false,
                modifier: false,
            },
            plot(),
        );
        assert!(r.redraw && r.field_changed);
        assert!(
            state.scene.obstacles[1]
                .centroid()
                .distance(DVec2::new(230.0, 240.0))
                < 1e-9
        );
        assert_eq!(state.plan.outcome, Outcome::Reached);
    }

    #[test]
    fn u_switches_the_robot_between_a_point_and_a_unicycle() {
        let mut state = ViewerState::new(Scene::default_scene(), Style::default());
        state.scene.planner.escape = Escape::RandomWalk;
        state.handle(Input::Key('u'), plot());
        assert!(state.scene.robot.is_unicycle());
        assert_eq!(state.scene.planner.escape, Escape::None);
        let shown = state.plan_now();
        assert!(shown.timing.as_ref().unwrap().drive.is_some());
        assert_eq!(
            shown.path.len(),
            state.plan.path.len(),
            "the whole path is shown"
        );
        state.handle(Input::Key('u'), plot());
        assert!(!state.scene.robot.is_unicycle());
        assert!(state.plan.timing.is_none());
    }

    #[test]
    fn keys_switch_mode_and_layers_and_empty_drag_pans() {
        let mut state = ViewerState::new(Scene::default_scene(), Style::default());
        let mode = state.scene.field.mode;
        state.handle(Input::Key('m'), plot());
        assert_ne!(state.scene.field.mode, mode);
        let had_heatmap = state.style.layers.contains(Layer::Heatmap);
        state.handle(Input::Key('h'), plot());
        assert_ne!(state.style.layers.contains(Layer::Heatmap), had_heatmap);
        assert_eq!(
            state.handle(Input::Key('q'), plot()).request,
            Some(Request::Quit)
        );

        let view = state.camera.view;
        state.handle(Input::CursorMoved(px(100.0, 100.0)), plot());
        state.handle(
            Input::Button {
                pressed: true,
                modifier: false,
            },
            plot(),
        );
        state.handle(Input::CursorMoved(px(120.0, 100.0)), plot());
        assert!((state.camera.view.min.x - (view.min.x - 20.0)).abs() < 1e-9);
    }

    #[test]
    fn modifier_click_adds_and_delete_removes() {
        let mut state = ViewerState::new(Scene::default_scene(), Style::default());
        state.handle(Input::CursorMoved(px(100.0, 300.0)), plot());
        state.handle(
            Input::Button {
                pressed: true,
                modifier: true,
            },
            plot(),
        );
        assert_eq!(state.scene.obstacles.len(), 4);
        state.handle(Input::Delete, plot());
        assert_eq!(state.scene.obstacles.len(), 3);
    }

    #[test]
    fn a_moving_scene_plays_pauses_and_rewinds_and_shows_its_instant() {
        let scene = Scene::builtin("crossing").unwrap();
        let mut state = ViewerState::new(scene, Style::default());
        assert!(state.clock.playing);
        let disc = |s: &ViewerState| s.now().obstacles[0].centroid();
        assert_eq!(disc(&state), DVec2::new(200.0, 50.0));
        assert!(state.tick(2.5));
        assert_eq!(disc(&state), DVec2::new(200.0, 100.0));
        // The robot is shown as far as it has got: 2.5 s at 20 units a second.
        assert_eq!(state.plan_now().path.len(), 51);
        state.handle(Input::Key(' '), plot());
        assert!(!state.tick(1.0));
        state.handle(Input::Key(' '), plot());
        state.handle(Input::Key(']'), plot());
        assert!(state.tick(0.25));
        assert_eq!(state.clock.time, 3.0);
        state.handle(Input::Key('r'), plot());
        assert_eq!(state.clock.time, 0.0);
        // A still scene has no clock to move.
        let mut still = ViewerState::new(Scene::default_scene(), Style::default());
        assert!(!still.tick(1.0));
    }

    #[test]
    fn a_moving_body_is_dragged_where_it_is_shown() {
        let scene = Scene::builtin("crossing").unwrap();
        let mut state = ViewerState::new(scene, Style::default());
        state.tick(2.5);
        // The disc is at (200, 100) at 2.5 s, not at (200, 50) where the file puts it.
        state.handle(Input::CursorMoved(px(200.0, 100.0)), plot());
        state.handle(
            Input::Button {
                pressed: true,
                modifier: false,
            },
            plot(),
        );
        state.handle(Input::CursorMoved(px(220.0, 100.0)), plot());
        state.handle(
            Input::Button {
                pressed: false,
                modifier: false,
            },
            plot(),
        );
        let moved = state.now().obstacles[0].centroid();
        assert!(
            (moved - DVec2::new(220.0, 100.0)).length() < 1e-9,
            "{moved}"
        );
        assert!((state.scene.obstacles[0].centroid() - DVec2::new(220.0, 50.0)).length() < 1e-9);
    }
}

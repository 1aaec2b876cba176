//! Driven runs: the `--script` actions replayed through the same path as real input, the
//! `--bench-frames` obstacle drag, and when such a run has done everything asked of it.

use glam::DVec2;
use winit::event_loop::ActiveEventLoop;

use super::App;
use vortex_apf_viewer::input::Input;
use vortex_apf_viewer::script::Action;

/// Mouse moves a scripted drag is split into.
const DRAG_STEPS: usize = 8;

impl App {
    /// Replays the script's actions that are due, through the same path as real input.
    pub(super) fn replay_due(&mut self, event_loop: &ActiveEventLoop) {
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
    pub(super) fn bench_step(&mut self, event_loop: &ActiveEventLoop) {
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
    pub(super) fn finished(&self) -> bool {
        let script_done = self.script_next >= self.options.script.len();
        let frames = self.options.frames.unwrap_or(1).max(1);
        match self.options.bench_frames {
            Some(n) => self.frames_drawn > n,
            None => script_done && self.frames_drawn >= frames,
        }
    }
}

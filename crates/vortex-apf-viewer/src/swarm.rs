//! A scene with `[swarm]` in the viewer: the swarm as it stands, stepped once a frame while the
//! clock plays, and its robots as discs for the frame to draw.

use vortex_apf_model::grid::FieldGrid;
use vortex_apf_model::scene::{Obstacle, Scene, Shape};
use vortex_apf_model::swarm::{Swarm, SwarmRule};
use vortex_apf_render::figure::FieldFigure;
use vortex_apf_render::style::{Layer, Style};

/// `style` for a swarm: its robots over a plain plot. The field shown would be robot 0's alone
/// in the world, which says nothing of the swarm, and redrawing it every frame under ten
/// thousand discs halves the frame rate; `h`, `l`, `a` and `k` bring its layers back.
pub fn plain(mut style: Style) -> Style {
    for layer in [
        Layer::Heatmap,
        Layer::Contours,
        Layer::Arrows,
        Layer::Streamlines,
        Layer::Lic,
        Layer::Colorbar,
        Layer::Legend,
    ] {
        style.layers = style.layers.without(layer);
    }
    style
}

/// The swarm being played: its robots, the rule that steps them, and how far it has got.
pub struct SwarmView {
    pub swarm: Swarm,
    pub rule: SwarmRule,
    /// Steps taken since the swarm was generated.
    pub steps: usize,
    /// Every robot as a disc of its radius where it stands, rebuilt after each step: what the
    /// figure draws.
    bodies: Vec<Obstacle>,
}

impl SwarmView {
    /// The scene's swarm at its start, or `None` for a scene without `[swarm]` (or one whose
    /// field a swarm cannot be stepped in).
    pub fn new(scene: &Scene) -> Option<SwarmView> {
        let spec = scene.swarm.as_ref()?;
        let rule = SwarmRule::from_scene(scene, spec.radius).ok()?;
        let mut view = SwarmView {
            swarm: spec.generate(),
            rule,
            steps: 0,
            bodies: Vec::new(),
        };
        view.rebuild_bodies();
        Some(view)
    }

    /// Follows an edit of the scene (its mode, direction, gains): the robots stay where they
    /// are and take their next step by the new rule. A rule the scene cannot give leaves the
    /// old one in place.
    pub fn follow(&mut self, scene: &Scene) {
        let Some(spec) = &scene.swarm else { return };
        if let Ok(rule) = SwarmRule::from_scene(scene, spec.radius) {
            self.rule = rule;
        }
    }

    /// One step of every robot.
    pub fn step(&mut self) {
        self.swarm.step(&self.rule);
        self.steps += 1;
        self.rebuild_bodies();
    }

    fn rebuild_bodies(&mut self) {
        let radius = self.rule.radius();
        self.bodies.clear();
        self.bodies
            .extend(self.swarm.positions.iter().map(|&center| Obstacle {
                shape: Shape::Circle { center, radius },
                rho0: 0.0,
                rho0_overridden: false,
                motion: Default::default(),
            }));
    }

    /// The frame's figure: the field over `grid` (robot 0's, alone in the world) and every
    /// robot as a disc to scale.
    pub fn figure<'a>(&'a self, grid: &'a FieldGrid, scene: &Scene) -> FieldFigure<'a> {
        let mut figure = FieldFigure::new(grid);
        figure.obstacles = &self.bodies;
        // The discs are the robots themselves, not bodies grown by a robot's radius.
        figure.robot_radius = 0.0;
        figure.title = format!(
            "Swarm of {} robots — scene {}",
            self.swarm.len(),
            scene.name
        );
        figure
    }

    /// The outcome box's line: robots, how many arrived, steps taken.
    pub fn describe(&self) -> String {
        format!(
            "{} robots: arrived {}/{}   {} steps",
            self.swarm.len(),
            self.swarm.arrived_count(),
            self.swarm.len(),
            self.steps
        )
    }
}

#[cfg(test)]
mod tests {
    use crate::input::Input;
    use crate::state::ViewerState;
    use crate::test_plot::plot;
    use glam::DVec2;
    use vortex_apf_model::scene::Scene;
    use vortex_apf_render::Style;

    const SWARM: &str = include_str!("../../../assets/swarms/swarm-100k.toml");

    #[test]
    fn a_swarm_scene_steps_its_swarm_on_each_tick() {
        let scene =
            Scene::from_toml_str(SWARM, "swarm-100k.toml", &["swarm.count=400".into()]).unwrap();
        let mut state = ViewerState::new(scene, Style::default());
        let before = state.swarm.as_ref().unwrap().swarm.positions.clone();
        assert!(state.tick(1.0 / 60.0) && state.tick(1.0 / 60.0));
        let swarm = state.swarm.as_ref().unwrap();
        assert_eq!(swarm.steps, 2);
        assert_eq!(swarm.swarm.len(), before.len());
        assert!(swarm.swarm.positions.iter().all(|p| p.is_finite()));
        assert!(swarm
            .swarm
            .positions
            .iter()
            .zip(&before)
            .any(|(a, b)| a != b));
        assert!(swarm.describe().starts_with("400 robots"));

        // A drag pans, a modifier click adds nothing, and `r` starts the swarm over.
        let moves = [
            Input::CursorMoved(DVec2::new(200.0, 200.0)),
            Input::Button {
                pressed: true,
                modifier: true,
            },
            Input::Button {
                pressed: true,
                modifier: false,
            },
            Input::CursorMoved(DVec2::new(240.0, 230.0)),
            Input::Button {
                pressed: false,
                modifier: false,
            },
            Input::Key('n'),
            Input::Key('m'),
            Input::Key('d'),
        ];
        for input in moves {
            state.handle(input, plot());
        }
        assert!(state.scene.obstacles.is_empty());
        assert!(state.tick(1.0 / 60.0));
        state.handle(Input::Key('r'), plot());
        let swarm = state.swarm.as_ref().unwrap();
        assert_eq!(swarm.steps, 0);
        assert_eq!(swarm.swarm.positions, before);
    }
}

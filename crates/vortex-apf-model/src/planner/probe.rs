//! What the robot sees of the bodies near one position, measured once. A step asks three things
//! of the bodies where it ends — is the robot inside one, which turns does it latch, what force
//! does it feel there — and each used to measure the distances anew. The probe measures them once
//! and all three read the same numbers, so they answer what they answered before, bit for bit.

use glam::DVec2;

use crate::field::{self, Measured, Sample};
use crate::obstacle_index::ObstacleIndex;
use crate::scene::FieldMode;

/// The bodies near one position with their distances: every candidate geometric obstacle of the
/// index (ascending) and, where the field sums them, the map components within ρ0.
pub(super) struct Probe {
    at: DVec2,
    obstacles: Vec<Measured>,
    map: Vec<Measured>,
    /// The map's scratch list of nearest cells per component, kept from step to step.
    nearest: Vec<(u32, f64, DVec2)>,
    /// Whether the field sums map components (closed-form modes but the navigation function).
    with_map: bool,
}

impl Probe {
    pub(super) fn new(index: &ObstacleIndex, at: DVec2) -> Probe {
        let scene = index.scene();
        let mode = scene.field.mode;
        let mut probe = Probe {
            at,
            obstacles: Vec::new(),
            map: Vec::new(),
            nearest: Vec::new(),
            with_map: scene.map.is_some() && !mode.is_solved() && mode != FieldMode::Navigation,
        };
        probe.measure(index, at);
        probe
    }

    /// Measures the bodies near `at` afresh.
    pub(super) fn measure(&mut self, index: &ObstacleIndex, at: DVec2) {
        self.at = at;
        self.obstacles.clear();
        index.measure(at, &mut self.obstacles);
        self.map.clear();
        let scene = index.scene();
        if let (true, Some(map)) = (self.with_map, &scene.map) {
            let (first, rho0) = (scene.obstacles.len(), scene.gains.rho0);
            map.bodies
                .near_with(at, rho0, &mut self.nearest, |c, distance, away| {
                    self.map.push(Measured {
                        body: first + c,
                        centre: map.bodies.components[c].centroid,
                        distance,
                        away,
                        rho0,
                    });
                });
        }
    }

    pub(super) fn at(&self) -> DVec2 {
        self.at
    }

    /// [`ObstacleIndex::obstacle_containing`] at the probe's position: the same body.
    pub(super) fn containing(&self, index: &ObstacleIndex) -> Option<usize> {
        let scene = index.scene();
        self.obstacles
            .iter()
            .find(|m| m.distance < scene.body_margin(&scene.obstacles[m.body]))
            .map(|m| m.body)
            .or_else(|| index.map_component_containing(self.at))
    }

    /// The geometric obstacles within their ρ0, and the map components the field sums, each
    /// with its centre: the bodies whose `auto` turn the robot latches here.
    pub(super) fn in_reach(&self) -> impl Iterator<Item = &Measured> {
        let obstacles = self.obstacles.iter().filter(|m| m.distance <= m.rho0);
        obstacles.chain(&self.map)
    }

    /// The field here with the vortex sign of body `i` given by `sign(i, centre)`: what
    /// [`ObstacleIndex::evaluate_with_signs`] gives at this position.
    pub(super) fn evaluate(
        &self,
        index: &ObstacleIndex,
        sign: impl FnMut(usize, DVec2) -> f64,
    ) -> Sample {
        if let Some(solved) = index.harmonic() {
            return field::solved_sample(solved, self.at);
        }
        let bodies = self.obstacles.iter().chain(&self.map);
        field::evaluate_measured(index.scene(), bodies, self.at, sign)
    }
}

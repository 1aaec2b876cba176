//! Swarms: many robots in one plane, each pulled to its own goal and pushed away from the
//! others by the scene's repulsion law, stepped together.
//!
//! A swarm is described by a [`SwarmSpec`] (how many robots, the region they start in, how each
//! robot's goal follows from its start, a seed) and generated into a [`Swarm`] of positions,
//! goals and arrival flags. The scene file's `[swarm]` table reads into a [`SwarmTable`], whose
//! `validate` turns it into a spec. A [`SwarmRule`] takes from a scene what a step needs: the
//! gains, the field mode and turning direction, the step length and the goal tolerance, and the
//! robots' radius.
//!
//! Steps are synchronous: every robot reads the positions of step k, then all move, so the
//! result depends neither on the order of the robots nor on the thread count. The neighbours
//! that can repel a robot are found by binning the robots into square cells at least as wide
//! as the repulsion's reach, so a step costs O(N) ([`Swarm::step`]); [`Swarm::step_all_pairs`]
//! visits every pair and is the reference the binned step is tested against. The GPU twin of
//! the step lives in the GPU crate (`shaders/swarm.wgsl`).

mod cells;
mod rule;
mod spec;
mod step;
#[cfg(test)]
mod tests;

use glam::DVec2;

pub use crate::scene::{GoalRule, GoalValue, SwarmSpec, SwarmTable};
pub use rule::SwarmRule;
pub use spec::MIN_GAP;
pub use step::StepReport;

/// The state of a swarm: robot i is at `positions[i]`, bound for `goals[i]`, and has arrived
/// when `arrived[i]` (it then stays where it is, still in the way of the others).
#[derive(Debug, Clone, PartialEq)]
pub struct Swarm {
    pub positions: Vec<DVec2>,
    pub goals: Vec<DVec2>,
    pub arrived: Vec<bool>,
}

impl Swarm {
    /// Robots at `positions` bound for `goals` (the same length), none arrived yet.
    pub fn new(positions: Vec<DVec2>, goals: Vec<DVec2>) -> Swarm {
        assert_eq!(positions.len(), goals.len(), "one goal per robot");
        let arrived = vec![false; positions.len()];
        Swarm {
            positions,
            goals,
            arrived,
        }
    }

    /// How many robots the swarm has.
    pub fn len(&self) -> usize {
        self.positions.len()
    }

    /// Whether the swarm has no robots.
    pub fn is_empty(&self) -> bool {
        self.positions.is_empty()
    }

    /// How many robots have arrived.
    pub fn arrived_count(&self) -> usize {
        self.arrived.iter().filter(|&&a| a).count()
    }
}

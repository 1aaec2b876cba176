//! A swarm as a scene describes it: how many robots, where they start, how their goals follow
//! from their starts, and the seed they are drawn from. The swarm module generates the robots.

use super::Bounds;

/// How each robot's goal follows from its start.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum GoalRule {
    /// The start reflected through the region's centre: robots swap places across it, every
    /// path crossing the middle (the antipodal swap).
    Opposite,
    /// The start reflected across the region's vertical centre line (x mirrored).
    MirrorX,
    /// The start reflected across the region's horizontal centre line (y mirrored).
    MirrorY,
    /// Goals on a jittered lattice of their own in this region, assigned at random.
    Region(Bounds),
}

/// A swarm to generate: `count` robots starting in `start`, goals by `goal`, from `seed`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SwarmSpec {
    pub count: usize,
    pub start: Bounds,
    pub goal: GoalRule,
    pub seed: u64,
}

impl SwarmSpec {
    /// The goals' own region, for a rule that has one (the reflections stay in the start's).
    pub fn goal_region(&self) -> Option<Bounds> {
        match self.goal {
            GoalRule::Region(region) => Some(region),
            GoalRule::Opposite | GoalRule::MirrorX | GoalRule::MirrorY => None,
        }
    }
}

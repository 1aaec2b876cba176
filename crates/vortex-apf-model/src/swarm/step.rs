//! The CPU reference step of a swarm, in f64: every robot reads the positions of step k, sums
//! its goal's pull and the repulsion of every robot within reach, and moves one step along the
//! total; then all positions change at once.

use glam::DVec2;

use super::cells::Cells;
use super::{Swarm, SwarmRule};
use crate::field::{attractive, repulsion, vortex};
use crate::par;
use crate::scene::FieldMode;

/// What one step saw: how many robots had arrived, and how close the closest two were, in the
/// positions the step read.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepReport {
    /// Robots that had arrived (and so stayed put).
    pub arrived: usize,
    /// The least distance between two robots' surfaces (centre distance − 2·radius; negative
    /// when two overlap), among pairs within the repulsion's reach; `None` when no two robots
    /// are within ρ0 of each other.
    pub min_separation: Option<f64>,
}

/// Another robot within reach, as the robot sees it: its index, the distance between the two
/// surfaces and the unit vector from it to the robot (zero where they coincide).
#[derive(Debug, Clone, Copy)]
struct Near {
    j: u32,
    distance: f64,
    away: DVec2,
}

/// A robot after the step, and the least surface distance it saw.
struct Moved {
    position: DVec2,
    arrived: bool,
    separation: f64,
}

impl Swarm {
    /// One synchronous step with neighbours found by cell: O(N) for a swarm of bounded density.
    /// The result is [`Swarm::step_all_pairs`]'s, bit for bit: both sum the same terms in
    /// ascending index order.
    pub fn step(&mut self, rule: &SwarmRule) -> StepReport {
        let cells = Cells::build(&self.positions, rule.reach());
        let order = cells.order();
        self.advance(
            rule,
            |k| order[k] as usize,
            |q, visit| cells.around(q, visit),
        )
    }

    /// One synchronous step visiting every pair: O(N²), the reference for [`Swarm::step`].
    pub fn step_all_pairs(&mut self, rule: &SwarmRule) -> StepReport {
        let positions = &self.positions.clone();
        self.advance(
            rule,
            |k| k,
            |_, visit| {
                let all = positions.iter().enumerate();
                all.for_each(|(j, &p)| visit(j as u32, p));
            },
        )
    }

    /// `steps` binned steps; the report of each.
    pub fn run(&mut self, rule: &SwarmRule, steps: usize) -> Vec<StepReport> {
        (0..steps).map(|_| self.step(rule)).collect()
    }

    /// The report a step would give of the swarm as it is now, without moving it.
    pub fn report(&self, rule: &SwarmRule) -> StepReport {
        let cells = Cells::build(&self.positions, rule.reach());
        let separations = par::map_indices(self.len(), |i| {
            let near = self.near(rule, i, &|q, visit| cells.around(q, visit));
            least(&near)
        });
        StepReport {
            arrived: self.arrived_count(),
            min_separation: finite_min(separations.into_iter()),
        }
    }

    /// Every robot stepped from the same positions, the candidates of each listed by
    /// `candidates(position, visit)`, the k-th robot stepped being `robot(k)`; then all move.
    /// The order changes nothing but which memory is read when.
    fn advance(
        &mut self,
        rule: &SwarmRule,
        robot: impl Fn(usize) -> usize + Sync + Send,
        candidates: impl Fn(DVec2, &mut dyn FnMut(u32, DVec2)) + Sync,
    ) -> StepReport {
        let arrived = self.arrived_count();
        let moved = par::map_indices(self.len(), |k| {
            let i = robot(k);
            let near = self.near(rule, i, &candidates);
            self.moved(rule, i, &near)
        });
        let min_separation = finite_min(moved.iter().map(|m| m.separation));
        for (k, m) in moved.into_iter().enumerate() {
            let i = robot(k);
            self.positions[i] = m.position;
            self.arrived[i] = m.arrived;
        }
        StepReport {
            arrived,
            min_separation,
        }
    }

    /// The candidates of robot `i` that lie within reach, in ascending index order whatever
    /// order they were listed in.
    fn near(
        &self,
        rule: &SwarmRule,
        i: usize,
        candidates: &(impl Fn(DVec2, &mut dyn FnMut(u32, DVec2)) + ?Sized),
    ) -> Vec<Near> {
        let q = self.positions[i];
        let diameter = 2.0 * rule.radius();
        let rho0 = rule.gains().rho0;
        let mut near = Vec::new();
        candidates(q, &mut |j, p| {
            if j as usize == i {
                return;
            }
            let offset = q - p;
            let centre = offset.length();
            let distance = centre - diameter;
            if distance < rho0 {
                let away = if centre > 0.0 {
                    offset / centre
                } else {
                    DVec2::ZERO
                };
                near.push(Near { j, distance, away });
            }
        });
        near.sort_unstable_by_key(|n| n.j);
        near
    }

    /// Robot `i` after the step: where it stays (arrived, or no usable force) or where one step
    /// along F/|F| takes it.
    fn moved(&self, rule: &SwarmRule, i: usize, near: &[Near]) -> Moved {
        let (q, goal) = (self.positions[i], self.goals[i]);
        let separation = least(near);
        let stay = |arrived| Moved {
            position: q,
            arrived,
            separation,
        };
        if self.arrived[i] || q.distance(goal) <= rule.goal_tolerance() {
            return stay(true);
        }
        let f = force(rule, q, goal, near);
        let size = f.length();
        if !(size > 0.0 && size.is_finite()) {
            return stay(false);
        }
        let position = q + rule.step() * (f / size);
        Moved {
            position,
            arrived: position.distance(goal) <= rule.goal_tolerance(),
            separation,
        }
    }
}

/// F at `q`: the pull to the robot's own goal plus each neighbour's share by the mode —
/// F_a + Σ F_r (conventional), F_a + Σ F_v (vortex), F_a + Σ (F_r + F_v) (hybrid), the sums of
/// eq. 9–10 of "Vortex Artificial Potential Field for Mobile Robot Path Planning" with the
/// other robots as the obstacles.
fn force(rule: &SwarmRule, q: DVec2, goal: DVec2, near: &[Near]) -> DVec2 {
    let gains = rule.gains();
    let (_, f_a) = attractive(gains, goal, q);
    let (mut f_r, mut f_v) = (DVec2::ZERO, DVec2::ZERO);
    let turns = rule.mode().has_vortex();
    for n in near {
        let (_, f) = repulsion(gains, n.distance, n.away, gains.rho0);
        f_r += f;
        if turns {
            f_v += vortex(f, rule.sign());
        }
    }
    match rule.mode() {
        FieldMode::Vortex => f_a + f_v,
        FieldMode::Hybrid => f_a + (f_r + f_v),
        _ => f_a + f_r,
    }
}

/// The least surface distance among `near` (+∞ when it is empty).
fn least(near: &[Near]) -> f64 {
    near.iter()
        .map(|n| n.distance)
        .fold(f64::INFINITY, f64::min)
}

fn finite_min(values: impl Iterator<Item = f64>) -> Option<f64> {
    let m = values.fold(f64::INFINITY, f64::min);
    m.is_finite().then_some(m)
}

//! The swarm cases of `vortex-apf bench`: 10³ to 10⁶ robots swapping places through the
//! middle of a square, stepped by the GPU kernel and by the f64 CPU reference, as steps per
//! second of the whole swarm.
//!
//! Every size has the same density (one robot per 10 square units, robots of radius 0.5 that
//! repel within 2 units), so a robot has the same few neighbours whatever the count, and a step
//! should cost in proportion to the robots.

use glam::DVec2;
use vortex_apf_gpu::evaluator::GpuKernels;
use vortex_apf_gpu::{GpuError, GpuSwarm, SwarmPipeline};
use vortex_apf_model::scene::{AttractiveLaw, Bounds, Direction, FieldMode, Scene};
use vortex_apf_model::swarm::{GoalRule, Swarm, SwarmRule, SwarmSpec};

use super::{cpu_name, median_seconds, Record};

/// The swarm cases, with their robot counts.
pub const SWARM_CASES: [(&str, usize); 4] = [
    ("swarm-1000", 1_000),
    ("swarm-10000", 10_000),
    ("swarm-100000", 100_000),
    ("swarm-1000000", 1_000_000),
];

/// Robot steps one timed run covers (fewer steps for more robots, at least `MIN_STEPS`).
const ROBOT_STEPS: usize = 2_000_000;
const MIN_STEPS: usize = 5;
/// Square units per robot.
const AREA_PER_ROBOT: f64 = 10.0;

/// The rule every case steps by: the vortex field turning clockwise, a constant pull.
pub fn bench_rule() -> SwarmRule {
    let mut gains = Scene::default_scene().gains;
    gains.k_a = 1.0;
    gains.k_r = 1.0;
    gains.rho0 = 2.0;
    gains.attractive = AttractiveLaw::Conic;
    SwarmRule::new(gains, FieldMode::Vortex, Direction::Cw, (0.1, 0.2), 0.5)
        .expect("the bench's swarm rule is valid")
}

/// `count` robots at the bench's density, each bound for the opposite side of the square.
pub fn bench_swarm(count: usize) -> Swarm {
    let half = 0.5 * (AREA_PER_ROBOT * count as f64).sqrt();
    SwarmSpec {
        count,
        start: Bounds {
            min: DVec2::splat(-half),
            max: DVec2::splat(half),
        },
        goal: GoalRule::Opposite,
        seed: count as u64,
    }
    .generate(bench_rule().radius())
    .expect("the bench's swarms fit their squares")
}

/// Steps a timed run of `count` robots takes.
fn steps_for(count: usize) -> usize {
    (ROBOT_STEPS / count.max(1)).max(MIN_STEPS)
}

/// The records of case `name` of `count` robots: the GPU kernel's while the evaluator has one,
/// and the CPU reference's.
pub fn swarm_records(
    gpu: Option<&GpuKernels>,
    name: &'static str,
    count: usize,
    repetitions: usize,
) -> Result<Vec<Record>, GpuError> {
    let rule = bench_rule();
    let start = bench_swarm(count);
    let steps = steps_for(count);
    let mut records = Vec::new();
    if let Some(gpu) = gpu {
        let pipeline = SwarmPipeline::new(&gpu.ctx);
        let mut swarm = GpuSwarm::new(&gpu.ctx, &pipeline, &start, &rule)?;
        // Compiles the pipelines and fills the caches; the timed runs go on from there.
        swarm.step(&gpu.ctx, 1)?;
        let seconds = median_seconds(repetitions, false, || swarm.step(&gpu.ctx, steps))?;
        records.push(swarm_record(
            name,
            "gpu-swarm",
            count,
            steps,
            seconds,
            &gpu.ctx.info.name,
        ));
    }
    let mut swarm = start.clone();
    swarm.step(&rule);
    let seconds = median_seconds(repetitions, false, || {
        for _ in 0..steps {
            swarm.step(&rule);
        }
        Ok(())
    })?;
    records.push(swarm_record(
        name,
        "cpu-swarm",
        count,
        steps,
        seconds,
        &cpu_name(),
    ));
    Ok(records)
}

fn swarm_record(
    case: &'static str,
    evaluator: &'static str,
    robots: usize,
    steps: usize,
    seconds: f64,
    device: &str,
) -> Record {
    let robot_steps = (robots * steps) as f64;
    Record {
        case,
        evaluator,
        cells: robots,
        obstacles: 0,
        measured_cells: robots,
        seconds,
        seconds_without_readback: None,
        cells_per_second: robots as f64 / seconds,
        pairs_per_second: 0.0,
        iterations: Some(robot_steps),
        cell_iterations_per_second: Some(robot_steps / seconds),
        steps: Some(steps),
        steps_per_second: Some(steps as f64 / seconds),
        device: device.to_string(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_size_has_the_same_density_and_a_few_steps_at_least() {
        for (name, count) in SWARM_CASES {
            assert!(crate::CASE_NAMES.contains(&name), "{name}");
            let swarm = bench_swarm(count);
            assert_eq!(swarm.len(), count);
            assert!(steps_for(count) >= MIN_STEPS);
        }
        let small = bench_swarm(1000);
        let mut stepped = small.clone();
        let report = stepped.step(&bench_rule());
        assert_eq!(report.arrived, 0);
        assert!(stepped.positions.iter().all(|q| q.is_finite()));
    }
}

//! How closely a GPU basin map follows the f64 planner. f32 and f64 trajectories part ways where
//! the flow splits (a saddle, a stall, the rim of a body), so outcomes may disagree there: the
//! checks count those cells and bound their share, and ask most agreeing cells for close
//! iteration counts.

use vortex_apf::basins::BasinMap;
use vortex_apf::planner::Outcome;

/// Largest share of sampled cells whose outcome may differ between f32 and f64.
pub const MAX_DISAGREEMENT: f64 = 0.02;

/// Share of agreeing cells whose iteration counts must be within [`iterations_close`].
const MIN_CLOSE_ITERATIONS: f64 = 0.9;

pub fn iterations_close(gpu: u32, cpu: u32) -> bool {
    gpu.abs_diff(cpu) as f64 <= 2.0 + 0.02 * cpu as f64
}

#[derive(Debug, Default)]
pub struct Agreement {
    pub sampled: usize,
    pub disagreeing: usize,
    pub agreeing_close: usize,
}

/// Few outcomes differ, and most agreeing cells have close iteration counts.
pub fn assert_agrees(what: &str, a: &Agreement, shares: [f64; Outcome::ALL.len()], limit: f64) {
    let disagreement = a.disagreeing as f64 / a.sampled as f64;
    let agreeing = a.sampled - a.disagreeing;
    eprintln!(
        "{what}: {} of {} compared cells disagree ({:.2}%), {} of {agreeing} agreeing have close \
         iteration counts; shares {shares:?}",
        a.disagreeing,
        a.sampled,
        100.0 * disagreement,
        a.agreeing_close,
    );
    assert!(
        disagreement <= limit,
        "{what}: {:.2}% of outcomes disagree (limit {:.1}%)",
        100.0 * disagreement,
        100.0 * limit
    );
    assert!(
        a.agreeing_close as f64 >= MIN_CLOSE_ITERATIONS * agreeing as f64,
        "{what}: only {} of {agreeing} agreeing cells have close iteration counts",
        a.agreeing_close
    );
}

/// Compares a GPU map with the CPU reference map cell by cell, with the bound
/// on a sample of cells.
pub fn check_against_cpu_map(what: &str, gpu: &BasinMap, cpu: &BasinMap) {
    assert_eq!(gpu.spec, cpu.spec);
    assert!(gpu.ends.iter().all(|e| e.is_finite()), "{what}");
    let cells = cpu.outcomes.len();
    let agreeing = (0..cells).filter(|&k| gpu.outcomes[k] == cpu.outcomes[k]);
    let a = Agreement {
        sampled: cells,
        disagreeing: cells - agreeing.clone().count(),
        agreeing_close: agreeing
            .filter(|&k| iterations_close(gpu.iterations[k], cpu.iterations[k]))
            .count(),
    };
    assert_agrees(what, &a, gpu.shares(), MAX_DISAGREEMENT);
}

//! The bench's maze (`bench --harmonic`) keeps its 16 × 16 rooms at every size, so its paths
//! keep their shape as the grid grows: a coarse-to-fine solve should need sweeps in proportion
//! to the side there, not to the area.

use vortex_apf::bench::harmonic::maze;
use vortex_apf::harmonic::{self, HarmonicSettings};

/// The finest level's sweeps at 64², 128² and 256² at most double, to within 5%, per doubling of
/// the side. Before rises past `solve::MAX_RELAXED_RISE` took the plain mean they grew 2.3× and
/// 2.5× (579, 1,349, 3,320).
#[test]
fn the_mazes_sweeps_grow_as_its_side() {
    let settings = HarmonicSettings::default();
    let sweeps: Vec<u32> = [64, 128, 256]
        .into_iter()
        .map(|side| {
            let solved = harmonic::solve(&maze(side), &settings);
            assert!(solved.converged, "{side}²: ran out of sweeps");
            solved.sweeps
        })
        .collect();
    for pair in sweeps.windows(2) {
        assert!(
            pair[1] as f64 <= 2.1 * pair[0] as f64,
            "sweeps {sweeps:?}: more than twice as many per doubling"
        );
    }
}

//! The `[field]` keys of the `harmonic` mode's solve (the `harmonic` module): its grid and its
//! stopping rule, as a scene holds them.

/// Default cells along a geometric scene's longer side. The issue asked for 512; at the solver's
/// measured sweep growth (README, "The harmonic solve") a 512² solve takes minutes on two cores,
/// so the default stays at 128 until the solve is a multigrid one.
pub const DEFAULT_CELLS: u32 = 128;
/// Default stopping threshold on the largest change of v in one sweep.
pub const DEFAULT_TOLERANCE: f64 = 1e-4;
/// Default sweep budget of each level of the coarse-to-fine solve.
pub const DEFAULT_MAX_SWEEPS: u32 = 100_000;
/// The most cells a geometric scene's grid may have along its longer side.
pub const MAX_CELLS: u32 = 8192;

/// The `[field]` keys of the harmonic solve.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HarmonicSettings {
    /// Cells along the longer side of a geometric scene's bounds (`field.harmonic_cells`); a map
    /// scene uses the map's own cells.
    pub cells: u32,
    /// The solve stops when no cell's v changed by more than this in a sweep
    /// (`field.harmonic_tolerance`).
    pub tolerance: f64,
    /// ... or after this many sweeps on one level (`field.harmonic_max_sweeps`), with a warning.
    pub max_sweeps: u32,
}

impl Default for HarmonicSettings {
    fn default() -> Self {
        HarmonicSettings {
            cells: DEFAULT_CELLS,
            tolerance: DEFAULT_TOLERANCE,
            max_sweeps: DEFAULT_MAX_SWEEPS,
        }
    }
}

//! Field grids to files: NumPy's .npz (float32 `x`, `y`, `potential`, `force_x`, `force_y`) or
//! CSV, streamed a band of rows at a time so that no grid is ever held whole.
//!
//! An [`Export`] is checked against every limit when it is made ([`Export::new`]), before any
//! field is computed: the file's size is estimated and compared with the free space where it
//! goes. [`Export::write`] then asks its caller for the field one band of rows at a time
//! ([`bands`]) and writes each band straight into the file, so memory stays at a few bands
//! whatever the grid's size. The file is written to a temporary sibling and renamed into place
//! when complete ([`vortex_apf_render::output`]): a failed or interrupted export leaves nothing behind.

mod csv;
mod npz;

use std::io;
use std::path::{Path, PathBuf};

use vortex_apf_gpu::GpuError;
use vortex_apf_model::grid::{FieldGrid, GridSpec};
use vortex_apf_model::scene::Scene;
use vortex_apf_render::output::{available_space, folder_of, write_atomic_try};

#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum ExportFormat {
    /// NumPy .npz: `numpy.load(path)["potential"]` is an H×W float32 array, row = y index.
    #[default]
    Npz,
    /// One line per cell: x,y,potential,force_x,force_y (for small grids).
    Csv,
}

impl ExportFormat {
    pub const ALL: [ExportFormat; 2] = [ExportFormat::Npz, ExportFormat::Csv];

    /// The name `--format` takes.
    pub fn name(self) -> &'static str {
        match self {
            ExportFormat::Npz => "npz",
            ExportFormat::Csv => "csv",
        }
    }
}

/// Why an export was refused or failed. Each variant's text says what it is about; a cause it
/// carries is its `source()`, never repeated in its text.
#[derive(Debug, thiserror::Error)]
pub enum ExportError {
    /// Writing the file failed (the cause is the I/O error).
    #[error("{path}: cannot write")]
    Io {
        path: String,
        #[source]
        source: io::Error,
    },
    /// The file would not fit where it goes: refused before any work.
    #[error(
        "{path}: the {format} file would take about {needed_mib} MiB, more than the \
         {available_mib} MiB free on its file system; free some space, write it elsewhere \
         or export a smaller --size",
        needed_mib = mib(*needed),
        available_mib = mib(*available)
    )]
    NoSpace {
        path: String,
        format: &'static str,
        needed: u64,
        available: u64,
    },
    /// Computing a band of the field failed.
    #[error(transparent)]
    Gpu(#[from] GpuError),
}

impl ExportError {
    /// Whether the user can fix this in their input (exit status 2 at the command line).
    pub fn is_bad_input(&self) -> bool {
        matches!(self, ExportError::NoSpace { .. })
    }
}

/// Whole MiB, rounded down (as `ls -l --block-size=M` would not, but as the messages compare).
fn mib(bytes: u64) -> u64 {
    bytes >> 20
}

/// Cells in one band: the rows of a band hold about this many (at least one row). A band's three
/// f32 planes are then 12 MiB, and the GPU's buffers for it (16 bytes a cell, output and staging,
/// two slots) 64 MiB, which bounds an export's memory whatever the grid.
pub const BAND_CELLS: u64 = 1 << 20;

/// The grid cut into bands of whole rows, bottom (row 0 = ymin) to top, each a grid of its own
/// with this grid's cell centres ([`GridSpec::sub_grid`]).
pub fn bands(spec: GridSpec) -> impl Iterator<Item = GridSpec> {
    let rows = (BAND_CELLS / spec.width as u64).clamp(1, spec.height as u64) as u32;
    (0..spec.height).step_by(rows as usize).map(move |row0| {
        let rows = rows.min(spec.height - row0);
        spec.sub_grid([0, row0], [spec.width, rows])
    })
}

/// What fills a band: the field at every cell centre of the grid it is given.
pub type BandSource<'a> = dyn FnMut(GridSpec) -> Result<FieldGrid, GpuError> + 'a;

/// An export whose limits have been checked: what [`Export::write`] will write, and where.
#[derive(Debug, Clone)]
pub struct Export {
    path: PathBuf,
    spec: GridSpec,
    format: ExportFormat,
    estimate: u64,
}

impl Export {
    /// Checks `spec` exported as `format` to `path` against every limit, before any work: its
    /// estimated size against the space free on the file system it goes to. (The sides are
    /// limited where the grid is made, [`GridSpec::new`]; zip64 takes any size past 4 GiB.)
    pub fn new(
        scene: &Scene,
        spec: GridSpec,
        format: ExportFormat,
        path: &Path,
    ) -> Result<Export, ExportError> {
        let estimate = match format {
            ExportFormat::Npz => npz::size(spec),
            ExportFormat::Csv => csv::estimate(scene, spec),
        };
        check_space(path, format, estimate, available_space(folder_of(path)))?;
        Ok(Export {
            path: path.to_path_buf(),
            spec,
            format,
            estimate,
        })
    }

    /// The file's size in bytes: exact for .npz, estimated from a sample of the field for CSV.
    pub fn estimate(&self) -> u64 {
        self.estimate
    }

    pub fn spec(&self) -> GridSpec {
        self.spec
    }

    /// Writes the file, asking `field` for each band of [`bands`] (for .npz once per plane,
    /// since a zip member is written whole before the next begins). Atomic: on any failure the
    /// previous file, if any, is untouched and no temporary is left behind.
    pub fn write(&self, field: &mut BandSource<'_>) -> Result<(), ExportError> {
        let result = write_atomic_try(
            &self.path,
            |w| match self.format {
                ExportFormat::Npz => npz::write(self.spec, w, field),
                ExportFormat::Csv => csv::write(self.spec, w, field),
            },
            Failure::Io,
        );
        result.map_err(|failure| match failure {
            Failure::Io(source) => ExportError::Io {
                path: self.path.display().to_string(),
                source,
            },
            Failure::Gpu(e) => ExportError::Gpu(e),
        })
    }
}

/// Refuses an export of `needed` bytes where only `available` are free (unknown: allowed).
fn check_space(
    path: &Path,
    format: ExportFormat,
    needed: u64,
    available: Option<u64>,
) -> Result<(), ExportError> {
    match available {
        Some(available) if needed > available => Err(ExportError::NoSpace {
            path: path.display().to_string(),
            format: match format {
                ExportFormat::Npz => ".npz",
                ExportFormat::Csv => "CSV",
            },
            needed,
            available,
        }),
        _ => Ok(()),
    }
}

/// What stops a write half way: the file's I/O or the field's evaluator.
#[derive(Debug)]
enum Failure {
    Io(io::Error),
    Gpu(GpuError),
}

impl From<io::Error> for Failure {
    fn from(e: io::Error) -> Failure {
        Failure::Io(e)
    }
}

impl From<GpuError> for Failure {
    fn from(e: GpuError) -> Failure {
        Failure::Gpu(e)
    }
}

impl From<zip::result::ZipError> for Failure {
    fn from(e: zip::result::ZipError) -> Failure {
        Failure::Io(e.into())
    }
}

/// The band `field` gives for `band`, checked to be that band.
fn band_of(field: &mut BandSource<'_>, band: GridSpec) -> Result<FieldGrid, Failure> {
    let grid = field(band)?;
    debug_assert_eq!(grid.potential.len(), band.cells());
    Ok(grid)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bands_cover_every_row_once_in_order() {
        let scene = Scene::default_scene();
        for (w, h) in [(1, 1), (3, 7), (2000, 1500), (1 << 21, 3)] {
            let spec = GridSpec {
                bounds: scene.bounds,
                width: w,
                height: h,
            };
            let bands: Vec<GridSpec> = bands(spec).collect();
            assert_eq!(bands.iter().map(|b| b.height).sum::<u32>(), h);
            assert!(bands.iter().all(|b| b.width == w));
            assert!(bands
                .iter()
                .all(|b| b.cells() as u64 <= BAND_CELLS.max(w as u64)));
            let first = bands[0];
            assert!((first.y(0) - spec.y(0)).abs() < 1e-9);
            let last = bands[bands.len() - 1];
            assert!((last.y(last.height - 1) - spec.y(h - 1)).abs() < 1e-9);
        }
    }

    #[test]
    fn no_space_is_refused_with_the_estimate_and_the_way_out() {
        let path = Path::new("out/field.npz");
        let e = check_space(path, ExportFormat::Npz, 12 << 30, Some(5 << 30)).unwrap_err();
        assert!(e.is_bad_input());
        let text = e.to_string();
        assert!(text.starts_with("out/field.npz: "), "{text}");
        assert!(
            text.contains("12288 MiB") && text.contains("5120 MiB"),
            "{text}"
        );
        assert!(text.contains("smaller --size"), "{text}");
        assert!(check_space(path, ExportFormat::Csv, 10, Some(10)).is_ok());
        assert!(check_space(path, ExportFormat::Csv, 10, None).is_ok());
    }

    /// The cause is the error's source, not part of its text: printed as a chain, it appears
    /// once.
    #[test]
    fn a_write_failure_says_its_cause_once() {
        let e = ExportError::Io {
            path: "f.npz".into(),
            source: io::Error::other("No space left on device"),
        };
        assert!(!e.is_bad_input());
        let line = format!("{:#}", anyhow::Error::from(e));
        assert_eq!(line, "f.npz: cannot write: No space left on device");
    }
}

//! CSV: a header, then one line per cell, `x,y,potential,force_x,force_y`, rows from ymin up and
//! cells from xmin along each row; each band's field is computed once.

use std::io::Write;

use super::{band_of, bands, BandSource, Failure};
use vortex_apf_model::grid::{FieldGrid, GridSpec};
use vortex_apf_model::scene::Scene;

const HEADER: &str = "x,y,potential,force_x,force_y\n";

/// Cells along the longer side of the sample [`estimate`] formats.
const SAMPLE_SIDE: u32 = 64;

/// Writes the grid's lines into `out`, the field from `field` a band at a time.
pub(super) fn write(
    spec: GridSpec,
    out: &mut impl Write,
    field: &mut BandSource<'_>,
) -> Result<(), Failure> {
    out.write_all(HEADER.as_bytes())?;
    // The whole grid's centres, as the .npz's x and y hold them.
    let xs: Vec<f32> = (0..spec.width).map(|i| spec.x(i) as f32).collect();
    let mut row0 = 0;
    for band in bands(spec) {
        let grid = band_of(field, band)?;
        for j in 0..band.height {
            let y = spec.y(row0 + j) as f32;
            for (i, x) in xs.iter().enumerate() {
                let k = band.index(i as u32, j);
                writeln!(
                    out,
                    "{x},{y},{},{},{}",
                    grid.potential[k], grid.force_x[k], grid.force_y[k]
                )?;
            }
        }
        row0 += band.height;
    }
    Ok(())
}

/// The file's size in bytes, before any of it is computed: the coordinates' exact share, and
/// the field's from the lengths of the values of a coarse sample of it (the f64 model at
/// [`SAMPLE_SIDE`] cells a side), with a tenth more for what the sample misses.
pub fn estimate(scene: &Scene, spec: GridSpec) -> u64 {
    let len = |v: f32| v.to_string().len() as u64;
    let (w, h) = (spec.width as u64, spec.height as u64);
    let xs: u64 = (0..spec.width).map(|i| len(spec.x(i) as f32)).sum();
    let ys: u64 = (0..spec.height).map(|j| len(spec.y(j) as f32)).sum();
    // Four commas and a newline a line.
    let fixed = HEADER.len() as u64 + h * xs + w * ys + 5 * w * h;
    let sample = FieldGrid::cpu(scene, spec.at_most(SAMPLE_SIDE));
    let sampled: u64 = [&sample.potential, &sample.force_x, &sample.force_y]
        .iter()
        .flat_map(|plane| plane.iter())
        .map(|&v| len(v))
        .sum();
    let per_cell = sampled as f64 / sample.spec.cells() as f64;
    fixed + (1.1 * per_cell * (w * h) as f64).ceil() as u64
}

#[cfg(test)]
mod tests {
    use super::*;

    fn write_cpu(scene: &Scene, spec: GridSpec) -> String {
        let mut out = Vec::new();
        let mut cpu = |band| Ok(FieldGrid::cpu(scene, band));
        write(spec, &mut out, &mut cpu).unwrap();
        String::from_utf8(out).unwrap()
    }

    #[test]
    fn csv_has_a_header_and_one_line_per_cell() {
        let scene = Scene::default_scene();
        let spec = GridSpec::new(scene.bounds, 4, 2).unwrap();
        let text = write_cpu(&scene, spec);
        let lines: Vec<&str> = text.lines().collect();
        assert_eq!(lines.len(), 9);
        assert_eq!(lines[0], "x,y,potential,force_x,force_y");
        assert!(lines[1].starts_with("50,100,"), "{}", lines[1]);
    }

    /// Bands change nothing: the lines are the whole grid's, in its order.
    #[test]
    fn banded_lines_are_the_whole_grids_and_the_estimate_is_close() {
        let scene = Scene::default_scene();
        let spec = GridSpec::new(scene.bounds, 1100, 1000).unwrap();
        assert!(bands(spec).count() > 1);
        let text = write_cpu(&scene, spec);
        let whole = FieldGrid::cpu(&scene, spec);
        let lines: Vec<&str> = text.lines().collect();
        assert_eq!(lines.len(), 1 + spec.cells());
        for (i, j) in [(0, 0), (1099, 0), (17, 999), (500, 954)] {
            let k = spec.index(i, j);
            let expected = format!(
                "{},{},{},{},{}",
                spec.x(i) as f32,
                spec.y(j) as f32,
                whole.potential[k],
                whole.force_x[k],
                whole.force_y[k]
            );
            assert_eq!(lines[1 + k], expected);
        }
        let (actual, estimate) = (text.len() as f64, estimate(&scene, spec) as f64);
        assert!(
            estimate >= actual && estimate < 1.2 * actual,
            "estimate {estimate} for {actual} bytes"
        );
    }
}

//! Field grids to files: NumPy's .npz (float32 `x`, `y`, `potential`, `force_x`, `force_y`) or CSV.
//!
//! The .npz is written by hand: a zip archive of stored (uncompressed) .npy members, which is
//! what `numpy.savez` writes and all `numpy.load` needs, without a zip dependency.

use std::io::{self, Write};
use std::path::Path;

use crate::grid::FieldGrid;
use crate::output::write_atomic_with;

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

#[derive(Debug, thiserror::Error)]
pub enum ExportError {
    #[error("{path}: cannot write: {source}")]
    Io { path: String, source: io::Error },
    #[error("array `{name}` is {bytes} bytes, more than a zip member without zip64 can hold (4 GiB); export a smaller grid")]
    TooLarge { name: &'static str, bytes: u64 },
}

/// Writes `grid` to `path` in `format`, atomically (a reader never sees half a file).
pub fn export(grid: &FieldGrid, path: &Path, format: ExportFormat) -> Result<(), ExportError> {
    let members = members(grid);
    if let Some((name, data)) = members.iter().find(|(_, d)| npy_len(d) > u32::MAX as u64) {
        return Err(ExportError::TooLarge {
            name,
            bytes: npy_len(data),
        });
    }
    write_atomic_with(path, |w| match format {
        ExportFormat::Npz => write_npz(&members, w),
        ExportFormat::Csv => write_csv(grid, w),
    })
    .map_err(|source| ExportError::Io {
        path: path.display().to_string(),
        source,
    })
}

/// A member's name, its shape and its values.
type Member<'a> = (&'static str, Array<'a>);

struct Array<'a> {
    shape: Vec<usize>,
    values: std::borrow::Cow<'a, [f32]>,
}

fn members(grid: &FieldGrid) -> Vec<Member<'_>> {
    let spec = grid.spec;
    let (w, h) = (spec.width as usize, spec.height as usize);
    let plane = |values| Array {
        shape: vec![h, w],
        values: std::borrow::Cow::Borrowed(values),
    };
    vec![
        (
            "x",
            Array {
                shape: vec![w],
                values: (0..spec.width)
                    .map(|i| spec.x(i) as f32)
                    .collect::<Vec<_>>()
                    .into(),
            },
        ),
        (
            "y",
            Array {
                shape: vec![h],
                values: (0..spec.height)
                    .map(|j| spec.y(j) as f32)
                    .collect::<Vec<_>>()
                    .into(),
            },
        ),
        ("potential", plane(&grid.potential)),
        ("force_x", plane(&grid.force_x)),
        ("force_y", plane(&grid.force_y)),
    ]
}

/// The .npy header (format 1.0): magic, version, length, then a Python dict literal padded with
/// spaces and a newline to a multiple of 64 bytes, as NumPy writes it.
fn npy_header(shape: &[usize]) -> Vec<u8> {
    let dims: Vec<String> = shape.iter().map(usize::to_string).collect();
    let shape = match dims.len() {
        1 => format!("({},)", dims[0]),
        _ => format!("({})", dims.join(", ")),
    };
    let mut dict = format!("{{'descr': '<f4', 'fortran_order': False, 'shape': {shape}, }}");
    let unpadded = 10 + dict.len() + 1;
    dict.extend(std::iter::repeat_n(
        ' ',
        unpadded.next_multiple_of(64) - unpadded,
    ));
    dict.push('\n');
    let mut header = b"\x93NUMPY\x01\x00".to_vec();
    header.extend((dict.len() as u16).to_le_bytes());
    header.extend(dict.as_bytes());
    header
}

fn npy_len(a: &Array<'_>) -> u64 {
    npy_header(&a.shape).len() as u64 + 4 * a.values.len() as u64
}

fn npy_bytes<'a>(a: &'a Array<'_>) -> impl Iterator<Item = Vec<u8>> + 'a {
    // Chunks keep the memory for a 1 GiB plane to one copy of a chunk.
    std::iter::once(npy_header(&a.shape)).chain(
        a.values
            .chunks(1 << 16)
            .map(|c| c.iter().flat_map(|v| v.to_le_bytes()).collect()),
    )
}

fn write_npz(members: &[Member], w: &mut impl Write) -> io::Result<()> {
    let mut central = Vec::new();
    let mut offset: u32 = 0;
    let count = members.len() as u16;
    for (name, array) in members {
        let file_name = format!("{name}.npy");
        let mut crc = crc32fast::Hasher::new();
        npy_bytes(array).for_each(|chunk| crc.update(&chunk));
        let crc = crc.finalize();
        let size = npy_len(array) as u32;
        // Version 2.0, no flags, method 0 (stored), DOS time/date of 1980-01-01.
        let common = |out: &mut Vec<u8>| {
            out.extend(20u16.to_le_bytes());
            out.extend(0u16.to_le_bytes());
            out.extend(0u16.to_le_bytes());
            out.extend(0u16.to_le_bytes());
            out.extend(0x0021u16.to_le_bytes());
            out.extend(crc.to_le_bytes());
            out.extend(size.to_le_bytes());
            out.extend(size.to_le_bytes());
            out.extend((file_name.len() as u16).to_le_bytes());
            out.extend(0u16.to_le_bytes());
        };
        let mut local = 0x0403_4b50u32.to_le_bytes().to_vec();
        common(&mut local);
        local.extend(file_name.as_bytes());
        w.write_all(&local)?;
        for chunk in npy_bytes(array) {
            w.write_all(&chunk)?;
        }

        central.extend(0x0201_4b50u32.to_le_bytes());
        central.extend(20u16.to_le_bytes()); // made by
        common(&mut central);
        central.extend([0u8; 10]); // comment length, disk, internal and external attributes
        central.extend(offset.to_le_bytes());
        central.extend(file_name.as_bytes());
        offset = offset
            .checked_add(local.len() as u32 + size)
            .ok_or_else(|| io::Error::other("the archive exceeds 4 GiB; export a smaller grid"))?;
    }
    let mut end = 0x0605_4b50u32.to_le_bytes().to_vec();
    end.extend([0u8; 4]); // this disk, disk with the directory
    end.extend(count.to_le_bytes());
    end.extend(count.to_le_bytes());
    end.extend((central.len() as u32).to_le_bytes());
    end.extend(offset.to_le_bytes());
    end.extend(0u16.to_le_bytes());
    w.write_all(&central)?;
    w.write_all(&end)
}

fn write_csv(grid: &FieldGrid, w: &mut impl Write) -> io::Result<()> {
    let spec = grid.spec;
    writeln!(w, "x,y,potential,force_x,force_y")?;
    for j in 0..spec.height {
        for i in 0..spec.width {
            let k = spec.index(i, j);
            writeln!(
                w,
                "{},{},{},{},{}",
                spec.x(i) as f32,
                spec.y(j) as f32,
                grid.potential[k],
                grid.force_x[k],
                grid.force_y[k]
            )?;
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::grid::GridSpec;
    use crate::scene::Scene;

    fn u16_at(b: &[u8], at: usize) -> usize {
        u16::from_le_bytes([b[at], b[at + 1]]) as usize
    }
    fn u32_at(b: &[u8], at: usize) -> usize {
        u32::from_le_bytes([b[at], b[at + 1], b[at + 2], b[at + 3]]) as usize
    }

    #[test]
    fn npy_headers_are_aligned_and_say_float32() {
        for shape in [vec![7], vec![3, 5], vec![4096, 4096]] {
            let h = npy_header(&shape);
            assert_eq!(h.len() % 64, 0);
            assert_eq!(u16_at(&h, 8), h.len() - 10);
            assert!(h.ends_with(b"\n"));
            let text = String::from_utf8_lossy(&h[10..]).to_string();
            assert!(text.contains("'descr': '<f4'"), "{text}");
        }
        assert!(String::from_utf8_lossy(&npy_header(&[7])).contains("(7,)"));
        assert!(String::from_utf8_lossy(&npy_header(&[3, 5])).contains("(3, 5)"));
    }

    /// Walks the archive by its central directory, as a zip reader does, and reads every array
    /// back: names, shapes, CRCs and values must all survive.
    #[test]
    fn npz_reads_back() {
        let scene = Scene::default_scene();
        let grid = FieldGrid::cpu(&scene, GridSpec::new(scene.bounds, 5, 3).unwrap());
        let mut bytes = Vec::new();
        write_npz(&members(&grid), &mut bytes).unwrap();
        let end = bytes.len() - 22;
        assert_eq!(u32_at(&bytes, end), 0x0605_4b50);
        assert_eq!(u16_at(&bytes, end + 10), 5);
        let mut at = u32_at(&bytes, end + 16);
        let mut found = Vec::new();
        for _ in 0..5 {
            assert_eq!(u32_at(&bytes, at), 0x0201_4b50);
            let crc = u32_at(&bytes, at + 16) as u32;
            let size = u32_at(&bytes, at + 20);
            let name_len = u16_at(&bytes, at + 28);
            let local = u32_at(&bytes, at + 42);
            let name = String::from_utf8(bytes[at + 46..at + 46 + name_len].to_vec()).unwrap();
            assert_eq!(u32_at(&bytes, local), 0x0403_4b50);
            let data = local + 30 + u16_at(&bytes, local + 26);
            let npy = &bytes[data..data + size];
            assert_eq!(crc32fast::hash(npy), crc, "{name}");
            let header = 10 + u16_at(npy, 8);
            let values: Vec<f32> = npy[header..]
                .chunks(4)
                .map(|c| f32::from_le_bytes([c[0], c[1], c[2], c[3]]))
                .collect();
            found.push((name, values));
            at += 46 + name_len;
        }
        let get = |n: &str| &found.iter().find(|(name, _)| name == n).unwrap().1;
        assert_eq!(get("potential.npy"), &grid.potential);
        assert_eq!(get("force_y.npy"), &grid.force_y);
        assert_eq!(get("x.npy").len(), 5);
        assert_eq!(get("y.npy")[0], grid.spec.y(0) as f32);
    }

    #[test]
    fn csv_has_a_header_and_one_line_per_cell() {
        let scene = Scene::default_scene();
        let grid = FieldGrid::cpu(&scene, GridSpec::new(scene.bounds, 4, 2).unwrap());
        let mut out = Vec::new();
        write_csv(&grid, &mut out).unwrap();
        let text = String::from_utf8(out).unwrap();
        let lines: Vec<&str> = text.lines().collect();
        assert_eq!(lines.len(), 9);
        assert_eq!(lines[0], "x,y,potential,force_x,force_y");
        assert!(lines[1].starts_with("50,100,"), "{}", lines[1]);
    }
}

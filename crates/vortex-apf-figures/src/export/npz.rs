//! The .npz container: a zip archive of stored (uncompressed) .npy members, as `numpy.savez`
//! writes it, through the `zip` crate, which switches to zip64 for a member or an archive past
//! 4 GiB (which `numpy.load` reads through Python's zipfile).
//!
//! A zip member is written whole before the next begins, so each plane is written band by band
//! in turn, and each band of the field is computed once per plane: three times in all. The
//! alternatives were holding two planes on disk beside the archive (a third more disk, and
//! twice the writing) or a hand-made zip writer filling three members at once; the field is the
//! cheap part on a real GPU.

use std::io::{Seek, Write};

use zip::write::SimpleFileOptions;
use zip::{CompressionMethod, ZipWriter};

use super::{band_of, bands, BandSource, Failure};
use vortex_apf_model::grid::{FieldGrid, GridSpec};

/// The members, in the order they are written (and listed).
pub const MEMBERS: [&str; 5] = ["x", "y", "potential", "force_x", "force_y"];

/// Bytes per value: float32.
const VALUE_BYTES: u64 = 4;

/// The shape of member `name` of a `spec` grid.
fn shape(spec: GridSpec, name: &str) -> Vec<usize> {
    let (w, h) = (spec.width as usize, spec.height as usize);
    match name {
        "x" => vec![w],
        "y" => vec![h],
        _ => vec![h, w],
    }
}

/// The .npy header (format 1.0): magic, version, length, then a Python dict literal padded with
/// spaces and a newline to a multiple of 64 bytes, as NumPy writes it.
pub fn npy_header(shape: &[usize]) -> Vec<u8> {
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

/// Bytes of one .npy member: its header and its values.
fn npy_len(shape: &[usize]) -> u64 {
    npy_header(shape).len() as u64 + VALUE_BYTES * shape.iter().product::<usize>() as u64
}

/// Whether a member of `len` bytes needs zip64 sizes of its own (the zip crate also switches to
/// zip64 for any member that starts past 4 GiB, and for the directory past it).
fn needs_zip64(len: u64) -> bool {
    len >= zip::ZIP64_BYTES_THR
}

/// The archive's size in bytes: exact below 4 GiB, and past it at most a few hundred bytes
/// over (zip64's extra fields and end records, counted in full): what the free space is
/// checked against.
pub fn size(spec: GridSpec) -> u64 {
    // A local header of 30 bytes and a directory entry of 46, each with the name; the end
    // record of 22.
    let plain: u64 = MEMBERS
        .iter()
        .map(|name| npy_len(&shape(spec, name)) + 30 + 46 + 2 * (name.len() as u64 + 4))
        .sum::<u64>()
        + 22;
    if plain < zip::ZIP64_BYTES_THR {
        plain
    } else {
        // Up to 28 bytes of zip64 fields in each header, the zip64 end record and its locator.
        plain + MEMBERS.len() as u64 * 2 * 28 + 56 + 20
    }
}

/// Writes the archive of `spec`'s grid into `out`, the field from `field` a band at a time.
pub(super) fn write<W: Write + Seek>(
    spec: GridSpec,
    out: W,
    field: &mut BandSource<'_>,
) -> Result<(), Failure> {
    let mut zip = ZipWriter::new(out);
    match write_members(spec, &mut zip, field) {
        Ok(()) => {
            zip.finish()?;
            Ok(())
        }
        Err(e) => {
            // Dropped, the writer would finish the archive anyway, into a file that is about to
            // be removed, and print to stderr when that fails too (a full disk): forgotten, it
            // leaves the one error message to the caller, for a few hundred bytes.
            std::mem::forget(zip);
            Err(e)
        }
    }
}

fn write_members<W: Write + Seek>(
    spec: GridSpec,
    zip: &mut ZipWriter<W>,
    field: &mut BandSource<'_>,
) -> Result<(), Failure> {
    for name in MEMBERS {
        let shape = shape(spec, name);
        let options = SimpleFileOptions::default()
            .compression_method(CompressionMethod::Stored)
            .large_file(needs_zip64(npy_len(&shape)));
        zip.start_file(format!("{name}.npy"), options)?;
        zip.write_all(&npy_header(&shape))?;
        match name {
            "x" => write_values(zip, (0..spec.width).map(|i| spec.x(i) as f32))?,
            "y" => write_values(zip, (0..spec.height).map(|j| spec.y(j) as f32))?,
            _ => {
                for band in bands(spec) {
                    let grid = band_of(field, band)?;
                    write_plane(zip, plane(&grid, name))?;
                }
            }
        }
    }
    Ok(())
}

fn plane<'a>(grid: &'a FieldGrid, name: &str) -> &'a [f32] {
    match name {
        "potential" => &grid.potential,
        "force_x" => &grid.force_x,
        "force_y" => &grid.force_y,
        _ => unreachable!("not a plane: {name}"),
    }
}

/// Little-endian float32s, as the header's `<f4` says.
fn write_plane(out: &mut impl Write, values: &[f32]) -> std::io::Result<()> {
    if cfg!(target_endian = "little") {
        out.write_all(bytemuck::cast_slice(values))
    } else {
        write_values(out, values.iter().copied())
    }
}

fn write_values(out: &mut impl Write, values: impl Iterator<Item = f32>) -> std::io::Result<()> {
    let mut chunk = Vec::with_capacity(1 << 16);
    for v in values {
        chunk.extend(v.to_le_bytes());
        if chunk.len() == chunk.capacity() {
            out.write_all(&chunk)?;
            chunk.clear();
        }
    }
    out.write_all(&chunk)
}

#[cfg(test)]
mod tests {
    use std::io::{Cursor, Read, SeekFrom};

    use super::*;
    use vortex_apf_model::scene::Scene;

    fn u16_at(b: &[u8], at: usize) -> usize {
        u16::from_le_bytes([b[at], b[at + 1]]) as usize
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

    fn cpu_bands(
        scene: &Scene,
    ) -> impl FnMut(GridSpec) -> Result<FieldGrid, vortex_apf_gpu::GpuError> + '_ {
        move |band| Ok(FieldGrid::cpu(scene, band))
    }

    /// Read back with the zip crate's reader: names, sizes, CRCs and every value must survive,
    /// and the size is the one [`size`] promised.
    #[test]
    fn npz_reads_back_band_by_band() {
        let scene = Scene::default_scene();
        // Taller than one band, so the planes are written in several.
        let spec = GridSpec::new(scene.bounds, 1500, 1000).unwrap();
        let mut bytes = Cursor::new(Vec::new());
        write(spec, &mut bytes, &mut cpu_bands(&scene)).unwrap();
        let bytes = bytes.into_inner();
        assert_eq!(bytes.len() as u64, size(spec));
        let whole = FieldGrid::cpu(&scene, spec);
        let mut archive = zip::ZipArchive::new(Cursor::new(bytes)).unwrap();
        let names: Vec<&str> = archive.file_names().collect();
        assert_eq!(names.len(), 5);
        for (i, name) in MEMBERS.iter().enumerate() {
            let mut member = archive.by_index(i).unwrap();
            assert_eq!(member.name(), format!("{name}.npy"));
            assert_eq!(member.compression(), CompressionMethod::Stored);
            let mut npy = Vec::new();
            member.read_to_end(&mut npy).unwrap(); // checks the CRC
            let header = 10 + u16_at(&npy, 8);
            assert_eq!(&npy[..header], npy_header(&shape(spec, name)).as_slice());
            let values: Vec<f32> = bytemuck::pod_collect_to_vec(&npy[header..]);
            match *name {
                "x" => assert_eq!(values[7], spec.x(7) as f32),
                "y" => assert_eq!(values[999], spec.y(999) as f32),
                _ => assert_eq!(values, plane(&whole, name), "{name}"),
            }
        }
    }

    /// A file that keeps what is written except long runs of zeros, so a 12 GiB archive of a
    /// zero field can be written and read back in a test.
    #[derive(Default)]
    struct Sparse {
        /// (offset, bytes) of every write but long all-zero ones; later ones win on reading.
        chunks: Vec<(u64, Vec<u8>)>,
        len: u64,
        at: u64,
    }

    impl Write for Sparse {
        fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
            if buf.len() < 4096 || buf.iter().any(|&b| b != 0) {
                self.chunks.push((self.at, buf.to_vec()));
            }
            self.at += buf.len() as u64;
            self.len = self.len.max(self.at);
            Ok(buf.len())
        }
        fn flush(&mut self) -> std::io::Result<()> {
            Ok(())
        }
    }

    impl Seek for Sparse {
        fn seek(&mut self, to: SeekFrom) -> std::io::Result<u64> {
            self.at = match to {
                SeekFrom::Start(o) => o,
                SeekFrom::End(d) => (self.len as i64 + d) as u64,
                SeekFrom::Current(d) => (self.at as i64 + d) as u64,
            };
            Ok(self.at)
        }
    }

    impl Read for Sparse {
        fn read(&mut self, buf: &mut [u8]) -> std::io::Result<usize> {
            let n = (buf.len() as u64).min(self.len.saturating_sub(self.at)) as usize;
            buf[..n].fill(0);
            for (o, c) in &self.chunks {
                let (start, end) = (
                    *o.max(&self.at),
                    (o + c.len() as u64).min(self.at + n as u64),
                );
                if start < end {
                    let src = &c[(start - o) as usize..(end - o) as usize];
                    buf[(start - self.at) as usize..(end - self.at) as usize].copy_from_slice(src);
                }
            }
            self.at += n as u64;
            Ok(n)
        }
    }

    /// The largest grid: each plane is 4 GiB and 128 bytes, so every plane member needs zip64
    /// sizes and starts past 4 GiB but the first; the directory needs zip64 too. The zip
    /// crate's reader finds every member at its size.
    #[test]
    fn the_largest_grid_is_a_zip64_archive() {
        let scene = Scene::default_scene();
        let spec = GridSpec::new(scene.bounds, 32768, 32768).unwrap();
        let mut zeros = |band: GridSpec| Ok(FieldGrid::zeroed(band));
        let mut file = Sparse::default();
        write(spec, &mut file, &mut zeros).unwrap();
        let expected = size(spec);
        assert!(
            (expected - 400..=expected).contains(&file.len),
            "{} vs {expected}",
            file.len
        );
        file.at = 0;
        let mut archive = zip::ZipArchive::new(file).unwrap();
        for (i, name) in MEMBERS.iter().enumerate() {
            let member = archive.by_index_raw(i).unwrap();
            assert_eq!(member.name(), format!("{name}.npy"));
            assert_eq!(member.size(), npy_len(&shape(spec, name)), "{name}");
            if i >= 2 {
                assert!(member.size() > u32::MAX as u64);
            }
        }
        let mut potential = archive.by_index(2).unwrap();
        let mut header = vec![0; 128];
        potential.read_exact(&mut header).unwrap();
        assert_eq!(header, npy_header(&[32768, 32768]));
    }
}

//! PNG files, written atomically: encoded into a temporary file in the destination's folder,
//! then renamed over it, so a failure never leaves a truncated image behind.

use std::io::{self, Write};
use std::path::{Path, PathBuf};

use image::RgbaImage;

use super::RenderError;
use crate::output::write_atomic_try;

/// Fails (as bad input) unless `path`'s folder exists, so a long render is not wasted on a typo.
pub fn check_output_path(path: &Path) -> Result<(), RenderError> {
    let folder = folder_of(path);
    if !folder.is_dir() {
        return Err(RenderError::BadInput(format!(
            "{}: the folder {} does not exist; create it first",
            path.display(),
            folder.display()
        )));
    }
    if path.is_dir() {
        return Err(RenderError::BadInput(format!(
            "{}: is a folder; give a file name such as field.png",
            path.display()
        )));
    }
    Ok(())
}

fn folder_of(path: &Path) -> PathBuf {
    match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    }
}

/// The fast encoder ([`png::Compression::Fast`]): files that are written often or large.
const FAST: png::DeflateCompression = png::DeflateCompression::FdeflateUltraFast;

/// Writes `image` to `path` as PNG; an existing file is replaced only once the new one is
/// complete (through [`crate::output::write_atomic_try`]).
pub fn write_png_atomic(image: &RgbaImage, path: &Path) -> Result<(), RenderError> {
    encode_png(path, image.dimensions(), FAST, |write| {
        write(image.as_raw())
    })
}

/// [`write_png_atomic`] with zlib's level 3 rather than the fast encoder: for figures that are
/// kept and shared, whose smooth colour gradients compress poorly. On a figure set and report
/// (16 figures, this project's 2-core machine) the fast encoder wrote 15.6 MB in 0.17 s, level
/// 3 8.7 MB in 0.87 s, zlib's default level 6 8.2 MB in 1.86 s: level 3 keeps nearly all of
/// the default's compression for under half its time.
pub fn write_png_compact_atomic(image: &RgbaImage, path: &Path) -> Result<(), RenderError> {
    encode_png(
        path,
        image.dimensions(),
        png::DeflateCompression::Level(3),
        |write| write(image.as_raw()),
    )
}

/// Writes a `width`×`height` RGBA8 PNG whose pixels `produce` hands over a band of rows at a time,
/// top to bottom, through the callback it is given: the image is never held whole. Atomic like
/// [`write_png_atomic`]; if `produce` fails, its error is returned and no file is left.
pub(crate) fn write_png_streamed_atomic(
    path: &Path,
    width: u32,
    height: u32,
    produce: impl FnOnce(&mut dyn FnMut(&[u8]) -> Result<(), RenderError>) -> Result<(), RenderError>,
) -> Result<(), RenderError> {
    encode_png(path, (width, height), FAST, produce)
}

/// The one PNG encoder every writer above goes through: RGBA8 rows from `produce`, adaptive
/// filters, the given deflate effort, written atomically.
fn encode_png(
    path: &Path,
    (width, height): (u32, u32),
    compression: png::DeflateCompression,
    produce: impl FnOnce(&mut dyn FnMut(&[u8]) -> Result<(), RenderError>) -> Result<(), RenderError>,
) -> Result<(), RenderError> {
    check_output_path(path)?;
    let io_error = |e: io::Error| RenderError::Io {
        path: path.display().to_string(),
        message: e.to_string(),
    };
    let png_error = |e: png::EncodingError| io_error(io::Error::other(e));
    write_atomic_try(
        path,
        |out| {
            let mut encoder = png::Encoder::new(out, width, height);
            encoder.set_color(png::ColorType::Rgba);
            encoder.set_depth(png::BitDepth::Eight);
            encoder.set_deflate_compression(compression);
            // Adaptive filters whatever the effort: they pay off on smooth gradients.
            encoder.set_filter(png::Filter::Adaptive);
            let mut writer = encoder.write_header().map_err(png_error)?;
            let mut stream = writer.stream_writer().map_err(png_error)?;
            produce(&mut |rows| stream.write_all(rows).map_err(io_error))?;
            stream.finish().map_err(png_error)
        },
        io_error,
    )
}

/// Reads a PNG (or any format the `image` crate is built with) as RGBA8.
pub fn read_image(path: &Path) -> Result<RgbaImage, RenderError> {
    if !path.is_file() {
        return Err(RenderError::BadInput(format!(
            "{}: no such file",
            path.display()
        )));
    }
    image::open(path).map(|i| i.to_rgba8()).map_err(|e| {
        RenderError::BadInput(format!("{}: not a readable image: {e}", path.display()))
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::fs;

    fn scratch(name: &str) -> PathBuf {
        let dir =
            std::env::temp_dir().join(format!("vortex-apf-png-{}-{name}", std::process::id()));
        fs::create_dir_all(&dir).unwrap();
        dir
    }

    #[test]
    fn writes_and_replaces_without_leaving_temporaries() {
        let dir = scratch("replace");
        let path = dir.join("a.png");
        write_png_atomic(
            &RgbaImage::from_pixel(3, 2, image::Rgba([1, 2, 3, 255])),
            &path,
        )
        .unwrap();
        write_png_atomic(
            &RgbaImage::from_pixel(5, 4, image::Rgba([9, 9, 9, 255])),
            &path,
        )
        .unwrap();
        assert_eq!(read_image(&path).unwrap().dimensions(), (5, 4));
        let names: Vec<_> = fs::read_dir(&dir)
            .unwrap()
            .map(|e| e.unwrap().file_name())
            .collect();
        assert_eq!(names.len(), 1, "{names:?}");
        fs::remove_dir_all(dir).unwrap();
    }

    #[test]
    fn a_missing_folder_is_bad_input_and_creates_nothing() {
        let dir = scratch("missing");
        let path = dir.join("nope").join("a.png");
        let err = write_png_atomic(&RgbaImage::new(1, 1), &path).unwrap_err();
        assert!(
            err.is_bad_input() && err.to_string().contains("does not exist"),
            "{err}"
        );
        assert!(!dir.join("nope").exists());
        assert!(read_image(&path).unwrap_err().is_bad_input());
        fs::remove_dir_all(dir).unwrap();
    }
}

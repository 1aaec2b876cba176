//! Writing result files so that a reader never sees half of one: each file is written to a
//! temporary sibling and renamed over the target only once it is complete.

use std::fs;
use std::io::{self, Write};
use std::path::{Path, PathBuf};

/// A problem with where output should go, found before any work is done.
#[derive(Debug, thiserror::Error)]
#[error("{path}: {message}")]
pub struct OutputError {
    pub path: PathBuf,
    pub message: String,
}

/// Writes `contents` to `path` atomically: on any failure the old file (if any) is untouched and
/// no temporary file is left behind.
pub fn write_atomic(path: &Path, contents: &[u8]) -> io::Result<()> {
    write_atomic_with(path, |w| w.write_all(contents))
}

/// Like [`write_atomic`], with the contents produced by `write` into a buffered writer.
pub fn write_atomic_with(
    path: &Path,
    write: impl FnOnce(&mut io::BufWriter<fs::File>) -> io::Result<()>,
) -> io::Result<()> {
    write_atomic_try(path, write, |e| e)
}

/// Like [`write_atomic_with`] for a producer with errors of its own (a render that may fail
/// half way): the file's own I/O errors become `E` through `io_error`.
pub fn write_atomic_try<E>(
    path: &Path,
    write: impl FnOnce(&mut io::BufWriter<fs::File>) -> Result<(), E>,
    io_error: impl Fn(io::Error) -> E,
) -> Result<(), E> {
    let temporary = temporary_sibling(path);
    let result = (|| {
        let file = fs::File::create(&temporary).map_err(&io_error)?;
        let mut file = io::BufWriter::new(file);
        write(&mut file)?;
        let file = file.into_inner().map_err(|e| io_error(e.into_error()))?;
        file.sync_all().map_err(&io_error)?;
        fs::rename(&temporary, path).map_err(&io_error)
    })();
    if result.is_err() {
        let _ = fs::remove_file(&temporary);
    }
    result
}

fn temporary_sibling(path: &Path) -> PathBuf {
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    path.with_file_name(format!(".{name}.{}.tmp", std::process::id()))
}

/// Creates `dir` if needed and checks that files can be written in it, so a run that would fail
/// at the end fails at the start instead.
pub fn prepare_output_dir(dir: &Path) -> Result<(), OutputError> {
    let fail = |message: String| OutputError {
        path: dir.to_path_buf(),
        message,
    };
    fs::create_dir_all(dir).map_err(|e| fail(format!("cannot create the output folder: {e}")))?;
    check_writable_dir(dir)
}

/// Checks that the folder exists and accepts new files (without creating it).
pub fn check_writable_dir(dir: &Path) -> Result<(), OutputError> {
    let fail = |message: String| OutputError {
        path: dir.to_path_buf(),
        message,
    };
    if !dir.is_dir() {
        return Err(fail("the output folder does not exist".into()));
    }
    let probe = dir.join(format!(".vortex-apf-probe-{}", std::process::id()));
    fs::write(&probe, b"").map_err(|e| fail(format!("cannot write in the output folder: {e}")))?;
    let _ = fs::remove_file(&probe);
    Ok(())
}

/// Checks that the folder a file will be written to exists and is writable.
pub fn check_output_file(path: &Path) -> Result<(), OutputError> {
    let parent = match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    };
    check_writable_dir(parent).map_err(|e| OutputError {
        path: path.to_path_buf(),
        message: e.message,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_failed_write_keeps_the_old_file() {
        let dir = std::env::temp_dir().join(format!("vortex-apf-output-{}", std::process::id()));
        fs::create_dir_all(&dir).unwrap();
        let target = dir.join("result.txt");
        write_atomic(&target, b"old").unwrap();
        let failed = write_atomic_with(&target, |w| {
            w.write_all(b"half")?;
            Err(io::Error::other("boom"))
        });
        assert!(failed.is_err());
        assert_eq!(fs::read(&target).unwrap(), b"old");
        let leftovers = fs::read_dir(&dir).unwrap().count();
        assert_eq!(leftovers, 1, "no temporary file may remain");
        fs::remove_dir_all(&dir).unwrap();
    }
}

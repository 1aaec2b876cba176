//! Writing result files so that a reader never sees half of one: each file is written to a
//! temporary sibling and renamed over the target only once it is complete.
//!
//! The temporaries in progress are known to [`remove_temporaries`], which a shell calls when the
//! user interrupts a run (Ctrl-C), so an interrupted run leaves nothing behind either.

use std::fs;
use std::io::{self, Write};
use std::path::{Path, PathBuf};
use std::sync::Mutex;

/// The temporaries being written, and whether [`remove_temporaries`] has been called (after
/// which no new one is started). Created and renamed under this lock, so an interrupt never
/// misses one.
static TEMPORARIES: Mutex<Temporaries> = Mutex::new(Temporaries {
    paths: Vec::new(),
    abandoned: false,
});

struct Temporaries {
    paths: Vec<PathBuf>,
    abandoned: bool,
}

/// Removes every temporary file still being written and refuses new ones: for a shell's
/// interrupt handler, just before the process exits. Safe to call from any thread.
pub fn remove_temporaries() {
    let mut list = TEMPORARIES.lock().unwrap_or_else(|e| e.into_inner());
    list.abandoned = true;
    for path in list.paths.drain(..) {
        let _ = fs::remove_file(path);
    }
}

/// Creates `temporary`, registered so that [`remove_temporaries`] finds it.
fn create_temporary(temporary: &Path) -> io::Result<fs::File> {
    let mut list = TEMPORARIES.lock().unwrap_or_else(|e| e.into_inner());
    if list.abandoned {
        return Err(io::Error::other("interrupted"));
    }
    let file = fs::File::create(temporary)?;
    list.paths.push(temporary.to_path_buf());
    Ok(file)
}

/// Renames the finished `temporary` over `path` (or removes it) and forgets it.
fn settle_temporary(temporary: &Path, path: Option<&Path>) -> io::Result<()> {
    let mut list = TEMPORARIES.lock().unwrap_or_else(|e| e.into_inner());
    list.paths.retain(|p| p != temporary);
    match path {
        Some(path) if !list.abandoned => fs::rename(temporary, path),
        Some(_) => {
            let _ = fs::remove_file(temporary);
            Err(io::Error::other("interrupted"))
        }
        None => {
            let _ = fs::remove_file(temporary);
            Ok(())
        }
    }
}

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
    let file = create_temporary(&temporary).map_err(&io_error)?;
    let result = (|| {
        let mut file = io::BufWriter::new(file);
        write(&mut file)?;
        let file = file.into_inner().map_err(|e| io_error(e.into_error()))?;
        file.sync_all().map_err(&io_error)
    })();
    let settled = settle_temporary(&temporary, result.is_ok().then_some(path));
    result?;
    settled.map_err(io_error)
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
pub(crate) fn check_writable_dir(dir: &Path) -> Result<(), OutputError> {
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
    check_writable_dir(folder_of(path)).map_err(|e| OutputError {
        path: path.to_path_buf(),
        message: e.message,
    })
}

/// The folder `path` is written in (`.` for a bare file name).
pub fn folder_of(path: &Path) -> &Path {
    match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    }
}

/// Bytes free for this user on the file system holding `path` (a file or a folder that
/// exists); `None` where that cannot be known (no such call on this platform, or it failed).
pub fn available_space(path: &Path) -> Option<u64> {
    #[cfg(all(feature = "native", any(unix, windows)))]
    {
        fs4::available_space(path).ok()
    }
    #[cfg(not(all(feature = "native", any(unix, windows))))]
    {
        let _ = path;
        None
    }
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

    #[test]
    fn the_temporary_is_known_while_it_is_written() {
        let dir = std::env::temp_dir().join(format!("vortex-apf-output-t-{}", std::process::id()));
        fs::create_dir_all(&dir).unwrap();
        let target = dir.join("result.bin");
        write_atomic_with(&target, |w| {
            w.write_all(b"part")?;
            let list = TEMPORARIES.lock().unwrap();
            assert!(list.paths.iter().any(|p| p.starts_with(&dir)), "registered");
            Ok(())
        })
        .unwrap();
        let list = TEMPORARIES.lock().unwrap();
        assert!(!list.paths.iter().any(|p| p.starts_with(&dir)), "forgotten");
        drop(list);
        assert_eq!(fs::read(&target).unwrap(), b"part");
        fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    #[cfg(unix)]
    fn free_space_is_known_on_unix() {
        let free = available_space(&std::env::temp_dir()).expect("statvfs");
        assert!(free > 0);
    }
}

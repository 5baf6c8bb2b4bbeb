//! Writing a finished report to a file, whole or not at all.
//!
//! A regular file is written to a temporary file beside it and renamed over it, so a
//! reader never sees half a report and a failed run leaves the old file alone. A path
//! that is not a regular file (`/dev/null`, `/dev/stdout`, a named pipe) is written in
//! place: renaming over it would replace the device or pipe with a plain file, which,
//! run as root on `/dev/null`, breaks every later program that reads it. A symbolic
//! link is followed, so the link stays and its target gets the new text.

use std::io::Write;
use std::path::{Path, PathBuf};

/// Write `bytes` to `path`: atomically for a regular or new file, in place otherwise.
pub fn write_atomically(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    let target = match std::fs::canonicalize(path) {
        Ok(resolved) => resolved,
        // A new file: nothing to follow or to keep.
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => path.to_path_buf(),
        Err(e) => return Err(e),
    };
    match std::fs::metadata(&target) {
        Ok(meta) if !meta.is_file() && !meta.is_dir() => write_in_place(&target, bytes),
        _ => write_then_rename(&target, bytes),
    }
}

fn write_in_place(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    let mut file = std::fs::OpenOptions::new().write(true).open(path)?;
    file.write_all(bytes)?;
    file.flush()
}

fn write_then_rename(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    let tmp = temporary_beside(path);
    let written = std::fs::write(&tmp, bytes).and_then(|()| std::fs::rename(&tmp, path));
    if written.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    written
}

/// A hidden name in the same directory (rename is atomic only within one file system),
/// unique per process so two runs writing the same report do not share it.
fn temporary_beside(path: &Path) -> PathBuf {
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    path.with_file_name(format!(".{name}.{}.partial", std::process::id()))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scratch(name: &str) -> PathBuf {
        let dir =
            std::env::temp_dir().join(format!("rotordrive-file-{name}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        dir
    }

    #[test]
    fn a_regular_file_is_replaced_whole_and_no_temporary_is_left() {
        let dir = scratch("regular");
        let path = dir.join("modes.csv");
        std::fs::write(&path, "old text that is longer than the new one").unwrap();
        write_atomically(&path, b"new").unwrap();
        assert_eq!(std::fs::read_to_string(&path).unwrap(), "new");
        let names: Vec<_> = std::fs::read_dir(&dir).unwrap().collect();
        assert_eq!(names.len(), 1, "temporary file left behind: {names:?}");
    }

    #[test]
    fn a_missing_directory_is_an_error_and_writes_nothing() {
        let dir = scratch("missing");
        let path = dir.join("no/such/dir/out.json");
        assert!(write_atomically(&path, b"{}").is_err());
        assert!(!dir.join("no").exists());
    }

    // A named pipe stands for `/dev/null` and `/dev/stdout`: it takes the same path
    // (not a regular file), and a regression replaces a scratch pipe, not the
    // machine's `/dev/null`.
    #[cfg(unix)]
    #[test]
    fn a_named_pipe_stays_a_pipe_and_gets_the_text() {
        use std::os::unix::fs::FileTypeExt;
        let dir = scratch("pipe");
        let pipe = dir.join("to-plotter");
        let made = std::process::Command::new("mkfifo").arg(&pipe).status();
        assert!(made.is_ok_and(|s| s.success()), "mkfifo failed");
        let reader = {
            let pipe = pipe.clone();
            std::thread::spawn(move || std::fs::read_to_string(pipe).unwrap())
        };
        write_atomically(&pipe, b"through the pipe").unwrap();
        let kind = std::fs::metadata(&pipe).unwrap().file_type();
        // Checked before joining: a replaced pipe would leave the reader waiting.
        assert!(kind.is_fifo(), "the pipe was replaced: {kind:?}");
        assert_eq!(reader.join().unwrap(), "through the pipe");
    }

    #[cfg(unix)]
    #[test]
    fn a_symbolic_link_is_kept_and_its_target_written() {
        let dir = scratch("link");
        let target = dir.join("report.txt");
        let link = dir.join("latest.txt");
        std::fs::write(&target, "old").unwrap();
        std::os::unix::fs::symlink(&target, &link).unwrap();
        write_atomically(&link, b"new").unwrap();
        assert!(std::fs::symlink_metadata(&link)
            .unwrap()
            .file_type()
            .is_symlink());
        assert_eq!(std::fs::read_to_string(&target).unwrap(), "new");
    }
}

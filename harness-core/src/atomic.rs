//! Files written whole or not at all, used by every command that writes one: the text or bytes
//! go to `PATH.tmp` in the same directory, which is fsync'ed and renamed over `PATH` (then the
//! directory is fsync'ed). A reader sees the old file or the complete new one, never a
//! truncated one; on failure the temporary is removed and `PATH` is untouched.

use crate::error::HarnessError;
use std::fs::File;
use std::io::Write;
use std::path::{Path, PathBuf};

/// `path` with `suffix` appended to its file name (`shard-3.csv` → `shard-3.csv.journal`).
pub fn with_suffix(path: &Path, suffix: &str) -> PathBuf {
    let mut name = path.file_name().unwrap_or_default().to_os_string();
    name.push(suffix);
    path.with_file_name(name)
}

pub(crate) fn io_error(path: &Path, what: &str, e: std::io::Error) -> HarnessError {
    HarnessError::Runtime(format!("{}: cannot {what}: {e}", path.display()))
}

/// fsyncs the directory holding `path`, so a created or renamed entry survives a crash.
pub fn sync_dir(path: &Path) -> std::io::Result<()> {
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    };
    File::open(dir)?.sync_all()
}

/// Writes `bytes` to `path` atomically: `PATH.tmp` in the same directory, fsync, rename,
/// fsync of the directory. On failure the temporary is removed and `path` is untouched.
pub(crate) fn replace_file(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    let tmp = with_suffix(path, ".tmp");
    let result = File::create(&tmp)
        .and_then(|mut f| {
            f.write_all(bytes)?;
            f.sync_all()
        })
        .and_then(|()| std::fs::rename(&tmp, path));
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result?;
    sync_dir(path)
}

/// `replace_file` for `--out PATH`, the error naming it.
pub fn write_atomically(path: &Path, text: &str) -> Result<(), HarnessError> {
    write_bytes_atomically(path, text.as_bytes())
}

/// [`write_atomically`] of the text `write` writes (buffered): `PATH.tmp`, fsync, rename,
/// fsync of the directory; on failure the temporary is removed and `path` is untouched.
pub fn write_atomically_with(
    path: &Path,
    write: impl FnOnce(&mut dyn Write) -> Result<(), HarnessError>,
) -> Result<(), HarnessError> {
    let tmp = with_suffix(path, ".tmp");
    let fail = |e: std::io::Error| io_error(path, "write", e);
    let result = File::create(&tmp).map_err(fail).and_then(|file| {
        let mut w = std::io::BufWriter::with_capacity(1 << 16, file);
        write(&mut w)?;
        let file = w.into_inner().map_err(|e| fail(e.into_error()))?;
        file.sync_all().map_err(fail)?;
        std::fs::rename(&tmp, path).map_err(fail)
    });
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result?;
    sync_dir(path).map_err(fail)
}

/// [`write_atomically`] for binary files.
pub fn write_bytes_atomically(path: &Path, bytes: &[u8]) -> Result<(), HarnessError> {
    replace_file(path, bytes).map_err(|e| io_error(path, "write", e))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_failed_write_leaves_the_old_file_and_no_temporary() {
        let dir = tempfile::tempdir().unwrap();
        let out = dir.path().join("a.csv");
        write_atomically(&out, "old\n").unwrap();
        let e = write_atomically_with(&out, |w| {
            w.write_all(b"half").unwrap();
            Err(HarnessError::Runtime("stopped".into()))
        });
        assert_eq!(e.unwrap_err().to_string(), "stopped");
        assert_eq!(std::fs::read_to_string(&out).unwrap(), "old\n");
        assert!(!with_suffix(&out, ".tmp").exists());
        write_bytes_atomically(&out, b"new\n").unwrap();
        assert_eq!(std::fs::read(&out).unwrap(), b"new\n");
        assert_eq!(
            with_suffix(&out, ".journal"),
            dir.path().join("a.csv.journal")
        );
    }
}

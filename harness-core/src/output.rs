//! Where a command's text goes: a file given by `--out` (atomically, or created and buffered)
//! or stdout.

use crate::atomic;
use crate::error::HarnessError;
use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::Path;

/// Runs `write` on the `--out` file `out`, or on stdout when there is none. The file is written
/// whole or not at all: `OUT.tmp` in the same directory (created before `write` runs, so an
/// unwritable directory is found before any work), flushed, fsynced and renamed over `OUT`; on
/// any failure the temporary is removed and `OUT` is untouched.
///
/// ```
/// use harness_core::output::to_out_or_stdout;
/// use harness_core::HarnessError;
///
/// let dir = std::env::temp_dir().join(format!("tsd-doc-{}", std::process::id()));
/// std::fs::create_dir_all(&dir).unwrap();
/// let out = dir.join("a.csv");
/// to_out_or_stdout(Some(&out), |w| Ok(w.write_all(b"x\n").unwrap())).unwrap();
/// let failed = to_out_or_stdout(Some(&out), |w| {
///     w.write_all(b"half").unwrap();
///     Err(HarnessError::Runtime("stopped".into()))
/// });
/// assert!(failed.is_err());
/// assert_eq!(std::fs::read_to_string(&out).unwrap(), "x\n"); // the complete file survives
/// assert!(!dir.join("a.csv.tmp").exists());
/// std::fs::remove_dir_all(&dir).unwrap();
/// ```
pub fn to_out_or_stdout(
    out: Option<&Path>,
    write: impl FnOnce(&mut dyn Write) -> Result<(), HarnessError>,
) -> Result<(), HarnessError> {
    let Some(path) = out else {
        return write(&mut BufWriter::new(std::io::stdout().lock()));
    };
    let tmp = atomic::with_suffix(path, ".tmp");
    let file = File::create(&tmp).map_err(|e| {
        HarnessError::field("out", format!(" {}: cannot create: {e}", path.display()))
    })?;
    let mut w = BufWriter::new(file);
    let fail = |what: &str, e: std::io::Error| {
        HarnessError::Runtime(format!("{}: cannot {what}: {e}", path.display()))
    };
    let result = write(&mut w).and_then(|()| {
        let file = w.into_inner().map_err(|e| fail("write", e.into_error()))?;
        file.sync_all().map_err(|e| fail("write", e))?;
        std::fs::rename(&tmp, path).map_err(|e| fail("rename the temporary onto", e))?;
        atomic::sync_dir(path).map_err(|e| fail("sync the directory of", e))
    });
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result
}

/// Writes `text` to `path` atomically, or to stdout.
pub fn write_output(path: Option<&std::path::Path>, text: &str) -> Result<(), HarnessError> {
    match path {
        Some(p) => atomic::write_atomically(p, text),
        None => std::io::stdout()
            .write_all(text.as_bytes())
            .map_err(|e| HarnessError::Runtime(format!("cannot write to stdout: {e}"))),
    }
}

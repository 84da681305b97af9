//! Where a command's text goes: a file given by `--out` (atomically, or created and buffered)
//! or stdout.

use crate::error::HarnessError;
use crate::journal;
use std::io::{BufWriter, Write};
use std::path::Path;

/// Runs `write` on the `--out` file `out` (created, buffered), or on stdout when there is none.
pub fn to_out_or_stdout(
    out: Option<&Path>,
    write: impl FnOnce(&mut dyn Write) -> Result<(), HarnessError>,
) -> Result<(), HarnessError> {
    match out {
        Some(path) => {
            let file = std::fs::File::create(path).map_err(|e| {
                HarnessError::Usage(format!("--out {}: cannot create: {e}", path.display()))
            })?;
            write(&mut BufWriter::new(file))
        }
        None => write(&mut BufWriter::new(std::io::stdout().lock())),
    }
}

/// Writes `text` to `path` atomically, or to stdout.
pub fn write_output(path: Option<&std::path::Path>, text: &str) -> Result<(), HarnessError> {
    match path {
        Some(p) => journal::write_atomically(p, text),
        None => std::io::stdout()
            .write_all(text.as_bytes())
            .map_err(|e| HarnessError::Runtime(format!("cannot write to stdout: {e}"))),
    }
}

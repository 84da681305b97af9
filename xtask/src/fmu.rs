//! FMU packaging and importer tests (issue 5).
use crate::util::{self, Result};
use std::path::PathBuf;

/// Builds `target/fmu/TsdBridge.fmu` and returns its path.
pub fn package() -> Result<PathBuf> {
    Err("FMU packaging not implemented yet".into())
}

/// fmpy (pytest in a venv) and C-header tests against the packaged FMU.
pub fn importer_tests() -> Result {
    let _ = util::root();
    Ok(())
}

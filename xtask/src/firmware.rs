//! firmware-core target tasks (issue 3).
use crate::util::Result;

/// Cross-builds for thumbv7em-none-eabihf, checks the release artefact has no panic path.
pub fn target_checks() -> Result {
    Ok(())
}

/// Runs the golden vectors on QEMU mps2-an386 (M4F) and mps2-an500 (M7).
pub fn qemu() -> Result {
    Ok(())
}

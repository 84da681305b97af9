//! The default bridge FMU: where `tsd` looks for `TsdBridge.fmu` when neither `--fmu` nor
//! `--in-process` is given. No path of the build tree is compiled into the binary; the places
//! are found at run time:
//!
//! 1. `$TSD_FMU` ([`ENV_VAR`]) if it is set (then only there: an explicit choice that is
//!    missing is an error, not a reason to take another FMU);
//! 2. `../fmu/TsdBridge.fmu` from the directory of the running executable: for
//!    `target/release/tsd` (or `target/debug/tsd`) that is `target/fmu/TsdBridge.fmu`, where
//!    `cargo xtask fmu` writes it;
//! 3. `TsdBridge.fmu` next to the executable (a `tsd` installed with its FMU).
//!
//! If none exists, [`find_default_fmu`] names every place it looked and how to build the FMU.

use crate::error::HarnessError;
use crate::error::Message;
use crate::user_commands::BUILD_FMUS;
use std::path::{Path, PathBuf};

/// The environment variable naming the default FMU.
pub const ENV_VAR: &str = "TSD_FMU";

/// The FMU's file name.
pub const FILE_NAME: &str = "TsdBridge.fmu";

/// The places [`find_default_fmu`] looks, in order, for the executable `exe` and the value of
/// [`ENV_VAR`] `env`.
///
/// ```
/// use harness_core::default_fmu::search_path;
/// use std::path::{Path, PathBuf};
///
/// let exe = Path::new("/ws/target/release/tsd");
/// assert_eq!(
///     search_path(Some(exe), None),
///     [PathBuf::from("/ws/target/fmu/TsdBridge.fmu"), "/ws/target/release/TsdBridge.fmu".into()]
/// );
/// assert_eq!(search_path(Some(exe), Some("/x/B.fmu".as_ref())), [PathBuf::from("/x/B.fmu")]);
/// ```
pub fn search_path(exe: Option<&Path>, env: Option<&std::ffi::OsStr>) -> Vec<PathBuf> {
    if let Some(path) = env.filter(|p| !p.is_empty()) {
        return vec![PathBuf::from(path)];
    }
    let Some(dir) = exe.and_then(Path::parent) else {
        return Vec::new();
    };
    let mut places = Vec::new();
    if let Some(up) = dir.parent() {
        places.push(up.join("fmu").join(FILE_NAME));
    }
    places.push(dir.join(FILE_NAME));
    places
}

/// The default FMU: the first of [`search_path`] (for this executable and environment) that
/// exists. None does: a usage error naming the places and how to build it.
pub fn find_default_fmu() -> Result<PathBuf, HarnessError> {
    let exe = std::env::current_exe().ok();
    let env = std::env::var_os(ENV_VAR);
    let places = search_path(exe.as_deref(), env.as_deref());
    if let Some(found) = places.iter().find(|p| p.is_file()) {
        return Ok(found.clone());
    }
    let looked: Vec<String> = places.iter().map(|p| p.display().to_string()).collect();
    let how = if env.as_deref().is_some_and(|e| !e.is_empty()) {
        format!("${ENV_VAR} names a file that does not exist")
    } else {
        format!(
            "build it with `{BUILD_FMUS}` (it writes target/fmu/{FILE_NAME} of the \
             workspace), or set ${ENV_VAR}"
        )
    };
    Err(HarnessError::Input(
        Message::text_first(format!(
            "no {FILE_NAME}: looked at {}; {how}, give ",
            looked.join(", ")
        ))
        .then_field("fmu")
        .text(" PATH, or use ")
        .then_field("in_process"),
    ))
}

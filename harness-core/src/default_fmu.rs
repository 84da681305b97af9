//! The default bridge FMU: `target/fmu/TsdBridge.fmu` of the workspace this binary was built
//! from, packaged on first use.

use std::path::{Path, PathBuf};

/// The default FMU: `target/fmu/TsdBridge.fmu` in the workspace this binary was built from
/// (where `cargo xtask fmu` puts it).
pub fn default_fmu_path() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("..")
        .join("target")
        .join("fmu")
        .join("TsdBridge.fmu")
}

/// The default FMU path; if the file is missing but this binary's workspace is still there,
/// packages it first with `cargo xtask fmu` (in its own target directory,
/// `target/tsd-fmu-build`, so it never waits on the lock of a cargo that launched `tsd`).
/// Building the FMU is thus part of the first `tsd simulate` / `tsd paper` of a fresh clone.
pub fn ensure_default_fmu() -> PathBuf {
    let path = default_fmu_path();
    let workspace = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    if path.is_file() || !workspace.join("xtask").join("Cargo.toml").is_file() {
        return path;
    }
    eprintln!(
        "tsd: {} does not exist yet; packaging it with `cargo xtask fmu` (once) …",
        path.display()
    );
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    let status = std::process::Command::new(cargo)
        .current_dir(&workspace)
        .args(["run", "--quiet", "--release", "-p", "xtask", "--", "fmu"])
        .env(
            "CARGO_TARGET_DIR",
            workspace.join("target").join("tsd-fmu-build"),
        )
        .status();
    if !matches!(status, Ok(s) if s.success()) {
        eprintln!("tsd: packaging the FMU failed ({status:?})");
    }
    path
}

//! `cargo xtask msrv` (a step of `cargo xtask test`): the workspace builds with the oldest Rust
//! it declares, `rust-version` in the root `Cargo.toml` (every crate inherits it):
//! `cargo +VERSION check --workspace --all-targets --locked` in `target/msrv`.
use crate::setup::ensure_toolchain;
use crate::util::{self, Result};
use std::process::Command;

/// `rust-version` of `[workspace.package]` in the root `Cargo.toml`, e.g. `"1.93"`.
pub fn rust_version() -> Result<String> {
    let path = util::root().join("Cargo.toml");
    let text = std::fs::read_to_string(&path).map_err(|e| format!("{}: {e}", path.display()))?;
    parse_rust_version(&text).ok_or_else(|| {
        format!(
            "{}: no rust-version = \"X.Y\" in [workspace.package]",
            path.display()
        )
    })
}

fn parse_rust_version(cargo_toml: &str) -> Option<String> {
    let mut in_section = false;
    for line in cargo_toml.lines().map(str::trim) {
        if line.starts_with('[') {
            in_section = line == "[workspace.package]";
        } else if let Some(rest) = line.strip_prefix("rust-version").filter(|_| in_section) {
            let value = rest
                .trim_start()
                .strip_prefix('=')?
                .trim()
                .trim_matches('"');
            return Some(value.to_string()).filter(|v| {
                v.split('.')
                    .all(|p| !p.is_empty() && p.bytes().all(|b| b.is_ascii_digit()))
            });
        }
    }
    None
}

/// Checks every crate and target of the workspace with the `rust-version` toolchain.
pub fn check() -> Result {
    let version = rust_version()?;
    ensure_toolchain(&version, &[])?;
    util::run(
        Command::new("rustup")
            .args([
                "run",
                &version,
                "cargo",
                "check",
                "--workspace",
                "--all-targets",
            ])
            .arg("--locked")
            .env("CARGO_TARGET_DIR", util::root().join("target/msrv")),
    )
    .map_err(|e| format!("the workspace does not build with its rust-version {version}: {e}"))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rust_version_is_read_from_the_workspace_package_only() {
        let toml = "[package]\nrust-version = \"1.10\"\n[workspace.package]\nedition = \
                    \"2021\"\nrust-version = \"1.93\"\n[profile.release]\n";
        assert_eq!(parse_rust_version(toml).as_deref(), Some("1.93"));
        assert_eq!(
            parse_rust_version("[workspace.package]\nedition = \"2021\"\n"),
            None
        );
        assert_eq!(
            parse_rust_version("[workspace.package]\nrust-version = \"1.x\"\n"),
            None
        );
    }
}

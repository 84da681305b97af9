//! FMU packaging (the importer tests are `importers.rs`).
//!
//! `package()` builds the release cdylibs (portable: linked against glibc 2.17 by
//! cargo-zigbuild, see [`build_binaries`]) and zips `target/fmu/TsdBridge.fmu` and
//! `target/fmu/TsdProcessor.fmu` ([`FMUS`]); each modelDescription.xml and
//! documentation/index.html comes from its crate's variable table (`fmu::fmi`,
//! `processor_fmu::fmi`; the committed contracts `modelDescription/modelDescription.xml` and
//! `modelDescription/TsdProcessor.xml` are rewritten when a table changed, and a test fails
//! while they differ).

use crate::importers::venv;
use crate::util::{self, Result};
use fmu::fmi::model_description::{self, MODEL_IDENTIFIER};
use std::fs;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::Command;

/// Where cargo puts build output: `$CARGO_TARGET_DIR` (relative to the workspace root) or
/// `<root>/target`.
pub(crate) fn cargo_target_dir() -> PathBuf {
    match std::env::var_os("CARGO_TARGET_DIR") {
        Some(d) if !d.is_empty() => util::root().join(d),
        _ => util::root().join("target"),
    }
}

/// One FMU of the workspace.
pub(crate) struct Fmu {
    /// `modelIdentifier`: the archive's and the binaries' base name.
    pub(crate) identifier: &'static str,
    /// The cargo package of its cdylib.
    pub(crate) package: &'static str,
    /// The cdylib's file stem (`lib<stem>.so`, `<stem>.dll`).
    pub(crate) lib: &'static str,
    /// The committed contract, relative to the workspace root.
    pub(crate) committed: &'static str,
    pub(crate) xml: fn() -> &'static str,
    pub(crate) guid: fn() -> &'static str,
    pub(crate) index_html: fn() -> String,
    /// The committed FMI 3.0 contract, relative to the workspace root.
    pub(crate) committed_fmi3: &'static str,
    /// The FMI 3.0 modelDescription.xml and instantiation token (same table).
    pub(crate) xml_fmi3: fn() -> &'static str,
    pub(crate) token_fmi3: fn() -> &'static str,
    pub(crate) index_html_fmi3: fn() -> String,
}

/// The FMUs `package()` builds: the bridge model and the firmware processor.
pub(crate) const FMUS: [Fmu; 2] = [
    Fmu {
        identifier: MODEL_IDENTIFIER,
        package: "fmu",
        lib: "fmu",
        committed: "modelDescription/modelDescription.xml",
        xml: model_description::xml,
        guid: model_description::guid,
        index_html: model_description::index_html,
        committed_fmi3: "modelDescription/fmi3/TsdBridge.xml",
        xml_fmi3: || model_description::fmi3_description().xml.as_str(),
        token_fmi3: || {
            model_description::fmi3_description()
                .instantiation_token
                .as_str()
        },
        index_html_fmi3: model_description::fmi3_index_html,
    },
    Fmu {
        identifier: processor_fmu::fmi::MODEL_IDENTIFIER,
        package: "processor-fmu",
        lib: "processor_fmu",
        committed: "modelDescription/TsdProcessor.xml",
        xml: || processor_fmu::fmi::description().xml.as_str(),
        guid: || processor_fmu::fmi::description().guid.as_str(),
        index_html: processor_fmu::fmi::index_html,
        committed_fmi3: "modelDescription/fmi3/TsdProcessor.xml",
        xml_fmi3: || processor_fmu::fmi::fmi3_description().xml.as_str(),
        token_fmi3: || {
            processor_fmu::fmi::fmi3_description()
                .instantiation_token
                .as_str()
        },
        index_html_fmi3: processor_fmu::fmi::fmi3_index_html,
    },
];

/// `<workspace>/target/fmu/<identifier>.fmu`.
fn packaged(identifier: &str) -> PathBuf {
    util::root()
        .join("target")
        .join("fmu")
        .join(format!("{identifier}.fmu"))
}

/// `<workspace>/target/fmu/fmi3/<identifier>.fmu`: the FMI 3.0 FMU of the same binary.
fn packaged_fmi3(identifier: &str) -> PathBuf {
    util::root()
        .join("target")
        .join("fmu")
        .join("fmi3")
        .join(format!("{identifier}.fmu"))
}

/// The packaged FMI 3.0 bridge FMU, `<workspace>/target/fmu/fmi3/TsdBridge.fmu`.
pub fn fmu3_path() -> PathBuf {
    packaged_fmi3(MODEL_IDENTIFIER)
}

/// The packaged FMI 3.0 processor FMU, `<workspace>/target/fmu/fmi3/TsdProcessor.fmu`.
pub fn processor_fmu3_path() -> PathBuf {
    packaged_fmi3(processor_fmu::fmi::MODEL_IDENTIFIER)
}

/// The packaged bridge FMU, always `<workspace>/target/fmu/TsdBridge.fmu`.
pub fn fmu_path() -> PathBuf {
    packaged(MODEL_IDENTIFIER)
}

/// The packaged processor FMU, always `<workspace>/target/fmu/TsdProcessor.fmu`.
pub fn processor_fmu_path() -> PathBuf {
    packaged(processor_fmu::fmi::MODEL_IDENTIFIER)
}

/// Builds `target/fmu/TsdBridge.fmu` and `target/fmu/TsdProcessor.fmu`, the SSP of both, their
/// FMI 3.0 FMUs `target/fmu/fmi3/TsdBridge.fmu` and `target/fmu/fmi3/TsdProcessor.fmu` (the
/// same binaries, which export both ABIs) and `target/fmu/indicator_placement.json`
/// (`crate::placement`); returns the bridge's path ([`processor_fmu_path`] is the other).
pub fn package() -> Result<PathBuf> {
    let linux = build_binaries()?;
    let windows = windows_binaries()?;
    for (k, fmu) in FMUS.iter().enumerate() {
        let dll = windows.as_ref().map(|w| w[k].as_slice());
        package_one(fmu, &linux[k], dll, true)?;
        package_one_fmi3(fmu, &linux[k], dll)?;
    }
    crate::ssp::package(&fmu_path(), &processor_fmu_path())?;
    crate::placement::write()?;
    Ok(fmu_path())
}

/// The main job's bridge FMU: `target/fmu/TsdBridge.fmu` with only a linux64 binary for this
/// machine's glibc, built by the same cargo run as `tsd` (`cargo build --release -p fmu --lib
/// -p host-harness --bin tsd -p xtask`), so the model and its dependencies compile once. Same
/// code and bits as [`package`]'s portable binary; no processor FMU, no SSP, no win64 DLL (the
/// main job loads none of them).
///
/// `-p xtask` builds nothing of xtask (no target of it is selected) but resolves features as
/// the release xtask build that runs this did (firmware-core with `host`, fmu with `export`), so
/// host-harness and firmware-core are reused from that build instead of compiled a second time.
pub fn package_bridge_for_this_machine() -> Result<PathBuf> {
    util::cargo(&[
        "build",
        "--release",
        "--quiet",
        "-p",
        "fmu",
        "--lib",
        "-p",
        "host-harness",
        "--bin",
        "tsd",
        "-p",
        "xtask",
    ])?;
    let so = cargo_target_dir().join("release").join("libfmu.so");
    package_one(&FMUS[0], &so, None, false)?;
    Ok(fmu_path())
}

/// The `tsd` binary [`package_bridge_for_this_machine`] builds.
pub fn tsd_binary() -> PathBuf {
    cargo_target_dir()
        .join("release")
        .join(format!("tsd{}", std::env::consts::EXE_SUFFIX))
}

/// Zips one FMU from its linux64 library `so` and win64 DLL bytes. A `portable` build must
/// need at most glibc 2.17 in CI.
fn package_one(fmu: &Fmu, so: &Path, windows: Option<&[u8]>, portable: bool) -> Result {
    let id = fmu.identifier;
    let binary = fs::read(so).map_err(|e| format!("cannot read {}: {e}", so.display()))?;
    let glibc = glibc_floor(so)?;
    if portable && std::env::var_os("CI").is_some() && glibc > PORTABLE_GLIBC {
        return Err(format!(
            "{} needs glibc {}.{}: the CI build must be portable (glibc <= {}.{})",
            so.display(),
            glibc.0,
            glibc.1,
            PORTABLE_GLIBC.0,
            PORTABLE_GLIBC.1
        ));
    }

    let xml = (fmu.xml)();
    keep_committed(fmu.committed, xml)?;
    let out = packaged(id);
    let html = (fmu.index_html)();
    let mut entries: Vec<(String, &[u8], u32)> = vec![
        ("modelDescription.xml".into(), xml.as_bytes(), 0o644),
        (format!("binaries/linux64/{id}.so"), &binary, 0o755),
        ("documentation/index.html".into(), html.as_bytes(), 0o644),
    ];
    if let Some(dll) = windows {
        entries.push((format!("binaries/win64/{id}.dll"), dll, 0o755));
    }
    write_zip(&out, entries)?;
    eprintln!(
        "xtask fmu: {} ({} kB, GUID {}; linux64 needs glibc >= {}.{}{})",
        out.display(),
        fs::metadata(&out).map(|m| m.len() / 1024).unwrap_or(0),
        (fmu.guid)(),
        glibc.0,
        glibc.1,
        if windows.is_some() { ", win64" } else { "" }
    );
    Ok(())
}

/// Keeps the committed contract `committed` equal to `xml`: rewritten when it differs (an
/// error in CI, where it must have been committed).
fn keep_committed(committed: &str, xml: &str) -> Result {
    let committed = util::root().join(committed);
    if fs::read_to_string(&committed).ok().as_deref() != Some(xml) {
        if std::env::var_os("CI").is_some() {
            return Err(format!(
                "{} is stale (differs from the variable table): run `cargo xtask fmu` and commit it",
                committed.display()
            ));
        }
        if let Some(dir) = committed.parent() {
            fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
        }
        fs::write(&committed, xml).map_err(|e| format!("{}: {e}", committed.display()))?;
        eprintln!(
            "xtask fmu: {} regenerated from the variable table: commit it",
            committed.display()
        );
    }
    Ok(())
}

/// Writes the FMU archive `out` of `entries` (name, bytes, Unix mode); reproducible (fixed
/// timestamps).
fn write_zip(out: &Path, entries: Vec<(String, &[u8], u32)>) -> Result {
    fs::create_dir_all(out.parent().expect("has a parent")).map_err(|e| e.to_string())?;
    let file = fs::File::create(out).map_err(|e| format!("{}: {e}", out.display()))?;
    let mut zip = zip::ZipWriter::new(file);
    let options = zip::write::SimpleFileOptions::default()
        .compression_method(zip::CompressionMethod::Deflated)
        .last_modified_time(zip::DateTime::default());
    for (name, bytes, mode) in entries {
        zip.start_file(name.as_str(), options.unix_permissions(mode))
            .map_err(|e| format!("{}: {name}: {e}", out.display()))?;
        zip.write_all(bytes)
            .map_err(|e| format!("{}: {name}: {e}", out.display()))?;
    }
    zip.finish()
        .map_err(|e| format!("{}: {e}", out.display()))?;
    Ok(())
}

/// Zips the FMI 3.0 FMU of `fmu`: the same linux and Windows binaries under FMI 3.0's platform
/// tuples (`binaries/x86_64-linux`, `binaries/x86_64-windows`), its FMI 3.0
/// modelDescription.xml and documentation.
fn package_one_fmi3(fmu: &Fmu, so: &Path, windows: Option<&[u8]>) -> Result {
    let id = fmu.identifier;
    let binary = fs::read(so).map_err(|e| format!("cannot read {}: {e}", so.display()))?;
    let xml = (fmu.xml_fmi3)();
    keep_committed(fmu.committed_fmi3, xml)?;
    let out = packaged_fmi3(id);
    let html = (fmu.index_html_fmi3)();
    let mut entries: Vec<(String, &[u8], u32)> = vec![
        ("modelDescription.xml".into(), xml.as_bytes(), 0o644),
        (format!("binaries/x86_64-linux/{id}.so"), &binary, 0o755),
        ("documentation/index.html".into(), html.as_bytes(), 0o644),
    ];
    if let Some(dll) = windows {
        entries.push((format!("binaries/x86_64-windows/{id}.dll"), dll, 0o755));
    }
    write_zip(&out, entries)?;
    eprintln!(
        "xtask fmu: {} (FMI 3.0, {} kB, instantiation token {}{})",
        out.display(),
        fs::metadata(&out).map(|m| m.len() / 1024).unwrap_or(0),
        (fmu.token_fmi3)(),
        if windows.is_some() {
            ", x86_64-windows"
        } else {
            ""
        }
    );
    Ok(())
}

/// The glibc the portable binary is linked against (`cargo zigbuild --target
/// x86_64-unknown-linux-gnu.2.17`): RHEL/CentOS 7, Ubuntu 14.04 and every later distro.
const PORTABLE_GLIBC: (u32, u32) = (2, 17);

/// `-p PACKAGE` for every FMU's package, and the features that compile their C exports (off
/// by default in both crates, see their Cargo.toml).
fn package_args() -> Vec<&'static str> {
    let mut args: Vec<&str> = FMUS.iter().flat_map(|f| ["-p", f.package]).collect();
    args.extend(["--features", "fmu/export,processor-fmu/export"]);
    args
}

/// Builds every FMU's shared library (one cargo run) and returns their paths, in [`FMUS`]
/// order. Portable by default: linked by zig (cargo-zigbuild and ziglang from PyPI, pinned in
/// `xtask/zig-requirements.txt`, installed in `target/zig-venv`) against glibc 2.17, so
/// importers on older distros can load them; the code is the same rustc output as a native
/// build. If the tools cannot be installed (no python3-venv, no PyPI) it falls back to a
/// native build with a warning — except in CI.
fn build_binaries() -> Result<Vec<PathBuf>> {
    let libs = |dir: PathBuf| -> Vec<PathBuf> {
        FMUS.iter()
            .map(|f| dir.join(format!("lib{}.so", f.lib)))
            .collect()
    };
    let portable = venv(
        "zig-venv",
        &util::root().join("xtask").join("zig-requirements.txt"),
    )
    .and_then(|venv| {
        let bin = venv.join("bin");
        // cargo finds `cargo-zigbuild` on PATH, and cargo-zigbuild runs zig as
        // `python3 -m ziglang` with the venv's python3.
        let path = std::env::join_paths(
            std::iter::once(bin.clone()).chain(
                std::env::var_os("PATH")
                    .iter()
                    .flat_map(std::env::split_paths),
            ),
        )
        .map_err(|e| e.to_string())?;
        let target = format!(
            "x86_64-unknown-linux-gnu.{}.{}",
            PORTABLE_GLIBC.0, PORTABLE_GLIBC.1
        );
        let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
        util::run(
            Command::new(cargo)
                .args(["zigbuild", "--release", "--quiet", "--lib"])
                .args(package_args())
                .args(["--target", &target])
                .env("PATH", path),
        )?;
        Ok(libs(
            cargo_target_dir()
                .join("x86_64-unknown-linux-gnu")
                .join("release"),
        ))
    });
    match portable {
        Ok(so) => Ok(so),
        Err(e) if std::env::var_os("CI").is_some() => Err(e),
        Err(e) => {
            eprintln!(
                "xtask fmu: portable build unavailable ({e}); building against this machine's glibc"
            );
            let mut args = vec!["build", "--release", "--quiet", "--lib"];
            args.extend(package_args());
            util::cargo(&args)?;
            Ok(libs(cargo_target_dir().join("release")))
        }
    }
}

/// The Rust target of the `binaries/win64` DLL (MinGW-w64; Windows 10 or later, as Rust's std
/// requires).
pub(crate) const WINDOWS_TARGET: &str = "x86_64-pc-windows-gnu";
/// The MinGW-w64 C compiler: the DLL's linker and the Windows C importer test's compiler.
pub const MINGW_GCC: &str = "x86_64-w64-mingw32-gcc";

/// Builds every FMU's `binaries/win64` DLL (in [`FMUS`] order) if the Windows target
/// (`rustup target add x86_64-pc-windows-gnu`) and MinGW-w64 (Debian:
/// gcc-mingw-w64-x86-64-posix) are installed; `None` with a note otherwise — in CI their
/// absence is an error.
fn windows_binaries() -> Result<Option<Vec<Vec<u8>>>> {
    let std_installed = util::output(Command::new("rustc").args([
        "--print",
        "target-libdir",
        "--target",
        WINDOWS_TARGET,
    ]))
    .map(|dir| {
        fs::read_dir(dir.trim())
            .map(|entries| {
                entries
                    .flatten()
                    .any(|e| e.file_name().to_string_lossy().starts_with("libstd-"))
            })
            .unwrap_or(false)
    })
    .unwrap_or(false);
    let mingw = util::installed(MINGW_GCC);
    if !(std_installed && mingw) {
        let missing = format!(
            "no win64 binary: needs `rustup target add {WINDOWS_TARGET}`{} and {MINGW_GCC}{}",
            if std_installed { " (present)" } else { "" },
            if mingw { " (present)" } else { "" }
        );
        if std::env::var_os("CI").is_some() {
            return Err(missing);
        }
        eprintln!("xtask fmu: {missing}");
        return Ok(None);
    }
    let mut args = vec!["build", "--release", "--quiet", "--lib"];
    args.extend(package_args());
    args.extend(["--target", WINDOWS_TARGET]);
    util::cargo(&args)?;
    FMUS.iter()
        .map(|f| {
            let dll = cargo_target_dir()
                .join(WINDOWS_TARGET)
                .join("release")
                .join(format!("{}.dll", f.lib));
            fs::read(&dll).map_err(|e| format!("cannot read {}: {e}", dll.display()))
        })
        .collect::<Result<Vec<_>>>()
        .map(Some)
}

/// The newest `GLIBC_x.y` symbol version `so` requires (from `objdump -T`).
fn glibc_floor(so: &Path) -> Result<(u32, u32)> {
    let table = util::output(Command::new("objdump").arg("-T").arg(so))?;
    Ok(table
        .split("GLIBC_")
        .skip(1)
        .filter_map(|rest| {
            let version: String = rest
                .chars()
                .take_while(|c| c.is_ascii_digit() || *c == '.')
                .collect();
            let mut parts = version.split('.').map(|p| p.parse::<u32>().ok());
            Some((parts.next()??, parts.next().flatten().unwrap_or(0)))
        })
        .max()
        .unwrap_or((0, 0)))
}

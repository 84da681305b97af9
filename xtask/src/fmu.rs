//! FMU packaging and importer tests.
//!
//! `package()` builds the release cdylib (portable: linked against glibc 2.17 by cargo-zigbuild,
//! see [`build_binary`]) and zips `target/fmu/TsdBridge.fmu`; the
//! modelDescription.xml and documentation/index.html come from the variable table in
//! `fmu::fmi` (the committed `modelDescription/modelDescription.xml` is rewritten when the table
//! changed, and a test fails while they differ).
//!
//! `importer_tests()` runs the fmpy tests (pytest in `target/venv`, versions pinned in
//! `tests/python/requirements.txt`) and the C test (`tests/c/fmi/crossing.c` built against
//! fmpy's copy of the standard `fmi2Functions.h` and linked with the packaged binary).
use crate::util::{self, Result};
use fmu::fmi::model_description::{self, MODEL_IDENTIFIER};
use fmu::fmi::variables::{Causality, VarType, VARIABLES};
use std::fs;
use std::io::{Read, Write};
use std::path::{Path, PathBuf};
use std::process::Command;

/// Where cargo puts build output: `$CARGO_TARGET_DIR` (relative to the workspace root) or
/// `<root>/target`.
fn cargo_target_dir() -> PathBuf {
    match std::env::var_os("CARGO_TARGET_DIR") {
        Some(d) if !d.is_empty() => util::root().join(d),
        _ => util::root().join("target"),
    }
}

/// The packaged FMU, always `<workspace>/target/fmu/TsdBridge.fmu`.
pub fn fmu_path() -> PathBuf {
    util::root()
        .join("target")
        .join("fmu")
        .join(format!("{MODEL_IDENTIFIER}.fmu"))
}

/// Builds `target/fmu/TsdBridge.fmu` and returns its path.
pub fn package() -> Result<PathBuf> {
    let so = build_binary()?;
    let binary = fs::read(&so).map_err(|e| format!("cannot read {}: {e}", so.display()))?;
    let glibc = glibc_floor(&so)?;
    if std::env::var_os("CI").is_some() && glibc > PORTABLE_GLIBC {
        return Err(format!(
            "{} needs glibc {}.{}: the CI build must be portable (glibc <= {}.{})",
            so.display(),
            glibc.0,
            glibc.1,
            PORTABLE_GLIBC.0,
            PORTABLE_GLIBC.1
        ));
    }

    let xml = model_description::xml();
    let committed = util::root()
        .join("modelDescription")
        .join("modelDescription.xml");
    if fs::read_to_string(&committed).ok().as_deref() != Some(xml) {
        if std::env::var_os("CI").is_some() {
            return Err(format!(
                "{} is stale (differs from the variable table): run `cargo xtask fmu` and commit it",
                committed.display()
            ));
        }
        fs::write(&committed, xml).map_err(|e| format!("{}: {e}", committed.display()))?;
        eprintln!(
            "xtask fmu: {} regenerated from the variable table: commit it",
            committed.display()
        );
    }

    let out = fmu_path();
    fs::create_dir_all(out.parent().expect("has a parent")).map_err(|e| e.to_string())?;
    let file = fs::File::create(&out).map_err(|e| format!("{}: {e}", out.display()))?;
    let mut zip = zip::ZipWriter::new(file);
    let options = zip::write::SimpleFileOptions::default()
        .compression_method(zip::CompressionMethod::Deflated)
        .last_modified_time(zip::DateTime::default());
    let html = model_description::index_html();
    let windows = windows_binary()?;
    let mut entries: Vec<(String, &[u8], u32)> = vec![
        ("modelDescription.xml".into(), xml.as_bytes(), 0o644),
        (
            format!("binaries/linux64/{MODEL_IDENTIFIER}.so"),
            &binary,
            0o755,
        ),
        ("documentation/index.html".into(), html.as_bytes(), 0o644),
    ];
    if let Some(dll) = &windows {
        entries.push((format!("binaries/win64/{MODEL_IDENTIFIER}.dll"), dll, 0o755));
    }
    for (name, bytes, mode) in entries {
        zip.start_file(name.as_str(), options.unix_permissions(mode))
            .map_err(|e| format!("{}: {name}: {e}", out.display()))?;
        zip.write_all(bytes)
            .map_err(|e| format!("{}: {name}: {e}", out.display()))?;
    }
    zip.finish()
        .map_err(|e| format!("{}: {e}", out.display()))?;
    eprintln!(
        "xtask fmu: {} ({} kB, GUID {}; linux64 needs glibc >= {}.{}{})",
        out.display(),
        fs::metadata(&out).map(|m| m.len() / 1024).unwrap_or(0),
        model_description::guid(),
        glibc.0,
        glibc.1,
        if windows.is_some() { ", win64" } else { "" }
    );
    Ok(out)
}

/// The glibc the portable binary is linked against (`cargo zigbuild --target
/// x86_64-unknown-linux-gnu.2.17`): RHEL/CentOS 7, Ubuntu 14.04 and every later distro.
const PORTABLE_GLIBC: (u32, u32) = (2, 17);

/// Builds the FMU's shared library and returns its path. Portable by default: linked by zig
/// (cargo-zigbuild and ziglang from PyPI, pinned in `xtask/zig-requirements.txt`, installed
/// in `target/zig-venv`) against glibc 2.17, so importers on older distros can load it; the
/// code is the same rustc output as a native build. If the tools cannot be installed (no
/// python3-venv, no PyPI) it falls back to a native build with a warning — except in CI.
fn build_binary() -> Result<PathBuf> {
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
                .args(["zigbuild", "--release", "--quiet", "-p", "fmu", "--lib"])
                .args(["--target", &target])
                .env("PATH", path),
        )?;
        Ok(cargo_target_dir()
            .join("x86_64-unknown-linux-gnu")
            .join("release")
            .join("libfmu.so"))
    });
    match portable {
        Ok(so) => Ok(so),
        Err(e) if std::env::var_os("CI").is_some() => Err(e),
        Err(e) => {
            eprintln!(
                "xtask fmu: portable build unavailable ({e}); building against this machine's glibc"
            );
            util::cargo(&["build", "--release", "--quiet", "-p", "fmu", "--lib"])?;
            Ok(cargo_target_dir().join("release").join("libfmu.so"))
        }
    }
}

/// The Rust target of the `binaries/win64` DLL (MinGW-w64; Windows 10 or later, as Rust's std
/// requires).
pub(crate) const WINDOWS_TARGET: &str = "x86_64-pc-windows-gnu";
/// The MinGW-w64 C compiler: the DLL's linker and the Windows C importer test's compiler.
pub const MINGW_GCC: &str = "x86_64-w64-mingw32-gcc";

/// Builds the `binaries/win64` DLL if the Windows target (`rustup target add
/// x86_64-pc-windows-gnu`) and MinGW-w64 (Debian: gcc-mingw-w64-x86-64-posix) are installed;
/// `None` with a note otherwise — in CI their absence is an error.
fn windows_binary() -> Result<Option<Vec<u8>>> {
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
    util::cargo(&[
        "build",
        "--release",
        "--quiet",
        "-p",
        "fmu",
        "--lib",
        "--target",
        WINDOWS_TARGET,
    ])?;
    let dll = cargo_target_dir()
        .join(WINDOWS_TARGET)
        .join("release")
        .join("fmu.dll");
    fs::read(&dll)
        .map(Some)
        .map_err(|e| format!("cannot read {}: {e}", dll.display()))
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

/// `target/<name>`: a Python venv with the pinned `requirements`, reinstalled only when they
/// change; returns its directory.
pub(crate) fn venv(name: &str, requirements: &Path) -> Result<PathBuf> {
    let venv = util::root().join("target").join(name);
    let python = venv.join("bin").join("python");
    let wanted =
        fs::read_to_string(requirements).map_err(|e| format!("{}: {e}", requirements.display()))?;
    let stamp = venv.join("tsd-requirements.txt");
    if !python.exists() {
        util::run(Command::new("python3").args(["-m", "venv"]).arg(&venv))?;
    }
    if fs::read_to_string(&stamp).ok().as_deref() != Some(wanted.as_str()) {
        util::run(
            Command::new(&python)
                .args([
                    "-m",
                    "pip",
                    "install",
                    "--quiet",
                    "--disable-pip-version-check",
                    "-r",
                ])
                .arg(requirements),
        )?;
        fs::write(&stamp, &wanted).map_err(|e| e.to_string())?;
    }
    Ok(venv)
}

/// Extracts one member of the FMU (a zip) to `dest`.
fn extract(fmu: &Path, member: &str, dest: &Path) -> Result {
    let file = fs::File::open(fmu).map_err(|e| format!("{}: {e}", fmu.display()))?;
    let mut zip = zip::ZipArchive::new(file).map_err(|e| format!("{}: {e}", fmu.display()))?;
    let mut entry = zip
        .by_name(member)
        .map_err(|e| format!("{}: {member}: {e}", fmu.display()))?;
    let mut bytes = Vec::new();
    entry.read_to_end(&mut bytes).map_err(|e| e.to_string())?;
    fs::write(dest, bytes).map_err(|e| format!("{}: {e}", dest.display()))
}

/// The directory of the standard FMI headers fmpy ships (`fmpy/c-code`).
pub(crate) fn fmpy_headers(python: &Path) -> Result<String> {
    util::output(Command::new(python).args([
        "-c",
        "import fmpy, os; print(os.path.join(os.path.dirname(fmpy.__file__), 'c-code'))",
    ]))
    .map(|dir| dir.trim().to_string())
}

/// The C importer test: compile `tests/c/fmi/crossing.c` against fmpy's standard headers, link
/// the packaged binary; returns the executable.
pub(crate) fn build_c_test(python: &Path, fmu: &Path) -> Result<PathBuf> {
    let headers = fmpy_headers(python)?;
    let dir = util::root().join("target").join("fmu").join("c-test");
    fs::create_dir_all(&dir).map_err(|e| e.to_string())?;
    let so_name = format!("{MODEL_IDENTIFIER}.so");
    extract(
        fmu,
        &format!("binaries/linux64/{so_name}"),
        &dir.join(&so_name),
    )?;
    // Value references for the C program, from the variable table (vr = index).
    let names: String = VARIABLES
        .iter()
        .map(|v| format!("\"{}\",\n", v.name))
        .collect();
    fs::write(dir.join("variable_names.h"), names).map_err(|e| e.to_string())?;
    let refs = |ty: VarType| -> String {
        VARIABLES
            .iter()
            .enumerate()
            .filter(|(_, v)| v.causality() == Causality::Output && v.var_type() == ty)
            .map(|(i, _)| i.to_string())
            .collect::<Vec<_>>()
            .join(", ")
    };
    let output_refs = format!(
        "static const fmi2ValueReference real_outputs[] = {{{}}};\n\
         static const fmi2ValueReference int_outputs[] = {{{}}};\n",
        refs(VarType::Real),
        refs(VarType::Integer)
    );
    fs::write(dir.join("output_refs.h"), output_refs).map_err(|e| e.to_string())?;
    let exe = dir.join("crossing");
    util::run(
        Command::new("gcc")
            .args(["-std=c99", "-O1", "-Wall", "-Wextra", "-Werror", "-I"])
            .arg(&headers)
            .arg("-I")
            .arg(&dir)
            .arg(util::root().join("tests/c/fmi/crossing.c"))
            .arg("-o")
            .arg(&exe)
            .arg("-L")
            .arg(&dir)
            .arg(format!("-l:{so_name}"))
            .arg("-Wl,-rpath,$ORIGIN")
            .arg("-lm"),
    )?;
    Ok(exe)
}

/// The C importer test against the FMU's `binaries/win64` DLL, compiled with MinGW-w64 and run
/// under Wine (Debian's wine64). Skipped with a note if the FMU has no win64 binary or there is
/// no Wine — in CI both are required. `python` has fmpy (its headers); `linux_test` is the Linux test's executable (its
/// directory holds the generated headers).
fn windows_c_test(python: &Path, fmu: &Path, linux_test: &Path) -> Result {
    let ci = std::env::var_os("CI").is_some();
    let skip = |why: String| {
        if ci {
            Err(why)
        } else {
            eprintln!("xtask: Windows C test skipped: {why}");
            Ok(())
        }
    };
    let member = format!("binaries/win64/{MODEL_IDENTIFIER}.dll");
    let has_dll = fs::File::open(fmu)
        .ok()
        .and_then(|f| zip::ZipArchive::new(f).ok())
        .is_some_and(|mut z| z.by_name(&member).is_ok());
    if !has_dll {
        return skip(format!("{} has no {member}", fmu.display()));
    }
    let Some(wine) = ["/usr/lib/wine/wine64", "wine64", "wine"]
        .into_iter()
        .find(|w| {
            Command::new(w)
                .arg("--version")
                .output()
                .is_ok_and(|o| o.status.success())
        })
    else {
        return skip("no Wine (Debian: apt-get install wine64)".into());
    };
    let headers_dir = linux_test.parent().unwrap_or(Path::new("."));
    let dir = headers_dir.join("win64");
    fs::create_dir_all(&dir).map_err(|e| e.to_string())?;
    // The import is recorded under the name the DLL was linked as (fmu.dll); importers load
    // TsdBridge.dll by path, this test links it directly.
    extract(fmu, &member, &dir.join("fmu.dll"))?;
    let headers = fmpy_headers(python)?;
    let gcc = format!("{MINGW_GCC}-posix");
    util::run(
        Command::new(&gcc)
            .args(["-shared", "-O1", "-o"])
            .arg(dir.join("bcryptprimitives.dll"))
            .arg(util::root().join("tests/c/fmi/wine_process_prng.c"))
            .arg("-ladvapi32"),
    )?;
    let exe = dir.join("crossing.exe");
    util::run(
        Command::new(&gcc)
            .args([
                "-std=c99", "-O1", "-Wall", "-Wextra", "-Werror", "-static", "-I",
            ])
            .arg(&headers)
            .arg("-I")
            .arg(headers_dir)
            .arg(util::root().join("tests/c/fmi/crossing.c"))
            .arg("-o")
            .arg(&exe)
            .arg("-L")
            .arg(&dir)
            .arg("-l:fmu.dll"),
    )?;
    eprintln!("xtask: Windows C importer test under {wine}");
    util::run_in(
        &dir,
        Command::new(wine)
            .arg(&exe)
            .arg(model_description::guid())
            .env("WINEPREFIX", util::root().join("target").join("wine"))
            .env("WINEDEBUG", "-all")
            // No Mono / Gecko installer dialogs when the prefix is created.
            .env("WINEDLLOVERRIDES", "mscoree,mshtml="),
    )
}

/// fmpy (pytest in a venv) and C-header tests against the packaged FMU.
pub fn importer_tests() -> Result {
    let fmu = fmu_path();
    if !fmu.exists() {
        return Err(format!(
            "{} missing: run `cargo xtask fmu` first",
            fmu.display()
        ));
    }
    let python = venv(
        "venv",
        &util::root()
            .join("tests")
            .join("python")
            .join("requirements.txt"),
    )?
    .join("bin")
    .join("python");
    let crossing = build_c_test(&python, &fmu)?;
    util::run(Command::new(&crossing).arg(model_description::guid()))?;
    windows_c_test(&python, &fmu, &crossing)?;
    // `tsd simulate` is the reference the fmpy results must match bit for bit.
    util::cargo(&[
        "build",
        "--release",
        "--quiet",
        "-p",
        "host-harness",
        "--bin",
        "tsd",
    ])?;
    let tsd = cargo_target_dir().join("release").join("tsd");
    util::run(
        Command::new(&python)
            .args([
                "-m",
                "pytest",
                "-q",
                "-p",
                "no:cacheprovider",
                "tests/python",
            ])
            .env("TSD_FMU", &fmu)
            .env("TSD_BIN", &tsd)
            .env("TSD_C_CROSSING", &crossing),
    )?;
    let timing = util::root().join("target/fmu/fmpy-timing.txt");
    if let Ok(t) = fs::read_to_string(&timing) {
        eprint!("{t}");
    }
    Ok(())
}

//! FMU packaging and importer tests.
//!
//! `package()` builds the release cdylibs (portable: linked against glibc 2.17 by
//! cargo-zigbuild, see [`build_binaries`]) and zips `target/fmu/TsdBridge.fmu` and
//! `target/fmu/TsdProcessor.fmu` ([`FMUS`]); each modelDescription.xml and
//! documentation/index.html comes from its crate's variable table (`fmu::fmi`,
//! `processor_fmu::fmi`; the committed contracts `modelDescription/modelDescription.xml` and
//! `modelDescription/TsdProcessor.xml` are rewritten when a table changed, and a test fails
//! while they differ).
//!
//! `importer_tests()` runs the fmpy tests (pytest in `target/venv`, versions pinned in
//! `tests/python/requirements.txt`) and the C tests (`tests/c/fmi/crossing.c` and
//! `tests/c/fmi/processor.c` built against fmpy's copy of the standard `fmi2Functions.h`, each
//! linked with its packaged binary).
use crate::util::{self, Result};
use fmu::fmi::model_description::{self, MODEL_IDENTIFIER};
use fmu::fmi::variables::{BaseType, Causality, VARIABLES};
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

/// One FMU of the workspace.
struct Fmu {
    /// `modelIdentifier`: the archive's and the binaries' base name.
    identifier: &'static str,
    /// The cargo package of its cdylib.
    package: &'static str,
    /// The cdylib's file stem (`lib<stem>.so`, `<stem>.dll`).
    lib: &'static str,
    /// The committed contract, relative to the workspace root.
    committed: &'static str,
    xml: fn() -> &'static str,
    guid: fn() -> &'static str,
    index_html: fn() -> String,
    /// The committed FMI 3.0 contract, relative to the workspace root.
    committed_fmi3: &'static str,
    /// The FMI 3.0 modelDescription.xml and instantiation token (same table).
    xml_fmi3: fn() -> &'static str,
    token_fmi3: fn() -> &'static str,
    index_html_fmi3: fn() -> String,
}

/// The FMUs `package()` builds: the bridge model and the firmware processor.
const FMUS: [Fmu; 2] = [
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

/// A C importer test of one packaged FMU: `tests/c/fmi/<program>.c`, its directory
/// `target/fmu/<dir>/` holding the FMU's linux64 library and the headers generated from the
/// variable table.
pub(crate) struct CTest {
    pub dir: PathBuf,
    pub program: &'static str,
    so_name: String,
    headers: String,
}

impl CTest {
    /// Prepares `dir`: extracts `binaries/linux64/<identifier>.so` from `fmu` and writes
    /// `variable_names.h`, one `"name",` line per variable in value-reference order (vr =
    /// index), which `tests/c/fmi/fmi_test.h` looks names up in.
    fn prepare<'a>(
        python: &Path,
        fmu: &Path,
        identifier: &str,
        dir: &str,
        program: &'static str,
        names: impl Iterator<Item = &'a str>,
    ) -> Result<CTest> {
        CTest::prepare_from(python, fmu, "linux64", identifier, dir, program, names)
    }

    /// [`CTest::prepare`] with the library from `binaries/<platform>/` (FMI 3.0:
    /// `x86_64-linux`).
    fn prepare_from<'a>(
        python: &Path,
        fmu: &Path,
        platform: &str,
        identifier: &str,
        dir: &str,
        program: &'static str,
        names: impl Iterator<Item = &'a str>,
    ) -> Result<CTest> {
        let headers = fmpy_headers(python)?;
        let dir = util::root().join("target").join("fmu").join(dir);
        fs::create_dir_all(&dir).map_err(|e| e.to_string())?;
        let so_name = format!("{identifier}.so");
        extract(
            fmu,
            &format!("binaries/{platform}/{so_name}"),
            &dir.join(&so_name),
        )?;
        let names: String = names.map(|n| format!("\"{n}\",\n")).collect();
        fs::write(dir.join("variable_names.h"), names).map_err(|e| e.to_string())?;
        Ok(CTest {
            dir,
            program,
            so_name,
            headers,
        })
    }

    /// Compiles the program with gcc (C99, warnings are errors, `extra` flags such as
    /// sanitizers) into `dir/<exe_name>`, linked with the FMU's library; returns the path.
    pub(crate) fn compile(&self, exe_name: &str, extra: &[&str]) -> Result<PathBuf> {
        let exe = self.dir.join(exe_name);
        util::run(
            Command::new("gcc")
                .args(["-std=c99", "-O1", "-Wall", "-Wextra", "-Werror"])
                .args(extra)
                .arg("-I")
                .arg(&self.headers)
                .arg("-I")
                .arg(&self.dir)
                .arg(
                    util::root()
                        .join("tests/c/fmi")
                        .join(format!("{}.c", self.program)),
                )
                .arg("-o")
                .arg(&exe)
                .arg("-L")
                .arg(&self.dir)
                .arg(format!("-l:{}", self.so_name))
                .arg("-Wl,-rpath,$ORIGIN")
                .arg("-lm"),
        )?;
        Ok(exe)
    }
}

/// The bridge's C importer test (`tests/c/fmi/crossing.c`), with `output_refs.h` (the
/// value references of its Real and Integer outputs) besides the names.
pub(crate) fn bridge_c_test(python: &Path, fmu: &Path) -> Result<CTest> {
    let test = CTest::prepare(
        python,
        fmu,
        MODEL_IDENTIFIER,
        "c-test",
        "crossing",
        VARIABLES.iter().map(|v| v.name),
    )?;
    let refs = |ty: BaseType| -> String {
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
        refs(BaseType::Real),
        refs(BaseType::Integer)
    );
    fs::write(test.dir.join("output_refs.h"), output_refs).map_err(|e| e.to_string())?;
    Ok(test)
}

/// The FMI 3.0 bridge's C importer test (`tests/c/fmi/fmi3_crossing.c`, through the standard
/// `fmi3Functions.h`), with `output_refs.h` (the value references of its Float64 outputs).
pub(crate) fn bridge_fmi3_c_test(python: &Path, fmu3: &Path) -> Result<CTest> {
    let test = CTest::prepare_from(
        python,
        fmu3,
        "x86_64-linux",
        MODEL_IDENTIFIER,
        "c-test-fmi3",
        "fmi3_crossing",
        VARIABLES.iter().map(|v| v.name),
    )?;
    let reals: Vec<String> = VARIABLES
        .iter()
        .enumerate()
        .filter(|(_, v)| v.causality() == Causality::Output && v.var_type() == BaseType::Real)
        .map(|(i, _)| i.to_string())
        .collect();
    let output_refs = format!(
        "static const fmi3ValueReference real_outputs[] = {{{}}};\n",
        reals.join(", ")
    );
    fs::write(test.dir.join("output_refs.h"), output_refs).map_err(|e| e.to_string())?;
    Ok(test)
}

/// The processor's C importer test (`tests/c/fmi/processor.c`).
pub(crate) fn processor_c_test(python: &Path, fmu: &Path) -> Result<CTest> {
    CTest::prepare(
        python,
        fmu,
        processor_fmu::fmi::MODEL_IDENTIFIER,
        "c-test-processor",
        "processor",
        processor_fmu::variables::variables().iter().map(|v| v.name),
    )
}

/// The C importer test against the FMU's `binaries/win64` DLL, compiled with MinGW-w64 and run
/// under Wine (Debian's wine64). Skipped with a note if the FMU has no win64 binary or there is
/// no Wine — in CI both are required. `python` has fmpy (its headers); `linux_test` is the Linux
/// test's executable (its directory holds the generated headers; the program is
/// `tests/c/fmi/<its name>.c`); `fmu_spec` says which FMU it drives.
fn windows_c_test(python: &Path, fmu: &Path, linux_test: &Path, fmu_spec: &Fmu) -> Result {
    let program = linux_test
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let dll_name = format!("{}.dll", fmu_spec.lib);
    let ci = std::env::var_os("CI").is_some();
    let skip = |why: String| {
        if ci {
            Err(why)
        } else {
            eprintln!("xtask: Windows C test skipped: {why}");
            Ok(())
        }
    };
    let member = format!("binaries/win64/{}.dll", fmu_spec.identifier);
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
    // The import is recorded under the name the DLL was linked as (fmu.dll,
    // processor_fmu.dll); importers load TsdBridge.dll by path, this test links it directly.
    extract(fmu, &member, &dir.join(&dll_name))?;
    let headers = fmpy_headers(python)?;
    let gcc = format!("{MINGW_GCC}-posix");
    util::run(
        Command::new(&gcc)
            .args(["-shared", "-O1", "-o"])
            .arg(dir.join("bcryptprimitives.dll"))
            .arg(util::root().join("tests/c/fmi/wine_process_prng.c"))
            .arg("-ladvapi32"),
    )?;
    let exe = dir.join(format!("{program}.exe"));
    util::run(
        Command::new(&gcc)
            .args([
                "-std=c99", "-O1", "-Wall", "-Wextra", "-Werror", "-static", "-I",
            ])
            .arg(&headers)
            .arg("-I")
            .arg(headers_dir)
            .arg(util::root().join(format!("tests/c/fmi/{program}.c")))
            .arg("-o")
            .arg(&exe)
            .arg("-L")
            .arg(&dir)
            .arg(format!("-l:{dll_name}")),
    )?;
    eprintln!("xtask: Windows C importer test {program} under {wine}");
    util::run_in(
        &dir,
        Command::new(wine)
            .arg(&exe)
            .arg((fmu_spec.guid)())
            .env("WINEPREFIX", util::root().join("target").join("wine"))
            .env("WINEDEBUG", "-all")
            // No Mono / Gecko installer dialogs when the prefix is created.
            .env("WINEDLLOVERRIDES", "mscoree,mshtml="),
    )
}

/// fmpy (pytest in a venv, the FMI 2.0 and the FMI 3.0 FMUs) and C-header tests against the
/// packaged FMUs.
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
    let crossing = bridge_c_test(&python, &fmu)?.compile("crossing", &[])?;
    util::run(Command::new(&crossing).arg(model_description::guid()))?;
    let fmi3_crossing = bridge_fmi3_c_test(&python, &fmu3_path())?.compile("fmi3_crossing", &[])?;
    util::run(
        Command::new(&fmi3_crossing)
            .arg(&model_description::fmi3_description().instantiation_token),
    )?;
    // The processor's Rust C-ABI tests (FMI 2.0 and FMI 3.0) need its exports (a feature
    // `cargo test --workspace` leaves off).
    util::cargo(&[
        "test",
        "--release",
        "--quiet",
        "-p",
        "processor-fmu",
        "--features",
        "export",
        "--test",
        "c_abi",
        "--test",
        "fmi3_abi",
    ])?;
    let processor_fmu = processor_fmu_path();
    let processor = processor_c_test(&python, &processor_fmu)?.compile("processor", &[])?;
    util::run(Command::new(&processor).arg(&processor_fmu::fmi::description().guid))?;
    windows_c_test(&python, &fmu, &crossing, &FMUS[0])?;
    windows_c_test(&python, &processor_fmu, &processor, &FMUS[1])?;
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
            .env("TSD_PROCESSOR_FMU", &processor_fmu)
            .env("TSD_FMU3", fmu3_path())
            .env("TSD_PROCESSOR_FMU3", processor_fmu3_path())
            .env("TSD_BIN", &tsd)
            .env("TSD_C_CROSSING", &crossing),
    )?;
    let timing = util::root().join("target/fmu/fmpy-timing.txt");
    if let Ok(t) = fs::read_to_string(&timing) {
        eprint!("{t}");
    }
    Ok(())
}

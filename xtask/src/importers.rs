//! The importer tests of the packaged FMUs: `importer_tests()` runs the fmpy tests (pytest in
//! `target/venv`, versions pinned in `tests/python/requirements.txt`) and the C tests
//! (`tests/c/fmi/crossing.c` and `tests/c/fmi/processor.c` built against fmpy's copy of the
//! standard `fmi2Functions.h`, each linked with its packaged binary; the FMI 3.0 ones likewise).

use crate::fmu::*;
use crate::util::{self, Result};
use fmu::fmi::model_description::{self, MODEL_IDENTIFIER};
use fmu::fmi::variables::{BaseType, Causality, VARIABLES};
use std::fs;
use std::io::Read;
use std::path::{Path, PathBuf};
use std::process::Command;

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

//! `cargo xtask sanitize`: the C importer test (`tests/c/fmi/crossing.c`) built with gcc's
//! AddressSanitizer and UndefinedBehaviorSanitizer (`-fsanitize=address,undefined
//! -fno-omit-frame-pointer`, no recovery) and linked with the packaged FMU's linux64 binary.
//!
//! The Rust `.so` itself is not instrumented, but the ASan runtime loaded by the instrumented
//! executable replaces malloc/free for the whole process, so the FMU's heap blocks get red
//! zones and use-after-free/double-free/overflow checks at every allocator call, and the C
//! side's reads of the strings and arrays the FMU hands out are checked byte for byte.
//! LeakSanitizer runs at exit (`detect_leaks=1`): the test frees its instance, so every block
//! the FMU allocated must be freed by then.
use crate::fmu;
use crate::util::{self, Result};
use std::process::Command;

pub fn run() -> Result {
    let fmu_file = fmu::package()?;
    let requirements = util::root().join("tests/python/requirements.txt");
    let python = fmu::venv("venv", &requirements)?.join("bin").join("python");
    // Builds the plain test and writes its generated headers and the .so next to it.
    let plain = fmu::build_c_test(&python, &fmu_file)?;
    let dir = plain
        .parent()
        .expect("the test is in a directory")
        .to_path_buf();
    let exe = dir.join("crossing-sanitized");
    let so_name = format!("{}.so", ::fmu::fmi::model_description::MODEL_IDENTIFIER);
    util::run(
        Command::new("gcc")
            .args(["-std=c99", "-O1", "-g", "-Wall", "-Wextra", "-Werror"])
            .args([
                "-fsanitize=address,undefined",
                "-fno-sanitize-recover=all",
                "-fno-omit-frame-pointer",
                "-I",
            ])
            .arg(fmu::fmpy_headers(&python)?)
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
    eprintln!("xtask sanitize: {} under ASan + UBSan", exe.display());
    util::run(
        Command::new(&exe)
            .arg(::fmu::fmi::model_description::guid())
            .env("ASAN_OPTIONS", "detect_leaks=1:halt_on_error=1:abort_on_error=0:strict_string_checks=1:check_initialization_order=1")
            .env("UBSAN_OPTIONS", "print_stacktrace=1:halt_on_error=1"),
    )?;
    eprintln!("xtask sanitize: passed");
    Ok(())
}

//! `cargo xtask sanitize`: the C importer tests of both FMUs (`tests/c/fmi/crossing.c`,
//! `tests/c/fmi/processor.c`, and the FMI 3.0 bridge's `tests/c/fmi/fmi3_crossing.c`) built with gcc's AddressSanitizer and
//! UndefinedBehaviorSanitizer (`-fsanitize=address,undefined -fno-omit-frame-pointer`, no
//! recovery) and linked with the packaged FMUs' linux64 binaries.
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

/// gcc's flags for both sanitizers, no recovery.
const SANITIZE: [&str; 4] = [
    "-g",
    "-fsanitize=address,undefined",
    "-fno-sanitize-recover=all",
    "-fno-omit-frame-pointer",
];

pub fn run() -> Result {
    let bridge_fmu = fmu::package()?;
    let processor_fmu = fmu::processor_fmu_path();
    let requirements = util::root().join("tests/python/requirements.txt");
    let python = crate::importers::venv("venv", &requirements)?
        .join("bin")
        .join("python");
    let tests = [
        (
            crate::importers::bridge_c_test(&python, &bridge_fmu)?,
            ::fmu::fmi::model_description::guid().to_string(),
        ),
        (
            crate::importers::processor_c_test(&python, &processor_fmu)?,
            processor_fmu::fmi::description().guid.clone(),
        ),
        (
            crate::importers::bridge_fmi3_c_test(&python, &fmu::fmu3_path())?,
            ::fmu::fmi::model_description::fmi3_description()
                .instantiation_token
                .clone(),
        ),
    ];
    for (test, guid) in tests {
        let exe = test.compile(&format!("{}-sanitized", test.program), &SANITIZE)?;
        eprintln!("xtask sanitize: {} under ASan + UBSan", exe.display());
        util::run(
            Command::new(&exe)
                .arg(guid)
                .env("ASAN_OPTIONS", "detect_leaks=1:halt_on_error=1:abort_on_error=0:strict_string_checks=1:check_initialization_order=1")
                .env("UBSAN_OPTIONS", "print_stacktrace=1:halt_on_error=1"),
        )?;
    }
    eprintln!("xtask sanitize: passed");
    Ok(())
}

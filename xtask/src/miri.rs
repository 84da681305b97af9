//! `cargo xtask miri`: the unsafe-heavy tests under Miri (nightly; installs the component):
//! the FMI layer's unit tests in `fmi2` (pointer-to-slice conversions, the FMU state table and a
//! state serialized, reset and deserialized through the ABI, the panic guard), the bridge's
//! state codec (`fmu::fmi::state_bytes`) and firmware-core's library tests, which include its C
//! API (`src/ffi.rs`, the crate's only unsafe code), and the one integration test that calls the
//! C API. The other integration tests are left to the normal test run: they reach no unsafe code,
//! and under Miri each pushes a whole crossing (about 17 min for one test). Tests that take
//! minutes under Miri are `#[cfg_attr(miri, ignore)]` in place.
use crate::setup::{ensure_nightly, nightly};
use crate::util::{self, Result};

pub fn run() -> Result {
    ensure_nightly(&["miri", "rust-src"])?;
    util::run(nightly("cargo").args(["miri", "setup"]))?;
    let test =
        |args: &[&str]| -> Result { util::run(nightly("cargo").args(["miri", "test"]).args(args)) };
    test(&["-p", "fmi2", "--lib"])?;
    // The bridge's state codec (parameters part; the one with a simulation is ignored under
    // Miri: building the beam and stepping it takes minutes there).
    test(&["-p", "fmu", "--lib", "state_bytes"])?;
    // The C API's tests are unit tests of the library; of the integration tests only this one
    // calls it.
    test(&["-p", "firmware-core", "--lib"])?;
    test(&[
        "-p",
        "firmware-core",
        "--test",
        "shift_mode",
        "invalid_mode_and_nominal_speed_are_named",
    ])?;
    eprintln!("xtask miri: passed");
    Ok(())
}
